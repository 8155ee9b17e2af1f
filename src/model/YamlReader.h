#pragma once
// The model file's YAML reader (internal to model/, not installed): typed values with the file,
// line and key path in every message (ModelError), strict keys (no typo, no duplicate, no empty
// value), and the bounds of model/Bounds.h. Used by ModelFile.cpp.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "io/Text.h"
#include "model/Bounds.h"
#include "model/ModelFile.h"

namespace osclab::detail {

// The one YAML document of `text` (a model file, a scene): a second one ("---" and more keys, a
// file pasted twice) is refused, not silently ignored, and an empty file is named as empty.
// Throws YAML::Exception for malformed YAML (the caller adds the origin).
inline YAML::Node loadOneDocument(const std::string& text, const std::string& origin,
                                  const char* what) {
    const std::vector<YAML::Node> docs = YAML::LoadAll(text);
    if (docs.empty() || (docs.size() == 1 && docs[0].IsNull())) {
        throw ModelError(io::printable(origin) + ": the " + what + " is empty");
    }
    if (docs.size() > 1) {
        throw ModelError(io::printable(origin) + ":" + std::to_string(docs[1].Mark().line + 1) +
                         ": a second YAML document: a " + what +
                         " holds one (remove the '---' and what follows, or merge them)");
    }
    return docs[0];
}

// Reads one model file, keeping the origin and the key path for every message.
class Reader {
  public:
    explicit Reader(std::string origin) : origin_(std::move(origin)) {}

    [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                           const std::string& what) const {
        std::ostringstream msg;
        msg << origin_;
        if (node.IsDefined() && node.Mark().line >= 0) msg << ":" << node.Mark().line + 1;
        msg << ": " << (path.empty() ? std::string("(top level)") : path) << ": " << what;
        // One line whatever the file holds: a key or value with a line break, a CR or a
        // terminal escape in it is shown escaped (\n, \r, \x1b).
        throw ModelError(io::printable(msg.str()));
    }

    void requireMap(const YAML::Node& node, const std::string& path) const {
        if (!node.IsMap()) fail(node, path, "expected a mapping of keys");
    }

    // Every key of `node` must be one of `allowed` (typos are errors, not silently ignored),
    // appear once (YAML keeps the first of two silently) and have a value (`key: ~` is not a
    // default).
    void checkKeys(const YAML::Node& node, const std::string& path,
                   std::initializer_list<const char*> allowed) const {
        requireMap(node, path);
        std::vector<std::pair<std::string, int>> seen;
        for (const auto& kv : node) {
            if (!kv.first.IsScalar()) fail(kv.first, path, "expected a key, got a structure");
            const std::string key = kv.first.Scalar();
            for (const auto& [k, line] : seen) {
                if (k == key) {
                    fail(kv.first, join(path, key),
                         "duplicate key (also at line " + std::to_string(line + 1) + ")");
                }
            }
            seen.emplace_back(key, kv.first.Mark().line);
            if (kv.second.IsNull()) {
                fail(kv.first, join(path, key), "has no value (give one or leave the key out)");
            }
            bool ok = false;
            for (const char* a : allowed) ok = ok || key == a;
            if (!ok) {
                std::string list;
                for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
                fail(kv.first, join(path, key), "unknown key (expected one of: " + list + ")");
            }
        }
    }

    static std::string join(const std::string& path, const std::string& key) {
        return path.empty() ? key : path + "." + key;
    }

    // A finite number. With `angle`, also "pi", "-pi/2", "3*pi/4" or "90 deg"; radians result.
    double number(const YAML::Node& node, const std::string& path, bool angle = false) const {
        if (!node.IsScalar()) fail(node, path, "expected a number");
        const std::string text = node.Scalar();
        double value = 0.0;
        if (!parseNumber(text, angle, value)) {
            fail(node, path,
                 "expected a number" + std::string(angle ? " (radians, 'pi/2' or '90 deg')" : "") +
                     ", got '" + text + "'");
        }
        if (!std::isfinite(value)) fail(node, path, "must be finite, got '" + text + "'");
        return value;
    }

    // `v`, unless its magnitude exceeds `bound` (a value no arm has: a typo, or 1e308).
    double bounded(double v, const YAML::Node& node, const std::string& path, double bound,
                   const char* unit) const {
        if (std::abs(v) > bound) {
            std::ostringstream what;
            what << "must be within +-" << bound << (*unit != '\0' ? " " : "") << unit << ", got "
                 << v;
            fail(node, path, what.str());
        }
        return v;
    }

    // A required key's value within ±bound.
    double within(const YAML::Node& map, const std::string& path, const char* key, double bound,
                  const char* unit, bool angle = false) const {
        return bounded(required(map, path, key, angle), map[key], join(path, key), bound, unit);
    }

    // A key's value in [0, bound] (required unless a fallback is given).
    double nonNegativeWithin(const YAML::Node& map, const std::string& path, const char* key,
                             double bound, const char* unit,
                             const double* fallback = nullptr) const {
        const double v = fallback ? nonNegative(map, path, key, *fallback)
                                  : nonNegative(map, path, key, 0.0, true);
        return bounded(v, map[key], join(path, key), bound, unit);
    }

    double required(const YAML::Node& map, const std::string& path, const char* key,
                    bool angle = false) const {
        const YAML::Node v = map[key];
        if (!v.IsDefined() || v.IsNull()) fail(map, join(path, key), "missing key");
        return number(v, join(path, key), angle);
    }

    double optional(const YAML::Node& map, const std::string& path, const char* key,
                    double fallback, bool angle = false) const {
        const YAML::Node v = map[key];
        if (!v.IsDefined() || v.IsNull()) return fallback;
        return number(v, join(path, key), angle);
    }

    double nonNegative(const YAML::Node& map, const std::string& path, const char* key,
                       double fallback, bool is_required = false) const {
        const double v =
            is_required ? required(map, path, key) : optional(map, path, key, fallback);
        if (v < 0) {
            std::ostringstream what;
            what << "must be >= 0, got " << v;
            fail(map[key], join(path, key), what.str());
        }
        return v;
    }

    Eigen::Vector3d vec3(const YAML::Node& node, const std::string& path, double bound,
                         const char* unit) const {
        if (!node.IsSequence() || node.size() != 3) {
            std::ostringstream what;
            what << "expected a list of 3 numbers";
            if (node.IsSequence()) what << ", got " << node.size();
            fail(node, path, what.str());
        }
        Eigen::Vector3d v;
        for (int i = 0; i < 3; ++i) {
            const std::string p = path + "[" + std::to_string(i) + "]";
            v[i] = bounded(number(node[i], p), node[i], p, bound, unit);
        }
        return v;
    }

    const std::string& origin() const { return origin_; }

  private:
    static bool parseNumber(std::string text, bool angle, double& out) {
        auto trim = [](std::string s) {
            const auto b = s.find_first_not_of(" \t");
            const auto e = s.find_last_not_of(" \t");
            return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
        };
        text = trim(text);
        if (text.empty()) return false;
        auto plain = [](const std::string& s, double& v) {
            if (s.empty()) return false;
            char* end = nullptr;
            v = std::strtod(s.c_str(), &end);
            return end == s.c_str() + s.size();
        };
        if (plain(text, out)) return true;
        if (!angle) return false;
        // "<number> deg"
        if (text.size() > 3 && text.compare(text.size() - 3, 3, "deg") == 0) {
            double deg = 0.0;
            if (!plain(trim(text.substr(0, text.size() - 3)), deg)) return false;
            out = deg * M_PI / 180.0;
            return true;
        }
        // "[-][N*]pi[/D]"
        double sign = 1.0;
        std::string s = text;
        if (s[0] == '-') {
            sign = -1.0;
            s = trim(s.substr(1));
        }
        double factor = 1.0, divisor = 1.0;
        const auto star = s.find('*');
        if (star != std::string::npos) {
            if (!plain(trim(s.substr(0, star)), factor)) return false;
            s = trim(s.substr(star + 1));
        }
        const auto slash = s.find('/');
        if (slash != std::string::npos) {
            if (!plain(trim(s.substr(slash + 1)), divisor) || divisor == 0.0) return false;
            s = trim(s.substr(0, slash));
        }
        if (s != "pi") return false;
        out = sign * factor * M_PI / divisor;
        return true;
    }

    std::string origin_;
};

}  // namespace osclab::detail
