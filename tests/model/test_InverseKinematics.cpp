// Numerical inverse kinematics (src/model/InverseKinematics.cpp) on the arms without a closed
// form: seeded reachable poses reached to 1e-10 within the limits, unreachable ones refused in
// one line, the kit PUMA's closed-form solution found again, and the shell's setx and xtrack on
// the Franka.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>

#include "model/InverseKinematics.h"
#include "model/Kinematics.h"
#include "model/PumaInverseKinematics.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

VectorXd withinLimits(const RobotModel& m, std::mt19937& rng, double fraction) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    VectorXd q(m.dof());
    for (int i = 0; i < m.dof(); ++i) {
        const Joint& j = m.joints[i];
        q[i] = 0.5 * (j.q_min + j.q_max) + 0.5 * fraction * (j.q_max - j.q_min) * u(rng);
    }
    return q;
}

bool inLimits(const RobotModel& m, const VectorXd& q) {
    for (int i = 0; i < m.dof(); ++i)
        if (q[i] < m.joints[i].q_min || q[i] > m.joints[i].q_max) return false;
    return true;
}

class NumericalIk : public ::testing::TestWithParam<std::string> {};

// The pose of a seeded configuration, solved from another seeded configuration (far from it):
// reached to 1e-10 m and rad, within the joint limits.
TEST_P(NumericalIk, ReachesSeededPosesWithinTheLimits) {
    const RobotModel m = loadModelFile(GetParam());
    std::mt19937 rng(31);
    double worst = 0;
    for (int k = 0; k < 12; ++k) {
        const VectorXd target = withinLimits(m, rng, 0.9);
        const VectorXd start = withinLimits(m, rng, 0.9);
        const ChainPoses c = computeChainPoses(m, target);
        const IkResult r = solveInverseKinematics(m, c.p_op, c.tool.linear(), start);
        ASSERT_TRUE(r.ok) << GetParam() << " case " << k << ": " << r.reason;
        EXPECT_TRUE(inLimits(m, r.q));
        const ChainPoses got = computeChainPoses(m, r.q);
        worst =
            std::max({worst, (got.p_op - c.p_op).norm(),
                      Eigen::AngleAxisd(got.tool.linear() * c.tool.linear().transpose()).angle()});
    }
    EXPECT_LT(worst, 1e-10);
}

TEST_P(NumericalIk, RefusesAnUnreachablePoseInOneLine) {
    const RobotModel m = loadModelFile(GetParam());
    std::mt19937 rng(1);
    const IkResult r = solveInverseKinematics(
        m, Eigen::Vector3d(2.5, 0, 0.3), Eigen::Matrix3d::Identity(), withinLimits(m, rng, 0.5));
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.reason.find("goal out of reach"), std::string::npos) << r.reason;
    EXPECT_EQ(r.reason.find('\n'), std::string::npos);
    EXPECT_GT(r.position_error, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Arms, NumericalIk,
                         ::testing::Values(fr3ModelPath(), iiwaModelPath(), corkeModelPath()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                             if (p.param.find("fr3") != std::string::npos) return "Fr3";
                             if (p.param.find("iiwa") != std::string::npos) return "Iiwa";
                             return "Corke";
                         });

// On the kit PUMA, from a configuration near the goal's, the closed form's solution on the
// current branch.
TEST(NumericalIk, FindsTheClosedFormSolutionOnTheKitPuma) {
    const RobotModel m = loadModelFile(kitModelPath());
    const PumaInverseKinematics closed(m);
    std::mt19937 rng(7);
    for (int k = 0; k < 10;) {
        const VectorXd target = randomRegularQ(rng);
        const VectorXd start = target + randomVector(rng, 6, -0.15, 0.15);
        if (!inLimits(m, target) || !inLimits(m, start)) continue;
        ++k;
        const ChainPoses c = computeChainPoses(m, target);
        const VectorXd expected = closed.solveNear(c.p_op, c.tool.linear(), start);
        const IkResult r = solveInverseKinematics(m, c.p_op, c.tool.linear(), start);
        ASSERT_TRUE(r.ok) << r.reason;
        EXPECT_LT((r.q - expected).cwiseAbs().maxCoeff(), 1e-8) << "case " << k;
    }
}

// On a redundant arm the solution stays near the posture: of two postures, each solution is
// nearer its own.
TEST(NumericalIk, ARedundantArmsSolutionStaysNearThePosture) {
    const RobotModel m = loadModelFile(fr3ModelPath());
    VectorXd target(7), a(7), b(7);
    target << 0.1, -0.5, 0.1, -2.0, 0.1, 1.6, 0.7;
    a << 0.6, -0.5, -0.4, -2.0, 0.3, 1.6, 0.7;
    b << -0.6, -0.5, 0.6, -2.0, -0.3, 1.6, 0.7;
    const ChainPoses c = computeChainPoses(m, target);
    const IkResult ra = solveInverseKinematics(m, c.p_op, c.tool.linear(), target, a);
    const IkResult rb = solveInverseKinematics(m, c.p_op, c.tool.linear(), target, b);
    ASSERT_TRUE(ra.ok && rb.ok) << ra.reason << rb.reason;
    EXPECT_LT((ra.q - a).norm(), (ra.q - b).norm());
    EXPECT_LT((rb.q - b).norm(), (rb.q - a).norm());
}

// The shell: setx and xtrack on the Franka reach the typed pose; an unreachable one is one line.
TEST(NumericalIk, SetxAndXtrackWorkOnTheFranka) {
    const std::string dir = tempDir("ik_shell");
    std::ofstream(dir + "/s.osc") << "setq 0 -45 0 -135 0 90 45\nsetx 0.4 0.1 0.5 0 1 0 0\nxpos\n"
                                     "xtrack 0.45 -0.1 0.4 0 1 0 0\nwait 4\nxpos\n";
    const CommandResult r = runOsclab("run " + dir + "/s.osc --model " + fr3ModelPath());
    ASSERT_EQ(r.code, 0) << r.err;
    std::istringstream out(r.out);
    std::string line;
    std::vector<std::vector<double>> poses;
    while (std::getline(out, line)) {
        std::istringstream words(line);
        std::vector<double> v;
        for (double x; words >> x;) v.push_back(x);
        if (v.size() == 7) poses.push_back(v);
    }
    ASSERT_GE(poses.size(), 2u) << r.out;
    EXPECT_NEAR(poses.front()[0], 0.4, 1e-6);
    EXPECT_NEAR(poses.front()[1], 0.1, 1e-6);
    EXPECT_NEAR(poses.front()[2], 0.5, 1e-6);
    EXPECT_NEAR(poses.back()[0], 0.45, 1e-3);
    EXPECT_NEAR(poses.back()[1], -0.1, 1e-3);
    EXPECT_NEAR(poses.back()[2], 0.4, 1e-3);
    std::ofstream(dir + "/far.osc") << "setx 2 0 0.3 0 1 0 0\n";
    const CommandResult far = runOsclab("run " + dir + "/far.osc --model " + fr3ModelPath());
    EXPECT_EQ(far.code, 2);
    EXPECT_NE(far.err.find("setx: goal out of reach"), std::string::npos) << far.err;
    EXPECT_EQ(std::count(far.err.begin(), far.err.end(), '\n'), 1) << far.err;
}

}  // namespace
}  // namespace osclab::testing
