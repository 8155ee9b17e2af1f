#include "sweep/SweepSpec.h"

#include <muParser.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "io/Files.h"

namespace osclab::sweep {

namespace fs = std::filesystem;

namespace {

constexpr long kMaxCases = 10'000'000;

[[noreturn]] void fail(const Spec& s, const std::string& what) {
    throw SpecError(s.path + ": " + what);
}

// The keys of a map, each once: yaml-cpp keeps the last of a key written twice, unseen.
void uniqueKeys(const Spec& s, const YAML::Node& map, const std::string& where) {
    std::set<std::string> seen;
    for (const auto& kv : map) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
        if (!seen.insert(key).second)
            fail(s, where + (where.empty() ? "" : ": ") + "'" + key + "' is written twice");
    }
}

// A string entry: a scalar (not a list or a map).
std::string text(const Spec& s, const YAML::Node& n, const std::string& where) {
    if (!n.IsScalar()) fail(s, where + ": expected a string");
    return n.Scalar();
}

// A list of strings (a single string is refused: its lines would not be what runs).
std::vector<std::string> texts(const Spec& s, const YAML::Node& n, const std::string& where) {
    if (!n.IsSequence()) fail(s, where + ": expected a list of strings");
    std::vector<std::string> v;
    for (std::size_t i = 0; i < n.size(); ++i)
        v.push_back(text(s, n[i], where + "[" + std::to_string(i) + "]"));
    return v;
}

bool boolean(const Spec& s, const YAML::Node& n, const std::string& where) {
    const std::string t = n.IsScalar() ? n.Scalar() : std::string();
    if (t == "true") return true;
    if (t == "false") return false;
    fail(s, where + ": expected true or false");
}

// A whole number in [lo, hi] (digits only).
std::uint64_t whole(const Spec& s, const YAML::Node& n, const std::string& where, std::uint64_t lo,
                    std::uint64_t hi) {
    const std::string t = n.IsScalar() ? n.Scalar() : std::string();
    std::uint64_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || v < lo || v > hi)
        fail(s, where + ": expected a whole number in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
    return v;
}

// `t` with its control characters written as escapes, so that a message stays one line.
std::string shown(const std::string& t) {
    std::string o;
    for (char c : t) {
        if (c == '\n')
            o += "\\n";
        else if (c == '\r')
            o += "\\r";
        else if (c == '\t')
            o += "\\t";
        else if (static_cast<unsigned char>(c) < 0x20)
            o += "?";
        else
            o += c;
    }
    return o;
}

bool isIdentifier(const std::string& name) {
    if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_'))
        return false;
    for (char c : name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
    return true;
}

// A shell line that would change the session's files: load (another script), quit and exit,
// startgather to a path outside the case's folder. Empty when the line is not one.
std::string sessionCommand(const std::string& line) {
    std::istringstream in(line);
    std::string word, path;
    in >> word;
    if (word == "load" || word == "quit" || word == "exit") return word;
    if (word == "startgather" && in >> path) {
        const fs::path p(path);
        if (p.is_absolute()) return "startgather to an absolute path";
        for (const auto& part : p)
            if (part == "..") return "startgather outside the case's folder";
    }
    return {};
}

double number(const Spec& s, const YAML::Node& n, const std::string& where) {
    try {
        const double v = n.as<double>();
        if (!std::isfinite(v)) fail(s, where + ": " + n.as<std::string>() + " is not finite");
        return v;
    } catch (const YAML::Exception&) {
        fail(s, where + ": expected a number");
    }
}

std::vector<double> numbers(const Spec& s, const YAML::Node& n, const std::string& where,
                            std::size_t count) {
    if (!n.IsSequence() || (count && n.size() != count))
        fail(s,
             where + ": expected a list of " + (count ? std::to_string(count) : "") + " numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(number(s, n[i], where));
    return v;
}

Parameter parameter(const Spec& s, const YAML::Node& n, std::size_t k) {
    Parameter p;
    const std::string where = "parameters[" + std::to_string(k) + "]";
    if (!n.IsMap() || !n["name"])
        fail(s, where + ": expected {name: NAME, values|range|uniform|normal|expr: ...}");
    uniqueKeys(s, n, where);
    p.name = text(s, n["name"], where + ".name");
    const std::string at = where + " (" + shown(p.name) + ")";
    if (!isIdentifier(p.name))
        fail(s, where + ".name: '" + shown(p.name) +
                    "' is not a name (a letter or _, then letters, digits and _)");
    int kinds = 0;
    for (const auto& kv : n) {
        const std::string key = kv.first.Scalar();
        if (key == "values" || key == "range" || key == "uniform" || key == "normal" ||
            key == "expr")
            ++kinds;
        else if (key != "name")
            fail(s,
                 at + ": unknown key '" + key + "' (name, values, range, uniform, normal, expr)");
    }
    if (kinds > 1) fail(s, at + ": give one of values, range, uniform, normal and expr");
    if (n["values"]) {
        p.values = numbers(s, n["values"], at + ".values", 0);
        if (p.values.empty()) fail(s, at + ".values: the list is empty");
    } else if (n["range"]) {
        const std::vector<double> r = numbers(s, n["range"], at + ".range [from, to, step]", 3);
        if (!(r[2] > 0) || r[1] < r[0]) fail(s, at + ".range: needs from <= to and step > 0");
        const double steps = std::floor((r[1] - r[0]) / r[2] * (1 + 1e-12));
        if (steps > 1e6) fail(s, at + ".range: more than a million values");
        for (long i = 0; i <= static_cast<long>(steps); ++i)
            p.values.push_back(r[0] + static_cast<double>(i) * r[2]);
    } else if (n["uniform"] || n["normal"]) {
        const bool uniform = static_cast<bool>(n["uniform"]);
        const std::vector<double> r =
            numbers(s, n[uniform ? "uniform" : "normal"],
                    at + (uniform ? ".uniform [lo, hi]" : ".normal [mean, sd]"), 2);
        p.kind = uniform ? Parameter::Kind::Uniform : Parameter::Kind::Normal;
        p.a = r[0];
        p.b = r[1];
        if (uniform ? !(r[1] > r[0]) : !(r[1] >= 0))
            fail(s, at + (uniform ? ": needs lo < hi" : ": needs sd >= 0"));
    } else if (n["expr"]) {
        p.kind = Parameter::Kind::Expression;
        p.expr = text(s, n["expr"], at + ".expr");
    } else {
        fail(s, at + ": expected values, range, uniform, normal or expr");
    }
    return p;
}

// The value of expression parameter k, from the values of the parameters before it. Throws
// mu::Parser::exception_type.
double evaluate(const std::vector<Parameter>& ps, std::size_t k, std::vector<double>& values) {
    mu::Parser parser;
    for (std::size_t j = 0; j < k; ++j) {
        try {
            parser.DefineVar(ps[j].name, &values[j]);
        } catch (const mu::Parser::exception_type&) {
            // not a name muparser takes (it allows letters, digits and _): not usable in formulas
        }
    }
    parser.SetExpr(ps[k].expr);
    return parser.Eval();
}

// Every expression reads only parameters before it and parses: checked on ones.
void checkExpressions(const Spec& s) {
    std::vector<double> ones(s.parameters.size(), 1.0);
    for (std::size_t k = 0; k < s.parameters.size(); ++k) {
        const Parameter& p = s.parameters[k];
        if (p.kind != Parameter::Kind::Expression) continue;
        try {
            evaluate(s.parameters, k, ones);
        } catch (const mu::Parser::exception_type& e) {
            fail(s, "parameters[" + std::to_string(k) + "] (" + p.name + ").expr '" + p.expr +
                        "': " + e.GetMsg() + " (a formula may use the parameters before it)");
        }
    }
}

// splitmix64: a case's seed from the spec's seed and its index (stable on every machine).
std::uint64_t mix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// A double in [0, 1) from 53 bits (not std::uniform_real_distribution, whose algorithm the
// standard leaves to the library: the draws must be the same everywhere).
double unit(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace

namespace {

// The spec's YAML: a map of known entries, each once.
YAML::Node specRoot(Spec& s, const std::string& path) {
    YAML::Node root;
    std::string text;
    try {
        text = io::readInput(path, "sweep spec");
    } catch (const std::runtime_error& e) {
        const std::string said = e.what(), prefix = path + ": ";
        fail(s, said.rfind(prefix, 0) == 0 ? said.substr(prefix.size()) : said);
    }
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        fail(s, "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    if (!root.IsMap()) fail(s, "expected a map (script:, parameters:, lines:)");
    uniqueKeys(s, root, "");
    for (const auto& kv : root) {
        const std::string key = kv.first.Scalar();
        if (key != "script" && key != "model" && key != "base" && key != "tip" && key != "seed" &&
            key != "samples" && key != "settings" && key != "parameters" && key != "lines" &&
            key != "keep_gather" && key != "case_timeout" && key != "allow_session_commands" &&
            key != "controllers" && key != "replace")
            fail(s, "unknown entry '" + key + "'");
    }
    return root;
}

// The files (relative to the spec's folder) and the scalar entries.
void readEntries(Spec& s, const YAML::Node& root) {
    const fs::path dir = fs::path(s.path).parent_path();
    auto file = [&](const char* key) {
        const fs::path p = text(s, root[key], key);
        if (p.empty()) fail(s, std::string(key) + ": expected a file name");
        return (p.is_relative() ? dir / p : p).lexically_normal().string();
    };
    if (!root["script"]) fail(s, "no script:");
    s.script = file("script");
    std::error_code ec;
    if (fs::is_directory(s.script, ec))
        fail(s, "script: " + shown(s.script) + " is a folder, not a script");
    if (!fs::is_regular_file(s.script, ec))
        fail(s, "script: cannot find " + shown(s.script) + (ec ? " (" + ec.message() + ")" : ""));
    if (root["model"]) s.model = file("model");
    if (root["base"]) s.base = text(s, root["base"], "base");
    if (root["tip"]) s.tip = text(s, root["tip"], "tip");
    if (root["seed"])
        s.seed = whole(s, root["seed"], "seed", 0, std::numeric_limits<std::uint64_t>::max());
    if (root["samples"])
        s.samples = static_cast<int>(whole(s, root["samples"], "samples", 1, 1'000'000));
    if (root["keep_gather"]) s.keep_gather = boolean(s, root["keep_gather"], "keep_gather");
    if (root["allow_session_commands"])
        s.allow_session_commands =
            boolean(s, root["allow_session_commands"], "allow_session_commands");
    if (root["controllers"]) {  // plugin libraries or Python modules, a list or one name
        const YAML::Node& c = root["controllers"];
        const auto library = [&](const YAML::Node& n, const std::string& where) {
            const fs::path p = text(s, n, where.c_str());
            if (p.empty())
                fail(s, where + ": expected a plugin library's or a Python module's file name");
            const fs::path resolved = (p.is_relative() ? dir / p : p).lexically_normal();
            std::error_code e;
            if (!fs::is_regular_file(resolved, e))
                fail(s, where + ": cannot find the plugin " + shown(resolved.string()));
            s.controllers.push_back(resolved.string());
        };
        if (c.IsSequence()) {
            for (std::size_t k = 0; k < c.size(); ++k)
                library(c[k], "controllers[" + std::to_string(k) + "]");
        } else {
            library(c, "controllers");
        }
    }
    if (root["replace"]) s.replace = boolean(s, root["replace"], "replace");
    if (s.replace && s.controllers.empty())
        fail(s, "replace: true needs controllers: (the plugin whose laws replace the built-ins)");
    if (root["case_timeout"]) {
        s.case_timeout = number(s, root["case_timeout"], "case_timeout");
        if (!(s.case_timeout > 0) || s.case_timeout > 1e6)
            fail(s, "case_timeout: expected seconds in (0, 1e6]");
    }
}

// The parameters, each named once, their formulas over the ones before them.
void readParameters(Spec& s, const YAML::Node& root) {
    if (root["parameters"]) {
        if (!root["parameters"].IsSequence()) fail(s, "parameters: expected a list");
        for (std::size_t k = 0; k < root["parameters"].size(); ++k)
            s.parameters.push_back(parameter(s, root["parameters"][k], k));
    }
    for (std::size_t i = 0; i < s.parameters.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (s.parameters[i].name == s.parameters[j].name)
                fail(s, "parameter '" + s.parameters[i].name + "' is named twice");
    checkExpressions(s);
}

// The settings and lines: no session command unless the spec allows them, and every {NAME} in
// the lines a parameter.
void checkLines(Spec& s) {
    if (!s.allow_session_commands) {
        for (const char* key : {"settings", "lines"}) {
            const std::vector<std::string>& ls =
                std::string(key) == "settings" ? s.settings : s.lines;
            for (std::size_t i = 0; i < ls.size(); ++i) {
                const std::string what = sessionCommand(ls[i]);
                if (!what.empty())
                    fail(s, std::string(key) + "[" + std::to_string(i) + "]: '" + shown(ls[i]) +
                                "': " + what +
                                " changes the session's files, which a case may not (unless "
                                "allow_session_commands: true)");
            }
        }
    }
    // Every {NAME} in the lines names a parameter.
    for (const std::string& l : s.lines) {
        for (std::size_t at = l.find('{'); at != std::string::npos; at = l.find('{', at + 1)) {
            const std::size_t end = l.find('}', at);
            const std::string name =
                l.substr(at + 1, end == std::string::npos ? end : end - at - 1);
            bool known = false;
            for (const Parameter& p : s.parameters) known = known || p.name == name;
            if (!known) fail(s, "lines: '{" + name + "}' is not a parameter");
        }
    }
}

}  // namespace

Spec loadSpec(const std::string& path) {
    Spec s;
    s.path = path;
    const YAML::Node root = specRoot(s, path);
    readEntries(s, root);
    if (root["settings"]) s.settings = texts(s, root["settings"], "settings");
    readParameters(s, root);
    if (root["lines"]) s.lines = texts(s, root["lines"], "lines");
    checkLines(s);
    double count = s.samples;
    for (const Parameter& p : s.parameters)
        if (p.kind == Parameter::Kind::Values) count *= static_cast<double>(p.values.size());
    if (count > kMaxCases) fail(s, "more than 1e7 cases");
    return s;
}

long caseCount(const Spec& spec) {
    long n = spec.samples;
    for (const Parameter& p : spec.parameters)
        if (p.kind == Parameter::Kind::Values) n *= static_cast<long>(p.values.size());
    return n;
}

std::string formatValue(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v == 0.0 ? 0.0 : v);
    return std::string(buf, r.ptr);
}

Case makeCase(const Spec& spec, long index) {
    if (index < 0 || index >= caseCount(spec))
        throw std::out_of_range("case " + std::to_string(index) + " of " +
                                std::to_string(caseCount(spec)));
    Case c;
    c.index = index;
    char id[32];
    std::snprintf(id, sizeof id, "case-%05ld", index);
    c.id = id;
    c.seed = mix(spec.seed ^ mix(static_cast<std::uint64_t>(index)));
    std::mt19937_64 g(c.seed);
    long grid = index / spec.samples;
    c.values.assign(spec.parameters.size(), 0.0);
    for (std::size_t k = spec.parameters.size(); k-- > 0;) {  // last-fastest
        const Parameter& p = spec.parameters[k];
        if (p.kind != Parameter::Kind::Values) continue;
        const long n = static_cast<long>(p.values.size());
        c.values[k] = p.values[static_cast<std::size_t>(grid % n)];
        grid /= n;
    }
    for (std::size_t k = 0; k < spec.parameters.size(); ++k) {  // draws in the spec's order
        const Parameter& p = spec.parameters[k];
        if (p.kind == Parameter::Kind::Uniform) {
            c.values[k] = p.a + (p.b - p.a) * unit(g);
        } else if (p.kind == Parameter::Kind::Normal) {  // Box–Muller
            const double u1 = 1.0 - unit(g), u2 = unit(g);
            c.values[k] = p.a + p.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
        }
    }
    for (std::size_t k = 0; k < spec.parameters.size(); ++k)  // formulas, in the spec's order
        if (spec.parameters[k].kind == Parameter::Kind::Expression)
            c.values[k] = evaluate(spec.parameters, k, c.values);
    for (std::string l : spec.lines) {
        for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
            const std::string key = "{" + spec.parameters[k].name + "}";
            for (std::size_t at = l.find(key); at != std::string::npos; at = l.find(key, at))
                l.replace(at, key.size(), formatValue(c.values[k]));
        }
        c.lines.push_back(l);
    }
    return c;
}

}  // namespace osclab::sweep
