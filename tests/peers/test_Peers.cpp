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

// Joint frames from URDF: KDL's chain and the generated MJCF from the same JointFrames.
TEST(Peers, UrdfArmsAgreeWithKdlAndMujocoFromTheirJointFrames) {
    expectAgreement(loadModelFile(fr3ModelPath()), "fr3");
    expectAgreement(loadModelFile(iiwaModelPath()), "iiwa");
    expectAgreement(loadModelFile(kitUrdfModelPath()), "kit_urdf");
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

std::string sci(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

// MuJoCo importing the very URDF file osclab read (mj_loadXML, motor inertia as armature), on
// 64 seeded states within 90 % of the joint ranges: the whole set agrees to 1e-8.
double worstAgainstMujocosImport(const RobotModel& model, const std::string& urdf,
                                 bool exact_inertia = false) {
    peers::OsclabArm os(model);
    peers::MujocoArm mj(urdf, model, exact_inertia);
    const int n = model.dof();
    OpSpaceSet a(n), c(n), d(n);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst = 0;
    for (int k = 0; k < 64; ++k) {
        Eigen::VectorXd q(n), dq(n);
        for (int i = 0; i < n; ++i) {
            const Joint& j = model.joints[i];
            q[i] = 0.5 * (j.q_min + j.q_max) + 0.45 * (j.q_max - j.q_min) * u(rng);
            dq[i] = 1.5 * u(rng);
        }
        os.compute(q, dq, a);
        mj.compute(q, dq, c);
        worst = std::max(worst, peers::relativeDifference(a, c));
        computeOperationalSpace(os.plant(), q, dq, os.data());  // and the (q, q̇) path
        peers::copy(os.data(), d);
        worst = std::max(worst, peers::relativeDifference(d, c));
    }
    return worst;
}

// The FR3's tensors have a principal moment 400 times below the others (fr3_link7): MuJoCo's
// compiled inertias are 1e-7 off the file's there, and b and μ with them (1.7e-7 measured). With
// the file's tensors restored (MujocoArm.h) the rest of MuJoCo's import agrees to 1e-8.
TEST(Peers, Fr3AgreesWithMujocosImportOfTheSameUrdf) {
    const RobotModel model = loadModelFile(fr3ModelPath());
    const std::string urdf = dataDirectory() + "/models/fr3.urdf";
    const double as_compiled = worstAgainstMujocosImport(model, urdf);
    const double worst = worstAgainstMujocosImport(model, urdf, /*exact_inertia=*/true);
    ::testing::Test::RecordProperty("fr3_mujoco_urdf_as_compiled", sci(as_compiled));
    ::testing::Test::RecordProperty("fr3_mujoco_urdf", sci(worst));
    EXPECT_LT(as_compiled, 1e-6);
    EXPECT_LT(worst, 1e-8);
}

TEST(Peers, IiwaAgreesWithMujocosImportOfTheSameUrdf) {
    const double worst = worstAgainstMujocosImport(loadModelFile(iiwaModelPath()),
                                                   dataDirectory() + "/models/iiwa14.urdf");
    ::testing::Test::RecordProperty("iiwa_mujoco_urdf", sci(worst));
    EXPECT_LT(worst, 1e-8);
}

// The kit PUMA as export-urdf writes it (data/models/puma560.urdf). MuJoCo refuses links 1 and 3
// as published (they break the triangle inequality), so their tensors are restored after its
// compiler balanced them; its joints, frames, masses, centres of mass and the tool it fuses into
// link 6 are its own import. (The tensors themselves are checked by the round trip to the YAML,
// tests/model/test_UrdfExport.cpp.)
TEST(Peers, ExportedKitPumaAgreesWithMujocosImportOfTheSameUrdf) {
    const RobotModel model = loadModelFile(dataDirectory() + "/models/puma560_urdf.yaml");
    const double worst = worstAgainstMujocosImport(model, dataDirectory() + "/models/puma560.urdf",
                                                   /*exact_inertia=*/true);
    ::testing::Test::RecordProperty("kit_urdf_mujoco_urdf", sci(worst));
    EXPECT_LT(worst, 1e-8);
}

// And it can fail: one inertia component changed by 0.1 % in osclab's copy is caught.
TEST(Peers, AChangedInertiaInOneUrdfLinkIsCaught) {
    RobotModel model = loadModelFile(iiwaModelPath());
    model.joints[3].link.inertia_com(0, 0) *= 1.001;
    model.realized = {};
    const double worst = worstAgainstMujocosImport(model, dataDirectory() + "/models/iiwa14.urdf");
    ::testing::Test::RecordProperty("iiwa_changed_inertia", sci(worst));
    EXPECT_GT(worst, 1e-6);
}

}  // namespace
}  // namespace osclab::testing
