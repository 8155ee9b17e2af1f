#pragma once
// The `dopri5` integrator: Dormand and Prince's embedded Runge-Kutta pair of orders 5 and 4
// (RK5(4)7FSAL, the method of MATLAB's ode45; Hairer, Nørsett and Wanner, Solving Ordinary
// Differential Equations I, II.5), with error control, on the plant's joint-space dynamics
//   q̈ = M(q)⁻¹ (Γ − b(q, q̇) − G(q)),   Ẇ = Γ·q̇
// (JointAcceleration.h: osclab's own M, b and G from (q, q̇), no Simbody realization) under the
// held servo torque Γ. Simbody's State stays the record: q, q̇ and W are written back into it at
// the end of every advance, as rk4 does.
//
// Error control: a step of h from y₀ to y₁ is accepted when
//   err = √( (1/2n) Σᵢ (eᵢ / (a·(1 + max(|y₀ᵢ|, |y₁ᵢ|))))² ) ≤ 1
// over the 2n components of (q, q̇) (rad, rad/s), with e the difference of the two orders'
// solutions and a the accuracy setting: a relative error above one unit, an absolute one below
// (Hairer's rule with atol = rtol = a). W is a quadrature that feeds nothing back and takes no
// part in the test. The next step is h·min(10, max(0.2, 0.9·err^(−1/5))) (no growth after a
// rejection), capped by the servo tick: under a 1 kHz zero-order-hold servo at the studies'
// accuracies it takes one step per tick, six evaluations, the first stage being the servo's own
// model of the tick and the last, at the end, the first of the next step within a tick (FSAL).
//
// What it does not do, like rk4: continuous control (the law is not evaluated in the stages),
// joint-limit stops, friction and contact (none is in the joint-space dynamics).

#include "simulation/JointAcceleration.h"
#include "simulation/Stepper.h"

namespace osclab {

class Dopri5Stepper : public Stepper {
  public:
    /// `sampled` (may be null) gives the servo's model at the start of a tick (the first stage).
    /// 0 < accuracy < 1 (makeStepper checks it).
    Dopri5Stepper(const Plant& plant, double accuracy, const SampledModel* sampled = nullptr);

    /// A sampled servo, no joint-limit stops, no friction, no contact.
    std::string unsupported(const StepperConditions& c) const override;
    bool realizesState() const override { return false; }
    void initialize(const SimTK::State& state) override;
    /// Error-controlled steps to exactly t; the watch is called every kWatchSteps steps. Throws
    /// std::runtime_error when the step size collapses, a step takes too much work, M is not
    /// positive definite or the state turns non-finite; state() is then the last accepted one.
    void advanceTo(double t, double horizon) override;
    const SimTK::State& state() const override { return state_; }
    SimTK::State& updState() override { return state_; }
    /// The held torque changed at a servo tick: the end-of-step stage no longer applies.
    void restart() override { fsal_ = false; }
    /// Its last stage is at the state it reached: the servo's model of the tick.
    OpSpaceData* modelAt(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) override {
        return acceleration_.modelAt(q, dq);
    }
    IntegratorStatistics statistics() const override;

    double accuracy() const { return accuracy_; }
    /// The step the next advance starts with (s).
    double predictedStep() const { return h_; }

  private:
    // One attempted step of h from y_ (q, q̇, W) into the trial (q1_, dq1_, W1_), its error
    // norm returned; k_[0] holds f at the start.
    double attempt(double h);
    double errorNorm() const;
    void writeBack(double t);

    const Plant& plant_;
    double accuracy_;
    const SampledModel* sampled_;
    SimTK::State state_;
    JointAcceleration acceleration_;
    HeldJointState y_;  // the accepted state (q, q̇, W) and the held torque
    Eigen::VectorXd q1_, dq1_, qs_, vs_, eq_, ev_;
    Eigen::VectorXd kq_[7], kv_[7];
    double W1_ = 0;
    double h_ = 0;       // the next step's size (0: not yet known)
    bool fsal_ = false;  // kq_[0], kv_[0] hold f at y_ under its torque
    long steps_ = 0, rejected_ = 0, reused_ = 0;
};

}  // namespace osclab
