// osclab plot: the Lab 4 study's figures for any gather files a user wrote with the shell.
#include <iostream>
#include <string>
#include <vector>

#include "CommandLine.h"
#include "ExitCodes.h"
#include "model/ModelFile.h"
#include "study/GatherPlots.h"

namespace {

using osclab::cli::UsageError;

const char* kUsage =
    "usage: osclab plot GATHER.csv [GATHER.csv ..] [--out DIR] [--model FILE] [--base LINK]\n"
    "                   [--tip LINK]\n"
    "  Figures (PNG and SVG) of gather files written with the shell's startgather, in the runs'\n"
    "  own time: tip path, the path against the desired one, the tracking error, speed,\n"
    "  acceleration, angular speed, torque against the actuator limits and energy flow, into\n"
    "  DIR (default plots). Each file's model (its torque limits) is the one its sidecar\n"
    "  names, unless --model; each file has one colour, each curve its own dash pattern.\n";

}  // namespace

int runPlot(int argc, char** argv) {
    return osclab::cli::runProgram(
        "osclab plot",
        [&] {
            std::vector<std::string> files;
            std::string out = "plots";
            osclab::cli::ModelChoice model;
            for (int i = 0; i < argc; ++i) {
                const std::string a = argv[i];
                if (osclab::cli::isHelp(a))
                    throw osclab::cli::HelpRequested{std::string(kUsage) +
                                                     osclab::cli::kModelFlags};
                if (model.take(argc, argv, i)) continue;
                if (a == "--out") {
                    if (i + 1 >= argc) throw UsageError(a + ": a value is missing");
                    out = argv[++i];
                } else if (a.rfind("--", 0) == 0) {
                    throw UsageError("unknown argument '" + a + "'");
                } else {
                    files.push_back(a);
                }
            }
            if (files.empty())
                throw UsageError("no gather file given (usage: osclab plot GATHER.csv ..)");
            std::vector<osclab::RobotModel> models;
            for (const std::string& f : files)
                models.push_back(osclab::cli::modelForGather(model, f, "plot").load());
            const osclab::GatherPlotFiles written = osclab::plotGatherFiles(files, models, out);
            std::cout << "wrote " << written.count() << " files in " << out << " ("
                      << written.figures.size() / 2 << " figures as PNG and SVG, "
                      << written.data.size() << " data files)\n";
            return 0;
        },
        osclab::cli::kRuntimeErrorIsInput);  // an unreadable or foreign gather file
}
