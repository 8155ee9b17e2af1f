#pragma once
// The operational-space set every library is asked for, in one layout: J (6×n, rows
// [v; ω] of the operational point in the base frame), J̇q̇ (classical acceleration at q̈ = 0),
// M (with reflected motor inertia), b (Coriolis and centrifugal), G, and from them
// Λ = (J M⁻¹ Jᵀ)⁻¹, μ = Λ J M⁻¹ b − Λ J̇q̇, p = Λ J M⁻¹ G.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <string>

#include "model/RobotModel.h"

namespace osclab::peers {

struct OpSpaceSet {
    Eigen::Vector3d p_WT;
    Eigen::Matrix3d R_WT;
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    Eigen::Matrix<double, 6, 1> Jdot_qdot;
    Eigen::MatrixXd M;
    Eigen::VectorXd b, G;
    Eigen::Matrix<double, 6, 6> Lambda;
    Eigen::Matrix<double, 6, 1> mu, p;

    explicit OpSpaceSet(int n = 6)
        : J(6, n), M(n, n), b(n), G(n), llt_(n), Minv_Jt_(n, 6), tmp_(n) {}

    /// Λ, μ, p from J, J̇q̇, M, b and G (one Cholesky of M; the same formulas for every peer).
    void completeOperationalSpace() {
        llt_.compute(M);
        Minv_Jt_ = llt_.solve(J.transpose());
        Lambda = (J * Minv_Jt_).inverse();
        tmp_ = b;
        mu = Lambda * (Minv_Jt_.transpose() * tmp_) - Lambda * Jdot_qdot;
        p = Lambda * (Minv_Jt_.transpose() * G);
    }

  private:
    Eigen::LLT<Eigen::MatrixXd> llt_;
    Eigen::MatrixXd Minv_Jt_;
    Eigen::VectorXd tmp_;
};

/// The largest relative difference between two sets over every quantity, each relative to its
/// own scale (max |entry| of a, at least `floor`); `which` names the worst quantity.
double relativeDifference(const OpSpaceSet& a, const OpSpaceSet& b, std::string* which = nullptr,
                          double floor = 1e-3);

/// DH row transform at joint angle q (the model's convention), independent of osclab's
/// Kinematics.h: the peers build their chains from the model file's numbers with this.
Eigen::Matrix4d dhTransform(DhConvention c, const DhRow& row, double q);

}  // namespace osclab::peers
