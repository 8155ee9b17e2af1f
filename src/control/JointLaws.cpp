// The lab's joint-space laws on the public controller interface (JointLaws.h).
#include "control/JointLaws.h"

#include <utility>

namespace osclab {

namespace {

// Γ = M Γ′ + b + G (dynamic) or Γ′ + G, Γ′ in `g`, into out.tau.
void applyJointLaw(const ControllerInput& in, bool dynamic, const Eigen::VectorXd& g,
                   ControllerOutput& out) {
    out.fallback = false;
    if (!dynamic) {
        out.tau = g + in.G();
        return;
    }
    out.tau.noalias() = in.M() * g;
    out.tau += in.b() + in.G();
}

}  // namespace

JointHoldLaw::JointHoldLaw(Eigen::VectorXd q_d, bool dynamic, const Gains& gains)
    : q_d_(std::move(q_d)), dynamic_(dynamic), gains_(gains) {}

void JointHoldLaw::torques(const ControllerInput& in, ControllerOutput& out) const {
    Eigen::VectorXd& g = out.scratch.v0;
    Eigen::VectorXd& dq_d = out.scratch.v1;
    dq_d.setZero(q_d_.size());  // a hold's q̇_d (scratch: written before it is read)
    g = -gains_.kp * (in.q() - q_d_) - gains_.kv * (in.dq() - dq_d);
    applyJointLaw(in, dynamic_, g, out);
}

bool JointHoldLaw::desired(double, DesiredMotion& d) const {
    d.operational = false;
    d.q = q_d_;
    d.dq = Eigen::VectorXd::Zero(q_d_.size());
    return true;
}

JointGotoLaw::JointGotoLaw(Eigen::VectorXd q_d, bool dynamic, const Gains& gains, double dqmax)
    : q_d_(std::move(q_d)), dynamic_(dynamic), gains_(gains), dqmax_(dqmax) {}

void JointGotoLaw::torques(const ControllerInput& in, ControllerOutput& out) const {
    Eigen::VectorXd& dq_d = out.scratch.v1;
    Eigen::VectorXd& g = out.scratch.v0;
    dq_d = -(gains_.kp / gains_.kv) * (in.q() - q_d_);
    const double peak = dq_d.cwiseAbs().maxCoeff();
    if (peak > dqmax_) dq_d *= dqmax_ / peak;
    g = -gains_.kv * (in.dq() - dq_d);
    applyJointLaw(in, dynamic_, g, out);
}

bool JointGotoLaw::desired(double, DesiredMotion& d) const {
    d.operational = false;
    d.q = q_d_;
    d.dq = Eigen::VectorXd::Zero(q_d_.size());
    return true;
}

JointTrackLaw::JointTrackLaw(JointSpline spline, bool dynamic, const Gains& gains, bool feedforward)
    : spline_(std::move(spline)), dynamic_(dynamic), gains_(gains), feedforward_(feedforward) {}

void JointTrackLaw::torques(const ControllerInput& in, ControllerOutput& out) const {
    JointSpline::Sample& s = out.scratch.joint;
    spline_.evaluate(in.t(), s);
    Eigen::VectorXd& g = out.scratch.v0;
    g = -gains_.kp * (in.q() - s.q) - gains_.kv * (in.dq() - s.dq);
    if (feedforward_) g += s.ddq;
    applyJointLaw(in, dynamic_, g, out);
}

bool JointTrackLaw::desired(double t, DesiredMotion& d) const {
    JointSpline::Sample s;
    spline_.evaluate(t, s);
    d.operational = false;
    d.q = s.q;
    d.dq = s.dq;
    d.end_time = spline_.endTime();
    return true;
}

}  // namespace osclab
