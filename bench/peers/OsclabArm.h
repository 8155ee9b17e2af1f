#pragma once
// osclab's own computation in the peers' layout: the Simbody plant, realized at (q, q̇), and the
// fast operational-space path (OperationalSpace.h).

#include "model/OperationalSpace.h"
#include "model/Plant.h"
#include "peers/OpSpaceSet.h"

namespace osclab::peers {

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
        out.p_WT = data_.p_WT;
        out.R_WT = data_.R_WT;
        out.J = data_.J;
        out.Jdot_qdot = data_.Jdot_qdot;
        out.M = data_.M;
        out.b = data_.b;
        out.G = data_.G;
        out.Lambda = data_.Lambda;
        out.mu = data_.mu;
        out.p = data_.p;
    }

  private:
    Plant plant_;
    OpSpaceData data_;
    SimTK::State state_;
};

}  // namespace osclab::peers
