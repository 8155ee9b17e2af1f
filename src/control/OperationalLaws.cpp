#include "control/OperationalLaws.h"

#include <stdexcept>

namespace osclab {

Vector6d poseError(Representation rep, const OperationalVector& x, const OperationalVector& x_d) {
    const int k = parameterCount(rep);
    if (x.size() != 3 + k || x_d.size() != 3 + k) {
        throw std::invalid_argument("poseError: x and x_d must have 3 + " + std::to_string(k) +
                                    " entries for " + representationName(rep));
    }
    Vector6d e;
    e.head<3>() = x.head<3>() - x_d.head<3>();
    e.tail<3>() = labOrientationError(rep, x.tail(k), x_d.tail(k));
    return e;
}

Vector6d pdForce(Representation rep, const OperationalVector& x, const Vector6d& twist,
                 const OperationalVector& x_d, const Vector6d& twist_d, const Vector6d& accel_ff,
                 const Gains& gains) {
    return -gains.kp * poseError(rep, x, x_d) - gains.kv * (twist - twist_d) + accel_ff;
}

SaturatedGoto velocitySaturation(Representation rep, const OperationalVector& x,
                                 const Vector6d& twist, const OperationalVector& x_d,
                                 const Gains& gains, double vmax, double wmax) {
    if (!(gains.kv > 0) || !(vmax > 0) || !(wmax > 0)) {
        throw std::invalid_argument("velocitySaturation: expected kv, vmax and wmax > 0, got " +
                                    std::to_string(gains.kv) + ", " + std::to_string(vmax) + ", " +
                                    std::to_string(wmax));
    }
    SaturatedGoto out;
    out.twist_d = -(gains.kp / gains.kv) * poseError(rep, x, x_d);
    const double v = out.twist_d.head<3>().norm();
    if (v > vmax) {
        out.twist_d.head<3>() *= vmax / v;
        out.linear_saturated = true;
    }
    const double w = out.twist_d.tail<3>().norm();
    if (w > wmax) {
        out.twist_d.tail<3>() *= wmax / w;
        out.angular_saturated = true;
    }
    out.force = -gains.kv * (twist - out.twist_d);
    return out;
}

}  // namespace osclab
