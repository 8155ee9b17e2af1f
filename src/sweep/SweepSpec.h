#pragma once
// A parameter sweep's specification and its cases (docs/sweeps.md): a base script, the
// parameters to vary (lists, ranges, seeded random draws, uniform or normal, and expressions of
// the parameters before them), and the shell lines the parameters become. The grid parameters
// combine as their product, each grid point takes `samples` draws of the random ones, and every
// case has a stable index, id and seed derived from the spec alone, so a case is the same whichever
// shard or machine runs it. Pure: no simulation here.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace osclab::sweep {

/// A bad spec: one line naming the file, the entry and what is wrong.
class SpecError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct Parameter {
    enum class Kind { Values, Uniform, Normal, Expression };
    std::string name;
    Kind kind = Kind::Values;
    std::vector<double> values;  ///< Values (a list, or a range expanded)
    double a = 0, b = 0;         ///< Uniform [a, b), or Normal mean a, deviation b
    /// Expression: a formula of the parameters before this one (muparser syntax: + - * / ^,
    /// sqrt, sin, abs, min, max, ...), e.g. "2*sqrt(kp)" or "1 + eps*u".
    std::string expr;
};

struct Spec {
    std::string path;       ///< the spec file
    std::string script;     ///< the base script (resolved against the spec's folder)
    std::string model;      ///< the model file; empty: the default
    std::string base, tip;  ///< a URDF model's chain (over the model file's own); empty: its own
    std::uint64_t seed = 1;
    int samples = 1;                    ///< draws of the random parameters per grid point
    std::vector<std::string> settings;  ///< shell lines before the script, every case
    std::vector<Parameter> parameters;  ///< in the spec's order
    std::vector<std::string> lines;     ///< templates: {NAME} is the case's value of NAME
    bool keep_gather = false;           ///< keep each case's gather files
    /// s of wall time one case may take, (0, 1e6]; a case that takes longer is an error row
    double case_timeout = 3600;
    /// settings and lines may use the commands that change the session's files (load, quit,
    /// exit, startgather outside the case's folder); refused unless the spec says so
    bool allow_session_commands = false;
    /// Controller plugins (or Python modules, MODULE.py) every case loads (`controllers:`,
    /// resolved against the spec's folder, or --controllers), and whether their laws replace the
    /// built-ins' (`replace:`).
    std::vector<std::string> controllers;
    bool replace = false;
};

/// Reads and checks a spec (yaml). Throws SpecError.
Spec loadSpec(const std::string& path);

struct Case {
    long index = 0;
    std::string id;  ///< "case-00042"
    std::uint64_t seed = 0;
    std::vector<double> values;      ///< one per parameter, the spec's order
    std::vector<std::string> lines;  ///< the templates with the values substituted
};

/// How many cases the spec has: the product of the grid parameters' sizes, times `samples`.
long caseCount(const Spec& spec);
/// Case `index` (0 ≤ index < caseCount): grid parameters varying last-fastest, then the sample;
/// then the draws, and last the expressions, each in the spec's order.
Case makeCase(const Spec& spec, long index);
/// A value as the sweep writes it: the shortest text that reads back as the same double.
std::string formatValue(double v);

}  // namespace osclab::sweep
