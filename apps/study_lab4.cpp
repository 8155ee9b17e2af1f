// study_lab4: the Lab 4 study (both experiments, plots, tables, report). Thin over src/study.
#include <iostream>
#include <string>

#include "StudyCommandLine.h"
#include "study/Lab4Study.h"

int main(int argc, char** argv) {
    return osclab::cli::runStudyProgram("study_lab4", [&] {
        osclab::cli::StudyFlags f;
        for (int i = 1; i < argc; ++i) {
            if (!osclab::cli::takeStudyFlag(argc, argv, i, f)) {
                throw osclab::cli::UsageError(
                    std::string("unknown argument '") + argv[i] +
                    "' (usage: study_lab4 [--out DIR] [--quick] [--integrator NAME] "
                    "[--accuracy A])");
            }
        }
        osclab::StudyOptions o;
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
