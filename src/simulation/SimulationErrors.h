#pragma once
// How a run ends early: the errors the simulation throws (Simulation.h, the steppers), in a
// header of their own without Simbody, so that the public API (session/Session.h) names them. A
// Session lets the first three through as they are and turns an interrupt into SessionError.

#include <stdexcept>

namespace osclab {

/// The integrator failed (too much work, error-test failures, a non-finite state); what() says
/// which and when.
class SimulationError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// The motion left every physical bound (Simulation.h: a non-finite state, a joint speed or
/// torque beyond its bound, or the integrator's steps collapsing); what() says which and when.
class DivergenceError : public SimulationError {
  public:
    using SimulationError::SimulationError;
};

/// The sensed contact force passed the safety bound (Simulation::setForceBound): the run stops
/// at that servo tick; what() says when and how large it was.
class ForceBoundExceeded : public SimulationError {
  public:
    using SimulationError::SimulationError;
};

/// A controller of one's own (control/UserController.h) threw, or returned a torque of the wrong
/// size or not finite: the run stops at that tick; what() names the controller and the tick.
class ControllerError : public SimulationError {
  public:
    using SimulationError::SimulationError;
};

/// The run was interrupted (Ctrl-C) between two of the integrator's internal steps; the state is
/// the last one it accepted, and advancing again continues from there.
class SimulationInterrupted : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

}  // namespace osclab
