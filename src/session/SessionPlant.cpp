// The Session's true arm (the plant beside the controller's model, its payload and link
// errors), the plant's switches, the integrator and the servo, and reset (session/Session.h).
#include <filesystem>

#include "model/ModelFile.h"
#include "model/ModelPerturbation.h"
#include "session/SessionImpl.h"
#include "session/ValueRanges.h"

namespace osclab {

using detail::onOff;

// ---- the true arm (the plant) beside the controller's model -------------------------------------

RobotModel Session::TrueArm::build(const RobotModel& model) const {
    RobotModel arm = file.empty() ? model : loadModelFile(file);
    for (const Perturbation& p : perturbations)
        arm = withPerturbedLink(arm, p.joint, p.property, p.factor);
    return withPayload(arm, payload_mass, payload_com);
}

// A new plant for the true arm `next`, the arm at rest where it is, time back at 0, under float;
// the settings (parameters, integrator, servo, policy, plant switches) kept. Refused, changing
// nothing, while a recorder is attached or when the arm cannot be built.
void Session::Impl::installTrueArm(const std::string& command, const TrueArm& next) {
    if (!recorders.empty())
        throw SessionError(command + ": stop the gather first (the plant is rebuilt)");
    const Simulation& old = *sim;
    std::unique_ptr<Simulation> s;
    try {
        const RobotModel arm = next.build(model);
        if (arm.dof() != model.dof()) {
            throw std::invalid_argument(arm.source_file + " has " + std::to_string(arm.dof()) +
                                        " joints, the model " + std::to_string(model.dof()));
        }
        s = makeSimulation(arm, old.options());
        if (!next.same()) s->setControllerModel(&model);
    } catch (const std::exception& e) {
        throw SessionError(command + ": " + e.what());
    }
    s->setInterruptFlag(interrupt);
    s->setTorqueLimits(old.plant().torqueLimitsEnabled(old.state()));
    s->setFriction(old.plant().frictionEnabled(old.state()));
    s->setJointLimits(old.plant().jointLimitsEnabled(old.state()));
    s->setPolicy(old.policy());
    s->setParameters(params);
    s->setConfiguration(old.plant().q(old.state()));
    sim = std::move(s);
    true_arm = next;
}

void Session::setPayload(double mass, const Eigen::Vector3d& com) {
    const CallGuard guard(*this, "setPayload");
    const std::string line = "payload " + detail::exact(mass) + " " + detail::exact(com.x()) + " " +
                             detail::exact(com.y()) + " " + detail::exact(com.z());
    m_->setting(line, [&] {
        TrueArm next = m_->true_arm;
        next.payload_mass = Impl::ranged("payload", "MASS", mass);
        // A mass too small to be a load (5e-324 kg) makes the tool body's inertia NaN.
        if (mass > 0 && mass < kMinPayloadMass) {
            throw SessionError("payload: MASS " + detail::num(mass) + " kg is below " +
                               detail::num(kMinPayloadMass) + " kg (0 for no payload)");
        }
        for (int i = 0; i < 3; ++i) Impl::ranged("payload", "C", com[i]);
        next.payload_com = com;
        m_->installTrueArm("payload", next);
    });
}

void Session::perturb(int joint, LinkProperty property, double factor) {
    const CallGuard guard(*this, "perturb");
    const std::string line = "perturb " + std::to_string(joint + 1) + " " +
                             linkPropertyName(property) + " " + detail::exact(factor);
    m_->setting(line, [&] {
        if (joint < 0 || joint >= m_->model.dof()) {
            throw SessionError("perturb: no link '" + std::to_string(joint + 1) + "' (1.." +
                               std::to_string(m_->model.dof()) + " or a joint's name)");
        }
        TrueArm next = m_->true_arm;
        next.perturbations.push_back({joint, property, Impl::ranged("perturb", "FACTOR", factor)});
        // The factors on one link's property multiply: their product stays in FACTOR's range
        // (154 times 0.01 would reach a mass of 0 and a NaN inertia).
        double product = 1;
        for (const TrueArm::Perturbation& p : next.perturbations)
            if (p.joint == joint && p.property == property) product *= p.factor;
        const ValueRange& range = valueRange("perturb", "FACTOR");
        if (!range.contains(product)) {
            throw SessionError("perturb: link " + std::to_string(joint + 1) + "'s " +
                               linkPropertyName(property) + " would be " + detail::num(product) +
                               " times the model's, outside " + range.text() +
                               " (the factors on one link multiply; reset or plant same to start "
                               "over)");
        }
        m_->installTrueArm("perturb", next);
    });
}

void Session::setPlant(const std::string& file) {
    const CallGuard guard(*this, "setPlant");
    // Logged with its absolute path, so that the line reruns from anywhere.
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
    m_->setting(file.empty() ? "plant same" : "plant " + (ec ? file : absolute.string()), [&] {
        TrueArm next;  // empty: no file, no payload, no perturbation
        next.file = file;
        m_->installTrueArm("plant", next);
    });
}

void Session::reset() {
    const CallGuard guard(*this, "reset");
    m_->elbow.reset();
    m_->matched_stiffness = false;
    m_->typed_rep = Representation::Quaternion;
    m_->plan.clear();
    m_->log.clear();  // a fresh session: the commands before it make nothing after it
    m_->warnings.clear();
    m_->resetSimulation();
}

// ---- plant effects, integrator and servo --------------------------------------------------------
// The simulation refuses what its integrator cannot do (rk4: continuous control, friction,
// stops): one line naming the command, and nothing changed.

namespace {
template <class F>
void simulationSetting(const char* command, F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        throw SessionError(std::string(command) + ": " + e.what());
    }
}
}  // namespace

void Session::setFriction(bool on) {
    const CallGuard guard(*this, "setFriction");
    m_->setting(std::string("friction ") + onOff(on),
                [&] { simulationSetting("friction", [&] { m_->sim->setFriction(on); }); });
}
void Session::setTorqueLimits(bool on) {
    const CallGuard guard(*this, "setTorqueLimits");
    m_->setting(std::string("torqlim ") + onOff(on),
                [&] { simulationSetting("torqlim", [&] { m_->sim->setTorqueLimits(on); }); });
}
void Session::setJointLimits(bool on) {
    const CallGuard guard(*this, "setJointLimits");
    m_->setting(std::string("jlimit ") + onOff(on),
                [&] { simulationSetting("jlimit", [&] { m_->sim->setJointLimits(on); }); });
}

void Session::setIntegrator(const std::string& name, std::optional<double> accuracy) {
    const CallGuard guard(*this, "setIntegrator");
    m_->setting("integrator " + name + (accuracy ? " " + detail::exact(*accuracy) : ""), [&] {
        const double acc = accuracy ? Impl::ranged("integrator", "ACCURACY", *accuracy)
                                    : m_->sim->options().accuracy;
        simulationSetting("integrator", [&] { m_->sim->setIntegrator(name, acc); });
    });
}

void Session::setServoRate(double hz) {
    const CallGuard guard(*this, "setServoRate");
    m_->setting("servo " + detail::exact(hz), [&] {
        Impl::ranged("servo", "HZ", hz);
        simulationSetting("servo", [&] {
            m_->sim->setServoRate(hz);
            m_->sim->setSampled(true);
        });
    });
}

void Session::setDivergence(double rad_per_s) {
    const CallGuard guard(*this, "setDivergence");
    m_->setting(rad_per_s == 0 ? std::string("divergence limits")
                               : "divergence " + detail::exact(rad_per_s),
                [&] {
                    if (rad_per_s != 0) Impl::ranged("divergence", "SPEED", rad_per_s);
                    simulationSetting("divergence",
                                      [&] { m_->sim->setDivergenceBound(rad_per_s); });
                });
}

double Session::divergence() const {
    const CallGuard guard(*this, "divergence");
    return m_->sim->options().divergence;
}

const std::vector<std::string>& Session::warnings() const {
    const CallGuard guard(*this, "warnings");
    return m_->warnings;
}

void Session::setServoDelay(int ticks) {
    const CallGuard guard(*this, "setServoDelay");
    m_->setting("servo delay " + std::to_string(ticks), [&] {
        Impl::ranged("servo", "N", ticks);
        simulationSetting("servo delay", [&] { m_->sim->setServoDelay(ticks); });
    });
}

void Session::setContinuous() {
    const CallGuard guard(*this, "setContinuous");
    m_->setting("servo continuous",
                [&] { simulationSetting("servo", [&] { m_->sim->setSampled(false); }); });
}

void Session::setPace(double rate) {
    const CallGuard guard(*this, "setPace");
    m_->pace = rate == 0 ? 0.0 : Impl::ranged("simspeed", "RATE", rate);
}

}  // namespace osclab
