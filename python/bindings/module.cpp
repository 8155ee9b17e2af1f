#include "Bindings.h"

PYBIND11_MODULE(_osclab, m) {
    m.doc() =
        "osclab: operational-space control of robot arms on Simbody (the compiled core; import "
        "osclab).";
    osclab::python::bindErrors(m);
    osclab::python::bindModel(m);
    osclab::python::bindTrajectory(m);
    osclab::python::bindSession(m);
    osclab::python::bindSweep(m);
    osclab::python::bindView(m);
    osclab::python::bindCommandLine(m);
}
