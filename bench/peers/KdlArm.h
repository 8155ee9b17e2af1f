#pragma once
// Orocos KDL on the same arm: a KDL::Chain built from the model's joint frames (a KDL joint on
// each axis line, revolute or prismatic), raw link inertias (KDL
// does not require them to be physically realizable), the tool and the operational point as
// fixed segments; ChainJntToJacSolver, ChainJntToJacDotSolver, ChainDynParam, and the reflected
// motor inertia added to M's diagonal.

#include <memory>

#include "peers/OpSpaceSet.h"

namespace osclab::peers {

class KdlArm {
  public:
    explicit KdlArm(const RobotModel& model);
    ~KdlArm();
    int dof() const { return n_; }
    /// Pose and J only.
    void poseAndJacobian(const Eigen::VectorXd& q, OpSpaceSet& out);
    /// M only (with motor inertia).
    void massMatrix(const Eigen::VectorXd& q, OpSpaceSet& out);
    /// The full set at (q, q̇).
    void compute(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, OpSpaceSet& out);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int n_;
};

}  // namespace osclab::peers
