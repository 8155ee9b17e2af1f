#include "sweep/SweepSpec.h"

#include <muParser.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <random>

namespace osclab::sweep {

namespace fs = std::filesystem;

namespace {

constexpr long kMaxCases = 10'000'000;

[[noreturn]] void fail(const Spec& s, const std::string& what) {
    throw SpecError(s.path + ": " + what);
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
    p.name = n["name"].as<std::string>();
    const std::string at = where + " (" + p.name + ")";
    if (p.name.empty() || p.name.find_first_of("{} ,") != std::string::npos)
        fail(s, at + ": a name is one word without braces");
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
        p.expr = n["expr"].as<std::string>();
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

Spec loadSpec(const std::string& path) {
    Spec s;
    s.path = path;
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
        fail(s, "cannot read the spec");
    } catch (const YAML::Exception& e) {
        fail(s, "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    if (!root.IsMap()) fail(s, "expected a map (script:, parameters:, lines:)");
    for (const auto& kv : root) {
        const std::string key = kv.first.as<std::string>();
        if (key != "script" && key != "model" && key != "seed" && key != "samples" &&
            key != "settings" && key != "parameters" && key != "lines" && key != "keep_gather")
            fail(s, "unknown entry '" + key + "'");
    }
    const fs::path dir = fs::path(path).parent_path();
    auto file = [&](const char* key) {
        const fs::path p = root[key].as<std::string>();
        return (p.is_relative() ? dir / p : p).lexically_normal().string();
    };
    if (!root["script"]) fail(s, "no script:");
    s.script = file("script");
    if (!fs::exists(s.script)) fail(s, "script: cannot find " + s.script);
    if (root["model"]) s.model = file("model");
    if (root["seed"]) s.seed = root["seed"].as<std::uint64_t>();
    if (root["samples"]) {
        s.samples = root["samples"].as<int>();
        if (s.samples < 1 || s.samples > 1'000'000) fail(s, "samples: between 1 and 1e6");
    }
    if (root["keep_gather"]) s.keep_gather = root["keep_gather"].as<bool>();
    if (root["settings"])
        for (const auto& l : root["settings"]) s.settings.push_back(l.as<std::string>());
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
    if (root["lines"])
        for (const auto& l : root["lines"]) s.lines.push_back(l.as<std::string>());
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
