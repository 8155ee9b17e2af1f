#include "control/TaskHierarchy.h"

#include <algorithm>
#include <stdexcept>

namespace osclab {

using Eigen::MatrixXd;
using Eigen::VectorXd;

void TipPoseLevel::evaluate(const HierarchyInput& in, MatrixXd& J, VectorXd& Jdot_qdot,
                            VectorXd& command) const {
    J = in.J;
    Jdot_qdot = in.Jdot_qdot;
    command = in.F;
}

void TipPositionLevel::evaluate(const HierarchyInput& in, MatrixXd& J, VectorXd& Jdot_qdot,
                                VectorXd& command) const {
    J = in.J.topRows<3>();
    Jdot_qdot = in.Jdot_qdot.head<3>();
    command = in.F.head<3>();
}

void TipOrientationLevel::evaluate(const HierarchyInput& in, MatrixXd& J, VectorXd& Jdot_qdot,
                                   VectorXd& command) const {
    J = in.J.bottomRows<3>();
    Jdot_qdot = in.Jdot_qdot.tail<3>();
    command = in.F.tail<3>();
}

void PostureLevel::evaluate(const HierarchyInput& in, MatrixXd& J, VectorXd& Jdot_qdot,
                            VectorXd& command) const {
    J.setIdentity();
    Jdot_qdot.setZero();
    postureAcceleration(task_, in.q, in.dq, command);
}

const std::vector<std::string>& defaultHierarchy() {
    static const std::vector<std::string> names = {"position", "orientation", "posture"};
    return names;
}

std::shared_ptr<const TaskLevel> makeTaskLevel(const std::string& name,
                                               const PostureTask& posture) {
    if (name == "pose") return std::make_shared<TipPoseLevel>();
    if (name == "position") return std::make_shared<TipPositionLevel>();
    if (name == "orientation") return std::make_shared<TipOrientationLevel>();
    if (name == "posture") return std::make_shared<PostureLevel>(posture);
    throw std::invalid_argument("'" + name +
                                "' is not a task level (pose, position, orientation, posture)");
}

void checkHierarchy(const std::vector<std::string>& names) {
    if (names.empty()) throw std::invalid_argument("a hierarchy needs at least one level");
    for (std::size_t i = 0; i < names.size(); ++i) {
        makeTaskLevel(names[i], PostureTask{});
        for (std::size_t j = 0; j < i; ++j)
            if (names[j] == names[i])
                throw std::invalid_argument("the level '" + names[i] + "' is named twice");
    }
}

TaskHierarchy::TaskHierarchy(std::vector<std::shared_ptr<const TaskLevel>> levels)
    : levels_(std::move(levels)) {
    if (levels_.empty()) throw std::invalid_argument("a hierarchy needs at least one level");
    for (const auto& l : levels_)
        if (!l) throw std::invalid_argument("a hierarchy's level is null");
    if (levels_.size() > static_cast<std::size_t>(HierarchyTerms::kMaxLevels)) {
        throw std::invalid_argument("a hierarchy has at most " +
                                    std::to_string(HierarchyTerms::kMaxLevels) + " levels, got " +
                                    std::to_string(levels_.size()));
    }
}

TaskHierarchy::TaskHierarchy(const std::vector<std::string>& names, const PostureTask& posture)
    : levels_([&] {
          checkHierarchy(names);
          std::vector<std::shared_ptr<const TaskLevel>> l;
          for (const std::string& name : names) l.push_back(makeTaskLevel(name, posture));
          return l;
      }()) {}

void TaskHierarchy::size(HierarchyScratch& s, int n) const {
    if (s.levels.size() == levels_.size() && s.N.rows() == n) return;
    s.levels.assign(levels_.size(), HierarchyScratch::Level{});
    for (std::size_t k = 0; k < levels_.size(); ++k) {
        const int m = levels_[k]->rows(n);
        HierarchyScratch::Level& l = s.levels[k];
        l.J.resize(m, n);
        l.Jhat.resize(m, n);
        l.X.resize(n, m);
        l.A.resize(m, m);
        l.Lambda.resize(m, m);
        l.Jsharp.resize(n, m);
        l.X_Lambda.resize(n, m);
        l.own.resize(m, m);
        l.JJt.resize(m, m);
        l.P.resize(m, m);
        l.Jdot_qdot.resize(m);
        l.command.resize(m);
        l.r.resize(m);
        l.F.resize(m);
        // l.eig keeps fixed storage (HierarchyScratch): nothing to size.
    }
    s.M_llt = Eigen::LLT<MatrixXd>(n);
    s.N.resize(n, n);
    s.NT.resize(n, n);
    s.tau.resize(n);
    s.Minv_tau.resize(n);
    s.first_alone.resize(n);
    s.bg.resize(n);
}

namespace {

// The pseudo-inverse of the symmetric positive semi-definite A into P, over the eigenvalues
// above `floor` (the directions a higher level has taken are exact zeros up to rounding). Returns
// the rank.
int pseudoInverse(HierarchyScratch::Level& l, const MatrixXd& A, double floor, MatrixXd& P) {
    l.eig.compute(A);
    P.setZero();
    int rank = 0;
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
        const double e = l.eig.eigenvalues()[i];
        if (!(e > floor)) continue;
        ++rank;
        P.noalias() +=
            (1.0 / e) * l.eig.eigenvectors().col(i) * l.eig.eigenvectors().col(i).transpose();
    }
    return rank;
}

// The scale below which an eigenvalue of J_k|prec W J_k|precᵀ counts as zero: 1e-10 of the mean
// eigenvalue of the level's own J_k W J_kᵀ (W = M⁻¹ or 1).
double zeroFloor(const MatrixXd& unprojected) {
    return 1e-10 * std::max(unprojected.trace() / static_cast<double>(unprojected.rows()), 1e-300);
}

}  // namespace

HierarchyTerms TaskHierarchy::torque(NullSpacePolicy policy, bool dynamic, const HierarchyInput& in,
                                     HierarchyScratch& s, VectorXd& tau) const {
    const int n = static_cast<int>(in.q.size());
    size(s, n);
    HierarchyTerms terms;
    terms.levels = static_cast<int>(levels_.size());
    terms.level_rank.fill(-1);
    terms.level_error.fill(0.0);
    s.M_llt.compute(in.M);
    s.N.setIdentity();
    s.tau.setZero();
    s.bg = in.G;  // what the law compensates besides the levels: b + G, or G (non-dynamic)
    if (dynamic) s.bg += in.b;
    const std::size_t active = policy == NullSpacePolicy::None ? 1 : levels_.size();
    for (std::size_t k = 0; k < active; ++k) {
        HierarchyScratch::Level& l = s.levels[k];
        levels_[k]->evaluate(in, l.J, l.Jdot_qdot, l.command);
        l.Jhat.noalias() = l.J * s.N;
        l.X = l.Jhat.transpose();
        s.M_llt.solveInPlace(l.X);  // M⁻¹ J_k|precᵀ
        l.A.noalias() = l.Jhat * l.X;
        // The level's own J_k M⁻¹ J_kᵀ sets the scale of "zero" for its projected one.
        l.Jsharp = l.J.transpose();
        s.M_llt.solveInPlace(l.Jsharp);
        l.own.noalias() = l.J * l.Jsharp;
        terms.level_rank[k] = pseudoInverse(l, l.A, zeroFloor(l.own), l.Lambda);
        if (dynamic) {  // F_k|prec = Λ_k|prec (a*_k − J̇_k q̇ − J_k M⁻¹ Σ_{i<k} Γ_i)
            s.Minv_tau = s.tau;
            s.M_llt.solveInPlace(s.Minv_tau);
            l.r = l.command - l.Jdot_qdot;
            l.r.noalias() -= l.J * s.Minv_tau;
            l.F.noalias() = l.Lambda * l.r;
        } else {
            l.F = l.command;
        }
        s.tau.noalias() += l.Jhat.transpose() * l.F;
        if (policy == NullSpacePolicy::Kinematic) {  // J_k|prec⁺ = J_k|precᵀ (J_k|prec J_k|precᵀ)⁺
            l.own.noalias() = l.J * l.J.transpose();
            l.JJt.noalias() = l.Jhat * l.Jhat.transpose();
            pseudoInverse(l, l.JJt, zeroFloor(l.own), l.P);
            l.Jsharp.noalias() = l.Jhat.transpose() * l.P;
        } else {
            l.Jsharp.noalias() = l.X * l.Lambda;  // J̄_k|prec
        }
        if (k == 0) firstLevelAlone(l, dynamic, in, s);
        s.N.noalias() -= l.Jsharp * l.Jhat;
    }
    tau = s.tau;
    tau += s.bg;
    if (policy == NullSpacePolicy::None) tau = s.first_alone;
    summarize(dynamic, in, s, tau, terms);
    return terms;
}

// The first level's own law, J_1ᵀ(Λ_1 a* + μ_1 + p_1) = J_1ᵀ Λ_1 (a* − J̇_1 q̇) + J_1ᵀ J̄_1ᵀ (b + G)
// (J_1ᵀ a* + G in the non-dynamic form), and its dynamically consistent N_1ᵀ = 1 − J_1ᵀ J̄_1ᵀ.
void TaskHierarchy::firstLevelAlone(HierarchyScratch::Level& l, bool dynamic,
                                    const HierarchyInput& in, HierarchyScratch& s) const {
    l.X_Lambda.noalias() = l.X * l.Lambda;  // J̄_1 (whatever the policy)
    s.first_alone = s.tau;
    if (dynamic) {
        l.r.noalias() = l.X_Lambda.transpose() * s.bg;
        s.first_alone.noalias() += l.J.transpose() * l.r;
    } else {
        s.first_alone += in.G;
    }
    s.NT.setIdentity();
    s.NT.noalias() -= l.J.transpose() * l.X_Lambda.transpose();
}

// The terms below the first level and what each level gets.
void TaskHierarchy::summarize(bool dynamic, const HierarchyInput& in, HierarchyScratch& s,
                              const VectorXd& tau, HierarchyTerms& terms) const {
    s.tau = tau - s.first_alone;  // what the levels below the first add
    terms.null_space.torque_norm = s.tau.norm();
    terms.null_space.power = s.tau.dot(in.dq);
    s.Minv_tau.noalias() = s.NT.transpose() * in.dq;  // N_1 q̇
    terms.null_space.self_motion = s.Minv_tau.norm();
    for (const auto& level : levels_)
        if (const auto* p = dynamic_cast<const PostureLevel*>(level.get()))
            if (p->task().hasPosture(in.q))
                terms.null_space.posture_error = (in.q - p->task().q_posture).norm();
    if (!dynamic) return;
    // ‖J_k q̈ + J̇_k q̇ − a*_k‖ with the model's q̈ = M⁻¹(Γ − b − G), for the levels that acted.
    s.Minv_tau = tau - in.b;
    s.Minv_tau -= in.G;
    s.M_llt.solveInPlace(s.Minv_tau);
    for (std::size_t k = 0; k < levels_.size(); ++k) {
        HierarchyScratch::Level& l = s.levels[k];
        if (terms.level_rank[k] < 0) continue;
        l.r = l.Jdot_qdot - l.command;
        l.r.noalias() += l.J * s.Minv_tau;
        terms.level_error[k] = l.r.norm();
    }
}

}  // namespace osclab
