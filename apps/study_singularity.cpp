#include <algorithm>
// study_singularity: goto and track through and near the wrist singularity and towards the elbow
// singularity, under three OpDynamics policies; plots, tables per policy and a report.
#include <cstdlib>
#include <iostream>
#include <string>

#include "model/ModelFile.h"
#include "simulation/Simulation.h"
#include "study/SingularityStudy.h"

int main(int argc, char** argv) {
    osclab::SingularityStudyOptions o;
    const char* usage =
        "usage: study_singularity [--out DIR] [--quick] [--integrator NAME] [--accuracy A]";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) {
            o.out_dir = argv[++i];
        } else if (a == "--quick") {
            o.quick = true;
        } else if (a == "--integrator" && i + 1 < argc) {
            o.integrator = argv[++i];
            const auto& names = osclab::integratorNames();
            if (std::find(names.begin(), names.end(), o.integrator) == names.end()) {
                std::cerr << "study_singularity: --integrator: unknown integrator '" << o.integrator
                          << "'\n";
                return 2;
            }
        } else if (a == "--accuracy" && i + 1 < argc) {
            char* end = nullptr;
            o.accuracy = std::strtod(argv[++i], &end);
            if (*end != '\0' || !(o.accuracy > 0)) {
                std::cerr << "study_singularity: --accuracy: '" << argv[i]
                          << "' is not a positive number\n";
                return 2;
            }
        } else {
            std::cerr << "study_singularity: unknown argument '" << a << "' (" << usage << ")\n";
            return 2;
        }
    }
    try {
        const osclab::SingularityStudyResult r = osclab::runSingularityStudy(o, std::cerr);
        bool all_ok = true;
        for (const auto& m : r.runs) all_ok = all_ok && m.ok;
        std::cout << "report: " << r.report_html << " and " << r.report_md << "\n";
        return all_ok ? 0 : 1;
    } catch (const osclab::ModelError& e) {
        std::cerr << "study_singularity: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "study_singularity: " << e.what() << "\n";
        return 1;
    }
}
