// study_lab4: the Lab 4 study (both experiments, plots, tables, report). Thin over src/study.
#include <iostream>
#include <string>

#include "StudyCommandLine.h"
#include "io/Files.h"
#include "study/Lab4Study.h"

namespace {
const char* kUsage =
    "usage: study_lab4 [--out DIR] [--quick] [--integrator NAME] [--accuracy A] [--scripts DIR]\n"
    "  Runs the Lab 4 experiments (exp1_*.osc, exp2_*.osc) and writes gather files, figures,\n"
    "  tables and report.md / report.html under DIR (default out/lab4).\n"
    "  --quick         integrator accuracy 1e-5 instead of 1e-6\n"
    "  --integrator    any of the shell's integrators (default rkm)\n"
    "  --accuracy A    the integrator's accuracy, 0 < A < 1\n"
    "  --scripts DIR   run edited copies of the experiment scripts from DIR (same file names)\n";
}  // namespace

int main(int argc, char** argv) {
    osclab::io::reportFileSizeLimitAsError();  // a write past ulimit -f fails, reported
    return osclab::cli::runStudyProgram("study_lab4", [&] {
        osclab::cli::StudyFlags f;
        osclab::StudyOptions o;
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (osclab::cli::isHelp(a)) throw osclab::cli::HelpRequested{kUsage};
            if (osclab::cli::takeStudyFlag(argc, argv, i, f)) continue;
            if (a == "--scripts") {
                if (i + 1 >= argc) throw osclab::cli::UsageError("--scripts: a folder is missing");
                o.scripts_dir = argv[++i];
                continue;
            }
            throw osclab::cli::UsageError(
                "unknown argument '" + a + "' (" +
                std::string(kUsage).substr(0, std::string(kUsage).find('\n')) + ")");
        }
        if (!f.out_dir.empty()) o.out_dir = f.out_dir;
        o.quick = f.quick;
        o.integrator = f.integrator;
        o.accuracy = f.accuracy;
        const osclab::StudyResult r = osclab::runLab4Study(o, std::cerr);
        bool all_ok = true;
        for (const auto& m : r.exp1) all_ok = all_ok && m.ok;
        for (const auto& m : r.exp2) all_ok = all_ok && m.ok;
        std::cout << "report: " << r.report_html << " and " << r.report_md << "\n";
        return all_ok ? 0 : 1;
    });
}
