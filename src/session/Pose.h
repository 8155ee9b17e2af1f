#pragma once
// A goal pose as a typed value: the tip's position (m) and, optionally, an orientation that knows
// its representation and its angle unit. A Pose without an orientation is a point: what a
// position task takes (under task pose it is refused). Pure: Eigen only.

#include <Eigen/Core>
#include <initializer_list>
#include <optional>
#include <vector>

#include "trajectory/Orientation.h"

namespace osclab {

enum class AngleUnit { Radian, Degree };

/// An orientation's parameters in one representation: a quaternion (w, x, y, z), Euler angles,
/// roll-pitch-yaw, a rotation vector, a direction-cosine matrix (9 values, row by row) or an
/// axis-angle (x, y, z, angle). `unit` is that of its angles (a quaternion or a matrix has none).
struct Orientation {
    Representation representation = Representation::Quaternion;
    std::vector<double> values;
    AngleUnit unit = AngleUnit::Radian;
    /// The representation was not given: the values are in the session's (`orientation NAME`),
    /// as a typed shell line's are; `representation` is then not read.
    bool session_representation = false;

    static Orientation quaternion(double w, double x, double y, double z) {
        return {Representation::Quaternion, {w, x, y, z}, AngleUnit::Radian};
    }
    static Orientation of(Representation rep, std::vector<double> values,
                          AngleUnit unit = AngleUnit::Radian) {
        return {rep, std::move(values), unit};
    }
    /// Values in the representation of the session that takes the pose.
    static Orientation inSessionRepresentation(std::vector<double> values,
                                               AngleUnit unit = AngleUnit::Radian) {
        return {Representation::Quaternion, std::move(values), unit, true};
    }
};

struct Pose {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, base frame
    std::optional<Orientation> orientation;              ///< none: a point

    static Pose point(const Eigen::Vector3d& p) { return {p, std::nullopt}; }
    static Pose point(double x, double y, double z) { return point(Eigen::Vector3d(x, y, z)); }
    static Pose with(const Eigen::Vector3d& p, Orientation o) { return {p, std::move(o)}; }
};

}  // namespace osclab
