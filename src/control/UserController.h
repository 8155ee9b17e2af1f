#pragma once
// A controller of one's own on osclab's plant (docs/controllers.md): the public interface, with
// no Simbody in it. A UserController computes the joint torques Γ at every servo tick from a
// ControllerInput, which gives t, q, q̇ and the controller's model quantities at that state in
// Khatib's names (J, J̇q̇, M, b, G, Λ, μ, p, J̄, the dynamically consistent N, σ_min and the
// singularity flags), with the parameters in force (kp, kv, vmax = the kit's g_dxmax, wmax =
// g_wmax, ...). A ControllerDeclaration names it, declares its arguments (parsed and range-checked
// as the built-ins' are) and makes one at each start: Session::addController, then the shell's
// `NAME ARGS..` or Session::startController.
//
// The lab's laws are the helpers a controller composes: pdForce and velocitySaturation
// (control/OperationalLaws.h), E and E⁺ (trajectory/Orientation.h), the operational spline
// (ControllerStart::spline, planned by the session's rules) and OpDynamics with the session's
// policy (ControllerInput::opDynamics).

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control/ForceTask.h"
#include "control/OperationalLaws.h"
#include "trajectory/CubicSpline.h"
#include "trajectory/Orientation.h"

namespace osclab {

/// The parameters in force when a controller starts (the shell's kp, kv, vmax, ...), SI units.
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct ControllerParameters {
    Gains operational;    ///< kp (1/s²), kv (1/s) of the operational modes (`kp V op`)
    Gains joint;          ///< of the joint modes (`kp V joint`)
    MotionLimits limits;  ///< vmax (m/s, g_dxmax), amax (m/s²), wmax (rad/s, g_wmax), rules
    double dqmax = 1.0;   ///< rad/s
    double ddqmax = 2.0;  ///< rad/s²
    double sbound = 0.0;  ///< the singularity threshold (`sbound`)
    Representation representation = Representation::Quaternion;  ///< the session's
};

/// The singularity flags of the kit's g_singularities: the PUMA's named measures (wrist, elbow,
/// head) against sbound, and for any arm σ_min(J) below it.
struct SingularityFlags {
    bool any = false;  ///< g_singularities != 0: the lab's OpDynamics falls back
    bool wrist = false, elbow = false, head = false;
    bool named = false;  ///< the arm has the PUMA's named measures
};

/// The phase of a force task (control/ForceLaws.h): moving towards the surface, in contact
/// under force control, or lifting off from it. None for every other controller.
enum class ContactPhase { None, Approach, Contact, Release };

/// What a controller remembers from one servo tick to the next (UserController::hasMemory): the
/// discrete state of a force task (its phase and the force error's integral). It lives with the
/// driver that evaluates the controller (the servo), as the discrete variables of a Drake
/// Context do; the controller reads it in its input (ControllerInput::memory) and computes its
/// next value (UserController::updateMemory) once per servo tick, never inside an integrator's
/// evaluation, so that a continuous servo integrates nothing twice.
struct ControllerMemory {
    ContactPhase phase = ContactPhase::None;
    double t_phase = 0;        ///< s, when the phase began
    double integral = 0;       ///< ∫ (F_d − f_s) dt over the contact phase, N·s
    double force_desired = 0;  ///< F_d at the last tick (a profile's value then), N
    /// ∫ Ω̃ (W_d − W_s) dt over the contact phase (several axes, ForceAxes), [N·s; N·m·s]
    Eigen::Matrix<double, 6, 1> wrench_integral = Eigen::Matrix<double, 6, 1>::Zero();
    /// W_d at the last tick (several axes, ForceAxes): [N; N·m], base frame
    Eigen::Matrix<double, 6, 1> wrench_desired = Eigen::Matrix<double, 6, 1>::Zero();
    /// The tip where contact was detected (the release lifts off from it, the impedance law
    /// presses below it), base frame, m.
    Eigen::Vector3d p_contact = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< the force task's direction then
};

/// One servo tick as the controller sees it. Every reference is valid during the call only. The
/// joint-space and operational quantities are those of the controller's model (the plant's,
/// unless the session's true arm differs), base frame, [linear; angular] rows first linear;
/// those marked "on demand" are computed at their first call in a tick and reused.
class ControllerInput {
  public:
    virtual ~ControllerInput() = default;
    virtual double t() const = 0;                   ///< s
    virtual int dof() const = 0;                    ///< n
    virtual const Eigen::VectorXd& q() const = 0;   ///< rad
    virtual const Eigen::VectorXd& dq() const = 0;  ///< rad/s
    virtual const ControllerParameters& parameters() const = 0;

    virtual const Eigen::Vector3d& position() const = 0;  ///< the tip's position p_WT, m
    virtual const Eigen::Matrix3d& rotation() const = 0;  ///< R_WT
    /// The tip pose x = [p; θ] in the session's representation, θ aliased to `reference` (its
    /// k orientation parameters) when given, else principal values. On demand.
    virtual OperationalVector pose(const OrientationParams* reference = nullptr) const = 0;
    /// [v; ω] = J q̇, m/s and rad/s. On demand.
    virtual const Vector6d& twist() const = 0;
    virtual const Eigen::Matrix<double, 6, Eigen::Dynamic>& J() const = 0;  ///< 6×n
    virtual const Vector6d& JdotQdot() const = 0;                           ///< J̇q̇
    virtual const Eigen::MatrixXd& M() const = 0;                           ///< n×n, kg·m²
    virtual const Eigen::VectorXd& b() const = 0;     ///< Coriolis and centrifugal, N·m
    virtual const Eigen::VectorXd& G() const = 0;     ///< gravity, N·m
    virtual const Matrix6d& Lambda() const = 0;       ///< Λ = (J M⁻¹ Jᵀ)⁻¹
    virtual const Vector6d& mu() const = 0;           ///< μ = J̄ᵀ b − Λ J̇q̇
    virtual const Vector6d& p() const = 0;            ///< p = J̄ᵀ G
    virtual const Eigen::MatrixXd& Jbar() const = 0;  ///< n×6, J̄ = M⁻¹ Jᵀ Λ
    /// The dynamically consistent null-space projector N = I − J̄ J (n×n; its transpose filters
    /// torques). On demand.
    virtual const Eigen::MatrixXd& N() const = 0;
    virtual double sigmaMin() const = 0;                   ///< σ_min(J). On demand.
    virtual const SingularityFlags& singular() const = 0;  ///< g_singularities. On demand.
    /// OpDynamics(F) under the session's policy (the lab's: Γ = Jᵀ(ΛF + μ + p), Γ = JᵀF + G
    /// when g_singularities is set) into `tau`; returns whether the fallback made it.
    virtual bool opDynamics(const Vector6d& F, Eigen::VectorXd& tau) const = 0;
    /// The wrist sensor's wrench on the tool [f; m] (N, N·m, base frame); zero in free space.
    virtual const Vector6d& sensedWrench() const = 0;
    /// The controller's memory at this tick (ControllerMemory{} for one without memory).
    virtual const ControllerMemory& memory() const = 0;
};

/// The desired motion a controller reports for the gather file (columns xd..wdz) and for
/// `settle` (it is finished after end_time).
struct DesiredMotion {
    bool operational = true;  ///< x and twist hold it; else q, dq
    OperationalVector x;      ///< x_d in the session's representation
    Vector6d twist = Vector6d::Zero();
    Eigen::VectorXd q, dq;     ///< joint goals (joint controllers)
    double end_time = -1e300;  ///< s; a fixed goal: always finished
};

/// A controller's scratch, handed to it at every tick: sized at its first use and kept from tick
/// to tick, so that a law allocates nothing per tick (as the built-ins do). It belongs to the
/// driver running the controller (the servo), never to the controller, which stays immutable.
/// Its contents at a tick's start are unspecified (the last tick's, or another controller's):
/// a law writes each entry before it reads it.
struct ControllerScratch {
    Eigen::VectorXd v0, v1, v2, v3;  ///< n-vectors, or any size
    JointSpline::Sample joint;       ///< a joint spline's sample (JointSpline::evaluate)
};

/// What a controller computes at a tick. tau comes sized n (zero); fallback says that the
/// singularity fallback (or a damping) made the command (the gather's fallback column).
struct ControllerOutput {
    Eigen::VectorXd tau;
    bool fallback = false;
    ControllerScratch scratch;  ///< the run's scratch (not zeroed between ticks)
};

class UserController {
  public:
    virtual ~UserController() = default;
    /// Γ (N·m, size n) at this tick into out.tau. Const: a controller is a value made at its
    /// start; what changes from tick to tick is the input. Throw std::exception to stop the run
    /// (its message names the controller and the tick).
    virtual void torques(const ControllerInput& in, ControllerOutput& out) const = 0;
    /// The desired motion at time t (none: the gather's desired columns hold zero).
    virtual bool desired(double /*t*/, DesiredMotion& /*d*/) const { return false; }
    /// The part of Γ below the task, for the gather's null-space columns (its norm, its power
    /// and the self-motion N q̇); empty: none.
    virtual Eigen::VectorXd nullSpaceTorque(const ControllerInput&) const { return {}; }
    /// The operational force F the law commands at this tick ([linear; angular], the shell's
    /// `wforce`): false, leaving F, for a law that has none (the default).
    virtual bool operationalForce(const ControllerInput&, Vector6d& /*F*/) const { return false; }

    /// Whether it keeps a memory between servo ticks; the driver then calls initialMemory at its
    /// start and updateMemory at every servo tick, before torques.
    virtual bool hasMemory() const { return false; }
    /// The memory when it starts, from the input and the previous controller's memory (a force
    /// task carries its contact over).
    virtual ControllerMemory initialMemory(const ControllerInput& /*now*/,
                                           const ControllerMemory& /*previous*/) const {
        return {};
    }
    /// `memory` advanced by one servo tick of `period` s to the input `in`.
    virtual void updateMemory(const ControllerInput& /*in*/, double /*period*/,
                              ControllerMemory& /*memory*/) const {}
    /// The force it presses with on a surface at `memory` (base frame, N; the gather's desired
    /// force): zero outside a force task's contact.
    virtual Eigen::Vector3d desiredForce(const ControllerMemory& /*memory*/) const {
        return Eigen::Vector3d::Zero();
    }
    /// The force task it runs (null: none), and that task changed from the next tick on (the
    /// session's live force settings: flaw, fdes, fgains ...); false: it takes none.
    virtual const ForceTask* forceTask() const { return nullptr; }
    virtual bool retuneForceTask(const ForceTask& /*task*/) { return false; }
};

/// A controller's arguments, as its declaration says to parse them.
enum class ControllerArguments {
    None,    ///< `NAME`
    Joints,  ///< `NAME Q1..Qn` in degrees, as jgoto (checked against the joint limits)
    Pose,    ///< `NAME X Y Z ORIENTATION..` as goto (the session's representation, reachable)
    Numbers  ///< `NAME V1..Vk`, each within its declared range
};

/// A number argument: its name, unit (as typed), allowed range [low, high] (checked as the
/// built-ins' values are) and the factor from the typed unit to SI.
struct NumberArgument {
    std::string name, unit;
    double low = -1e300, high = 1e300;
    double to_si = 1.0;
};

/// What a controller is given when its command starts it.
struct ControllerStart {
    const ControllerInput& now;       ///< the state when it starts (q, q̇, the model quantities)
    ControllerParameters parameters;  ///< the parameters in force (also now.parameters())
    OperationalVector goal;           ///< ControllerArguments::Pose: x_f in the representation
    Eigen::VectorXd q_goal;           ///< ControllerArguments::Joints: rad
    std::vector<double> numbers;      ///< ControllerArguments::Numbers: SI
    /// The pose the operational spline starts from (the tip now, principal values).
    OperationalVector x_start;
    /// The lab's operational spline from x_start to goal under the session's limits and rules,
    /// starting now (what `track` follows).
    OperationalSpline spline() const {
        return OperationalSpline(parameters.representation, x_start, goal, parameters.limits,
                                 now.t());
    }
};

/// Where a controller's code is, for the sidecar and `osclab rerun`: set by osclab's loaders
/// (a plugin library's file and SHA-256; a Python class's module file, the source's SHA-256 and
/// its constructor's arguments as JSON). A controller compiled into the program keeps "c++".
struct ControllerSource {
    std::string kind = "c++";  ///< "c++", "plugin" or "python"
    std::string file;          ///< the plugin library or the Python module (absolute)
    std::string sha256;        ///< of that file
    std::string class_name;    ///< python: module.Class
    std::string arguments;     ///< python: the constructor's arguments, JSON
};

/// A controller of one's own, as the session registers it.
struct ControllerDeclaration {
    std::string name;  ///< the command's word: lowercase letters, digits, '_' (not a built-in's)
    std::string help;  ///< one line for `help`
    ControllerArguments arguments = ControllerArguments::None;
    std::vector<NumberArgument> numbers;  ///< ControllerArguments::Numbers
    /// Where it comes from, for `status`, the sidecar and reports ("C++ (the program)", a
    /// plugin's path, a Python class).
    std::string origin = "C++";
    /// Makes the controller at its start; throw std::invalid_argument to refuse the start (the
    /// message goes to the user as the command's one line).
    std::function<std::unique_ptr<UserController>(const ControllerStart&)> make;
    ControllerSource source;  ///< set by the loaders
};

}  // namespace osclab
