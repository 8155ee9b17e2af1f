// The realizability construction: what it builds is realizable, and it preserves the dynamics.
#include <gtest/gtest.h>

#include "model/Plant.h"
#include "model/RealizedInertia.h"
#include "support/Fixtures.h"
#include "support/ReferenceDynamics.h"

namespace osclab::testing {
namespace {

TEST(RealizedInertia, Classification) {
    EXPECT_TRUE(isRealizableInertia(Eigen::Vector3d(1, 1, 1).asDiagonal()));
    EXPECT_TRUE(isRealizableInertia(Eigen::Vector3d(1, 1, 2).asDiagonal()));  // lamina
    EXPECT_TRUE(isRealizableInertia(Eigen::Matrix3d::Zero()));                // point mass
    EXPECT_FALSE(isRealizableInertia(Eigen::Vector3d(0, 0, 0.35).asDiagonal()));
    EXPECT_FALSE(isRealizableInertia(Eigen::Vector3d(0.192, 0.0154, 0.212).asDiagonal()));
    EXPECT_FALSE(isRealizableInertia(Eigen::Vector3d(-1, 1, 1).asDiagonal()));
}

TEST(RealizedInertia, KitLinksAreSplitMinimallyAboutTheirJointAxes) {
    const RobotModel m = loadModelFile(kitModelPath());
    const InertiaRealization result = realizeInertias(m);
    ASSERT_TRUE(result.ok());
    const RealizedInertias& r = result.realized;
    for (const MassProperties& mp : r.link) EXPECT_TRUE(isRealizableInertia(mp.inertia_com));
    // Link 1: all of Izz moves (only Izz can matter for a link turning about a fixed axis).
    EXPECT_NEAR(r.link[0].inertia_com.norm(), 0.0, 1e-9);
    // Link 3: just enough that Ixx + Iyy = Izz.
    EXPECT_NEAR(r.link[2].inertia_com(2, 2), 0.192 + 0.0154, 1e-9);
    // M_add: motors on the diagonal, 0.35 on (1,1), k = 0.0046 on the (2,3) block since
    // ω3·z3 = q̇2 + q̇3.
    const double k = 0.212 - 0.2074;
    EXPECT_NEAR(r.M_add(0, 0), 1.140 + 0.35, 1e-9);
    EXPECT_NEAR(r.M_add(1, 1), 4.710 + k, 1e-9);
    EXPECT_NEAR(r.M_add(1, 2), k, 1e-9);
    EXPECT_NEAR(r.M_add(2, 2), 0.830 + k, 1e-9);
    EXPECT_NEAR(r.M_add(3, 3), 0.200, 1e-15);
    EXPECT_EQ(r.notes.size(), 2u);
}

TEST(RealizedInertia, RealizedBodiesPlusMaddReproduceTheTable) {
    // The Newton–Euler of the realized bodies (no motors) plus M_add q̈ equals the Newton–Euler
    // of the table as printed, at random states: b and G unchanged, M exactly.
    for (const std::string& path : {kitModelPath(), corkeModelPath()}) {
        const RobotModel table = loadModelFile(path);
        const RealizedInertias r = realizeInertias(table).realized;
        RobotModel realized = table;
        for (int i = 0; i < 6; ++i) realized.joints[i].link = r.link[i];
        std::mt19937 rng(11);
        for (int k = 0; k < 20; ++k) {
            const Eigen::VectorXd q = randomVector(rng, 6, -M_PI, M_PI);
            const Eigen::VectorXd dq = randomVector(rng, 6, -2, 2);
            const Eigen::VectorXd ddq = randomVector(rng, 6, -5, 5);
            const Eigen::VectorXd lhs =
                referenceInverseDynamics(realized, q, dq, ddq, {true, false}) + r.M_add * ddq;
            const Eigen::VectorXd rhs = referenceInverseDynamics(table, q, dq, ddq);
            EXPECT_LT(relErr(lhs, rhs), 1e-12) << path;
        }
    }
}

TEST(RealizedInertia, RejectsAxisNotAtConstantAngle) {
    // Twist axis 3 by 45° from axis 2: its angle to axis 1 then changes with q2, so inertia
    // moved off link 3 would not be a constant joint-space inertia.
    RobotModel m = loadModelFile(kitModelPath());
    m.joints[2].dh.alpha = M_PI / 4;  // axis 3 no longer parallel to axis 2
    m.joints[2].link.inertia_com = Eigen::Vector3d(0.192, 0.0154, 0.212).asDiagonal();
    const InertiaRealization r = realizeInertias(m);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.problem->joint, 2);  // 0-based: joint 3
    EXPECT_NE(r.problem->reason.find("not at a constant angle to joint 1"), std::string::npos)
        << r.problem->reason;
    // The plant refuses such a model (realized in code, with the joint in the message).
    m.realized = {};
    try {
        Plant plant(m);
        ADD_FAILURE() << "the plant accepted a non-realizable model";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("joint 3"), std::string::npos) << e.what();
    }
}

// Simbody's forward dynamics solves with the bodies' own inertia (M_add enters as a force): a
// joint that moves none of it cannot be simulated, whatever its motor inertia. Found by the model
// fuzzer: the kit's waist alone (all its inertia is the excess about the axis) stepped into
// Simbody's "Unable to advance time" at t = 0; it is now one line at load.
TEST(RealizedInertia, RefusesAJointThatMovesNoBodyInertia) {
    RobotModel m = loadModelFile(kitModelPath());
    m.joints.resize(1);
    m.tool = Tool{};
    m.realized = {};
    const InertiaRealization r = realizeInertias(m);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.problem->joint, 0);
    EXPECT_NE(r.problem->reason.find("no body inertia moves with this joint"), std::string::npos)
        << r.problem->reason;
    // With a body on the next joint the waist moves that body's inertia: accepted.
    RobotModel two = loadModelFile(kitModelPath());
    two.joints.resize(2);
    two.tool = Tool{};
    two.realized = {};
    EXPECT_TRUE(realizeInertias(two).ok());
    // A last link without mass and only motor inertia (a URDF flange joint): refused too.
    RobotModel bare = loadModelFile(iiwaModelPath());
    bare.joints.back().link = MassProperties{};
    bare.realized = {};
    const InertiaRealization rb = realizeInertias(bare);
    ASSERT_FALSE(rb.ok());
    EXPECT_EQ(rb.problem->joint, 6);
}

// The loader realizes the inertias once and the plant builds from that result: the bodies the
// plant has are the loader's, and M_add is the loader's.
TEST(RealizedInertia, TheLoaderHandsItsRealizationToThePlant) {
    RobotModel m = loadModelFile(kitModelPath());
    ASSERT_EQ(m.realized.link.size(), 6u);
    EXPECT_EQ(m.realized.notes.size(), 2u);
    // Mark the handed-over result: a plant that realized anew would not see the mark.
    m.realized.M_add(3, 3) += 0.25;
    const Plant plant(m);
    EXPECT_DOUBLE_EQ(plant.M_add()(3, 3), m.realized.M_add(3, 3));
    m.realized = {};
    const Plant fresh(m);
    EXPECT_NEAR(fresh.M_add()(3, 3), 0.200, 1e-15);
}

}  // namespace
}  // namespace osclab::testing
