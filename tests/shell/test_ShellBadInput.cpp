// Issue 13 through the shell: runs that diverge end with one line and a complete gather file;
// long waits say how long they are; warnings go apart from results; the sidecar is JSON whatever
// the names; an editor's byte-order mark is not a command; CPodes prints nothing of its own.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "model/ModelFile.h"
#include "session/ValueRanges.h"
#include "shell/Shell.h"
#include "support/CaseName.h"
#include "support/Fixtures.h"
#include "support/GatherChecks.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

struct DivergingRun {
    const char* name;
    const char* setup;  // lines before the gather starts
};

class ShellDivergence : public ::testing::TestWithParam<DivergingRun> {};

// Each of the issue's runs that stalled forever: it now stops at the first line of the wait,
// with one line naming the command and what diverged, and the gather file is complete up to
// there with no NaN in it.
TEST_P(ShellDivergence, StopsWithOneLineAndKeepsTheGather) {
    const std::string dir = tempDir(std::string("diverge_") + GetParam().name);
    std::ofstream(dir + "/d.osc") << GetParam().setup << "\nstartgather d.csv 100\nwait 30\n";
    std::ostringstream out, err;
    Shell shell(loadModelFile(kitModelPath()), out, dir);
    EXPECT_EQ(shell.runScript(dir + "/d.osc", err, false), 1);
    const std::string msg = err.str();
    EXPECT_NE(msg.find(": wait: the motion diverged at t = "), std::string::npos) << msg;
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
    EXPECT_LT(shell.simulation().time(), 30.0);
    EXPECT_EQ(gatherProblem(dir + "/d.csv"), "");
}

INSTANTIATE_TEST_SUITE_P(
    Issue13, ShellDivergence,
    ::testing::Values(
        DivergingRun{"servo10", "torqlim off\nservo 10\njgoto 5 0 0 0 0 0"},
        DivergingRun{"kv2500", "torqlim off\nkv 2500\njhold"},
        DivergingRun{"rk4_servo10", "torqlim off\nintegrator rk4\nservo 10\njgoto 5 0 0 0 0 0"},
        DivergingRun{"cvode_kv2500", "torqlim off\nintegrator cvode-bdf\nkv 2500 joint\njhold"}),
    [](const ::testing::TestParamInfo<DivergingRun>& p) { return std::string(p.param.name); });

// A wait over a minute of simulated time says how long it is before it starts (on the notes
// stream, not with the results); a short one says nothing.
TEST(ShellBadInput, ALongWaitSaysHowLongItIs) {
    std::ostringstream out, notes;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("longwait"));
    shell.setNotes(notes);
    shell.execute("servo continuous");  // float: the integrator's own steps, fast
    shell.execute("wait 1");
    EXPECT_EQ(notes.str(), "");
    shell.execute("wait 90");
    EXPECT_NE(notes.str().find("wait: 90 s of simulated time (90 s); progress every few seconds, "
                               "Ctrl-C stops it"),
              std::string::npos)
        << notes.str();
    shell.execute("curtime");
    EXPECT_EQ(out.str(), "91\n");
}

// Warnings are notes: a normalized quaternion is reported there with its length, not among the
// results.
TEST(ShellBadInput, WarningsGoToTheNotesStream) {
    std::ostringstream out, notes;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("notes"));
    shell.setNotes(notes);
    shell.execute("goto .4 .15 .3 1.0000001 0 0 0");
    EXPECT_EQ(out.str(), "");
    EXPECT_EQ(notes.str(),
              "warning: goto: the quaternion's length is 1.0000001, not 1: it was scaled to unit "
              "length\n");
}

// Names with quotes, backslashes and control characters make a sidecar that parses, with the
// name intact.
TEST(ShellBadInput, TheSidecarEscapesNames) {
    const std::string dir = tempDir("sidecar_escape");
    std::string text = readAll(kitModelPath());
    const std::string name = "PUMA \"560\" \\ kit";
    text = "name: 'PUMA \"560\" \\ kit'\n" + text.substr(text.find('\n', text.find("name:")) + 1);
    RobotModel model = parseModelText(text, dir + "/we\"ird\\\tmodel.yaml");
    ASSERT_EQ(model.name, name);
    std::ostringstream out;
    Shell shell(model, out, dir);
    shell.execute("startgather g.csv");
    shell.execute("wait 0.002");
    shell.execute("stopgather");
    EXPECT_EQ(gatherProblem(dir + "/g.csv"), "");
    std::ifstream side(dir + "/g.csv.json");
    const nlohmann::json j = nlohmann::json::parse(side);
    EXPECT_EQ(j["model_name"], name);
    EXPECT_EQ(j["model"], dir + "/we\"ird\\\tmodel.yaml");
}

// An editor's byte-order mark at the start of a script is not part of the first command.
TEST(ShellBadInput, AByteOrderMarkIsNotACommand) {
    const std::string dir = tempDir("bom");
    std::ofstream(dir + "/b.osc") << "\xEF\xBB\xBFsetq 0 -45 30 0 45 0\njpos\n";
    std::ostringstream out, err;
    Shell shell(loadModelFile(kitModelPath()), out, dir);
    EXPECT_EQ(shell.runScript(dir + "/b.osc", err, false), 0) << err.str();
    EXPECT_EQ(out.str(), "0 -45 30 0 45 0\n");
}

// CPodes' own error printing (a step of a few ulps to a chunk's end) never reaches stderr: the
// ends of intervals are snapped to the servo's ticks. Through the program, so that stderr is
// the real one.
TEST(ShellBadInput, CpodesPrintsNothingOfItsOwn) {
    const std::string dir = tempDir("cpodes_quiet");
    for (const char* name : {"cpodes-bdf", "cpodes-adams"}) {
        std::ofstream(dir + "/c.osc") << "integrator " << name
                                      << "\nsetq 0 -45 120 0 45 0\njgoto 0 0 0 0 0 0\n"
                                         "startgather c.csv 100 overwrite\nwait 0.5\njpos\n";
        const CommandResult r = runOsclab("run " + dir + "/c.osc --out " + dir);
        EXPECT_EQ(r.code, 0) << name << ": " << r.err.substr(0, 300);
        EXPECT_EQ(r.err, "") << name;
        EXPECT_EQ(gatherProblem(dir + "/c.csv"), "") << name;
    }
}

// A folder where a script or a model belongs: one line each, exit 2.
TEST(ShellBadInput, FoldersAreNamedAsSuch) {
    const std::string dir = tempDir("folders");
    const CommandResult run = runOsclab("run " + dir);
    EXPECT_EQ(run.code, 2);
    EXPECT_EQ(run.err, dir + ": is a folder, not a script (give a .osc file)\n");
    std::ofstream(dir + "/s.osc") << "jpos\n";
    const CommandResult model = runOsclab("run " + dir + "/s.osc --model " + dir);
    EXPECT_EQ(model.code, 2);
    EXPECT_EQ(model.err, "osclab run: " + dir +
                             ": is a folder, not a model file (give a .yaml or .urdf file)\n");
}

// docs/shell.md lists every range of the code's table, as the code states it, and `help CMD`
// shows its command's; a value just outside each bound is refused and one at it accepted.
TEST(ShellBadInput, EveryRangeIsDocumentedAndEnforced) {
    const std::string docs = readAll(dataDirectory() + "/../docs/shell.md");
    ASSERT_FALSE(docs.empty());
    for (const ValueRange& r : valueRanges()) {
        const std::string row = std::string("| `") + r.command + " " + r.value + "` | " + r.text();
        EXPECT_NE(docs.find(row), std::string::npos) << "docs/shell.md lacks: " << row;
        std::ostringstream out;
        Shell shell(loadModelFile(kitModelPath()), out, tempDir("ranges"));
        shell.execute(std::string("help ") + r.command);
        EXPECT_NE(out.str().find(std::string(r.value) + " in " + r.text()), std::string::npos)
            << out.str();
        EXPECT_TRUE(r.contains(std::nextafter(r.hi, 0.0)) && r.contains(std::nextafter(r.lo, 1.0)));
        EXPECT_FALSE(r.contains(r.hi * 1.5 + 1) || r.contains(r.lo - 1));
        EXPECT_EQ(r.contains(r.lo), !r.lo_open) << r.command;
        EXPECT_EQ(r.contains(r.hi), !r.hi_open) << r.command;
    }
}

}  // namespace
}  // namespace osclab::testing
