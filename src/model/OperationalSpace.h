#pragma once
// Kinematics, joint-space dynamics and Khatib's operational-space quantities of the plant's
// operational frame T, computed from a realized SimTK::State (a fast path over the realized body
// poses, and the same with Simbody's operators as the reference), or from (q, q̇) alone on the
// arm's ChainStructure, with no Simbody system built.
//
// Conventions (shared/reference/puma560.md):
//   M(q) q̈ + b(q, q̇) + G(q) + τ_f(q̇) = Γ,   M = M_rigid + M_add (Plant.h)
//   [v_WT; ω_WT] = J q̇          J is 6×n, linear rows first, base frame W
//   Λ = (J M⁻¹ Jᵀ)⁻¹,  J̄ = M⁻¹ Jᵀ Λ,  μ = J̄ᵀ b − Λ J̇q̇,  p = J̄ᵀ G
// Each compute* function fills its part of OpSpaceData and says which stage it needs.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "model/ChainStructure.h"
#include "model/Plant.h"
#include "model/SerialChainDynamics.h"

namespace osclab {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Results and scratch space for one plant, like Pinocchio's Data for its Model (sizes fixed at
/// construction; the compute functions do not allocate).
struct OpSpaceData {
    explicit OpSpaceData(const Plant& plant);
    /// Sized for `arm` alone: for the (q, q̇) path without a plant.
    explicit OpSpaceData(const ChainStructure& arm);

    // Kinematics (Stage::Position)
    Eigen::Vector3d p_WT;  ///< operational point in the base frame, m
    Eigen::Matrix3d R_WT;  ///< operational frame orientation in the base frame
    Matrix6Xd J;           ///< 6×n, [v; ω] = J q̇
    // Velocity kinematics (Stage::Velocity)
    Vector6d Jdot_qdot;  ///< J̇ q̇: [a; α] of T at q̈ = 0
    // Joint-space dynamics (Stage::Velocity)
    Eigen::VectorXd dq;  ///< q̇ the dynamics were computed at, n
    Eigen::MatrixXd M;   ///< n×n, including M_add
    Eigen::VectorXd b;   ///< Coriolis and centrifugal torques, n
    Eigen::VectorXd G;   ///< torques balancing gravity, n
    // Operational space (from the above)
    Matrix6d Lambda_inv;   ///< J M⁻¹ Jᵀ
    Matrix6d Lambda;       ///< Λ (pseudo-inverse of Λ⁻¹ when that is singular)
    Eigen::MatrixXd Jbar;  ///< n×6 dynamically consistent generalized inverse M⁻¹ Jᵀ Λ
    Vector6d mu;           ///< μ
    Vector6d p;            ///< p

    // Scratch
    SerialChainDynamics chain;
    /// The arm has the PUMA's named singularity measures (Singularity.h): constant, decided once
    /// here rather than at every servo tick.
    bool named_singularities = false;
    Eigen::LLT<Eigen::MatrixXd> M_llt;
    Eigen::MatrixXd nx6;  ///< n×6 work matrix (M⁻¹Jᵀ on the general-n path)
    SimTK::Matrix JF_sim;
    SimTK::Matrix M_sim;
    SimTK::Vector vec_sim;
    SimTK::Vector_<SimTK::SpatialVec> gravity_forces;
};

// ---- The fast path (used by controllers)
// --------------------------------------------------------- Reads the body poses Simbody has
// realized and does the rest with SerialChainDynamics and Eigen: J from the joint axes, M by
// composite rigid bodies, b by Newton–Euler, G from composite mass moments; J̇q̇ from the same
// Newton–Euler velocity pass.

/// p_WT, R_WT and J. Needs Stage::Position.
void computeKinematics(const Plant& plant, const SimTK::State& state, OpSpaceData& data);

/// J̇q̇. Needs Stage::Velocity.
void computeJdotQdot(const Plant& plant, const SimTK::State& state, OpSpaceData& data);

/// M = M_rigid + M_add. Needs Stage::Position.
void computeMassMatrix(const Plant& plant, const SimTK::State& state, OpSpaceData& data);

/// M (with M_add), b and G. Needs Stage::Velocity.
void computeJointSpaceDynamics(const Plant& plant, const SimTK::State& state, OpSpaceData& data);

/// Λ⁻¹, Λ, J̄, μ, p from J, J̇q̇, M, b, G already in data (no Simbody calls).
void computeOperationalSpaceTerms(OpSpaceData& data);

/// All of the above. Needs Stage::Velocity.
void computeOperationalSpace(const Plant& plant, const SimTK::State& state, OpSpaceData& data);
/// The same set from (q, q̇) alone, on the arm's structure (ChainStructure.h, made from its
/// model): no Simbody system built and no state realized. The link frames come from the DH table
/// or the joint frames (Kinematics.h), the rest as above. Pure Eigen, for callers that hold a
/// state outside Simbody (a sweep, another simulator's state, Python). Agrees with the realized
/// path to 1e-12 (tested). Throws std::invalid_argument on a size mismatch.
void computeOperationalSpace(const ChainStructure& arm, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& dq, OpSpaceData& data);
/// p_WT, R_WT and J from q alone (as above).
void computeKinematics(const ChainStructure& arm, const Eigen::VectorXd& q, OpSpaceData& data);
/// M from q alone (as above).
void computeMassMatrix(const ChainStructure& arm, const Eigen::VectorXd& q, OpSpaceData& data);
/// p_WT, R_WT, J, M, b and G from (q, q̇) alone (as above): what forward dynamics needs.
void computeJointSpaceDynamics(const ChainStructure& arm, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& dq, OpSpaceData& data);
/// The same four on a plant's structure (plant.structure()).
void computeOperationalSpace(const Plant& plant, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& dq, OpSpaceData& data);
/// The rest of the set after computeJointSpaceDynamics from (q, q̇) filled `data`: J̇q̇ (from its
/// velocity products), then Λ⁻¹, Λ, J̄, μ and p. computeOperationalSpace from (q, q̇) is the two
/// in a row; a simulator whose dynamics stage computed the first (dopri5) calls this alone.
void completeOperationalSpace(OpSpaceData& data);
void computeKinematics(const Plant& plant, const Eigen::VectorXd& q, OpSpaceData& data);
void computeMassMatrix(const Plant& plant, const Eigen::VectorXd& q, OpSpaceData& data);
void computeJointSpaceDynamics(const Plant& plant, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& dq, OpSpaceData& data);

// ---- The same quantities with Simbody's operators (reference; slower)
// ----------------------------- calcFrameJacobian, calcBiasForFrameJacobian, calcM,
// calcResidualForceIgnoringConstraints and multiplyBySystemJacobianTranspose. Fill the same fields.

void computeKinematicsWithOperators(const Plant& plant, const SimTK::State& state,
                                    OpSpaceData& data);
void computeJdotQdotWithOperators(const Plant& plant, const SimTK::State& state, OpSpaceData& data);
void computeJointSpaceDynamicsWithOperators(const Plant& plant, const SimTK::State& state,
                                            OpSpaceData& data);
void computeOperationalSpaceWithOperators(const Plant& plant, const SimTK::State& state,
                                          OpSpaceData& data);

/// The condition number of Λ (ratio of its extreme eigenvalues; ∞ when Λ is singular, as it is
/// at a singular J where Λ is the pseudo-inverse). From data.Lambda.
double lambdaCondition(const OpSpaceData& data);

/// Inverse dynamics without friction: τ = M q̈ + b + G. Needs Stage::Velocity.
Eigen::VectorXd computeInverseDynamics(const Plant& plant, const SimTK::State& state,
                                       const Eigen::VectorXd& ddq);

/// Throws std::logic_error naming `who` when the state is not realized to `stage`.
void requireStage(const SimTK::State& state, SimTK::Stage stage, const char* who);

}  // namespace osclab
