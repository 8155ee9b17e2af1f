// Forward kinematics from the DH table against the poses published for the course kit model,
// and the Simbody plant against the pure DH kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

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

// The servo's written-out DH transform gives the very doubles of Eigen's composition of
// rotations and translations (== per entry: equal values, a zero's sign aside), for both
// conventions, the kit's rows and random ones, at random angles.
TEST(Kinematics, WrittenOutDhTransformIsEigensBitForBit) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> angle(-7.0, 7.0), length(-1.0, 1.0);
    std::vector<DhRow> rows;
    for (const Joint& j : loadModelFile(kitModelPath()).joints) rows.push_back(j.dh);
    for (const double alpha : {0.0, M_PI / 2, -M_PI / 2, M_PI}) {
        DhRow r;
        r.alpha = alpha;
        r.a = length(rng);
        r.d = length(rng);
        rows.push_back(r);
    }
    for (int k = 0; k < 20; ++k) {
        DhRow r;
        r.alpha = angle(rng);
        r.a = length(rng);
        r.d = length(rng);
        r.theta_offset = angle(rng);
        rows.push_back(r);
    }
    long compared = 0;
    for (const DhConvention c : {DhConvention::Modified, DhConvention::Standard}) {
        for (const DhRow& row : rows) {
            const DhConstants k = dhConstants(row);
            for (int n = 0; n < 50; ++n) {
                const double q = n == 0 ? 0.0 : angle(rng);
                const Eigen::Matrix4d a = dhTransform(c, row, q).matrix();
                const Eigen::Matrix4d b = dhTransformFast(c, row, k, q).matrix();
                for (int i = 0; i < 16; ++i) {
                    ASSERT_TRUE(a.data()[i] == b.data()[i])
                        << "entry " << i << ": " << a.data()[i] << " vs " << b.data()[i];
                }
                ++compared;
            }
        }
    }
    EXPECT_EQ(compared, 2 * 30 * 50);
}

TEST(Kinematics, RejectsWrongSize) {
    const RobotModel model = loadModelFile(kitModelPath());
    EXPECT_THROW(computeChainPoses(model, Eigen::VectorXd::Zero(5)), std::invalid_argument);
}

}  // namespace
}  // namespace osclab::testing
