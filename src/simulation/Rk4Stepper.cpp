#include "simulation/Rk4Stepper.h"

#include <cassert>
#include <stdexcept>
#include <string>

namespace osclab {

Rk4Stepper::Rk4Stepper(const Plant& plant, const SampledModel* sampled)
    : plant_(plant),
      sampled_(sampled),
      acceleration_(plant),
      q_(plant.dof()),
      dq_(plant.dof()),
      tau_(plant.dof()),
      qs_(plant.dof()),
      vs_(plant.dof()) {
    for (int k = 0; k < 4; ++k) {
        kq_[k].resize(plant.dof());
        kv_[k].resize(plant.dof());
    }
}

std::string Rk4Stepper::unsupported(const StepperConditions& c) const {
    if (!c.sampled) {
        return "integrator rk4 steps once per servo period: it needs a sampled servo (servo HZ), "
               "not continuous control";
    }
    if (c.joint_limits) {
        return "integrator rk4 does not model the joint-limit stops: turn jlimit off or use rkm";
    }
    if (c.friction) {
        return "integrator rk4 does not model friction (its smoothed Coulomb term is too stiff for "
               "one step per servo period): turn friction off or use rkm";
    }
    if (c.contact) {
        return "integrator rk4 does not model contact (a scene is loaded): use rkm or cvode-bdf, "
               "or scene none";
    }
    return {};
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
    plant_.q(state, q_);
    const SimTK::Vector& u = state.getU();
    for (int i = 0; i < plant_.dof(); ++i) dq_[i] = u[i];
    plant_.appliedTorque(state, tau_);  // the held torque, clamped when the limits are on
    // Simulation refuses them with this stepper (unsupported()): friction and the stops are not
    // modelled here.
    assert(!plant_.frictionEnabled(state) && !plant_.jointLimitsEnabled(state));
    const double W = plant_.actuatorWork(state);

    kq_[0] = dq_;
    if (at_start) {
        acceleration_.solve(*at_start, tau_, kv_[0], "rk4");
    } else {
        acceleration_(q_, dq_, tau_, kv_[0], "rk4");
    }
    for (int k = 1; k < 4; ++k) {
        const double c = k == 3 ? h : 0.5 * h;
        qs_ = q_ + c * kq_[k - 1];
        vs_ = dq_ + c * kv_[k - 1];
        kq_[k] = vs_;
        acceleration_(qs_, vs_, tau_, kv_[k], "rk4");
    }
    // Ẇ = Γ·q̇ at each stage, with the stage's velocity kq_[k].
    double dW = 0;
    const double weight[4] = {1, 2, 2, 1};
    for (int k = 0; k < 4; ++k) dW += weight[k] * tau_.dot(kq_[k]);
    q_ += h / 6 * (kq_[0] + 2 * kq_[1] + 2 * kq_[2] + kq_[3]);
    dq_ += h / 6 * (kv_[0] + 2 * kv_[1] + 2 * kv_[2] + kv_[3]);
    if (!q_.allFinite() || !dq_.allFinite()) {
        throw std::runtime_error(
            "rk4: the state became non-finite (the step is too long for "
            "this motion: raise the servo rate or use rkm)");
    }
    plant_.setJointState(state, q_, dq_);
    plant_.setEnergyFlow(state, W + h / 6 * dW, plant_.frictionWork(state));
    state.setTime(state.getTime() + h);
    ++steps_;
}

}  // namespace osclab
