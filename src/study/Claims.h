#pragma once
// The numbers a report's sentences state, recorded where each sentence is written: an id, the
// value in the unit the sentence gives it, the format and the text printed. A study writes
// them to DIR/claims.json beside its report, and its test recomputes every one from the runs
// (gather files, sidecars, tables) by a path of its own and checks that every number in the
// report's prose is one of them (docs/architecture.md, "Claims").

#include <string>
#include <vector>

namespace osclab::report {

struct Claim {
    std::string id;      ///< "exp1.ngoto.peak_v": what it is, for the test's checker
    double value = 0;    ///< as stated (after any scaling: mm, deg, percent)
    std::string format;  ///< printf format of `text`
    std::string text;    ///< as printed in the sentence
};

class Claims {
  public:
    /// `value` printed with `format` (fmt: NaN is "not reached"), recorded under `id`.
    std::string say(const std::string& id, double value, const char* format = "%.4g");
    /// 100·fraction with one decimal and a percent sign (report::pct), recorded as a percent.
    std::string percent(const std::string& id, double fraction);
    /// A whole number.
    std::string count(const std::string& id, long n);
    const std::vector<Claim>& all() const { return claims_; }
    /// [{"id", "value", "format", "text"}, ...]
    std::string json() const;

  private:
    std::vector<Claim> claims_;
};

}  // namespace osclab::report
