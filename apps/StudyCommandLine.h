#pragma once
// What the study programs share on the command line: the common flags (their exit codes are
// every program's, ExitCodes.h).
#include <algorithm>
#include <iostream>
#include <string>

#include "CommandLine.h"
#include "model/ModelFile.h"
#include "simulation/Simulation.h"

namespace osclab::cli {

struct StudyFlags {
    std::string out_dir;     ///< --out DIR (empty: the study's default)
    bool quick = false;      ///< --quick
    std::string integrator;  ///< --integrator NAME (empty: the study's default)
    double accuracy = 0;     ///< --accuracy A (0: the study's default)
};

/// Takes argv[i] when it is one of the common flags (and its value), advancing i. Throws
/// UsageError for a missing or bad value.
inline bool takeStudyFlag(int argc, char** argv, int& i, StudyFlags& f) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw UsageError(a + ": a value is missing");
        return argv[++i];
    };
    if (a == "--out") {
        f.out_dir = value();
    } else if (a == "--quick") {
        f.quick = true;
    } else if (a == "--integrator") {
        f.integrator = value();
        try {
            requireIntegratorName(f.integrator);
        } catch (const std::invalid_argument& e) {
            throw UsageError(std::string("--integrator: ") + e.what());
        }
    } else if (a == "--accuracy") {
        const std::string v = value();
        if (!parseDouble(v, f.accuracy) || !(f.accuracy > 0) || !std::isfinite(f.accuracy)) {
            throw UsageError("--accuracy: '" + v + "' is not a positive number");
        }
    } else {
        return false;
    }
    return true;
}

}  // namespace osclab::cli
