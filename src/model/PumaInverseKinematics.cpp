#include "model/PumaInverseKinematics.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <sstream>

#include "model/Kinematics.h"

namespace osclab {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

double wrapPi(double a) {
    const double r = std::remainder(a, 2 * M_PI);
    return r <= -M_PI ? r + 2 * M_PI : r;
}

bool near(double a, double b) { return std::abs(a - b) < 1e-12; }

}  // namespace

std::string IkBranch::name() const {
    return std::string(shoulder_front ? "front" : "back") + "/" + (elbow_up ? "up" : "down") + "/" +
           (wrist_positive ? "positive" : "negative");
}

PumaInverseKinematics::PumaInverseKinematics(const RobotModel& model) : model_(model) {
    const auto& j = model.joints;
    const double h = M_PI / 2;
    const bool ok = model.convention == DhConvention::Modified && j.size() == 6 &&
                    near(j[0].dh.alpha, 0) && near(j[1].dh.alpha, -h) && near(j[2].dh.alpha, 0) &&
                    near(j[3].dh.alpha, h) && near(j[4].dh.alpha, -h) && near(j[5].dh.alpha, h) &&
                    near(j[0].dh.a, 0) && near(j[1].dh.a, 0) && near(j[4].dh.a, 0) &&
                    near(j[5].dh.a, 0) && near(j[0].dh.d, 0) && near(j[4].dh.d, 0) &&
                    near(j[5].dh.d, 0);
    if (!ok) {
        throw std::invalid_argument(
            "closed-form inverse kinematics needs the course kit's PUMA geometry (modified DH, "
            "alpha = 0, -90, 0, 90, -90, 90 deg, spherical wrist); model " +
            model.name + " does not have it");
    }
    for (std::size_t i = 0; i < j.size(); ++i) {
        if (!near(j[i].dh.theta_offset, 0)) {
            throw std::invalid_argument(
                "closed-form inverse kinematics: expected theta offsets of 0, joint " +
                std::to_string(i + 1) + " has " + std::to_string(j[i].dh.theta_offset) + " rad");
        }
    }
    offset_ = j[1].dh.d + j[2].dh.d;
    a2_ = j[2].dh.a;
    const double a3 = j[3].dh.a, d4 = j[3].dh.d;
    L_ = std::hypot(a3, d4);
    beta_ = std::atan2(-a3, d4);
    const Eigen::Isometry3d T6(model.tool.T_last_tool);
    p6_op_ = T6 * model.tool.p_tool_op;
    R6_op_ = T6.linear();
}

std::vector<VectorXd> PumaInverseKinematics::solveAll(const Vector3d& p, const Matrix3d& R) const {
    std::vector<VectorXd> out;
    const Matrix3d R06 = R * R6_op_.transpose();
    const Vector3d w = p - R06 * p6_op_;  // wrist centre
    const double r = std::hypot(w.x(), w.y());
    if (r < std::abs(offset_)) return out;  // inside the shoulder-offset cylinder
    const double phi = std::atan2(w.y(), w.x());
    const double s1 = std::asin(offset_ / r);
    for (const double q1 : {phi - s1, phi - (M_PI - s1)}) {
        // The wrist centre in the arm plane: x along x₁, z up.
        const double wx = std::cos(q1) * w.x() + std::sin(q1) * w.y();
        const double wz = w.z();
        // Planar 2-link with angles from the z axis: w = a₂(sin γ₂, cos γ₂) + L(sin γ₃, cos γ₃),
        // γ₂ = q₂ + π/2, γ₃ = q₂ + q₃ − β, δ = γ₃ − γ₂ = q₃ − β − π/2, cos δ = sin(q₃ − β).
        const double D = (wx * wx + wz * wz - a2_ * a2_ - L_ * L_) / (2 * a2_ * L_);
        if (std::abs(D) > 1.0 + 1e-12) continue;
        const double c = std::asin(std::max(-1.0, std::min(1.0, D)));  // q₃ − β
        for (const double q3_minus_beta : {c, M_PI - c}) {
            const double q3 = q3_minus_beta + beta_;
            const double delta = q3 - beta_ - M_PI / 2;
            const double A = a2_ + L_ * std::cos(delta), B = L_ * std::sin(delta);
            const double gamma2 = std::atan2(wx, wz) - std::atan2(B, A);
            const double q2 = gamma2 - M_PI / 2;
            // Wrist: R₃₆ = R₀₃ᵀ R₀₆ = RotX(90°) Rz(q₄) Ry(q₅) Rz(q₆).
            VectorXd q(6);
            q << q1, q2, q3, 0, 0, 0;
            const Matrix3d R03 = computeChainPoses(model_, q).link[2].linear();
            const Matrix3d M =
                Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).inverse() * R03.transpose() * R06;
            const double s5 = std::hypot(M(0, 2), M(1, 2));
            for (const double sign : {1.0, -1.0}) {
                const double q5 = std::atan2(sign * s5, M(2, 2));
                double q4, q6;
                if (s5 > 1e-12) {
                    q4 = std::atan2(sign * M(1, 2), sign * M(0, 2));
                    q6 = std::atan2(sign * M(2, 1), -sign * M(2, 0));
                } else {
                    // q5 = 0 or π: only q4 ± q6 is determined; take q4 = 0.
                    q4 = 0.0;
                    q6 = std::atan2(M(1, 0), M(0, 0)) * (M(2, 2) > 0 ? 1 : -1);
                }
                VectorXd sol(6);
                sol << wrapPi(q1), wrapPi(q2), wrapPi(q3), wrapPi(q4), wrapPi(q5), wrapPi(q6);
                out.push_back(sol);
            }
        }
    }
    return out;
}

IkBranch PumaInverseKinematics::branchOf(const VectorXd& q) const {
    const ChainPoses poses = computeChainPoses(model_, q);
    const Vector3d w = poses.link[3].translation();  // frame 4 origin: the wrist centre
    IkBranch b;
    b.shoulder_front = std::cos(q[0]) * w.x() + std::sin(q[0]) * w.y() >= 0;
    b.elbow_up = std::cos(q[2] - beta_) >= 0;
    b.wrist_positive = std::sin(q[4]) >= 0;
    return b;
}

std::string PumaInverseKinematics::whyOutOfReach(const Vector3d& p, const Matrix3d& R) const {
    const Vector3d w = p - R * R6_op_.transpose() * p6_op_;  // wrist centre
    const double r = std::hypot(w.x(), w.y());
    std::ostringstream msg;
    msg.precision(4);
    msg << "goal out of reach: the wrist centre would be at (" << w.x() << ", " << w.y() << ", "
        << w.z() << ") m, ";
    const double reach = std::sqrt(offset_ * offset_ + (a2_ + L_) * (a2_ + L_));
    if (!w.allFinite()) {
        msg << "not a point";
    } else if (w.stableNorm() > reach) {
        msg << w.stableNorm() << " m from the shoulder, beyond the arm's reach of " << reach
            << " m";
    } else if (r < std::abs(offset_)) {
        msg << r << " m from joint 1's axis, inside the shoulder offset of " << std::abs(offset_)
            << " m (no configuration puts it that close to the axis)";
    } else {
        // In the arm's plane (the offset taken out) the shoulder-to-wrist distance ρ is that of
        // a planar two-link arm with links a₂ and L: |a₂ − L| ≤ ρ ≤ a₂ + L.
        const double rho = std::sqrt(r * r - offset_ * offset_ + w.z() * w.z());
        msg << rho << " m from the shoulder in the arm's plane, outside the reach there of "
            << std::abs(a2_ - L_) << " to " << a2_ + L_ << " m";
    }
    return msg.str();
}

bool PumaInverseKinematics::withinLimits(const VectorXd& sol, const VectorXd& q_ref, VectorXd& q,
                                         std::string& problem) const {
    q = sol;
    for (int i = 0; i < 6; ++i) {
        // The equivalent angle closest to the reference that lies within the limits; an angle
        // within 1e-9 rad of a limit (the limits are typed in degrees) is at it.
        const Joint& j = model_.joints[static_cast<std::size_t>(i)];
        constexpr double kSlack = 1e-9;
        double best_d = std::numeric_limits<double>::infinity();
        for (int k = -2; k <= 2; ++k) {
            const double c = sol[i] + 2 * M_PI * k;
            if (c < j.q_min - kSlack || c > j.q_max + kSlack) continue;
            if (std::abs(c - q_ref[i]) < best_d) {
                best_d = std::abs(c - q_ref[i]);
                q[i] = std::min(j.q_max, std::max(j.q_min, c));
            }
        }
        if (!std::isfinite(best_d)) {
            std::ostringstream msg;
            msg.precision(9);  // a limit a hair below the angle shows as below it
            msg << "joint " << i + 1 << " would be " << sol[i] * 180 / M_PI
                << " deg, outside its limits " << j.q_min * 180 / M_PI << " to "
                << j.q_max * 180 / M_PI << " deg";
            problem = msg.str();
            return false;
        }
    }
    return true;
}

VectorXd PumaInverseKinematics::solveNear(const Vector3d& p, const Matrix3d& R,
                                          const VectorXd& q_current) const {
    if (q_current.size() != 6) {
        throw std::invalid_argument("solveNear: expected q of size 6, got " +
                                    std::to_string(q_current.size()));
    }
    return solveOnBranch(p, R, branchOf(q_current), q_current, "the current branch");
}

VectorXd PumaInverseKinematics::solveOnBranch(const Vector3d& p, const Matrix3d& R,
                                              const IkBranch& want, const VectorXd& q_ref) const {
    if (q_ref.size() != 6) {
        throw std::invalid_argument("solveOnBranch: expected q of size 6, got " +
                                    std::to_string(q_ref.size()));
    }
    return solveOnBranch(p, R, want, q_ref, "the branch asked for");
}

VectorXd PumaInverseKinematics::solveOnBranch(const Vector3d& p, const Matrix3d& R,
                                              const IkBranch& want, const VectorXd& q_ref,
                                              const char* which) const {
    const std::vector<VectorXd> all = solveAll(p, R);
    if (all.empty()) throw IkError(whyOutOfReach(p, R));
    std::string limit_problem;
    for (const VectorXd& sol : all) {
        if (!(branchOf(sol) == want)) continue;
        VectorXd q;
        std::string problem;
        if (withinLimits(sol, q_ref, q, problem)) return q;
        limit_problem = std::string("goal outside the joint limits on ") + which + " (" +
                        want.name() + "): " + problem;
    }
    if (limit_problem.empty()) {
        limit_problem = std::string("goal has no solution on ") + which + " (" + want.name() + ")";
    }
    throw IkError(limit_problem);
}

void PumaInverseKinematics::requireReachable(const Vector3d& p, const Matrix3d& R) const {
    const std::vector<VectorXd> all = solveAll(p, R);
    if (all.empty()) throw IkError(whyOutOfReach(p, R));
    std::string problem;
    for (const VectorXd& sol : all) {
        VectorXd q;
        if (withinLimits(sol, sol, q, problem)) return;
    }
    throw IkError("goal outside the joint limits on every branch (e.g. " + problem + ")");
}

}  // namespace osclab
