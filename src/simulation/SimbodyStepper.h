#pragma once
// Simbody's integrators (Runge-Kutta-Merson, RK3, RK2, explicit Euler, semi-explicit Euler 2,
// Verlet, CPodes) behind the Stepper interface. It does what SimTK::TimeStepper does for a
// system without event handlers: Integrator::stepTo(horizon, t) until t is reached (t is the
// limit the integrator never steps past, so nothing is interpolated), and after a change of the
// discrete state
// Integrator::reinitialize at the stage the change invalidates.

#include <memory>

#include "simulation/Stepper.h"

namespace osclab {

class SimbodyStepper : public Stepper {
  public:
    /// Takes the integrator made for `system`.
    explicit SimbodyStepper(std::unique_ptr<SimTK::Integrator> integrator);

    std::string unsupported(const StepperConditions&) const override { return {}; }
    void initialize(const SimTK::State& state) override;
    void advanceTo(double t, double horizon) override;
    const SimTK::State& state() const override { return integrator_->getState(); }
    SimTK::State& updState() override { return integrator_->updAdvancedState(); }
    /// Reinitializes at Stage::Dynamics: the held command is a Dynamics-stage discrete variable.
    void restart() override;
    IntegratorStatistics statistics() const override;

  private:
    std::unique_ptr<SimTK::Integrator> integrator_;
};

}  // namespace osclab
