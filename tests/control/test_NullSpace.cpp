// The null space of the operational task on the 7-joint arms (src/control/NullSpace.cpp): the
// projector's identities on seeded states, and in simulation the dynamic consistency Khatib's
// J̄ gives (a posture torque leaves the task's motion as it was) and the kinematic projector
// does not.
#include <gtest/gtest.h>

#include <random>

#include "control/Controllers.h"
#include "control/NullSpace.h"
#include "shell/Gather.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Seeded states within 90 % of the joint ranges, with the model computed at each.
template <typename Check>
void onSeededStates(const std::string& model_path, int count, Check check) {
    const Plant plant(loadModelFile(model_path));
    OpSpaceData d(plant);
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int n = plant.dof();
    for (int k = 0; k < count; ++k) {
        VectorXd q(n), dq(n);
        for (int i = 0; i < n; ++i) {
            const Joint& j = plant.model().joints[i];
            q[i] = 0.5 * (j.q_min + j.q_max) + 0.45 * (j.q_max - j.q_min) * u(rng);
            dq[i] = u(rng);
        }
        computeOperationalSpace(plant, q, dq, d);
        check(d, q);
    }
}

std::string sci(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

double relMax(const MatrixXd& a, double scale) { return a.cwiseAbs().maxCoeff() / scale; }

class NullSpaceIdentities : public ::testing::TestWithParam<std::string> {};

// N = 1 − J̄J with J̄ = M⁻¹JᵀΛ: J M⁻¹ Nᵀ = 0 (null-space torques cause no task acceleration),
// N² = N, J N = 0, N J̄ = 0 and the weighted symmetry M⁻¹Nᵀ = N M⁻¹, to 1e-10.
TEST_P(NullSpaceIdentities, DynamicallyConsistentProjector) {
    double worst = 0;
    onSeededStates(GetParam(), 32, [&](const OpSpaceData& d, const VectorXd&) {
        MatrixXd NT;
        nullSpaceProjectorTranspose(NullSpacePolicy::Dynamic, d, NT);
        const MatrixXd N = NT.transpose();
        const MatrixXd Minv = d.M.inverse();
        const double sJ = d.J.cwiseAbs().maxCoeff(), sM = Minv.cwiseAbs().maxCoeff();
        worst = std::max({worst, relMax(d.J * Minv * NT, sJ * sM), relMax(N * N - N, 1.0),
                          relMax(d.J * N, sJ), relMax(N * d.Jbar, d.Jbar.cwiseAbs().maxCoeff()),
                          relMax(Minv * NT - N * Minv, sM)});
        // and it is not trivial: rank n − 6
        EXPECT_NEAR(N.trace(), static_cast<double>(d.M.rows()) - 6.0, 1e-9);
    });
    ::testing::Test::RecordProperty("worst", sci(worst));
    EXPECT_LT(worst, 1e-10);
}

// The kinematic projector 1 − J⁺J is a projector onto the same null space of J, but its torques
// do accelerate the task: J M⁻¹ N_kᵀ is not 0.
TEST_P(NullSpaceIdentities, KinematicProjectorIsAProjectorButNotConsistent) {
    double smallest_coupling = 1e300;
    onSeededStates(GetParam(), 32, [&](const OpSpaceData& d, const VectorXd&) {
        MatrixXd NT;
        nullSpaceProjectorTranspose(NullSpacePolicy::Kinematic, d, NT);
        const MatrixXd N = NT.transpose();
        EXPECT_LT(relMax(N * N - N, 1.0), 1e-10);
        EXPECT_LT(relMax(d.J * N, d.J.cwiseAbs().maxCoeff()), 1e-10);
        const MatrixXd Minv = d.M.inverse();
        smallest_coupling =
            std::min(smallest_coupling, relMax(d.J * Minv * NT, 1.0) / relMax(d.J * Minv, 1.0));
    });
    ::testing::Test::RecordProperty("smallest_coupling", sci(smallest_coupling));
    EXPECT_GT(smallest_coupling, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Arms, NullSpaceIdentities,
                         ::testing::Values(fr3ModelPath(), iiwaModelPath()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                             return std::string(p.param.find("fr3") != std::string::npos ? "Fr3"
                                                                                         : "Iiwa");
                         });

TEST(NullSpace, NamesAndOneLineForAnUnknownPolicy) {
    for (NullSpacePolicy p :
         {NullSpacePolicy::Dynamic, NullSpacePolicy::Kinematic, NullSpacePolicy::None})
        EXPECT_EQ(parseNullSpacePolicy(nullSpacePolicyName(p)), p);
    EXPECT_THROW(parseNullSpacePolicy("dynamik"), std::invalid_argument);
}

// The tip's path of a `track` on the FR3, servo continuous, integrator accuracy 1e-10, with the
// posture task pulling the elbow toward another posture (`null POLICY`) or with no null-space
// torque at all (`null none`). Torque limits off and policy none: clamping and the singularity
// switch depend on the configuration, which the null-space motion changes (with them on, the
// runs differ by 2.7e-2 under the dynamic projector too, measured).
GatherFile trackRun(const std::string& dir, const std::string& policy) {
    std::ofstream(dir + "/" + policy + ".osc")
        << "integrator rkm 1e-10\nservo continuous\ntorqlim off\npolicy none\nsetq 0 -45 0 -135 0 "
           "90 45\n"
           "posture 20 -30 25 -110 -20 100 60\nkp 100 posture\nkv 20 posture\nnull "
        << policy << "\nhold\nstartgather " << policy
        << ".csv 200\ntrack 0.35 0.1 0.45 0 1 0 0\nwait 1.5\nstopgather\n";
    const CommandResult r =
        runOsclab("run " + dir + "/" + policy + ".osc --model " + fr3ModelPath() + " --out " + dir);
    EXPECT_EQ(r.code, 0) << r.err;
    return GatherFile(dir + "/" + policy + ".csv");
}

// Largest difference between two runs' tip positions and orientations (m, quaternion units,
// a quaternion and its negative being one rotation).
double largestTaskDifference(const GatherFile& a, const GatherFile& b) {
    EXPECT_EQ(a.size(), b.size());
    double worst = 0;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
        worst = std::max({worst, (a[k].p - b[k].p).cwiseAbs().maxCoeff(),
                          std::min((a[k].quat - b[k].quat).cwiseAbs().maxCoeff(),
                                   (a[k].quat + b[k].quat).cwiseAbs().maxCoeff())});  // q ≡ −q
    return worst;
}

// Dynamic consistency shown in simulation: the task moves the same with the posture torque as
// without it (to integration error) under J̄, and visibly differently under 1 − J⁺J; the
// posture torque did act (the elbow moved, the null-space torque is not zero).
TEST(NullSpace, APostureTorqueLeavesTheTaskAloneOnlyWhenDynamicallyConsistent) {
    const std::string dir = tempDir("nullspace_sim");
    const GatherFile none = trackRun(dir, "none");
    const GatherFile dynamic = trackRun(dir, "dynamic");
    const GatherFile kinematic = trackRun(dir, "kinematic");
    const double d_dyn = largestTaskDifference(dynamic, none);
    const double d_kin = largestTaskDifference(kinematic, none);
    ::testing::Test::RecordProperty("dynamic_vs_none", sci(d_dyn));
    ::testing::Test::RecordProperty("kinematic_vs_none", sci(d_kin));
    EXPECT_LT(d_dyn, 1e-8);
    EXPECT_GT(d_kin, 1e-4);
    double peak_null = 0, joint_change = 0;
    for (std::size_t k = 0; k < dynamic.size(); ++k) {
        peak_null = std::max(peak_null, dynamic[k].null_tau);
        joint_change = std::max(joint_change, (dynamic[k].q - none[k].q).cwiseAbs().maxCoeff());
        EXPECT_EQ(none[k].null_tau, 0.0);
    }
    EXPECT_GT(peak_null, 1.0) << "the posture torque acted";
    EXPECT_GT(joint_change, 0.05) << "and moved the arm in the null space (rad)";
}

// A 7-joint arm holding its tip: with no null-space torque the lab's law Jᵀ(ΛF + μ + p) leaves
// gravity's null-space share uncompensated and the elbow falls through its self-motion while the
// tip stays; the posture task (here the configuration at the task's start, the default) holds
// the whole arm still.
TEST(NullSpace, WithoutNullSpaceControlTheElbowFallsAndThePostureHoldsIt) {
    const std::string dir = tempDir("nullspace_hold");
    auto hold = [&](const std::string& policy) {
        std::ofstream(dir + "/" + policy + ".osc")
            << "setq 0 -45 0 -135 0 90 45\nnull " << policy << "\nhold\nstartgather " << policy
            << ".csv 10\nwait 3\nstopgather\n";
        const CommandResult r = runOsclab("run " + dir + "/" + policy + ".osc --model " +
                                          fr3ModelPath() + " --out " + dir);
        EXPECT_EQ(r.code, 0) << r.err;
        return GatherFile(dir + "/" + policy + ".csv");
    };
    const GatherFile none = hold("none"), posture = hold("dynamic");
    EXPECT_GT(none.rows().back().posture_err, 0.5) << "the elbow fell (rad)";
    EXPECT_LT((none.rows().back().p - none[0].p).norm(), 1e-3) << "while the tip held";
    EXPECT_LT(posture.rows().back().posture_err, 1e-6);
    EXPECT_LT(posture.rows().back().self_motion, 1e-6);
    EXPECT_LT((posture.rows().back().p - posture[0].p).norm(), 1e-6);
    // The settings are recorded with the run and shown by status.
    EXPECT_NE(readAll(dir + "/none.csv.json").find("\"null_space\": \"none\""), std::string::npos);
    EXPECT_NE(readAll(dir + "/dynamic.csv.json").find("\"posture\": \"task start\""),
              std::string::npos);
    std::ofstream(dir + "/status.osc") << "posture 10 -40 0 -120 0 90 40\nkp 36 posture\nstatus\n";
    const CommandResult st = runOsclab("run " + dir + "/status.osc --model " + fr3ModelPath());
    EXPECT_NE(st.out.find("null dynamic, posture 10 -40 0 -120 0 90 40 deg, kp 36 / kv 10"),
              std::string::npos)
        << st.out;
}

// The position task (3 rows) leaves the PUMA a 3-dimensional null space: J_p M⁻¹ N_pᵀ = 0 with
// J̄_p = M⁻¹J_pᵀΛ_p, and the posture torque in it leaves the tip's path of a track alone.
TEST(NullSpace, APositionTaskOnThePumaHasAConsistentNullSpace) {
    const Plant plant(loadModelFile(kitModelPath()));
    OpSpaceData d(plant);
    PositionTaskModel pt(6);
    std::mt19937 rng(4);
    double worst = 0;
    for (int k = 0; k < 16; ++k) {
        computeOperationalSpace(plant, randomRegularQ(rng), randomVector(rng, 6, -1, 1), d);
        computePositionTaskModel(d, pt);
        MatrixXd NT;
        nullSpaceProjectorTranspose(NullSpacePolicy::Dynamic, d.J.topRows<3>(), pt.Jbar, NT);
        const MatrixXd Minv = d.M.inverse();
        worst = std::max(worst, relMax(d.J.topRows<3>() * Minv * NT, Minv.cwiseAbs().maxCoeff()));
        EXPECT_NEAR(NT.trace(), 3.0, 1e-9);
    }
    EXPECT_LT(worst, 1e-10);

    const std::string dir = tempDir("nullspace_position");
    auto run = [&](const std::string& policy) {
        std::ofstream(dir + "/" + policy + ".osc")
            << "integrator rkm 1e-10\nservo continuous\ntorqlim off\nsetq 10 -30 150 0 60 0\n"
               "task position\nposture 0 -40 160 20 40 30\nkp 100 posture\nkv 20 posture\nnull "
            << policy << "\nhold\nstartgather " << policy
            << ".csv 200\ntrack 0.45 0.1 0.3 1 0 0 0\nwait 1.5\nstopgather\n";
        const CommandResult r = runOsclab("run " + dir + "/" + policy + ".osc --out " + dir);
        EXPECT_EQ(r.code, 0) << r.err;
        return GatherFile(dir + "/" + policy + ".csv");
    };
    const GatherFile none = run("none"), dynamic = run("dynamic"), kinematic = run("kinematic");
    double d_dyn = 0, d_kin = 0, joints = 0;
    for (std::size_t k = 0; k < none.size(); ++k) {
        d_dyn = std::max(d_dyn, (dynamic[k].p - none[k].p).cwiseAbs().maxCoeff());
        d_kin = std::max(d_kin, (kinematic[k].p - none[k].p).cwiseAbs().maxCoeff());
        joints = std::max(joints, (dynamic[k].q - none[k].q).cwiseAbs().maxCoeff());
    }
    ::testing::Test::RecordProperty("puma_position_dynamic_vs_none", sci(d_dyn));
    ::testing::Test::RecordProperty("puma_position_kinematic_vs_none", sci(d_kin));
    EXPECT_LT(d_dyn, 1e-8);
    EXPECT_GT(d_kin, 1e-4);
    EXPECT_GT(joints, 0.05) << "the posture moved the wrist in the null space (rad)";
}

}  // namespace
}  // namespace osclab::testing
