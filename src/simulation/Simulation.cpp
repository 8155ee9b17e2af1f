#include "simulation/Simulation.h"

#include <cmath>
#include <functional>
#include <sstream>

namespace osclab {

using namespace SimTK;

namespace {

// The singularity report as far as the controller reads it: nothing, the flags (the lab's
// fallback: no SVD of J), or all of it (σ_min for the damped policy).
SingularityReport singularityFor(const Controller& c, const OpSpaceData& model, double sbound) {
    if (!c.readsSingularity()) return {};
    return c.readsSigmaMin() ? computeSingularities(model, sbound)
                             : computeSingularityFlags(model, sbound);
}

}  // namespace

// Evaluates the active controller at a state: the model quantities (fast path), the singularity
// report, then the law. Serves the servo ticks, the continuous mode (as the actuator's command
// source) and rk4's first stage (the model of the last sample).
class Simulation::Servo : public CommandSource, public SampledModel {
  public:
    Servo(const Plant& plant, const ControlParameters& params)
        : plant_(plant),
          data_(plant),
          q_(plant.dof()),
          dq_(plant.dof()),
          held_{Eigen::VectorXd::Zero(plant.dof()), false},
          controller_(makeFloat(plant.dof())),
          sbound_(params.sbound) {}

    void command(const State& state, Command& out) const override {
        plant_.q(state, q_);
        if (from_joint_state || model_plant_) plant_.dq(state, dq_);
        // The plant's own model: what the first stage of rk4 and dopri5 reuses (modelAt), and
        // the controller's when it has no model of its own. dopri5's last stage is this state:
        // its M, b and G are completed, not computed again (the same numbers, bit for bit).
        plant_model_ = &data_;
        if (from_joint_state) {
            OpSpaceData* staged = stepper ? stepper->modelAt(q_, dq_) : nullptr;
            if (staged) plant_model_ = staged;
            if (model_plant_) {  // the first stage reads only M, b and G
                if (!staged) computeJointSpaceDynamics(plant_, q_, dq_, data_);
            } else if (staged) {
                completeOperationalSpace(*staged);
            } else {
                computeOperationalSpace(plant_, q_, dq_, data_);
            }
        } else if (!model_plant_) {
            computeOperationalSpace(plant_, state, data_);
        }
        // The controller's model of the arm, when it is not the plant (ModelPerturbation.h).
        if (model_plant_) computeOperationalSpace(*model_plant_, q_, dq_, *model_data_);
        const OpSpaceData& model = model_plant_ ? *model_data_ : *plant_model_;
        const SingularityReport sing = singularityFor(*controller_, model, sbound_);
        // An ideal sensor under continuous control reads the contact at every evaluation.
        if (plant_.scene() && continuous_ && sensor_.model().ideal())
            sensed_ = toOperationalPoint(state, plant_.contact(state).wrench_S);
        const ControlInput in{state.getTime(), model, q_, sing, plant_.scene() ? &sensed_ : nullptr,
                              &memory_};
        if (start_memory_) {
            memory_ = controller_->hasMemory() ? controller_->initialMemory(in, memory_)
                                               : ControllerMemory{};
            start_memory_ = false;
        }
        if (tick_memory_ && controller_->hasMemory())
            controller_->updateMemory(in, period_, memory_);
        tick_memory_ = false;
        controller_->command(in, workspace_, out);
    }

    // The sensor's reading in the sensor frame S as the wrench at the operational point T in the
    // base frame: f_W = R_WS f_S, m_T = R_WS m_S − (p_T − p_S) × f_W.
    Vector6d toOperationalPoint(const State& state, const Vector6d& w_S) const {
        const Transform X_WB = plant_.operationalBody().getBodyTransform(state);
        const Transform X_WS = X_WB * plant_.sensorFrame();
        const Vec3 p_T = X_WB * plant_.operationalFrame().p();
        const Vec3 f = X_WS.R() * Vec3(w_S[0], w_S[1], w_S[2]);
        const Vec3 m = X_WS.R() * Vec3(w_S[3], w_S[4], w_S[5]) - (p_T - X_WS.p()) % f;
        Vector6d out;
        out << f[0], f[1], f[2], m[0], m[1], m[2];
        return out;
    }

    // At a servo tick: the sensor samples the contact, then the safety bound.
    void sampleSensor(const State& state) {
        const Vector6d& w_S = sensor_.sample(plant_.contact(state).wrench_S, period_);
        sensed_ = toOperationalPoint(state, w_S);
        const double f = sensed_.head<3>().norm();
        if (f > force_bound_) {
            std::ostringstream msg;
            msg.precision(4);
            msg << "the sensed contact force " << f << " N passed the safety bound of "
                << force_bound_ << " N at t = " << state.getTime() << " s: the run stopped";
            throw ForceBoundExceeded(msg.str());
        }
    }

    void resetSensor(const State& state) {
        plant_.system().realize(state, Stage::Velocity);
        sensor_.reset(plant_.contact(state).wrench_S);
        sensed_ = toOperationalPoint(state, sensor_.reading());
    }

    // A sample: the held command from (t, state). At a servo tick (`tick`) a command beyond a
    // joint's torque limit is counted while the limits are on.
    void sample(State& state, bool tick) {
        if (!from_joint_state) plant_.system().realize(state, Stage::Velocity);
        if (tick && plant_.scene()) sampleSensor(state);
        tick_memory_ = tick;
        command(state, held_);
        sampled_time_ = state.getTime();
        // A computation delay of N ticks: the command of tick k is applied from tick k + N on
        // (before the first N, the first command, as of a loop that ran at this state); a
        // sample between ticks (a mode's start) changes nothing applied.
        const Command* applied = &held_;
        if (delay_ > 0 && !continuous_) {
            if (in_flight_.empty()) {  // filled once: the ticks copy into it, allocating nothing
                in_flight_.assign(static_cast<std::size_t>(delay_), held_);
                delayed_ = held_;
                oldest_ = 0;
            }
            if (tick) {
                delayed_ = in_flight_[oldest_];
                in_flight_[oldest_] = held_;
                oldest_ = (oldest_ + 1) % in_flight_.size();
            }
            applied = &delayed_;
        }
        if (tick && plant_.torqueLimitsEnabled(state)) {
            for (int i = 0; i < plant_.dof(); ++i) {
                if (std::abs(applied->tau[i]) > plant_.model().joints[i].torque_limit) {
                    ++limit_ticks_;
                    break;
                }
            }
        }
        plant_.setCommandedTorque(state, applied->tau, applied->fallback);
    }
    void setDelay(int ticks) {
        delay_ = ticks;
        in_flight_.clear();
    }

    const OpSpaceData* modelAt(const State& state) const override {
        return from_joint_state && state.getTime() == sampled_time_ ? plant_model_ : nullptr;
    }

    void setController(std::unique_ptr<Controller> c, double sbound) {
        controller_ = std::move(c);
        sbound_ = sbound;
        start_memory_ = true;  // at the next command
    }
    bool hasMemory() const { return controller_->hasMemory(); }
    const ControllerMemory& memory() const { return memory_; }
    void release(double t) {
        if (!controller_->hasMemory())
            throw std::invalid_argument("release: the mode has no force task (fcontrol on)");
        memory_.phase = ContactPhase::Release;
        memory_.t_phase = t;
    }
    const Vector6d& sensed() const { return sensed_; }
    void setSensor(const SensorModel& m, const State& state) {
        sensor_ = ForceSensor(m);
        if (plant_.scene()) resetSensor(state);
    }
    const SensorModel& sensorModel() const { return sensor_.model(); }
    double period_ = 1e-3;
    double force_bound_ = Simulation::kDefaultForceBound;
    bool continuous_ = false;
    const Controller& controller() const { return *controller_; }
    Controller& controller() { return *controller_; }
    double sbound() const { return sbound_; }
    long limitTicks() const { return limit_ticks_; }
    /// The controller's model of the arm (null: the plant's own).
    void setModelPlant(const Plant* model) {
        model_plant_ = model;
        model_data_ = model ? std::make_unique<OpSpaceData>(*model) : nullptr;
    }
    /// The model from (q, q̇) without realizing the State (a stepper that does not realize it).
    bool from_joint_state = false;
    /// The simulation's stepper, whose last stage may hold the plant's model (Stepper::modelAt).
    Stepper* stepper = nullptr;

  private:
    const Plant& plant_;
    const Plant* model_plant_ = nullptr;
    mutable std::unique_ptr<OpSpaceData> model_data_;
    mutable OpSpaceData data_;
    mutable const OpSpaceData* plant_model_ = &data_;  // data_ or the stepper's last stage
    mutable Eigen::VectorXd q_, dq_;                   // scratch: no allocation per tick
    Command held_;                                     // scratch for the sampled command
    int delay_ = 0;                                    // servo ticks (SimulationOptions)
    std::vector<Command> in_flight_;                   // the delayed commands, a ring
    std::size_t oldest_ = 0;                           // the ring's oldest
    Command delayed_;                                  // the one applied now
    double sampled_time_ = -1e300;
    std::unique_ptr<Controller> controller_;
    mutable ControllerWorkspace workspace_;  // the controller's scratch: this servo's own
    ForceSensor sensor_;
    mutable Vector6d sensed_ = Vector6d::Zero();  // the sensor's reading at T, base frame
    mutable ControllerMemory memory_;
    mutable bool start_memory_ = true, tick_memory_ = false;
    double sbound_;
    long limit_ticks_ = 0;
};

Simulation::Simulation(RobotModel model, SimulationOptions options, Scene scene)
    : options_(std::move(options)),
      policy_(std::make_shared<LabFallbackPolicy>()),
      plant_(std::make_unique<Plant>(std::move(model), std::move(scene))) {
    if (!(options_.servo_rate > 0) || !std::isfinite(options_.servo_rate)) {
        throw std::invalid_argument("servo rate must be a positive number of Hz, got " +
                                    std::to_string(options_.servo_rate));
    }
    servo_ = std::make_unique<Servo>(*plant_, params_);
    tau_scratch_.resize(plant_->dof());
    setDivergenceBound(options_.divergence);
    clearVelocityLimitPasses();
    State state = plant_->makeState();
    stepper_ =
        makeStepper(*plant_, options_.integrator, options_.accuracy, state.getNY(), servo_.get());
    requireSupport(*stepper_, conditions(state));
    servo_->from_joint_state = !stepper_->realizesState();
    servo_->stepper = stepper_.get();
    servo_->period_ = period();
    servo_->continuous_ = !options_.sampled;
    servo_->setDelay(options_.sampled ? options_.servo_delay : 0);
    installWatch();
    if (!options_.sampled) plant_->setContinuousSource(servo_.get());
    if (plant_->scene()) servo_->setSensor(SensorModel{}, state);
    restartFrom(std::move(state));
}

void Simulation::setDivergenceBound(double rad_per_s) {
    if (!std::isfinite(rad_per_s) || rad_per_s < 0) {
        throw std::invalid_argument("divergence bound must be a finite speed >= 0 rad/s, got " +
                                    std::to_string(rad_per_s));
    }
    options_.divergence = rad_per_s;
    speed_bound_.assign(static_cast<std::size_t>(plant_->dof()), rad_per_s);
    if (rad_per_s > 0) return;
    for (int i = 0; i < plant_->dof(); ++i) {
        const double limit = plant_->model().joints[static_cast<std::size_t>(i)].velocity_limit;
        speed_bound_[static_cast<std::size_t>(i)] =
            std::isfinite(limit) && limit > 0 ? kDivergenceFactor * limit : kMaxJointSpeed;
    }
}

void Simulation::clearVelocityLimitPasses() {
    limit_passed_.assign(static_cast<std::size_t>(plant_->dof()),
                         std::numeric_limits<double>::quiet_NaN());
}

void Simulation::installWatch() {
    stepper_->setWatch([this](const State& s) { watchStep(s); });
}

void Simulation::watchStep(const State& s) const {
    if (interrupt_ != nullptr && interrupt_->load()) {
        std::ostringstream msg;
        msg << "interrupted at t = " << s.getTime() << " s";
        throw SimulationInterrupted(msg.str());
    }
    const std::string why = divergence(s);
    if (!why.empty()) throw DivergenceError(why);
}

// Allocates only when the motion has diverged (it runs at every tick).
std::string Simulation::divergence(const State& s) const {
    const auto at = [&](auto&&... what) {
        std::ostringstream msg;
        msg.precision(4);
        msg << "the motion diverged at t = " << s.getTime() << " s: ";
        (msg << ... << what);
        return msg.str();
    };
    // Joint i's q and u are at [i] of the State's Q and U, contiguous (Plant::makeState).
    const double* q = s.getQ().getContiguousScalarData();
    const double* u = s.getU().getContiguousScalarData();
    for (int i = 0; i < plant_->dof(); ++i) {
        if (!std::isfinite(q[i]) || !std::isfinite(u[i]))
            return at("joint ", i + 1, "'s state is not finite");
        const auto k = static_cast<std::size_t>(i);
        if (std::abs(u[i]) > speed_bound_[k]) {
            return at("joint ", i + 1, " turns at ", std::abs(u[i]), " rad/s, beyond the bound of ",
                      speed_bound_[k], " rad/s");
        }
        if (std::isnan(limit_passed_[k]) &&
            std::abs(u[i]) > plant_->model().joints[k].velocity_limit)
            limit_passed_[k] = s.getTime();
    }
    if (!options_.sampled) return {};  // a continuous command shows in the speeds
    plant_->appliedTorque(s, tau_scratch_);
    const bool limited = plant_->torqueLimitsEnabled(s);
    for (int i = 0; i < plant_->dof(); ++i) {
        const double limit = plant_->model().joints[i].torque_limit;
        const double bound = std::isfinite(limit) ? kMaxTorqueFactor * limit : kMaxTorque;
        const double tau = tau_scratch_[i];
        if (!std::isfinite(tau) || (!limited && std::abs(tau) > bound)) {
            return at("joint ", i + 1, "'s command is ", tau, " N m, beyond the bound of ", bound,
                      " N m");
        }
    }
    return {};
}

Simulation::~Simulation() = default;

StepperConditions Simulation::conditions(const State& s) const {
    StepperConditions c;
    c.sampled = options_.sampled;
    c.friction = plant_->frictionEnabled(s);
    c.joint_limits = plant_->jointLimitsEnabled(s);
    c.contact = plant_->scene() != nullptr;
    return c;
}

void Simulation::requireSupport(const Stepper& stepper, const StepperConditions& c) {
    const std::string why = stepper.unsupported(c);
    if (!why.empty()) throw std::invalid_argument(why);
}

void Simulation::restartFrom(State state) {
    servo_->sample(state, false);
    stepper_->initialize(state);
    last_tick_ = -std::numeric_limits<double>::infinity();
}

// A stepper that cannot take arbitrarily short steps (CVODE refuses a step within roundoff of
// its time) declares a time resolution r > 0: a time within r of a tick is that tick. With r = 0
// the tick must be hit exactly; the arithmetic is then Simbody's PeriodicEventHandler's (tick k
// at k·period, k counted up from floor(t/period)), so that the loop stops where it did.
double Simulation::nextTick(double t) const {
    const double P = period(), r = stepper_->timeResolution();
    if (r > 0) return (std::floor(t / P + r / P) + 1.0) * P;
    auto k = static_cast<long long>(std::floor(t / P));
    while (static_cast<double>(k) * P <= t) ++k;
    return static_cast<double>(k) * P;
}

bool Simulation::isTick(double t) const {
    const double P = period(), r = stepper_->timeResolution();
    if (r > 0) return std::abs(t - tickIndex(t) * P) < r;
    auto k = static_cast<long long>(std::floor(t / P));
    while (static_cast<double>(k) * P < t) ++k;
    return static_cast<double>(k) * P == t;
}

double Simulation::tickIndex(double t) const { return std::round(t / period()); }

void Simulation::setPolicy(std::shared_ptr<const OpDynamicsPolicy> policy) {
    if (!policy) throw std::invalid_argument("setPolicy: expected a policy, got null");
    policy_ = std::move(policy);
}

void Simulation::setController(std::unique_ptr<Controller> controller) {
    if (!controller) throw std::invalid_argument("setController: expected a controller, got null");
    servo_->setController(std::move(controller), params_.sbound);
    restartFrom(state());
}

const Controller& Simulation::controller() const { return servo_->controller(); }
Controller& Simulation::controller() { return servo_->controller(); }

// The servo's computation at a given (t, q, q̇): the controller's model from the joint state, the
// singularity report where OpDynamics reads it, then the law.
Command Simulation::commandAt(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
    const Plant& model = controller_plant_ ? *controller_plant_ : *plant_;
    OpSpaceData data(model);
    computeOperationalSpace(model, q, dq, data);
    const SingularityReport sing = singularityFor(controller(), data, servo_->sbound());
    ControllerWorkspace ws;
    Command out;
    const ControlInput in{
        t, data, q, sing, plant_->scene() ? &servo_->sensed() : nullptr, &servo_->memory()};
    controller().command(in, ws, out);
    return out;
}

void Simulation::setConfiguration(const Eigen::VectorXd& q) {
    if (q.size() != plant_->dof() || !q.allFinite()) {
        throw std::invalid_argument("setConfiguration: expected " + std::to_string(plant_->dof()) +
                                    " finite joint angles, got " + std::to_string(q.size()) +
                                    (q.allFinite() ? "" : " with a non-finite one"));
    }
    State s = state();
    plant_->setJointState(s, q, Eigen::VectorXd::Zero(plant_->dof()));
    restartFrom(std::move(s));
}

void Simulation::resetTime() {
    State s = state();
    s.setTime(0.0);
    clearVelocityLimitPasses();
    restartFrom(std::move(s));
}

void Simulation::setIntegrator(const std::string& name, double accuracy) {
    // Made and checked before anything changes.
    std::unique_ptr<Stepper> next =
        makeStepper(*plant_, name, accuracy, state().getNY(), servo_.get());
    requireSupport(*next, conditions(state()));
    State s = state();
    stepper_ = std::move(next);
    servo_->from_joint_state = !stepper_->realizesState();
    servo_->stepper = stepper_.get();
    installWatch();
    options_.integrator = name;
    options_.accuracy = accuracy;
    restartFrom(std::move(s));
}

void Simulation::setServoRate(double hz) {
    if (!(hz > 0) || !std::isfinite(hz)) {
        throw std::invalid_argument("servo rate must be a positive number of Hz, got " +
                                    std::to_string(hz));
    }
    options_.servo_rate = hz;
    servo_->period_ = period();
    restartFrom(state());
}

void Simulation::setServoDelay(int ticks) {
    if (ticks < 0 || ticks > kMaxServoDelay) {
        throw std::invalid_argument("the servo delay must be 0 to " +
                                    std::to_string(kMaxServoDelay) + " ticks, got " +
                                    std::to_string(ticks));
    }
    if (ticks > 0 && !options_.sampled)
        throw std::invalid_argument("a delay needs the sampled servo (servo HZ), not continuous");
    options_.servo_delay = ticks;
    servo_->setDelay(ticks);
    restartFrom(state());
}

void Simulation::setSampled(bool sampled) {
    if (!sampled && options_.servo_delay > 0)
        throw std::invalid_argument("the continuous servo has no delay: servo delay 0 first");
    StepperConditions c = conditions(state());
    c.sampled = sampled;
    requireSupport(*stepper_, c);
    options_.sampled = sampled;
    servo_->continuous_ = !sampled;
    plant_->setContinuousSource(sampled ? nullptr : servo_.get());
    restartFrom(state());
}

void Simulation::changePlantEffect(const StepperConditions& next,
                                   const std::function<void(State&)>& change) {
    requireSupport(*stepper_, next);
    State s = state();
    change(s);
    restartFrom(std::move(s));
}

void Simulation::setFriction(bool on) {
    StepperConditions c = conditions(state());
    c.friction = on;
    changePlantEffect(c, [&](State& s) { plant_->setFrictionEnabled(s, on); });
}

void Simulation::setTorqueLimits(bool on) {
    changePlantEffect(conditions(state()),
                      [&](State& s) { plant_->setTorqueLimitsEnabled(s, on); });
}

void Simulation::setJointLimits(bool on) {
    StepperConditions c = conditions(state());
    c.joint_limits = on;
    changePlantEffect(c, [&](State& s) { plant_->setJointLimitsEnabled(s, on); });
}

// The tick loop, for every stepper: sampled, each servo tick stops the stepper, the servo samples
// there and the stepper restarts; continuous, the stepper advances straight to the end.
void Simulation::advance(double duration) {
    if (!(duration >= 0) || !std::isfinite(duration)) {
        throw std::invalid_argument("advance: expected a finite duration >= 0 s, got " +
                                    std::to_string(duration));
    }
    double t_end = time() + duration;
    // An end within 1e-9 of a period of a tick is that tick: no step of a few ulps to reach it
    // (which CPodes refuses, printing to stderr).
    if (options_.sampled && std::abs(t_end - tickIndex(t_end) * period()) < 1e-9 * period())
        t_end = std::max(time(), tickIndex(t_end) * period());
    const double r = stepper_->timeResolution();
    // A controller with a memory (a force task) updates it at the servo ticks in either mode.
    const bool ticks = options_.sampled || servo_->hasMemory();
    try {
        while (time() < t_end - r) {
            if (ticks && isTick(time()) && tickIndex(time()) != last_tick_) {
                last_tick_ = tickIndex(time());
                servo_->sample(stepper_->updState(), true);
                stepper_->restart();
            }
            stepper_->advanceTo(ticks ? std::min(t_end, nextTick(time())) : t_end, t_end);
            if (options_.sampled && stepper_->alignsToTicks() && isTick(time())) {
                stepper_->updState().setTime(tickIndex(time()) * period());
            }
            watchStep(state());
        }
    } catch (const DivergenceError&) {
        throw;
    } catch (const ForceBoundExceeded&) {
        throw;
    } catch (const SimulationInterrupted&) {
        throw;
    } catch (const ControllerError&) {  // a user controller's own words, as they are
        throw;
    } catch (const std::exception& e) {
        std::ostringstream msg;
        msg << "integrator " << options_.integrator << " failed at t = " << time()
            << " s: " << e.what();
        throw SimulationError(msg.str());
    }
}

void Simulation::applyTipImpulse(const Vector6d& impulse) {
    State s = state();
    plant_->system().realize(s, Stage::Velocity);
    OpSpaceData d(*plant_);
    computeOperationalSpace(*plant_, s, d);
    const Eigen::VectorXd dq = plant_->dq(s) + d.M.llt().solve(d.J.transpose() * impulse);
    plant_->setJointState(s, plant_->q(s), dq);
    restartFrom(std::move(s));
}

void Simulation::setControllerModel(const RobotModel* model) {
    if (model && model->dof() != plant_->dof()) {
        throw std::invalid_argument("the controller's model has " + std::to_string(model->dof()) +
                                    " joints, the plant " + std::to_string(plant_->dof()));
    }
    controller_plant_ = model ? std::make_unique<Plant>(*model) : nullptr;
    controller_scratch_.reset();
    servo_->setModelPlant(controller_plant_.get());
    restartFrom(state());  // the held command from the new model
}

const OpSpaceData& Simulation::controllerModel() const {
    if (!controller_plant_) return model();
    if (!controller_scratch_)
        controller_scratch_ = std::make_unique<OpSpaceData>(*controller_plant_);
    const State& s = state();
    computeOperationalSpace(*controller_plant_, plant_->q(s), plant_->dq(s), *controller_scratch_);
    return *controller_scratch_;
}

const OpSpaceData& Simulation::model() const {
    if (!scratch_) scratch_ = std::make_unique<OpSpaceData>(*plant_);
    const State& s = state();
    plant_->system().realize(s, Stage::Velocity);
    computeOperationalSpace(*plant_, s, *scratch_);
    return *scratch_;
}

SingularityReport Simulation::singularity() const {
    return computeSingularities(model(), params_.sbound, taskJacobian(params_));
}

Eigen::VectorXd Simulation::appliedTorque() const {
    // A continuous command lives in the state's Dynamics-stage cache (Plant::appliedTorque).
    if (!options_.sampled) plant_->system().realize(state(), Stage::Dynamics);
    return plant_->appliedTorque(state());
}

bool Simulation::usedFallback() const {
    if (!options_.sampled) plant_->system().realize(state(), Stage::Dynamics);
    return plant_->commandUsedFallback(state());
}

long Simulation::torqueLimitTicks() const { return servo_->limitTicks(); }

ContactReading Simulation::contact() const { return plant_->contact(state()); }
double Simulation::contactDissipation() const { return plant_->contactDissipation(state()); }
const Vector6d& Simulation::sensedWrench() const { return servo_->sensed(); }
void Simulation::setSensor(const SensorModel& model) {
    servo_->setSensor(model, state());
    restartFrom(state());
}
const SensorModel& Simulation::sensor() const { return servo_->sensorModel(); }
void Simulation::setForceBound(double newtons) {
    if (!(newtons > 0) || !std::isfinite(newtons)) {
        throw std::invalid_argument("the force bound must be a positive number of N, got " +
                                    std::to_string(newtons));
    }
    servo_->force_bound_ = newtons;
}
double Simulation::forceBound() const { return servo_->force_bound_; }
const ControllerMemory& Simulation::controllerMemory() const { return servo_->memory(); }
Eigen::Vector3d Simulation::desiredForce() const {
    return controller().desiredForce(servo_->memory());
}

void Simulation::releaseContact() {
    servo_->release(time());
    restartFrom(state());
}

double Simulation::kineticEnergy() const { return plant_->kineticEnergy(state()); }
double Simulation::potentialEnergy() const { return plant_->potentialEnergy(state()); }
double Simulation::actuatorWork() const { return plant_->actuatorWork(state()); }
double Simulation::frictionWork() const { return plant_->frictionWork(state()); }

}  // namespace osclab
