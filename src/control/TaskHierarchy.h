#pragma once
// Task priorities (Khatib 1987; Sentis & Khatib 2005): levels 1..L, each controlled in the null
// space of the levels above it. With J_k|prec = J_k N_{k−1} (N_0 = 1) and its inertia
// Λ_k|prec = (J_k|prec M⁻¹ J_k|precᵀ)⁺,
//
//   Γ = Σ_k J_k|precᵀ F_k|prec + b + G,
//   F_k|prec = Λ_k|prec (a*_k − J̇_k q̇ − J_k M⁻¹ Σ_{i<k} J_i|precᵀ F_i|prec),
//   N_k = N_{k−1} − J̄_k|prec J_k|prec,   J̄_k|prec = M⁻¹ J_k|precᵀ Λ_k|prec,
//
// where a*_k is level k's commanded acceleration. Each level gets the acceleration it asks for as
// far as the levels above leave room for it, and nothing it does reaches them: J_i M⁻¹ J_k|precᵀ
// = 0 for i < k. The non-dynamic modes apply Γ = Σ_k J_k|precᵀ a*_k + G. Under the kinematic
// policy the projectors are N_k = N_{k−1} − J_k|prec⁺ J_k|prec instead (orthogonal, not
// dynamically consistent): the lower levels then disturb the higher ones, which is the
// difference the redundancy study measures. Under `none` the first level acts alone, with its
// own law J_1ᵀ(Λ_1 a*_1 + μ_1 + p_1).
//
// A level is a small object (TaskLevel): its Jacobian, J̇ q̇ and commanded acceleration at one
// instant. Pure Eigen, no Simbody.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "control/NullSpace.h"
#include "model/Bounds.h"

namespace osclab {

/// What every level sees at one instant: the arm's joint-space model, the operational point's
/// J (6×n, [v; ω] = J q̇) and J̇ q̇, and the operational command F = [linear; angular] of the mode
/// (an acceleration per unit mass in the dynamic modes, a force in the non-dynamic ones).
struct HierarchyInput {
    const Eigen::MatrixXd& M;
    const Eigen::VectorXd& b;
    const Eigen::VectorXd& G;
    const Eigen::VectorXd& q;
    const Eigen::VectorXd& dq;
    const Eigen::Matrix<double, 6, Eigen::Dynamic>& J;
    const Eigen::Matrix<double, 6, 1>& Jdot_qdot;
    const Eigen::Matrix<double, 6, 1>& F;
};

/// One level of a hierarchy. rows(n) is its dimension on an arm of n joints; evaluate fills J
/// (rows × n), J̇ q̇ and the commanded acceleration a* (rows), sized by the caller.
class TaskLevel {
  public:
    virtual ~TaskLevel() = default;
    virtual std::string name() const = 0;
    virtual int rows(int n) const = 0;
    virtual void evaluate(const HierarchyInput& in, Eigen::MatrixXd& J, Eigen::VectorXd& Jdot_qdot,
                          Eigen::VectorXd& command) const = 0;
};

/// The tip's pose (6 rows): J, J̇ q̇ and F as they are.
class TipPoseLevel : public TaskLevel {
  public:
    std::string name() const override { return "pose"; }
    int rows(int) const override { return 6; }
    void evaluate(const HierarchyInput& in, Eigen::MatrixXd& J, Eigen::VectorXd& Jdot_qdot,
                  Eigen::VectorXd& command) const override;
};

/// The tip's position (the 3 linear rows).
class TipPositionLevel : public TaskLevel {
  public:
    std::string name() const override { return "position"; }
    int rows(int) const override { return 3; }
    void evaluate(const HierarchyInput& in, Eigen::MatrixXd& J, Eigen::VectorXd& Jdot_qdot,
                  Eigen::VectorXd& command) const override;
};

/// The tip's orientation (the 3 angular rows).
class TipOrientationLevel : public TaskLevel {
  public:
    std::string name() const override { return "orientation"; }
    int rows(int) const override { return 3; }
    void evaluate(const HierarchyInput& in, Eigen::MatrixXd& J, Eigen::VectorXd& Jdot_qdot,
                  Eigen::VectorXd& command) const override;
};

/// The posture (n rows, J = 1): a* = Γ₀′ of the posture task (NullSpace.h), with its joint-limit
/// avoidance when that is on.
class PostureLevel : public TaskLevel {
  public:
    explicit PostureLevel(PostureTask task) : task_(std::move(task)) {}
    std::string name() const override { return "posture"; }
    int rows(int n) const override { return n; }
    void evaluate(const HierarchyInput& in, Eigen::MatrixXd& J, Eigen::VectorXd& Jdot_qdot,
                  Eigen::VectorXd& command) const override;
    const PostureTask& task() const { return task_; }

  private:
    PostureTask task_;
};

/// The names `makeTaskLevel` knows, highest priority first in the default hierarchy.
const std::vector<std::string>& defaultHierarchy();  ///< position, orientation, posture
/// The level named pose, position, orientation or posture (the posture with `posture`); throws
/// std::invalid_argument naming the known ones otherwise.
std::shared_ptr<const TaskLevel> makeTaskLevel(const std::string& name, const PostureTask& posture);
/// Checks a list of level names: known, none twice, at least one; throws std::invalid_argument.
void checkHierarchy(const std::vector<std::string>& names);

/// What the hierarchy did at one instant, level by level.
struct HierarchyTerms {
    /// At most one level of each kind (pose, position, orientation, posture): fixed storage, so
    /// that a servo tick allocates nothing.
    static constexpr int kMaxLevels = 4;
    NullSpaceTerms null_space;  ///< below the first level (the gather file's columns)
    int levels = 0;             ///< the entries used below, one per level
    /// Rank of J_k|prec (the dimensions level k still has); −1: not applied.
    std::array<int, kMaxLevels> level_rank{};
    /// ‖J_k q̈ + J̇_k q̇ − a*_k‖ under Γ (dynamic modes), per level.
    std::array<double, kMaxLevels> level_error{};
};

/// Work space, sized at the first call for the levels and n (no allocation after it).
struct HierarchyScratch {
    struct Level {
        Eigen::MatrixXd J, Jhat, X, A, Lambda, Jsharp, X_Lambda, own, JJt, P;
        Eigen::VectorXd Jdot_qdot, command, r, F;
        /// Of a level's m × m (at most n × n) matrices, with fixed storage: the dynamic-size
        /// solver allocates a Householder workspace at every compute.
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                                                    bounds::kMaxJoints, bounds::kMaxJoints>>
            eig;
    };
    std::vector<Level> levels;
    Eigen::LLT<Eigen::MatrixXd> M_llt;
    Eigen::MatrixXd N, NT;
    Eigen::VectorXd tau, Minv_tau, first_alone, bg;
};

/// A task hierarchy: levels in priority order (the first highest).
class TaskHierarchy {
  public:
    /// Throws std::invalid_argument for no levels, a null one, or more than
    /// HierarchyTerms::kMaxLevels.
    explicit TaskHierarchy(std::vector<std::shared_ptr<const TaskLevel>> levels);
    /// The levels named (checkHierarchy), the posture level with `posture`.
    TaskHierarchy(const std::vector<std::string>& names, const PostureTask& posture);
    const std::vector<std::shared_ptr<const TaskLevel>>& levels() const { return levels_; }
    /// The first level's dimension on an arm of n joints (what leaves a null space below it).
    int firstRows(int n) const { return levels_.front()->rows(n); }

    /// Γ into tau (size n) under `policy`, in the dynamic (Γ = Σ J_k|precᵀ F_k|prec + b + G) or
    /// the non-dynamic form (Γ = Σ J_k|precᵀ a*_k + G). The null-space terms are those of
    /// everything below the first level: the torque it adds to the first level's own law, the
    /// posture error (when a posture level exists) and ‖N_1 q̇‖ with the dynamically consistent
    /// N_1.
    HierarchyTerms torque(NullSpacePolicy policy, bool dynamic, const HierarchyInput& in,
                          HierarchyScratch& s, Eigen::VectorXd& tau) const;

  private:
    void size(HierarchyScratch& s, int n) const;
    void firstLevelAlone(HierarchyScratch::Level& l, bool dynamic, const HierarchyInput& in,
                         HierarchyScratch& s) const;
    void summarize(bool dynamic, const HierarchyInput& in, HierarchyScratch& s,
                   const Eigen::VectorXd& tau, HierarchyTerms& terms) const;
    std::vector<std::shared_ptr<const TaskLevel>> levels_;
};

}  // namespace osclab
