#pragma once
// Runs of a script on a model through `osclab run`, read back as gather files, and how two runs'
// tips differ at equal rows: what the null-space and hierarchy tests compare.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "session/Gather.h"
#include "support/RunCommand.h"

namespace osclab::testing {

/// Writes DIR/NAME.osc, runs it on `model` with its gather files in DIR, expects exit code 0,
/// and reads DIR/NAME.csv (the script gathers to NAME.csv).
inline GatherFile runGathered(const std::string& model, const std::string& dir,
                              const std::string& name, const std::string& script) {
    std::ofstream(dir + "/" + name + ".osc") << script;
    const CommandResult r =
        runOsclab("run " + dir + "/" + name + ".osc --model " + model + " --out " + dir);
    EXPECT_EQ(r.code, 0) << r.err;
    return GatherFile(dir + "/" + name + ".csv");
}

/// The largest difference of the tips' positions at equal rows, m (largest coordinate).
inline double largestPositionDifference(const GatherFile& a, const GatherFile& b) {
    EXPECT_EQ(a.size(), b.size());
    double worst = 0;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
        worst = std::max(worst, (a[k].p - b[k].p).cwiseAbs().maxCoeff());
    return worst;
}

/// The same for the orientations, in quaternion units (a quaternion and its negative being one
/// rotation).
inline double largestOrientationDifference(const GatherFile& a, const GatherFile& b) {
    double worst = 0;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
        worst = std::max(worst, std::min((a[k].quat - b[k].quat).cwiseAbs().maxCoeff(),
                                         (a[k].quat + b[k].quat).cwiseAbs().maxCoeff()));
    return worst;
}

}  // namespace osclab::testing
