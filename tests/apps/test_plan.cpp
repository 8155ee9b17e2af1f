// `osclab plan` as a user runs it: CSV with the documented header whose rows meet the limits and
// end at the goal; bad input gets one line on stderr and exit code 2.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "model/ModelFile.h"
#include "shell/Shell.h"
#include "support/CaseName.h"
#include "support/RunCommand.h"

namespace {

using Result = osclab::testing::CommandResult;

Result runPlan(const std::string& args) { return osclab::testing::runOsclab("plan " + args); }

std::vector<std::vector<double>> rows(const std::string& csv, std::string& header) {
    std::istringstream in(csv);
    std::getline(in, header);
    std::vector<std::vector<double>> out;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::stringstream ls(line);
        std::string cell;
        while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
        out.push_back(row);
    }
    return out;
}

// `osclab plan` and the shell's `track` plan the same path for the same typed poses, also when
// an angle is exactly a half-turn from the start's (the aliasing tie, docs/orientation.md): the
// desired orientations agree at every sampled time. Before the tie rule, experiment 2's Z-Y-Z
// path turned one way in plan and the other in track (about 178 degrees apart mid-way).
TEST(Plan, PlanAndTrackAgreeOnTies) {
    struct Tie {
        const char* rep;
        const char* from;
        const char* to;
    };
    for (const Tie& c : {Tie{"euler-zyz", ".58 .1501 .43 0 90 0", ".41 -.02 .43 -90 90 -180"},
                         Tie{"euler-zyz", ".58 .1501 .43 0 90 0", ".5 .05 .43 90 90 180"},
                         Tie{"euler-zyz", ".58 .1501 .43 0 90 0", ".3 .15 .43 180 90 0"}}) {
        const Result r = runPlan(std::string("--orientation ") + c.rep + " --from " + c.from +
                                 " --to " + c.to + " --rate 50");
        ASSERT_EQ(r.code, 0) << r.err;
        std::string header;
        const auto planned = rows(r.out, header);
        ASSERT_GT(planned.size(), 10u);

        std::ostringstream sink;
        osclab::Shell shell(osclab::loadModelFile(osclab::defaultModelPath()), sink);
        shell.execute(std::string("orientation ") + c.rep);
        shell.execute("setq 0 0 0 0 90 0");
        shell.execute(std::string("setx ") + c.from);
        shell.execute(std::string("track ") + c.to);
        const osclab::Simulation& sim = shell.simulation();
        const osclab::Representation rep = sim.parameters().representation;
        double worst = 0;
        for (const auto& row : planned) {
            const osclab::DesiredState d = sim.controller().desired(sim.time() + row[0]);
            const Eigen::Quaterniond q_track(osclab::toRotation(rep, d.x.tail(3)));
            const Eigen::Quaterniond q_plan(row[4], row[5], row[6], row[7]);
            worst = std::max(worst, q_track.angularDistance(q_plan));
        }
        EXPECT_LT(worst, 1e-6) << c.rep << " " << c.from << " -> " << c.to;
    }
}

TEST(Plan, ExperimentOneQuaternion) {
    const Result r = runPlan("--from .4 .2 .7 .8 0 .6 0 --to .9 -.2 -.1 .5 .5 .5 .5 --rate 200");
    ASSERT_EQ(r.code, 0) << r.err;
    std::string header;
    const auto data = rows(r.out, header);
    EXPECT_EQ(header, "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az");
    ASSERT_GT(data.size(), 100u);
    double vmax = 0;
    for (const auto& row : data) {
        ASSERT_EQ(row.size(), 17u);
        vmax = std::max(vmax, std::hypot(row[8], row[9], row[10]));
        EXPECT_NEAR(std::hypot(std::hypot(row[4], row[5]), std::hypot(row[6], row[7])), 1.0, 1e-8);
    }
    EXPECT_LE(vmax, 0.3 * 1.0001);
    EXPECT_GT(vmax, 0.3 * 0.99);  // vmax is the binding limit for this move
    const auto& last = data.back();
    EXPECT_NEAR(last[1], 0.9, 1e-9);
    EXPECT_NEAR(last[3], -0.1, 1e-9);
    EXPECT_NEAR(std::abs(last[4]), 0.5, 1e-8);
    EXPECT_NE(r.err.find("set by vmax"), std::string::npos) << r.err;
}

// Angles and wmax in degrees, as the shell takes them: experiment 2's Z-Y-Z move at wmax 30 deg/s
// lasts the assignment's 1.5|E⁺(θ₀)Δθ|/wmax, with E⁺(0, 90°, 0) Δθ = (−π, 0, −π/2) rad.
TEST(Plan, EulerAnglesAndWmaxInDegrees) {
    const Result r = runPlan(
        "--orientation euler-zyz --from .58 .1501 .43 0 90 0 "
        "--to .41 -.02 .43 -90 90 -180 --wmax 30");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("set by wmax"), std::string::npos) << r.err;
    const double T = 1.5 * std::hypot(M_PI, M_PI / 2) / (30 * M_PI / 180);
    char expected[64];
    std::snprintf(expected, sizeof expected, "duration %.4f s", T);
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("30 deg/s)"), std::string::npos) << r.err;
    std::string header;
    const auto data = rows(r.out, header);
    EXPECT_NEAR(data.back()[0], T, 1e-6);
}

// The assignment's slerp at an exact half-turn: the start (.71, 0, .71, 0) and the goal
// ±(.5, .5, −.5, .5) have q_f·q_i = 0, so the sign typed decides. The two signs give the two
// geodesics, each with its midpoint along q_i ± q_f.
TEST(Plan, AHalfTurnFollowsTheTypedSign) {
    const Eigen::Vector4d qi = Eigen::Vector4d(.71, 0, .71, 0).normalized();
    for (const double sign : {1.0, -1.0}) {
        const Eigen::Vector4d qf = sign * Eigen::Vector4d(.5, .5, -.5, .5);
        char to[128];
        std::snprintf(to, sizeof to, "--to .58 .1501 .43 %g %g %g %g", qf[0], qf[1], qf[2], qf[3]);
        const Result r =
            runPlan(std::string("--from .58 .1501 .43 .71 0 .71 0 ") + to + " --rate 100");
        ASSERT_EQ(r.code, 0) << r.err;
        std::string header;
        const auto data = rows(r.out, header);
        // The row nearest the middle (τ = ½, a quarter-turn of the quaternion along its arc)
        const auto& mid = data[data.size() / 2];
        const Eigen::Vector4d q(mid[4], mid[5], mid[6], mid[7]);
        EXPECT_GT(std::abs(q.dot((qi + qf).normalized())), 1 - 1e-4) << sign;
        EXPECT_LT(std::abs(q.dot((qi - qf).normalized())), 1e-2) << sign;  // not the other
    }
}

struct PlanCase {
    const char* args;
    const char* message;
};

class PlanBadInput : public ::testing::TestWithParam<PlanCase> {};

TEST_P(PlanBadInput, ExitsTwoWithOneMessage) {
    const Result r = runPlan(GetParam().args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Table, PlanBadInput,
    ::testing::Values(
        PlanCase{"--from 0 0 0 1 0 0 --to 0 0 0 1 0 0 0",
                 "--from: a quaternion pose is x y z and 4"},
        PlanCase{"--from 0 0 0 1 0 0 x --to 0 0 0 1 0 0 0", "--from: 'x' is not a number"},
        PlanCase{"--from 0 0 0 0 0 0 0 --to 0 0 0 1 0 0 0", "--from: quaternion has length 0"},
        PlanCase{"--from 0 0 0 1.2 0 0 0 --to 0 0 0 1 0 0 0", "--from: quaternion has length 1.2"},
        PlanCase{"--orientation dcm --from 0 0 0 1 0 0 0 1 0 0 0 1 --to 0 0 0 2 0 0 0 1 0 0 0 1",
                 "--to: the 9 values are not a rotation matrix"},
        PlanCase{"--from 0 0 0 1 0 0 0 --to 0 0 0 1 0 0 0 --vmax 0", "--vmax: must be positive"},
        PlanCase{"--from 0 0 0 1 0 0 0 --to 0 0 0 1 0 0 0 --amax -1", "--amax: must be positive"},
        PlanCase{"--orientation eulr --from 0 0 0 0 0 0 --to 0 0 0 0 0 0",
                 "unknown orientation representation 'eulr'"},
        PlanCase{"--from 0 0 0 1 0 0 0", "--to is required"},
        PlanCase{"--from 0 0 0 1 0 0 nan --to 0 0 0 1 0 0 0", "'nan' is not finite"}),
    [](const ::testing::TestParamInfo<PlanCase>& param_info) {
        return osclab::testing::caseName(param_info.param.args);
    });

}  // namespace
