#pragma once
// The allowed range of every value the shell takes, in the units it is typed in (degrees for
// angles). `help CMD` shows a command's ranges and docs/shell.md lists them all (a test checks
// the list against this table). A value outside its range is refused with one line giving it.

#include <cmath>
#include <string>
#include <vector>

namespace osclab {

/// Radians per degree: an angle typed in degrees is `deg * kDeg`, the one conversion of the shell
/// and the session (whose logged degrees are chosen to come back through it exactly).
inline constexpr double kDeg = M_PI / 180.0;

struct ValueRange {
    const char* command;  ///< the command that takes it: "kp", "settle"
    const char* value;    ///< the argument's name in the usage: "VALUE", "TOL"
    double lo, hi;
    bool lo_open, hi_open;  ///< whether lo / hi themselves are excluded
    const char* unit;       ///< as typed: "1/s^2", "deg/s"
    const char* why;        ///< what the bounds keep out, for the docs

    bool contains(double v) const;
    /// "(0, 1e+06] 1/s^2"
    std::string text() const;
};

/// Every range, in the order of the docs' table.
const std::vector<ValueRange>& valueRanges();

/// The range of `value` of `command`; throws std::logic_error when there is none (a bug).
const ValueRange& valueRange(const std::string& command, const std::string& value);

/// The one line for `value` of `command` outside its range, the value as `shown` (as typed, or
/// printed): "settle: TOL -1 is outside the allowed range (0, 1] m" (the value's name only
/// where the command takes several).
std::string outOfRange(const std::string& command, const std::string& value,
                       const std::string& shown);

/// Whether an angle's text is in radians: a number with the suffix rad ("0.5rad"), as the shell
/// reads it and a session's own log writes it; otherwise an angle's text is in degrees.
inline bool isRadianText(const std::string& text) {
    return text.size() > 3 && text.compare(text.size() - 3, 3, "rad") == 0;
}

/// The angle range of a joint without limits in the model (deg).
constexpr double kUnlimitedJointRange = 360.0;

}  // namespace osclab
