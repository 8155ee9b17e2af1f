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

#include <stdexcept>
#include <string>

#include "model/Simbody.h"

namespace osclab {

class CvodeStepper {
  public:
    struct Statistics {
        long steps = 0, rhs_evaluations = 0, error_test_failures = 0, convergence_failures = 0;
    };

    /// rtol, atol > 0. Throws std::invalid_argument otherwise and std::runtime_error when CVODE
    /// cannot be set up.
    CvodeStepper(const SimTK::System& system, bool bdf, double rtol, double atol);
    ~CvodeStepper();
    CvodeStepper(const CvodeStepper&) = delete;
    CvodeStepper& operator=(const CvodeStepper&) = delete;

    /// (Re)starts at `state` (time, continuous and discrete variables).
    void initialize(const SimTK::State& state);
    /// The state reached, to change in place (a servo sample: discrete variables), then restart()
    /// from it without copying a State.
    SimTK::State& updState() { return state_; }
    void restart();
    /// Integrates to exactly t_end (no discrete change in between). Throws std::runtime_error
    /// with CVODE's flag name and the time reached on failure; state() is then the last good one.
    void integrateTo(double t_end);
    /// The state at the time reached, realized to Velocity.
    const SimTK::State& state() const { return state_; }
    const Statistics& statistics() const { return stats_; }
    bool bdf() const { return bdf_; }

    /// ẏ at (t, y) from the system (the CVODE right-hand side): 0 on success, 1 for a
    /// recoverable failure (non-finite ẏ), −1 when Simbody throws.
    int evaluate(double t, const double* y, double* ydot) const;

    /// CVODE's own message for the last error (its error handler; nothing goes to stderr).
    void recordError(const char* function, const char* message) {
        last_error_ = std::string(function) + ": " + message;
    }

  private:
    void accumulateStatistics();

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
    std::string last_error_;
};

}  // namespace osclab
