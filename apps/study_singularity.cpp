// study_singularity: goto and track through and near the wrist singularity and towards the elbow
// singularity, under three OpDynamics policies; plots, tables per policy and a report.
#include <iostream>
#include <string>

#include "StudyCommandLine.h"
#include "io/Files.h"
#include "study/SingularityStudy.h"

namespace {
const char* kUsage =
    "usage: study_singularity [--out DIR] [--quick] [--integrator NAME] [--accuracy A]\n"
    "  Three motions near the PUMA's singularities under goto and track with three OpDynamics\n"
    "  policies; figures, tables and a report under DIR (default out/singularity).\n";
}  // namespace

int main(int argc, char** argv) {
    osclab::io::reportFileSizeLimitAsError();  // a write past ulimit -f fails, reported
    return osclab::cli::runStudyProgram("study_singularity", [&] {
        osclab::cli::StudyFlags f;
        for (int i = 1; i < argc; ++i) {
            if (osclab::cli::isHelp(argv[i])) throw osclab::cli::HelpRequested{kUsage};
            if (!osclab::cli::takeStudyFlag(argc, argv, i, f)) {
                throw osclab::cli::UsageError(
                    std::string("unknown argument '") + argv[i] +
                    "' (usage: study_singularity [--out DIR] [--quick] [--integrator NAME] "
                    "[--accuracy A])");
            }
        }
        osclab::SingularityStudyOptions o;
        if (!f.out_dir.empty()) o.out_dir = f.out_dir;
        o.quick = f.quick;
        o.integrator = f.integrator;
        o.accuracy = f.accuracy;
        const osclab::SingularityStudyResult r = osclab::runSingularityStudy(o, std::cerr);
        bool all_ok = true;
        for (const auto& m : r.runs) all_ok = all_ok && m.ok;
        std::cout << "report: " << r.report_html << " and " << r.report_md << "\n";
        return all_ok ? 0 : 1;
    });
}
