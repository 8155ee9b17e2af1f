#pragma once
// Every gather file a study wrote can be run again from its sidecar, byte for byte (issue 25,
// item 3): `osclab rerun`'s function on each FILE.csv with a FILE.csv.json under a folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "shell/Rerun.h"

namespace osclab::testing {

/// Reruns every gather file under `runs` (recursively) into a scratch folder and expects each
/// byte-identical to the original; returns how many were rerun.
inline int expectEveryRunReruns(const std::filesystem::path& runs) {
    namespace fs = std::filesystem;
    int n = 0;
    const fs::path scratch =
        fs::path(::testing::TempDir()) / ("osclab_reruns_" + std::to_string(getpid()));
    for (const auto& e : fs::recursive_directory_iterator(runs)) {
        if (e.path().extension() != ".csv" || !fs::exists(e.path().string() + ".json")) continue;
        const fs::path out = scratch / fs::relative(e.path().parent_path(), runs);
        std::ostringstream notes;
        try {
            const RerunResult r = rerunGather(e.path().string() + ".json", out.string(), notes);
            EXPECT_TRUE(r.compared) << e.path();
            EXPECT_TRUE(r.identical)
                << e.path() << ": differs from " << r.difference << " " << notes.str();
        } catch (const std::exception& x) {
            ADD_FAILURE() << e.path() << ": " << x.what();
        }
        ++n;
    }
    fs::remove_all(scratch);
    return n;
}

}  // namespace osclab::testing
