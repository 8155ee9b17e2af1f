#pragma once
// Forward kinematics of a RobotModel from its joint frames (or DH rows), in plain Eigen (no
// Simbody).
// Used to build the plant, to check the realizability construction, and as an independent
// reference in tests.

#include <Eigen/Geometry>

#include "model/RobotModel.h"

namespace osclab {

/// ᵢ₋₁Tᵢ(q_i) for row `row` of the given convention: the pose of link frame i in frame i−1.
Eigen::Isometry3d dhTransform(DhConvention convention, const DhRow& row, double q);

/// A DH row's constants for the servo's path: cos α, sin α and the (0, 0) entry of Eigen's
/// RotX(α), (1 − cos α) + cos α (which can differ from 1 in its last bit).
struct DhConstants {
    double ca = 1.0, sa = 0.0, r00 = 1.0;
};
DhConstants dhConstants(const DhRow& row);

/// dhTransform written out, with the row's constants computed once: the same doubles as
/// dhTransform, bit for bit (each entry is the one product Eigen's composition leaves after its
/// exact zeros; tested), at one sine and cosine per call instead of two, and no 3×3 products.
Eigen::Isometry3d dhTransformFast(DhConvention convention, const DhRow& row, const DhConstants& k,
                                  double q);

/// Joint i's place in general form: its `frame` for a JointFrames model; from its DH row for a
/// Dh one (modified: X_PJ = RotX(α) TransX(a) RotZ(θ₀) TransZ(d), X_ML = 1; standard:
/// X_PJ = RotZ(θ₀), X_ML = TransZ(d) TransX(a) RotX(α)); axis z, revolute.
JointFrame jointFrame(const RobotModel& model, int i);

/// motion(q) of a joint: the rotation by q about its axis, or the translation q·axis.
Eigen::Isometry3d jointMotion(const JointFrame& f, double q);

/// World (base) poses of the joint axes and link frames at configuration q (size dof).
struct ChainPoses {
    std::vector<Eigen::Isometry3d> link;       // link frame i in the base frame, i = 0..n−1
    std::vector<Eigen::Vector3d> axis_origin;  // a point on joint i's axis, base frame
    std::vector<Eigen::Vector3d> axis;         // unit direction of joint i's axis, base frame
    std::vector<bool> prismatic;               // joint i slides along its axis
    Eigen::Isometry3d tool;                    // tool frame in the base frame
    Eigen::Vector3d p_op;                      // operational point in the base frame
};

/// Poses of every link frame, joint axis and the tool at q. Throws std::invalid_argument when
/// q.size() != model.dof().
ChainPoses computeChainPoses(const RobotModel& model, const Eigen::VectorXd& q);

/// An upper bound on the distance of the operational point from the base origin, m: every
/// offset of the chain in line (|X_PJ| + |X_ML| per joint, a sliding joint's travel, the tool's).
/// Infinite when a sliding joint has no limit.
double chainReach(const RobotModel& model);

/// The unit axis of joint i expressed in link frame i (constant): X_MLᵀ·axis.
Eigen::Vector3d jointAxisInLink(const JointFrame& frame);

}  // namespace osclab
