#pragma once
// The lab's control modes as immutable controller values: each computes the joint torques Γ from
// one instant's model quantities (ControlInput), which the servo builds from (t, state) alone.
//
//   joint space, non-dynamic   Γ = Γ′ + G,           Γ′ = −kp(q − q_d) − kv(q̇ − q̇_d)
//   joint space, dynamic       Γ = M Γ′ + b + G
//   operational, non-dynamic   Γ = Jᵀ F + G
//   operational, dynamic       Γ = OpDynamics(F) = Jᵀ(Λ F + μ + p), or the fallback near a
//                              singularity (OpDynamicsPolicy)
// with F from the PD and velocity-saturation laws (OperationalLaws.h): the assignment's
// F = −kp E⁺(x − x_d) − kv(v − E⁺ẋ_d) for tracking. With ControlParameters::feedforward
// (osclab's option) every tracking mode adds the desired acceleration, q̈_d to Γ′ and
// [a_d; ω̇_d] to F, non-dynamic ones included. On a redundant arm
// (n > 6) the operational modes add the posture task in the task's null space, Nᵀ Γ₀
// (NullSpace.h).

#include <memory>
#include <string>
#include <vector>

#include "control/NullSpace.h"
#include "control/OperationalLaws.h"
#include "control/TaskHierarchy.h"
#include "control/TaskSpace.h"
#include "control/UserController.h"
#include "model/OperationalSpace.h"
#include "model/Singularity.h"
#include "trajectory/CubicSpline.h"

namespace osclab {

enum class ControlMode {
    Float,
    NJHold,
    JHold,
    NJGoto,
    JGoto,
    NJTrack,
    JTrack,
    NHold,
    Hold,
    NGoto,
    Goto,
    NTrack,
    Track,
    User,  ///< a controller of one's own (control/UserController.h); Controller::name() names it
};
std::string modeName(ControlMode mode);  ///< the shell's command name: "float", "njhold", ...
bool isDynamic(ControlMode mode);
bool isOperational(ControlMode mode);

/// The position task's model at one state: J_p (the 3 linear rows of J), Λ_p = (J_p M⁻¹ J_pᵀ)⁻¹
/// (its pseudo-inverse at a singular J_p), J̄_p = M⁻¹ J_pᵀ Λ_p, and the torques of the law
/// Γ = J_pᵀ(Λ_p F_p + μ_p + p_p), μ_p = J̄_pᵀ b − Λ_p J̇_p q̇, p_p = J̄_pᵀ G. Scratch sized for n.
struct PositionTaskModel {
    // llt factors the identity so that every member of it is set (a copy reads them all).
    explicit PositionTaskModel(int n = 0)
        : llt(Eigen::MatrixXd::Identity(n, n)), X(n, 3), Jbar(n, 3) {}
    Eigen::LLT<Eigen::MatrixXd> llt;
    Eigen::MatrixXd X;  ///< M⁻¹ J_pᵀ
    Eigen::Matrix3d Lambda = Eigen::Matrix3d::Zero();
    Eigen::MatrixXd Jbar;
    Eigen::Vector3d mu = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero();
};
void computePositionTaskModel(const OpSpaceData& d, PositionTaskModel& out);

/// Gains, limits and the representation in force (the shell's parameters).
struct ControlParameters {
    Gains joint_gains;               ///< kp, kv of the joint-space modes
    Gains operational_gains;         ///< kp, kv of the operational-space modes
    MotionLimits limits;             ///< vmax, amax, wmax
    double dqmax = 1.0;              ///< rad/s, every joint (joint goto / spline)
    double ddqmax = 2.0;             ///< rad/s², every joint (joint spline)
    double sbound = kDefaultSbound;  ///< singularity threshold
    Representation representation = Representation::Quaternion;
    /// Tracking modes add the desired acceleration (q̈_d to Γ′, [a_d; ω̇_d] to F). Off: the
    /// assignment's PD laws.
    bool feedforward = false;
    /// The non-dynamic operational modes apply Γ = Jᵀ S F + G with S = `stiffness_scale`: the
    /// identity (the assignment's JᵀF + G), or, for osclab's matched-stiffness option, the
    /// model's Λ at the task's start, so that the closed loop has the stiffness kp·Λ the dynamic
    /// law has there (pose tasks; the shell's `nstiffness lambda`).
    Matrix6d stiffness_scale = Matrix6d::Identity();
    NullSpacePolicy null_space = NullSpacePolicy::Dynamic;  ///< redundant tasks (n > m)
    PostureTask posture;  ///< Γ₀ of the operational modes when the task leaves a null space
    TaskSpace task = TaskSpace::Pose;  ///< m = 6 (pose) or 3 (position)
    /// The levels of TaskSpace::Hierarchy, highest priority first (checkHierarchy).
    std::vector<std::string> hierarchy = defaultHierarchy();
};
/// The dimension m of the task `p` controls on an arm of n joints (the first level's for a
/// hierarchy): the arm has a null space below it when n > m.
int taskRows(const ControlParameters& p, int n);
/// The rows of J the task `p` controls first (its singularity measures, Singularity.h): the
/// pose's six, the position's or the orientation's three; a hierarchy's first level's (a
/// posture level first: the pose's).
TaskJacobian taskJacobian(const ControlParameters& p);

/// "none", "approach", "contact", "release" (ContactPhase: control/UserController.h).
std::string contactPhaseName(ContactPhase phase);

/// One instant, as the servo sees it: time, joint state, the model at that state (fast path, all
/// of it) and the singularity report; with a scene, the wrist sensor's reading and the
/// controller's memory.
struct ControlInput {
    double t;
    const OpSpaceData& model;  ///< holds q̇ as model.dq
    const Eigen::VectorXd& q;
    const SingularityReport& singularity;
    /// The sensed contact wrench on the tool, [force; moment about the operational point] in the
    /// base frame (N, N·m); null: no sensor (free space).
    const Vector6d* wrench = nullptr;
    const ControllerMemory* memory = nullptr;  ///< null: the controller has none
};

/// What OpDynamics does with F. Replaceable: a later study compares policies.
class OpDynamicsPolicy {
  public:
    virtual ~OpDynamicsPolicy() = default;
    virtual std::string name() const = 0;
    /// Whether torque() reads the report's σ_min (not only its flags): the servo computes the
    /// SVD of J only then (computeSingularityFlags otherwise).
    virtual bool readsSigmaMin() const { return false; }
    /// Γ for the operational force F into `tau` (no allocation when tau has the right size);
    /// `fallback` reports whether the non-dynamic law (or the damping) was used.
    virtual void torque(const ControlInput& in, const Vector6d& F, bool& fallback,
                        Eigen::VectorXd& tau) const = 0;
    /// The same, returning Γ (allocates).
    Eigen::VectorXd torque(const ControlInput& in, const Vector6d& F, bool& fallback) const {
        Eigen::VectorXd tau;
        torque(in, F, fallback, tau);
        return tau;
    }
};

/// The lab's policy: Γ = Jᵀ(Λ F + μ + p), reverting to Γ = Jᵀ F + G when the singularity flag
/// (g_singularities) is set.
class LabFallbackPolicy : public OpDynamicsPolicy {
  public:
    std::string name() const override { return "lab-fallback"; }
    using OpDynamicsPolicy::torque;
    void torque(const ControlInput& in, const Vector6d& F, bool& fallback,
                Eigen::VectorXd& tau) const override;
};

/// No fallback: Γ = Jᵀ(Λ F + μ + p) everywhere, with Λ the pseudo-inverse of J M⁻¹ Jᵀ at a
/// singular J (OpSpaceData). The baseline that shows what a singularity does to the torques.
class NoFallbackPolicy : public OpDynamicsPolicy {
  public:
    std::string name() const override { return "no-fallback"; }
    using OpDynamicsPolicy::torque;
    void torque(const ControlInput& in, const Vector6d& F, bool& fallback,
                Eigen::VectorXd& tau) const override;
};

/// Damped operational-space inertia: Λ_d = (J M⁻¹ Jᵀ + ε² 1)⁻¹ with
///   ε² = ε²_max (1 − (σ_min/σ₀)²)  for σ_min(J) < σ₀, else 0,
/// and Γ = Jᵀ Λ_d (F − J̇ q̇) + b + G: the task force through the damped inertia, b and G
/// compensated in joint space. For a square J this is exactly Jᵀ(Λ F + μ + p) at ε = 0, so it is
/// the dynamic law away from singularities; it changes smoothly with the configuration (no
/// switch), bounds the torques at singularities, and holds a pose there without a steady-state
/// error. `fallback` reports whether the damping is active.
class DampedLambdaPolicy : public OpDynamicsPolicy {
  public:
    explicit DampedLambdaPolicy(double sigma0 = 0.05, double epsilon2_max = 0.01)
        : sigma0_(sigma0), epsilon2_max_(epsilon2_max) {}
    std::string name() const override { return "damped-lambda"; }
    bool readsSigmaMin() const override { return true; }
    double sigma0() const { return sigma0_; }
    double epsilon2Max() const { return epsilon2_max_; }
    using OpDynamicsPolicy::torque;
    void torque(const ControlInput& in, const Vector6d& F, bool& fallback,
                Eigen::VectorXd& tau) const override;

  private:
    double sigma0_, epsilon2_max_;
};

/// The desired motion a controller is following, for gathering and settling.
struct DesiredState {
    bool operational = false;
    OperationalVector x;  ///< x_d (operational modes)
    Vector6d twist = Vector6d::Zero();
    Eigen::VectorXd q, dq;     ///< q_d, q̇_d (joint modes)
    double end_time = -1e300;  ///< when the desired motion stops (a spline's end)
};

/// A control mode: a law from one instant's input to the command, like a system with an input
/// and an output port. Its output is a value (the command); it keeps no state between calls.
/// A controller's per-tick scratch, owned by whoever evaluates it (the servo of a Simulation,
/// a benchmark loop), as Pinocchio's Data, MuJoCo's mjData or Drake's Context hold theirs: a
/// controller itself is immutable, so that one controller can serve several drivers on several
/// threads, each with its workspace. Sized at the first tick (for one arm); no allocation after.
struct ControllerWorkspace {
    Eigen::VectorXd q_d, dq_d, ddq_d, g;  ///< joint space: the desired motion and Γ′
    JointSpline::Sample sample;           ///< a joint spline's sample
    NullSpaceScratch null_space;          ///< the posture task below an operational task
    PositionTaskModel position;           ///< the position task's model
    HierarchyScratch hierarchy;           ///< a task hierarchy's levels
    ControllerOutput user;                ///< a user controller's output
    /// The operational force F the last command() of an operational mode computed (read by the
    /// force task that wraps it, MotionForce.h, instead of computing F again).
    Vector6d force = Vector6d::Zero();
    bool has_force = false;
};

class Controller {
  public:
    virtual ~Controller() = default;
    virtual ControlMode mode() const = 0;
    /// The command's name: the mode's (modeName), or a user controller's own.
    virtual std::string name() const { return modeName(mode()); }
    /// Whose law it is: "built-in", or a user controller's origin (its declaration's).
    virtual std::string origin() const { return "built-in"; }
    /// The command at this instant into `out`: Γ (size n) and whether the singularity fallback
    /// or damping made it (dynamic operational modes; false otherwise), with its intermediates
    /// in `ws`. Allocates nothing when out.tau has size n and `ws` has served this arm before.
    virtual void command(const ControlInput& in, ControllerWorkspace& ws, Command& out) const = 0;
    /// The same, returned, with a workspace of its own (allocates).
    Command command(const ControlInput& in) const {
        ControllerWorkspace ws;
        Command out;
        command(in, ws, out);
        return out;
    }
    /// The goal and desired motion at time t.
    virtual DesiredState desired(double t) const = 0;
    /// What the part of the command below the operational task (the null space, the lower
    /// levels of a hierarchy) does at this instant: zero for the joint-space modes and for arms
    /// without a null space. Evaluates the command again (allocates).
    virtual NullSpaceTerms nullSpaceTerms(const ControlInput&) const { return {}; }
    /// The operational force F the mode's law commands at this instant, into F ([linear;
    /// angular]); false, leaving F, for the joint-space modes and float.
    virtual bool operationalForce(const ControlInput&, Vector6d&) const { return false; }
    /// Whether command() reads ControlInput::singularity, and then whether its σ_min too: the
    /// driver computes only what is read (the flags alone skip the SVD of J).
    virtual bool readsSingularity() const { return false; }
    virtual bool readsSigmaMin() const { return false; }

    /// Whether the controller keeps a memory (ControllerMemory) between servo ticks; the driver
    /// then calls updateMemory at every tick, before the command.
    virtual bool hasMemory() const { return false; }
    /// The memory when the controller starts, from the input and the previous controller's
    /// memory `previous` (a force task carries its contact over).
    virtual ControllerMemory initialMemory(const ControlInput&, const ControllerMemory&) const {
        return {};
    }
    /// The memory at a servo tick of `period` s: `memory` advanced by one tick to `in`.
    virtual void updateMemory(const ControlInput&, double /*period*/, ControllerMemory&) const {}
    /// The force task's desired force on the surface with `memory` (base frame, N): zero for
    /// every controller without one and outside the contact phase.
    virtual Eigen::Vector3d desiredForce(const ControllerMemory&) const {
        return Eigen::Vector3d::Zero();
    }
    /// The force task it runs (null: none), and that task changed from the next tick on (the
    /// session's live force settings: flaw, fdes, fgains ...); false: it takes none.
    virtual const ForceTask* forceTask() const { return nullptr; }
    virtual bool retuneForceTask(const ForceTask& /*task*/) { return false; }
};

/// The form of the null-space torque under `mode` (NullSpace.h): Plain for the non-dynamic modes;
/// for the dynamic ones Dynamic when the policy applied Jᵀ(ΛF + μ + p), Scaled when its fallback
/// or damping made the command (those compensate b and G in joint space themselves; the lab's
/// fallback holds all of G).
NullSpaceForm nullSpaceForm(ControlMode mode, bool fallback);

/// The tip pose x = [p; θ] in `rep`, θ aliased to `reference` (size k) when given.
OperationalVector currentPose(Representation rep, const OpSpaceData& model,
                              const OrientationParams* reference = nullptr);

// ---- factories (each throws std::invalid_argument on sizes that do not fit) -------------------

std::unique_ptr<Controller> makeFloat(int dof);
/// njhold / jhold at q_goal.
std::unique_ptr<Controller> makeJointHold(const Eigen::VectorXd& q_goal, bool dynamic,
                                          const ControlParameters& params);
/// njgoto / jgoto: q̇_d = −(kp/kv)(q − q_d) scaled so that no joint exceeds dqmax.
std::unique_ptr<Controller> makeJointGoto(const Eigen::VectorXd& q_goal, bool dynamic,
                                          const ControlParameters& params);
/// njtrack / jtrack along a joint spline.
std::unique_ptr<Controller> makeJointTrack(const JointSpline& spline, bool dynamic,
                                           const ControlParameters& params);
/// nhold / hold at the pose x_goal (in params.representation).
std::unique_ptr<Controller> makeOperationalHold(const OperationalVector& x_goal, bool dynamic,
                                                const ControlParameters& params,
                                                std::shared_ptr<const OpDynamicsPolicy> policy);
/// ngoto / goto: velocity saturation towards x_goal.
std::unique_ptr<Controller> makeOperationalGoto(const OperationalVector& x_goal, bool dynamic,
                                                const ControlParameters& params,
                                                std::shared_ptr<const OpDynamicsPolicy> policy);
/// ntrack / track along an operational spline: the assignment's F = −kp E⁺(x − x_d) −
/// kv(v − E⁺ẋ_d), plus [a_d; ω̇_d] when params.feedforward.
std::unique_ptr<Controller> makeOperationalTrack(const OperationalSpline& spline, bool dynamic,
                                                 const ControlParameters& params,
                                                 std::shared_ptr<const OpDynamicsPolicy> policy);

}  // namespace osclab
