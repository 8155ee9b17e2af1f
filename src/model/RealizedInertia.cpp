#include "model/RealizedInertia.h"

#include <Eigen/Eigenvalues>
#include <cmath>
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

RealizedInertias realizeInertias(const RobotModel& model) {
    const int n = model.dof();
    RealizedInertias out;
    out.link.reserve(n);
    out.M_add = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) out.M_add(i, i) = model.joints[i].motor_inertia;

    // Angles between joint axes at a few configurations: c_ij = axis_j·axis_i must not depend on q.
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    std::vector<ChainPoses> samples;
    samples.push_back(computeChainPoses(model, Eigen::VectorXd::Zero(n)));
    for (int s = 0; s < 4; ++s) {
        Eigen::VectorXd q(n);
        for (int i = 0; i < n; ++i) q[i] = angle(rng);
        samples.push_back(computeChainPoses(model, q));
    }

    for (int i = 0; i < n; ++i) {
        const Joint& joint = model.joints[i];
        const Matrix3d& I = joint.link.inertia_com;
        const double scale = inertiaScale(I);
        const double tol = tolerance(I);
        const double min_moment =
            Eigen::SelfAdjointEigenSolver<Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues()(0);
        if (min_moment < -tol) {
            std::ostringstream msg;
            msg << "joint " << i + 1 << " (" << joint.name
                << "): link inertia has a negative principal moment " << min_moment;
            throw std::invalid_argument(msg.str());
        }
        const bool realizable = minSecondMoment(I) >= -tol;
        if (realizable && (joint.link.mass > 0 || I.isZero(0.0))) {
            out.link.push_back(joint.link);
            continue;
        }

        // S(k) = S + k(aaᵀ − ½·1) is affine in k, so λ_min(S(k)) is concave: find its maximum on
        // [0, aᵀIa] (golden section), then the smallest k reaching ≥ 0 (bisection).
        const Vector3d a = jointAxisInLink(model.convention, joint.dh);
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
        if (best < -tol) {
            std::ostringstream msg;
            msg << "joint " << i + 1 << " (" << joint.name
                << "): link inertia breaks the triangle inequality and removing inertia about the "
                   "joint axis cannot make it realizable";
            throw std::invalid_argument(msg.str());
        }
        // Smallest k reaching S(k) ⪰ 0 (or the best rounding allows), so I_real is realizable
        // exactly and not just within the tolerance.
        const double target = std::min(best, 0.0);
        lo = 0.0;
        hi = k_best;
        for (int it = 0; it < 200; ++it) {
            const double mid = 0.5 * (lo + hi);
            (lambda_min(mid) >= target) ? hi = mid : lo = mid;
        }
        double k = hi;
        Matrix3d I_real = I - k * a * a.transpose();
        if (joint.link.mass == 0.0) {
            // Simbody accepts a massless body only with zero inertia: all of it must be about
            // the joint axis (up to rounding), and all of it moves into M_add.
            k = k_max;
            I_real = I - k * a * a.transpose();
            if (I_real.cwiseAbs().maxCoeff() > 1e-14 * std::max(scale, 1.0)) {
                std::ostringstream msg;
                msg << "joint " << i + 1 << " (" << joint.name
                    << "): a massless link can only have inertia about its own joint axis";
                throw std::invalid_argument(msg.str());
            }
            I_real.setZero();
        }

        Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
        for (int j = 0; j <= i; ++j) {
            c[j] = samples[0].axis[j].dot(samples[0].axis[i]);
            for (const ChainPoses& p : samples) {
                if (std::abs(p.axis[j].dot(p.axis[i]) - c[j]) > 1e-9) {
                    std::ostringstream msg;
                    msg << "joint " << i + 1 << " (" << joint.name
                        << "): link inertia breaks the triangle inequality, and its joint axis is "
                           "not at a constant angle to joint "
                        << j + 1 << ", so it cannot be realized exactly";
                    throw std::invalid_argument(msg.str());
                }
            }
            if (std::abs(c[j]) < 1e-12) c[j] = 0.0;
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
    return out;
}

}  // namespace osclab
