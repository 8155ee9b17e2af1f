#include "model/UrdfScan.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "model/Bounds.h"
#include "model/ModelFile.h"

namespace osclab {

namespace {

// What a numeric attribute may hold (docs/model-format.md's magnitudes table).
enum class Range {
    Finite,
    Length,
    Angle,
    Position,
    Axis,
    Mass,
    Inertia,
    Torque,
    Speed,
    Friction,
    Size,
    Unit
};

struct NumericAttribute {
    const char* parent;   // the element's parent ("" any)
    const char* element;  // the element
    const char* name;     // the attribute
    int count;            // numbers in it
    Range range;
};

// The numbers urdfdom reads (urdf_parser's link.cpp, joint.cpp, pose.cpp), where they are read.
const NumericAttribute kNumeric[] = {
    {"inertial", "origin", "xyz", 3, Range::Length},
    {"inertial", "origin", "rpy", 3, Range::Angle},
    {"visual", "origin", "xyz", 3, Range::Length},
    {"visual", "origin", "rpy", 3, Range::Angle},
    {"collision", "origin", "xyz", 3, Range::Length},
    {"collision", "origin", "rpy", 3, Range::Angle},
    {"joint", "origin", "xyz", 3, Range::Length},
    {"joint", "origin", "rpy", 3, Range::Angle},
    {"inertial", "mass", "value", 1, Range::Mass},
    {"inertial", "inertia", "ixx", 1, Range::Inertia},
    {"inertial", "inertia", "ixy", 1, Range::Inertia},
    {"inertial", "inertia", "ixz", 1, Range::Inertia},
    {"inertial", "inertia", "iyy", 1, Range::Inertia},
    {"inertial", "inertia", "iyz", 1, Range::Inertia},
    {"inertial", "inertia", "izz", 1, Range::Inertia},
    {"joint", "axis", "xyz", 3, Range::Axis},
    {"joint", "limit", "lower", 1, Range::Position},
    {"joint", "limit", "upper", 1, Range::Position},
    {"joint", "limit", "effort", 1, Range::Torque},
    {"joint", "limit", "velocity", 1, Range::Speed},
    {"joint", "dynamics", "damping", 1, Range::Friction},
    {"joint", "dynamics", "friction", 1, Range::Friction},
    {"joint", "safety_controller", "soft_lower_limit", 1, Range::Finite},
    {"joint", "safety_controller", "soft_upper_limit", 1, Range::Finite},
    {"joint", "safety_controller", "k_position", 1, Range::Finite},
    {"joint", "safety_controller", "k_velocity", 1, Range::Finite},
    {"joint", "calibration", "rising", 1, Range::Finite},
    {"joint", "calibration", "falling", 1, Range::Finite},
    {"joint", "mimic", "multiplier", 1, Range::Finite},
    {"joint", "mimic", "offset", 1, Range::Finite},
    {"geometry", "box", "size", 3, Range::Size},
    {"geometry", "cylinder", "radius", 1, Range::Size},
    {"geometry", "cylinder", "length", 1, Range::Size},
    {"geometry", "sphere", "radius", 1, Range::Size},
    {"geometry", "mesh", "scale", 3, Range::Finite},
    {"material", "color", "rgba", 4, Range::Unit},
};

struct Attribute {
    std::string name, value;  // the value with its entities replaced
};

struct Element {
    std::string name;
    std::vector<Attribute> attributes;
    int line = 0;
    const std::string* get(const char* n) const {
        for (const Attribute& a : attributes)
            if (a.name == n) return &a.value;
        return nullptr;
    }
};

// The text shown for a value: at most 40 characters, control characters as '?'.
std::string shown(const std::string& v) {
    std::string s = v.size() > 40 ? v.substr(0, 40) + "..." : v;
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20) c = '?';
    return s;
}

std::string fmtG(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

class Scanner {
  public:
    Scanner(const std::string& text, const std::string& file) : t_(text), file_(file) {}

    void run() {
        if (t_.size() > kMaxUrdfBytes)
            fail(0, "the file is " + std::to_string(t_.size() >> 20) + " MB, more than a URDF's " +
                        std::to_string(kMaxUrdfBytes >> 20) + " MB");
        while (at_ < t_.size()) {
            const std::size_t lt = t_.find('<', at_);
            if (lt == std::string::npos) break;
            advanceTo(lt);
            if (startsWith("<!--")) {
                skipPast("-->");
            } else if (startsWith("<![CDATA[")) {
                skipPast("]]>");
            } else if (startsWith("<?")) {
                skipPast("?>");
            } else if (startsWith("<!")) {
                skipPast(">");
            } else if (startsWith("</")) {
                skipPast(">");
                if (!stack_.empty()) stack_.pop_back();
            } else {
                element();
            }
        }
    }

  private:
    [[noreturn]] void fail(int line, const std::string& what) const {
        throw ModelError(file_ + ": " + (line > 0 ? "line " + std::to_string(line) + ": " : "") +
                         what);
    }

    bool startsWith(const char* s) const {
        return t_.compare(at_, std::char_traits<char>::length(s), s) == 0;
    }

    void advanceTo(std::size_t to) {
        for (; at_ < to && at_ < t_.size(); ++at_)
            if (t_[at_] == '\n') ++line_;
    }

    void skipPast(const char* end) {
        const std::size_t e = t_.find(end, at_);
        advanceTo(e == std::string::npos ? t_.size() : e + std::char_traits<char>::length(end));
    }

    static bool nameChar(char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' ||
               c == '.' || static_cast<unsigned char>(c) >= 0x80;
    }

    // XML's entities, as tinyxml reads them.
    std::string decoded(const std::string& raw) const {
        std::string out;
        for (std::size_t i = 0; i < raw.size(); ++i) {
            if (raw[i] != '&') {
                out += raw[i];
                continue;
            }
            const std::size_t semi = raw.find(';', i);
            if (semi == std::string::npos || semi - i > 10) {
                out += raw[i];
                continue;
            }
            const std::string e = raw.substr(i + 1, semi - i - 1);
            long code = -1;
            if (e == "amp")
                code = '&';
            else if (e == "lt")
                code = '<';
            else if (e == "gt")
                code = '>';
            else if (e == "quot")
                code = '"';
            else if (e == "apos")
                code = '\'';
            else if (e.size() > 1 && e[0] == '#')
                code =
                    std::strtol(e.c_str() + (e[1] == 'x' ? 2 : 1), nullptr, e[1] == 'x' ? 16 : 10);
            if (code <= 0 || code > 0x7f) {
                out += raw.substr(i, semi - i + 1);  // not a character a number is made of
            } else {
                out += static_cast<char>(code);
            }
            i = semi;
        }
        return out;
    }

    void element() {
        Element el;
        el.line = line_;
        std::size_t p = at_ + 1;
        while (p < t_.size() && nameChar(t_[p])) el.name += t_[p++];
        bool closed = false;
        for (;;) {
            while (p < t_.size() && std::isspace(static_cast<unsigned char>(t_[p]))) ++p;
            if (p >= t_.size()) break;
            if (t_[p] == '>') {
                ++p;
                break;
            }
            if (t_[p] == '/' && p + 1 < t_.size() && t_[p + 1] == '>') {
                closed = true;
                p += 2;
                break;
            }
            Attribute a;
            while (p < t_.size() && nameChar(t_[p])) a.name += t_[p++];
            while (p < t_.size() && std::isspace(static_cast<unsigned char>(t_[p]))) ++p;
            if (a.name.empty() || p >= t_.size() || t_[p] != '=') {
                ++p;  // not XML the parser takes: it will say so
                continue;
            }
            ++p;
            while (p < t_.size() && std::isspace(static_cast<unsigned char>(t_[p]))) ++p;
            if (p >= t_.size() || (t_[p] != '"' && t_[p] != '\'')) continue;
            const char q = t_[p++];
            const std::size_t end = t_.find(q, p);
            if (end == std::string::npos) {
                p = t_.size();
                break;
            }
            a.value = decoded(t_.substr(p, end - p));
            p = end + 1;
            el.attributes.push_back(std::move(a));
        }
        advanceTo(p);
        const std::string parent = stack_.empty() ? "" : stack_.back().name;
        if (el.name == "joint" && stack_.size() == 1 && ++joints_ > kMaxUrdfJoints)
            fail(el.line, "more than " + std::to_string(kMaxUrdfJoints) +
                              " <joint> elements (osclab takes serial arms of up to 64 joints)");
        check(el, parent);
        if (!closed) {
            stack_.push_back(el);
            if (static_cast<int>(stack_.size()) > kMaxUrdfDepth)
                fail(el.line, "elements nested more than " + std::to_string(kMaxUrdfDepth) +
                                  " deep (a URDF's are a few)");
        }
    }

    // The joint whose <limit> this is: revolute limits are angles, prismatic ones lengths.
    bool prismaticParent() const {
        if (stack_.empty()) return false;
        const std::string* type = stack_.back().get("type");
        return type && *type == "prismatic";
    }

    void check(const Element& el, const std::string& parent) const {
        for (const NumericAttribute& n : kNumeric) {
            if (el.name != n.element || parent != n.parent) continue;
            const std::string* v = el.get(n.name);
            if (!v) continue;
            const std::string where =
                "<" + el.name + " " + n.name + "='" + shown(*v) + "'>: " + n.name;
            std::istringstream words(*v);
            std::vector<double> values;
            for (std::string w; words >> w;) {
                double x = 0;
                const char* b = w.c_str() + (w[0] == '+' ? 1 : 0);
                const auto r = std::from_chars(b, w.c_str() + w.size(), x);
                if (r.ec == std::errc::result_out_of_range)
                    fail(el.line, where + ": '" + shown(w) + "' is out of a double's range");
                if (r.ec != std::errc() || r.ptr != w.c_str() + w.size())
                    fail(el.line, where + ": '" + shown(w) + "' is not a number");
                if (!std::isfinite(x))
                    fail(el.line, where + ": '" + shown(w) + "' is not a finite number");
                values.push_back(x);
            }
            if (static_cast<int>(values.size()) != n.count)
                fail(el.line, where + ": expected " +
                                  (n.count == 1 ? std::string("a number")
                                                : std::to_string(n.count) + " numbers") +
                                  ", got " + std::to_string(values.size()));
            for (double x : values) bound(el.line, where, n.range, x);
        }
    }

    void bound(int line, const std::string& where, Range range, double x) const {
        auto within = [&](double b, const char* unit) {
            if (std::abs(x) > b)
                fail(line,
                     where + ": must be within +-" + fmtG(b) + " " + unit + ", got " + fmtG(x));
        };
        auto nonNegative = [&](double b, const char* unit) {
            if (x < 0) fail(line, where + ": must be >= 0, got " + fmtG(x));
            within(b, unit);
        };
        switch (range) {
            case Range::Finite:
                break;
            case Range::Length:
                within(bounds::kMaxLength, "m");
                break;
            case Range::Angle:
                within(bounds::kMaxAngle, "rad");
                break;
            case Range::Position:
                if (prismaticParent())
                    within(bounds::kMaxLength, "m");
                else
                    within(bounds::kMaxAngle, "rad");
                break;
            case Range::Axis:
                within(1e3, "(a direction)");
                break;
            case Range::Mass:
                nonNegative(bounds::kMaxMass, "kg");
                if (x > 0 && x < bounds::kMinMass)
                    fail(line, where + ": is 0 or at least " + fmtG(bounds::kMinMass) +
                                   " kg, got " + fmtG(x));
                break;
            case Range::Inertia:
                within(bounds::kMaxInertia, "kg m^2");
                break;
            case Range::Torque:
                nonNegative(bounds::kMaxTorque, "N m (or N)");
                break;
            case Range::Speed:
                nonNegative(1e6, "rad/s (or m/s)");
                break;
            case Range::Friction:
                nonNegative(bounds::kMaxFriction, "N m (s/rad)");
                break;
            case Range::Size:
                nonNegative(1e3, "m");
                break;
            case Range::Unit:
                if (x < 0 || x > 1) fail(line, where + ": must be within [0, 1], got " + fmtG(x));
                break;
        }
    }

    const std::string& t_;
    const std::string& file_;
    std::size_t at_ = 0;
    int line_ = 1;
    int joints_ = 0;
    std::vector<Element> stack_;
};

}  // namespace

void checkUrdfText(const std::string& text, const std::string& file) { Scanner(text, file).run(); }

}  // namespace osclab
