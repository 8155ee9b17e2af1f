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
    const std::string line = "payload " + detail::exact(mass) + " " + detail::exact(com.x()) + " " +
                             detail::exact(com.y()) + " " + detail::exact(com.z());
    m_->setting(line, [&] {
        TrueArm next = m_->true_arm;
        next.payload_mass = Impl::ranged("payload", "MASS", mass);
        for (int i = 0; i < 3; ++i) Impl::ranged("payload", "C", com[i]);
        next.payload_com = com;
        m_->installTrueArm("payload", next);
    });
}

void Session::perturb(int joint, LinkProperty property, double factor) {
    const std::string line = "perturb " + std::to_string(joint + 1) + " " +
                             linkPropertyName(property) + " " + detail::exact(factor);
    m_->setting(line, [&] {
        if (joint < 0 || joint >= m_->model.dof()) {
            throw SessionError("perturb: no link '" + std::to_string(joint + 1) + "' (1.." +
                               std::to_string(m_->model.dof()) + " or a joint's name)");
        }
        TrueArm next = m_->true_arm;
        next.perturbations.push_back({joint, property, Impl::ranged("perturb", "FACTOR", factor)});
        m_->installTrueArm("perturb", next);
    });
}

void Session::setPlant(const std::string& file) {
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
    m_->elbow.reset();
    m_->matched_stiffness = false;
    m_->typed_rep = Representation::Quaternion;
    m_->plan.clear();
    m_->log.clear();  // a fresh session: the commands before it make nothing after it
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
    m_->setting(std::string("friction ") + onOff(on),
                [&] { simulationSetting("friction", [&] { m_->sim->setFriction(on); }); });
}
void Session::setTorqueLimits(bool on) {
    m_->setting(std::string("torqlim ") + onOff(on),
                [&] { simulationSetting("torqlim", [&] { m_->sim->setTorqueLimits(on); }); });
}
void Session::setJointLimits(bool on) {
    m_->setting(std::string("jlimit ") + onOff(on),
                [&] { simulationSetting("jlimit", [&] { m_->sim->setJointLimits(on); }); });
}

void Session::setIntegrator(const std::string& name, std::optional<double> accuracy) {
    m_->setting("integrator " + name + (accuracy ? " " + detail::exact(*accuracy) : ""), [&] {
        const double acc = accuracy ? Impl::ranged("integrator", "ACCURACY", *accuracy)
                                    : m_->sim->options().accuracy;
        simulationSetting("integrator", [&] { m_->sim->setIntegrator(name, acc); });
    });
}

void Session::setServoRate(double hz) {
    m_->setting("servo " + detail::exact(hz), [&] {
        Impl::ranged("servo", "HZ", hz);
        simulationSetting("servo", [&] {
            m_->sim->setServoRate(hz);
            m_->sim->setSampled(true);
        });
    });
}

void Session::setContinuous() {
    m_->setting("servo continuous",
                [&] { simulationSetting("servo", [&] { m_->sim->setSampled(false); }); });
}

void Session::setPace(double rate) {
    m_->pace = rate == 0 ? 0.0 : Impl::ranged("simspeed", "RATE", rate);
}

}  // namespace osclab
