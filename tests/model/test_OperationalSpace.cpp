// The operational-space model against independent computations: finite differences of the tip
// pose and of J q̇, an independent Newton–Euler from the raw table, Simbody's potential energy,
// explicit matrix inverses, and Simbody's forward dynamics of the plant.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "model/ChainStructure.h"
#include "model/Kinematics.h"
#include "support/Fixtures.h"
#include "support/ReferenceDynamics.h"

namespace osclab::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

class OpSpaceTest : public ::testing::TestWithParam<std::string> {
  protected:
    OpSpaceTest() : plant_(loadModelFile(GetParam())), d_(plant_) {}
    void compute(const VectorXd& q, const VectorXd& dq) {
        state_ = realizedState(plant_, q, dq);
        computeOperationalSpace(plant_, state_, d_);
    }
    int n() const { return plant_.dof(); }
    // A configuration away from singularities: the PUMA's named ones avoided, another arm's
    // drawn within 90 % of its joint ranges (its singular set has measure zero).
    VectorXd regularQ(std::mt19937& rng) const {
        if (n() == 6) return randomRegularQ(rng);
        VectorXd q(n());
        for (int i = 0; i < n(); ++i) {
            const Joint& j = plant_.model().joints[i];
            const double mid = 0.5 * (j.q_min + j.q_max), half = 0.45 * (j.q_max - j.q_min);
            q[i] = std::uniform_real_distribution<double>(mid - half, mid + half)(rng);
        }
        return q;
    }
    Plant plant_;
    SimTK::State state_;
    OpSpaceData d_;
};

// Rotation vector of R (log map), for orientation differences.
Vector3d rotationVector(const Eigen::Matrix3d& R) {
    const Eigen::AngleAxisd aa(R);
    return aa.angle() * aa.axis();
}

TEST_P(OpSpaceTest, JacobianMatchesFiniteDifferencesOfTipPose) {
    std::mt19937 rng(1);
    const double h = 1e-6;
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = randomVector(rng, n(), -M_PI, M_PI);
        compute(q, VectorXd::Zero(n()));
        const Matrix6Xd J = d_.J;
        const Vector3d p0 = d_.p_WT;
        const Eigen::Matrix3d R0 = d_.R_WT;
        for (int j = 0; j < n(); ++j) {
            VectorXd qp = q, qm = q;
            qp[j] += h;
            qm[j] -= h;
            const ChainPoses pp = computeChainPoses(plant_.model(), qp);
            const ChainPoses pm = computeChainPoses(plant_.model(), qm);
            const Vector3d v = (pp.p_op - pm.p_op) / (2 * h);
            // ω from R(q ± h) = exp([ω ± h]) R0.
            const Vector3d w = (rotationVector(pp.tool.linear() * R0.transpose()) -
                                rotationVector(pm.tool.linear() * R0.transpose())) /
                               (2 * h);
            EXPECT_LT((J.col(j).head<3>() - v).norm(), 1e-8) << "joint " << j;
            EXPECT_LT((J.col(j).tail<3>() - w).norm(), 1e-8) << "joint " << j;
        }
        (void)p0;
    }
}

TEST_P(OpSpaceTest, JdotQdotMatchesFiniteDifferenceOfJqdot) {
    std::mt19937 rng(2);
    const double h = 1e-6;
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = randomVector(rng, n(), -M_PI, M_PI);
        const VectorXd dq = randomVector(rng, n(), -2, 2);
        compute(q, dq);
        const Vector6d Jdot_qdot = d_.Jdot_qdot;
        // d/dt (J(q) q̇) at fixed q̇ along q(t) = q + t q̇.
        compute(q + h * dq, dq);
        const Vector6d plus = d_.J * dq;
        compute(q - h * dq, dq);
        const Vector6d minus = d_.J * dq;
        EXPECT_LT(relErr(Jdot_qdot, Vector6d((plus - minus) / (2 * h))), 1e-7);
    }
}

TEST_P(OpSpaceTest, MassMatrixMatchesIndependentNewtonEulerAndIsSpd) {
    std::mt19937 rng(3);
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = randomVector(rng, n(), -M_PI, M_PI);
        compute(q, VectorXd::Zero(n()));
        // Columns of the reference inverse dynamics in q̈ (linear, so exact differences).
        const MatrixXd M_ref = referenceMassMatrix(plant_.model(), q);
        EXPECT_LT((d_.M - M_ref).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LT((d_.M - d_.M.transpose()).cwiseAbs().maxCoeff(), 1e-14);
        EXPECT_EQ(Eigen::LLT<MatrixXd>(d_.M).info(), Eigen::Success);
        // M − M_rigid(table) is exactly diag(motor inertias): the table's links, printed values.
        const MatrixXd M_rigid = referenceMassMatrix(plant_.model(), q, false);
        const MatrixXd diff = d_.M - M_rigid;
        for (int i = 0; i < n(); ++i) {
            for (int j = 0; j < n(); ++j) {
                const double expect = i == j ? plant_.model().joints[i].motor_inertia : 0.0;
                EXPECT_NEAR(diff(i, j), expect, 1e-12) << i << "," << j;
            }
        }
    }
}

TEST_P(OpSpaceTest, InverseDynamicsMatchesIndependentNewtonEuler) {
    std::mt19937 rng(4);
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = randomVector(rng, n(), -M_PI, M_PI);
        const VectorXd dq = randomVector(rng, n(), -2, 2);
        const VectorXd ddq = randomVector(rng, n(), -5, 5);
        compute(q, dq);
        const VectorXd tau_ref = referenceInverseDynamics(plant_.model(), q, dq, ddq);
        EXPECT_LT(relErr(computeInverseDynamics(plant_, state_, ddq), tau_ref), 1e-12);
        // b and G separately.
        const VectorXd b_ref = referenceBias(plant_.model(), q, dq);
        const VectorXd G_ref = referenceGravity(plant_.model(), q);
        EXPECT_LT(relErr(d_.b, b_ref), 1e-12);
        EXPECT_LT(relErr(d_.G, G_ref), 1e-12);
    }
}

TEST_P(OpSpaceTest, GravityIsGradientOfPotentialEnergy) {
    std::mt19937 rng(5);
    const double h = 1e-6;
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = randomVector(rng, n(), -M_PI, M_PI);
        compute(q, VectorXd::Zero(n()));
        VectorXd grad(n());
        for (int j = 0; j < n(); ++j) {
            VectorXd qp = q, qm = q;
            qp[j] += h;
            qm[j] -= h;
            SimTK::State sp =
                realizedState(plant_, qp, VectorXd::Zero(n()), SimTK::Stage::Dynamics);
            SimTK::State sm =
                realizedState(plant_, qm, VectorXd::Zero(n()), SimTK::Stage::Dynamics);
            grad[j] = (plant_.system().calcPotentialEnergy(sp) -
                       plant_.system().calcPotentialEnergy(sm)) /
                      (2 * h);
        }
        EXPECT_LT((d_.G - grad).cwiseAbs().maxCoeff(), 1e-7);
    }
}

TEST_P(OpSpaceTest, CoriolisSatisfiesPowerIdentity) {
    // q̇ᵀ b = ½ q̇ᵀ Ṁ q̇, with Ṁ from a central difference of M along q̇.
    std::mt19937 rng(6);
    const double h = 1e-6;
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = randomVector(rng, n(), -M_PI, M_PI);
        const VectorXd dq = randomVector(rng, n(), -2, 2);
        compute(q + h * dq, dq);
        const MatrixXd M_plus = d_.M;
        compute(q - h * dq, dq);
        const MatrixXd M_minus = d_.M;
        compute(q, dq);
        const MatrixXd Mdot = (M_plus - M_minus) / (2 * h);
        const double lhs = dq.dot(d_.b);
        const VectorXd Mdot_dq = Mdot * dq;
        const double rhs = 0.5 * dq.dot(Mdot_dq);
        EXPECT_NEAR(lhs, rhs, 1e-6 * std::max(1.0, std::abs(rhs)));
    }
}

TEST_P(OpSpaceTest, LambdaMuPMatchExplicitFormulas) {
    std::mt19937 rng(7);
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = regularQ(rng);
        const VectorXd dq = randomVector(rng, n(), -2, 2);
        compute(q, dq);
        // Explicit: from the independent M, b, G and explicit inverses.
        const MatrixXd M = referenceMassMatrix(plant_.model(), q);
        const VectorXd b = referenceBias(plant_.model(), q, dq);
        const VectorXd G = referenceGravity(plant_.model(), q);
        const MatrixXd Minv = M.inverse();
        const MatrixXd Lambda = (d_.J * Minv * d_.J.transpose()).inverse();
        const MatrixXd Jbar = Minv * d_.J.transpose() * Lambda;
        const VectorXd mu = Jbar.transpose() * b - Lambda * d_.Jdot_qdot;
        const VectorXd p = Jbar.transpose() * G;
        EXPECT_LT(relErr(d_.Lambda, Lambda), 1e-9);
        EXPECT_LT(relErr(d_.mu, mu), 1e-9);
        EXPECT_LT(relErr(d_.p, p), 1e-9);
    }
}

TEST_P(OpSpaceTest, PlantForwardDynamicsHasTheModelsMassMatrix) {
    // q̈ from Simbody (with the joint-space-inertia subsystem) equals M⁻¹(Γ − b − G).
    std::mt19937 rng(8);
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = randomVector(rng, n(), -M_PI, M_PI);
        const VectorXd dq = randomVector(rng, n(), -2, 2);
        const VectorXd tau = randomVector(rng, n(), -20, 20);
        compute(q, dq);
        const VectorXd ddq = forwardDynamics(plant_, state_, tau);
        const MatrixXd M = referenceMassMatrix(plant_.model(), q);
        const VectorXd rhs =
            tau - referenceInverseDynamics(plant_.model(), q, dq, VectorXd::Zero(n()));
        EXPECT_LT(relErr(ddq, VectorXd(M.ldlt().solve(rhs))), 1e-11);
    }
}

TEST_P(OpSpaceTest, DynamicDecouplingGivesCommandedTipAcceleration) {
    std::mt19937 rng(9);
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = regularQ(rng);
        const VectorXd dq = randomVector(rng, n(), -1.5, 1.5);
        const Vector6d a_star = randomVector(rng, 6, -3, 3);
        compute(q, dq);
        const VectorXd tau = d_.J.transpose() * (d_.Lambda * a_star + d_.mu + d_.p);
        const VectorXd ddq = forwardDynamics(plant_, state_, tau);
        // Tip acceleration from Simbody's own kinematics of the accelerated state.
        SimTK::State s = state_;
        plant_.setCommandedTorque(s, tau);
        plant_.system().realize(s, SimTK::Stage::Acceleration);
        const SimTK::MobilizedBody& body = plant_.operationalBody();
        const SimTK::Vec3 a =
            body.findStationAccelerationInGround(s, plant_.operationalFrame().p());
        const SimTK::Vec3 alpha = body.getBodyAngularAcceleration(s);
        Vector6d a_tip;
        a_tip << a[0], a[1], a[2], alpha[0], alpha[1], alpha[2];
        EXPECT_LT((a_tip - a_star).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_LT((d_.J * ddq + d_.Jdot_qdot - a_star).cwiseAbs().maxCoeff(), 1e-9);
    }
}

TEST_P(OpSpaceTest, FastPathEqualsSimbodyOperators) {
    // The fast path (realized body poses + SerialChainDynamics) against Simbody's operators
    // (calcFrameJacobian, calcBiasForFrameJacobian, calcM, calcResidualForceIgnoringConstraints,
    // Jᵀ F for gravity).
    std::mt19937 rng(10);
    OpSpaceData ops(plant_);
    for (int k = 0; k < 50; ++k) {
        const VectorXd q = regularQ(rng);
        const VectorXd dq = randomVector(rng, n(), -2, 2);
        compute(q, dq);
        computeOperationalSpaceWithOperators(plant_, state_, ops);
        EXPECT_LT((d_.J - ops.J).cwiseAbs().maxCoeff(), 1e-13);
        EXPECT_LT((d_.Jdot_qdot - ops.Jdot_qdot).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LT((d_.M - ops.M).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LT((d_.b - ops.b).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LT((d_.G - ops.G).cwiseAbs().maxCoeff(), 1e-11);
        EXPECT_LT(relErr(d_.Lambda, ops.Lambda), 1e-10);
        EXPECT_LT(relErr(d_.mu, ops.mu), 1e-10);
        EXPECT_LT(relErr(d_.p, ops.p), 1e-10);
    }
}

TEST_P(OpSpaceTest, FromJointStateEqualsTheRealizedPath) {
    // Link frames from the DH table or the joint frames instead of Simbody's realized body
    // poses, on the arm's structure made from the model file alone: no Simbody system built.
    const ChainStructure arm(loadModelFile(GetParam()));
    std::mt19937 rng(11);
    OpSpaceData pure(arm), through_plant(plant_);
    for (int k = 0; k < 50; ++k) {
        const VectorXd q = regularQ(rng);
        const VectorXd dq = randomVector(rng, n(), -2, 2);
        compute(q, dq);
        computeOperationalSpace(arm, q, dq, pure);
        // The plant's overload is the same computation on its own structure, bit for bit.
        computeOperationalSpace(plant_, q, dq, through_plant);
        EXPECT_EQ(pure.M, through_plant.M);
        EXPECT_EQ(pure.Lambda, through_plant.Lambda);
        EXPECT_EQ(pure.mu, through_plant.mu);
        EXPECT_EQ(pure.J, through_plant.J);
        EXPECT_LT((d_.p_WT - pure.p_WT).cwiseAbs().maxCoeff(), 1e-13);
        EXPECT_LT((d_.R_WT - pure.R_WT).cwiseAbs().maxCoeff(), 1e-13);
        EXPECT_LT((d_.J - pure.J).cwiseAbs().maxCoeff(), 1e-13);
        EXPECT_LT((d_.Jdot_qdot - pure.Jdot_qdot).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LT((d_.M - pure.M).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LT((d_.b - pure.b).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LT((d_.G - pure.G).cwiseAbs().maxCoeff(), 1e-11);
        // Λ = (J M⁻¹ Jᵀ)⁻¹ amplifies the paths' 1e-16 differences by its condition number (up
        // to 1e4 on the 7-joint arms at random poses).
        const Eigen::JacobiSVD<MatrixXd> svd(pure.Lambda);
        const double cond = svd.singularValues()(0) / svd.singularValues()(5);
        const double tol = std::max(1e-12, 1e-15 * cond);
        EXPECT_LT(relErr(d_.Lambda, pure.Lambda), tol) << "cond(Lambda) " << cond;
        EXPECT_LT(relErr(d_.mu, pure.mu), tol);
        EXPECT_LT(relErr(d_.p, pure.p), tol);
    }
    EXPECT_THROW(computeOperationalSpace(arm, VectorXd::Zero(n() - 1), VectorXd::Zero(n()), pure),
                 std::invalid_argument);
    // The partial calls agree too.
    OpSpaceData part(arm);
    const VectorXd q = regularQ(rng);
    compute(q, VectorXd::Zero(n()));
    computeKinematics(arm, q, part);
    EXPECT_LT((d_.J - part.J).cwiseAbs().maxCoeff(), 1e-13);
    computeMassMatrix(arm, q, part);
    EXPECT_LT((d_.M - part.M).cwiseAbs().maxCoeff(), 1e-12);
    const VectorXd dq = randomVector(rng, n(), -2, 2);
    compute(q, dq);
    computeJointSpaceDynamics(arm, q, dq, part);
    EXPECT_LT((d_.b - part.b).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((d_.G - part.G).cwiseAbs().maxCoeff(), 1e-11);
}

// What a dopri5 tick does: the stepper's stage computes the joint-space dynamics at (q, q̇), the
// servo completes it. The same doubles as the whole set computed at once.
TEST_P(OpSpaceTest, CompletingTheJointSpaceDynamicsIsTheWholeSet) {
    std::mt19937 rng(13);
    OpSpaceData whole(plant_), staged(plant_);
    for (int k = 0; k < 20; ++k) {
        const VectorXd q = regularQ(rng);
        const VectorXd dq = randomVector(rng, n(), -2, 2);
        computeOperationalSpace(plant_, q, dq, whole);
        computeJointSpaceDynamics(plant_, q, dq, staged);
        completeOperationalSpace(staged);
        EXPECT_EQ(staged.J, whole.J);
        EXPECT_EQ(staged.Jdot_qdot, whole.Jdot_qdot);
        EXPECT_EQ(staged.M, whole.M);
        EXPECT_EQ(staged.b, whole.b);
        EXPECT_EQ(staged.G, whole.G);
        EXPECT_EQ(staged.Lambda, whole.Lambda);
        EXPECT_EQ(staged.mu, whole.mu);
        EXPECT_EQ(staged.p, whole.p);
        EXPECT_EQ(staged.Jbar, whole.Jbar);
    }
}

TEST_P(OpSpaceTest, RequiresRealizedState) {
    SimTK::State s = plant_.makeState();
    EXPECT_THROW(computeOperationalSpace(plant_, s, d_), std::logic_error);
}

INSTANTIATE_TEST_SUITE_P(Models, OpSpaceTest,
                         ::testing::Values(kitModelPath(), corkeModelPath(), fr3ModelPath(),
                                           iiwaModelPath(), kitUrdfModelPath()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                             const std::string& p = param_info.param;
                             if (p.find("corke") != std::string::npos) return "Corke";
                             if (p.find("fr3") != std::string::npos) return "Fr3";
                             if (p.find("iiwa") != std::string::npos) return "Iiwa";
                             if (p.find("_urdf") != std::string::npos) return "KitUrdf";
                             return "Kit";
                         });

TEST(OpSpaceKit, PublishedPoseQuantities) {
    const Plant plant(loadModelFile(kitModelPath()));
    OpSpaceData d(plant);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
    q[4] = deg(90);
    computeOperationalSpace(plant, realizedState(plant, q, VectorXd::Zero(6)), d);
    EXPECT_LT((d.p_WT - Vector3d(0.5715, 0.1501, 0.4331)).norm(), 1e-12);
    EXPECT_NEAR(Eigen::Quaterniond(d.R_WT).angularDistance(
                    Eigen::Quaterniond(std::sqrt(0.5), 0, std::sqrt(0.5), 0)),
                0.0, 1e-12);
}

}  // namespace
}  // namespace osclab::testing
