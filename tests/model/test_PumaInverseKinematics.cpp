// Closed-form PUMA IK: forward kinematics of every returned branch reproduces the goal; the
// configuration's own branch is found; unreachable goals and joint limits give clear errors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "model/Kinematics.h"
#include "model/PumaInverseKinematics.h"
#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

double poseError(const RobotModel& m, const VectorXd& q, const Eigen::Vector3d& p,
                 const Eigen::Matrix3d& R) {
    const ChainPoses c = computeChainPoses(m, q);
    return (c.p_op - p).norm() + Eigen::AngleAxisd(c.tool.linear() * R.transpose()).angle();
}

TEST(PumaInverseKinematics, EveryBranchReproducesTheGoal) {
    const RobotModel m = loadModelFile(kitModelPath());
    const PumaInverseKinematics ik(m);
    std::mt19937 rng(5);
    int eight = 0;
    for (int k = 0; k < 300; ++k) {
        const VectorXd q = randomVector(rng, 6, -M_PI, M_PI);
        const ChainPoses c = computeChainPoses(m, q);
        const auto all = ik.solveAll(c.p_op, c.tool.linear());
        ASSERT_FALSE(all.empty()) << k;
        for (const VectorXd& s : all) EXPECT_LT(poseError(m, s, c.p_op, c.tool.linear()), 1e-9);
        eight += all.size() == 8;
        // The original configuration is among them (up to 2π).
        bool found = false;
        for (const VectorXd& s : all) {
            VectorXd d = s - q;
            for (int i = 0; i < 6; ++i) d[i] = std::remainder(d[i], 2 * M_PI);
            found = found || d.norm() < 1e-7;
        }
        EXPECT_TRUE(found) << k;
    }
    EXPECT_GT(eight, 250);  // all eight branches exist for most reachable goals
}

TEST(PumaInverseKinematics, SolveNearKeepsTheBranchAndTheLimits) {
    const RobotModel m = loadModelFile(kitModelPath());
    const PumaInverseKinematics ik(m);
    VectorXd q(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.9, -0.2;
    const ChainPoses c = computeChainPoses(m, q);
    const VectorXd s = ik.solveNear(c.p_op, c.tool.linear(), q + VectorXd::Constant(6, 0.05));
    EXPECT_LT((s - q).norm(), 1e-8);
    EXPECT_TRUE(ik.branchOf(s) == ik.branchOf(q));
    // Experiment 1's poses are reachable from a configuration on that branch.
    for (const Eigen::Vector4d& quat :
         {Eigen::Vector4d(.8, 0, .6, 0), Eigen::Vector4d(.5, .5, .5, .5)}) {
        const Eigen::Matrix3d R =
            Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
        const Eigen::Vector3d p =
            quat[0] == .8 ? Eigen::Vector3d(.4, .2, .7) : Eigen::Vector3d(.9, -.2, -.1);
        const VectorXd g = ik.solveNear(p, R, q);
        EXPECT_LT(poseError(m, g, p, R), 1e-9);
        for (int i = 0; i < 6; ++i) {
            EXPECT_GE(g[i], m.joints[i].q_min);
            EXPECT_LE(g[i], m.joints[i].q_max);
        }
    }
}

TEST(PumaInverseKinematics, ClearErrors) {
    const RobotModel m = loadModelFile(kitModelPath());
    const PumaInverseKinematics ik(m);
    const VectorXd q = VectorXd::Zero(6);
    try {
        ik.solveNear(Eigen::Vector3d(2.0, 0, 0), Eigen::Matrix3d::Identity(), q);
        FAIL();
    } catch (const IkError& e) {
        EXPECT_NE(std::string(e.what()).find("out of reach"), std::string::npos) << e.what();
    }
    EXPECT_THROW(PumaInverseKinematics(loadModelFile(corkeModelPath())), std::invalid_argument);
}

}  // namespace
}  // namespace osclab::testing
