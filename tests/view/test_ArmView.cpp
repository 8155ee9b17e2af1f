// The arm the 3-D views draw (src/view/ArmView.cpp): its skeleton against the DH table and
// Simbody's plant, the frames taken from a gather file, and the still frames left out.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "model/OperationalSpace.h"
#include "shell/Shell.h"
#include "support/Fixtures.h"
#include "support/TempDir.h"
#include "view/ArmView.h"
#include "view/ViewerPage.h"

namespace osclab {
namespace {

using testing::kitModelPath;

double polylineLength(const std::vector<Eigen::Vector3d>& line) {
    double len = 0;
    for (std::size_t i = 1; i < line.size(); ++i) len += (line[i] - line[i - 1]).norm();
    return len;
}

// A short gathered run: goto, then a still hold (the arm at rest for the last second).
std::string gatheredRun(const std::string& dir) {
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, dir);
    for (const char* line :
         {"torqlim off", "setq 20 -30 150 10 40 -20", "jhold", "startgather run.csv 200",
          "jgoto 35 -40 150 10 40 -20", "wait 3", "stopgather"})
        shell.execute(line);
    return dir + "/run.csv";
}

// Every segment of the skeleton is a length of the model: the polyline's length is the same at
// every configuration, Σ(|a_i| + |d_i|) plus the tool's offsets, and it ends at the operational
// point Simbody's plant computes.
TEST(ArmView, SkeletonIsTheDhChainAndEndsAtSimbodysTip) {
    const RobotModel model = loadModelFile(kitModelPath());
    double expected = 0;
    for (const Joint& j : model.joints) expected += std::abs(j.dh.a) + std::abs(j.dh.d);
    expected += Eigen::Vector3d(model.tool.T_last_tool.block<3, 1>(0, 3)).norm() +
                model.tool.p_tool_op.norm();
    const Plant plant(model);
    OpSpaceData d(plant);
    std::mt19937 rng(7);
    for (int k = 0; k < 20; ++k) {
        const Eigen::VectorXd q = testing::randomVector(rng, 6, -2.5, 2.5);
        const view::ArmPose a = view::armPose(model, q);
        EXPECT_NEAR(polylineLength(a.links), expected, 1e-12) << "q #" << k;
        EXPECT_TRUE(a.links.front().isZero());
        const SimTK::State s = testing::realizedState(plant, q, Eigen::VectorXd::Zero(6));
        computeKinematics(plant, s, d);
        EXPECT_LT((a.links.back() - d.p_WT).norm(), 1e-12) << "q #" << k;
        EXPECT_LT((a.p_WO - d.p_WT).norm(), 1e-12);
        EXPECT_LT((a.X_WT.linear() - d.R_WT).norm(), 1e-12);
        ASSERT_EQ(a.joint_axis.size(), 6u);
        for (const Eigen::Vector3d& u : a.joint_axis) EXPECT_NEAR(u.norm(), 1.0, 1e-12);
    }
    EXPECT_THROW(view::armPose(model, Eigen::VectorXd::Zero(5)), std::invalid_argument);
}

TEST(ArmView, FramesAreAboutThirtyPerSecondWithTheEnds) {
    const GatherFile g(gatheredRun(testing::tempDir("armview_frames")));
    const std::vector<std::size_t> rows = view::frameRows(g.rows(), 30.0);
    ASSERT_GT(rows.size(), 10u);
    EXPECT_EQ(rows.front(), 0u);
    EXPECT_EQ(rows.back(), g.size() - 1);
    for (std::size_t i = 1; i + 1 < rows.size(); ++i) {
        const double dt = g[rows[i]].t - g[rows[i - 1]].t;
        EXPECT_GE(dt, 1.0 / 30 - 1e-9);
        EXPECT_LT(dt, 1.0 / 30 + 1.0 / 200 + 1e-9);  // the next row of a 200 Hz file
    }
    EXPECT_THROW(view::frameRows(g.rows(), 0.0), std::invalid_argument);
}

// Leaving still frames out loses nothing on screen: at every 30 Hz frame of the file, the frame a
// view shows then (the last one kept at or before its time) draws the arm within kStill.
TEST(ArmView, StillFramesAreLeftOutWithoutChangingWhatIsShown) {
    const RobotModel model = loadModelFile(kitModelPath());
    const GatherFile g(gatheredRun(testing::tempDir("armview_still")));
    const view::ViewRun run = view::viewRun(model, g, "run");
    const std::vector<std::size_t> all = view::frameRows(g.rows(), view::kFramesPerSecond);
    EXPECT_LT(run.frames(), all.size()) << "the hold at the end is still";
    EXPECT_GT(run.frames(), 10u);
    EXPECT_NEAR(run.t.back(), g.rows().back().t - g[0].t, 1e-12);
    int dropped = 0;
    for (std::size_t row : all) {
        const double t = g[row].t - g[0].t;
        std::size_t k = 0;
        while (k + 1 < run.frames() && run.t[k + 1] <= t + 1e-12) ++k;
        dropped += std::abs(run.t[k] - t) > 1e-12;
        const view::ArmPose a = view::armPose(model, g[row].q);
        for (std::size_t i = 0; i < a.links.size(); ++i)
            EXPECT_LE((a.links[i] - run.arm[k].links[i]).norm(), view::kStill + 1e-12)
                << "t = " << t << ", point " << i;
    }
    EXPECT_EQ(static_cast<std::size_t>(dropped), all.size() - run.frames());
    // The drawn tip is osclab's kinematics of the gathered q; the file's is Simbody's (both as
    // the file's digits hold them).
    EXPECT_LT(run.tip_discrepancy, 1e-8);
    EXPECT_TRUE(run.has_desired);
    EXPECT_EQ(run.modes, (std::vector<std::string>{"jhold", "jgoto"}));
}

TEST(ArmView, ARunOfAnotherArmIsRefusedNamingBoth) {
    RobotModel five = loadModelFile(kitModelPath());
    five.joints.pop_back();
    const GatherFile g(gatheredRun(testing::tempDir("armview_joints")));
    try {
        view::viewRun(five, g, "run");
        FAIL() << "no throw";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("the file has 6 joints"), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("has 5"), std::string::npos) << e.what();
    }
    EXPECT_THROW(view::viewRun(loadModelFile(kitModelPath()), std::vector<GatherRow>{}, "x", "x"),
                 std::invalid_argument);
}

TEST(ArmView, FloorLiesBelowTheLowestPointAndNeverAboveTheBase) {
    view::ViewRun high, low;
    view::ArmPose a;
    a.links = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0.5)};
    high.arm = {a};
    EXPECT_DOUBLE_EQ(view::floorHeight({high}), -0.1);
    a.links.push_back(Eigen::Vector3d(0.3, 0, -0.42));
    low.arm = {a};
    EXPECT_NEAR(view::floorHeight({high, low}), -0.5, 1e-12);  // -0.47 rounded down
}

}  // namespace
}  // namespace osclab

namespace osclab {
namespace {

// A file gathered from t = 4 s shows those times (not re-based to 0), in the run and in the
// page's JSON, with the run's colour.
TEST(ArmView, AFileGatheredLaterKeepsItsOwnTimes) {
    const std::string dir = testing::tempDir("armview_times");
    std::ostringstream out;
    Shell shell(loadModelFile(testing::kitModelPath()), out, dir);
    for (const char* line :
         {"setq 20 -30 150 10 40 -20", "jhold", "wait 4", "startgather late.csv 100",
          "jgoto 35 -40 150 10 40 -20", "wait 2.07", "stopgather"})
        shell.execute(line);
    view::ViewRun run = view::viewRun(loadModelFile(testing::kitModelPath()),
                                      GatherFile(dir + "/late.csv"), "late");
    EXPECT_DOUBLE_EQ(run.t.front(), 4.0);
    EXPECT_NEAR(run.t.back(), 6.07, 1e-9);
    run.color = "#123456";
    view::View v;
    v.id = "late";
    v.runs.push_back(run);
    const std::string json = view::viewJson(v);
    EXPECT_NE(json.find("\"t\":[4.0,"), std::string::npos) << json.substr(0, 300);
    EXPECT_NE(json.find("\"color\":\"#123456\""), std::string::npos);
}

}  // namespace
}  // namespace osclab
