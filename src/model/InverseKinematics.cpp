#include "model/InverseKinematics.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <sstream>

#include "model/Kinematics.h"

namespace osclab {

namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// The pose error [p_d − p; ω], ω the rotation vector of R_d Rᵀ (base frame), at poses c.
struct PoseError {
    Vector6 e;
    double position = 0, rotation = 0;
    double size() const { return std::hypot(position, rotation); }
};
PoseError poseError(const ChainPoses& c, const Vector3d& p, const Matrix3d& R) {
    PoseError out;
    out.e.head<3>() = p - c.p_op;
    const Eigen::AngleAxisd aa(R * c.tool.linear().transpose());
    out.e.tail<3>() = aa.angle() * aa.axis();
    out.position = out.e.head<3>().norm();
    out.rotation = std::abs(aa.angle());
    return out;
}

// J at the operational point: [a × (p − o); a] turning, [a; 0] sliding.
MatrixXd jacobian(const ChainPoses& c) {
    const int n = static_cast<int>(c.axis.size());
    MatrixXd J(6, n);
    for (int i = 0; i < n; ++i) {
        if (c.prismatic[i]) {
            J.col(i) << c.axis[i], Vector3d::Zero();
        } else {
            J.col(i) << c.axis[i].cross(c.p_op - c.axis_origin[i]), c.axis[i];
        }
    }
    return J;
}

double lower(const Joint& j) { return std::isfinite(j.q_min) ? j.q_min : -M_PI; }
double upper(const Joint& j) { return std::isfinite(j.q_max) ? j.q_max : M_PI; }

VectorXd clamped(const RobotModel& m, VectorXd q) {
    for (int i = 0; i < m.dof(); ++i) {
        const Joint& j = m.joints[static_cast<std::size_t>(i)];
        q[i] = std::min(std::max(q[i], j.q_min), j.q_max);  // infinite limits leave q as it is
    }
    return q;
}

struct Attempt {
    VectorXd q;
    PoseError error;
    int iterations = 0;
};

// Levenberg–Marquardt from `seed`, each step projected into the limits; on a redundant arm a
// null-space step toward the posture while the task error is not yet small.
Attempt descend(const RobotModel& m, const Vector3d& p, const Matrix3d& R, const VectorXd& seed,
                const VectorXd& posture, const IkOptions& o) {
    Attempt a;
    a.q = clamped(m, seed);
    ChainPoses c = computeChainPoses(m, a.q);
    a.error = poseError(c, p, R);
    const int n = m.dof();
    double lambda = 1e-2;
    for (; a.iterations < o.max_iterations; ++a.iterations) {
        if (a.error.position < o.tolerance && a.error.rotation < o.tolerance) break;
        const MatrixXd J = jacobian(c);
        const Eigen::Matrix<double, 6, 6> A =
            J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
        const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(A);
        VectorXd step = J.transpose() * ldlt.solve(a.error.e);
        if (n > 6 && posture.size() == n && a.error.size() > 1e-6) {
            const VectorXd toward = o.posture_gain * (posture - a.q);
            step += toward - J.transpose() * ldlt.solve(J * toward);  // (1 − J⁺J) toward
        }
        const VectorXd q_new = clamped(m, a.q + step);
        const ChainPoses c_new = computeChainPoses(m, q_new);
        const PoseError e_new = poseError(c_new, p, R);
        if (e_new.size() < a.error.size()) {
            a.q = q_new;
            c = c_new;
            a.error = e_new;
            lambda = std::max(lambda / 3.0, 1e-9);
        } else {
            lambda *= 4.0;
            if (lambda > 1e4) break;  // stuck (at a limit, or the goal is out of reach)
        }
    }
    return a;
}

}  // namespace

IkResult solveInverseKinematics(const RobotModel& model, const Vector3d& p, const Matrix3d& R,
                                const VectorXd& q_current, const VectorXd& q_posture,
                                const IkOptions& options) {
    const int n = model.dof();
    std::vector<VectorXd> seeds{q_current};
    if (q_posture.size() == n) seeds.push_back(q_posture);
    std::mt19937 rng(20261215);
    for (int s = 0; s < options.random_seeds; ++s) {
        VectorXd q(n);
        for (int i = 0; i < n; ++i) {
            const Joint& j = model.joints[static_cast<std::size_t>(i)];
            q[i] = std::uniform_real_distribution<double>(lower(j), upper(j))(rng);
        }
        seeds.push_back(q);
    }
    const VectorXd& reference = q_posture.size() == n ? q_posture : q_current;
    IkResult result;
    Attempt best;
    bool have_best = false;
    for (const VectorXd& seed : seeds) {
        const Attempt a = descend(model, p, R, seed, q_posture, options);
        result.iterations += a.iterations;
        const bool converged =
            a.error.position < options.tolerance && a.error.rotation < options.tolerance;
        if (converged) {
            if (!result.ok || (a.q - reference).norm() < (result.q - reference).norm()) {
                result.ok = true;
                result.q = a.q;
                result.position_error = a.error.position;
                result.rotation_error = a.error.rotation;
            }
        } else if (!have_best || a.error.size() < best.error.size()) {
            best = a;
            have_best = true;
        }
    }
    if (result.ok) return result;
    result.q = best.q;
    result.position_error = best.error.position;
    result.rotation_error = best.error.rotation;
    std::ostringstream why;
    why.precision(3);
    why << "goal out of reach: no configuration within the joint limits reaches it (the closest of "
        << seeds.size() << " seeds is " << best.error.position << " m and "
        << best.error.rotation * 180.0 / M_PI << " deg away)";
    result.reason = why.str();
    return result;
}

}  // namespace osclab
