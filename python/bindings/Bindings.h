#pragma once
// The Python module `osclab._osclab`, one file per area as Pinocchio's bindings/python is laid
// out: model (models, the quantities `osclab inspect` prints), trajectory (orientations, E and
// E⁺), session (the Session, poses, the Recorder), sweep (specs, runs, tables), view (the 3-D view
// of recorded runs). Errors (errors.cpp) are translated once for all: bad input raises osclab.Error
// (a ValueError) with the shell's one line.

#include <pybind11/pybind11.h>

#include <atomic>
#include <string>
#include <thread>

namespace osclab {
class Session;
}

namespace osclab::python {

void bindErrors(pybind11::module_& m);
void bindModel(pybind11::module_& m);
void bindTrajectory(pybind11::module_& m);
void bindSession(pybind11::module_& m);
/// The Session's contact and force methods (force.cpp), on the class bindSession made.
void bindForce(pybind11::class_<Session>& s);
/// Controllers of one's own in Python (controller.cpp): osclab.ControllerInput, ...
/// ControllerStart and the Session's add_controller, start_controller, load_controllers, step.
void bindController(pybind11::module_& m, pybind11::class_<Session>& s);
/// Raises again the exception a Python controller raised, when `what` (a ControllerError's
/// message) is the run's end it caused; false when there is none.
bool restorePendingControllerError(const std::string& what);
/// In a signal handler: when a Python controller's code is running, asks Python to raise
/// KeyboardInterrupt in it and returns true.
bool interruptsController();
/// Session::setControllerModuleLoader's loader (controller.cpp): `--controllers mine.py` imports
/// the file once per process and registers the controllers its osclab_controllers() returns.
void installControllerModuleLoader();
/// While it lives (made and destroyed with the GIL released: osclab's command line under Python,
/// run_sweep), a Python controller's call that does not return while its session's interrupt
/// flag is raised (Ctrl-C, a sweep case past its timeout) gets KeyboardInterrupt raised in its
/// thread, which ends the run as the controller's exception.
class ControllerWatch {
  public:
    ControllerWatch();
    ~ControllerWatch();
    ControllerWatch(const ControllerWatch&) = delete;
    ControllerWatch& operator=(const ControllerWatch&) = delete;

  private:
    void watch();
    std::atomic<bool> stop_{false};
    std::thread thread_;
};
/// osclab's command line (`osclab ...`, `study_...`) in this process (cli.cpp), for the programs'
/// hand-off of a command line with a Python controller module and `python3 -m osclab`.
void bindCommandLine(pybind11::module_& m);
void bindSweep(pybind11::module_& m);
void bindView(pybind11::module_& m);

/// Raises osclab.Error (a ValueError) with `message`.
[[noreturn]] void raiseError(const std::string& message);

}  // namespace osclab::python
