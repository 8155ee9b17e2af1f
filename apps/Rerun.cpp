// osclab rerun: a gather file run again from its sidecar, and compared with the original.
#include "shell/Rerun.h"

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "CommandLine.h"
#include "ExitCodes.h"

namespace {

const char* kUsage =
    "usage: osclab rerun FILE.csv.json [--out DIR] [--overwrite] [--controllers LIB.so]\n"
    "  Runs again what a gather file's sidecar describes (the model, every setting and the\n"
    "  session's commands with their times) and writes the gather file into DIR (default\n"
    "  rerun/) under its file name, with its sidecar, and nothing else anywhere: a file already\n"
    "  there is replaced only with --overwrite, the original never. FILE.csv names its\n"
    "  sidecar too.\n"
    "  --controllers LIB.so: the plugin a run's controllers of one's own came from (or MODULE.py,\n"
    "  the Python module), checked against the SHA-256 the sidecar records (a sidecar never\n"
    "  loads code by itself).\n"
    "  Compares it with the original: exit code 0 when they are byte-identical (or the original\n"
    "  is gone), 1 when they differ (the first differing line is named), 2 for bad input (not a\n"
    "  sidecar, one that records no commands, a model that is gone or changed).\n";

}  // namespace

int runRerun(int argc, char** argv) {
    std::string sidecar, out = "rerun";
    bool overwrite = false;
    std::vector<std::string> controllers;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (osclab::cli::isHelp(a)) {
            std::cout << kUsage;
            return 0;
        }
        if (a == "--out") {
            if (i + 1 >= argc) {
                std::cerr << "osclab rerun: --out: a folder is missing\n";
                return 2;
            }
            out = argv[++i];
        } else if (a == "--controllers") {
            if (i + 1 >= argc) {
                std::cerr << "osclab rerun: --controllers: a plugin library is missing\n";
                return 2;
            }
            controllers.push_back(argv[++i]);
        } else if (a == "--overwrite") {
            overwrite = true;
        } else if (a.rfind("--", 0) == 0 || !sidecar.empty()) {
            std::cerr << "osclab rerun: unknown argument '" << a << "'\n";
            return 2;
        } else {
            sidecar = a;
        }
    }
    if (sidecar.empty()) {
        std::cerr << "osclab rerun: usage: osclab rerun FILE.csv.json [--out DIR] [--overwrite]\n";
        return 2;
    }
    if (sidecar.size() > 4 && sidecar.compare(sidecar.size() - 4, 4, ".csv") == 0 &&
        std::filesystem::exists(sidecar + ".json"))
        sidecar += ".json";
    return osclab::cli::runProgram("osclab rerun", [&] {
        const osclab::RerunResult r =
            osclab::rerunGather(sidecar, out, std::cerr, overwrite, controllers);
        std::cout << "rerun: " << r.written << " (" << r.commands << " commands)";
        if (!r.compared) {
            std::cout << "; the original " << r.original << " is gone, nothing to compare\n";
            return 0;
        }
        if (r.identical) {
            std::cout << ", byte-identical to " << r.original << "\n";
            return 0;
        }
        std::cout << ", differs from " << r.original << " from " << r.difference << "\n";
        return 1;
    });
}
