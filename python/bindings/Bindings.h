#pragma once
// The Python module `osclab._osclab`, one file per area as Pinocchio's bindings/python is laid
// out: model (models, the quantities `osclab inspect` prints), trajectory (orientations, E and
// E⁺), session (the Session, poses, the Recorder), sweep (specs, runs, tables), view (the 3-D view
// of recorded runs). Errors (errors.cpp) are translated once for all: bad input raises osclab.Error
// (a ValueError) with the shell's one line.

#include <pybind11/pybind11.h>

#include <string>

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
void bindSweep(pybind11::module_& m);
void bindView(pybind11::module_& m);

/// Raises osclab.Error (a ValueError) with `message`.
[[noreturn]] void raiseError(const std::string& message);

}  // namespace osclab::python
