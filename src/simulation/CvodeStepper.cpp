#include "simulation/CvodeStepper.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <sstream>

namespace osclab {

namespace {

void check(int flag, const char* what) {
    if (flag < 0) {
        throw std::runtime_error(std::string("CVODE ") + what +
                                 " failed: " + CVodeGetReturnFlagName(flag));
    }
}

// The CVODE right-hand side: forwards to the stepper passed as user data.
int rhsCallback(realtype t, N_Vector y, N_Vector ydot, void* user) {
    return static_cast<const CvodeStepper*>(user)->evaluate(t, N_VGetArrayPointer(y),
                                                            N_VGetArrayPointer(ydot));
}

// CVODE's error messages go into the stepper's exception instead of stderr.
void errorCallback(int, const char*, const char* function, char* message, void* user) {
    static_cast<CvodeStepper*>(user)->recordError(function, message);
}

}  // namespace

int CvodeStepper::evaluate(double t, const double* y, double* ydot) const {
    // The stepper's own state serves the evaluations: integrateTo() sets it from CVODE's y at the
    // end, so nothing is copied per evaluation or per restart.
    SimTK::State& s = state_;
    const int n = s.getNY();
    s.setTime(t);
    SimTK::Vector& Y = s.updY();
    for (int i = 0; i < n; ++i) Y[i] = y[i];
    try {
        system_.realize(s, SimTK::Stage::Acceleration);
    } catch (const std::exception&) {
        evaluation_error_ = std::current_exception();
        return -1;  // unrecoverable: CVODE reports CV_RHSFUNC_FAIL, advanceTo throws it again
    }
    const SimTK::Vector& Yd = s.getYDot();
    for (int i = 0; i < n; ++i) {
        ydot[i] = Yd[i];
        if (!std::isfinite(ydot[i])) return 1;  // recoverable: CVODE retries a smaller step
    }
    return 0;
}

CvodeStepper::CvodeStepper(const SimTK::System& system, bool bdf, double rtol, double atol)
    : system_(system), bdf_(bdf), rtol_(rtol), atol_(atol) {
    if (!(rtol > 0) || !(atol > 0) || !std::isfinite(rtol) || !std::isfinite(atol)) {
        throw std::invalid_argument("CVODE: expected finite tolerances > 0, got rtol " +
                                    std::to_string(rtol) + ", atol " + std::to_string(atol));
    }
    SUNContext ctx = nullptr;
    if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
    context_ = ctx;
}

CvodeStepper::~CvodeStepper() {
    if (cvode_ != nullptr) CVodeFree(&cvode_);
    if (nonlinear_solver_ != nullptr)
        SUNNonlinSolFree(static_cast<SUNNonlinearSolver>(nonlinear_solver_));
    if (linear_solver_ != nullptr) SUNLinSolFree(static_cast<SUNLinearSolver>(linear_solver_));
    if (matrix_ != nullptr) SUNMatDestroy(static_cast<SUNMatrix>(matrix_));
    if (y_ != nullptr) N_VDestroy(static_cast<N_Vector>(y_));
    if (context_ != nullptr) {
        SUNContext ctx = static_cast<SUNContext>(context_);
        SUNContext_Free(&ctx);
    }
}

void CvodeStepper::restart() {
    accumulateStatistics();
    const int n = state_.getNY();
    realtype* y = N_VGetArrayPointer(static_cast<N_Vector>(y_));
    for (int i = 0; i < n; ++i) y[i] = state_.getY()[i];
    check(CVodeReInit(cvode_, state_.getTime(), static_cast<N_Vector>(y_)), "reinit");
    system_.realize(state_, SimTK::Stage::Velocity);
}

void CvodeStepper::initialize(const SimTK::State& state) {
    state_ = state;
    const int n = state.getNY();
    SUNContext ctx = static_cast<SUNContext>(context_);
    if (cvode_ == nullptr) {
        y_ = N_VNew_Serial(n, ctx);
        realtype* y = N_VGetArrayPointer(static_cast<N_Vector>(y_));
        for (int i = 0; i < n; ++i) y[i] = state.getY()[i];
        cvode_ = CVodeCreate(bdf_ ? CV_BDF : CV_ADAMS, ctx);
        if (cvode_ == nullptr) throw std::runtime_error("CVodeCreate failed");
        check(CVodeInit(cvode_, rhsCallback, state.getTime(), static_cast<N_Vector>(y_)), "init");
        check(CVodeSetUserData(cvode_, this), "user data");
        check(CVodeSetErrHandlerFn(cvode_, errorCallback, this), "error handler");
        check(CVodeSStolerances(cvode_, rtol_, atol_), "tolerances");
        check(CVodeSetMaxNumSteps(cvode_, max_steps_), "max steps");
        if (bdf_) {
            matrix_ = SUNDenseMatrix(n, n, ctx);
            linear_solver_ =
                SUNLinSol_Dense(static_cast<N_Vector>(y_), static_cast<SUNMatrix>(matrix_), ctx);
            check(CVodeSetLinearSolver(cvode_, static_cast<SUNLinearSolver>(linear_solver_),
                                       static_cast<SUNMatrix>(matrix_)),
                  "linear solver");
        } else {
            nonlinear_solver_ = SUNNonlinSol_FixedPoint(static_cast<N_Vector>(y_), 0, ctx);
            check(
                CVodeSetNonlinearSolver(cvode_, static_cast<SUNNonlinearSolver>(nonlinear_solver_)),
                "nonlinear solver");
        }
    } else {
        accumulateStatistics();
        realtype* y = N_VGetArrayPointer(static_cast<N_Vector>(y_));
        for (int i = 0; i < n; ++i) y[i] = state.getY()[i];
        check(CVodeReInit(cvode_, state.getTime(), static_cast<N_Vector>(y_)), "reinit");
    }
    system_.realize(state_, SimTK::Stage::Velocity);
}

void CvodeStepper::accumulateStatistics() {
    // CVodeReInit resets CVODE's counters: keep the totals.
    long v = 0;
    CVodeGetNumSteps(cvode_, &v);
    base_.steps += v;
    CVodeGetNumRhsEvals(cvode_, &v);
    base_.rhs_evaluations += v;
    CVodeGetNumErrTestFails(cvode_, &v);
    base_.error_test_failures += v;
    CVodeGetNumNonlinSolvConvFails(cvode_, &v);
    base_.convergence_failures += v;
    stats_ = base_;
}

void CvodeStepper::readCounters() {
    long v = 0;
    CVodeGetNumSteps(cvode_, &v);
    stats_.steps = base_.steps + v;
    CVodeGetNumRhsEvals(cvode_, &v);
    stats_.rhs_evaluations = base_.rhs_evaluations + v;
    CVodeGetNumErrTestFails(cvode_, &v);
    stats_.error_test_failures = base_.error_test_failures + v;
    CVodeGetNumNonlinSolvConvFails(cvode_, &v);
    stats_.convergence_failures = base_.convergence_failures + v;
}

void CvodeStepper::takeOutput(double t) {
    const realtype* y = N_VGetArrayPointer(static_cast<N_Vector>(y_));
    state_.setTime(t);
    SimTK::Vector& Y = state_.updY();
    for (int i = 0; i < state_.getNY(); ++i) Y[i] = y[i];
    system_.realize(state_, SimTK::Stage::Velocity);
}

void CvodeStepper::advanceTo(double t_end, double) {
    if (t_end <= state_.getTime()) return;
    evaluation_error_ = nullptr;
    check(CVodeSetStopTime(cvode_, t_end), "stop time");
    realtype t = state_.getTime();
    const int flag = CVode(cvode_, t_end, static_cast<N_Vector>(y_), &t, CV_NORMAL);
    readCounters();
    // Success or failure, CVODE's output is its last accepted step (at t_end on success): the
    // evaluations wrote their trial points into state_, so it is reset from that output.
    takeOutput(t);
    if (flag < 0 && evaluation_error_) {
        const std::exception_ptr e = evaluation_error_;
        evaluation_error_ = nullptr;
        std::rethrow_exception(e);
    }
    if (flag < 0) {
        std::ostringstream msg;
        msg << CVodeGetReturnFlagName(flag);
        if (!last_error_.empty()) msg << " (" << last_error_ << ")";
        throw std::runtime_error(msg.str());
    }
}

IntegratorStatistics CvodeStepper::statistics() const {
    IntegratorStatistics st;
    st.steps = stats_.steps;
    st.evaluations = stats_.rhs_evaluations;
    st.error_test_failures = stats_.error_test_failures;
    return st;
}

}  // namespace osclab
