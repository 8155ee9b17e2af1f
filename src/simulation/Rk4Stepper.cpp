#include "simulation/Rk4Stepper.h"

#include <cassert>
#include <stdexcept>
#include <string>

namespace osclab {

Rk4Stepper::Rk4Stepper(const Plant& plant, const SampledModel* sampled)
    : plant_(plant),
      sampled_(sampled),
      acceleration_(plant),
      held_(plant.dof()),
      qs_(plant.dof()),
      vs_(plant.dof()) {
    for (int k = 0; k < 4; ++k) {
        kq_[k].resize(plant.dof());
        kv_[k].resize(plant.dof());
    }
}

std::string Rk4Stepper::unsupported(const StepperConditions& c) const {
    return refusedByJointSpaceDynamics(
        "rk4", c, "steps once per servo period",
        " (its smoothed Coulomb term is too stiff for one step per servo period)");
}

void Rk4Stepper::advanceTo(double t, double) {
    const double t0 = state_.getTime();
    if (!(t > t0)) {
        throw std::invalid_argument("Rk4Stepper::advanceTo: expected t > " + std::to_string(t0) +
                                    ", got " + std::to_string(t));
    }
    step(state_, t - t0, sampled_ ? sampled_->modelAt(state_) : nullptr);
}

IntegratorStatistics Rk4Stepper::statistics() const {
    IntegratorStatistics st;
    st.steps = steps();
    st.evaluations = evaluations();
    return st;
}

void Rk4Stepper::step(SimTK::State& state, double h, const OpSpaceData* at_start) {
    held_.load(plant_, state);
    // Simulation refuses them with this stepper (unsupported()): friction and the stops are not
    // modelled here.
    assert(!plant_.frictionEnabled(state) && !plant_.jointLimitsEnabled(state));
    Eigen::VectorXd& q = held_.q;
    Eigen::VectorXd& dq = held_.dq;
    const Eigen::VectorXd& tau = held_.tau;

    kq_[0] = dq;
    if (at_start) {
        acceleration_.solve(*at_start, tau, kv_[0], "rk4");
    } else {
        acceleration_(q, dq, tau, kv_[0], "rk4");
    }
    for (int k = 1; k < 4; ++k) {
        const double c = k == 3 ? h : 0.5 * h;
        qs_ = q + c * kq_[k - 1];
        vs_ = dq + c * kv_[k - 1];
        kq_[k] = vs_;
        acceleration_(qs_, vs_, tau, kv_[k], "rk4");
    }
    // Ẇ = Γ·q̇ at each stage, with the stage's velocity kq_[k].
    double dW = 0;
    const double weight[4] = {1, 2, 2, 1};
    for (int k = 0; k < 4; ++k) dW += weight[k] * tau.dot(kq_[k]);
    q += h / 6 * (kq_[0] + 2 * kq_[1] + 2 * kq_[2] + kq_[3]);
    dq += h / 6 * (kv_[0] + 2 * kv_[1] + 2 * kv_[2] + kv_[3]);
    if (!q.allFinite() || !dq.allFinite()) {
        throw std::runtime_error(
            "rk4: the state became non-finite (the step is too long for "
            "this motion: raise the servo rate or use rkm)");
    }
    storeJointState(plant_, q, dq, held_.W + h / 6 * dW, state.getTime() + h, state);
    ++steps_;
}

}  // namespace osclab
