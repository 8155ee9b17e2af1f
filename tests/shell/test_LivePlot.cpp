// The kit's live plots (startplot / stopplot / plotrate, src/shell/LivePlot.cpp) and simspeed, as
// a user runs them: under Xvfb a gnuplot window titled "osclab: live plot" is up while the run
// goes on and gone after stopplot; without a display one line says so and the run goes on; a
// column the gather file does not have is refused; plotting and pacing change nothing in the run.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>

#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab {
namespace {

using testing::readAll;

// A script gathering 1.5 s, with `extra` lines after the startgather.
std::string script(const std::string& dir, const std::string& name, const std::string& extra) {
    std::ofstream(dir + "/" + name + ".osc")
        << "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\ntrack .5 .1 .5 .8 0 .6 0\n"
        << "startgather " << name << ".csv 100\n"
        << extra << "wait 1.5\nstopplot\nstopgather\n";
    return dir + "/" + name + ".osc";
}

TEST(LivePlot, WithoutADisplayOneLineSaysSoAndTheRunGoesOn) {
    const std::string dir = testing::tempDir("liveplot_nodisplay");
    ASSERT_EQ(testing::runOsclab("run " + script(dir, "plain", "") + " --out " + dir).code, 0);
    const testing::CommandResult r = testing::runProgram(
        "env -u DISPLAY " + std::string(OSCLAB_BINARY),
        "run " + script(dir, "plot", "startplot q1 tau1 ebal\n") + " --out " + dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err,
              "startplot: no display (DISPLAY is not set); plot the gather file afterwards "
              "(osclab plot)\n");
    EXPECT_EQ(readAll(dir + "/plot.csv"), readAll(dir + "/plain.csv"));
}

TEST(LivePlot, ColumnsMustBeTheGatherFilesAndAGatherMustBeOpen) {
    const std::string dir = testing::tempDir("liveplot_bad");
    struct Bad {
        const char* lines;
        int line;
        const char* message;
    };
    for (const Bad& b :
         {Bad{"startgather g.csv overwrite\nstartplot q1 q9\n", 2,
              "startplot: 'q9' is not a gather column (docs/shell.md)"},
          Bad{"startgather g.csv overwrite\nstartplot q1 'x\n", 2,
              "startplot: ''x' is not a gather column (docs/shell.md)"},
          Bad{"startplot q1\n", 1,
              "startplot: no gather file is open (startgather first: it plots its rows)"},
          Bad{"plotrate 0\n", 1, "plotrate: 0 is outside the allowed range [0.1, 60] Hz"}}) {
        std::ofstream(dir + "/s.osc") << b.lines;
        const testing::CommandResult r = testing::runOsclab("run " + dir + "/s.osc --out " + dir);
        EXPECT_EQ(r.code, 2) << b.lines;
        EXPECT_EQ(r.err, dir + "/s.osc:" + std::to_string(b.line) + ": " + b.message + "\n");
    }
}

TEST(LivePlotUnderXvfb, AWindowWhileItRunsAndNoneAfter) {
    // std::system: a fixed probe for programs on PATH, no text from outside the test.
    if (std::system("command -v xvfb-run >/dev/null && command -v xwininfo >/dev/null") != 0)
        GTEST_SKIP() << "xvfb-run or xwininfo is missing (bash scripts/setup.sh)";
    const std::string dir = testing::tempDir("liveplot_xvfb");
    ASSERT_EQ(testing::runOsclab("run " + script(dir, "plain", "") + " --out " + dir).code, 0);
    // Paced to real time so that the window is there to be seen 1 s in.
    const std::string plot = script(dir, "plot", "simspeed 1\nplotrate 20\nstartplot q2 tau2\n");
    std::ofstream(dir + "/watch.sh")
        << OSCLAB_BINARY << " run " << plot << " --out " << dir << " 2> " << dir
        << "/err.txt &\npid=$!\nsleep 1\nxwininfo -root -tree | grep -c 'osclab: live plot' > "
        << dir << "/during.txt\nwait $pid; echo $? > " << dir << "/rc.txt\nsleep 0.3\n"
        << "xwininfo -root -tree | grep -c 'osclab: live plot' > " << dir << "/after.txt\n"
        << "true\n";
    const testing::CommandResult x = testing::runProgram(
        "timeout 60 xvfb-run -a -s '-screen 0 1024x768x24'", "bash " + dir + "/watch.sh");
    ASSERT_EQ(x.code, 0) << x.err;
    EXPECT_EQ(readAll(dir + "/rc.txt"), "0\n") << readAll(dir + "/err.txt");
    EXPECT_EQ(readAll(dir + "/err.txt"), "");
    EXPECT_NE(readAll(dir + "/during.txt"), "0\n") << "no live plot window during the run";
    EXPECT_EQ(readAll(dir + "/after.txt"), "0\n") << "the window outlived stopplot";
    EXPECT_EQ(readAll(dir + "/plot.csv"), readAll(dir + "/plain.csv"));
}

// simspeed RATE paces a run to at most RATE × real time and changes nothing in it; simspeed
// alone reports what the last run achieved.
TEST(Simspeed, PacesTheRunAndReportsTheSpeed) {
    const std::string dir = testing::tempDir("simspeed");
    ASSERT_EQ(testing::runOsclab("run " + script(dir, "plain", "") + " --out " + dir).code, 0);
    const auto start = std::chrono::steady_clock::now();
    const testing::CommandResult r =
        testing::runOsclab("run " + script(dir, "paced", "simspeed 2\n") + " --out " + dir, "");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_GE(wall, 0.75);  // 1.5 s simulated at 2 × real time
    EXPECT_EQ(readAll(dir + "/paced.csv"), readAll(dir + "/plain.csv"));
    std::ofstream(dir + "/q.osc") << "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nsimspeed\nhold\n"
                                     "simspeed 4\nwait 0.5\nsimspeed\n";
    const testing::CommandResult q = testing::runOsclab("run " + dir + "/q.osc --out " + dir);
    ASSERT_EQ(q.code, 0) << q.err;
    EXPECT_NE(q.out.find("none yet"), std::string::npos) << q.out;
    const double speed = std::atof(q.out.substr(q.out.rfind('\n', q.out.size() - 2) + 1).c_str());
    EXPECT_GT(speed, 2.0) << q.out;
    EXPECT_LT(speed, 4.05) << q.out;
}

}  // namespace
}  // namespace osclab
