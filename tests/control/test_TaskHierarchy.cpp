// Task priorities (src/control/TaskHierarchy.cpp) on the 7-joint arms. Cross-checks: a
// two-level hierarchy {pose, posture} is the null-space law of NullSpace.cpp computed another
// way, and {position, orientation, posture} is the same law again; the torque of every level
// causes no acceleration of the levels above it under the dynamically consistent projectors and
// does under the kinematic ones. In simulation: a three-level hierarchy's upper levels move the
// same with the lowest level as without it.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "control/Controllers.h"
#include "control/TaskHierarchy.h"
#include "session/Gather.h"
#include "support/Fixtures.h"
#include "support/GatheredRuns.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The hierarchy `names` at state d with command F, posture q_p.
VectorXd hierarchyTorque(const std::vector<std::string>& names, NullSpacePolicy policy,
                         bool dynamic, const OpSpaceData& d, const VectorXd& q, const Vector6d& F,
                         const PostureTask& posture, HierarchyTerms* terms = nullptr) {
    const TaskHierarchy h(names, posture);
    HierarchyScratch s;
    VectorXd tau;
    const HierarchyTerms t = h.torque(
        policy, dynamic, HierarchyInput{d.M, d.b, d.G, q, d.dq, d.J, d.Jdot_qdot, F}, s, tau);
    if (terms) *terms = t;
    return tau;
}

struct Case {
    Vector6d F;
    PostureTask posture;
};

Case randomCase(std::mt19937& rng, const VectorXd& q) {
    Case c;
    c.F = randomVector(rng, 6, -3, 3);
    c.posture.q_posture = q + randomVector(rng, static_cast<int>(q.size()), -0.5, 0.5);
    return c;
}

class Hierarchy : public ::testing::TestWithParam<std::string> {};

// {pose, posture}, cross-checked with the single null-space law (NullSpace.cpp) and with an SVD:
// - non-dynamic, under either projector: JᵀF + G + NᵀΓ₀′, the same law;
// - `none`: the pose law Jᵀ(ΛF + μ + p) alone;
// - dynamic: the tip gets its acceleration F exactly, and the posture the joint acceleration
//   nearest to Γ₀′ − q̈₁ among those the pose leaves (q̈₁ the pose level's): the orthogonal
//   projection onto the range of N, from the SVD of N. (The single null-space law NᵀMΓ₀′ takes
//   the nearest in the metric of M instead, so these two differ; both leave the task alone.)
TEST_P(Hierarchy, PoseThenPostureCrossChecked) {
    std::mt19937 rng(5);
    double worst = 0, worst_acc = 0, worst_cond = 0;
    onSeededStates(GetParam(), 32, [&](const OpSpaceData& d, const VectorXd& q) {
        const Case c = randomCase(rng, q);
        const int n = static_cast<int>(q.size());
        NullSpaceScratch ns(n);
        const VectorXd alone = d.J.transpose() * (d.Lambda * c.F + d.mu + d.p);
        worst = std::max(worst, relErr(hierarchyTorque({"pose", "posture"}, NullSpacePolicy::None,
                                                       true, d, q, c.F, c.posture),
                                       alone));
        for (NullSpacePolicy p : {NullSpacePolicy::Dynamic, NullSpacePolicy::Kinematic}) {
            VectorXd nd = d.J.transpose() * c.F + d.G;
            addNullSpaceTorque(p, c.posture, NullSpaceForm::Plain, d.J, d.Jbar, d, q, ns, nd);
            worst = std::max(
                worst,
                relErr(hierarchyTorque({"pose", "posture"}, p, false, d, q, c.F, c.posture), nd));
        }
        const VectorXd tau = hierarchyTorque({"pose", "posture"}, NullSpacePolicy::Dynamic, true, d,
                                             q, c.F, c.posture);
        const VectorXd ddq = d.M.ldlt().solve(VectorXd(tau - d.b - d.G));
        // Accelerations relative to the largest (a stiff wrist makes M⁻¹ amplify rounding).
        const double scale = std::max(ddq.norm(), 1.0);
        worst_acc =
            std::max(worst_acc, relErr(VectorXd(d.J * ddq + d.Jdot_qdot), VectorXd(c.F), scale));
        MatrixXd NT;
        nullSpaceProjectorTranspose(NullSpacePolicy::Dynamic, d, NT);
        const Eigen::JacobiSVD<MatrixXd> svd(NT.transpose(), Eigen::ComputeFullU);
        const MatrixXd U = svd.matrixU().leftCols(n - 6);  // range(N): n − 6 singular values > 0
        const VectorXd ddq1 = d.Jbar * (c.F - d.Jdot_qdot);
        VectorXd gamma0(n);
        postureAcceleration(c.posture, q, d.dq, gamma0);
        const VectorXd nearest = U * (U.transpose() * (gamma0 - ddq1));
        worst_acc = std::max(worst_acc, relErr(VectorXd(ddq - ddq1), nearest, scale));
        worst_cond = std::max(worst_cond, 1.0 / Eigen::LDLT<Matrix6d>(d.Lambda_inv).rcond());
        EXPECT_GT(svd.singularValues()[n - 7], 0.1) << "N has rank n - 6";
        EXPECT_LT(svd.singularValues()[n - 6], 1e-9);
    });
    ::testing::Test::RecordProperty("worst", sci(worst));
    ::testing::Test::RecordProperty("worst_acceleration", sci(worst_acc));
    ::testing::Test::RecordProperty("largest_cond_Lambda", sci(worst_cond));
    // Two computations of Λ (Cholesky, eigenvalues) agree to about ε·cond(Λ⁻¹), which reaches
    // 1e5 and more on these states.
    EXPECT_LT(worst, 1e-8);
    EXPECT_LT(worst_acc, 1e-8);
}

// Position first, orientation second, then posture: where J has full rank both tip levels are
// fully achievable, and the sum of the two prioritized levels is the pose task's minimum
// M-norm acceleration, so the law is that of {pose, posture}.
TEST_P(Hierarchy, PositionThenOrientationIsThePoseTask) {
    std::mt19937 rng(6);
    double worst = 0;
    onSeededStates(GetParam(), 32, [&](const OpSpaceData& d, const VectorXd& q) {
        const Case c = randomCase(rng, q);
        HierarchyTerms t;
        const VectorXd split = hierarchyTorque(defaultHierarchy(), NullSpacePolicy::Dynamic, true,
                                               d, q, c.F, c.posture, &t);
        const VectorXd pose = hierarchyTorque({"pose", "posture"}, NullSpacePolicy::Dynamic, true,
                                              d, q, c.F, c.posture);
        worst = std::max(worst, relErr(split, pose));
        // Every level's dimensions: 3, 3 and the one left to the posture (n − 6).
        ASSERT_EQ(t.levels, 3);
        EXPECT_EQ(t.level_rank[0], 3);
        EXPECT_EQ(t.level_rank[1], 3);
        EXPECT_EQ(t.level_rank[2], static_cast<int>(q.size()) - 6);
        EXPECT_EQ(t.level_rank[3], -1);  // no fourth level
        // The tip levels get their accelerations; the posture only its share of it.
        EXPECT_LT(t.level_error[0], 1e-8 * std::max(1.0, c.F.norm()));
        EXPECT_LT(t.level_error[1], 1e-8 * std::max(1.0, c.F.norm()));
        EXPECT_GT(t.level_error[2], 1e-3);
    });
    ::testing::Test::RecordProperty("worst", sci(worst));
    EXPECT_LT(worst, 1e-9);
}

// The torque a lower level adds causes no acceleration of any level above it (J_i M⁻¹ ΔΓ = 0)
// under the dynamically consistent projectors, and does under the kinematic ones.
TEST_P(Hierarchy, LowerLevelsReachHigherOnesOnlyUnderTheKinematicProjector) {
    std::mt19937 rng(7);
    double worst_dynamic = 0, least_kinematic = 1e300;
    onSeededStates(GetParam(), 32, [&](const OpSpaceData& d, const VectorXd& q) {
        const Case c = randomCase(rng, q);
        const MatrixXd Minv = d.M.inverse();
        for (NullSpacePolicy p : {NullSpacePolicy::Dynamic, NullSpacePolicy::Kinematic}) {
            const VectorXd one = hierarchyTorque({"position"}, p, true, d, q, c.F, c.posture);
            const VectorXd two =
                hierarchyTorque({"position", "orientation"}, p, true, d, q, c.F, c.posture);
            const VectorXd three =
                hierarchyTorque(defaultHierarchy(), p, true, d, q, c.F, c.posture);
            // Level 2 seen by level 1, level 3 seen by levels 1 and 2, relative to the torque.
            const VectorXd a2 = d.J.topRows<3>() * Minv * (two - one);
            const VectorXd a3 = d.J * Minv * (three - two);
            const double scale = Minv.norm() * d.J.norm();
            const double coupling = std::max(a2.norm() / (scale * (two - one).norm()),
                                             a3.norm() / (scale * (three - two).norm()));
            if (p == NullSpacePolicy::Dynamic) {
                worst_dynamic = std::max(worst_dynamic, coupling);
            } else {
                least_kinematic = std::min(least_kinematic, coupling);
            }
        }
    });
    ::testing::Test::RecordProperty("dynamic_coupling", sci(worst_dynamic));
    ::testing::Test::RecordProperty("kinematic_coupling", sci(least_kinematic));
    EXPECT_LT(worst_dynamic, 1e-10);
    EXPECT_GT(least_kinematic, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(SevenJointArms, Hierarchy,
                         ::testing::Values(fr3ModelPath(), iiwaModelPath()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                             return std::string(p.param == fr3ModelPath() ? "FR3" : "iiwa");
                         });

TEST(Hierarchy, OneLineForABadList) {
    EXPECT_NO_THROW(checkHierarchy(defaultHierarchy()));
    EXPECT_THROW(checkHierarchy({}), std::invalid_argument);
    EXPECT_THROW(checkHierarchy({"position", "elbow"}), std::invalid_argument);
    EXPECT_THROW(checkHierarchy({"posture", "posture"}), std::invalid_argument);
    EXPECT_THROW(TaskHierarchy(std::vector<std::shared_ptr<const TaskLevel>>{nullptr}),
                 std::invalid_argument);
}

// A track on the FR3 (servo continuous, rkm 1e-10, torque limits and fallback off) under the
// hierarchy `levels`, the posture task pulling toward another posture.
GatherFile hierarchyRun(const std::string& dir, const std::string& name, const std::string& levels,
                        const std::string& policy) {
    return runGathered(
        fr3ModelPath(), dir, name,
        "integrator rkm 1e-10\nservo continuous\ntorqlim off\npolicy none\nsetq 0 -45 "
        "0 -135 0 90 45\nposture 20 -30 25 -110 -20 100 60\nkp 100 posture\nkv 20 "
        "posture\nnull " +
            policy + "\ntask hierarchy " + levels + "\nhold\nstartgather " + name +
            ".csv 200\ntrack 0.35 0.1 0.45 0 1 0 0\nwait 1.5\nstopgather\n");
}

// The hierarchy position > orientation > posture in simulation: the posture level (only partly
// achievable, one dimension of seven) leaves the tip's path as it is without it under the
// dynamically consistent projectors, to the gather file's 9 digits; the orientation level leaves
// the position level's path alone too; under the kinematic projectors they disturb it.
TEST(Hierarchy, AThreeLevelHierarchyLeavesItsUpperLevelsAloneInSimulation) {
    const std::string dir = tempDir("hierarchy_sim");
    const GatherFile three = hierarchyRun(dir, "three", "position orientation posture", "dynamic");
    const GatherFile two = hierarchyRun(dir, "two", "position orientation", "dynamic");
    const GatherFile one = hierarchyRun(dir, "one", "position", "dynamic");
    const GatherFile three_k =
        hierarchyRun(dir, "three_k", "position orientation posture", "kinematic");
    const GatherFile two_k = hierarchyRun(dir, "two_k", "position orientation", "kinematic");
    const double d32 =
        std::max(largestPositionDifference(three, two), largestOrientationDifference(three, two));
    const double d21 = largestPositionDifference(two, one);
    const double d32_k = std::max(largestPositionDifference(three_k, two_k),
                                  largestOrientationDifference(three_k, two_k));
    ::testing::Test::RecordProperty("posture_level_vs_without", sci(d32));
    ::testing::Test::RecordProperty("orientation_level_vs_position_alone", sci(d21));
    ::testing::Test::RecordProperty("kinematic_posture_level_vs_without", sci(d32_k));
    EXPECT_LT(d32, 1e-8);
    EXPECT_LT(d21, 1e-8);
    EXPECT_GT(d32_k, 1e-4);
    // The lowest level did act, and is only partly achieved: the posture error stays far from 0.
    double joints = 0, peak_null = 0;
    for (std::size_t k = 0; k < three.size(); ++k) {
        joints = std::max(joints, (three[k].q - two[k].q).cwiseAbs().maxCoeff());
        peak_null = std::max(peak_null, three[k].null_tau);
    }
    EXPECT_GT(joints, 0.05) << "the posture level moved the arm (rad)";
    EXPECT_GT(peak_null, 1.0);
    EXPECT_GT(three.rows().back().posture_err, 0.2) << "partly achievable: one dimension of seven";
    EXPECT_NE(readAll(dir + "/three.csv.json").find("\"hierarchy\""), std::string::npos);
}

}  // namespace
}  // namespace osclab::testing
