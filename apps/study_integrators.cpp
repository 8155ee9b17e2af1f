// study_integrators: every integrator at every accuracy on two PUMA scenarios, against a confirmed
// reference; work-precision diagrams, tables and a report. Thin over src/study.
#include <iostream>
#include <sstream>
#include <string>

#include "StudyCommandLine.h"
#include "io/Files.h"
#include "study/IntegratorStudy.h"

namespace {
const char* kUsage =
    "usage: study_integrators [--out DIR] [--quick] [--integrators A,B,..] [--cap SECONDS]\n"
    "  Every integrator at accuracies 1e-2 .. 1e-10 on two scenarios against a confirmed\n"
    "  reference; work-precision figures, tables and a report under DIR (default\n"
    "  out/integrators). --cap stops a run after SECONDS of wall time (default 10; quick 2).\n";
}  // namespace

int main(int argc, char** argv) {
    osclab::io::reportFileSizeLimitAsError();  // a write past ulimit -f fails, reported
    return osclab::cli::runStudyProgram("study_integrators", [&] {
        osclab::cli::StudyFlags f;
        osclab::IntegratorStudyOptions o;
        for (int i = 1; i < argc; ++i) {
            if (osclab::cli::isHelp(argv[i])) throw osclab::cli::HelpRequested{kUsage};
            if (osclab::cli::takeStudyFlag(argc, argv, i, f)) continue;
            const std::string a = argv[i];
            if (a == "--integrators" && i + 1 < argc) {
                std::stringstream list(argv[++i]);
                for (std::string n; std::getline(list, n, ',');) o.integrators.push_back(n);
            } else if (a == "--cap" && i + 1 < argc) {
                const std::string v = argv[++i];
                if (!osclab::cli::parseDouble(v, o.cap_seconds) || !(o.cap_seconds > 0)) {
                    throw osclab::cli::UsageError("--cap: '" + v +
                                                  "' is not a positive number of seconds");
                }
            } else {
                throw osclab::cli::UsageError(
                    "unknown argument '" + a +
                    "' (usage: study_integrators [--out DIR] [--quick] [--integrators A,B,..] "
                    "[--cap SECONDS])");
            }
        }
        if (!f.out_dir.empty()) o.out_dir = f.out_dir;
        o.quick = f.quick;
        if (!f.integrator.empty() || f.accuracy > 0) {
            throw osclab::cli::UsageError(
                "--integrator and --accuracy do not apply: the study runs every integrator at "
                "every accuracy (use --integrators A,B,.. to choose some)");
        }
        try {
            const osclab::IntegratorStudyResult r = osclab::runIntegratorStudy(o, std::cerr);
            std::cout << "report: " << r.report_html << " and " << r.report_md << "\n";
            for (const auto& ref : r.references)
                if (!ref.confirmed) return 1;
            return 0;
        } catch (const std::invalid_argument& e) {  // an unknown name in --integrators
            throw osclab::cli::UsageError(e.what());
        }
    });
}
