#pragma once
// The simulation driver: owns the plant, the integrator (a Stepper), the servo and the active
// controller, and advances time.
//
// The servo: by default the controller is sampled at the servo rate (1000 Hz): at every tick
// t_k = k/rate the tick loop in advance() stops the stepper, computes the command from (t_k,
// state), holds it in the state's discrete variables (zero-order hold) and restarts the stepper.
// A state at a tick is the one reached there, before its sample: the sample is taken when time
// advances past the tick. In continuous mode the actuator evaluates the controller at every force
// evaluation instead (Plant::setContinuousSource) and the stepper advances straight to the end.
// Switching controller, goal or parameter happens between steps: the held command is recomputed
// at once and the stepper restarted.

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/ForceSensor.h"
#include "control/Controllers.h"
#include "model/Plant.h"
#include "simulation/Stepper.h"

namespace osclab {

struct SimulationOptions {
    std::string integrator = "rkm";  ///< see integratorNames()
    double accuracy = 1e-6;
    double servo_rate = 1000.0;  ///< Hz
    bool sampled = true;         ///< zero-order hold at the servo rate; false: continuous
    int servo_delay = 0;  ///< ticks between a sample and its command (sampled only; 0 to 1000)
    /// The joint speed (rad/s) past which a run has diverged, for every joint (default
    /// kMaxJointSpeed); 0: each joint's own, kDivergenceFactor times its velocity limit
    /// (kMaxJointSpeed without one).
    double divergence = 1000.0;
};

class Simulation {
  public:
    /// Builds the plant from `model` and `scene` (none: free space), the arm at q = 0, at rest,
    /// under `float`. Throws std::invalid_argument for an unknown integrator, a non-positive rate
    /// or accuracy, or an integrator that cannot run under the options (rk4 needs a sampled
    /// servo and no scene).
    explicit Simulation(RobotModel model, SimulationOptions options = {}, Scene scene = {});
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    const Plant& plant() const { return *plant_; }
    const SimTK::State& state() const { return stepper_->state(); }
    double time() const { return state().getTime(); }
    const SimulationOptions& options() const { return options_; }

    const ControlParameters& parameters() const { return params_; }
    /// Parameters for controllers made from now on (the active one keeps its own).
    void setParameters(const ControlParameters& params) { params_ = params; }
    std::shared_ptr<const OpDynamicsPolicy> policy() const { return policy_; }
    void setPolicy(std::shared_ptr<const OpDynamicsPolicy> policy);

    /// Makes `controller` active now (between steps).
    void setController(std::unique_ptr<Controller> controller);
    const Controller& controller() const;
    /// The active controller, to change between ticks (the session's live force settings).
    Controller& controller();
    /// What the active controller commands at (t, q, q̇) (s, rad, rad/s; sizes n): the servo's
    /// computation from the joint state, on the controller's model. Changes nothing (allocates).
    Command commandAt(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const;

    /// Sets the clock to 0, the state otherwise unchanged; the servo samples again at once and
    /// the integrator starts over. Only a controller that does not read the time (its command
    /// and desired motion the same at every t) runs on as before: the caller checks that.
    void resetTime();
    /// Places the arm at rest at q (time unchanged). Throws std::invalid_argument on a size
    /// mismatch or a non-finite value.
    void setConfiguration(const Eigen::VectorXd& q);
    /// Each of these throws std::invalid_argument, changing nothing, when the integrator cannot
    /// run under the new setting (rk4: continuous control, friction, stops).
    void setIntegrator(const std::string& name, double accuracy);
    void setServoRate(double hz);
    /// The servo's computation delay: the command of each tick applied `ticks` ticks later
    /// (0 to kMaxServoDelay; the sampled servo only). Throws std::invalid_argument.
    void setServoDelay(int ticks);
    static constexpr int kMaxServoDelay = 1000;
    void setSampled(bool sampled);
    void setFriction(bool on);
    void setTorqueLimits(bool on);
    void setJointLimits(bool on);

    /// Advances simulated time by `duration` ≥ 0. A time within 1e-9 of a period of a servo tick
    /// counts as that tick. Throws SimulationError when the integrator fails and DivergenceError
    /// when the motion leaves the physical bounds below; the state is then the last one the
    /// integrator accepted. Throws SimulationInterrupted when the interrupt flag is raised.
    ///
    /// The bounds, checked at every servo tick (sampled) and every Stepper::kWatchSteps internal
    /// steps: a finite state; every joint speed below kMaxJointSpeed; with the torque limits off,
    /// every command finite and below kMaxTorqueFactor times its joint's torque limit (or
    /// kMaxTorque without one); the integrator's mean step above 10 ns (SimbodyStepper). No arm
    /// moves like this: a run beyond them has diverged (an unstable gain, servo rate or model),
    /// and stopping it ends a run that would otherwise never finish.
    void advance(double duration);
    static constexpr double kMaxJointSpeed = 1000.0;  ///< rad/s, for a joint without a limit
    /// The divergence bound as a multiple of a joint's velocity limit (options().divergence 0).
    static constexpr double kDivergenceFactor = 10.0;
    /// Joint i's divergence bound now (rad/s): options().divergence, or its own by default.
    double speedBound(int i) const { return speed_bound_[static_cast<std::size_t>(i)]; }
    /// Sets options().divergence (rad/s, > 0; 0 for each joint's own). Throws
    /// std::invalid_argument for a negative or non-finite value.
    void setDivergenceBound(double rad_per_s);
    /// When each joint first passed its velocity limit (s; NaN while it has not, or without a
    /// limit) since the last clearVelocityLimitPasses(): what a session warns of.
    const std::vector<double>& velocityLimitPasses() const { return limit_passed_; }
    void clearVelocityLimitPasses();
    static constexpr double kMaxTorqueFactor = 1e4;  ///< × the joint's torque limit
    static constexpr double kMaxTorque = 1e7;        ///< N·m, for a joint without a limit

    /// A flag advance() reads between internal steps (Ctrl-C's handler raises it); it is not
    /// lowered here. Null: none.
    void setInterruptFlag(const std::atomic<bool>* flag) { interrupt_ = flag; }

    // ---- contact (a scene in the plant; docs/contact.md) ----
    /// The contact now (all zero without a scene).
    ContactReading contact() const;
    /// The energy the contact has dissipated since the start, J (0 without a scene).
    double contactDissipation() const;
    /// The wrist sensor's reading as the controller sees it: the contact wrench on the tool,
    /// [force; moment about the operational point], base frame (N, N·m); held between ticks.
    const Vector6d& sensedWrench() const;
    /// The sensor's model (ForceSensor.h); the sensor starts over from the wrench now.
    void setSensor(const SensorModel& model);
    const SensorModel& sensor() const;
    /// The safety bound on the sensed force |f| (N, > 0): a servo tick that senses more stops
    /// the run with ForceBoundExceeded. Default kDefaultForceBound.
    void setForceBound(double newtons);
    double forceBound() const;
    static constexpr double kDefaultForceBound = 200.0;  ///< N
    /// The active controller's memory (a force task's phase; ControllerMemory{} for the others).
    const ControllerMemory& controllerMemory() const;
    /// The force task's desired force now (zero without one or outside contact), N.
    Eigen::Vector3d desiredForce() const;
    /// Starts the force task's release (lift-off) now. Throws std::invalid_argument when the
    /// active controller has no force task.
    void releaseContact();

    /// A tip impulse P = [linear (N·s); angular (N·m·s)] through the plant's inertia:
    /// Δq̇ = M⁻¹ Jᵀ P.
    void applyTipImpulse(const Vector6d& impulse);

    /// The model quantities of the plant (the true arm) at the current state (fast path,
    /// realized to Velocity).
    const OpSpaceData& model() const;
    /// The controller's model of the arm: by default the plant's own; another model (an arm
    /// without the payload or the perturbation the plant has, ModelPerturbation.h) makes every
    /// controller compute Λ, μ, p, J̄ from it while the plant simulates the true arm. Null resets.
    /// Throws std::invalid_argument for a model of another joint count.
    void setControllerModel(const RobotModel* model);
    bool hasControllerModel() const { return controller_plant_ != nullptr; }
    const Plant* controllerPlant() const { return controller_plant_.get(); }
    /// The controller's model quantities at the current state (model() without one).
    const OpSpaceData& controllerModel() const;
    /// The singularity measures of the active task's rows of J (taskJacobian of the
    /// parameters) at the current state.
    SingularityReport singularity() const;
    /// The torques the actuator applies now, and whether the singularity fallback (or damping)
    /// made them (Plant::appliedTorque, in either servo mode).
    Eigen::VectorXd appliedTorque() const;
    bool usedFallback() const;
    /// How many servo ticks had a command beyond a joint's torque limit while the limits were on.
    long torqueLimitTicks() const;
    IntegratorStatistics integratorStatistics() const { return stepper_->statistics(); }
    /// Mechanical energy: kinetic (with the rotors' ½ q̇ᵀ M_add q̇) and potential.
    double kineticEnergy() const;
    double potentialEnergy() const;
    /// Work done by the actuators and by friction since the start (auxiliary states, Plant.h).
    double actuatorWork() const;
    double frictionWork() const;

  private:
    class Servo;
    // Samples the servo at `state` and starts the stepper over from it.
    void restartFrom(SimTK::State state);
    // A plant effect switched in the state (`change`), if the stepper supports `next`.
    void changePlantEffect(const StepperConditions& next,
                           const std::function<void(SimTK::State&)>& change);
    // Throws std::invalid_argument when `stepper` cannot run under `c`.
    static void requireSupport(const Stepper& stepper, const StepperConditions& c);
    StepperConditions conditions(const SimTK::State& state) const;
    // The servo's ticks: the first after t, and whether t is one (within 1e-9 of a period).
    double period() const { return 1.0 / options_.servo_rate; }
    double nextTick(double t) const;
    bool isTick(double t) const;
    double tickIndex(double t) const;  // k of the tick nearest t
    // Why the motion at `s` has diverged (the bounds of advance()), or empty.
    std::string divergence(const SimTK::State& s) const;
    // The stepper's watch: the interrupt flag and the bounds.
    void watchStep(const SimTK::State& s) const;
    void installWatch();

    SimulationOptions options_;
    ControlParameters params_;
    std::shared_ptr<const OpDynamicsPolicy> policy_;  // shared with the controllers made from it
    std::unique_ptr<Plant> plant_;
    std::unique_ptr<Servo> servo_;
    std::unique_ptr<Stepper> stepper_;
    // The index of the tick last sampled by the loop (-∞ after a restart: the tick there, if
    // any, is sampled again).
    double last_tick_ = -std::numeric_limits<double>::infinity();
    mutable std::unique_ptr<OpSpaceData> scratch_;
    std::unique_ptr<Plant> controller_plant_;  // the controller's model; null: the plant's
    mutable std::unique_ptr<OpSpaceData> controller_scratch_;
    const std::atomic<bool>* interrupt_ = nullptr;
    mutable Eigen::VectorXd tau_scratch_;  // the divergence check's torque, no allocation per tick
    std::vector<double> speed_bound_;      // rad/s, a joint each
    mutable std::vector<double> limit_passed_;  // s, NaN: not yet
};

}  // namespace osclab
