#include "model/OperationalSpace.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/Flatten.h"
#include "model/Kinematics.h"
#include "model/Singularity.h"
#include "model/Triangular.h"

namespace osclab {

using namespace SimTK;

namespace {

Eigen::Vector3d toEigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

Eigen::Matrix3d toEigen(const Rotation& R) {
    Eigen::Matrix3d out;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out(r, c) = R[r][c];
    return out;
}

// Tip pose and geometric Jacobian: column i = [z_i × (p_WT − o_i); z_i] (revolute), [z_i; 0]
// (prismatic).
void kinematicsFromGeometry(const Plant& plant, const State& state, OpSpaceData& d) {
    const Transform X_WT =
        plant.operationalBody().getBodyTransform(state) * plant.operationalFrame();
    d.p_WT = toEigen(X_WT.p());
    d.R_WT = toEigen(X_WT.R());
    for (int i = 0; i < plant.dof(); ++i) d.chain.jacobianColumn(i, d.p_WT, d.J.col(i));
}

// q̇ in joint order: each Pin has one mobility, in joint order, and the Weld none (Plant.cpp).
void readJointVelocities(const Plant& plant, const State& state, OpSpaceData& d) {
    const Vector& u = state.getU();
    for (int i = 0; i < plant.dof(); ++i) d.dq[i] = u[i];
}

void massMatrixFromGeometry(const Eigen::MatrixXd& M_add, OpSpaceData& d) {
    d.chain.computeMassMatrix(d.M);
    d.M += M_add;
}

}  // namespace

OpSpaceData::OpSpaceData(const Plant& plant) : OpSpaceData(plant.structure()) {}

OpSpaceData::OpSpaceData(const ChainStructure& arm)
    : p_WT(Eigen::Vector3d::Zero()),
      R_WT(Eigen::Matrix3d::Identity()),
      J(Matrix6Xd::Zero(6, arm.dof())),
      Jdot_qdot(Vector6d::Zero()),
      dq(Eigen::VectorXd::Zero(arm.dof())),
      M(Eigen::MatrixXd::Zero(arm.dof(), arm.dof())),
      b(Eigen::VectorXd::Zero(arm.dof())),
      G(Eigen::VectorXd::Zero(arm.dof())),
      Lambda_inv(Matrix6d::Zero()),
      Lambda(Matrix6d::Zero()),
      Jbar(Eigen::MatrixXd::Zero(arm.dof(), 6)),
      mu(Vector6d::Zero()),
      p(Vector6d::Zero()),
      chain(arm.dof(), static_cast<int>(arm.bodies().size())),
      M_llt(arm.dof()),
      nx6(Eigen::MatrixXd::Zero(arm.dof(), 6)) {
    for (int i = 0; i < arm.dof(); ++i) chain.prismatic[i] = arm.isPrismatic(i);
    const ChainPoses at_zero = computeChainPoses(arm.model(), Eigen::VectorXd::Zero(arm.dof()));
    named_singularities = hasNamedSingularities({at_zero.axis_origin, at_zero.axis});
}

void requireStage(const State& state, Stage stage, const char* who) {
    if (state.getSystemStage() < stage) {
        throw std::logic_error(std::string(who) + ": state must be realized to " + stage.getName() +
                               ", it is at " + state.getSystemStage().getName());
    }
}

// ---- fast path ---------------------------------------------------------------------------------

void computeKinematics(const Plant& plant, const State& state, OpSpaceData& d) {
    requireStage(state, Stage::Position, "computeKinematics");
    plant.readChainGeometry(state, d.chain);
    kinematicsFromGeometry(plant, state, d);
}

namespace {

// Geometry, tip pose, J, q̇, the velocity products and J̇q̇ of a state realized to Velocity.
void velocityKinematics(const Plant& plant, const State& state, OpSpaceData& d, const char* who) {
    requireStage(state, Stage::Velocity, who);
    plant.readChainGeometry(state, d.chain);
    kinematicsFromGeometry(plant, state, d);
    readJointVelocities(plant, state, d);
    d.chain.computeVelocityProducts(d.dq);
    d.Jdot_qdot = d.chain.tipBiasAcceleration(d.p_WT);
}

}  // namespace

void computeJdotQdot(const Plant& plant, const State& state, OpSpaceData& d) {
    velocityKinematics(plant, state, d, "computeJdotQdot");
}

void computeMassMatrix(const Plant& plant, const State& state, OpSpaceData& d) {
    requireStage(state, Stage::Position, "computeMassMatrix");
    plant.readChainGeometry(state, d.chain);
    d.chain.updateInertias();
    massMatrixFromGeometry(plant.M_add(), d);
}

void computeJointSpaceDynamics(const Plant& plant, const State& state, OpSpaceData& d) {
    requireStage(state, Stage::Velocity, "computeJointSpaceDynamics");
    plant.readChainGeometry(state, d.chain);
    d.chain.updateInertias();
    massMatrixFromGeometry(plant.M_add(), d);
    readJointVelocities(plant, state, d);
    d.chain.computeVelocityProducts(d.dq);
    d.chain.computeBias(d.b);
    d.chain.computeGravity(plant.model().gravity, d.G);
}

namespace {

// Fixed-size steps for arms of 6 and 7 joints (the PUMA, the Franka, the iiwa), around one
// Cholesky factor M = L Lᵀ:
//   X = L⁻¹ Jᵀ,  Λ⁻¹ = Xᵀ X,  J̄ = L⁻ᵀ X Λ,  μ = Λ (Xᵀ L⁻¹ b − J̇q̇),  p = Λ Xᵀ L⁻¹ G,
// the substitutions written out (Triangular.h: a column-by-column substitution's doubles).
using triangular::backSubstituteTransposed;
using triangular::forwardSubstitute;

// Λ from Λ⁻¹; the pseudo-inverse over its non-vanishing directions when J is singular (Λ⁻¹ only
// semidefinite).
void lambdaFromInverse(OpSpaceData& d) {
    Matrix6d L2 = d.Lambda_inv;  // its lower triangle becomes L₂ (Eigen::LLT's doubles)
    if (triangular::choleskyFactor(L2)) {
        // Λ = L₂⁻ᵀ L₂⁻¹ with Λ⁻¹ = L₂ L₂ᵀ.
        Matrix6d Linv = Matrix6d::Identity();
        forwardSubstitute(L2, Linv);
        d.Lambda.noalias() = Linv.transpose() * Linv;
        return;
    }
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(d.Lambda_inv);
    const double floor = 1e-12 * std::max(eig.eigenvalues().maxCoeff(), 1e-300);
    Vector6d inv = Vector6d::Zero();
    for (int i = 0; i < 6; ++i) {
        if (eig.eigenvalues()[i] > floor) inv[i] = 1.0 / eig.eigenvalues()[i];
    }
    d.Lambda = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

template <int N>
OSCLAB_FLATTEN void operationalSpaceTermsFixed(OpSpaceData& d) {
    using MatrixN = Eigen::Matrix<double, N, N>;
    using MatrixN6 = Eigen::Matrix<double, N, 6>;
    using VectorN = Eigen::Matrix<double, N, 1>;
    MatrixN L = d.M;                // its lower triangle becomes L (the substitutions read no more)
    triangular::choleskyFactor(L);  // Eigen::LLT's doubles (its partial factor, were M not SPD)
    MatrixN6 X = d.J.transpose();
    forwardSubstitute(L, X);
    d.Lambda_inv.noalias() = X.transpose() * X;
    lambdaFromInverse(d);
    Eigen::Matrix<double, N, 2> bG;  // L⁻¹ b and L⁻¹ G, side by side
    bG.col(0) = d.b;
    bG.col(1) = d.G;
    forwardSubstitute(L, bG);
    const VectorN Lb = bG.col(0), LG = bG.col(1);
    d.mu.noalias() = d.Lambda * (X.transpose() * Lb - d.Jdot_qdot);
    d.p.noalias() = d.Lambda * (X.transpose() * LG);
    MatrixN6 Jbar = X * d.Lambda;
    backSubstituteTransposed(L, Jbar);
    d.Jbar = Jbar;
}

}  // namespace

void computeOperationalSpaceTerms(OpSpaceData& d) {
    if (d.M.rows() == 6) {
        operationalSpaceTermsFixed<6>(d);
        return;
    }
    if (d.M.rows() == 7) {
        operationalSpaceTermsFixed<7>(d);
        return;
    }
    d.M_llt.compute(d.M);
    d.nx6 = d.J.transpose();
    d.M_llt.solveInPlace(d.nx6);  // M⁻¹ Jᵀ
    d.Lambda_inv.noalias() = d.J * d.nx6;
    lambdaFromInverse(d);
    d.Jbar.noalias() = d.nx6 * d.Lambda;
    d.mu.noalias() = d.Jbar.transpose() * d.b;
    d.mu.noalias() -= d.Lambda * d.Jdot_qdot;
    d.p.noalias() = d.Jbar.transpose() * d.G;
}

void computeOperationalSpace(const Plant& plant, const State& state, OpSpaceData& d) {
    velocityKinematics(plant, state, d, "computeOperationalSpace");
    d.chain.updateInertias();
    massMatrixFromGeometry(plant.M_add(), d);
    d.chain.computeBias(d.b);
    d.chain.computeGravity(plant.model().gravity, d.G);
    computeOperationalSpaceTerms(d);
}

namespace {

// X ← X · X_PJ · motion(q) · X_ML, on the rotation and translation directly (the servo's path):
// a turn about z, the usual URDF axis, as two columns; X_ML skipped when it is the identity.
void appendJointFrame(const JointFrame& f, double q, Eigen::Isometry3d& X) {
    X.translation() += X.linear() * f.X_PJ.translation();
    X.linear() = X.linear() * f.X_PJ.linear();
    if (f.type == JointType::Prismatic) {
        X.translation() += X.linear() * (q * f.axis);
    } else if (f.axis.x() == 0.0 && f.axis.y() == 0.0 && f.axis.z() == 1.0) {
        const double c = std::cos(q), s = std::sin(q);
        const Eigen::Vector3d x = X.linear().col(0), y = X.linear().col(1);
        X.linear().col(0) = c * x + s * y;
        X.linear().col(1) = c * y - s * x;
    } else {
        X.linear() = X.linear() * Eigen::AngleAxisd(q, f.axis).toRotationMatrix();
    }
    if (!f.X_ML.matrix().isIdentity(0.0)) {
        X.translation() += X.linear() * f.X_ML.translation();
        X.linear() = X.linear() * f.X_ML.linear();
    }
}

// The chain geometry, tip pose and J at q from the joint frames (or DH rows; the joint bodies'
// frames are the link frames), without Simbody; q of the chain's size.
OSCLAB_FLATTEN void placeChain(const ChainStructure& arm, const Eigen::VectorXd& q,
                               OpSpaceData& d) {
    const RobotModel& model = arm.model();
    const int n = arm.dof();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int i = 0; i < n; ++i) {
        const Joint& j = model.joints[static_cast<std::size_t>(i)];
        if (model.geometry == Geometry::Dh) {
            // dhTransform's doubles, bit for bit, written out (Kinematics.h; tested).
            X = X * dhTransformFast(model.convention, j.dh, arm.dhConstantsOf(i), q[i]);
        } else {
            appendJointFrame(j.frame, q[i], X);
        }
        arm.placeBody(static_cast<std::size_t>(i), X.linear(), X.translation(), d.chain);
    }
    const Eigen::Isometry3d X_WTool = X * Eigen::Isometry3d(model.tool.T_last_tool);
    if (arm.bodies().size() > static_cast<std::size_t>(n)) {  // the welded tool body
        arm.placeBody(static_cast<std::size_t>(n), X_WTool.linear(), X_WTool.translation(),
                      d.chain);
    }
    d.p_WT = X_WTool * model.tool.p_tool_op;
    d.R_WT = X_WTool.linear();
    for (int i = 0; i < n; ++i) d.chain.jacobianColumn(i, d.p_WT, d.J.col(i));
}

// The same, checking q's size first (naming `who`): the check and its message stay out of the
// inlined arithmetic.
void geometryFromJointState(const ChainStructure& arm, const Eigen::VectorXd& q, OpSpaceData& d,
                            const char* who) {
    const int n = arm.dof();
    if (q.size() != n) {
        throw std::invalid_argument(std::string(who) + ": expected q of size " + std::to_string(n) +
                                    ", got " + std::to_string(q.size()));
    }
    placeChain(arm, q, d);
}

}  // namespace

void computeKinematics(const ChainStructure& arm, const Eigen::VectorXd& q, OpSpaceData& d) {
    geometryFromJointState(arm, q, d, "computeKinematics");
}

void computeMassMatrix(const ChainStructure& arm, const Eigen::VectorXd& q, OpSpaceData& d) {
    geometryFromJointState(arm, q, d, "computeMassMatrix");
    d.chain.updateInertias();
    massMatrixFromGeometry(arm.M_add(), d);
}

namespace {

// Geometry, J, M, b and G (and the velocity products) from (q, q̇).
void jointSpaceFromJointState(const ChainStructure& arm, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& dq, OpSpaceData& d, const char* who) {
    if (dq.size() != arm.dof()) {
        throw std::invalid_argument(std::string(who) + ": expected dq of size " +
                                    std::to_string(arm.dof()) + ", got " +
                                    std::to_string(dq.size()));
    }
    geometryFromJointState(arm, q, d, who);
    d.dq = dq;
    d.chain.updateInertias();
    massMatrixFromGeometry(arm.M_add(), d);
    d.chain.computeVelocityProducts(d.dq);
    d.chain.computeBias(d.b);
    d.chain.computeGravity(arm.model().gravity, d.G);
}

}  // namespace

void computeJointSpaceDynamics(const ChainStructure& arm, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& dq, OpSpaceData& d) {
    jointSpaceFromJointState(arm, q, dq, d, "computeJointSpaceDynamics");
}

void computeOperationalSpace(const ChainStructure& arm, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& dq, OpSpaceData& d) {
    jointSpaceFromJointState(arm, q, dq, d, "computeOperationalSpace");
    completeOperationalSpace(d);
}

void completeOperationalSpace(OpSpaceData& d) {
    d.Jdot_qdot = d.chain.tipBiasAcceleration(d.p_WT);  // reads the velocity products only
    computeOperationalSpaceTerms(d);
}

// The (q, q̇) path with a plant at hand: its structure.
void computeOperationalSpace(const Plant& plant, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& dq, OpSpaceData& d) {
    computeOperationalSpace(plant.structure(), q, dq, d);
}
void computeKinematics(const Plant& plant, const Eigen::VectorXd& q, OpSpaceData& d) {
    computeKinematics(plant.structure(), q, d);
}
void computeMassMatrix(const Plant& plant, const Eigen::VectorXd& q, OpSpaceData& d) {
    computeMassMatrix(plant.structure(), q, d);
}
void computeJointSpaceDynamics(const Plant& plant, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& dq, OpSpaceData& d) {
    computeJointSpaceDynamics(plant.structure(), q, dq, d);
}

// ---- Simbody operators
// ---------------------------------------------------------------------------

void computeKinematicsWithOperators(const Plant& plant, const State& state, OpSpaceData& d) {
    requireStage(state, Stage::Position, "computeKinematicsWithOperators");
    const MobilizedBody& body = plant.operationalBody();
    const Transform X_WT = body.getBodyTransform(state) * plant.operationalFrame();
    d.p_WT = toEigen(X_WT.p());
    d.R_WT = toEigen(X_WT.R());
    // Simbody's frame Jacobian: rows [ω; v] of frame T with origin at the station.
    Matrix JF_sim(6, plant.dof());  // the reference path: its own scratch
    plant.matter().calcFrameJacobian(state, body.getMobilizedBodyIndex(),
                                     plant.operationalFrame().p(), JF_sim);
    for (int c = 0; c < plant.dof(); ++c) {
        for (int r = 0; r < 3; ++r) {
            d.J(r, c) = JF_sim(3 + r, c);
            d.J(3 + r, c) = JF_sim(r, c);
        }
    }
}

void computeJdotQdotWithOperators(const Plant& plant, const State& state, OpSpaceData& d) {
    requireStage(state, Stage::Velocity, "computeJdotQdotWithOperators");
    const MobilizedBody& body = plant.operationalBody();
    // Simbody's cached Coriolis acceleration of the body, shifted to T: [α; a] → [a; α].
    const SpatialVec bias = plant.matter().calcBiasForFrameJacobian(
        state, body.getMobilizedBodyIndex(), plant.operationalFrame().p());
    for (int r = 0; r < 3; ++r) {
        d.Jdot_qdot[r] = bias[1][r];
        d.Jdot_qdot[3 + r] = bias[0][r];
    }
}

void computeJointSpaceDynamicsWithOperators(const Plant& plant, const State& state,
                                            OpSpaceData& d) {
    requireStage(state, Stage::Velocity, "computeJointSpaceDynamicsWithOperators");
    const SimbodyMatterSubsystem& matter = plant.matter();
    const int n = plant.dof();

    Matrix M_sim(n, n);  // the reference path: its own scratch
    Vector vec_sim(n);
    Vector_<SpatialVec> gravity_forces;
    matter.calcM(state, M_sim);
    for (int c = 0; c < n; ++c)
        for (int r = 0; r < n; ++r) d.M(r, c) = M_sim(r, c) + plant.M_add()(r, c);

    // b: inverse dynamics at q̈ = 0 with no applied force.
    matter.calcResidualForceIgnoringConstraints(state, Vector(), Vector_<SpatialVec>(), Vector(),
                                                vec_sim);
    for (int i = 0; i < n; ++i) d.b[i] = vec_sim[i];

    // G = −Jᵀ F_g: m·g at each centre of mass as spatial forces at the body origins, mapped to
    // generalized forces by the system Jacobian transpose.
    const int nb = matter.getNumBodies();
    gravity_forces.resize(nb);
    const Vec3 g(plant.model().gravity.x(), plant.model().gravity.y(), plant.model().gravity.z());
    for (MobilizedBodyIndex ix(0); ix < nb; ++ix) {
        const MobilizedBody& mb = matter.getMobilizedBody(ix);
        const Real m = mb.getBodyMass(state);
        const Vec3 com_W = mb.getBodyRotation(state) * mb.getBodyMassCenterStation(state);
        gravity_forces[ix] = SpatialVec(com_W % (m * g), m * g);
    }
    matter.multiplyBySystemJacobianTranspose(state, gravity_forces, vec_sim);
    for (int i = 0; i < n; ++i) d.G[i] = -vec_sim[i];
}

void computeOperationalSpaceWithOperators(const Plant& plant, const State& state, OpSpaceData& d) {
    computeKinematicsWithOperators(plant, state, d);
    computeJdotQdotWithOperators(plant, state, d);
    computeJointSpaceDynamicsWithOperators(plant, state, d);
    computeOperationalSpaceTerms(d);
}

double lambdaCondition(const OpSpaceData& d) {
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(d.Lambda, Eigen::EigenvaluesOnly);
    const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(5);
    return lo > 1e-12 * hi ? hi / lo : std::numeric_limits<double>::infinity();
}

Eigen::VectorXd computeInverseDynamics(const Plant& plant, const State& state,
                                       const Eigen::VectorXd& ddq) {
    if (ddq.size() != plant.dof()) {
        throw std::invalid_argument("computeInverseDynamics: ddq has " +
                                    std::to_string(ddq.size()) + " entries, expected " +
                                    std::to_string(plant.dof()));
    }
    OpSpaceData data(plant);
    computeJointSpaceDynamics(plant, state, data);
    return data.M * ddq + data.b + data.G;
}

}  // namespace osclab
