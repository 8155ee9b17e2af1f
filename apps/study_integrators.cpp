// study_integrators: every integrator at every accuracy on two PUMA scenarios, against a confirmed
// reference; work-precision diagrams, tables and a report. Thin over src/study.
#include <iostream>
#include <sstream>
#include <string>

#include "model/ModelFile.h"
#include "study/IntegratorStudy.h"

int main(int argc, char** argv) {
    osclab::IntegratorStudyOptions o;
    const char* usage =
        "usage: study_integrators [--out DIR] [--quick] [--integrators A,B,..] [--cap SECONDS]";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) {
            o.out_dir = argv[++i];
        } else if (a == "--quick") {
            o.quick = true;
        } else if (a == "--integrators" && i + 1 < argc) {
            std::stringstream list(argv[++i]);
            for (std::string n; std::getline(list, n, ',');) o.integrators.push_back(n);
        } else if (a == "--cap" && i + 1 < argc) {
            char* end = nullptr;
            o.cap_seconds = std::strtod(argv[++i], &end);
            if (*end != '\0' || !(o.cap_seconds > 0)) {
                std::cerr << "study_integrators: --cap: '" << argv[i]
                          << "' is not a positive number of seconds\n";
                return 2;
            }
        } else {
            std::cerr << "study_integrators: unknown argument '" << a << "' (" << usage << ")\n";
            return 2;
        }
    }
    try {
        const osclab::IntegratorStudyResult r = osclab::runIntegratorStudy(o, std::cerr);
        std::cout << "report: " << r.report_html << " and " << r.report_md << "\n";
        for (const auto& ref : r.references)
            if (!ref.confirmed) return 1;
        return 0;
    } catch (const std::invalid_argument& e) {
        std::cerr << "study_integrators: " << e.what() << "\n";
        return 2;
    } catch (const osclab::ModelError& e) {
        std::cerr << "study_integrators: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "study_integrators: " << e.what() << "\n";
        return 1;
    }
}
