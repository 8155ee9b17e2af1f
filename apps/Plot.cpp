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
    "                   [--tip LINK] [--absolute]\n"
    "  Figures (PNG and SVG) of gather files written with the shell's startgather: tip path,\n"
    "  the path against the desired one, the tracking error, speed, acceleration, angular\n"
    "  speed, torque against the actuator limits and energy flow, into DIR (default plots).\n"
    "  Time runs from each file's first row, so runs gathered one after another start together\n"
    "  (--absolute: the session's clock, as the files have it). Each file's model (its torque\n"
    "  limits) is the one its sidecar names, unless --model; each file has one colour, each\n"
    "  curve its own dash pattern.\n";

}  // namespace

int runPlot(int argc, char** argv) {
    return osclab::cli::runProgram(
        "osclab plot",
        [&] {
            std::vector<std::string> files;
            std::string out = "plots";
            osclab::cli::ModelChoice model;
            osclab::GatherPlotOptions options;
            for (int i = 0; i < argc; ++i) {
                const std::string a = argv[i];
                if (osclab::cli::isHelp(a))
                    throw osclab::cli::HelpRequested{std::string(kUsage) +
                                                     osclab::cli::kModelFlags};
                if (model.take(argc, argv, i)) continue;
                if (a == "--absolute") {
                    options.absolute_time = true;
                } else if (a == "--out") {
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
            const osclab::GatherPlotFiles written =
                osclab::plotGatherFiles(files, models, out, options);
            std::cout << "wrote " << written.count() << " files in " << out << " ("
                      << written.figures.size() / 2 << " figures as PNG and SVG, "
                      << written.data.size() << " data files)\n";
            return 0;
        },
        osclab::cli::kRuntimeErrorIsInput);  // an unreadable or foreign gather file
}
