// Forward kinematics from the DH table against the poses published for the course kit model,
// and the Simbody plant against the pure DH kinematics.
#include <gtest/gtest.h>

#include "model/Kinematics.h"
#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

TEST(Kinematics, KitModelPublishedPoses) {
    const RobotModel model = loadModelFile(kitModelPath());
    // shared/reference/puma560.md: q = 0 and q = (0, 0, 0, 0, 90°, 0).
    ChainPoses p = computeChainPoses(model, Eigen::VectorXd::Zero(6));
    EXPECT_NEAR((p.p_op - Eigen::Vector3d(0.4115, 0.1501, 0.5931)).norm(), 0.0, 1e-12);
    EXPECT_TRUE(p.tool.linear().isIdentity(1e-12));

    Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
    q[4] = deg(90);
    p = computeChainPoses(model, q);
    EXPECT_NEAR((p.p_op - Eigen::Vector3d(0.5715, 0.1501, 0.4331)).norm(), 0.0, 1e-12);
    Eigen::Quaterniond quat(p.tool.linear());
    if (quat.w() < 0) quat.coeffs() *= -1;
    EXPECT_NEAR(quat.w(), std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(quat.x(), 0.0, 1e-12);
    EXPECT_NEAR(quat.y(), std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(quat.z(), 0.0, 1e-12);
}

TEST(Kinematics, CorkeModelShoulderOffsetAndReach) {
    // Standard DH. The Robotics Toolbox gives fkine(qz).t = (0.4521, -0.15005, 0.4318) without
    // its 0.672 m base offset: a2 + a3 = 0.4521 along x, −d3 along y, d4 up.
    const RobotModel model = loadModelFile(corkeModelPath());
    const ChainPoses p = computeChainPoses(model, Eigen::VectorXd::Zero(6));
    EXPECT_NEAR((p.p_op - Eigen::Vector3d(0.4521, -0.15005, 0.4318)).norm(), 0.0, 1e-12);
}

TEST(Kinematics, PlantMatchesDhKinematicsAtRandomConfigurations) {
    for (const std::string& path : {kitModelPath(), corkeModelPath()}) {
        const Plant plant(loadModelFile(path));
        std::mt19937 rng(7);
        OpSpaceData d(plant);
        for (int k = 0; k < 50; ++k) {
            const Eigen::VectorXd q = randomVector(rng, 6, -M_PI, M_PI);
            const SimTK::State s =
                realizedState(plant, q, Eigen::VectorXd::Zero(6), SimTK::Stage::Position);
            computeKinematics(plant, s, d);
            const ChainPoses p = computeChainPoses(plant.model(), q);
            EXPECT_LT((d.p_WT - p.p_op).norm(), 1e-12) << path;
            EXPECT_LT((d.R_WT - p.tool.linear()).norm(), 1e-12) << path;
        }
    }
}

TEST(Kinematics, RejectsWrongSize) {
    const RobotModel model = loadModelFile(kitModelPath());
    EXPECT_THROW(computeChainPoses(model, Eigen::VectorXd::Zero(5)), std::invalid_argument);
}

}  // namespace
}  // namespace osclab::testing
