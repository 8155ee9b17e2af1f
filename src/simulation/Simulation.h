#pragma once
// The simulation driver: owns the plant, the state, the integrator and the active controller, and
// advances time.
//
// The servo: by default the controller is sampled at the servo rate (1000 Hz) by a Simbody
// periodic event handler. Its torque is computed from (t, state) at each tick and held over the
// period (zero-order hold, in the actuator's discrete variable). Simbody's TimeStepper stops the
// integrator exactly at each tick and reinitializes it after the update. In continuous mode the
// actuator evaluates the controller at every force evaluation instead. Switching controller, goal
// or parameter happens between steps: the held torque is recomputed at once and the integrator
// reinitialized.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/Controllers.h"
#include "model/Plant.h"

namespace osclab {

/// The integrator failed (too much work, error-test failures); what() says which and when.
class SimulationError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct SimulationOptions {
    std::string integrator = "rkm";  ///< see integratorNames()
    double accuracy = 1e-6;
    double servo_rate = 1000.0;  ///< Hz
    bool sampled = true;         ///< zero-order hold at the servo rate; false: continuous
};

/// "rkm", "rk3", "rk2", "euler", "semi-euler2", "verlet", "cpodes-bdf", "cpodes-adams",
/// "cvode-bdf", "cvode-adams" (SUNDIALS CVODE, CvodeStepper.h; tolerances cvodeTolerance()),
/// "rk4" (one fixed RK4 step per servo period on osclab's dynamics of the plant, Rk4Stepper.h:
/// sampled servo only, no joint-limit stops or friction; the accuracy setting is not used).
const std::vector<std::string>& integratorNames();

/// CVODE's rtol = atol for an accuracy setting: accuracy/√ny. Simbody's integrators hold the
/// largest weighted local error below `accuracy` (a max norm); CVODE tests a weighted RMS norm,
/// which for ny states allows up to √ny times more in one component. Scaling by 1/√ny gives the
/// setting the same meaning for both.
double cvodeTolerance(double accuracy, int ny);

/// Throws std::invalid_argument unless `rk4` can run: a sampled servo, no joint-limit stops and
/// no friction.
void requireRk4Conditions(bool sampled, bool joint_limits, bool friction);

/// Work done by the integrator since the simulation started (or the integrator was chosen).
struct IntegratorStatistics {
    long steps = 0;
    long evaluations = 0;  ///< derivative evaluations (realizations to Acceleration)
    long error_test_failures = 0;
};

class Simulation {
  public:
    /// Builds the plant from `model`, the arm at q = 0, at rest, under `float`. Throws
    /// std::invalid_argument for an unknown integrator or a non-positive rate or accuracy.
    explicit Simulation(RobotModel model, SimulationOptions options = {});
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    const Plant& plant() const { return *plant_; }
    const SimTK::State& state() const;
    double time() const;
    const SimulationOptions& options() const { return options_; }

    const ControlParameters& parameters() const { return params_; }
    /// Parameters for controllers made from now on (the active one keeps its own).
    void setParameters(const ControlParameters& params) { params_ = params; }
    std::shared_ptr<const OpDynamicsPolicy> policy() const { return policy_; }
    void setPolicy(std::shared_ptr<const OpDynamicsPolicy> policy);

    /// Makes `controller` active now (between steps).
    void setController(std::unique_ptr<Controller> controller);
    const Controller& controller() const;

    /// Places the arm at rest at q (time unchanged). Throws std::invalid_argument on a size
    /// mismatch or a non-finite value.
    void setConfiguration(const Eigen::VectorXd& q);
    void setIntegrator(const std::string& name, double accuracy);
    void setServoRate(double hz);
    void setSampled(bool sampled);
    void setFriction(bool on);
    void setTorqueLimits(bool on);
    void setJointLimits(bool on);

    /// Advances simulated time by `duration` ≥ 0. Throws SimulationError when the integrator
    /// fails; the state is then the last one reached.
    void advance(double duration);

    /// A tip impulse P = [linear (N·s); angular (N·m·s)] through the plant's inertia:
    /// Δq̇ = M⁻¹ Jᵀ P.
    void applyTipImpulse(const Vector6d& impulse);

    /// The model quantities at the current state (fast path, realized to Velocity).
    const OpSpaceData& model() const;
    SingularityReport singularity() const;
    /// The torques the actuator applies now, and how many servo ticks had a clamped joint.
    Eigen::VectorXd appliedTorque() const;
    long torqueLimitTicks() const;
    IntegratorStatistics integratorStatistics() const;
    /// Mechanical energy: kinetic (with the rotors' ½ q̇ᵀ M_add q̇) and potential.
    double kineticEnergy() const;
    double potentialEnergy() const;
    /// Work done by the actuators and by friction since the start (auxiliary states, Plant.h).
    double actuatorWork() const;
    double frictionWork() const;

  private:
    class Servo;
    class ServoHandler;
    void restartIntegrator();
    void applyServoInterval();

    SimulationOptions options_;
    ControlParameters params_;
    std::shared_ptr<const OpDynamicsPolicy> policy_;  // shared with the controllers made from it
    std::unique_ptr<Plant> plant_;
    std::unique_ptr<Servo> servo_;
    ServoHandler* handler_ = nullptr;  // owned by the plant's system
    SimTK::State state_;
    std::unique_ptr<SimTK::Integrator> integrator_;
    std::unique_ptr<SimTK::TimeStepper> stepper_;
    std::unique_ptr<class CvodeStepper> cvode_;  // instead of integrator_ for cvode-*
    std::unique_ptr<class Rk4Stepper> rk4_;      // instead of integrator_ for rk4
    mutable std::unique_ptr<OpSpaceData> scratch_;
};

}  // namespace osclab
