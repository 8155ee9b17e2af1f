#include "model/RealizedInertia.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "model/Kinematics.h"

namespace osclab {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Slack accepted as "on the boundary" (a lamina or a point mass is realizable): relative to the
// trace, plus an absolute floor in kg·m² for near-zero tensors. Simbody's own check allows
// sqrt(eps)·max(trace, 1) ≈ 1.5e-8.
constexpr double kRelTol = 1e-9;
constexpr double kAbsTol = 1e-14;
double inertiaScale(const Matrix3d& inertia) { return std::max(inertia.trace(), 0.0); }
double tolerance(const Matrix3d& inertia) { return kRelTol * inertiaScale(inertia) + kAbsTol; }

}  // namespace

double minSecondMoment(const Matrix3d& inertia) {
    const Matrix3d S = 0.5 * inertia.trace() * Matrix3d::Identity() - inertia;
    return Eigen::SelfAdjointEigenSolver<Matrix3d>(S, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

bool isRealizableInertia(const Matrix3d& inertia) {
    if (!inertia.allFinite() || !inertia.isApprox(inertia.transpose(), 1e-12)) return false;
    return minSecondMoment(inertia) >= -tolerance(inertia);
}

namespace {

// Joint-axis directions at q = 0 and four seeded random configurations: the angle between two
// axes is constant when it is the same in all of them.
std::vector<ChainPoses> axisSamples(const RobotModel& model) {
    const int n = model.dof();
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    std::vector<ChainPoses> samples;
    samples.push_back(computeChainPoses(model, Eigen::VectorXd::Zero(n)));
    for (int s = 0; s < 4; ++s) {
        Eigen::VectorXd q(n);
        for (int i = 0; i < n; ++i) q[i] = angle(rng);
        samples.push_back(computeChainPoses(model, q));
    }
    return samples;
}

// The smallest k ≥ 0 with I − k·a·aᵀ realizable (exactly, not just within tol), or a negative
// value when no k in [0, aᵀIa] makes it so. S(k) = S + k(aaᵀ − ½·1) is affine in k, so
// λ_min(S(k)) is concave: find its maximum on [0, aᵀIa] (golden section), then the smallest k
// reaching ≥ 0 (bisection).
double inertiaAboutAxisToRemove(const Matrix3d& I, const Vector3d& a, double tol) {
    const double k_max = a.dot(I * a);
    auto lambda_min = [&](double k) { return minSecondMoment(I - k * a * a.transpose()); };
    double lo = 0.0, hi = k_max;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 200; ++it) {
        const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
        (lambda_min(m1) < lambda_min(m2)) ? lo = m1 : hi = m2;
    }
    double k_best = 0.5 * (lo + hi);
    if (lambda_min(k_max) >= lambda_min(k_best)) k_best = k_max;
    const double best = lambda_min(k_best);
    if (best < -tol) return -1.0;
    const double target = std::min(best, 0.0);
    lo = 0.0;
    hi = k_best;
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (lambda_min(mid) >= target) ? hi = mid : lo = mid;
    }
    return hi;
}

// c_j = axis_j·axis_i for j ≤ i, constant over the samples; the first joint j at a varying angle
// to joint i when there is one.
std::optional<int> axisCoefficients(const std::vector<ChainPoses>& samples, int i,
                                    Eigen::VectorXd& c) {
    c.setZero();
    for (int j = 0; j <= i; ++j) {
        c[j] = samples[0].axis[j].dot(samples[0].axis[i]);
        for (const ChainPoses& p : samples) {
            if (std::abs(p.axis[j].dot(p.axis[i]) - c[j]) > 1e-9) return j;
        }
        if (std::abs(c[j]) < 1e-12) c[j] = 0.0;
    }
    return std::nullopt;
}

InertiaRealization failure(int joint, std::string reason) {
    InertiaRealization r;
    r.problem = InertiaProblem{joint, std::move(reason)};
    return r;
}

// The joint-space inertia of the bodies alone (the realized links and the tool body), without
// M_add, at the configuration `p`: Σ_k m_k J_vkᵀ J_vk + J_ωkᵀ I_k J_ωk.
Eigen::MatrixXd bodiesMassMatrix(const RobotModel& model, const std::vector<MassProperties>& links,
                                 const ChainPoses& p) {
    const int n = model.dof();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
    auto add = [&](const MassProperties& mp, const Eigen::Isometry3d& X, int last) {
        const Vector3d c = X * mp.com;
        const Matrix3d I = X.linear() * mp.inertia_com * X.linear().transpose();
        Eigen::MatrixXd Jv = Eigen::MatrixXd::Zero(3, n), Jw = Eigen::MatrixXd::Zero(3, n);
        for (int i = 0; i <= last; ++i) {
            if (p.prismatic[i]) {
                Jv.col(i) = p.axis[i];
            } else {
                Jv.col(i) = p.axis[i].cross(c - p.axis_origin[i]);
                Jw.col(i) = p.axis[i];
            }
        }
        M += mp.mass * Jv.transpose() * Jv + Jw.transpose() * I * Jw;
    };
    for (int k = 0; k < n; ++k) add(links[k], p.link[k], k);
    if (model.tool.has_body) add(model.tool.body, p.tool, n - 1);
    return M;
}

// Simbody's forward dynamics solves with the bodies' own inertia and M_add enters as a force
// (Plant.cpp), so every joint must move some of the bodies' inertia: the first joint whose
// pivot of that matrix vanishes, at four seeded configurations, or none.
std::optional<int> jointWithoutBodyInertia(const RobotModel& model,
                                           const std::vector<MassProperties>& links,
                                           const std::vector<ChainPoses>& samples) {
    for (std::size_t s = 1; s < samples.size(); ++s) {
        const Eigen::MatrixXd M = bodiesMassMatrix(model, links, samples[s]);
        const double scale = std::max(M.diagonal().maxCoeff(), 1e-300);
        Eigen::MatrixXd L = M;  // in-place Cholesky: the first pivot that is not positive
        for (int j = 0; j < L.rows(); ++j) {
            const double pivot = L(j, j) - L.row(j).head(j).squaredNorm();
            if (!(pivot > 1e-12 * scale)) return j;
            L(j, j) = std::sqrt(pivot);
            for (int i = j + 1; i < L.rows(); ++i)
                L(i, j) = (L(i, j) - L.row(i).head(j).dot(L.row(j).head(j))) / L(j, j);
        }
    }
    return std::nullopt;
}

}  // namespace

InertiaRealization realizeInertias(const RobotModel& model) {
    const int n = model.dof();
    InertiaRealization result;
    RealizedInertias& out = result.realized;
    out.link.reserve(n);
    out.M_add = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) out.M_add(i, i) = model.joints[i].motor_inertia;
    const std::vector<ChainPoses> samples = axisSamples(model);
    Eigen::VectorXd c(n);

    for (int i = 0; i < n; ++i) {
        const Joint& joint = model.joints[i];
        const Matrix3d& I = joint.link.inertia_com;
        const double tol = tolerance(I);
        const double min_moment =
            Eigen::SelfAdjointEigenSolver<Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues()(0);
        if (min_moment < -tol) {
            std::ostringstream msg;
            msg << "link inertia has a negative principal moment " << min_moment;
            return failure(i, msg.str());
        }
        const bool realizable = minSecondMoment(I) >= -tol;
        if (realizable && (joint.link.mass > 0 || I.isZero(0.0))) {
            out.link.push_back(joint.link);
            continue;
        }
        const JointFrame frame = jointFrame(model, i);
        if (frame.type == JointType::Prismatic) {
            return failure(i,
                           "link inertia breaks the triangle inequality (a sliding joint cannot "
                           "take the excess into its joint-space inertia)");
        }
        const Vector3d a = jointAxisInLink(frame);
        double k = inertiaAboutAxisToRemove(I, a, tol);
        if (k < 0) {
            return failure(i,
                           "link inertia breaks the triangle inequality and removing inertia "
                           "about the joint axis cannot make it realizable");
        }
        Matrix3d I_real = I - k * a * a.transpose();
        if (joint.link.mass == 0.0) {
            // Simbody accepts a massless body only with zero inertia: all of it must be about
            // the joint axis (up to rounding), and all of it moves into M_add.
            k = a.dot(I * a);
            I_real = I - k * a * a.transpose();
            if (I_real.cwiseAbs().maxCoeff() > 1e-14 * std::max(inertiaScale(I), 1.0)) {
                return failure(i, "a massless link can only have inertia about its own joint axis");
            }
            I_real.setZero();
        }
        if (const std::optional<int> j = axisCoefficients(samples, i, c)) {
            return failure(i,
                           "link inertia breaks the triangle inequality, and its joint axis is "
                           "not at a constant angle to joint " +
                               std::to_string(*j + 1) + ", so it cannot be realized exactly");
        }
        out.M_add += k * c * c.transpose();

        MassProperties real = joint.link;
        real.inertia_com = I_real;
        out.link.push_back(real);
        std::ostringstream note;
        note << "joint " << i + 1 << " (" << joint.name
             << (realizable
                     ? "): a massless link cannot carry inertia in Simbody; "
                     : "): link inertia is not physically realizable (triangle inequality); ")
             << k
             << " kg·m² about the joint axis is carried by the constant joint-space inertia "
                "instead (M, b and G unchanged)";
        out.notes.push_back(note.str());
    }
    if (const std::optional<int> j = jointWithoutBodyInertia(model, out.link, samples)) {
        return failure(*j,
                       "no body inertia moves with this joint (its link and those after it have "
                       "none about its axis once the excess is taken out), and motor inertia "
                       "alone cannot be simulated: give the link inertia about its axis");
    }
    return result;
}

RealizedInertias realizedInertiasOf(const RobotModel& model) {
    if (static_cast<int>(model.realized.link.size()) == model.dof()) return model.realized;
    InertiaRealization r = realizeInertias(model);
    if (!r.ok()) {
        const InertiaProblem& p = *r.problem;
        throw std::invalid_argument("joint " + std::to_string(p.joint + 1) + " (" +
                                    model.joints[static_cast<std::size_t>(p.joint)].name +
                                    "): " + p.reason);
    }
    return std::move(r.realized);
}

}  // namespace osclab
