#pragma once
// What `osclab inspect` reports for one joint state (q, q̇, q̈), computed once for the program and
// for the Python module (`osclab.quantities`): the tip's pose, the kinematics, the joint-space
// dynamics, the operational-space model and the singularity measures, SI units and rad.

#include <Eigen/Core>

#include "model/OperationalSpace.h"
#include "model/Plant.h"
#include "model/Singularity.h"

namespace osclab {

struct Inspection {
    Eigen::Vector3d position;    ///< p_WT, m (base frame)
    Eigen::Matrix3d rotation;    ///< R_WT
    Eigen::Vector4d quaternion;  ///< of R_WT, (w, x, y, z) with w ≥ 0
    Matrix6Xd J;                 ///< 6×n, [v; ω] = J q̇
    Vector6d Jdot_qdot;          ///< J̇ q̇
    Eigen::MatrixXd M;           ///< n×n, with the reflected motor inertia (kg m²)
    Eigen::VectorXd G, b;        ///< N m: balancing gravity; Coriolis and centrifugal
    Eigen::VectorXd tau;         ///< M q̈ + b + G (N m)
    Eigen::VectorXd friction;    ///< the friction torque at q̇ (N m, link side)
    Matrix6d Lambda;             ///< Λ
    Vector6d mu, p;              ///< μ, p (N, N m)
    SingularityReport singularity;
};

/// The quantities at (q, q̇, q̈) (n values each, rad), the singularity threshold `sbound`.
Inspection inspect(const Plant& plant, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                   const Eigen::VectorXd& ddq, double sbound);

}  // namespace osclab
