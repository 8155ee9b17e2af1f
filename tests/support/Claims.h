#pragma once
// The claims check every study test makes (item 8 of issue 25, docs/architecture.md "Claims"):
//  - every claim in the study's claims.json has a checker here, and the checker's value,
//    recomputed from the runs by the test's own code (a plain CSV reader, the sidecars' JSON),
//    printed in the claim's format is the claim's text (or within the checker's tolerance);
//  - every number in the report's prose (report.md lines that are not headings, tables,
//    figures or views, with `code` spans left out: commands as typed) is some claim's text or
//    one of the literal phrases the test names (proper names such as "PUMA 560").
// A sentence whose number changes when its runs change, or that states a number no claim
// records, fails.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace osclab::testing {

/// The fields of one CSV line as RFC 4180 writes them (a quoted field may hold commas and
/// doubled quotes): the tests' own reader, apart from the library's.
inline std::vector<std::string> csvFields(const std::string& line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
            fields.back() += '"';
            ++i;
        } else if (c == '"') {
            quoted = !quoted;
        } else if (c == ',' && !quoted) {
            fields.emplace_back();
        } else {
            fields.back() += c;
        }
    }
    return fields;
}

/// A CSV file as columns of numbers by header name (text cells read as NaN): the test's own
/// reader, apart from the library's GatherFile.
class Csv {
  public:
    explicit Csv(const std::filesystem::path& path) {
        std::ifstream in(path);
        EXPECT_TRUE(in.good()) << path;
        std::string line;
        std::getline(in, line);
        names_ = csvFields(line);
        columns_.resize(names_.size());
        while (std::getline(in, line)) {
            const std::vector<std::string> cells = csvFields(line);
            for (std::size_t c = 0; c < names_.size(); ++c) {
                double v = std::nan("");
                if (c < cells.size()) {
                    char* end = nullptr;
                    const double x = std::strtod(cells[c].c_str(), &end);
                    if (end != cells[c].c_str()) v = x;
                }
                columns_[c].push_back(v);
            }
            ++rows_;
        }
    }
    const std::vector<double>& operator[](const std::string& name) const {
        for (std::size_t i = 0; i < names_.size(); ++i)
            if (names_[i] == name) return columns_[i];
        ADD_FAILURE() << "no column " << name;
        static const std::vector<double> none;
        return none;
    }
    bool has(const std::string& name) const {
        return std::find(names_.begin(), names_.end(), name) != names_.end();
    }
    std::size_t rows() const { return rows_; }

  private:
    std::vector<std::string> names_;
    std::vector<std::vector<double>> columns_;
    std::size_t rows_ = 0;
};

/// A CSV table as rows of column name -> text.
inline std::vector<std::map<std::string, std::string>> tableRows(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = csvFields(line);
    std::vector<std::map<std::string, std::string>> out;
    while (std::getline(in, line)) {
        std::map<std::string, std::string> r;
        const std::vector<std::string> cells = csvFields(line);
        for (std::size_t i = 0; i < header.size(); ++i)
            r[header[i]] = i < cells.size() ? cells[i] : "";
        out.push_back(r);
    }
    return out;
}

/// A sidecar (FILE.csv.json) as JSON.
inline nlohmann::json sidecarOf(const std::filesystem::path& csv) {
    std::ifstream in(csv.string() + ".json");
    return nlohmann::json::parse(in);
}

/// One kind of claim: ids matching `pattern`, recomputed from the match's groups.
struct ClaimChecker {
    std::string pattern;
    std::function<double(const std::smatch&)> recompute;
    double tolerance = 0;  ///< relative, for values whose last printed digit may round apart
};

/// The check of a study's claims (see the file's comment).
inline void checkClaims(const std::filesystem::path& report_dir,
                        const std::vector<ClaimChecker>& checkers,
                        const std::vector<std::string>& literals) {
    std::ifstream in(report_dir / "claims.json");
    ASSERT_TRUE(in.good()) << "no claims.json in " << report_dir;
    const nlohmann::json claims = nlohmann::json::parse(in);
    ASSERT_FALSE(claims.empty());
    std::vector<std::string> texts;
    for (const nlohmann::json& c : claims) {
        const std::string id = c["id"], text = c["text"], format = c["format"];
        texts.push_back(text);
        const ClaimChecker* match = nullptr;
        std::smatch m;
        for (const ClaimChecker& k : checkers)
            if (std::regex_match(id, m, std::regex(k.pattern))) {
                match = &k;
                break;
            }
        if (!match) {
            ADD_FAILURE() << "claim '" << id << "' (" << text << ") has no independent check";
            continue;
        }
        std::regex_match(id, m, std::regex(match->pattern));
        const double v = match->recompute(m);
        char buf[64];
        std::snprintf(buf, sizeof buf, format.c_str(), v);
        const std::string printed = std::isnan(v) ? "not reached" : buf;
        if (printed == text) continue;
        if (!std::isnan(v) &&
            std::strtod(printed.c_str(), nullptr) == std::strtod(text.c_str(), nullptr))
            continue;  // "-0.000" and "0.000"
        const double stated = c["value"].is_null() ? std::nan("") : c["value"].get<double>();
        EXPECT_LE(std::abs(v - stated), match->tolerance * std::abs(stated))
            << "claim " << id << " says " << text << ", the runs give " << printed << " (" << v
            << ")";
    }
    // The prose: every number a claim's text or a literal.
    std::sort(texts.begin(), texts.end(),
              [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
    std::ifstream md(report_dir / "report.md");
    // A number: not part of a word (q5, lab4, 90th).
    const std::regex number(R"((^|[^A-Za-z0-9_.])(\d+(\.\d+)?(e[-+]?\d+)?)(?![A-Za-z0-9]))");
    for (std::string line; std::getline(md, line);) {
        if (line.empty() || line[0] == '|' || line[0] == '#' || line.rfind("![", 0) == 0 ||
            line.rfind("*3-D view", 0) == 0)
            continue;
        std::string prose;
        bool code = false;
        for (const char ch : line) {  // `code` spans are commands as typed
            if (ch == '`') {
                code = !code;
                prose += ' ';
            } else if (!code) {
                prose += ch;
            }
        }
        for (const std::string& lit : literals)
            for (std::size_t at = prose.find(lit); at != std::string::npos; at = prose.find(lit))
                prose.replace(at, lit.size(), " ");
        auto isNumberChar = [](char ch) {
            return std::isdigit(static_cast<unsigned char>(ch)) || ch == '.' || ch == 'e';
        };
        for (const std::string& t : texts) {
            for (std::size_t at = prose.find(t); at != std::string::npos;
                 at = prose.find(t, at + 1)) {
                const bool before = at == 0 || !isNumberChar(prose[at - 1]) || prose[at - 1] == 'e';
                const bool after =
                    at + t.size() >= prose.size() || !isNumberChar(prose[at + t.size()]) ||
                    (prose[at + t.size()] == '.' &&
                     (at + t.size() + 1 >= prose.size() ||
                      !std::isdigit(static_cast<unsigned char>(prose[at + t.size() + 1]))));
                if (before && after) prose.replace(at, t.size(), std::string(t.size(), ' '));
            }
        }
        for (std::sregex_iterator it(prose.begin(), prose.end(), number), end; it != end; ++it)
            ADD_FAILURE() << "a number no claim records: '" << (*it)[2] << "' in: " << line;
    }
}

}  // namespace osclab::testing
