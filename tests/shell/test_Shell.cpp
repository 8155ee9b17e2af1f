// The command shell: a table of good and bad lines (each bad one with its message, changing
// nothing), xtrack through IK, gather files complete up to an error, runs reproducible.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "model/PumaInverseKinematics.h"
#include "session/Gather.h"
#include "shell/Shell.h"
#include "support/Fixtures.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

namespace fs = std::filesystem;

// What `status` prints, through the shell's own stream.
std::string statusOf(Shell& shell, std::ostringstream& out) {
    out.str("");
    shell.execute("status");
    return out.str();
}

// Everything a bad line must leave alone: the state, and every parameter and setting `status`
// reports (mode, time, orientation, gains, limits, sbound, policy, integrator, servo, plant
// effects, singularity, gather).
std::string snapshot(Shell& shell, std::ostringstream& out) {
    const Simulation& sim = shell.simulation();
    std::ostringstream s;
    s << sim.plant().q(sim.state()).transpose() << " " << sim.plant().dq(sim.state()).transpose()
      << "\n"
      << statusOf(shell, out);
    return s.str();
}

// Every good line, and what it must have done: a substring of what the line printed, or of the
// status after it.
struct GoodLine {
    const char* line;
    const char* printed;  ///< in the line's own output ("" for none)
    const char* status;   ///< in `status` afterwards ("" for none)
};

// help groups the commands by theme: every command of the table in exactly one theme, and
// the list shows each once under its theme's heading.
TEST(Shell, HelpListsEveryCommandOnceByTheme) {
    std::map<std::string, int> themed;
    for (const auto& [theme, names] : Shell::commandThemes())
        for (const std::string& n : names) ++themed[n];
    for (const std::string& name : Shell::commandNames())
        EXPECT_EQ(themed[name], 1) << name << " is in " << themed[name] << " themes";
    EXPECT_EQ(themed.size(), Shell::commandNames().size()) << "a theme names no command";
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("shell_help"));
    shell.execute("help");
    const std::string help = out.str();
    for (const auto& [theme, names] : Shell::commandThemes()) {
        const std::size_t heading = help.find(theme + ":\n");
        ASSERT_NE(heading, std::string::npos) << theme;
        for (const std::string& n : names)
            EXPECT_NE(help.find("\n  " + n, heading), std::string::npos) << n << " under " << theme;
    }
    // The nearest names for a typo (the terminal's "did you mean").
    EXPECT_EQ(Shell::nearestCommands("nhld").front(), "nhold");
    EXPECT_EQ(Shell::nearestCommands("trak").front(), "track");
    EXPECT_TRUE(Shell::nearestCommands("zzzzzzzz").empty());
}

// A task with more rows than the arm has joints cannot be met: refused in one line naming the
// task that fits (a 6-row pose goal on a 3-joint arm was accepted and ended 10 cm off with 978
// clamped ticks). The kit PUMA's first three joints make the arm.
TEST(Shell, ATaskWiderThanTheArmIsRefused) {
    const std::string kit = readAll(kitModelPath());
    const std::string three =
        kit.substr(0, kit.find("  - name: wrist1")) + kit.substr(kit.find("end_effector:"));
    std::ostringstream out;
    Shell shell(parseModelText(three, "arm3.yaml"), out, tempDir("shell_arm3"));
    ASSERT_EQ(shell.simulation().plant().dof(), 3);
    shell.execute("setq 10 -30 20");
    for (const std::string line :
         {"hold", "nhold", "goto .4 .2 .5 1 0 0 0", "track .4 .2 .5 1 0 0 0"}) {
        try {
            shell.execute(line);
            ADD_FAILURE() << line << " accepted";
        } catch (const ShellError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("the pose task has 6 rows and this arm 3 joints: use task "
                                "position (3 rows)"),
                      std::string::npos)
                << what;
            EXPECT_EQ(what.find('\n'), std::string::npos);
        }
    }
    // The position task fits, and joint space always does.
    shell.execute("task position");
    EXPECT_NO_THROW(shell.execute("hold"));
    EXPECT_NO_THROW(shell.execute("jgoto 0 -30 20"));
}

// Under task position a goal is a point: `track X Y Z` is a whole command and the tip gets
// there; an orientation typed after it is not pursued and does not set the duration (both
// plans take the same time).
TEST(Shell, APositionTaskTakesAPoint) {
    std::ostringstream out;
    Shell shell(loadModelFile(fr3ModelPath()), out, tempDir("shell_point"));
    for (const char* line : {"task position", "jhold", "hold"}) shell.execute(line);
    const std::size_t mark = out.str().size();
    shell.execute("track .45 .1 .5");
    shell.execute("wait 4");
    const Eigen::Vector3d tip = shell.simulation().model().p_WT;
    EXPECT_LT((tip - Eigen::Vector3d(.45, .1, .5)).norm(), 1e-5) << tip.transpose();
    const std::string point_plan = out.str().substr(mark, out.str().find('\n', mark) - mark);
    EXPECT_NE(point_plan.find("track: duration "), std::string::npos) << point_plan;
    // The same point again from the same start, with an orientation half a turn away typed.
    Shell again(loadModelFile(fr3ModelPath()), out, tempDir("shell_point2"));
    for (const char* line : {"task position", "jhold", "hold"}) again.execute(line);
    const std::size_t mark2 = out.str().size();
    again.execute("track .45 .1 .5 0 0 0 1");
    EXPECT_EQ(out.str().substr(mark2, out.str().find('\n', mark2) - mark2), point_plan);
    // Not a point: one line.
    EXPECT_THROW(again.execute("goto .45 .1"), ShellError);
}

TEST(Shell, GoodLinesDoWhatTheySay) {
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("shell_good"));
    const GoodLine lines[] = {
        {"", "", "mode float, t = 0 s"},
        {"   # a comment", "", "mode float"},
        {"help", "goto X Y Z ORIENTATION..", ""},
        {"help goto", "straight line at v <= vmax", ""},
        // The tracking modes' help names the law in force and the option that changes it.
        {"help track", "F = -kp E+(x - x_d) - kv(v - E+ dx_d), the assignment's law", ""},
        {"help ntrack", "non-dynamic (J^T F + G), F = -kp E+(x - x_d)", ""},
        {"help jtrack", "feedforward on adds ddq_d", ""},
        {"help njtrack", "non-dynamic (G' + G)", ""},
        {"setq 10 -30 20 0 60 0", "", "mode float, t = 0 s"},
        {"jpos", "10 -30 20 0 60 0", ""},
        {"kp 300", "", "kp 300 / 300 (joint / op)"},
        {"kv 35 op", "", "kv 40 / 35"},
        {"vmax 0.2", "", "vmax 0.2 m/s"},
        {"wmax 45", "", "wmax 45 deg/s"},
        {"amax 0.5", "", "amax 0.5 m/s^2"},
        {"dqmax 60", "", "dqmax 60 deg/s"},
        {"ddqmax 120", "", "ddqmax 120 deg/s^2"},
        {"sbound 0.02", "", "sbound 0.02"},
        {"policy none", "", "policy no-fallback"},
        {"policy damped", "", "policy damped-lambda"},
        {"policy damped 0.1 0.02", "", "policy damped-lambda"},
        {"policy lab", "", "policy lab-fallback"},
        {"hold", "", "mode hold"},
        {"wait 0.01", "", "t = 0.01 s"},
        {"curtime", "0.01", ""},
        {"orientation euler-zyz", "", "orientation euler-zyz"},
        {"xpos", "0.369", ""},
        {"robottype quaternion", "", "orientation quaternion"},
        {"nhold", "", "mode nhold"},
        {"jhold", "", "mode jhold"},
        {"njhold", "", "mode njhold"},
        {"float", "", "mode float"},
        {"status", "integrator rkm 1e-06", ""},
        {"torq", "0 0 0 0 0 0", ""},
        {"friction on", "", "friction on"},
        {"friction off", "", "friction off"},
        {"torqlim on", "", "torqlim on"},
        {"jlimit on", "", "jlimit on"},
        {"integrator rk3 1e-5", "", "integrator rk3 1e-05"},
        {"servo 500", "", "servo 500 Hz (sampled)"},
        {"servo continuous", "", "(continuous)"},
        {"torqlim off", "", "torqlim off"},
        {"spline exact", "", "spline exact (osclab's option)"},
        {"spline lab", "", "spline lab (the assignment's)"},
        {"feedforward on", "", "+ a_d, feedforward on (osclab's option)"},
        {"feedforward off", "", "feedforward off (the assignment's)"},
        {"tie typed", "", "tie typed (osclab's option)"},
        {"alias nearest", "", "alias nearest (osclab's option)"},
        {"elbow 6", "", "elbow 6"},
        {"elbow current", "", "elbow current"},
        {"nstiffness lambda", "", "nstiffness lambda (osclab's option)"},
        {"nhold", "", "mode nhold"},
        {"nstiffness unit", "", "nstiffness unit (the assignment's)"},
        {"wforce", "f ", ""},
        {"simspeed", "simulated s per wall s", ""},
        {"simspeed 2", "", ""},
        {"simspeed max", "", ""},
        {"plotrate 10", "", ""},
        {"stopplot", "", ""},
        {"reset", "", "integrator rkm 1e-06, servo 1000 Hz (sampled), friction off, torqlim on"},
        {"status",
         "feedforward off (the assignment's); spline lab (the assignment's), tie "
         "handout (the assignment's), alias typed (the assignment's), nstiffness unit (the "
         "assignment's), elbow current",
         ""},
    };
    for (const GoodLine& g : lines) {
        out.str("");
        try {
            shell.execute(g.line);
        } catch (const std::exception& e) {
            ADD_FAILURE() << g.line << ": " << e.what();
            continue;
        }
        EXPECT_NE(out.str().find(g.printed), std::string::npos)
            << g.line << " printed " << out.str();
        if (*g.status != '\0') {
            const std::string st = statusOf(shell, out);
            EXPECT_NE(st.find(g.status), std::string::npos) << g.line << ": status " << st;
        }
    }
    EXPECT_FALSE(shell.execute("quit"));
    EXPECT_FALSE(shell.execute("exit"));
}

struct BadLine {
    const char* line;
    const char* message;
};

class ShellBadLine : public ::testing::TestWithParam<BadLine> {};

TEST_P(ShellBadLine, OneMessageAndNothingChanges) {
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("shell_bad"));
    // A session with every setting away from its default, so that a change shows.
    for (const char* line :
         {"setq 10 -30 20 0 60 0", "kp 300", "kv 35 op", "vmax 0.2", "amax 0.5", "wmax 45",
          "dqmax 60", "ddqmax 120", "sbound 0.02", "policy damped", "integrator rk3 1e-5",
          "servo 500", "torqlim on", "hold", "wait 0.004"})
        shell.execute(line);
    const std::string before = snapshot(shell, out);
    try {
        shell.execute(GetParam().line);
        FAIL() << "no error for " << GetParam().line;
    } catch (const ShellError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(GetParam().message), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
    EXPECT_EQ(snapshot(shell, out), before);
}

INSTANTIATE_TEST_SUITE_P(
    Table, ShellBadLine,
    ::testing::Values(
        BadLine{"frobnicate", "unknown command 'frobnicate'"},
        BadLine{"goto .4 .2 .7 1 0 0", "goto: a quaternion pose is x y z and 4 orientation values"},
        BadLine{"goto .4 .2 .7 1 0 0 x", "goto: 'x' is not a number"},
        BadLine{"goto .4 .2 nan 1 0 0 0", "goto: 'nan' is not finite"},
        BadLine{"goto .4 .2 .7 2 0 0 0", "quaternion has length 2"},
        BadLine{"xtrack 3 0 0 1 0 0 0", "xtrack: goal out of reach"},
        BadLine{"jgoto 1 2 3", "jgoto: expected 6 joint angles (deg), got 3"},
        BadLine{"kp -3", "kp: -3 is outside the allowed range (0, 1e+06] 1/s^2"},
        BadLine{"kp 100 elbow", "family must be joint, op or posture"},
        BadLine{"null dynamik",
                "null: 'dynamik' is not a null-space policy (dynamic, kinematic, none)"},
        BadLine{"posture 10 20", "posture: expected 6 joint angles (deg), got 2"},
        BadLine{"task orientation",
                "task: 'orientation' is not a task (pose, position or hierarchy)"},
        BadLine{"task hierarchy position elbow",
                "task: 'elbow' is not a task level (pose, position, orientation, posture)"},
        BadLine{"task hierarchy position position", "task: the level 'position' is named twice"},
        BadLine{"task pose posture", "task: usage: task pose|position|hierarchy [LEVEL..]"},
        BadLine{"limitavoid maybe", "limitavoid: expected on or off, got 'maybe'"},
        BadLine{"payload -1", "payload: MASS -1 is outside the allowed range [0, 100] kg"},
        BadLine{"payload 1 2", "payload: usage: payload MASS [CX CY CZ]"},
        BadLine{"perturb 9 mass 2", "perturb: no link '9' (1..6 or a joint's name)"},
        BadLine{"perturb 2 colour 2",
                "perturb: 'colour' is not a link property (mass, com, inertia)"},
        BadLine{"perturb 2 mass 0", "perturb: 0 is outside the allowed range [0.01, 100]"},
        BadLine{"plant /nonexistent.yaml", "plant: "},
        BadLine{"limitavoid on 0", "limitavoid: 0 is outside the allowed range [0.1, 90] deg"},
        BadLine{"limitavoid off 10", "limitavoid: usage: limitavoid on|off [MARGIN]"},
        BadLine{"posture", "posture: usage: posture Q1..Qn|on|off"},
        BadLine{"kv 0 posture", "kv: 0 is outside the allowed range (0, 10000]"},
        BadLine{"vmax 0", "vmax: 0 is outside the allowed range [0.0001, 10] m/s"},
        BadLine{"sbound -1", "sbound: -1 is outside the allowed range [0, 1]"},
        BadLine{"policy clamp", "policy: unknown policy 'clamp'"},
        BadLine{"policy damped 0.1", "policy: usage: policy lab|none|damped"},
        BadLine{"policy damped 0 0.01", "policy: SIGMA0 0 is outside the allowed range (0, 1]"},
        BadLine{"policy lab 3", "policy: usage: policy lab|none|damped"},
        BadLine{"wait -1", "wait: -1 is outside the allowed range [0, 1e+06] s"},
        BadLine{"friction maybe", "friction: expected on or off"},
        BadLine{"integrator rk45", "unknown integrator 'rk45'"},
        BadLine{"integrator rkm 1", "integrator: 1 is outside the allowed range [1e-16, 1)"},
        BadLine{"integrator euler 1e-300",
                "integrator: 1e-300 is outside the allowed range [1e-16, 1)"},
        BadLine{"orientation eulr", "unknown orientation representation 'eulr'"},
        BadLine{"hold now", "hold: usage: hold"},
        BadLine{"load /nonexistent.osc", "cannot read the script"},
        BadLine{"help frob", "help: unknown command 'frob'"},
        // Issue 13: absurd values, each refused with its range.
        BadLine{"kp 1e300", "kp: 1e300 is outside the allowed range (0, 1e+06]"},
        BadLine{"kv 1e5 op", "kv: 1e5 is outside the allowed range (0, 10000]"},
        BadLine{"vmax 1e-300", "vmax: 1e-300 is outside the allowed range [0.0001"},
        BadLine{"amax 1e9", "amax: 1e9 is outside the allowed range [0.001, 100]"},
        BadLine{"wmax 1e9", "wmax: 1e9 is outside the allowed range [0.01, 3600]"},
        BadLine{"dqmax 0", "dqmax: 0 is outside the allowed range [0.01, 3600]"},
        BadLine{"ddqmax 1e9", "ddqmax: 1e9 is outside the allowed range [0.01"},
        BadLine{"sbound 1e300", "sbound: 1e300 is outside the allowed range [0, 1]"},
        BadLine{"policy damped 2 0.01", "policy: SIGMA0 2 is outside the allowed"},
        BadLine{"policy damped 0.1 5", "policy: EPS2MAX 5 is outside the allowed"},
        BadLine{"servo 1e9", "servo: HZ 1e9 is outside the allowed range [1, 100000]"},
        BadLine{"servo 0.5", "servo: HZ 0.5 is outside the allowed range [1, 100000]"},
        BadLine{"servo delay 2.5", "servo delay: N must be a whole number of ticks, got 2.5"},
        BadLine{"servo delay 2000", "servo: N 2000 is outside the allowed range [0, 1000]"},
        BadLine{"startgather g.csv 1e300",
                "startgather: 1e300 is outside the allowed range [0.01, 100000]"},
        BadLine{"wait 1e9", "wait: 1e9 is outside the allowed range [0, 1e+06] s"},
        BadLine{"settle 5", "settle: TOL 5 is outside the allowed range [1e-09, 1]"},
        BadLine{"settle 0.001 1e9", "settle: TIMEOUT 1e9 is outside the allowed"},
        BadLine{"integrator rkm 1e-17", "integrator: 1e-17 is outside the allowed"},
        BadLine{"integrator euler 1e-12",
                "integrator euler's accuracy must be in [1e-10, 1), got 1e-12"},
        // Joint goals within the model's limits.
        BadLine{"setq 1000 -500 700 0 0 400",
                "setq: joint 1 = 1000 deg is outside its range [-159.999865, "
                "159.999865] deg"},
        BadLine{"jgoto 500 0 0 0 0 0", "jgoto: joint 1 = 500 deg is outside"},
        BadLine{"njgoto 0 0 0 0 0 -300", "njgoto: joint 6 = -300 deg is outside"},
        BadLine{"jtrack 0 0 1e6 0 0 0", "jtrack: joint 3 = 1e6 deg is outside"},
        BadLine{"njtrack 0 -250 0 0 0 0", "njtrack: joint 2 = -250 deg is outside"},
        // Operational goals the arm cannot reach.
        BadLine{"goto 0 0 1e308 1 0 0 0", "goto: goal out of reach"},
        BadLine{"ngoto 0.9 0 0 1 0 0 0", "ngoto: goal out of reach"},
        BadLine{"track 0 0 0.5 1 0 0 0",
                "track: goal out of reach: the wrist centre would be at (0, 0, "
                "0.34) m, 0 m from joint 1's axis, inside the shoulder offset"},
        BadLine{"ntrack 5 5 5 1 0 0 0", "ntrack: goal out of reach"},
        BadLine{"goto .4 .15 .6 0 1 0 0", "goto: goal outside the joint limits on every branch"},
        // A folder is not a script.
        BadLine{"load /tmp", "load: /tmp: is a folder, not a script"},
        // The law's options and the kit's other commands.
        BadLine{"feedforward maybe", "feedforward: expected on or off"},
        BadLine{"spline chord", "spline: unknown duration rule 'chord' (expected exact or lab)"},
        BadLine{"tie short", "tie: unknown tie rule 'short' (expected handout or typed)"},
        BadLine{"alias closest", "alias: unknown alias rule 'closest' (expected typed or nearest)"},
        BadLine{"elbow 8", "elbow: expected 0 to 7 or current, got '8'"},
        BadLine{"elbow 1.5", "elbow: expected 0 to 7 or current, got '1.5'"},
        BadLine{"simspeed 0", "simspeed: 0 is outside the allowed range [0.001, 1000] x real"},
        BadLine{"plotrate 100", "plotrate: 100 is outside the allowed range [0.1, 60] Hz"},
        BadLine{"startplot q1", "startplot: no gather file is open"},
        BadLine{"wforce now", "wforce: usage: wforce"},
        BadLine{"nstiffness heavy", "nstiffness: expected unit or lambda, got 'heavy'"}),
    [](const ::testing::TestParamInfo<BadLine>& param_info) {
        return caseName(param_info.param.line);
    });

// At the wrist singularity (q5 = 0) hold with each policy: the lab's switches to the fallback,
// the damped one damps, no-fallback never does; the sidecar names the policy, and the gather's
// constraint columns are zero (the plant has no constraints).
TEST(Shell, PolicyCommandChoosesWhatOpDynamicsDoes) {
    for (const auto& [name, expected, fallback] :
         {std::tuple{"lab", "lab-fallback", true}, std::tuple{"none", "no-fallback", false},
          std::tuple{"damped", "damped-lambda", true}}) {
        const std::string dir = tempDir(std::string("policy_") + name);
        std::ostringstream out;
        Shell shell(loadModelFile(kitModelPath()), out, dir);
        shell.execute("setq 10 -30 20 0 0 0");
        shell.execute(std::string("policy ") + name);
        shell.execute("hold");
        shell.execute("startgather p.csv");
        shell.execute("wait 0.01");
        shell.execute("stopgather");
        EXPECT_EQ(shell.simulation().policy()->name(), expected);
        EXPECT_EQ(shell.simulation().usedFallback(), fallback) << name;
        const std::string side = readAll(dir + "/p.csv.json");
        EXPECT_NE(side.find(std::string("\"policy\": \"") + name + "\""), std::string::npos)
            << side;
        EXPECT_NE(side.find("\"constraints\": 0"), std::string::npos) << side;
        const GatherFile g(dir + "/p.csv");
        ASSERT_GT(g.size(), 5u);
        for (std::size_t i = 0; i < g.size(); ++i) {
            EXPECT_EQ(g[i].qerr, 0.0);
            EXPECT_EQ(g[i].uerr, 0.0);
            EXPECT_EQ(g[i].fallback, fallback) << name << " row " << i;
        }
    }
}

// A script that loads itself (or two that load each other) stops at a nesting limit with one
// line, instead of overflowing the stack.
TEST(Shell, ScriptsThatLoadThemselvesStopWithOneLine) {
    const std::string dir = tempDir("shell_selfload");
    std::ofstream(dir + "/a.osc") << "jpos\nload b.osc\n";
    std::ofstream(dir + "/b.osc") << "load a.osc\n";
    std::ostringstream out, err;
    Shell shell(loadModelFile(kitModelPath()), out, dir);
    EXPECT_EQ(shell.runScript(dir + "/a.osc", err, false), 1);
    EXPECT_NE(err.str().find("scripts nested 16 deep (does a script load itself?)"),
              std::string::npos)
        << err.str().substr(0, 300);
    EXPECT_TRUE(shell.execute("jpos"));  // the shell goes on
}

// A refused startgather (the file exists) changes nothing: the running gather goes on.
TEST(Shell, ARefusedStartgatherKeepsTheRunningGather) {
    const std::string dir = tempDir("shell_regather");
    std::ofstream(dir + "/taken.csv") << "x\n";
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, dir);
    shell.execute("startgather g.csv 100");
    shell.execute("wait 0.01");
    EXPECT_THROW(shell.execute("startgather taken.csv"), ShellError);
    EXPECT_THROW(shell.execute("startgather g.csv"), ShellError);  // the running one
    shell.execute("wait 0.01");
    shell.execute("stopgather");
    const GatherFile g(dir + "/g.csv");
    ASSERT_EQ(g.size(), 3u);  // t = 0, 0.01, 0.02
    EXPECT_NEAR(g.rows().back().t, 0.02, 1e-12);
    EXPECT_EQ(readAll(dir + "/taken.csv"), "x\n");
}

TEST(Shell, XtrackReachesThePoseThroughIk) {
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("shell_xtrack"));
    shell.execute("setq 10.8 -32.2 23.5 -10.5 82.3 -1.6");
    shell.execute("xtrack .9 -.2 -.1 .5 .5 .5 .5");
    shell.execute("settle 1e-4 20");
    const OpSpaceData& d = shell.simulation().model();
    EXPECT_LT((d.p_WT - Eigen::Vector3d(.9, -.2, -.1)).norm(), 1e-3);
    const Eigen::Matrix3d R = Eigen::Quaterniond(.5, .5, .5, .5).toRotationMatrix();
    EXPECT_LT(rotationError(d.R_WT, R).norm(), 0.01);
}

std::string writeScript(const std::string& dir, const std::string& text) {
    const std::string path = dir + "/script.osc";
    std::ofstream(path) << text;
    return path;
}

TEST(Shell, SetxPlacesTheArmAtThePose) {
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("shell_setx"));
    shell.execute("setq 10 -30 20 0 60 0");
    shell.execute("setx .4 .2 .7 .8 0 .6 0");
    const OpSpaceData& d = shell.simulation().model();
    EXPECT_LT((d.p_WT - Eigen::Vector3d(.4, .2, .7)).norm(), 1e-9);
    EXPECT_LT(d.dq.norm(), 1e-15);
    EXPECT_THROW(shell.execute("setx 3 0 0 1 0 0 0"), ShellError);
}

// Reads a gather file, expecting the documented header and every row complete (as many cells
// as the header). Returns the rows and the last one.
struct GatherRows {
    int rows = 0;
    std::string last;
};
GatherRows readCompleteGather(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    const auto columns = std::count(line.begin(), line.end(), ',') + 1;
    EXPECT_EQ(columns, static_cast<long>(gatherColumns(6).size())) << path;
    GatherRows g;
    while (std::getline(in, line)) {
        EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns) << path << ": " << line;
        g.last = line;
        ++g.rows;
    }
    return g;
}

TEST(Shell, ScriptErrorLeavesACompleteGatherFile) {
    const std::string dir = tempDir("shell_gather");
    std::ostringstream out, err;
    Shell shell(loadModelFile(kitModelPath()), out, dir);
    const std::string script = writeScript(dir,
                                           "setq 10 -30 20 0 60 0\n"
                                           "hold\n"
                                           "startgather g.csv\n"
                                           "wait 0.05\n"
                                           "goto 1 2\n"
                                           "wait 1\n");
    EXPECT_EQ(shell.runScript(script, err, false), 1);
    EXPECT_NE(err.str().find("script.osc:5: goto:"), std::string::npos) << err.str();
    const GatherRows g = readCompleteGather(dir + "/g.csv");
    EXPECT_EQ(g.rows, 51);  // t = 0 .. 0.05 at the servo rate, nothing after the error
    EXPECT_EQ(g.last.substr(0, 5), "0.05,");
    EXPECT_TRUE(fs::exists(dir + "/g.csv.json"));
    // An existing file is not overwritten unless asked.
    EXPECT_THROW(shell.execute("startgather g.csv"), ShellError);
    EXPECT_NO_THROW(shell.execute("startgather g.csv 100 overwrite"));
}

TEST(Shell, IntegratorFailureLeavesAReadableGatherFile) {
    const std::string dir = tempDir("shell_cvodefail");
    std::ostringstream out, err;
    Shell shell(loadModelFile(kitModelPath()), out, dir);
    const std::string script = writeScript(dir,
                                           "setq 10 -30 20 0 60 0\n"
                                           "startgather f.csv\n"
                                           "wait 0.02\n"
                                           "integrator cvode-adams 1e-16\n"
                                           "wait 1\n");
    EXPECT_EQ(shell.runScript(script, err, false), 1);
    EXPECT_NE(err.str().find("script.osc:5: wait: integrator cvode-adams failed at t = "),
              std::string::npos)
        << err.str();
    const GatherRows g = readCompleteGather(dir + "/f.csv");
    EXPECT_GE(g.rows, 21);  // everything up to t = 0.02 s
}

TEST(Shell, SameScriptTwiceGivesIdenticalFiles) {
    std::string files[2];
    for (int k = 0; k < 2; ++k) {
        const std::string dir = tempDir("shell_repeat" + std::to_string(k));
        std::ostringstream out, err;
        Shell shell(loadModelFile(kitModelPath()), out, dir);
        const std::string script = writeScript(dir,
                                               "setq 10 -30 20 0 60 0\n"
                                               "startgather run.csv 200\n"
                                               "ngoto .45 .2 .55 .8 0 .6 0\n"
                                               "wait 0.3\n"
                                               "track .5 .15 .5 .8 0 .6 0\n"
                                               "wait 0.3\n");
        ASSERT_EQ(shell.runScript(script, err, false), 0) << err.str();
        shell.execute("stopgather");
        files[k] = readAll(dir + "/run.csv");
    }
    EXPECT_GT(files[0].size(), 1000u);
    EXPECT_EQ(files[0], files[1]);
}

// A watcher (the live view's seat) sees every chunk of a wait, at most 10 ms apart, with the
// shell's q and desired pose, and changes nothing: the gather file is the same bytes without it.
TEST(ShellWatcher, SeesEveryChunkAndChangesNothing) {
    struct Recorder : ShellWatcher {
        std::vector<ShellFrame> frames;
        void frame(const ShellFrame& f) override { frames.push_back(f); }
    };
    const char* lines[] = {"torqlim off",
                           "setq 0 -45 160 0 45 0",
                           "hold",
                           "startgather g.csv 100",
                           "goto 0.5 0.2 0.3 0 1 0 0",
                           "wait 0.5",
                           "stopgather"};
    std::string gathered[2];
    Recorder rec;
    for (int watched = 0; watched < 2; ++watched) {
        const std::string dir = tempDir("watcher_" + std::to_string(watched));
        std::ostringstream out;
        Shell shell(loadModelFile(kitModelPath()), out, dir);
        if (watched) shell.setWatcher(&rec);
        for (const char* l : lines) shell.execute(l);
        gathered[watched] = readAll(dir + "/g.csv");
        if (watched) {
            EXPECT_EQ(rec.frames.back().q,
                      shell.simulation().plant().q(shell.simulation().state()));
        }
    }
    EXPECT_EQ(gathered[0], gathered[1]);
    ASSERT_GT(rec.frames.size(), 50u);
    double last = -1;
    int in_goto = 0;
    for (const ShellFrame& f : rec.frames) {
        EXPECT_GE(f.t, last);
        if (last >= 0) {
            EXPECT_LE(f.t - last, 0.01 + 1e-9);
        }
        last = f.t;
        ASSERT_NE(f.model, nullptr);
        EXPECT_EQ(f.q.size(), 6);
        if (f.mode == "goto") {
            ++in_goto;
            EXPECT_TRUE(f.has_desired);
        }
    }
    EXPECT_GT(in_goto, 45);
    EXPECT_NEAR(rec.frames.back().t, 0.5, 1e-9);
    // At the end the desired tip is the goal.
    EXPECT_LT((rec.frames.back().p_WD - Eigen::Vector3d(0.5, 0.2, 0.3)).norm(), 1e-9);
}

}  // namespace
}  // namespace osclab::testing

namespace osclab::testing {
namespace {

// The assignment's E⁺ for a quaternion (λ0..λ3), rows 4 to 6 of its 6×7 matrix, as the handout
// prints it.
Eigen::Matrix<double, 3, 4> handoutEplus(const Eigen::Vector4d& l) {
    Eigen::Matrix<double, 3, 4> E;
    E << -2 * l[1], 2 * l[0], -2 * l[3], 2 * l[2],  //
        -2 * l[2], 2 * l[3], 2 * l[0], -2 * l[1],   //
        -2 * l[3], -2 * l[2], 2 * l[1], 2 * l[0];
    return E;
}

// Γ rebuilt from a gather file's row, independently of the controllers: the model at the row's
// (q, q̇), x and x_d from its columns, F = −kp E⁺(x − x_d) − kv(v − v_d) (+ a_d), and
// Γ = Jᵀ(ΛF + μ + p). The command computed at a servo tick is held until the next, so it is
// the next row's applied torque (rows at every tick).
double worstLawResidual(const GatherFile& g, bool with_feedforward, double kp, double kv) {
    Plant plant(loadModelFile(kitModelPath()));
    OpSpaceData d(plant);
    double worst = 0;
    for (std::size_t i = 100; i + 1 < g.size() && g[i].t < 4.5; i += 37) {
        const GatherRow& r = g[i];
        computeOperationalSpace(plant, realizedState(plant, r.q, r.dq), d);
        Eigen::Vector4d lam = r.quat, lam_d = r.quat_d;
        if (lam.dot(lam_d) < 0) lam = -lam;  // the equivalent of x nearest x_d
        Vector6d e, a_d = Vector6d::Zero();
        e << r.p - r.p_d, handoutEplus(lam) * (lam - lam_d);
        if (with_feedforward)  // from the desired twist's central difference over two ticks
            a_d = (g[i + 1].twist_d - g[i - 1].twist_d) / (g[i + 1].t - g[i - 1].t);
        const Vector6d F = -kp * e - kv * (d.J * r.dq - r.twist_d) + a_d;
        const Eigen::VectorXd tau = d.J.transpose() * (d.Lambda * F + d.mu + d.p);
        worst = std::max(worst, (tau - g[i + 1].tau).cwiseAbs().maxCoeff());
    }
    return worst;
}

// The check: rebuilding Γ at gathered states shows which law ran. The default is the
// assignment's (residual at the gather file's 9 digits), `feedforward on` adds a_d; each run's
// torques miss the other law by newton-metres.
TEST(Shell, TrackRunsTheAssignmentsLawUnlessFeedforwardIsOn) {
    const std::string dir = tempDir("shell_law");
    for (const bool ff : {false, true}) {
        std::ostringstream out;
        Shell shell(loadModelFile(kitModelPath()), out, dir);
        for (const std::string& line :
             {std::string("torqlim off"), std::string(ff ? "feedforward on" : "feedforward off"),
              std::string("setq 10.8 -32.2 23.5 -10.5 82.3 -1.6"),
              std::string("setx .4 .2 .7 .8 0 .6 0"), std::string("track .9 -.2 -.1 .5 .5 .5 .5"),
              std::string("startgather g.csv overwrite"), std::string("wait 5"),
              std::string("stopgather")})
            shell.execute(line);
        const GatherFile g(dir + "/g.csv");
        const double own = worstLawResidual(g, ff, 400, 40);
        const double other = worstLawResidual(g, !ff, 400, 40);
        RecordProperty(ff ? "feedforward_residual_Nm" : "assignment_residual_Nm", sci(own));
        EXPECT_LT(own, 1e-3) << (ff ? "feedforward" : "assignment");
        EXPECT_GT(other, 0.1) << "the two laws are not told apart";
    }
}

// wforce: F as the law commands it, and the wrench beyond the controller's gravity
// compensation. Holding an unmodelled 2 kg at the operational point, at rest, that wrench is
// the load's weight carried upward: (0, 0, 2 g) N and no moment.
TEST(Shell, WforceShowsTheWrenchThatHoldsAnUnmodelledLoad) {
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("shell_wforce"));
    const Eigen::Vector3d op = shell.simulation().plant().model().tool.p_tool_op;
    std::ostringstream payload;
    payload << "payload 2 " << op.x() << " " << op.y() << " " << op.z();
    for (const std::string& line : {std::string("torqlim off"), payload.str(),
                                    std::string("setq 10.8 -32.2 23.5 -10.5 82.3 -1.6"),
                                    std::string("hold"), std::string("wait 3")})
        shell.execute(line);
    out.str("");
    shell.execute("wforce");
    std::istringstream in(out.str());
    std::string tag;
    Vector6d F, f;
    in >> tag;
    ASSERT_EQ(tag, "F") << out.str();
    for (int i = 0; i < 6; ++i) in >> F[i];
    in.ignore(1000, '\n');
    in >> tag;
    ASSERT_EQ(tag, "f") << out.str();
    for (int i = 0; i < 6; ++i) in >> f[i];
    Vector6d weight = Vector6d::Zero();
    weight[2] = 2 * 9.81;
    EXPECT_LT((f - weight).norm(), 1e-3 * weight.norm()) << out.str();
    // Under hold, F = −kp E⁺(x − x_d) − kv v: the displacement the load causes, times kp.
    EXPECT_GT(F.head<3>().norm(), 0.1) << out.str();
}

// elbow BITS chooses the closed-form IK's branch for setx (bit 0 the shoulder behind, bit 1 the
// elbow down, bit 2 the wrist flipped); `current` keeps the arm's own.
TEST(Shell, ElbowChoosesTheIkBranch) {
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("shell_elbow"));
    const RobotModel& m = shell.simulation().plant().model();
    const PumaInverseKinematics ik(m);
    shell.execute("setq 10.8 -32.2 23.5 -10.5 82.3 -1.6");
    const IkBranch start = ik.branchOf(shell.simulation().plant().q(shell.simulation().state()));
    int reached = 0;
    for (int bits = 0; bits < 8; ++bits) {
        const IkBranch want{(bits & 1) == 0, (bits & 2) == 0, (bits & 4) == 0};
        shell.execute("elbow " + std::to_string(bits));
        try {
            shell.execute("setx .4 .2 .4 .8 0 .6 0");
        } catch (const ShellError& e) {  // a branch outside the joint limits says so
            EXPECT_NE(std::string(e.what()).find("on the branch asked for (" + want.name()),
                      std::string::npos)
                << e.what();
            continue;
        }
        ++reached;
        const Eigen::VectorXd q = shell.simulation().plant().q(shell.simulation().state());
        EXPECT_TRUE(ik.branchOf(q) == want) << bits;
        EXPECT_LT((shell.simulation().model().p_WT - Eigen::Vector3d(.4, .2, .4)).norm(), 1e-9);
    }
    EXPECT_GE(reached, 2);
    shell.execute("elbow 0");
    shell.execute("setx .4 .2 .4 .8 0 .6 0");
    shell.execute("elbow current");  // from here on the current branch
    shell.execute("setx .45 .2 .4 .8 0 .6 0");
    EXPECT_TRUE(ik.branchOf(shell.simulation().plant().q(shell.simulation().state())) ==
                (IkBranch{true, true, true}));
    (void)start;
    Shell fr3(loadModelFile(fr3ModelPath()), out, tempDir("shell_elbow_fr3"));
    EXPECT_THROW(fr3.execute("elbow 1"), ShellError);
}

// The typed goal and the rules: experiment 2's Z-Y-Z goal keeps its −180° (no note), `alias
// nearest` wraps it and says so; a quaternion negated by the handout's rule is said too.
TEST(Shell, WhatTheRulesDoToAGoalIsSaid) {
    std::ostringstream out, notes;
    Shell shell(loadModelFile(kitModelPath()), out, tempDir("shell_rules"));
    shell.setNotes(notes);
    for (const char* line :
         {"orientation euler-zyz", "setq 0 0 0 0 90 0", "track .41 -.02 .43 -90 90 -180"})
        shell.execute(line);
    EXPECT_EQ(notes.str().find("note:"), std::string::npos) << notes.str();
    const DesiredState end = shell.simulation().controller().desired(1e3);
    EXPECT_DOUBLE_EQ(end.x[5], -M_PI);
    shell.execute("alias nearest");
    shell.execute("track .41 -.02 .43 -90 90 -180");
    EXPECT_NE(notes.str().find("note: track: the goal angles -90 90 -180 deg were wrapped to "
                               "-90 90 180 deg (alias nearest)"),
              std::string::npos)
        << notes.str();
    notes.str("");
    for (const char* line : {"orientation quaternion", "setq 0 0 0 0 90 0",
                             "track .5 .1 .5 -.5 -.5 -.5 .5"})  // q_f·q_i < 0
        shell.execute(line);
    EXPECT_NE(
        notes.str().find(
            "note: track: the goal quaternion -0.5 -0.5 -0.5 0.5 was negated to 0.5 0.5 0.5 -0.5"),
        std::string::npos)
        << notes.str();
}

}  // namespace
}  // namespace osclab::testing
