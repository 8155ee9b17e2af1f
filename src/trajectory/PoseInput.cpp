#include "trajectory/PoseInput.h"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

namespace osclab {

Representation planningRepresentation(Representation rep) {
    return rep == Representation::AxisAngle ? Representation::Quaternion : rep;
}

TypedPose parseTypedPose(Representation rep, const std::vector<double>& values, bool degrees) {
    const int k = parameterCount(rep);
    const std::string name = representationName(rep);
    if (static_cast<int>(values.size()) != 3 + k) {
        std::ostringstream msg;
        msg << "a " << name << " pose is x y z and " << k << " orientation values (" << 3 + k
            << " numbers), got " << values.size();
        throw PoseInputError(msg.str());
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (!std::isfinite(values[i])) {
            std::ostringstream msg;
            msg << "value " << i + 1 << " is not a finite number";
            throw PoseInputError(msg.str());
        }
    }
    TypedPose out;
    out.p = Eigen::Vector3d(values[0], values[1], values[2]);
    OrientationParams theta(k);
    for (int i = 0; i < k; ++i) theta[i] = values[3 + i];
    const double to_rad = degrees ? M_PI / 180.0 : 1.0;

    switch (rep) {
        case Representation::Quaternion: {
            const double n = theta.norm();
            if (std::abs(n - 1.0) > 0.05) {
                std::ostringstream msg;
                msg << "quaternion has length " << n << "; a unit quaternion (within 5%) is needed";
                throw PoseInputError(msg.str());
            }
            if (std::abs(n - 1.0) > 1e-9) {
                std::ostringstream msg;
                msg.precision(12);
                msg << "the quaternion's length is " << n
                    << ", not 1: it was scaled to unit length";
                out.warnings.push_back(msg.str());
            }
            theta /= n;
            break;
        }
        case Representation::DirectionCosines: {
            Eigen::Matrix3d M;
            M << theta[0], theta[1], theta[2], theta[3], theta[4], theta[5], theta[6], theta[7],
                theta[8];
            const double err = (M.transpose() * M - Eigen::Matrix3d::Identity()).norm();
            if (err > 1e-3 || M.determinant() <= 0) {
                std::ostringstream msg;
                msg << "the 9 values are not a rotation matrix (|RᵀR − 1| = " << err
                    << ", det = " << M.determinant() << ")";
                throw PoseInputError(msg.str());
            }
            theta = toParameters(rep, orthonormalize(M));
            break;
        }
        case Representation::AxisAngle: {
            // Scaled by its largest component first: an axis of 1e300 has a direction too.
            const double scale = theta.head<3>().cwiseAbs().maxCoeff();
            if (!(scale > 0)) throw PoseInputError("the rotation axis is zero");
            theta.head<3>() /= scale;
            theta.head<3>().normalize();
            theta[3] *= to_rad;
            break;
        }
        default:
            theta *= to_rad;
            break;
    }
    out.R = toRotation(rep, theta);
    out.representation = planningRepresentation(rep);
    const OrientationParams planned =
        rep == Representation::AxisAngle ? toParameters(out.representation, out.R) : theta;
    out.x.resize(3 + planned.size());
    out.x.head<3>() = out.p;
    out.x.tail(planned.size()) = planned;
    return out;
}

}  // namespace osclab
