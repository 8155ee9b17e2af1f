// study_robustness: operational-space control under model error (an unmodelled payload, link
// mass and centre-of-mass errors) on the kit PUMA and the Franka FR3, as sweeps; figures, tables
// and a report that answers where track stops beating ntrack.
#include <charconv>
#include <iostream>
#include <string>

#include "StudyCommandLine.h"
#include "io/Files.h"
#include "study/RobustnessStudy.h"

namespace {
const char* kUsage =
    "usage: study_robustness [--out DIR] [--quick] [--jobs J] [--specs-only]\n"
    "  Lab 4's experiment 1 under track and ntrack on the kit PUMA and track on the Franka FR3,\n"
    "  with an unmodelled payload (0-5 kg) and link mass and centre-of-mass errors (up to +-30 %,\n"
    "  seeded draws), at the lab's gains and two stiffer sets: one sweep per arm and controller\n"
    "  (DIR/specs/, rows in DIR/sweeps/), figures, tables and a report under DIR (default\n"
    "  out/robustness). Rows already in DIR are kept, so a study whose sweeps ran on a cluster\n"
    "  only analyses. --quick: 108 cases instead of 6336. --jobs J: processes (default: one per\n"
    "  core). --specs-only: write the specs and stop. Exit code 0: every case ran; 1: a case or\n"
    "  the output failed; 2: bad input.\n";
const char* kShort = "usage: study_robustness [--out DIR] [--quick] [--jobs J] [--specs-only]";
}  // namespace

int main(int argc, char** argv) {
    osclab::io::reportFileSizeLimitAsError();  // a write past ulimit -f fails, reported
    return osclab::cli::runStudyProgram("study_robustness", [&] {
        osclab::RobustnessStudyOptions o;
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (osclab::cli::isHelp(argv[i])) throw osclab::cli::HelpRequested{kUsage};
            if (a == "--out" || a == "--jobs") {
                if (i + 1 >= argc) throw osclab::cli::UsageError(a + ": a value is missing");
                const std::string v = argv[++i];
                if (a == "--out") {
                    o.out_dir = v;
                    continue;
                }
                const auto r = std::from_chars(v.data(), v.data() + v.size(), o.jobs);
                if (r.ec != std::errc() || r.ptr != v.data() + v.size() || o.jobs < 1 ||
                    o.jobs > 256)
                    throw osclab::cli::UsageError("--jobs: '" + v +
                                                  "' is not a whole number in [1, 256]");
            } else if (a == "--quick") {
                o.quick = true;
            } else if (a == "--specs-only") {
                o.specs_only = true;
            } else {
                throw osclab::cli::UsageError("unknown argument '" + a + "' (" + kShort + ")");
            }
        }
        const osclab::RobustnessStudyResult r = osclab::runRobustnessStudy(o, std::cerr);
        if (o.specs_only) {
            for (const auto& w : r.sweeps)
                std::cout << w.spec_path << ": " << w.cases << " cases\n";
            return 0;
        }
        long failed = 0;
        for (const auto& w : r.sweeps) failed += w.failed;
        std::cout << "report: " << r.report_html << " and " << r.report_md << "\n";
        return failed == 0 ? 0 : 1;
    });
}
