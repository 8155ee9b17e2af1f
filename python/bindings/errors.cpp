#include <regex>
#include <stdexcept>

#include "Bindings.h"
#include "io/Files.h"
#include "model/ModelFile.h"
#include "model/UrdfExport.h"
#include "session/Session.h"
#include "shell/Rerun.h"
#include "simulation/SimulationErrors.h"
#include "simulation/Stepper.h"
#include "sweep/SweepRun.h"
#include "sweep/SweepSpec.h"
#include "trajectory/Orientation.h"
#include "trajectory/PoseInput.h"
#include "view/ViewerPage.h"

namespace py = pybind11;

namespace osclab::python {

namespace {
PyObject* g_error = nullptr;       // osclab.Error(ValueError): bad input
PyObject* g_failure = nullptr;     // osclab.Failure(OSError): a file the disk did not take
PyObject* g_simulation = nullptr;  // osclab.SimulationError(RuntimeError): the integrator failed
PyObject* g_divergence = nullptr;  // osclab.DivergenceError(SimulationError): a run diverged

// "wait: the motion diverged at t = 0.123 s: joint 3 turns at …": the time and the joint.
void raiseDivergence(const std::string& what) {
    static const std::regex at(R"(diverged at t = ([-+0-9.eE]+) s: joint ([0-9]+))");
    py::object e = py::reinterpret_borrow<py::object>(g_divergence)(what);
    std::smatch match;
    const bool found = std::regex_search(what, match, at);
    e.attr("t") = found ? py::cast(std::stod(match[1].str())) : py::none();
    e.attr("joint") = found ? py::cast(std::stoi(match[2].str())) : py::none();
    PyErr_SetObject(g_divergence, e.ptr());
}
}  // namespace

void raiseError(const std::string& message) { throw SessionError(message); }

void bindErrors(py::module_& m) {
    g_error = PyErr_NewExceptionWithDoc(
        "osclab.Error",
        "Bad input (a value out of its range, a malformed model, an unreachable goal): the one "
        "line the shell prints for it. Nothing changed.",
        PyExc_ValueError, nullptr);
    g_failure = PyErr_NewExceptionWithDoc(
        "osclab.Failure",
        "A file the disk did not take: the recording is whole up to its last row.", PyExc_OSError,
        nullptr);
    g_simulation = PyErr_NewExceptionWithDoc(
        "osclab.SimulationError",
        "A run the integrator could not carry on (its steps collapsed, it failed): the state is "
        "the last one reached.",
        PyExc_RuntimeError, nullptr);
    g_divergence = PyErr_NewExceptionWithDoc(
        "osclab.DivergenceError",
        "A run that diverged: .t (s) and .joint (1-based) say where; the state is the last one "
        "reached.",
        g_simulation, nullptr);
    m.attr("Error") = py::handle(g_error);
    m.attr("Failure") = py::handle(g_failure);
    m.attr("SimulationError") = py::handle(g_simulation);
    m.attr("DivergenceError") = py::handle(g_divergence);

    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const SessionFailure& e) {
            PyErr_SetString(g_failure, e.what());
        } catch (const SessionError& e) {
            const std::string what = e.what();
            // A divergence is not a SessionError: Session::run lets the DivergenceError through.
            PyErr_SetString(isInterruption(what) ? PyExc_KeyboardInterrupt : g_error, what.c_str());
        } catch (const DivergenceError& e) {
            raiseDivergence(e.what());
        } catch (const ControllerError& e) {  // a Python controller's own exception, if it was
            if (!restorePendingControllerError(e.what())) PyErr_SetString(g_simulation, e.what());
        } catch (const SimulationError& e) {
            PyErr_SetString(g_simulation, e.what());
        } catch (const SimulationInterrupted& e) {
            PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
        } catch (const RerunError& e) {
            PyErr_SetString(g_error, e.what());
        } catch (const sweep::SweepFailure& e) {
            PyErr_SetString(g_failure, e.what());
        } catch (const sweep::SpecError& e) {
            PyErr_SetString(g_error, e.what());
        } catch (const io::FileError& e) {
            PyErr_SetString(g_failure, e.what());
        } catch (const view::ViewError& e) {
            PyErr_SetString(g_error, e.what());
        } catch (const ModelError& e) {
            PyErr_SetString(g_error, e.what());
        } catch (const ExportError& e) {
            PyErr_SetString(g_error, e.what());
        } catch (const PoseInputError& e) {
            PyErr_SetString(g_error, e.what());
        } catch (const RepresentationSingular& e) {
            PyErr_SetString(g_error, e.what());
        } catch (const std::invalid_argument& e) {
            PyErr_SetString(g_error, e.what());
        }
    });
}

}  // namespace osclab::python
