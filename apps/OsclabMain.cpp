// osclab: operational-space control of robot arms on Simbody. Subcommand dispatch only (the main
// of the program, apps/osclab_main.cpp, and of its hand-off to Python, python/bindings/cli.cpp).
#include "OsclabMain.h"

#include <cstring>
#include <iostream>
#include <string>

#include "CommandLine.h"
#include "PythonHandOff.h"
#include "Version.h"
#include "io/Files.h"

int runInspect(int argc, char** argv);  // Inspect.cpp
int runPlan(int argc, char** argv);     // Plan.cpp
int runShell(int argc, char** argv);    // ShellCommand.cpp
int runScriptCommand(int argc, char** argv);
int runPlot(int argc, char** argv);          // Plot.cpp
int runView(int argc, char** argv);          // View.cpp
int runExportUrdf(int argc, char** argv);    // ExportUrdf.cpp
int runSweepCommand(int argc, char** argv);  // Sweep.cpp
int runRerun(int argc, char** argv);         // Rerun.cpp
int runLab4Command(int argc, char** argv);   // Lab4Command.cpp
int runCheckCommand(int argc, char** argv);  // Lab4Command.cpp

namespace {

void usage(std::ostream& out) {
    out << "usage: osclab COMMAND [ARGS]\n"
           "commands:\n"
           "  inspect --q Q1..Qn [--dq ...] [--ddq ...] [--model FILE] [--deg] [--json] [--sbound "
           "S]\n"
           "          [--orientation NAME]\n"
           "          kinematics, dynamics and operational-space model at one state\n"
           "  plan    --from X... --to X... [--orientation NAME] [--vmax V] [--amax A] [--wmax W]\n"
           "          [--rate HZ] [--spline exact|lab]: the cubic-spline trajectory as CSV "
           "(angles\n"
           "          typed in degrees)\n"
           "  shell   [--model FILE] [--out DIR]: the lab's command shell (type help)\n"
           "  run     SCRIPT [--out DIR] [--model FILE] [--keep-going]: run a script of shell "
           "commands\n"
           "  plot    GATHER.csv [..] [--out DIR] [--model FILE]: figures of gather files\n"
           "  view    GATHER.csv [..] [--model FILE] [--out FILE.html] [--layout side|overlay]:\n"
           "          an animated 3-D view of gather files, one self-contained page\n"
           "  export-urdf [--model FILE] [--out FILE.urdf]: any model as URDF and its YAML "
           "overlay\n"
           "  sweep   SPEC.yaml --out DIR [--shard I/N] [--jobs J] [--resume], or sweep merge\n"
           "          DIR... --out FILE: a parameter sweep's cases, in shards and jobs\n"
           "  rerun   FILE.csv.json [--out DIR]: a gather file run again from its sidecar, and\n"
           "          compared with the original\n"
           "  lab4 init DIR [--python]: a student's Lab 4 project, the handout's functions as "
           "stubs\n"
           "  check lab4 DIR [--out OUT]: grades a student's Lab 4 controllers against the "
           "handout\n"
           "  --version  osclab's version and commit\n"
           "  help    this text (each command also answers --help)\n";
}

}  // namespace

int osclab::cli::osclabMain(int argc, char** argv) {
    osclab::io::reportFileSizeLimitAsError();  // a write past ulimit -f fails, reported
    keepCommandLine("osclab", argc, argv);
    try {  // a Python controller module: the same command line under Python
        handOffToPythonIfNeeded(controllersGiven(argc, argv));
    } catch (const UsageError& e) {
        std::cerr << "osclab: " << e.what() << "\n";
        return 2;
    }
    if (argc < 2) {
        usage(std::cerr);
        return 2;
    }
    const std::string cmd = argv[1];
    if (cmd == "inspect") return runInspect(argc - 2, argv + 2);
    if (cmd == "plan") return runPlan(argc - 2, argv + 2);
    if (cmd == "shell") return runShell(argc - 2, argv + 2);
    if (cmd == "run") return runScriptCommand(argc - 2, argv + 2);
    if (cmd == "plot") return runPlot(argc - 2, argv + 2);
    if (cmd == "view") return runView(argc - 2, argv + 2);
    if (cmd == "export-urdf") return runExportUrdf(argc - 2, argv + 2);
    if (cmd == "sweep") return runSweepCommand(argc - 2, argv + 2);
    if (cmd == "rerun") return runRerun(argc - 2, argv + 2);
    if (cmd == "lab4") return runLab4Command(argc - 2, argv + 2);
    if (cmd == "check") return runCheckCommand(argc - 2, argv + 2);
    if (cmd == "--version" || cmd == "version") {
        std::cout << "osclab " << osclab::version() << " (" << osclab::commit() << ")\n";
        return 0;
    }
    if (cmd == "help" || cmd == "--help" || cmd == "-h") {
        usage(std::cout);
        return 0;
    }
    std::cerr << "osclab: unknown command '" << cmd << "'\n";
    usage(std::cerr);
    return 2;
}
