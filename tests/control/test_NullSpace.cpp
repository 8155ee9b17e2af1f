// The null space of the operational task on the 7-joint arms (src/control/NullSpace.cpp): the
// projector's identities on seeded states, and in simulation the dynamic consistency Khatib's
// J̄ gives (a posture torque leaves the task's motion as it was) and the kinematic projector
// does not.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <sstream>

#include "control/Controllers.h"
#include "control/NullSpace.h"
#include "session/Gather.h"
#include "support/Fixtures.h"
#include "support/GatheredRuns.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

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
    return runGathered(
        fr3ModelPath(), dir, policy,
        "integrator rkm 1e-10\nservo continuous\ntorqlim off\npolicy none\nsetq 0 -45 "
        "0 -135 0 90 45\nposture 20 -30 25 -110 -20 100 60\nkp 100 posture\nkv 20 "
        "posture\nnull " +
            policy + "\nhold\nstartgather " + policy +
            ".csv 200\ntrack 0.35 0.1 0.45 0 1 0 0\nwait 1.5\nstopgather\n");
}

// Largest difference between two runs' tip positions and orientations.
double largestTaskDifference(const GatherFile& a, const GatherFile& b) {
    return std::max(largestPositionDifference(a, b), largestOrientationDifference(a, b));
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

namespace osclab::testing {
namespace {

// The null-space joint-limit task: a position task on the FR3 leaves joint 7 (the flange's turn,
// on whose axis the tip lies) wholly to the null space, and the posture asks for 170 deg, 2.8 deg
// short of the limit 172.8. With `limitavoid on` (margin 10 deg) the push stops the joint
// further from the limit; the tip holds its position either way (the push is in the null space).
TEST(NullSpace, TheJointLimitTaskKeepsAJointOffItsLimitWithoutMovingTheTip) {
    const std::string dir = tempDir("nullspace_limits");
    auto run = [&](const std::string& avoid) {
        return runGathered(
            fr3ModelPath(), dir, avoid,
            "setq 0 -45 0 -135 0 90 45\ntask position\nposture 0 -45 0 -135 0 90 170\n"
            "limitavoid " +
                avoid + "\nhold\nstartgather " + avoid + ".csv 50\nwait 4\nstopgather\n");
    };
    const GatherFile off = run("off"), on = run("on");
    const double q7_max = 3.0159;  // rad, fr3.urdf
    const double off_gap = q7_max - off.rows().back().q[6];
    const double on_gap = q7_max - on.rows().back().q[6];
    ::testing::Test::RecordProperty("gap_off_deg", sci(off_gap * 180 / M_PI));
    ::testing::Test::RecordProperty("gap_on_deg", sci(on_gap * 180 / M_PI));
    EXPECT_LT(off_gap, deg(3.0)) << "without it the posture takes the joint near its limit";
    EXPECT_GT(on_gap, deg(7.0)) << "with it the joint stays well inside the 10 deg margin";
    for (const GatherFile* g : {&off, &on})
        for (const GatherRow& r : g->rows()) EXPECT_LT((r.p - (*g)[0].p).norm(), 1e-5);
    std::ofstream(dir + "/st.osc") << "limitavoid on 15\nstatus\n";
    EXPECT_NE(runOsclab("run " + dir + "/st.osc --model " + fr3ModelPath())
                  .out.find("limitavoid on (15 deg)"),
              std::string::npos);
}

// The singularity policies on a 7-joint arm, from σ_min(J) (6×7): a track on the iiwa from
// q = (0 −10 0 90 0 −10 0) to (0 10 0 90 0 10 0) deg passes within σ_min 0.003 of the
// configuration where joints 1 and 3 and joints 5 and 7 line up. The lab's switch and the damping
// act exactly where their measures say (σ_min < 0.05 for the damping), the switch makes the
// torque jump and the damping does not, and every policy ends at the goal.
TEST(NullSpace, TheSingularityPoliciesActFromSigmaMinOnASevenJointArm) {
    const std::string dir = tempDir("redundant_singular");
    auto run = [&](const std::string& policy) {
        return runGathered(iiwaModelPath(), dir, policy,
                           "torqlim off\npolicy " + policy +
                               "\nsetq 0 -10 0 90 0 -10 0\nhold\nstartgather " + policy +
                               ".csv\ntrack -0.439392137 0 0.886173065 0.819152044 0 -0.573576436 "
                               "0\nwait 4\nstopgather\n");
    };
    auto peakJump = [](const GatherFile& g) {
        double j = 0;
        for (std::size_t k = 1; k < g.size(); ++k)
            j = std::max(j, (g[k].tau - g[k - 1].tau).norm());
        return j;
    };
    double lowest = 1e300;
    std::map<std::string, GatherFile> runs;
    for (const std::string p : {"none", "lab", "damped"}) runs.emplace(p, run(p));
    for (auto& [policy, g] : runs) {
        int active = 0, wrong = 0;
        for (const GatherRow& r : g.rows()) {
            lowest = std::min(lowest, r.sigma_min);
            active += r.fallback;
            const bool expected =
                policy == "lab" ? r.singular : policy == "damped" && r.sigma_min < 0.05;
            wrong += r.fallback != expected;
        }
        EXPECT_LE(wrong, 2) << policy << ": the policy acts where its measure says";
        if (policy != "none") {
            EXPECT_GT(active, 100) << policy;
        }
        EXPECT_LT((g.rows().back().p - g.rows().back().p_d).norm(), 1e-6) << policy;
    }
    EXPECT_LT(lowest, 0.01);
    ::testing::Test::RecordProperty("lowest_sigma_min", sci(lowest));
    ::testing::Test::RecordProperty("jump_lab", sci(peakJump(runs.at("lab"))));
    ::testing::Test::RecordProperty("jump_damped", sci(peakJump(runs.at("damped"))));
    EXPECT_GT(peakJump(runs.at("lab")), 5 * peakJump(runs.at("damped")));
}

}  // namespace
}  // namespace osclab::testing

namespace osclab::testing {
namespace {

// Every mode of the lab, and the position and hierarchy tasks, through the shell on both 7-joint
// arms: each runs (exit 0, its status line; xtrack and nxtrack are the IK and then jtrack and
// njtrack), and the operational goals are reached.
TEST(NullSpace, EveryModeRunsOnBothSevenJointArmsThroughTheShell) {
    struct Arm {
        std::string model, start, joint_goal, pose_goal;
    };
    const Arm arms[] = {
        {fr3ModelPath(),
         "3.30461952 -30.8550526 13.7787706 -115.608604 7.03791711 85.518874 60.7457163",
         "10 -25 10 -110 10 90 50", "0.5 0 0.4 0.054119610 -0.378837271 0.914594075 -0.130656297"},
        {iiwaModelPath(),
         "16.6632309 -2.63585515 6.22953399 -93.1296328 0.28593297 89.4906862 22.883684",
         "20 5 10 -85 5 80 30", "0.5 0 0.4 -0.1 0.7 0.7 -0.1"},
    };
    const std::string dir = tempDir("redundant_modes");
    for (const Arm& arm : arms) {
        std::string script = "setq " + arm.start + "\n";
        const std::vector<std::string> modes = {"float",
                                                "njhold",
                                                "jhold",
                                                "njgoto " + arm.joint_goal,
                                                "jgoto " + arm.start,
                                                "njtrack " + arm.joint_goal,
                                                "jtrack " + arm.start,
                                                "nhold",
                                                "hold",
                                                "ngoto " + arm.pose_goal,
                                                "goto " + arm.pose_goal,
                                                "ntrack " + arm.pose_goal,
                                                "track " + arm.pose_goal,
                                                "nxtrack " + arm.pose_goal,
                                                "xtrack " + arm.pose_goal};
        for (const std::string& m : modes) script += m + "\nwait 1.5\nstatus\n";
        // From rest at the start again (the FR3's wrist chatters under the non-dynamic modes'
        // kv, and the shell says so): the xtrack to its end.
        script += "setq " + arm.start + "\nxtrack " + arm.pose_goal + "\nwait 5\n";
        script +=
            "xpos\ntask position\ntrack 0.45 0.05 0.5 1 0 0 0\nwait 5\nxpos\n"
            "task hierarchy\nlimitavoid on\ngoto " +
            arm.pose_goal + "\nwait 3\nxpos\n";
        std::ofstream(dir + "/modes.osc") << script;
        const CommandResult r = runOsclab("run " + dir + "/modes.osc --model " + arm.model);
        ASSERT_EQ(r.code, 0) << arm.model << ": " << r.err;
        EXPECT_EQ(r.err.find("warning: njhold") != std::string::npos, arm.model == fr3ModelPath())
            << r.err;
        for (const std::string& m : modes) {
            std::string name = m.substr(0, m.find(' '));
            if (name == "nxtrack" || name == "xtrack")
                name = name == "xtrack" ? "jtrack" : "njtrack";
            EXPECT_NE(r.out.find("mode " + name + ","), std::string::npos)
                << arm.model << " " << name;
        }
        // The three xpos lines: after xtrack, the position task and the hierarchy's goto.
        std::istringstream out(r.out);
        std::vector<std::vector<double>> poses;
        for (std::string line; std::getline(out, line);) {
            std::istringstream l(line);
            std::vector<double> v;
            for (double x; l >> x;) v.push_back(x);
            if (v.size() == 7 && l.eof()) poses.push_back(v);
        }
        ASSERT_EQ(poses.size(), 3u) << r.out;
        const std::vector<double> goal = [&] {
            std::istringstream g(arm.pose_goal);
            std::vector<double> v;
            for (double x; g >> x;) v.push_back(x);
            return v;
        }();
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(poses[0][i], goal[i], 1e-4) << "xtrack";
            EXPECT_NEAR(poses[2][i], goal[i], 1e-3) << "the hierarchy's goto";
        }
        EXPECT_NEAR(poses[1][0], 0.45, 1e-3) << "the position task";
        EXPECT_NEAR(poses[1][2], 0.5, 1e-3);
    }
}

}  // namespace
}  // namespace osclab::testing
