#include "model/Plant.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/Friction.h"
#include "model/Kinematics.h"
#include "model/SerialChainDynamics.h"

namespace osclab {

using namespace SimTK;

namespace {

Transform toTransform(const Eigen::Isometry3d& T) {
    Mat33 R;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = T.linear()(r, c);
    const Eigen::Vector3d p = T.translation();
    return Transform(Rotation(R, true), Vec3(p.x(), p.y(), p.z()));
}

Vec3 toVec3(const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); }

SimTK::MassProperties toSimbody(const osclab::MassProperties& mp) {
    const Eigen::Matrix3d& I = mp.inertia_com;
    const Inertia I_com(Vec3(I(0, 0), I(1, 1), I(2, 2)), Vec3(I(0, 1), I(0, 2), I(1, 2)));
    const Vec3 com = toVec3(mp.com);
    return SimTK::MassProperties(mp.mass, com, I_com.shiftFromMassCenter(com, mp.mass));
}

void checkSize(const char* what, Eigen::Index got, int expected) {
    if (got != expected) {
        throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(expected) +
                                    " values, got " + std::to_string(got));
    }
}

// ---------------------------------------------------------------------------------------------
// Exact constant joint-space inertia without constraints or extra states.
//
// Realized after every other force subsystem, it sees the system's total applied forces
// (mobility and body, gravity included). With r = f_applied − b (the negated inverse-dynamics
// residual at q̈ = 0) the true acceleration is q̈ = (M_rigid + M_add)⁻¹ r; adding the generalized
// force f = −M_add q̈ makes Simbody's own forward dynamics M_rigid q̈' = r + f produce exactly
// that q̈. Cost per evaluation: the residual and M_rigid from the realized body poses
// (SerialChainDynamics, O(n) and O(n²)) and an n×n Cholesky; nothing allocated.
class JointInertiaGuts : public ForceSubsystem::Guts {
  public:
    JointInertiaGuts(const Plant& plant, Eigen::MatrixXd M_add)
        : ForceSubsystem::Guts("osclab joint-space inertia", "1.0"),
          plant_(plant),
          M_add_(std::move(M_add)) {}

    Subsystem::Guts* cloneImpl() const override { return new JointInertiaGuts(*this); }

    int realizeSubsystemTopologyImpl(State& state) const override {
        const int n = static_cast<int>(M_add_.rows());
        Scratch scratch(n, static_cast<int>(plant_.dynamicBodies().size()));
        scratch_index_ = allocateCacheEntry(state, Stage::Dynamics, new Value<Scratch>(scratch));
        return 0;
    }

    // The residual r = M_rigid·0 + b − τ_applied of the rigid tree, with τ_applied the total
    // mobility forces and the rigid-body forces (gravity) mapped to the joints, all computed here
    // from the realized body poses (SerialChainDynamics, no Simbody operator and no allocation).
    // The true accelerations are q̈ = −(M_rigid + M_add)⁻¹ r; subtracting M_add q̈ from the mobility
    // forces makes Simbody's rigid-tree solve produce exactly them.
    int realizeSubsystemDynamicsImpl(const State& state) const override {
        const MultibodySystem& mbs = getMultibodySystem();
        Vector& mobility = mbs.updMobilityForces(state, Stage::Dynamics);
        const Vector_<SpatialVec>& body_forces = mbs.getRigidBodyForces(state, Stage::Dynamics);
        Scratch& w = Value<Scratch>::updDowncast(updCacheEntry(state, scratch_index_));
        const int n = static_cast<int>(M_add_.rows());
        const auto& bodies = plant_.dynamicBodies();
        const Vector& u = state.getU();
        for (int i = 0; i < n; ++i) w.dq[i] = u[i];
        plant_.readChainGeometry(state, w.chain);
        for (std::size_t k = 0; k < bodies.size(); ++k) {
            // the body's spatial force: moment about the ground origin and force, ground frame
            const Vec3& p = bodies[k].mobod.getBodyTransform(state).p();
            const SpatialVec& F = body_forces[bodies[k].mobod.getMobilizedBodyIndex()];
            const Eigen::Vector3d f(F[1][0], F[1][1], F[1][2]);
            w.force_moment[k] = Eigen::Vector3d(F[0][0], F[0][1], F[0][2]) +
                                Eigen::Vector3d(p[0], p[1], p[2]).cross(f);
            w.force[k] = f;
        }
        // τ_i = S_iᵀ Σ_{bodies moved by joint i} F (moments about the ground origin)
        Eigen::Vector3d moment = Eigen::Vector3d::Zero(), force = Eigen::Vector3d::Zero();
        std::size_t k = bodies.size();
        for (int i = n - 1; i >= 0; --i) {
            while (k > 0 && bodies[k - 1].joint >= i) {
                --k;
                moment += w.force_moment[k];
                force += w.force[k];
            }
            const Eigen::Vector3d& z = w.chain.axis[static_cast<std::size_t>(i)];
            const Eigen::Vector3d& o = w.chain.origin[static_cast<std::size_t>(i)];
            w.tau_body[i] = z.dot(moment) + o.cross(z).dot(force);
        }
        w.chain.updateInertias();
        w.chain.computeMassMatrix(w.M_total);
        w.M_total += M_add_;
        w.chain.computeVelocityProducts(w.dq);
        w.chain.computeBias(w.b);
        for (int i = 0; i < n; ++i) w.qdd[i] = -(w.b[i] - mobility[i] - w.tau_body[i]);
        w.llt.compute(w.M_total);
        w.llt.solveInPlace(w.qdd);
        for (int i = 0; i < n; ++i) mobility[i] -= M_add_.row(i).dot(w.qdd);
        return 0;
    }

    Real calcPotentialEnergy(const State&) const override { return 0; }

  private:
    struct Scratch {
        Scratch(int n, int bodies)
            : chain(n, bodies),
              dq(n),
              b(n),
              tau_body(n),
              qdd(n),
              M_total(n, n),
              llt(n),
              force_moment(static_cast<std::size_t>(bodies)),
              force(static_cast<std::size_t>(bodies)) {}
        SerialChainDynamics chain;
        Eigen::VectorXd dq, b, tau_body, qdd;
        Eigen::MatrixXd M_total;
        Eigen::LLT<Eigen::MatrixXd> llt;
        std::vector<Eigen::Vector3d> force_moment, force;
    };
    const Plant& plant_;
    Eigen::MatrixXd M_add_;
    mutable CacheEntryIndex scratch_index_;
};

class JointInertiaSubsystem : public ForceSubsystem {
  public:
    JointInertiaSubsystem(MultibodySystem& system, const Plant& plant, Eigen::MatrixXd M_add) {
        adoptSubsystemGuts(new JointInertiaGuts(plant, std::move(M_add)));
        system.addForceSubsystem(*this);
    }
};

// Joint friction, link side: applies −τ_f(q̇) at every joint (Friction.h).
class FrictionForce : public Force::Custom::Implementation {
  public:
    FrictionForce(const RobotModel& model, std::vector<MobilizedBody> bodies)
        : model_(model), bodies_(std::move(bodies)) {}

    void calcForce(const State& state, Vector_<SpatialVec>&, Vector_<Vec3>&,
                   Vector& mobility) const override {
        for (std::size_t i = 0; i < bodies_.size(); ++i) {
            const double dq = bodies_[i].getOneU(state, MobilizerUIndex(0));
            const double tau =
                frictionTorque(model_.joints[i].friction, model_.friction_smoothing, dq);
            bodies_[i].applyOneMobilityForce(state, MobilizerUIndex(0), -tau, mobility);
        }
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }

  private:
    const RobotModel& model_;
    std::vector<MobilizedBody> bodies_;
};

}  // namespace

// The actuator: applies the held command (joint torques and fallback flag, discrete variables) or,
// with a continuous source, the source's command at the state being realized, kept in a cache
// entry of that state; clamped to the model's torque limits when they are on (a discrete
// variable too). Everything that changes lives in the State.
class Plant::Actuator : public Force::Custom::Implementation {
  public:
    Actuator(const GeneralForceSubsystem& forces, const RobotModel& model,
             std::vector<MobilizedBody> bodies)
        : forces_(forces), model_(model), bodies_(std::move(bodies)) {}

    void realizeTopology(State& state) const override {
        const int n = model_.dof();
        torque_index_ = forces_.allocateDiscreteVariable(state, Stage::Dynamics,
                                                         new Value<Vector>(Vector(n, 0.0)));
        fallback_index_ =
            forces_.allocateDiscreteVariable(state, Stage::Report, new Value<bool>(false));
        limit_index_ =
            forces_.allocateDiscreteVariable(state, Stage::Dynamics, new Value<bool>(false));
        Command zero{Eigen::VectorXd::Zero(n), false};
        continuous_index_ =
            forces_.allocateCacheEntry(state, Stage::Dynamics, new Value<Command>(zero));
    }

    void calcForce(const State& state, Vector_<SpatialVec>&, Vector_<Vec3>&,
                   Vector& mobility) const override {
        const bool limit = limitsOn(state);
        const Command* c = nullptr;
        if (source_ != nullptr) {
            Command& cache = updContinuous(state);
            source_->command(state, cache);
            c = &cache;
        }
        const Vector& held = commanded(state);
        for (std::size_t i = 0; i < bodies_.size(); ++i) {
            const double t = c ? c->tau[static_cast<Eigen::Index>(i)] : held[static_cast<int>(i)];
            bodies_[i].applyOneMobilityForce(state, MobilizerUIndex(0), limit ? clamp(i, t) : t,
                                             mobility);
        }
    }
    void setSource(const CommandSource* source) { source_ = source; }
    bool continuous() const { return source_ != nullptr; }
    // Joint i's applied torque: held, or the source's command computed in calcForce for this
    // state's realization (Dynamics).
    double applied(const State& state, int i) const {
        const double t = source_ != nullptr ? continuousCommand(state).tau[i] : commanded(state)[i];
        return limitsOn(state) ? clamp(static_cast<std::size_t>(i), t) : t;
    }
    // Every joint's: the held command and the limits' switch looked up once (applied() per
    // joint looks both up each time).
    void applied(const State& state, Eigen::VectorXd& out) const {
        const bool limit = limitsOn(state);
        const auto clampAll = [&](const auto& tau) {
            for (int i = 0; i < model_.dof(); ++i)
                out[i] = limit ? clamp(static_cast<std::size_t>(i), tau[i]) : tau[i];
        };
        if (source_ != nullptr) {
            clampAll(continuousCommand(state).tau);
        } else {
            clampAll(commanded(state));
        }
    }
    bool fallback(const State& state) const {
        return source_ != nullptr
                   ? continuousCommand(state).fallback
                   : Value<bool>::downcast(forces_.getDiscreteVariable(state, fallback_index_));
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }

    double clamp(std::size_t i, double tau) const {
        const double lim = model_.joints[i].torque_limit;
        return tau > lim ? lim : (tau < -lim ? -lim : tau);
    }
    void hold(State& s, const Eigen::VectorXd& tau, bool fallback) const {
        Vector& v = Value<Vector>::updDowncast(forces_.updDiscreteVariable(s, torque_index_));
        for (int i = 0; i < model_.dof(); ++i) v[i] = tau[i];
        Value<bool>::updDowncast(forces_.updDiscreteVariable(s, fallback_index_)) = fallback;
    }
    bool limitsOn(const State& s) const {
        return Value<bool>::downcast(forces_.getDiscreteVariable(s, limit_index_));
    }
    void setLimitsOn(State& s, bool on) const {
        Value<bool>::updDowncast(forces_.updDiscreteVariable(s, limit_index_)) = on;
    }

  private:
    const Vector& commanded(const State& s) const {
        return Value<Vector>::downcast(forces_.getDiscreteVariable(s, torque_index_));
    }
    const Command& continuousCommand(const State& s) const {
        if (s.getSystemStage() < Stage::Dynamics) {
            throw std::logic_error(
                "Plant::appliedTorque: with a continuous source the state must be realized to "
                "Dynamics, it is at " +
                s.getSystemStage().getName());
        }
        return Value<Command>::downcast(forces_.getCacheEntry(s, continuous_index_));
    }
    Command& updContinuous(const State& s) const {
        return Value<Command>::updDowncast(forces_.updCacheEntry(s, continuous_index_));
    }

    const GeneralForceSubsystem& forces_;
    const RobotModel& model_;
    std::vector<MobilizedBody> bodies_;
    mutable DiscreteVariableIndex torque_index_, fallback_index_, limit_index_;
    mutable CacheEntryIndex continuous_index_;
    const CommandSource* source_ = nullptr;
};

// Energy flowing in and out of the arm, integrated as two auxiliary states z (so every integrator,
// CVODE included, integrates them with the motion): z₀ = W = ∫ Γ·q̇ dt (actuators),
// z₁ = W_f = ∫ −τ_f(q̇)·q̇ dt (friction, ≤ 0, zero while friction is off).
class EnergyFlowGuts : public Subsystem::Guts {
  public:
    EnergyFlowGuts(const Plant& plant, const Plant::Actuator& actuator)
        : Subsystem::Guts("osclab energy flow", "1.0"), plant_(plant), actuator_(actuator) {}
    Subsystem::Guts* cloneImpl() const override { return new EnergyFlowGuts(*this); }
    int realizeSubsystemTopologyImpl(State& state) const override {
        allocateZ(state, Vector(2, 0.0));
        return 0;
    }
    int realizeSubsystemAccelerationImpl(const State& state) const override {
        Vector& zdot = updZDot(state);
        double power = 0.0, friction = 0.0;
        const bool friction_on = plant_.frictionEnabled(state);
        for (int i = 0; i < plant_.dof(); ++i) {
            const double dq = plant_.jointBody(i).getOneU(state, MobilizerUIndex(0));
            power += actuator_.applied(state, i) * dq;
            if (friction_on) {
                friction -= osclab::frictionTorque(plant_.model().joints[i].friction,
                                                   plant_.model().friction_smoothing, dq) *
                            dq;
            }
        }
        zdot[0] = power;
        zdot[1] = friction;
        return 0;
    }

  private:
    const Plant& plant_;
    const Plant::Actuator& actuator_;
};

class EnergyFlowSubsystem : public Subsystem {
  public:
    EnergyFlowSubsystem(System& system, Subsystem::Guts* g) {
        adoptSubsystemGuts(g);
        system.adoptSubsystem(*this);
    }
};

Plant::Plant(RobotModel model, Scene scene)
    : model_(std::move(model)),
      structure_([this]() -> const RobotModel& {
          if (model_.dof() == 0) throw std::invalid_argument("Plant: the model has no joints");
          return model_;
      }()),
      matter_(system_),
      forces_(system_) {
    const int n = model_.dof();
    const RealizedInertias& realized = structure_.realized();

    // Links: a Pin (revolute) or Slider (prismatic) per joint, whose F frame (in the parent link)
    // and M frame (in the child) place the joint so that the child's body frame is the link frame.
    MobilizedBody parent = matter_.updGround();
    for (int i = 0; i < n; ++i) {
        Transform X_PF, X_BM;
        mobilizerFrames(i, X_PF, X_BM);
        Body::Rigid body(toSimbody(realized.link[i]));
        MobilizedBody joint;
        if (structure_.isPrismatic(i)) {
            joint = MobilizedBody::Slider(parent, X_PF, body, X_BM);
        } else {
            joint = MobilizedBody::Pin(parent, X_PF, body, X_BM);
        }
        joint_bodies_.push_back(joint);
        X_BM_.push_back(X_BM);
        dynamic_bodies_.push_back({joint, i});
        parent = joint;
    }

    // Tool and operational frame.
    const Transform X_last_tool = toTransform(Eigen::Isometry3d(model_.tool.T_last_tool));
    if (model_.tool.has_body) {
        Body::Rigid tool(toSimbody(model_.tool.body));
        operational_body_ = MobilizedBody::Weld(parent, X_last_tool, tool, Transform());
        dynamic_bodies_.push_back({operational_body_, n - 1});
        X_BT_ = Transform(toVec3(model_.tool.p_tool_op));  // tool axes, tip offset
        X_BS_ = Transform();
    } else {
        operational_body_ = parent;
        X_BT_ = Transform(X_last_tool.R(), X_last_tool * toVec3(model_.tool.p_tool_op));
        X_BS_ = X_last_tool;
    }

    Force::Gravity(forces_, matter_, toVec3(model_.gravity));

    Force::Custom friction(forces_, new FrictionForce(model_, joint_bodies_));  // forces_ owns it
    friction.setDisabledByDefault(true);
    friction_index_ = friction.getForceIndex();

    for (int i = 0; i < n; ++i) {
        const Joint& j = model_.joints[i];
        if (!std::isfinite(j.q_min) && !std::isfinite(j.q_max)) continue;
        const double lo = std::isfinite(j.q_min) ? j.q_min : -1e30;
        const double hi = std::isfinite(j.q_max) ? j.q_max : 1e30;
        Force::MobilityLinearStop stop(forces_, joint_bodies_[i], MobilizerQIndex(0),
                                       model_.joint_stops.stiffness, model_.joint_stops.dissipation,
                                       lo, hi);
        stop.setDisabledByDefault(true);
        stop_indices_.push_back(stop.getForceIndex());
    }

    auto* actuator = new Actuator(forces_, model_, joint_bodies_);  // forces_ takes ownership
    Force::Custom actuator_handle(forces_, actuator);
    actuator_index_ = actuator_handle.getForceIndex();
    actuator_ = actuator;

    energy_flow_ = EnergyFlowSubsystem(system_, new EnergyFlowGuts(*this, *actuator))
                       .getMySubsystemIndex();  // the system owns the subsystem

    if (!scene.empty()) {
        contact_ = std::make_unique<PlantContact>(system_, matter_, operational_body_, X_BT_, X_BS_,
                                                  std::move(scene));
    }

    // Must be the last force subsystem: it reads the totals of all the others.
    if (realized.M_add.cwiseAbs().maxCoeff() > 0.0)
        JointInertiaSubsystem(system_, *this, realized.M_add);
}

Plant::~Plant() = default;

void Plant::mobilizerFrames(int i, Transform& X_PF, Transform& X_BM) const {
    if (model_.geometry == Geometry::Dh) {
        const DhRow& row = model_.joints[i].dh;
        if (model_.convention == DhConvention::Modified) {
            // RotX(α) TransX(a) [RotZ(θ)] TransZ(d): TransZ commutes with RotZ, so it goes in F.
            X_PF = toTransform(dhTransform(DhConvention::Modified, row, 0.0));
            X_BM = Transform();
        } else {
            // [RotZ(θ)] TransZ(d) TransX(a) RotX(α): the offset rotation in F, the rest in M.
            X_PF = Transform(Rotation(row.theta_offset, ZAxis), Vec3(0));
            DhRow rest = row;
            rest.theta_offset = 0.0;
            X_BM = ~toTransform(dhTransform(DhConvention::Standard, rest, 0.0));
        }
        return;
    }
    // X_PB = X_PJ · motion(q) · X_ML with motion about (along) u = R_u·z (R_u·x): F = X_PJ·R_u and
    // M = X_ML⁻¹·R_u, since the Pin turns about F's z (the Slider slides along F's x).
    const JointFrame& f = model_.joints[i].frame;
    const Rotation R_u = structure_.isPrismatic(i) ? Rotation(UnitVec3(toVec3(f.axis)), XAxis)
                                                   : Rotation(UnitVec3(toVec3(f.axis)), ZAxis);
    X_PF = toTransform(f.X_PJ) * Transform(R_u);
    X_BM = toTransform(f.X_ML.inverse()) * Transform(R_u);
}

const MobilizedBody& Plant::jointBody(int i) const { return joint_bodies_.at(i); }

void Plant::placeChainBody(std::size_t k, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB,
                           SerialChainDynamics& chain) const {
    assert(k < dynamic_bodies_.size() && chain.body.size() == dynamic_bodies_.size());
    structure_.placeBody(k, R_WB, p_WB, chain);  // its axes are the mobilizers' (tested)
}

void Plant::readChainGeometry(const State& state, SerialChainDynamics& chain) const {
    for (std::size_t k = 0; k < dynamic_bodies_.size(); ++k) {
        const Transform& X_GB = dynamic_bodies_[k].mobod.getBodyTransform(state);
        Eigen::Matrix3d R;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) R(r, c) = X_GB.R()[r][c];
        const Vec3& p = X_GB.p();
        placeChainBody(k, R, Eigen::Vector3d(p[0], p[1], p[2]), chain);
    }
}
const MobilizedBody& Plant::operationalBody() const { return operational_body_; }

State Plant::makeState() const {
    State state = system_.realizeTopology();
    system_.realizeModel(state);
    system_.realize(state, Stage::Instance);
    // Joint i's q and u are the State's Q[i] and U[i]: the accessors below (and the servo, the
    // steppers' and the watch's reads of Q and U) index them directly.
    const SubsystemIndex matter = matter_.getMySubsystemIndex();
    bool ordered = state.getQStart(matter) == 0 && state.getUStart(matter) == 0;
    for (int i = 0; i < dof() && ordered; ++i) {
        const MobilizedBody& b = joint_bodies_[static_cast<std::size_t>(i)];
        ordered = b.getNumQ(state) == 1 && b.getNumU(state) == 1 && b.getFirstQIndex(state) == i &&
                  b.getFirstUIndex(state) == i;
    }
    ordered = ordered && state.getQ().hasContiguousData() && state.getU().hasContiguousData();
    if (!ordered)
        throw std::logic_error("Plant::makeState: the joints' q and u are not the State's first");
    return state;
}

void Plant::setJointState(State& state, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
    checkSize("Plant::setJointState q", q.size(), dof());
    checkSize("Plant::setJointState dq", dq.size(), dof());
    double* Q = state.updQ().updContiguousScalarData();  // joint i's at [i] (makeState)
    for (int i = 0; i < dof(); ++i) Q[i] = q[i];
    double* U = state.updU().updContiguousScalarData();
    for (int i = 0; i < dof(); ++i) U[i] = dq[i];
}

Eigen::VectorXd Plant::q(const State& state) const {
    Eigen::VectorXd out(dof());
    q(state, out);
    return out;
}

void Plant::q(const State& state, Eigen::VectorXd& out) const {
    if (out.size() != dof()) out.resize(dof());
    const double* Q = state.getQ().getContiguousScalarData();  // joint i's at [i] (makeState)
    for (int i = 0; i < dof(); ++i) out[i] = Q[i];
}

Eigen::VectorXd Plant::dq(const State& state) const {
    Eigen::VectorXd out(dof());
    dq(state, out);
    return out;
}

void Plant::dq(const State& state, Eigen::VectorXd& out) const {
    if (out.size() != dof()) out.resize(dof());
    const double* U = state.getU().getContiguousScalarData();  // joint i's at [i] (makeState)
    for (int i = 0; i < dof(); ++i) out[i] = U[i];
}

void Plant::setCommandedTorque(State& state, const Eigen::VectorXd& tau, bool fallback) const {
    checkSize("Plant::setCommandedTorque", tau.size(), dof());
    actuator_->hold(state, tau, fallback);
}

Eigen::VectorXd Plant::appliedTorque(const State& state) const {
    Eigen::VectorXd out(dof());
    appliedTorque(state, out);
    return out;
}

void Plant::appliedTorque(const State& state, Eigen::VectorXd& out) const {
    if (out.size() != dof()) out.resize(dof());
    actuator_->applied(state, out);
}

bool Plant::commandUsedFallback(const State& state) const { return actuator_->fallback(state); }

Eigen::VectorXd Plant::clampToLimits(const Eigen::VectorXd& tau, int* clamped) const {
    checkSize("Plant::clampToLimits", tau.size(), dof());
    Eigen::VectorXd out(dof());
    int count = 0;
    for (int i = 0; i < dof(); ++i) {
        out[i] = actuator_->clamp(i, tau[i]);
        count += out[i] != tau[i];
    }
    if (clamped != nullptr) *clamped = count;
    return out;
}

void Plant::setContinuousSource(const CommandSource* source) { actuator_->setSource(source); }

void Plant::setFrictionEnabled(State& state, bool on) const {
    forces_.setForceIsDisabled(state, friction_index_, !on);
}
bool Plant::frictionEnabled(const State& state) const {
    return !forces_.isForceDisabled(state, friction_index_);
}
void Plant::setJointLimitsEnabled(State& state, bool on) const {
    for (ForceIndex ix : stop_indices_) forces_.setForceIsDisabled(state, ix, !on);
}
bool Plant::jointLimitsEnabled(const State& state) const {
    return !stop_indices_.empty() && !forces_.isForceDisabled(state, stop_indices_.front());
}
void Plant::setTorqueLimitsEnabled(State& state, bool on) const {
    actuator_->setLimitsOn(state, on);
}
bool Plant::torqueLimitsEnabled(const State& state) const { return actuator_->limitsOn(state); }

double Plant::actuatorWork(const State& state) const {
    return system_.getSubsystem(energy_flow_).getZ(state)[0];
}

double Plant::frictionWork(const State& state) const {
    return system_.getSubsystem(energy_flow_).getZ(state)[1];
}

void Plant::setEnergyFlow(State& state, double actuator_work, double friction_work) const {
    Vector& z = system_.getSubsystem(energy_flow_).updZ(state);
    z[0] = actuator_work;
    z[1] = friction_work;
}

double Plant::kineticEnergy(const State& state) const {
    system_.realize(state, Stage::Velocity);
    const Eigen::VectorXd v = dq(state);
    return system_.calcKineticEnergy(state) + 0.5 * v.dot(M_add() * v);
}

double Plant::potentialEnergy(const State& state) const {
    system_.realize(state, Stage::Dynamics);
    return system_.calcPotentialEnergy(state);
}

ContactReading Plant::contact(const State& state) const {
    return contact_ ? contact_->read(state) : ContactReading{};
}

double Plant::contactDissipation(const State& state) const {
    return contact_ ? contact_->dissipatedEnergy(state) : 0.0;
}

ConstraintErrors constraintErrors(const SimTK::MultibodySystem& system, const State& state) {
    system.realize(state, Stage::Velocity);
    ConstraintErrors e;
    const SimTK::SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
    for (SimTK::ConstraintIndex c(0); c < matter.getNumConstraints(); ++c) {
        e.constraints += matter.getConstraint(c).isDisabled(state) ? 0 : 1;
    }
    const SimTK::Vector& qerr = state.getQErr();
    const SimTK::Vector& uerr = state.getUErr();
    for (int i = 0; i < qerr.size(); ++i) e.position = std::max(e.position, std::abs(qerr[i]));
    for (int i = 0; i < uerr.size(); ++i) e.velocity = std::max(e.velocity, std::abs(uerr[i]));
    return e;
}

ConstraintErrors Plant::constraintErrors(const State& state) const {
    return osclab::constraintErrors(system_, state);
}

Eigen::VectorXd Plant::frictionTorque(const Eigen::VectorXd& dq) const {
    checkSize("Plant::frictionTorque", dq.size(), dof());
    Eigen::VectorXd out(dof());
    for (int i = 0; i < dof(); ++i) {
        out[i] =
            osclab::frictionTorque(model_.joints[i].friction, model_.friction_smoothing, dq[i]);
    }
    return out;
}

}  // namespace osclab
