// study_redundancy: the null space of two 7-joint arms (Franka FR3, KUKA iiwa 14) under track and
// goto: dynamic consistency, self-motion, the energy of the null-space torques, and a
// three-level task hierarchy; plots, tables and a report.
#include <iostream>
#include <string>

#include "StudyCommandLine.h"
#include "io/Files.h"
#include "study/RedundancyStudy.h"

namespace {
const char* kUsage =
    "usage: study_redundancy [--out DIR] [--quick] [--integrator NAME] [--accuracy A]\n"
    "  Lab 4's experiment-1 motion on the Franka FR3 and the KUKA iiwa 14, with the null space\n"
    "  handled four ways and a three-level hierarchy; figures, tables and a report under DIR\n"
    "  (default out/redundancy). --quick: integrator accuracy 1e-8 instead of 1e-10.\n";
}  // namespace

int main(int argc, char** argv) {
    osclab::io::reportFileSizeLimitAsError();  // a write past ulimit -f fails, reported
    return osclab::cli::runStudyProgram("study_redundancy", [&] {
        osclab::cli::StudyFlags f;
        for (int i = 1; i < argc; ++i) {
            if (osclab::cli::isHelp(argv[i])) throw osclab::cli::HelpRequested{kUsage};
            if (!osclab::cli::takeStudyFlag(argc, argv, i, f)) {
                throw osclab::cli::UsageError(
                    std::string("unknown argument '") + argv[i] +
                    "' (usage: study_redundancy [--out DIR] [--quick] [--integrator NAME] "
                    "[--accuracy A])");
            }
        }
        osclab::RedundancyStudyOptions o;
        if (!f.out_dir.empty()) o.out_dir = f.out_dir;
        o.quick = f.quick;
        o.integrator = f.integrator;
        o.accuracy = f.accuracy;
        const osclab::RedundancyStudyResult r = osclab::runRedundancyStudy(o, std::cerr);
        bool all_ok = true;
        for (const auto& m : r.runs) all_ok = all_ok && m.ok;
        std::cout << "report: " << r.report_html << " and " << r.report_md << "\n";
        return all_ok ? 0 : 1;
    });
}
