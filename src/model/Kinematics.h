#pragma once
// Forward kinematics of a RobotModel from its DH table, in plain Eigen (no Simbody).
// Used to build the plant, to check the realizability construction, and as an independent
// reference in tests.

#include <Eigen/Geometry>

#include "model/RobotModel.h"

namespace osclab {

/// ᵢ₋₁Tᵢ(q_i) for row `row` of the given convention: the pose of link frame i in frame i−1.
Eigen::Isometry3d dhTransform(DhConvention convention, const DhRow& row, double q);

/// World (base) poses of the joint axes and link frames at configuration q (size dof).
struct ChainPoses {
    std::vector<Eigen::Isometry3d> link;       // link frame i in the base frame, i = 0..n−1
    std::vector<Eigen::Vector3d> axis_origin;  // a point on joint i's axis, base frame
    std::vector<Eigen::Vector3d> axis;         // unit direction of joint i's axis, base frame
    Eigen::Isometry3d tool;                    // tool frame in the base frame
    Eigen::Vector3d p_op;                      // operational point in the base frame
};

/// Poses of every link frame, joint axis and the tool at q. Throws std::invalid_argument when
/// q.size() != model.dof().
ChainPoses computeChainPoses(const RobotModel& model, const Eigen::VectorXd& q);

/// The unit axis of joint i expressed in link frame i (constant): z for the modified convention,
/// R(α_i)ᵀ·z for the standard one, where link i rotates about z(i−1).
Eigen::Vector3d jointAxisInLink(DhConvention convention, const DhRow& row);

}  // namespace osclab
