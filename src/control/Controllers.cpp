#include "control/Controllers.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <stdexcept>

#include "control/JointLaws.h"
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

void checkPoseSize(const char* who, const OperationalVector& x, Representation rep) {
    if (x.size() != 3 + parameterCount(rep)) {
        throw std::invalid_argument(std::string(who) + ": a " + representationName(rep) +
                                    " pose has " + std::to_string(3 + parameterCount(rep)) +
                                    " entries, got " + std::to_string(x.size()));
    }
}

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

// Operational space: F from the mode's law, then Γ = Jᵀ F + G or OpDynamics(F).
class OperationalController : public Controller {
  public:
    OperationalController(ControlMode mode, const ControlParameters& p,
                          std::shared_ptr<const OpDynamicsPolicy> policy)
        : mode_(mode), params_(p), policy_(std::move(policy)) {
        if (isDynamic(mode) && !policy_) {
            throw std::invalid_argument("the dynamic mode " + modeName(mode) +
                                        " expects an OpDynamics policy, got null");
        }
        if (p.task == TaskSpace::Hierarchy)
            hierarchy_ = std::make_shared<const TaskHierarchy>(p.hierarchy, p.posture);
    }
    ControlMode mode() const override { return mode_; }

    void command(const ControlInput& in, ControllerWorkspace& ws, Command& out) const override {
        apply(in, ws, out);
    }
    NullSpaceTerms nullSpaceTerms(const ControlInput& in) const override {
        ControllerWorkspace ws;
        Command out;
        return apply(in, ws, out);
    }
    bool operationalForce(const ControlInput& in, Vector6d& F) const override {
        F = force(in);
        return true;
    }
    // Only the pose task's OpDynamics policy reads the report (the position task and the
    // hierarchy compute their own terms).
    bool readsSingularity() const override {
        return isDynamic(mode_) && params_.task == TaskSpace::Pose;
    }
    bool readsSigmaMin() const override { return readsSingularity() && policy_->readsSigmaMin(); }

  private:
    NullSpaceTerms apply(const ControlInput& in, ControllerWorkspace& ws, Command& out) const {
        const Vector6d F = force(in);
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

  protected:
    virtual Vector6d force(const ControlInput& in) const = 0;
    // The tip pose in the representation, aliased to the goal, and its twist [v; ω] = J q̇.
    OperationalVector pose(const ControlInput& in, const OperationalVector& goal) const {
        const int k = parameterCount(params_.representation);
        const OrientationParams ref = goal.tail(k);
        return currentPose(params_.representation, in.model, &ref);
    }
    static Vector6d twist(const ControlInput& in) { return in.model.J * in.model.dq; }

    ControlMode mode_;
    ControlParameters params_;
    std::shared_ptr<const OpDynamicsPolicy> policy_;  // shared with the driver, which may swap it
    std::shared_ptr<const TaskHierarchy> hierarchy_;  // TaskSpace::Hierarchy only
};

// Hold and goto: a fixed goal pose; they differ in the law for F.
class OperationalFixedGoal : public OperationalController {
  public:
    OperationalFixedGoal(ControlMode mode, const OperationalVector& x, const ControlParameters& p,
                         std::shared_ptr<const OpDynamicsPolicy> policy)
        : OperationalController(mode, p, std::move(policy)), x_(x) {}
    DesiredState desired(double) const override {
        DesiredState d;
        d.operational = true;
        d.x = x_;
        return d;
    }

  protected:
    OperationalVector x_;
};

class OperationalHold : public OperationalFixedGoal {
  public:
    OperationalHold(const OperationalVector& x, bool dynamic, const ControlParameters& p,
                    std::shared_ptr<const OpDynamicsPolicy> policy)
        : OperationalFixedGoal(dynamic ? ControlMode::Hold : ControlMode::NHold, x, p,
                               std::move(policy)) {}

  private:
    Vector6d force(const ControlInput& in) const override {
        return pdForce(params_.representation, pose(in, x_), twist(in), x_, Vector6d::Zero(),
                       Vector6d::Zero(), params_.operational_gains);
    }
};

class OperationalGoto : public OperationalFixedGoal {
  public:
    OperationalGoto(const OperationalVector& x, bool dynamic, const ControlParameters& p,
                    std::shared_ptr<const OpDynamicsPolicy> policy)
        : OperationalFixedGoal(dynamic ? ControlMode::Goto : ControlMode::NGoto, x, p,
                               std::move(policy)) {}

  private:
    Vector6d force(const ControlInput& in) const override {
        return velocitySaturation(params_.representation, pose(in, x_), twist(in), x_,
                                  params_.operational_gains, params_.limits.vmax,
                                  params_.limits.wmax)
            .force;
    }
};

class OperationalTrack : public OperationalController {
  public:
    OperationalTrack(const OperationalSpline& s, bool dynamic, const ControlParameters& p,
                     std::shared_ptr<const OpDynamicsPolicy> policy)
        : OperationalController(dynamic ? ControlMode::Track : ControlMode::NTrack, p,
                                std::move(policy)),
          spline_(s) {
        if (s.representation() != p.representation) {
            throw std::invalid_argument(
                "track: the spline's representation (" + representationName(s.representation()) +
                ") is not the controller's (" + representationName(p.representation) + ")");
        }
    }
    DesiredState desired(double t) const override {
        const OperationalSample s = spline_.evaluate(t);
        DesiredState d;
        d.operational = true;
        d.x = s.x;
        d.twist = s.twist;
        d.end_time = spline_.endTime();
        return d;
    }

  private:
    Vector6d force(const ControlInput& in) const override {
        const OperationalSample s = spline_.evaluate(in.t);
        Vector6d ff = Vector6d::Zero();
        if (params_.feedforward) ff << s.accel, s.alpha;
        return pdForce(params_.representation, pose(in, s.x), twist(in), s.x, s.twist, ff,
                       params_.operational_gains);
    }
    OperationalSpline spline_;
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

std::unique_ptr<Controller> makeOperationalHold(const OperationalVector& x, bool dynamic,
                                                const ControlParameters& p,
                                                std::shared_ptr<const OpDynamicsPolicy> policy) {
    checkPoseSize("hold", x, p.representation);
    return std::make_unique<OperationalHold>(x, dynamic, p, std::move(policy));
}

std::unique_ptr<Controller> makeOperationalGoto(const OperationalVector& x, bool dynamic,
                                                const ControlParameters& p,
                                                std::shared_ptr<const OpDynamicsPolicy> policy) {
    checkPoseSize("goto", x, p.representation);
    return std::make_unique<OperationalGoto>(x, dynamic, p, std::move(policy));
}

std::unique_ptr<Controller> makeOperationalTrack(const OperationalSpline& s, bool dynamic,
                                                 const ControlParameters& p,
                                                 std::shared_ptr<const OpDynamicsPolicy> policy) {
    return std::make_unique<OperationalTrack>(s, dynamic, p, std::move(policy));
}

}  // namespace osclab
