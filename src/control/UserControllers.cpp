// A UserController among the servo's controllers (control/UserControllers.h).
#include "control/UserControllers.h"

#include <cmath>
#include <optional>
#include <sstream>

#include "model/Singularity.h"
#include "simulation/SimulationErrors.h"

namespace osclab {

ControllerParameters publicParameters(const ControlParameters& p) {
    ControllerParameters c;
    c.operational = p.operational_gains;
    c.joint = p.joint_gains;
    c.limits = p.limits;
    c.dqmax = p.dqmax;
    c.ddqmax = p.ddqmax;
    c.sbound = p.sbound;
    c.representation = p.representation;
    return c;
}

// ---- the input's view ---------------------------------------------------------------------------

ControllerInputView::ControllerInputView(const ControlInput& in,
                                         const ControllerParameters& parameters,
                                         const OpDynamicsPolicy* policy, Given given)
    : in_(in), parameters_(parameters), policy_(policy), given_(given) {}

OperationalVector ControllerInputView::pose(const OrientationParams* reference) const {
    return currentPose(parameters_.representation, in_.model, reference);
}

const Vector6d& ControllerInputView::twist() const {
    if (!cache_.twist) cache_.twist = in_.model.J * in_.model.dq;
    return *cache_.twist;
}

const Eigen::MatrixXd& ControllerInputView::N() const {
    if (!cache_.N) {
        const int n = dof();
        cache_.N = Eigen::MatrixXd::Identity(n, n) - in_.model.Jbar * in_.model.J;
    }
    return *cache_.N;
}

const SingularityReport& ControllerInputView::report(bool sigma) const {
    if (given_ == Given::Full || (given_ == Given::Flags && !sigma)) return in_.singularity;
    if (sigma) {
        if (!cache_.full) cache_.full = computeSingularities(in_.model, parameters_.sbound);
        return *cache_.full;
    }
    if (cache_.full) return *cache_.full;
    if (!cache_.flags) cache_.flags = computeSingularityFlags(in_.model, parameters_.sbound);
    return *cache_.flags;
}

double ControllerInputView::sigmaMin() const { return report(true).sigma_min; }

const SingularityFlags& ControllerInputView::singular() const {
    if (!cache_.singular) {
        const SingularityReport& r = report(false);
        SingularityFlags f;
        f.any = r.singular();
        f.wrist = r.wrist_lock;
        f.elbow = r.elbow_lock;
        f.head = r.head_lock;
        f.named = r.has_named;
        cache_.singular = f;
    }
    return *cache_.singular;
}

bool ControllerInputView::opDynamics(const Vector6d& F, Eigen::VectorXd& tau) const {
    if (policy_ == nullptr) throw std::logic_error("opDynamics: the session has no policy");
    // The policy reads the report the servo would have computed for it: the flags, or with
    // σ_min when it reads σ_min.
    const ControlInput in{in_.t,      in_.model, in_.q, report(policy_->readsSigmaMin()),
                          in_.wrench, in_.memory};
    bool fallback = false;
    policy_->torque(in, F, fallback, tau);
    return fallback;
}

const Vector6d& ControllerInputView::sensedWrench() const {
    static const Vector6d zero = Vector6d::Zero();
    return in_.wrench != nullptr ? *in_.wrench : zero;
}

const ControllerMemory& ControllerInputView::memory() const {
    static const ControllerMemory none;
    return in_.memory != nullptr ? *in_.memory : none;
}

// ---- the controller -----------------------------------------------------------------------------

namespace {

std::string at(double t) {
    std::ostringstream s;
    s.precision(9);
    s << t;
    return s.str();
}

class UserControllerAdapter : public Controller {
  public:
    UserControllerAdapter(std::string name, std::string origin,
                          std::unique_ptr<UserController> controller,
                          const ControllerParameters& parameters,
                          std::shared_ptr<const OpDynamicsPolicy> policy)
        : name_(std::move(name)),
          origin_(std::move(origin)),
          controller_(std::move(controller)),
          parameters_(parameters),
          policy_(std::move(policy)) {}

    // f() with a failure's message naming the controller, `what` (may be empty) and the time.
    template <class F>
    auto guarded(double t, const char* what, F f) const {
        try {
            return f();
        } catch (const ControllerError&) {
            throw;
        } catch (const SimulationInterrupted&) {  // the run's interrupt, in the controller's call
            throw;
        } catch (const std::exception& e) {
            throw failure(t, *what ? std::string(what) + ": " + e.what() : e.what());
        }
    }

    // A built-in law on the interface (makeBuiltInController): its mode, its torques unchecked.
    void asBuiltIn(ControlMode mode) {
        mode_ = mode;
        checked_ = false;
    }
    ControlMode mode() const override { return mode_; }
    // The one line a bad tick stops the run with: the controller, its origin and the time.
    ControllerError failure(double t, const std::string& what) const {
        return ControllerError(name_ + " (" + origin_ + "): at t = " + at(t) + " s: " + what);
    }
    std::string name() const override { return name_; }
    std::string origin() const override { return origin_; }

    void command(const ControlInput& in, ControllerWorkspace& ws, Command& out) const override {
        const int n = static_cast<int>(in.q.size());
        ControllerOutput& o = ws.user;  // sized once: no allocation per tick
        if (o.tau.size() != n) o.tau.resize(n);
        o.tau.setZero();
        o.fallback = false;
        const ControllerInputView view(in, parameters_, policy_.get());
        guarded(in.t, "", [&] {
            controller_->torques(view, o);
            return 0;
        });
        if (o.tau.size() != n) {
            throw failure(in.t, "torques of size " + std::to_string(o.tau.size()) +
                                    ", the arm has " + std::to_string(n) + " joints");
        }
        for (int i = 0; checked_ && i < n; ++i) {
            if (!std::isfinite(o.tau[i])) {
                throw failure(in.t, "torque " + std::to_string(i + 1) + " is " +
                                        (std::isnan(o.tau[i]) ? "NaN" : "infinite"));
            }
        }
        out.tau = o.tau;
        out.fallback = o.fallback;
    }

    DesiredState desired(double t) const override {
        DesiredMotion m;
        const bool has =
            guarded(t, "its desired motion", [&] { return controller_->desired(t, m); });
        return has ? desiredState(m) : DesiredState{};
    }

    NullSpaceTerms nullSpaceTerms(const ControlInput& in) const override {
        const ControllerInputView view(in, parameters_, policy_.get());
        const Eigen::VectorXd tau0 = guarded(in.t, "its null-space torque",
                                             [&] { return controller_->nullSpaceTorque(view); });
        NullSpaceTerms t;
        if (tau0.size() != in.q.size()) return t;
        t.torque_norm = tau0.norm();
        t.power = tau0.dot(in.model.dq);
        t.self_motion = (view.N() * in.model.dq).norm();
        return t;
    }

    bool operationalForce(const ControlInput& in, Vector6d& F) const override {
        const ControllerInputView view(in, parameters_, policy_.get());
        return guarded(in.t, "its operational force",
                       [&] { return controller_->operationalForce(view, F); });
    }
    bool hasMemory() const override { return controller_->hasMemory(); }
    ControllerMemory initialMemory(const ControlInput& in,
                                   const ControllerMemory& previous) const override {
        const ControllerInputView view(in, parameters_, policy_.get());
        return guarded(in.t, "its initial memory",
                       [&] { return controller_->initialMemory(view, previous); });
    }
    void updateMemory(const ControlInput& in, double period, ControllerMemory& m) const override {
        const ControllerInputView view(in, parameters_, policy_.get());
        guarded(in.t, "its memory", [&] {
            controller_->updateMemory(view, period, m);
            return 0;
        });
    }
    Eigen::Vector3d desiredForce(const ControllerMemory& m) const override {
        return controller_->desiredForce(m);
    }
    const ForceTask* forceTask() const override { return controller_->forceTask(); }
    bool retuneForceTask(const ForceTask& task) override {
        return controller_->retuneForceTask(task);
    }

  private:
    ControlMode mode_ = ControlMode::User;
    bool checked_ = true;  // a NaN or inf torque is a ControllerError (a user's law)
    std::string name_, origin_;
    std::unique_ptr<UserController> controller_;
    ControllerParameters parameters_;
    std::shared_ptr<const OpDynamicsPolicy> policy_;
};

}  // namespace

std::unique_ptr<Controller> makeUserController(std::string name, std::string origin,
                                               std::unique_ptr<UserController> controller,
                                               const ControllerParameters& parameters,
                                               std::shared_ptr<const OpDynamicsPolicy> policy) {
    if (!controller) throw std::invalid_argument(name + ": the declaration made no controller");
    return std::make_unique<UserControllerAdapter>(
        std::move(name), std::move(origin), std::move(controller), parameters, std::move(policy));
}

std::unique_ptr<Controller> makeBuiltInController(ControlMode mode,
                                                  std::unique_ptr<UserController> law,
                                                  const ControllerParameters& parameters,
                                                  std::shared_ptr<const OpDynamicsPolicy> policy) {
    auto c = std::make_unique<UserControllerAdapter>(modeName(mode), "built-in", std::move(law),
                                                     parameters, std::move(policy));
    c->asBuiltIn(mode);
    return c;
}

DesiredState desiredState(const DesiredMotion& m) {
    DesiredState d;
    d.operational = m.operational;
    d.x = m.x;
    d.twist = m.twist;
    d.q = m.q;
    d.dq = m.dq;
    d.end_time = m.end_time;
    return d;
}

std::string userControllerOrigin(const Controller& c) {
    return c.mode() == ControlMode::User ? c.origin() : std::string();
}

}  // namespace osclab
