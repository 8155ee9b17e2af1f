#include "simulation/SimbodyStepper.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace osclab {

using SimTK::Integrator;

namespace {

// The mean internal step below which the steps have collapsed: no motion of an arm needs steps
// of 10 ns (the stiffest model effect, joint-limit stops at 1e9 N·m/rad on a wrist, needs about
// 10 µs), but a diverging or absurdly stiff one drives them there: a simulated second would then
// take 1e8 steps, hours of wall time.
constexpr double kCollapsedStep = 1e-8;  // s

std::string seconds(double t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", t);
    return buf;
}

// Simbody's exception text in one line: "Error detected by Simbody method M(): what. (Required
// condition 'c' was not met.)" becomes "what".
std::string oneLine(const std::string& what) {
    std::string s;
    for (char c : what) {
        const char d = (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
        if (d == ' ' && (s.empty() || s.back() == ' ')) continue;
        s += d;
    }
    const std::string tag = "(): ";
    if (s.rfind("Error detected by Simbody method ", 0) == 0 && s.find(tag) != std::string::npos)
        s = s.substr(s.find(tag) + tag.size());
    const std::size_t cond = s.find(" (Required condition");
    if (cond != std::string::npos) s = s.substr(0, cond);
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

}  // namespace

SimbodyStepper::SimbodyStepper(std::unique_ptr<Integrator> integrator)
    : integrator_(std::move(integrator)) {
    if (!integrator_)
        throw std::invalid_argument("SimbodyStepper: expected an integrator, got null");
    // stepTo returns every kWatchSteps internal steps, so that the watch (an interrupt, a
    // divergence) and the step-collapse test run inside a long interval too.
    integrator_->setInternalStepLimit(kWatchSteps);
}

void SimbodyStepper::initialize(const SimTK::State& state) { integrator_->initialize(state); }

void SimbodyStepper::advanceTo(double t, double horizon) {
    try {
        for (;;) {
            const double t0 = integrator_->getTime();
            switch (integrator_->stepTo(std::max(horizon, t), t)) {
                case Integrator::ReachedReportTime:
                case Integrator::ReachedScheduledEvent:
                    if (integrator_->getTime() >= t) return;
                    break;
                case Integrator::ReachedStepLimit: {
                    const double mean = (integrator_->getTime() - t0) / kWatchSteps;
                    if (mean < kCollapsedStep) {
                        throw DivergenceError(
                            "the integrator's steps collapsed to " + seconds(mean) +
                            " s on average over " + std::to_string(kWatchSteps) +
                            " steps at t = " + seconds(integrator_->getTime()) +
                            " s (the motion diverges or is too stiff to integrate)");
                    }
                    watch(integrator_->getState());
                    break;
                }
                case Integrator::StartOfContinuousInterval:
                case Integrator::TimeHasAdvanced:
                    break;  // keep stepping
                default:
                    throw SimulationError("Simbody's integrator stopped at t = " +
                                          std::to_string(integrator_->getTime()) +
                                          " before reaching " + std::to_string(t));
            }
        }
    } catch (const SimulationError&) {  // ControllerError among them
        throw;
    } catch (const SimulationInterrupted&) {
        throw;
    } catch (const std::exception& e) {
        throw SimulationError(oneLine(e.what()));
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
