#include "model/OperationalSpace.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

namespace osclab {

using namespace SimTK;

OpSpaceData::OpSpaceData(int dof)
    : p_WT(Eigen::Vector3d::Zero()),
      R_WT(Eigen::Matrix3d::Identity()),
      J(Matrix6Xd::Zero(6, dof)),
      Jdot_qdot(Vector6d::Zero()),
      M(Eigen::MatrixXd::Zero(dof, dof)),
      b(Eigen::VectorXd::Zero(dof)),
      G(Eigen::VectorXd::Zero(dof)),
      Lambda_inv(Matrix6d::Zero()),
      Lambda(Matrix6d::Zero()),
      Jbar(Eigen::MatrixXd::Zero(dof, 6)),
      mu(Vector6d::Zero()),
      p(Vector6d::Zero()),
      M_llt(dof),
      Minv_Jt(Eigen::MatrixXd::Zero(dof, 6)),
      JF_sim(6, dof),
      M_sim(dof, dof),
      vec_sim(dof) {}

void requireStage(const State& state, Stage stage, const char* who) {
    if (state.getSystemStage() < stage) {
        throw std::logic_error(std::string(who) + ": state must be realized to " + stage.getName() +
                               ", it is at " + state.getSystemStage().getName());
    }
}

void computeKinematics(const Plant& plant, const State& state, OpSpaceData& data) {
    requireStage(state, Stage::Position, "computeKinematics");
    const MobilizedBody& body = plant.operationalBody();
    const Transform X_WT = body.getBodyTransform(state) * plant.operationalFrame();
    for (int r = 0; r < 3; ++r) {
        data.p_WT[r] = X_WT.p()[r];
        for (int c = 0; c < 3; ++c) data.R_WT(r, c) = X_WT.R()[r][c];
    }
    // Simbody's frame Jacobian: rows [ω; v] of frame T with origin at the station.
    plant.matter().calcFrameJacobian(state, body.getMobilizedBodyIndex(),
                                     plant.operationalFrame().p(), data.JF_sim);
    const int n = plant.dof();
    for (int c = 0; c < n; ++c) {
        for (int r = 0; r < 3; ++r) {
            data.J(r, c) = data.JF_sim(3 + r, c);
            data.J(3 + r, c) = data.JF_sim(r, c);
        }
    }
}

void computeJdotQdot(const Plant& plant, const State& state, OpSpaceData& data) {
    requireStage(state, Stage::Velocity, "computeJdotQdot");
    const MobilizedBody& body = plant.operationalBody();
    const SpatialVec bias = plant.matter().calcBiasForFrameJacobian(
        state, body.getMobilizedBodyIndex(), plant.operationalFrame().p());
    for (int r = 0; r < 3; ++r) {
        data.Jdot_qdot[r] = bias[1][r];
        data.Jdot_qdot[3 + r] = bias[0][r];
    }
}

void computeJointSpaceDynamics(const Plant& plant, const State& state, OpSpaceData& data) {
    requireStage(state, Stage::Velocity, "computeJointSpaceDynamics");
    const SimbodyMatterSubsystem& matter = plant.matter();
    const int n = plant.dof();

    matter.calcM(state, data.M_sim);
    for (int c = 0; c < n; ++c)
        for (int r = 0; r < n; ++r) data.M(r, c) = data.M_sim(r, c) + plant.M_add()(r, c);

    // b: inverse dynamics at q̈ = 0 with no applied force.
    matter.calcResidualForceIgnoringConstraints(state, Vector(), Vector_<SpatialVec>(), Vector(),
                                                data.vec_sim);
    for (int i = 0; i < n; ++i) data.b[i] = data.vec_sim[i];

    // G = −Jᵀ F_g: the gravity force m·g at each centre of mass as spatial forces at the body
    // origins, mapped to generalized forces by the system Jacobian transpose.
    const int nb = matter.getNumBodies();
    data.gravity_forces.resize(nb);
    const Vec3 g(plant.model().gravity.x(), plant.model().gravity.y(), plant.model().gravity.z());
    for (MobilizedBodyIndex ix(0); ix < nb; ++ix) {
        const MobilizedBody& mb = matter.getMobilizedBody(ix);
        const Real m = mb.getBodyMass(state);
        const Vec3 com_W = mb.getBodyRotation(state) * mb.getBodyMassCenterStation(state);
        data.gravity_forces[ix] = SpatialVec(com_W % (m * g), m * g);
    }
    matter.multiplyBySystemJacobianTranspose(state, data.gravity_forces, data.vec_sim);
    for (int i = 0; i < n; ++i) data.G[i] = -data.vec_sim[i];
}

void computeOperationalSpaceTerms(OpSpaceData& d) {
    d.M_llt.compute(d.M);
    d.Minv_Jt = d.M_llt.solve(d.J.transpose());
    d.Lambda_inv.noalias() = d.J * d.Minv_Jt;
    d.Lambda_inv_llt.compute(d.Lambda_inv);
    if (d.Lambda_inv_llt.info() == Eigen::Success) {
        d.Lambda = d.Lambda_inv_llt.solve(Matrix6d::Identity());
    } else {
        // Singular J: Λ⁻¹ is only semidefinite. Pseudo-inverse over its non-vanishing directions.
        const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(d.Lambda_inv);
        const double floor = 1e-12 * std::max(eig.eigenvalues().maxCoeff(), 1e-300);
        Vector6d inv = Vector6d::Zero();
        for (int i = 0; i < 6; ++i) {
            if (eig.eigenvalues()[i] > floor) inv[i] = 1.0 / eig.eigenvalues()[i];
        }
        d.Lambda = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
    }
    d.Jbar.noalias() = d.Minv_Jt * d.Lambda;
    d.mu.noalias() = d.Jbar.transpose() * d.b;
    d.mu.noalias() -= d.Lambda * d.Jdot_qdot;
    d.p.noalias() = d.Jbar.transpose() * d.G;
}

void computeOperationalSpace(const Plant& plant, const State& state, OpSpaceData& data) {
    computeKinematics(plant, state, data);
    computeJdotQdot(plant, state, data);
    computeJointSpaceDynamics(plant, state, data);
    computeOperationalSpaceTerms(data);
}

Eigen::VectorXd computeInverseDynamics(const Plant& plant, const State& state,
                                       const Eigen::VectorXd& ddq) {
    if (ddq.size() != plant.dof()) {
        throw std::invalid_argument("computeInverseDynamics: ddq has " +
                                    std::to_string(ddq.size()) + " entries, expected " +
                                    std::to_string(plant.dof()));
    }
    OpSpaceData data(plant.dof());
    computeJointSpaceDynamics(plant, state, data);
    return data.M * ddq + data.b + data.G;
}

}  // namespace osclab
