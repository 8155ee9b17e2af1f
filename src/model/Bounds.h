#pragma once
// The largest magnitudes a model may give, whether from a YAML model file or a URDF
// (docs/model-format.md's table): beyond any arm, so that a typo or an overflowing value (1e308)
// is one line at load time rather than a NaN or an exception inside Simbody.

#include <cmath>
#include <cstddef>

namespace osclab::bounds {

constexpr double kMaxLength = 10.0;     ///< m: DH lengths, centres of mass, the tool, origins
constexpr double kMaxAngle = 4 * M_PI;  ///< rad: DH angles, joint limits, rpy
constexpr double kMaxMass = 1e4;        ///< kg
/// kg: a mass is 0 or at least this. Below it (4.9e-324, say) Simbody's inertia per unit mass
/// overflows to a NaN.
constexpr double kMinMass = 1e-9;
constexpr double kMaxInertia = 1e4;          ///< kg·m², a link's or a motor's
constexpr double kMaxGearRatio = 1e4;        ///< |G|
constexpr double kMaxFriction = 1e5;         ///< N·m, N·m·s/rad
constexpr double kMaxTorque = 1e6;           ///< N·m
constexpr double kMaxGravity = 1e3;          ///< m/s²
constexpr double kMaxSmoothing = 1e2;        ///< rad/s
constexpr double kMaxStopStiffness = 1e9;    ///< N·m/rad
constexpr double kMaxStopDissipation = 1e6;  ///< s/rad
constexpr std::size_t kMaxJoints = 64;       ///< a serial arm's, with room

}  // namespace osclab::bounds
