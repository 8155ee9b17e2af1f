#pragma once
// The URDF text checked before any XML parser reads it (docs/model-format.md, "URDF"): its size,
// its nesting depth and its joint count bounded (an XML parser recurses once per level: 50000
// nested elements overflowed the stack), and every number urdfdom would read parsed strictly
// (the whole text, finite) and held to the YAML models' bounds, with the line, the element and
// the attribute in the message. urdfdom itself reads "1.5kg" or "abc" as 0, and 1e300 as a
// length. Pure: text in, ModelError or nothing out.

#include <cstddef>
#include <string>

namespace osclab {

constexpr std::size_t kMaxUrdfBytes = 32u << 20;  ///< a URDF file's size
constexpr int kMaxUrdfDepth = 64;                 ///< elements inside elements
constexpr int kMaxUrdfJoints = 256;               ///< <joint> elements of the robot, fixed ones too

/// Checks the text of URDF file `file`. Throws ModelError, one line:
/// "FILE: line N: <mass value='1.5kg'>: value: '1.5kg' is not a number".
void checkUrdfText(const std::string& text, const std::string& file);

}  // namespace osclab
