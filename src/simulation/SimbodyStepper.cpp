#include "simulation/SimbodyStepper.h"

#include <algorithm>
#include <string>

namespace osclab {

using SimTK::Integrator;

SimbodyStepper::SimbodyStepper(std::unique_ptr<Integrator> integrator)
    : integrator_(std::move(integrator)) {
    if (!integrator_)
        throw std::invalid_argument("SimbodyStepper: expected an integrator, got null");
}

void SimbodyStepper::initialize(const SimTK::State& state) { integrator_->initialize(state); }

void SimbodyStepper::advanceTo(double t, double horizon) {
    try {
        for (;;) {
            switch (integrator_->stepTo(std::max(horizon, t), t)) {
                case Integrator::ReachedReportTime:
                case Integrator::ReachedScheduledEvent:
                    if (integrator_->getTime() >= t) return;
                    break;
                case Integrator::StartOfContinuousInterval:
                case Integrator::ReachedStepLimit:
                case Integrator::TimeHasAdvanced:
                    break;  // keep stepping
                default:
                    throw SimulationError("Simbody's integrator stopped at t = " +
                                          std::to_string(integrator_->getTime()) +
                                          " before reaching " + std::to_string(t));
            }
        }
    } catch (const SimulationError&) {
        throw;
    } catch (const std::exception& e) {
        throw SimulationError(e.what());
    }
}

void SimbodyStepper::restart() { integrator_->reinitialize(SimTK::Stage::Dynamics, false); }

IntegratorStatistics SimbodyStepper::statistics() const {
    IntegratorStatistics st;
    st.steps = integrator_->getNumStepsTaken();
    st.evaluations = integrator_->getNumRealizations();
    st.error_test_failures = integrator_->getNumErrorTestFailures();
    return st;
}

}  // namespace osclab
