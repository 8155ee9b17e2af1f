#include "simulation/Simulation.h"

#include <cmath>
#include <sstream>

#include "simulation/CvodeStepper.h"
#include "simulation/Rk4Stepper.h"

namespace osclab {

using namespace SimTK;

const std::vector<std::string>& integratorNames() {
    static const std::vector<std::string> names = {
        "rkm",        "rk3",          "rk2",       "euler",       "semi-euler2", "verlet",
        "cpodes-bdf", "cpodes-adams", "cvode-bdf", "cvode-adams", "rk4"};
    return names;
}

void requireRk4Conditions(bool sampled, bool joint_limits, bool friction) {
    if (!sampled) {
        throw std::invalid_argument(
            "integrator rk4 steps once per servo period: it needs a sampled servo (servo HZ), "
            "not continuous control");
    }
    if (joint_limits) {
        throw std::invalid_argument(
            "integrator rk4 does not model the joint-limit stops: turn jlimit off or use rkm");
    }
    if (friction) {
        throw std::invalid_argument(
            "integrator rk4 does not model friction (its smoothed Coulomb term is too stiff for "
            "one step per servo period): turn friction off or use rkm");
    }
}

double cvodeTolerance(double accuracy, int ny) {
    return accuracy / std::sqrt(static_cast<double>(std::max(ny, 1)));
}

namespace {

std::unique_ptr<Integrator> makeIntegrator(const System& system, const std::string& name,
                                           double accuracy) {
    if (!(accuracy > 0) || !std::isfinite(accuracy)) {
        throw std::invalid_argument("integrator accuracy must be positive, got " +
                                    std::to_string(accuracy));
    }
    std::unique_ptr<Integrator> integ;
    if (name == "rkm")
        integ = std::make_unique<RungeKuttaMersonIntegrator>(system);
    else if (name == "rk3")
        integ = std::make_unique<RungeKutta3Integrator>(system);
    else if (name == "rk2")
        integ = std::make_unique<RungeKutta2Integrator>(system);
    else if (name == "euler")
        integ = std::make_unique<ExplicitEulerIntegrator>(system);
    else if (name == "semi-euler2")
        integ = std::make_unique<SemiExplicitEuler2Integrator>(system);
    else if (name == "verlet")
        integ = std::make_unique<VerletIntegrator>(system);
    else if (name == "cpodes-bdf")
        integ = std::make_unique<CPodesIntegrator>(system, CPodes::BDF, CPodes::Newton);
    else if (name == "cpodes-adams")
        integ = std::make_unique<CPodesIntegrator>(system, CPodes::Adams, CPodes::Functional);
    else if (name == "cvode-bdf" || name == "cvode-adams" || name == "rk4")
        return nullptr;  // CvodeStepper or Rk4Stepper, made by the caller
    else {
        std::string list;
        for (const std::string& n : integratorNames()) list += (list.empty() ? "" : ", ") + n;
        throw std::invalid_argument("unknown integrator '" + name + "' (expected one of: " + list +
                                    ")");
    }
    integ->setAccuracy(accuracy);
    return integ;
}

}  // namespace

// Evaluates the active controller at a state: the model quantities (fast path), the singularity
// report, then the law. Serves both the servo ticks and the continuous mode.
class Simulation::Servo : public TorqueSource {
  public:
    Servo(const Plant& plant, const ControlParameters& params)
        : plant_(plant),
          data_(plant),
          q_(plant.dof()),
          dq_(plant.dof()),
          tau_(plant.dof()),
          controller_(makeFloat(plant.dof())),
          sbound_(params.sbound) {}

    void torque(const State& state, Eigen::VectorXd& tau) const override {
        plant_.q(state, q_);
        if (from_joint_state) {
            const SimTK::Vector& u = state.getU();
            for (int i = 0; i < plant_.dof(); ++i) dq_[i] = u[i];
            computeOperationalSpace(plant_, q_, dq_, data_);
        } else {
            computeOperationalSpace(plant_, state, data_);
        }
        // Only OpDynamics (dynamic operational modes) reads the singularity report; the SVD of J
        // is not spent on the others at every tick.
        const ControlMode mode = controller_->mode();
        const SingularityReport sing = isOperational(mode) && isDynamic(mode)
                                           ? computeSingularities(data_, sbound_)
                                           : SingularityReport{};
        const ControlInput in{state.getTime(), data_, q_, sing};
        controller_->torque(in, tau);
    }

    // One servo tick: the held torque from (t, state).
    void sample(State& state) {
        if (!from_joint_state) plant_.system().realize(state, Stage::Velocity);
        torque(state, tau_);
        sampled_time_ = state.getTime();
        if (plant_.torqueLimitsEnabled(state)) {
            int clamped = 0;
            plant_.clampToLimits(tau_, &clamped);
            if (clamped > 0) ++limit_ticks_;
        }
        plant_.setCommandedTorque(state, tau_);
    }

    void setController(std::unique_ptr<Controller> c, double sbound) {
        controller_ = std::move(c);
        sbound_ = sbound;
    }
    const Controller& controller() const { return *controller_; }
    long limitTicks() const { return limit_ticks_; }
    /// The model the last sample computed, when `state` is still the sampled one (rk4 reuses
    /// its M, b and G for its first stage); nullptr otherwise.
    const OpSpaceData* modelAt(const State& state) const {
        return from_joint_state && state.getTime() == sampled_time_ ? &data_ : nullptr;
    }
    bool sampled = true;
    /// The model from (q, q̇) without realizing the State (rk4, which steps the State itself).
    bool from_joint_state = false;

  private:
    const Plant& plant_;
    mutable OpSpaceData data_;
    mutable Eigen::VectorXd q_, dq_;  // scratch: no allocation per tick
    double sampled_time_ = -1e300;
    Eigen::VectorXd tau_;
    std::unique_ptr<Controller> controller_;
    double sbound_;
    long limit_ticks_ = 0;
};

class Simulation::ServoHandler : public PeriodicEventHandler {
  public:
    ServoHandler(Servo& servo, double interval) : PeriodicEventHandler(interval), servo_(servo) {}
    void handleEvent(State& state, Real, bool& shouldTerminate) const override {
        shouldTerminate = false;
        if (servo_.sampled) servo_.sample(state);
    }

  private:
    Servo& servo_;
};

Simulation::Simulation(RobotModel model, SimulationOptions options)
    : options_(std::move(options)),
      policy_(std::make_shared<LabFallbackPolicy>()),
      plant_(std::make_unique<Plant>(std::move(model))) {
    if (!(options_.servo_rate > 0) || !std::isfinite(options_.servo_rate)) {
        throw std::invalid_argument("servo rate must be positive");
    }
    servo_ = std::make_unique<Servo>(*plant_, params_);
    servo_->sampled = options_.sampled;
    handler_ = new ServoHandler(*servo_, 1.0 / options_.servo_rate);
    plant_->updSystem().addEventHandler(handler_);  // the system takes ownership
    applyServoInterval();
    state_ = plant_->makeState();
    if (!options_.sampled) plant_->setContinuousSource(servo_.get());
    integrator_ = makeIntegrator(plant_->system(), options_.integrator, options_.accuracy);
    if (options_.integrator == "rk4") {
        requireRk4Conditions(options_.sampled, false, false);
        rk4_ = std::make_unique<Rk4Stepper>(*plant_);
        servo_->from_joint_state = true;
    } else if (!integrator_) {
        const double tol = cvodeTolerance(options_.accuracy, state_.getNY());
        cvode_ = std::make_unique<CvodeStepper>(plant_->system(),
                                                options_.integrator == "cvode-bdf", tol, tol);
    }
    restartIntegrator();
}

Simulation::~Simulation() = default;

const State& Simulation::state() const {
    if (cvode_) return cvode_->state();
    if (rk4_) return state_;
    return stepper_ ? integrator_->getState() : state_;
}
double Simulation::time() const { return state().getTime(); }

void Simulation::restartIntegrator() {
    // From state_ (the caller took the integrator's state and changed it): recompute the held
    // torque and start the integrator over.
    servo_->sample(state_);
    if (cvode_) {
        cvode_->initialize(state_);
        return;
    }
    if (rk4_) return;  // it steps state_ itself
    stepper_ = std::make_unique<TimeStepper>(plant_->system(), *integrator_);
    stepper_->setReportAllSignificantStates(false);
    stepper_->initialize(state_);
}

void Simulation::setPolicy(std::shared_ptr<const OpDynamicsPolicy> policy) {
    if (!policy) throw std::invalid_argument("setPolicy: null policy");
    policy_ = std::move(policy);
}

void Simulation::setController(std::unique_ptr<Controller> controller) {
    if (!controller) throw std::invalid_argument("setController: null controller");
    state_ = state();
    servo_->setController(std::move(controller), params_.sbound);
    restartIntegrator();
}

const Controller& Simulation::controller() const { return servo_->controller(); }

void Simulation::setConfiguration(const Eigen::VectorXd& q) {
    if (q.size() != plant_->dof() || !q.allFinite()) {
        throw std::invalid_argument("setConfiguration: expected " + std::to_string(plant_->dof()) +
                                    " finite joint angles");
    }
    state_ = state();
    plant_->setJointState(state_, q, Eigen::VectorXd::Zero(plant_->dof()));
    restartIntegrator();
}

void Simulation::setIntegrator(const std::string& name, double accuracy) {
    auto integ = makeIntegrator(plant_->system(), name, accuracy);  // throws before changing
    std::unique_ptr<CvodeStepper> cvode;
    std::unique_ptr<Rk4Stepper> rk4;
    if (name == "rk4") {
        requireRk4Conditions(options_.sampled, plant_->jointLimitsEnabled(state()),
                             plant_->frictionEnabled(state()));
        rk4 = std::make_unique<Rk4Stepper>(*plant_);
    } else if (!integ) {
        const double tol = cvodeTolerance(accuracy, state().getNY());
        cvode = std::make_unique<CvodeStepper>(plant_->system(), name == "cvode-bdf", tol, tol);
    }
    state_ = state();
    stepper_.reset();
    integrator_ = std::move(integ);
    cvode_ = std::move(cvode);
    rk4_ = std::move(rk4);
    servo_->from_joint_state = static_cast<bool>(rk4_);
    options_.integrator = name;
    options_.accuracy = accuracy;
    restartIntegrator();
}

// The servo ticks stop the integrator only when sampling: in continuous mode they would bound
// every step to the servo period and make the accuracy setting meaningless.
void Simulation::applyServoInterval() {
    handler_->setEventInterval(options_.sampled ? 1.0 / options_.servo_rate : 1e30);
}

void Simulation::setServoRate(double hz) {
    if (!(hz > 0) || !std::isfinite(hz)) throw std::invalid_argument("servo rate must be positive");
    state_ = state();
    options_.servo_rate = hz;
    applyServoInterval();
    restartIntegrator();
}

void Simulation::setSampled(bool sampled) {
    if (rk4_) {
        requireRk4Conditions(sampled, plant_->jointLimitsEnabled(state()),
                             plant_->frictionEnabled(state()));
    }
    state_ = state();
    servo_->sampled = sampled;
    plant_->setContinuousSource(sampled ? nullptr : servo_.get());
    options_.sampled = sampled;
    applyServoInterval();
    restartIntegrator();
}

void Simulation::setFriction(bool on) {
    if (rk4_) requireRk4Conditions(options_.sampled, plant_->jointLimitsEnabled(state()), on);
    state_ = state();
    plant_->setFrictionEnabled(state_, on);
    restartIntegrator();
}

void Simulation::setTorqueLimits(bool on) {
    state_ = state();
    plant_->setTorqueLimitsEnabled(state_, on);
    restartIntegrator();
}

void Simulation::setJointLimits(bool on) {
    if (rk4_) requireRk4Conditions(options_.sampled, on, plant_->frictionEnabled(state()));
    state_ = state();
    plant_->setJointLimitsEnabled(state_, on);
    restartIntegrator();
}

void Simulation::advance(double duration) {
    if (!(duration >= 0) || !std::isfinite(duration)) {
        throw std::invalid_argument("advance: duration must be a finite number >= 0");
    }
    const double t_end = time() + duration;
    try {
        if (rk4_) {
            // One step per servo period, aligned to the ticks; a shorter one to reach t_end.
            const double period = 1.0 / options_.servo_rate;
            while (time() < t_end - 1e-12) {
                const double tick = (std::floor(time() / period + 1e-9) + 1.0) * period;
                rk4_->step(state_, std::min(t_end, tick) - time(), servo_->modelAt(state_));
                if (std::abs(time() - tick) < 1e-12) {
                    state_.setTime(tick);  // no drift from summing periods
                    servo_->sample(state_);
                }
            }
        } else if (cvode_) {
            // Sampled: stop at every servo tick (multiples of the period, as the periodic
            // handler does), sample the controller there and restart CVODE from the new discrete
            // state. Continuous: CVODE chooses every step up to t_end.
            const double period = 1.0 / options_.servo_rate;
            if (!options_.sampled) cvode_->integrateTo(t_end);
            while (time() < t_end - 1e-12) {
                const double tick = (std::floor(time() / period + 1e-9) + 1.0) * period;
                cvode_->integrateTo(std::min(t_end, tick));
                if (options_.sampled && std::abs(time() - tick) < 1e-12) {
                    servo_->sample(cvode_->updState());
                    cvode_->restart();
                }
            }
        } else {
            stepper_->stepTo(t_end);
        }
    } catch (const std::exception& e) {
        std::ostringstream msg;
        msg << "integrator " << options_.integrator << " failed at t = " << time()
            << " s: " << e.what();
        throw SimulationError(msg.str());
    }
}

void Simulation::applyTipImpulse(const Vector6d& impulse) {
    state_ = state();
    plant_->system().realize(state_, Stage::Velocity);
    OpSpaceData d(*plant_);
    computeOperationalSpace(*plant_, state_, d);
    const Eigen::VectorXd dq = plant_->dq(state_) + d.M.llt().solve(d.J.transpose() * impulse);
    plant_->setJointState(state_, plant_->q(state_), dq);
    restartIntegrator();
}

const OpSpaceData& Simulation::model() const {
    if (!scratch_) scratch_ = std::make_unique<OpSpaceData>(*plant_);
    const State& s = state();
    plant_->system().realize(s, Stage::Velocity);
    computeOperationalSpace(*plant_, s, *scratch_);
    return *scratch_;
}

SingularityReport Simulation::singularity() const {
    const OpSpaceData& d = model();
    return computeSingularities(*plant_, state(), d, params_.sbound);
}

Eigen::VectorXd Simulation::appliedTorque() const {
    const State& s = state();
    if (!options_.sampled) {
        Eigen::VectorXd tau;
        plant_->system().realize(s, Stage::Velocity);
        servo_->torque(s, tau);
        return plant_->torqueLimitsEnabled(s) ? plant_->clampToLimits(tau) : tau;
    }
    return plant_->appliedTorque(s);
}

long Simulation::torqueLimitTicks() const { return servo_->limitTicks(); }

IntegratorStatistics Simulation::integratorStatistics() const {
    IntegratorStatistics st;
    if (rk4_) {
        st.steps = rk4_->steps();
        st.evaluations = rk4_->evaluations();
    } else if (cvode_) {
        st.steps = cvode_->statistics().steps;
        st.evaluations = cvode_->statistics().rhs_evaluations;
        st.error_test_failures = cvode_->statistics().error_test_failures;
    } else {
        st.steps = integrator_->getNumStepsTaken();
        st.evaluations = integrator_->getNumRealizations();
        st.error_test_failures = integrator_->getNumErrorTestFailures();
    }
    return st;
}

double Simulation::kineticEnergy() const {
    const State& s = state();
    plant_->system().realize(s, Stage::Velocity);
    const Eigen::VectorXd dq = plant_->dq(s);
    return plant_->system().calcKineticEnergy(s) + 0.5 * dq.dot(plant_->M_add() * dq);
}

double Simulation::actuatorWork() const { return plant_->actuatorWork(state()); }
double Simulation::frictionWork() const { return plant_->frictionWork(state()); }

double Simulation::potentialEnergy() const {
    const State& s = state();
    plant_->system().realize(s, Stage::Dynamics);
    return plant_->system().calcPotentialEnergy(s);
}

}  // namespace osclab
