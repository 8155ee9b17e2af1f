// The lab's operational-space laws on the public controller interface (PoseLaws.h).
#include "control/PoseLaws.h"

#include <stdexcept>
#include <utility>

namespace osclab {

namespace {

void checkPose(const char* who, const OperationalVector& x, Representation rep) {
    if (x.size() != 3 + parameterCount(rep)) {
        throw std::invalid_argument(std::string(who) + ": a " + representationName(rep) +
                                    " pose has " + std::to_string(3 + parameterCount(rep)) +
                                    " entries, got " + std::to_string(x.size()));
    }
}

}  // namespace

OperationalLaw::OperationalLaw(bool dynamic, Representation representation, const Gains& gains)
    : dynamic_(dynamic), representation_(representation), gains_(gains) {}

void OperationalLaw::torques(const ControllerInput& in, ControllerOutput& out) const {
    applyForce(in, force(in), out);
}

void OperationalLaw::applyForce(const ControllerInput& in, const Vector6d& F,
                                ControllerOutput& out) const {
    if (dynamic_) {
        out.fallback = in.opDynamics(F, out.tau);
        return;
    }
    out.fallback = false;
    out.tau.noalias() = in.J().transpose() * F;
    out.tau += in.G();
}

bool OperationalLaw::operationalForce(const ControllerInput& in, Vector6d& F) const {
    F = force(in);
    return true;
}

OperationalVector OperationalLaw::pose(const ControllerInput& in,
                                       const OperationalVector& goal) const {
    const int k = parameterCount(representation_);
    const OrientationParams reference = goal.tail(k);
    const OrientationParams theta = toParameters(representation_, in.rotation(), &reference);
    OperationalVector x(3 + theta.size());
    x.head<3>() = in.position();
    x.tail(theta.size()) = theta;
    return x;
}

OperationalHoldLaw::OperationalHoldLaw(OperationalVector x_d, bool dynamic,
                                       Representation representation, const Gains& gains)
    : OperationalLaw(dynamic, representation, gains), x_d_(std::move(x_d)) {
    checkPose("hold", x_d_, representation);
}

Vector6d OperationalHoldLaw::force(const ControllerInput& in) const {
    return pdForce(representation(), pose(in, x_d_), in.twist(), x_d_, Vector6d::Zero(),
                   Vector6d::Zero(), gains());
}

bool OperationalHoldLaw::desired(double, DesiredMotion& d) const {
    d.operational = true;
    d.x = x_d_;
    return true;
}

OperationalGotoLaw::OperationalGotoLaw(OperationalVector x_d, bool dynamic,
                                       Representation representation, const Gains& gains,
                                       double vmax, double wmax)
    : OperationalLaw(dynamic, representation, gains),
      x_d_(std::move(x_d)),
      vmax_(vmax),
      wmax_(wmax) {
    checkPose("goto", x_d_, representation);
}

Vector6d OperationalGotoLaw::force(const ControllerInput& in) const {
    return velocitySaturation(representation(), pose(in, x_d_), in.twist(), x_d_, gains(), vmax_,
                              wmax_)
        .force;
}

bool OperationalGotoLaw::desired(double, DesiredMotion& d) const {
    d.operational = true;
    d.x = x_d_;
    return true;
}

OperationalTrackLaw::OperationalTrackLaw(OperationalSpline spline, bool dynamic, const Gains& gains,
                                         bool feedforward)
    : OperationalLaw(dynamic, spline.representation(), gains),
      spline_(std::move(spline)),
      feedforward_(feedforward) {}

Vector6d OperationalTrackLaw::force(const ControllerInput& in) const {
    const OperationalSample s = spline_.evaluate(in.t());
    Vector6d ff = Vector6d::Zero();
    if (feedforward_) ff << s.accel, s.alpha;
    return pdForce(representation(), pose(in, s.x), in.twist(), s.x, s.twist, ff, gains());
}

bool OperationalTrackLaw::desired(double t, DesiredMotion& d) const {
    const OperationalSample s = spline_.evaluate(t);
    d.operational = true;
    d.x = s.x;
    d.twist = s.twist;
    d.end_time = spline_.endTime();
    return true;
}

}  // namespace osclab
