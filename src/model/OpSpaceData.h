#pragma once
// Khatib's operational-space quantities of an arm's operational frame T from (q, q̇) alone, on
// the arm's ChainStructure (made from its model: ChainStructure(loadModelFile(path))), with no
// Simbody in the header or in the computation: a program of one's own gets J, J̇q̇, M, b, G, Λ,
// μ, p and J̄ from a model file (the installed <osclab/model/OpSpaceData.h>). The same numbers
// as the plant's realized path (OperationalSpace.h) to 1e-12, tested.
//
// Conventions (shared/reference/puma560.md):
//   M(q) q̈ + b(q, q̇) + G(q) + τ_f(q̇) = Γ,   M = M_rigid + M_add
//   [v_WT; ω_WT] = J q̇          J is 6×n, linear rows first, base frame W
//   Λ = (J M⁻¹ Jᵀ)⁻¹,  J̄ = M⁻¹ Jᵀ Λ,  μ = J̄ᵀ b − Λ J̇q̇,  p = J̄ᵀ G

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "model/ChainStructure.h"
#include "model/SerialChainDynamics.h"

namespace osclab {

class Plant;  // model/Plant.h (Simbody's system): OpSpaceData(const Plant&) is defined there

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Results and scratch space for one plant, like Pinocchio's Data for its Model (sizes fixed at
/// construction; the compute functions do not allocate).
struct OpSpaceData {
    explicit OpSpaceData(const Plant& plant);  ///< sized for the plant's arm (OperationalSpace.h)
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
};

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
/// The rest of the set after computeJointSpaceDynamics from (q, q̇) filled `data`: J̇q̇ (from its
/// velocity products), then Λ⁻¹, Λ, J̄, μ and p. computeOperationalSpace from (q, q̇) is the two
/// in a row; a simulator whose dynamics stage computed the first (dopri5) calls this alone.
void completeOperationalSpace(OpSpaceData& data);
}  // namespace osclab
