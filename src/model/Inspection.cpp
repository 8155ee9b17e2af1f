#include "model/Inspection.h"

#include <Eigen/Geometry>

namespace osclab {

Inspection inspect(const Plant& plant, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                   const Eigen::VectorXd& ddq, double sbound) {
    SimTK::State state = plant.makeState();
    plant.setJointState(state, q, dq);
    plant.system().realize(state, SimTK::Stage::Velocity);
    OpSpaceData d(plant);
    computeOperationalSpace(plant, state, d);

    Inspection r;
    r.singularity = computeSingularities(d, sbound);
    r.position = d.p_WT;
    r.rotation = d.R_WT;
    Eigen::Quaterniond quat(d.R_WT);
    if (quat.w() < 0) quat.coeffs() *= -1.0;
    r.quaternion = Eigen::Vector4d(quat.w(), quat.x(), quat.y(), quat.z());
    r.J = d.J;
    r.Jdot_qdot = d.Jdot_qdot;
    r.M = d.M;
    r.G = d.G;
    r.b = d.b;
    r.tau = d.M * ddq + d.b + d.G;
    r.friction = plant.frictionTorque(dq);
    r.Lambda = d.Lambda;
    r.mu = d.mu;
    r.p = d.p;
    return r;
}

}  // namespace osclab
