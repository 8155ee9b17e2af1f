#pragma once
// Advancing a Simbody system with SUNDIALS CVODE (6.4).
//
// CVODE integrates ẏ = f(t, y) for the system's continuous state y = [q; u; z]; f comes from
// Simbody: a working copy of the State takes (t, y), is realized to Acceleration, and gives
// getYDot(). Discrete variables (the held servo torque) stay fixed during a call, so the caller
// stops CVODE exactly at each servo tick (CVodeSetStopTime), updates them, and re-initializes.
//
//   BDF   (cvode-bdf):   Newton iteration with a dense direct linear solver (difference-quotient
//                        Jacobian), for stiff problems;
//   Adams (cvode-adams): fixed-point (functional) iteration, for non-stiff ones.

#include <exception>
#include <stdexcept>
#include <string>

#include "model/Simbody.h"
#include "simulation/Stepper.h"

namespace osclab {

class CvodeStepper : public Stepper {
  public:
    struct Statistics {
        long steps = 0, rhs_evaluations = 0, error_test_failures = 0, convergence_failures = 0;
    };

    /// rtol, atol > 0. Throws std::invalid_argument otherwise and std::runtime_error when CVODE
    /// cannot be set up.
    CvodeStepper(const SimTK::System& system, bool bdf, double rtol, double atol);
    ~CvodeStepper() override;
    CvodeStepper(const CvodeStepper&) = delete;
    CvodeStepper& operator=(const CvodeStepper&) = delete;

    std::string unsupported(const StepperConditions&) const override { return {}; }
    /// CVODE refuses an output time within roundoff of its current time.
    double timeResolution() const override { return 1e-12; }
    /// (Re)starts at `state` (time, continuous and discrete variables).
    void initialize(const SimTK::State& state) override;
    /// The state reached, to change in place (a servo sample: discrete variables), then restart()
    /// from it without copying a State.
    SimTK::State& updState() override { return state_; }
    void restart() override;
    /// Integrates to exactly t (CVODE's output and stop time; the horizon is not used). Throws
    /// std::runtime_error with CVODE's flag name and message on failure; state() is then the
    /// last step CVODE accepted.
    void advanceTo(double t, double horizon) override;
    /// The state at the time reached, realized to Velocity.
    const SimTK::State& state() const override { return state_; }
    IntegratorStatistics statistics() const override;
    const Statistics& cvodeStatistics() const { return stats_; }
    bool bdf() const { return bdf_; }
    /// The most internal steps one advanceTo may take (default 100000) before it fails with
    /// CV_TOO_MUCH_WORK. Takes effect at the next initialize().
    void setMaxSteps(long steps) { max_steps_ = steps; }

    /// ẏ at (t, y) from the system (the CVODE right-hand side): 0 on success, 1 for a
    /// recoverable failure (non-finite ẏ), −1 when Simbody throws.
    int evaluate(double t, const double* y, double* ydot) const;

    /// CVODE's own message for the last error (its error handler; nothing goes to stderr).
    void recordError(const char* function, const char* message) {
        last_error_ = std::string(function) + ": " + message;
    }

  private:
    void accumulateStatistics();
    void readCounters();
    // state_ ← (t, y) from CVODE's output vector, realized to Velocity.
    void takeOutput(double t);

    const SimTK::System& system_;
    bool bdf_;
    double rtol_, atol_;
    mutable SimTK::State state_;  // at the time reached; also the evaluations' work state
    void* context_ = nullptr;     // SUNContext
    void* cvode_ = nullptr;
    void* y_ = nullptr;       // N_Vector
    void* matrix_ = nullptr;  // SUNMatrix (BDF)
    void* linear_solver_ = nullptr;
    void* nonlinear_solver_ = nullptr;  // fixed point (Adams)
    Statistics stats_, base_;
    long max_steps_ = 100000;
    std::string last_error_;
    // What an evaluation threw (a controller's error, an interrupt): CVODE sees only -1, and
    // advanceTo throws it again, as it was, once CVODE has returned.
    mutable std::exception_ptr evaluation_error_;
};

}  // namespace osclab
