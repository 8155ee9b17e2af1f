#pragma once
// An independent inverse dynamics for cross-checks: recursive Newton–Euler in the base frame,
// straight from the model's table (its inertias as printed, realizable or not, and its motor
// inertias), with no Simbody. Only computeChainPoses (checked separately against published poses)
// is shared with the product.

#include <Eigen/Geometry>

#include "model/Kinematics.h"
#include "model/RobotModel.h"

namespace osclab::testing {

struct ReferenceOptions {
    bool gravity = true;
    bool motor_inertia = true;
};

/// τ = M(q) q̈ + b(q, q̇) + G(q) (without friction) by Newton–Euler.
inline Eigen::VectorXd referenceInverseDynamics(const RobotModel& model, const Eigen::VectorXd& q,
                                                const Eigen::VectorXd& dq,
                                                const Eigen::VectorXd& ddq,
                                                ReferenceOptions opt = {}) {
    using Eigen::Matrix3d;
    using Eigen::Vector3d;
    const int n = model.dof();
    const ChainPoses poses = computeChainPoses(model, q);

    struct BodyTerms {
        Vector3d c, F, N;  // COM, net force, net moment about COM (base frame)
    };
    std::vector<std::vector<BodyTerms>> bodies(n);  // per joint: its link (+ the tool on the last)

    Vector3d w = Vector3d::Zero(), dw = Vector3d::Zero();
    Vector3d a_o = opt.gravity ? Vector3d(-model.gravity) : Vector3d::Zero();  // at previous origin
    Vector3d o_prev = Vector3d::Zero();
    auto terms = [](const MassProperties& mp, const Eigen::Isometry3d& X, const Vector3d& o,
                    const Vector3d& a_o_, const Vector3d& w_, const Vector3d& dw_) {
        BodyTerms t;
        t.c = X * mp.com;
        const Vector3d r = t.c - o;
        const Vector3d a_c = a_o_ + dw_.cross(r) + w_.cross(w_.cross(r));
        const Matrix3d I = X.linear() * mp.inertia_com * X.linear().transpose();
        t.F = mp.mass * a_c;
        t.N = I * dw_ + w_.cross(I * w_);
        return t;
    };
    std::vector<Vector3d> origins(n);
    for (int i = 0; i < n; ++i) {
        const Vector3d z = poses.axis[i];
        const Vector3d o = poses.axis_origin[i];
        // o is fixed in the parent: its acceleration from the parent's motion.
        const Vector3d r = o - o_prev;
        a_o = a_o + dw.cross(r) + w.cross(w.cross(r));
        dw = dw + z * ddq[i] + w.cross(z) * dq[i];
        w = w + z * dq[i];
        o_prev = o;
        origins[i] = o;
        bodies[i].push_back(terms(model.joints[i].link, poses.link[i], o, a_o, w, dw));
        if (i == n - 1 && model.tool.has_body) {
            bodies[i].push_back(terms(model.tool.body, poses.tool, o, a_o, w, dw));
        }
    }

    Eigen::VectorXd tau(n);
    Vector3d f = Vector3d::Zero(), m = Vector3d::Zero();  // from outboard, about next origin
    for (int i = n - 1; i >= 0; --i) {
        const Vector3d o = origins[i];
        // Shift the outboard wrench to this joint's origin.
        if (i < n - 1) m = m + (origins[i + 1] - o).cross(f);
        for (const BodyTerms& t : bodies[i]) {
            f += t.F;
            m += t.N + (t.c - o).cross(t.F);
        }
        tau[i] = poses.axis[i].dot(m);
        if (opt.motor_inertia) tau[i] += model.joints[i].motor_inertia * ddq[i];
    }
    return tau;
}

/// b(q, q̇): the reference at q̈ = 0 without gravity.
inline Eigen::VectorXd referenceBias(const RobotModel& model, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& dq) {
    return referenceInverseDynamics(model, q, dq, Eigen::VectorXd::Zero(model.dof()),
                                    {false, true});
}

/// G(q): the reference at rest.
inline Eigen::VectorXd referenceGravity(const RobotModel& model, const Eigen::VectorXd& q) {
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dof());
    return referenceInverseDynamics(model, q, zero, zero);
}

/// M by columns of the reference inverse dynamics at q̇ = 0, no gravity.
inline Eigen::MatrixXd referenceMassMatrix(const RobotModel& model, const Eigen::VectorXd& q,
                                           bool motor_inertia = true) {
    const int n = model.dof();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd M(n, n);
    for (int j = 0; j < n; ++j) {
        M.col(j) = referenceInverseDynamics(model, q, zero, Eigen::VectorXd::Unit(n, j),
                                            {false, motor_inertia});
    }
    return M;
}

}  // namespace osclab::testing
