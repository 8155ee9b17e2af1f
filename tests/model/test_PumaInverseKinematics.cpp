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

std::string ikMessage(const PumaInverseKinematics& ik, const Eigen::Vector3d& p,
                      const Eigen::Matrix3d& R, const VectorXd& q) {
    try {
        ik.solveNear(p, R, q);
    } catch (const IkError& e) {
        return e.what();
    }
    return "(solved)";
}

// Each message names the cause that holds: a wrist centre near the base's axis is inside the
// shoulder offset (though closer than the reach), a far one beyond the reach, and a joint just
// past a limit is printed with the digits that show it (the kit's q4 max is 3.14159 rad).
TEST(PumaInverseKinematics, MessagesNameTheCauseThatHolds) {
    const RobotModel m = loadModelFile(kitModelPath());
    const PumaInverseKinematics ik(m);
    const VectorXd q0 = VectorXd::Zero(6);
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    const std::string inside = ikMessage(ik, {0, 0, 0.5}, I, q0);
    EXPECT_NE(inside.find("inside the shoulder offset of 0.1501 m"), std::string::npos) << inside;
    const std::string far = ikMessage(ik, {2, 0, 0}, I, q0);
    EXPECT_NE(far.find("beyond the arm's reach of 0.8783 m"), std::string::npos) << far;
    EXPECT_NE(ikMessage(ik, {0, 0, 1e308}, I, q0).find("beyond the arm's reach"),
              std::string::npos);

    VectorXd q(6);
    q << 0, -45, 30, 180, 45, 0;
    q *= M_PI / 180;
    const ChainPoses c = computeChainPoses(m, q);
    VectorXd near = q;
    near[3] = 170 * M_PI / 180;
    const std::string limit = ikMessage(ik, c.p_op, c.tool.linear(), near);
    EXPECT_NE(
        limit.find("joint 4 would be 180 deg, outside its limits -129.99989 to 179.999848 deg"),
        std::string::npos)
        << limit;
    // Within 1e-9 rad of a limit is at it: the solution is clamped there.
    q[3] = m.joints[3].q_max + 5e-10;
    const ChainPoses at = computeChainPoses(m, q);
    near[3] = m.joints[3].q_max - 0.1;
    const VectorXd sol = ik.solveNear(at.p_op, at.tool.linear(), near);
    EXPECT_DOUBLE_EQ(sol[3], m.joints[3].q_max);
}

}  // namespace
}  // namespace osclab::testing
