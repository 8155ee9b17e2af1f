// osclab's command line in the Python module's process (osclab._osclab._command_line): what the
// programs hand a command line with a Python controller module to (apps/PythonHandOff.h), and
// what `python3 -m osclab` runs. The same C++ programs, with this module's loader of controller
// modules installed; the GIL released while they run (a controller's call takes it), and a
// ControllerWatch ending a controller's call that never returns once its run is interrupted.
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "Bindings.h"
#include "OsclabMain.h"
#include "StudyPrograms.h"

namespace py = pybind11;

namespace osclab::python {

void bindCommandLine(py::module_& m) {
    m.def(
        "_command_line",
        [](std::vector<std::string> words) {
            if (words.empty()) raiseError("_command_line: no program named");
            std::vector<char*> argv;
            for (std::string& w : words) argv.push_back(w.data());
            argv.push_back(nullptr);
            const int argc = static_cast<int>(words.size());
            const std::string program = words.front();
            const py::gil_scoped_release release;
            const ControllerWatch watch;
            if (program.rfind("study_", 0) == 0) return cli::studyMain(program, argc, argv.data());
            return cli::osclabMain(argc, argv.data());
        },
        py::arg("argv"),
        "Runs osclab's command line in this process: argv[0] 'osclab' (then its subcommand) or a "
        "study program's name (study_robustness, ...); returns the exit code. `--controllers "
        "MODULE.py` imports the module here (docs/controllers.md, \"From the command line\").");
}

}  // namespace osclab::python
