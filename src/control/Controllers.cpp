#include "control/Controllers.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <stdexcept>

#include "control/JointLaws.h"
#include "control/PoseLaws.h"
#include "control/UserControllers.h"

namespace osclab {

using Eigen::VectorXd;

std::string contactPhaseName(ContactPhase phase) {
    switch (phase) {
        case ContactPhase::None:
            return "none";
        case ContactPhase::Approach:
            return "approach";
        case ContactPhase::Contact:
            return "contact";
        case ContactPhase::Release:
            return "release";
    }
    return "?";
}

std::string modeName(ControlMode mode) {
    switch (mode) {
        case ControlMode::Float:
            return "float";
        case ControlMode::NJHold:
            return "njhold";
        case ControlMode::JHold:
            return "jhold";
        case ControlMode::NJGoto:
            return "njgoto";
        case ControlMode::JGoto:
            return "jgoto";
        case ControlMode::NJTrack:
            return "njtrack";
        case ControlMode::JTrack:
            return "jtrack";
        case ControlMode::NHold:
            return "nhold";
        case ControlMode::Hold:
            return "hold";
        case ControlMode::NGoto:
            return "ngoto";
        case ControlMode::Goto:
            return "goto";
        case ControlMode::NTrack:
            return "ntrack";
        case ControlMode::Track:
            return "track";
        case ControlMode::User:
            return "user";
    }
    return "?";
}

bool isDynamic(ControlMode m) {
    return m == ControlMode::JHold || m == ControlMode::JGoto || m == ControlMode::JTrack ||
           m == ControlMode::Hold || m == ControlMode::Goto || m == ControlMode::Track;
}

bool isOperational(ControlMode m) {
    return m == ControlMode::NHold || m == ControlMode::Hold || m == ControlMode::NGoto ||
           m == ControlMode::Goto || m == ControlMode::NTrack || m == ControlMode::Track;
}

namespace {

// Γ = Jᵀ(Λ F + μ + p), and Γ = Jᵀ F + G, into tau.
void dynamicLaw(const OpSpaceData& d, const Vector6d& F, VectorXd& tau) {
    const Vector6d f = d.Lambda * F + d.mu + d.p;
    tau.noalias() = d.J.transpose() * f;
}
void nonDynamicLaw(const OpSpaceData& d, const Vector6d& F, VectorXd& tau) {
    tau.noalias() = d.J.transpose() * F;
    tau += d.G;
}

}  // namespace

void LabFallbackPolicy::torque(const ControlInput& in, const Vector6d& F, bool& fallback,
                               VectorXd& tau) const {
    fallback = in.singularity.singular();
    if (fallback) {
        nonDynamicLaw(in.model, F, tau);
    } else {
        dynamicLaw(in.model, F, tau);
    }
}

void NoFallbackPolicy::torque(const ControlInput& in, const Vector6d& F, bool& fallback,
                              VectorXd& tau) const {
    fallback = false;
    dynamicLaw(in.model, F, tau);
}

void DampedLambdaPolicy::torque(const ControlInput& in, const Vector6d& F, bool& fallback,
                                VectorXd& tau) const {
    const OpSpaceData& d = in.model;
    const double s = in.singularity.sigma_min;
    fallback = s < sigma0_;
    if (!fallback) {
        dynamicLaw(d, F, tau);
        return;
    }
    const double ratio = s / sigma0_;
    const double eps2 = epsilon2_max_ * (1.0 - ratio * ratio);
    const Matrix6d Lambda_d = (d.Lambda_inv + eps2 * Matrix6d::Identity()).inverse();
    // b and G compensated in joint space: for a square J, Jᵀ μ = b − JᵀΛJ̇q̇ and Jᵀ p = G, so
    // this is the dynamic law exactly at ε = 0, and under damping the arm still holds a pose
    // without a steady-state error (Λ_d scales only the task force).
    const Vector6d f = Lambda_d * (F - d.Jdot_qdot);
    tau.noalias() = d.J.transpose() * f;
    tau += d.b;
    tau += d.G;
}

std::string taskSpaceName(TaskSpace task) {
    switch (task) {
        case TaskSpace::Pose:
            return "pose";
        case TaskSpace::Position:
            return "position";
        case TaskSpace::Hierarchy:
            return "hierarchy";
    }
    return "?";
}

TaskSpace parseTaskSpace(const std::string& name) {
    if (name == "pose") return TaskSpace::Pose;
    if (name == "position") return TaskSpace::Position;
    if (name == "hierarchy") return TaskSpace::Hierarchy;
    throw std::invalid_argument("'" + name + "' is not a task (pose, position or hierarchy)");
}

int taskRows(const ControlParameters& p, int n) {
    switch (p.task) {
        case TaskSpace::Pose:
            return 6;
        case TaskSpace::Position:
            return 3;
        case TaskSpace::Hierarchy:
            return TaskHierarchy(p.hierarchy, p.posture).firstRows(n);
    }
    return 6;
}

TaskJacobian taskJacobian(const ControlParameters& p) {
    if (p.task == TaskSpace::Position) return TaskJacobian::Position;
    if (p.task == TaskSpace::Hierarchy && !p.hierarchy.empty()) {
        if (p.hierarchy.front() == "position") return TaskJacobian::Position;
        if (p.hierarchy.front() == "orientation") return TaskJacobian::Orientation;
    }
    return TaskJacobian::Pose;
}

void computePositionTaskModel(const OpSpaceData& d, PositionTaskModel& t) {
    const auto Jp = d.J.topRows<3>();
    t.llt.compute(d.M);
    t.X = Jp.transpose();
    t.llt.solveInPlace(t.X);
    const Eigen::Matrix3d Lambda_inv = Jp * t.X;
    const Eigen::LLT<Eigen::Matrix3d> inv(Lambda_inv);
    if (inv.info() == Eigen::Success) {
        t.Lambda = inv.solve(Eigen::Matrix3d::Identity());
    } else {  // a singular position Jacobian: the pseudo-inverse over what is left
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Lambda_inv);
        const double floor = 1e-12 * std::max(eig.eigenvalues().maxCoeff(), 1e-300);
        Eigen::Vector3d w = Eigen::Vector3d::Zero();
        for (int i = 0; i < 3; ++i)
            if (eig.eigenvalues()[i] > floor) w[i] = 1.0 / eig.eigenvalues()[i];
        t.Lambda = eig.eigenvectors() * w.asDiagonal() * eig.eigenvectors().transpose();
    }
    t.Jbar.noalias() = t.X * t.Lambda;
    t.mu.noalias() = t.Jbar.transpose() * d.b;
    t.mu.noalias() -= t.Lambda * d.Jdot_qdot.head<3>();
    t.p.noalias() = t.Jbar.transpose() * d.G;
}

NullSpaceForm nullSpaceForm(ControlMode mode, bool fallback) {
    if (!isDynamic(mode)) return NullSpaceForm::Plain;
    return fallback ? NullSpaceForm::Scaled : NullSpaceForm::Dynamic;
}

OperationalVector currentPose(Representation rep, const OpSpaceData& model,
                              const OrientationParams* reference) {
    const OrientationParams theta = toParameters(rep, model.R_WT, reference);
    OperationalVector x(3 + theta.size());
    x.head<3>() = model.p_WT;
    x.tail(theta.size()) = theta;
    return x;
}

namespace {

class FloatController : public Controller {
  public:
    explicit FloatController(int n) : n_(n) {}
    ControlMode mode() const override { return ControlMode::Float; }
    void command(const ControlInput&, ControllerWorkspace&, Command& out) const override {
        out.tau.setZero(n_);
        out.fallback = false;
    }
    DesiredState desired(double) const override { return {}; }

  private:
    int n_;
};

// Operational space: a law written on the public interface (PoseLaws.h) run as the built-in
// mode. Under the lab's task (the pose task, the assignment's non-dynamic law, no null space) the
// law computes Γ itself; under osclab's task options the torques are composed here from the law's
// F: the position task, the hierarchy, matched stiffness, the posture task below the pose task.
class OperationalController : public Controller {
  public:
    OperationalController(ControlMode mode, std::unique_ptr<const OperationalLaw> law,
                          const ControlParameters& p,
                          std::shared_ptr<const OpDynamicsPolicy> policy)
        : mode_(mode),
          law_(std::move(law)),
          params_(p),
          public_(publicParameters(p)),
          policy_(std::move(policy)),
          labs_task_(p.task == TaskSpace::Pose && p.stiffness_scale == Matrix6d::Identity()) {
        if (isDynamic(mode) && !policy_) {
            throw std::invalid_argument("the dynamic mode " + modeName(mode) +
                                        " expects an OpDynamics policy, got null");
        }
        if (p.task == TaskSpace::Hierarchy)
            hierarchy_ = std::make_shared<const TaskHierarchy>(p.hierarchy, p.posture);
    }
    ControlMode mode() const override { return mode_; }

    void command(const ControlInput& in, ControllerWorkspace& ws, Command& out) const override {
        const ControllerInputView view = viewOf(in);
        const int n = static_cast<int>(in.q.size());
        ws.force = law_->force(view);
        ws.has_force = true;
        if (labs_task_ && n <= 6) {  // the lab's law as it is written on the interface
            ControllerOutput& o = ws.user;
            if (o.tau.size() != n) o.tau.resize(n);
            law_->applyForce(view, ws.force, o);
            out.tau = o.tau;
            out.fallback = o.fallback;
            return;
        }
        compose(in, ws.force, ws, out);
    }
    NullSpaceTerms nullSpaceTerms(const ControlInput& in) const override {
        if (labs_task_ && in.q.size() <= 6) return {};
        ControllerWorkspace ws;
        Command out;
        return compose(in, law_->force(viewOf(in)), ws, out);
    }
    bool operationalForce(const ControlInput& in, Vector6d& F) const override {
        F = law_->force(viewOf(in));
        return true;
    }
    DesiredState desired(double t) const override {
        DesiredMotion m;
        law_->desired(t, m);
        return desiredState(m);
    }
    // Only the pose task's OpDynamics policy reads the report (the position task and the
    // hierarchy compute their own terms).
    bool readsSingularity() const override {
        return isDynamic(mode_) && params_.task == TaskSpace::Pose;
    }
    bool readsSigmaMin() const override { return readsSingularity() && policy_->readsSigmaMin(); }

  private:
    // The input through the public interface, reading the report the servo computed for it.
    ControllerInputView viewOf(const ControlInput& in) const {
        using Given = ControllerInputView::Given;
        const Given given =
            !readsSingularity() ? Given::None : (readsSigmaMin() ? Given::Full : Given::Flags);
        return ControllerInputView(in, public_, policy_.get(), given);
    }

    NullSpaceTerms compose(const ControlInput& in, const Vector6d& F, ControllerWorkspace& ws,
                           Command& out) const {
        out.fallback = false;
        const int n = static_cast<int>(in.q.size());
        if (params_.task == TaskSpace::Position) return positionCommand(in, F.head<3>(), ws, out);
        if (hierarchy_) {
            const OpSpaceData& d = in.model;
            const HierarchyInput h{d.M, d.b, d.G, in.q, d.dq, d.J, d.Jdot_qdot, F};
            return hierarchy_
                ->torque(params_.null_space, isDynamic(mode_), h, ws.hierarchy, out.tau)
                .null_space;
        }
        if (!isDynamic(mode_)) {
            nonDynamicLaw(in.model, params_.stiffness_scale * F, out.tau);
        } else {
            policy_->torque(in, F, out.fallback, out.tau);
        }
        // A redundant arm: the posture task in the null space of the 6 task coordinates. (With
        // n = 6 the null space is empty away from singularities: nothing is added.)
        if (n <= 6) return {};
        if (ws.null_space.a.size() != n) ws.null_space = NullSpaceScratch(n);
        return addNullSpaceTorque(params_.null_space, params_.posture,
                                  nullSpaceForm(mode_, out.fallback), in.model.J, in.model.Jbar,
                                  in.model, in.q, ws.null_space, out.tau);
    }

    // The position task: Γ = J_pᵀ(Λ_p F_p + μ_p + p_p) (dynamic) or J_pᵀ F_p + G, and the posture
    // task in its (n − 3)-dimensional null space. The OpDynamics policy is for pose tasks.
    NullSpaceTerms positionCommand(const ControlInput& in, const Eigen::Vector3d& Fp,
                                   ControllerWorkspace& ws, Command& out) const {
        const OpSpaceData& d = in.model;
        const int n = static_cast<int>(in.q.size());
        PositionTaskModel& position = ws.position;
        if (position.X.rows() != n) position = PositionTaskModel(n);
        if (ws.null_space.a.size() != n) ws.null_space = NullSpaceScratch(n);
        computePositionTaskModel(d, position);
        const auto Jp = d.J.topRows<3>();
        if (isDynamic(mode_)) {
            const Eigen::Vector3d f = position.Lambda * Fp + position.mu + position.p;
            out.tau.noalias() = Jp.transpose() * f;
        } else {
            out.tau.noalias() = Jp.transpose() * Fp;
            out.tau += d.G;
        }
        return addNullSpaceTorque(params_.null_space, params_.posture, nullSpaceForm(mode_, false),
                                  Jp, position.Jbar, d, in.q, ws.null_space, out.tau);
    }

    ControlMode mode_;
    std::unique_ptr<const OperationalLaw> law_;
    ControlParameters params_;
    ControllerParameters public_;                     // the law's view's parameters
    std::shared_ptr<const OpDynamicsPolicy> policy_;  // shared with the driver, which may swap it
    std::shared_ptr<const TaskHierarchy> hierarchy_;  // TaskSpace::Hierarchy only
    bool labs_task_;  // the pose task with the assignment's non-dynamic law
};

}  // namespace

std::unique_ptr<Controller> makeFloat(int dof) { return std::make_unique<FloatController>(dof); }

// The joint laws: written on the public interface (control/JointLaws.h), run as built-ins.
std::unique_ptr<Controller> makeJointHold(const VectorXd& q, bool dynamic,
                                          const ControlParameters& p) {
    return makeBuiltInController(dynamic ? ControlMode::JHold : ControlMode::NJHold,
                                 std::make_unique<JointHoldLaw>(q, dynamic, p.joint_gains),
                                 publicParameters(p), nullptr);
}

std::unique_ptr<Controller> makeJointGoto(const VectorXd& q, bool dynamic,
                                          const ControlParameters& p) {
    return makeBuiltInController(dynamic ? ControlMode::JGoto : ControlMode::NJGoto,
                                 std::make_unique<JointGotoLaw>(q, dynamic, p.joint_gains, p.dqmax),
                                 publicParameters(p), nullptr);
}

std::unique_ptr<Controller> makeJointTrack(const JointSpline& s, bool dynamic,
                                           const ControlParameters& p) {
    return makeBuiltInController(
        dynamic ? ControlMode::JTrack : ControlMode::NJTrack,
        std::make_unique<JointTrackLaw>(s, dynamic, p.joint_gains, p.feedforward),
        publicParameters(p), nullptr);
}

// The operational laws: written on the public interface (control/PoseLaws.h), run as built-ins.
std::unique_ptr<Controller> makeOperationalHold(const OperationalVector& x, bool dynamic,
                                                const ControlParameters& p,
                                                std::shared_ptr<const OpDynamicsPolicy> policy) {
    return std::make_unique<OperationalController>(
        dynamic ? ControlMode::Hold : ControlMode::NHold,
        std::make_unique<OperationalHoldLaw>(x, dynamic, p.representation, p.operational_gains), p,
        std::move(policy));
}

std::unique_ptr<Controller> makeOperationalGoto(const OperationalVector& x, bool dynamic,
                                                const ControlParameters& p,
                                                std::shared_ptr<const OpDynamicsPolicy> policy) {
    return std::make_unique<OperationalController>(
        dynamic ? ControlMode::Goto : ControlMode::NGoto,
        std::make_unique<OperationalGotoLaw>(x, dynamic, p.representation, p.operational_gains,
                                             p.limits.vmax, p.limits.wmax),
        p, std::move(policy));
}

std::unique_ptr<Controller> makeOperationalTrack(const OperationalSpline& s, bool dynamic,
                                                 const ControlParameters& p,
                                                 std::shared_ptr<const OpDynamicsPolicy> policy) {
    if (s.representation() != p.representation) {
        throw std::invalid_argument(
            "track: the spline's representation (" + representationName(s.representation()) +
            ") is not the controller's (" + representationName(p.representation) + ")");
    }
    return std::make_unique<OperationalController>(
        dynamic ? ControlMode::Track : ControlMode::NTrack,
        std::make_unique<OperationalTrackLaw>(s, dynamic, p.operational_gains, p.feedforward), p,
        std::move(policy));
}

}  // namespace osclab
