#pragma once
// The PUMA (or any RobotModel arm) as a Simbody MultibodySystem. Structure only: everything that
// changes — q, q̇, commanded torques, which plant effects are on — lives in the SimTK::State.
//
// What the system holds (docs/plant.md):
//  - one Pin mobilizer per joint and a body per link with realizable mass properties
//    (RealizedInertia.h), a welded end-effector body when the model has one, Force::Gravity;
//  - force elements, all switchable in the State: joint friction (off by default), joint-limit
//    stops (off), and an actuator applying the commanded joint torques Γ, clamped to the torque
//    limits when those are on (off);
//  - a force subsystem after all others that makes the joint-space inertia exactly
//    M(q) = M_rigid(q) + M_add, where M_add = diag(motor inertias) + the inertia moved out of
//    non-realizable links. It adds no state and no constraint.

#include <Eigen/Core>
#include <memory>

#include "contact/PlantContact.h"
#include "contact/Scene.h"
#include "model/ChainStructure.h"
#include "model/RealizedInertia.h"
#include "model/RobotModel.h"
#include "model/SerialChainDynamics.h"
#include "model/Simbody.h"

namespace osclab {

/// What a controller commands at one instant, the actuator's input: the joint torques Γ (N·m,
/// size n) and whether the controller's singularity fallback (or damping) made them. The plant
/// applies Γ and records the flag with it, for the gather file.
struct Command {
    Eigen::VectorXd tau;
    bool fallback = false;
};

/// A command computed from a state realized to Velocity: a controller evaluated continuously, at
/// every force evaluation of the integrator (see Plant::setContinuousSource).
class CommandSource {
  public:
    virtual ~CommandSource() = default;
    /// The command at `state` into `out` (out.tau sized n: no allocation).
    virtual void command(const SimTK::State& state, Command& out) const = 0;
};

/// How far a state is from satisfying the system's constraints (Simbody's QErr and UErr, which
/// include quaternion normalization). Zero-sized for a system without constraints.
struct ConstraintErrors {
    int constraints = 0;  ///< enabled constraints in the matter subsystem
    double position = 0;  ///< max |qerr| (m or rad, as each constraint equation measures)
    double velocity = 0;  ///< max |uerr| (m/s or rad/s)
};

/// The constraint errors of `state` in `system`, realized to Velocity here.
ConstraintErrors constraintErrors(const SimTK::MultibodySystem& system, const SimTK::State& state);

class Plant {
  public:
    /// Builds the system from a checked model (see ModelFile.h), with its realized inertias
    /// (RobotModel::realized, or realized here for a model built in code), and the scene's
    /// surfaces with contact at the tool (PlantContact.h) when `scene` has any; without one the
    /// system has no contact subsystem at all. Throws std::invalid_argument when the model has no
    /// joints or its inertias cannot be realized.
    explicit Plant(RobotModel model, Scene scene = {});
    ~Plant();
    Plant(const Plant&) = delete;
    Plant& operator=(const Plant&) = delete;

    const RobotModel& model() const { return model_; }
    int dof() const { return model_.dof(); }

    const SimTK::MultibodySystem& system() const { return system_; }
    SimTK::MultibodySystem& updSystem() { return system_; }
    const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
    const SimTK::GeneralForceSubsystem& forces() const { return forces_; }

    /// The mobilized body moved by joint i (0-based).
    const SimTK::MobilizedBody& jointBody(int i) const;
    /// The body carrying the operational frame, and that frame in the body (X_BT).
    const SimTK::MobilizedBody& operationalBody() const;
    const SimTK::Transform& operationalFrame() const { return X_BT_; }

    /// Every moving body with the joint that moves it, ordered by joint: the links, then the
    /// welded tool (structure().bodies() in the same order holds their mass properties).
    struct DynamicBody {
        SimTK::MobilizedBody mobod;
        int joint;
    };
    const std::vector<DynamicBody>& dynamicBodies() const { return dynamic_bodies_; }
    /// Joint i's M frame in its body (the Pin's axis is its z axis, the Slider's its x axis), as
    /// in the Simbody mobilizer.
    const SimTK::Transform& jointFrameInBody(int i) const { return X_BM_.at(i); }
    /// Whether joint i slides (a Slider mobilizer) rather than turns (a Pin).
    bool isPrismatic(int i) const { return structure_.isPrismatic(i); }

    /// The chain's geometry in the base frame at a state realized to Position, into `chain`
    /// (sized dof, dynamicBodies().size()): each body's pose read once, then placeChainBody.
    /// The one reader of body poses for the fast path and the joint-inertia subsystem.
    void readChainGeometry(const SimTK::State& state, SerialChainDynamics& chain) const;
    /// Dynamic body k placed at rotation R_WB and origin p_WB (base frame): its mass properties
    /// into chain.body[k] and, for a joint body (k < dof), the joint's axis and origin. Serves
    /// readChainGeometry and the (q, q̇) path, which takes the poses from the DH table.
    void placeChainBody(std::size_t k, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB,
                        SerialChainDynamics& chain) const;

    /// The constant joint-space inertia added to Simbody's rigid-body M (n×n): M = M_rigid + M_add.
    const Eigen::MatrixXd& M_add() const { return structure_.M_add(); }
    /// The arm's structure without Simbody (ChainStructure.h): what the (q, q̇) path reads.
    const ChainStructure& structure() const { return structure_; }

    /// A new State at q = 0, at rest, plant effects off, zero commanded torque, realized to
    /// Instance. Realizes the system's topology on first use.
    SimTK::State makeState() const;

    /// q and q̇ (size dof) into the state (invalidates Position stage). Throws
    /// std::invalid_argument on a size mismatch.
    void setJointState(SimTK::State& state, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& dq) const;
    Eigen::VectorXd q(const SimTK::State& state) const;
    /// q into `out` (resized only when its size differs: no allocation per call).
    void q(const SimTK::State& state, Eigen::VectorXd& out) const;
    Eigen::VectorXd dq(const SimTK::State& state) const;
    /// q̇ into `out` (resized only when its size differs: no allocation per call).
    void dq(const SimTK::State& state, Eigen::VectorXd& out) const;

    /// The held command (a servo sample, zero-order hold): joint torques Γ (N·m, size dof) and
    /// the fallback flag, in discrete variables of the state.
    void setCommandedTorque(SimTK::State& state, const Eigen::VectorXd& tau,
                            bool fallback = false) const;
    /// The torques the actuator applies (the held command, or with a continuous source its
    /// command at this state; clamped when torque limits are on). With a continuous source the
    /// state must be realized to Dynamics (std::logic_error otherwise), without one to Instance.
    Eigen::VectorXd appliedTorque(const SimTK::State& state) const;
    /// The same into `out` (no allocation when it has the right size).
    void appliedTorque(const SimTK::State& state, Eigen::VectorXd& out) const;
    /// Whether the applied command came from the controller's singularity fallback (same stage
    /// requirements as appliedTorque).
    bool commandUsedFallback(const SimTK::State& state) const;
    /// Γ clamped to the torque limits; the number of joints clamped in `clamped` when given.
    Eigen::VectorXd clampToLimits(const Eigen::VectorXd& tau, int* clamped = nullptr) const;
    /// With a source, the actuator applies clamp(source(state)) at every force evaluation instead
    /// of the commanded (sampled and held) torque, keeping that command in a cache entry of the
    /// state; nullptr restores the held torque. A structural change: make it between steps, then
    /// reinitialize the integrator.
    void setContinuousSource(const CommandSource* source);

    /// Plant effects; each off in a new State.
    void setFrictionEnabled(SimTK::State& state, bool on) const;
    bool frictionEnabled(const SimTK::State& state) const;
    void setJointLimitsEnabled(SimTK::State& state, bool on) const;
    bool jointLimitsEnabled(const SimTK::State& state) const;
    void setTorqueLimitsEnabled(SimTK::State& state, bool on) const;
    bool torqueLimitsEnabled(const SimTK::State& state) const;

    /// Energy flow, integrated with the motion as auxiliary states: the work done by the
    /// actuators W = ∫Γ·q̇ dt and by friction W_f = ∫−τ_f·q̇ dt (≤ 0), J, since the state began.
    double actuatorWork(const SimTK::State& state) const;
    double frictionWork(const SimTK::State& state) const;
    /// Sets both (an integrator outside Simbody's, Rk4Stepper, carries them as its own states).
    void setEnergyFlow(SimTK::State& state, double actuator_work, double friction_work) const;
    /// Kinetic energy with the rotors' ½ q̇ᵀ M_add q̇, J (state realized to Velocity here).
    double kineticEnergy(const SimTK::State& state) const;
    /// Gravitational potential energy, J (state realized to Dynamics here).
    /// E(t) − E(0) − W − W_f, with E = kinetic + potential, vanishes up to integration error
    /// (and the stops' dissipation).
    double potentialEnergy(const SimTK::State& state) const;

    /// Constraint errors of the state (Simbody's QErr and UErr). The PUMA plant has none (motor
    /// inertia is the constant M_add, not constrained rotor bodies), so both are 0; they are logged
    /// with every run so that a plant that gains constraints shows how well they hold.
    ConstraintErrors constraintErrors(const SimTK::State& state) const;

    /// The scene the tool can touch (null without one).
    const Scene* scene() const { return contact_ ? &contact_->scene() : nullptr; }
    /// The contact at `state` (realized to Velocity here): all zero without a scene.
    ContactReading contact(const SimTK::State& state) const;
    /// The energy the contact has dissipated since the state began (0 without a scene), J. With
    /// contact, E(t) − E(0) − W − W_f + E_diss vanishes up to integration error, the contact's
    /// elastic energy being part of potentialEnergy().
    double contactDissipation(const SimTK::State& state) const;
    /// The wrist force/torque sensor's frame in operationalBody(): the tool's frame (the flange)
    /// for a model with a tool body, the tool mount in the last link otherwise.
    const SimTK::Transform& sensorFrame() const { return X_BS_; }

    /// Link-side friction torques at q̇ by the model's law (whether or not friction is on).
    Eigen::VectorXd frictionTorque(const Eigen::VectorXd& dq) const;

    class Actuator;  // the actuator force element (Plant.cpp)

  private:
    // Joint i's mobilizer frames: F in the parent link, M in its body (the link frame).
    void mobilizerFrames(int i, SimTK::Transform& X_PF, SimTK::Transform& X_BM) const;
    RobotModel model_;
    ChainStructure structure_;  // the realized inertias, the joints' axes in their bodies
    SimTK::MultibodySystem system_;
    SimTK::SimbodyMatterSubsystem matter_;
    SimTK::GeneralForceSubsystem forces_;
    std::vector<SimTK::MobilizedBody> joint_bodies_;
    std::vector<SimTK::Transform> X_BM_;
    std::vector<DynamicBody> dynamic_bodies_;
    SimTK::MobilizedBody operational_body_;
    SimTK::Transform X_BT_, X_BS_;
    std::unique_ptr<PlantContact> contact_;
    SimTK::ForceIndex friction_index_;
    std::vector<SimTK::ForceIndex> stop_indices_;
    SimTK::ForceIndex actuator_index_;
    Actuator* actuator_ = nullptr;  // owned by forces_
    SimTK::SubsystemIndex energy_flow_;
};

}  // namespace osclab
