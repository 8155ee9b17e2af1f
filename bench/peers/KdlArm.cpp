#include "peers/KdlArm.h"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "model/Kinematics.h"

namespace osclab::peers {

namespace {

KDL::Frame toFrame(const Eigen::Matrix4d& T) {
    return KDL::Frame(KDL::Rotation(T(0, 0), T(0, 1), T(0, 2), T(1, 0), T(1, 1), T(1, 2), T(2, 0),
                                    T(2, 1), T(2, 2)),
                      KDL::Vector(T(0, 3), T(1, 3), T(2, 3)));
}

KDL::RigidBodyInertia toInertia(const osclab::MassProperties& mp) {
    const Eigen::Matrix3d& I = mp.inertia_com;
    return KDL::RigidBodyInertia(
        mp.mass, KDL::Vector(mp.com.x(), mp.com.y(), mp.com.z()),
        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}

}  // namespace

struct KdlArm::Impl {
    KDL::Chain chain;
    std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
    std::unique_ptr<KDL::ChainJntToJacSolver> jac;
    std::unique_ptr<KDL::ChainJntToJacDotSolver> jacdot;
    std::unique_ptr<KDL::ChainDynParam> dyn;
    KDL::JntArray q, dq;
    KDL::JntArrayVel qv;
    KDL::Jacobian J;
    KDL::Twist jdqd;
    KDL::JntSpaceInertiaMatrix M;
    KDL::JntArray C, G;
    KDL::Frame pose;
    Eigen::VectorXd motor;
};

KdlArm::KdlArm(const RobotModel& model) : impl_(std::make_unique<Impl>()), n_(model.dof()) {
    Impl& k = *impl_;
    for (int i = 0; i < n_; ++i) {
        // Link i = link i−1 · X_PJ · motion(q) · X_ML: a KDL joint on the axis line through X_PJ's
        // origin (in the parent's frame), then the segment's tip X_PJ · X_ML.
        const JointFrame f = jointFrame(model, i);
        const Eigen::Vector3d origin = f.X_PJ.translation(), axis = f.X_PJ.linear() * f.axis;
        const KDL::Joint joint(
            "j" + std::to_string(i), KDL::Vector(origin.x(), origin.y(), origin.z()),
            KDL::Vector(axis.x(), axis.y(), axis.z()),
            f.type == JointType::Prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
        k.chain.addSegment(KDL::Segment(joint, toFrame((f.X_PJ * f.X_ML).matrix()),
                                        toInertia(model.joints[static_cast<std::size_t>(i)].link)));
    }
    const Tool& tool = model.tool;
    k.chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::Fixed), toFrame(tool.T_last_tool),
                     tool.has_body ? toInertia(tool.body) : KDL::RigidBodyInertia::Zero()));
    const Eigen::Vector3d& op = tool.p_tool_op;
    k.chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed),
                                    KDL::Frame(KDL::Vector(op.x(), op.y(), op.z()))));
    const Eigen::Vector3d& g = model.gravity;
    k.fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(k.chain);
    k.jac = std::make_unique<KDL::ChainJntToJacSolver>(k.chain);
    k.jacdot = std::make_unique<KDL::ChainJntToJacDotSolver>(k.chain);
    k.dyn = std::make_unique<KDL::ChainDynParam>(k.chain, KDL::Vector(g.x(), g.y(), g.z()));
    k.q.resize(static_cast<unsigned>(n_));
    k.dq.resize(static_cast<unsigned>(n_));
    k.qv.resize(static_cast<unsigned>(n_));
    k.J.resize(static_cast<unsigned>(n_));
    k.M.resize(static_cast<unsigned>(n_));
    k.C.resize(static_cast<unsigned>(n_));
    k.G.resize(static_cast<unsigned>(n_));
    k.motor.resize(n_);
    for (int i = 0; i < n_; ++i)
        k.motor[i] = model.joints[static_cast<std::size_t>(i)].motor_inertia;
}

KdlArm::~KdlArm() = default;

void KdlArm::poseAndJacobian(const Eigen::VectorXd& q, OpSpaceSet& out) {
    Impl& k = *impl_;
    k.q.data = q;
    k.fk->JntToCart(k.q, k.pose);
    k.jac->JntToJac(k.q, k.J);
    for (int r = 0; r < 3; ++r) {
        out.p_WT[r] = k.pose.p(r);
        for (int c = 0; c < 3; ++c) out.R_WT(r, c) = k.pose.M(r, c);
    }
    out.J = k.J.data;  // KDL's rows: (v; ω), the reference point at the chain's end
}

void KdlArm::massMatrix(const Eigen::VectorXd& q, OpSpaceSet& out) {
    Impl& k = *impl_;
    k.q.data = q;
    k.dyn->JntToMass(k.q, k.M);
    out.M = k.M.data;
    out.M.diagonal() += k.motor;
}

void KdlArm::compute(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, OpSpaceSet& out) {
    Impl& k = *impl_;
    poseAndJacobian(q, out);
    k.qv.q.data = q;
    k.qv.qdot.data = dq;
    k.dq.data = dq;
    k.jacdot->JntToJacDot(k.qv, k.jdqd);
    for (int r = 0; r < 3; ++r) {
        out.Jdot_qdot[r] = k.jdqd.vel(r);
        out.Jdot_qdot[3 + r] = k.jdqd.rot(r);
    }
    k.dyn->JntToMass(k.q, k.M);
    out.M = k.M.data;
    out.M.diagonal() += k.motor;
    k.dyn->JntToCoriolis(k.q, k.dq, k.C);
    k.dyn->JntToGravity(k.q, k.G);
    out.b = k.C.data;
    out.G = k.G.data;  // the torques balancing gravity, as osclab's G
    out.completeOperationalSpace();
}

}  // namespace osclab::peers
