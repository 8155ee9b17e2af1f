#pragma once
// One interface for every integrator the driver can use (Simulation.h): Simbody's own
// (SimbodyStepper), SUNDIALS CVODE (CvodeStepper), and on osclab's own joint-space dynamics the
// fixed-step RK4 (Rk4Stepper) and the error-controlled Dormand-Prince 5(4) (Dopri5Stepper).
//
// A stepper integrates the plant's continuous state with its discrete variables (the held servo
// torque) fixed. The driver's tick loop stops it at every servo tick, changes the discrete state
// in place (updState) and restarts it; in continuous mode it advances straight to the end.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/OperationalSpace.h"
#include "simulation/SimulationErrors.h"

namespace osclab {

/// Called by a stepper between its internal steps (every Stepper::kWatchSteps of them) with the
/// state reached; throws to stop the stepper there (an interrupt, a divergence).
using StepWatch = std::function<void(const SimTK::State&)>;

/// Work done by the integrator since it was made.
struct IntegratorStatistics {
    long steps = 0;
    long evaluations = 0;  ///< derivative evaluations (realizations to Acceleration)
    long error_test_failures = 0;
};

/// What the simulation asks of an integrator, which some cannot do.
struct StepperConditions {
    bool sampled = true;        ///< zero-order-hold servo (false: control evaluated continuously)
    bool friction = false;      ///< joint friction on
    bool joint_limits = false;  ///< joint-limit stops on
    bool contact = false;       ///< a scene's contact in the plant
};

/// The model the servo computed at its last sample, when `state` is still that sample's state;
/// nullptr otherwise (Rk4Stepper reuses it for its first stage).
class SampledModel {
  public:
    virtual ~SampledModel() = default;
    virtual const OpSpaceData* modelAt(const SimTK::State& state) const = 0;
};

class Stepper {
  public:
    virtual ~Stepper() = default;

    /// Why this integrator cannot run under `c`, in one line; empty when it can.
    virtual std::string unsupported(const StepperConditions& c) const = 0;
    /// Whether state() is realized by Simbody (to Velocity). False for a stepper that integrates
    /// (q, q̇) outside Simbody (rk4): the servo then computes the model from (q, q̇).
    virtual bool realizesState() const { return true; }
    /// The shortest interval (s) this stepper can advance; the tick loop takes a time within it
    /// of a servo tick as the tick. 0: any positive step (the tick is then reached exactly).
    virtual double timeResolution() const { return 0.0; }
    /// Whether the stepper's time is the servo's clock: a time it reaches within its resolution
    /// of a tick is relabelled as exactly that tick (rk4, one step per period).
    virtual bool alignsToTicks() const { return false; }

    /// (Re)starts at `state`: time, continuous and discrete variables.
    virtual void initialize(const SimTK::State& state) = 0;
    /// Advances to exactly t > state().getTime() with the discrete variables fixed. `horizon`
    /// ≥ t is where the caller is headed past t (Simbody's integrators take it as their report
    /// time: it informs CPodes' first step). Throws SimulationError when the integrator fails;
    /// state() is then the last accepted state.
    virtual void advanceTo(double t, double horizon) = 0;
    /// The state reached.
    virtual const SimTK::State& state() const = 0;
    /// The state reached, for a change of its discrete variables in place (a servo sample);
    /// restart() must follow.
    virtual SimTK::State& updState() = 0;
    /// Continues from updState() after its discrete variables changed.
    virtual void restart() = 0;
    /// The plant's joint-space model (geometry, J, M, b, G and the velocity products: what
    /// computeJointSpaceDynamics fills) at exactly (q, q̇) when the stepper's last evaluation
    /// was there, as a first-same-as-last method's is at the state it reached (dopri5); null
    /// otherwise. The servo completes it (completeOperationalSpace) instead of computing it
    /// again; it must not change M, b or G.
    virtual OpSpaceData* modelAt(const Eigen::VectorXd& /*q*/, const Eigen::VectorXd& /*dq*/) {
        return nullptr;
    }
    virtual IntegratorStatistics statistics() const = 0;

    /// The watch called between internal steps of one advanceTo (null: none). Steppers whose
    /// advanceTo takes a bounded number of steps (CVODE: its step limit; rk4: one) need not call
    /// it.
    void setWatch(StepWatch watch) { watch_ = std::move(watch); }
    /// How many internal steps a stepper takes between calls of the watch.
    static constexpr int kWatchSteps = 50;

  protected:
    void watch(const SimTK::State& s) const {
        if (watch_) watch_(s);
    }

  private:
    StepWatch watch_;
};

/// "rkm", "rk3", "rk2", "euler", "semi-euler2", "verlet", "cpodes-bdf", "cpodes-adams" (Simbody's
/// integrators), "cvode-bdf", "cvode-adams" (SUNDIALS CVODE, tolerances cvodeTolerance()), "rk4"
/// (one fixed RK4 step per servo period on osclab's dynamics of the plant: sampled servo only, no
/// joint-limit stops or friction; the accuracy setting is not used), "dopri5" (Dormand-Prince 5(4)
/// with error control on osclab's dynamics of the plant: sampled servo only, no joint-limit stops,
/// friction or contact).
const std::vector<std::string>& integratorNames();

/// Throws std::invalid_argument naming the allowed integrators unless `name` is one of them.
void requireIntegratorName(const std::string& name);

/// CVODE's rtol = atol for an accuracy setting: accuracy/√ny. Simbody's integrators hold the
/// largest weighted local error below `accuracy` (a max norm); CVODE tests a weighted RMS norm,
/// which for ny states allows up to √ny times more in one component. Scaling by 1/√ny gives the
/// setting the same meaning for both.
double cvodeTolerance(double accuracy, int ny);

/// The integrator `name` for the plant's system at `accuracy` (0 < accuracy; ny the system's
/// number of continuous states). `sampled` serves rk4's first stage and may be null. Throws
/// std::invalid_argument for an unknown name or a bad accuracy, naming the allowed values.
std::unique_ptr<Stepper> makeStepper(const Plant& plant, const std::string& name, double accuracy,
                                     int ny, const SampledModel* sampled);

}  // namespace osclab
