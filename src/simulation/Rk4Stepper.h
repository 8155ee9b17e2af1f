#pragma once
// The `rk4` integrator: the classical fourth-order Runge-Kutta method with one fixed step per
// servo period, aligned to the ticks, on the plant's joint-space dynamics
//   q̈ = M(q)⁻¹ (Γ − b(q, q̇) − G(q)),   Ẇ = Γ·q̇,
// with M (including M_add), b and G from osclab's SerialChainDynamics (OperationalSpace.h, from
// (q, q̇) alone; they agree with Simbody's forward dynamics of the plant to 1e-12, tested) and Γ
// the torque the actuator applies over the period (the held, clamped servo torque). Simbody's
// State stays the record: after every step q, q̇, W and W_f are written back into it, so every
// query, gather and diagnostic reads it as with the other integrators (W_f stays as it was).
//
// Why: at a 1 kHz zero-order-hold servo the dynamics within a period are smooth, and one RK4
// step per period is accurate to ~1e-14 at 4 evaluations, each far cheaper than a Simbody
// realization (docs/performance.md). What it does not do: joint-limit stops and friction (both
// refused by Simulation with this integrator: the stops are not smooth and the smoothed Coulomb
// friction is too stiff for a 1 ms step) and error control (the step is the servo period).

#include "simulation/JointAcceleration.h"
#include "simulation/Stepper.h"

namespace osclab {

class Rk4Stepper : public Stepper {
  public:
    /// `sampled` (may be null) gives the servo's model at the start of a step (its first stage).
    explicit Rk4Stepper(const Plant& plant, const SampledModel* sampled = nullptr);

    /// A sampled servo, no joint-limit stops and no friction.
    std::string unsupported(const StepperConditions& c) const override;
    bool realizesState() const override { return false; }
    /// Its step is the servo period; a step of roundoff length is not taken.
    double timeResolution() const override { return 1e-12; }
    void initialize(const SimTK::State& state) override { state_ = state; }
    bool alignsToTicks() const override { return true; }
    /// One step of h = t − time() to t (the horizon is not used).
    void advanceTo(double t, double horizon) override;
    const SimTK::State& state() const override { return state_; }
    SimTK::State& updState() override { return state_; }
    void restart() override {}
    IntegratorStatistics statistics() const override;

    /// Advances `state` by h (s) with its held torque; counts 1 step and 4 evaluations. When
    /// `at_start` holds M, b and G at the state's (q, q̇) (the servo's model of this tick) the
    /// first stage uses them. Throws std::runtime_error when M is not positive definite or the
    /// state turns non-finite.
    void step(SimTK::State& state, double h, const OpSpaceData* at_start = nullptr);
    long steps() const { return steps_; }
    long evaluations() const { return 4 * steps_; }

  private:
    const Plant& plant_;
    const SampledModel* sampled_;
    SimTK::State state_;
    JointAcceleration acceleration_;
    HeldJointState held_;  // q, q̇, Γ and W at the step's start; q, q̇ advanced in place
    Eigen::VectorXd qs_, vs_;
    Eigen::VectorXd kq_[4], kv_[4];
    long steps_ = 0;
};

}  // namespace osclab
