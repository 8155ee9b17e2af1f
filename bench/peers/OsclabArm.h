#pragma once
// osclab's own computation in the peers' layout: the Simbody plant, realized at (q, q̇), and the
// fast operational-space path (OperationalSpace.h).

#include "model/OperationalSpace.h"
#include "model/Plant.h"
#include "peers/OpSpaceSet.h"

namespace osclab::peers {

/// The set's quantities from osclab's OpSpaceData, and back (a peer's numbers fed to osclab's
/// controllers).
inline void copy(const OpSpaceData& from, OpSpaceSet& to) {
    to.p_WT = from.p_WT;
    to.R_WT = from.R_WT;
    to.J = from.J;
    to.Jdot_qdot = from.Jdot_qdot;
    to.M = from.M;
    to.b = from.b;
    to.G = from.G;
    to.Lambda = from.Lambda;
    to.mu = from.mu;
    to.p = from.p;
}
inline void copy(const OpSpaceSet& from, OpSpaceData& to) {
    to.p_WT = from.p_WT;
    to.R_WT = from.R_WT;
    to.J = from.J;
    to.Jdot_qdot = from.Jdot_qdot;
    to.M = from.M;
    to.b = from.b;
    to.G = from.G;
    to.Lambda = from.Lambda;
    to.mu = from.mu;
    to.p = from.p;
}

class OsclabArm {
  public:
    explicit OsclabArm(const RobotModel& model)
        : plant_(model), data_(plant_), state_(plant_.makeState()) {}
    int dof() const { return plant_.dof(); }
    const Plant& plant() const { return plant_; }
    OpSpaceData& data() { return data_; }
    SimTK::State& state() { return state_; }

    /// Sets (q, q̇) and realizes to Velocity (what a caller outside the integrator pays).
    void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
        plant_.setJointState(state_, q, dq);
        plant_.system().realize(state_, SimTK::Stage::Velocity);
    }
    void compute(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, OpSpaceSet& out) {
        setState(q, dq);
        computeOperationalSpace(plant_, state_, data_);
        copy(data_, out);
    }

  private:
    Plant plant_;
    OpSpaceData data_;
    SimTK::State state_;
};

}  // namespace osclab::peers
