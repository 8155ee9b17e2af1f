#pragma once
// Poses typed by a person: x y z followed by the orientation parameters of a representation, with
// angles in degrees. Checked and converted once, here, to SI units and radians.

#include <stdexcept>
#include <string>
#include <vector>

#include "trajectory/Orientation.h"

namespace osclab {

/// A typed pose that cannot be used; what() is one line saying what is wrong.
class PoseInputError : public std::invalid_argument {
  public:
    using std::invalid_argument::invalid_argument;
};

struct TypedPose {
    Representation representation;  ///< the representation to plan in (axis-angle → quaternion)
    OperationalVector x;            ///< [p; θ] in SI units and radians
    Eigen::Vector3d p;
    Eigen::Matrix3d R;
    std::vector<std::string> warnings;  ///< e.g. a quaternion normalized
};

/// The representation poses typed in `rep` are planned in: axis-angle becomes a quaternion
/// (slerp); every other representation is kept.
Representation planningRepresentation(Representation rep);

/// Checks and converts the typed numbers: 3 + k values, all finite; angles (Euler angles,
/// roll-pitch-yaw, rotation vector, the angle of axis-angle) in degrees when `degrees`. A
/// quaternion must be within 5 % of unit length (then normalized, with a warning when it was not
/// unit to 1e-9); a matrix must be a rotation to 1e-3 in ‖RᵀR − 1‖ and have det > 0 (then
/// re-orthonormalized); an axis must be nonzero. Throws PoseInputError naming the problem.
TypedPose parseTypedPose(Representation rep, const std::vector<double>& values, bool degrees);

}  // namespace osclab
