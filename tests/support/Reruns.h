#pragma once
// Every gather file a study wrote can be run again from its sidecar, byte for byte (issue 25,
// item 3): `osclab rerun`'s function on each FILE.csv with a FILE.csv.json under a folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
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

#ifdef OSCLAB_BINARY
#include "support/RunCommand.h"

namespace osclab::testing {

/// The same through `osclab rerun`, `jobs` processes at a time (for a study of many runs);
/// returns how many were rerun, every one expected byte-identical.
inline int expectEveryRunRerunsWithTheCommand(const std::filesystem::path& runs, int jobs) {
    namespace fs = std::filesystem;
    const fs::path scratch =
        fs::path(::testing::TempDir()) / ("osclab_reruns_cmd_" + std::to_string(getpid()));
    fs::remove_all(scratch);
    fs::create_directories(scratch);
    std::ofstream list(scratch / "list.txt");
    int n = 0;
    for (const auto& e : fs::recursive_directory_iterator(runs)) {
        if (e.path().extension() != ".csv" || !fs::exists(e.path().string() + ".json")) continue;
        list << e.path().string() << ".json\n";
        ++n;
    }
    list.close();
    // Each rerun into its own folder; every line of output one rerun's verdict.
    const CommandResult r = runProgram(
        "xargs", "-a " + (scratch / "list.txt").string() + " -P " + std::to_string(jobs) +
                     " -I{} sh -c '" + std::string(OSCLAB_BINARY) + " rerun {} --out " +
                     scratch.string() + "/$(echo {} | md5sum | cut -c1-12) || echo FAILED {}'");
    EXPECT_EQ(r.code, 0) << r.err;
    int identical = 0;
    std::istringstream out(r.out);
    for (std::string line; std::getline(out, line);) {
        if (line.find("byte-identical") != std::string::npos) {
            ++identical;
        } else {
            ADD_FAILURE() << line;
        }
    }
    EXPECT_EQ(identical, n) << r.err;
    fs::remove_all(scratch);
    return n;
}

}  // namespace osclab::testing
#endif
