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

#include "model/OpSpaceData.h"
#include "model/Plant.h"

namespace osclab {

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
/// The same four on a plant's structure (plant.structure()).
void computeOperationalSpace(const Plant& plant, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& dq, OpSpaceData& data);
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
