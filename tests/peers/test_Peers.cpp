// osclab's operational-space set against two independent libraries built from the same model
// file: Orocos KDL (its chain solvers) and MuJoCo (its compiled model). Relative agreement 1e-8
// on seeded random states, for both DH conventions and a generated redundant chain.
#include <gtest/gtest.h>

#include <random>

#include "model/ModelFile.h"
#include "peers/GeneratedChain.h"
#include "peers/KdlArm.h"
#include "peers/MujocoArm.h"
#include "peers/OsclabArm.h"
#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

using peers::OpSpaceSet;

void expectAgreement(const RobotModel& model, const char* label) {
    peers::OsclabArm os(model);
    peers::KdlArm kdl(model);
    peers::MujocoArm mj(model);
    const int n = model.dof();
    OpSpaceSet a(n), b(n), c(n), d(n);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst_kdl = 0, worst_mj = 0, worst_pure = 0;
    for (int k = 0; k < 32; ++k) {
        Eigen::VectorXd q(n), dq(n);
        for (int i = 0; i < n; ++i) q[i] = 1.5 * u(rng), dq[i] = 1.5 * u(rng);
        if (n == 6) q[4] = 0.6 + 0.5 * u(rng);  // clear of the wrist singularity
        os.compute(q, dq, a);
        kdl.compute(q, dq, b);
        mj.compute(q, dq, c);
        std::string what;
        worst_kdl = std::max(worst_kdl, peers::relativeDifference(a, b, &what));
        worst_mj = std::max(worst_mj, peers::relativeDifference(a, c, &what));
        // and osclab's path from (q, q̇) without Simbody
        computeOperationalSpace(os.plant(), q, dq, os.data());
        peers::copy(os.data(), d);
        worst_pure = std::max(worst_pure, peers::relativeDifference(d, c, &what));
    }
    ::testing::Test::RecordProperty(std::string(label) + "_kdl", std::to_string(worst_kdl));
    ::testing::Test::RecordProperty(std::string(label) + "_mujoco", std::to_string(worst_mj));
    EXPECT_LT(worst_kdl, 1e-8) << label;
    EXPECT_LT(worst_mj, 1e-8) << label;
    EXPECT_LT(worst_pure, 1e-8) << label;
}

TEST(Peers, KitModelAgreesWithKdlAndMujoco) {
    expectAgreement(loadModelFile(kitModelPath()), "kit");
}

TEST(Peers, CorkeModelAgreesWithKdlAndMujoco) {  // standard DH, a massless link 1
    expectAgreement(loadModelFile(corkeModelPath()), "corke");
}

TEST(Peers, GeneratedChainAgreesWithKdlAndMujoco) {
    expectAgreement(peers::generatedChain(12), "chain12");
}

// The check can fail: a model that differs in one inertia is caught.
TEST(Peers, ADifferentInertiaIsCaught) {
    RobotModel model = loadModelFile(kitModelPath());
    peers::OsclabArm os(model);
    model.joints[2].link.mass *= 1.001;
    peers::MujocoArm mj(model);
    OpSpaceSet a(6), c(6);
    Eigen::VectorXd q(6), dq(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.9, -0.2;
    dq << 0.5, -0.4, 0.3, 0.2, -0.1, 0.6;
    os.compute(q, dq, a);
    mj.compute(q, dq, c);
    EXPECT_GT(peers::relativeDifference(a, c), 1e-5);
}

}  // namespace
}  // namespace osclab::testing
