#pragma once
// Closed-form inverse kinematics of a PUMA-type arm (the course kit's geometry, modified DH):
// all eight branches (shoulder left/right × elbow up/down × wrist flip). Pure; uses the model's
// DH rows and tool, checked at construction.
//
//   wrist centre  w = p − R_W6 p_6op           (p_6op: the operational point in frame 6)
//   shoulder      in frame 1 the wrist centre lies in the plane y₁ = d₂ + d₃:
//                 r sin(φ − q₁) = d₂ + d₃,  r = |w_xy|, φ = atan2(w_y, w_x)     (2 roots)
//   elbow         planar two-link: link 2 (a₂) and the forearm (a₃, d₄) of length L:
//                 sin(q₃ − β) = (|w_arm|² − a₂² − L²)/(2 a₂ L),  β = atan2(−a₃, d₄)  (2 roots)
//   wrist         RotX(α₃)ᵀ R₃₆ = Rz(q₄) Ry(q₅) Rz(q₆): Z-Y-Z Euler angles        (2 roots)

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/RobotModel.h"

namespace osclab {

/// A goal with no usable solution: out of reach, or only outside the joint limits.
class IkError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// The configuration's branch: shoulder (the wrist centre in front of / behind the shoulder in
/// the arm plane), elbow (up / down) and wrist (sin q5 ≥ 0 / < 0).
struct IkBranch {
    bool shoulder_front = true;
    bool elbow_up = true;
    bool wrist_positive = true;
    bool operator==(const IkBranch& o) const {
        return shoulder_front == o.shoulder_front && elbow_up == o.elbow_up &&
               wrist_positive == o.wrist_positive;
    }
    std::string name() const;  ///< e.g. "front/up/positive"
};

class PumaInverseKinematics {
  public:
    /// Throws std::invalid_argument when the model is not of the kit's PUMA geometry (6 joints,
    /// modified DH with α = 0, −90°, 0, 90°, −90°, 90°, a = 0 on rows 1, 2, 5, 6 and d = 0 on
    /// rows 1, 5, 6; the tool's operational point on the axis of joint 6 is not required).
    explicit PumaInverseKinematics(const RobotModel& model);

    /// Every real solution (up to 8) for the operational frame at (p, R), base frame. Angles in
    /// (−π, π]; limits not applied.
    std::vector<Eigen::VectorXd> solveAll(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) const;

    /// The solution on `q_current`'s branch, each angle moved by 2π towards q_current where that
    /// stays within the joint limits. Throws IkError naming the reason (out of reach: the wrist
    /// centre's distance and the reach; outside the limits: the joint and its value).
    Eigen::VectorXd solveNear(const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                              const Eigen::VectorXd& q_current) const;

    /// The solution on `branch`, each angle moved by 2π towards q_ref where that stays within
    /// the joint limits. Throws IkError as solveNear, naming the branch.
    Eigen::VectorXd solveOnBranch(const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                                  const IkBranch& branch, const Eigen::VectorXd& q_ref) const;

    /// Throws IkError naming the reason unless some configuration within the joint limits, on
    /// any branch, reaches (p, R).
    void requireReachable(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) const;

    /// The branch of a configuration.
    IkBranch branchOf(const Eigen::VectorXd& q) const;

  private:
    // solveOnBranch, `which` naming the branch in messages ("the current branch").
    Eigen::VectorXd solveOnBranch(const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                                  const IkBranch& branch, const Eigen::VectorXd& q_ref,
                                  const char* which) const;
    // Why (p, R) has no solution: the wrist centre inside the shoulder-offset cylinder, or
    // outside the reach of the arm's plane.
    std::string whyOutOfReach(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) const;
    // `sol` with each angle moved by 2π towards q_ref where that stays within the limits, into
    // q; false (and the first joint that cannot be placed, in `problem`) when one cannot.
    bool withinLimits(const Eigen::VectorXd& sol, const Eigen::VectorXd& q_ref, Eigen::VectorXd& q,
                      std::string& problem) const;
    const RobotModel& model_;
    double offset_;          // d2 + d3, m
    double a2_;              // m
    double L_, beta_;        // forearm length and angle from (a3, d4)
    Eigen::Vector3d p6_op_;  // operational point in frame 6
    Eigen::Matrix3d R6_op_;  // operational frame in frame 6
};

}  // namespace osclab
