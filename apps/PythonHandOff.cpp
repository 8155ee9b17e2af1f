// The hand-off of a command line with a Python controller module to /usr/bin/python3
// (apps/PythonHandOff.h).
#include "PythonHandOff.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "CommandLine.h"
#include "model/ModelFile.h"
#include "session/Session.h"

namespace osclab::cli {

namespace {

std::string g_program = "osclab";
std::vector<std::string> g_arguments;

// What /usr/bin/python3 runs: the osclab module's command line with the program's arguments, or
// one line (exit 2) when it cannot import the module.
constexpr const char* kPythonMain =
    "import sys\n"
    "try:\n"
    "    from osclab import _osclab\n"
    "except ImportError as e:\n"
    "    sys.stderr.write(sys.argv[1] + ': --controllers: a Python controller module needs the '\n"
    "                     'osclab Python module, which /usr/bin/python3 cannot import (' + str(e) "
    "+\n"
    "                     '): build it (OSCLAB_BUILD_PYTHON) or name it in PYTHONPATH, '\n"
    "                     'docs/python.md\\n')\n"
    "    sys.exit(2)\n"
    "sys.exit(_osclab._command_line(sys.argv[1:]))\n";

// Set in the interpreter's environment: a second hand-off from there is a loop, refused.
constexpr const char* kHandedOff = "OSCLAB_HANDED_OFF_TO_PYTHON";

}  // namespace

void keepCommandLine(const std::string& program, int argc, char** argv) {
    g_program = program;
    g_arguments.assign(argv + std::min(argc, 1), argv + argc);
}

std::vector<std::string> controllersGiven(int argc, char** argv) {
    std::vector<std::string> given;
    for (int i = 0; i + 1 < argc; ++i)
        if (std::string(argv[i]) == "--controllers") given.push_back(argv[i + 1]);
    return given;
}

void handOffToPythonIfNeeded(const std::vector<std::string>& controllers) {
    const auto module =
        std::find_if(controllers.begin(), controllers.end(),
                     [](const std::string& c) { return Session::isControllerModule(c); });
    if (module == controllers.end() || Session::canLoadControllerModules()) return;
    if (std::getenv(kHandedOff) != nullptr) {
        throw UsageError("--controllers " + *module +
                         ": the osclab Python module did not take the Python controller module "
                         "(handed off once already)");
    }
    std::string path = pythonDirectory();
    if (!path.empty()) {
        const char* old = std::getenv("PYTHONPATH");
        if (old != nullptr && *old != '\0') path += std::string(":") + old;
        ::setenv("PYTHONPATH", path.c_str(), 1);
    }
    ::setenv(kHandedOff, "1", 1);
    std::vector<std::string> words = {"/usr/bin/python3", "-c", kPythonMain, g_program};
    words.insert(words.end(), g_arguments.begin(), g_arguments.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    std::cout.flush();
    std::cerr.flush();
    ::execv(argv[0], argv.data());
    const int error = errno;
    ::unsetenv(kHandedOff);
    throw UsageError("--controllers " + *module +
                     ": a Python controller module runs under /usr/bin/python3, which cannot be "
                     "started (" +
                     std::strerror(error) + ")");
}

}  // namespace osclab::cli
