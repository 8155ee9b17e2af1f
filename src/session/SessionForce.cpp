// The Session's contact and force commands (session/Session.h): the scene, the force task's
// parameters, the wrist sensor, the release (docs/control.md).
#include <filesystem>
#include <sstream>

#include "control/MotionForce.h"
#include "model/ModelFile.h"
#include "session/SessionImpl.h"
#include "session/ValueRanges.h"

namespace osclab {

using detail::exact;
using detail::num;

void Session::setScene(const std::string& file) {
    const CallGuard guard(*this, "setScene");
    std::error_code ec;
    const std::string shown =
        file.empty() ? "none" : (std::filesystem::absolute(file, ec).string());
    m_->setting("scene " + (ec ? file : shown), [&] {
        Scene next;
        if (!file.empty()) {
            try {
                next = loadScene(file);
            } catch (const std::exception& e) {
                throw SessionError(std::string("scene: ") + e.what());
            }
        }
        Scene old = std::move(m_->scene);
        m_->scene = std::move(next);
        try {
            m_->installTrueArm("scene", m_->true_arm);
        } catch (...) {
            m_->scene = std::move(old);
            throw;
        }
    });
}

const Scene& Session::scene() const {
    const CallGuard guard(*this, "scene");
    return m_->scene;
}

void Session::setForceControl(bool on) {
    const CallGuard guard(*this, "setForceControl");
    m_->setting(std::string("fcontrol ") + detail::onOff(on), [&] { m_->force_control = on; });
}
bool Session::forceControl() const {
    const CallGuard guard(*this, "forceControl");
    return m_->force_control;
}

void Session::setForceLaw(ForceLaw law) {
    const CallGuard guard(*this, "setForceLaw");
    m_->setting("flaw " + forceLawName(law), [&] { m_->force.law = law; });
}

void Session::setForceDirection(const Eigen::Vector3d& d) {
    const CallGuard guard(*this, "setForceDirection");
    m_->setting("fdir " + exact(d.x()) + " " + exact(d.y()) + " " + exact(d.z()), [&] {
        // Scaled by its largest component first, so that neither 1e200 (whose norm overflows)
        // nor 1e-9 (whose norm is tiny but exact) loses its direction; only all zeros has none.
        const double scale = d.cwiseAbs().maxCoeff();
        if (!d.allFinite() || !(scale > 0)) {
            throw SessionError(
                "fdir: expected a direction (three finite numbers, not all 0), got " + num(d.x()) +
                " " + num(d.y()) + " " + num(d.z()));
        }
        m_->force.direction = (d / scale).normalized();
    });
}

void Session::setDesiredForce(double newtons) {
    const CallGuard guard(*this, "setDesiredForce");
    m_->setting("fdes " + exact(newtons),
                [&] { m_->force.force = Impl::ranged("fdes", "N", newtons); });
}

void Session::setForceGains(double kfp, double kfi, double kvf) {
    const CallGuard guard(*this, "setForceGains");
    m_->setting("fgains " + exact(kfp) + " " + exact(kfi) + " " + exact(kvf), [&] {
        const double p = Impl::ranged("fgains", "KFP", kfp);
        const double i = Impl::ranged("fgains", "KFI", kfi);
        const double v = Impl::ranged("fgains", "KVF", kvf);
        m_->force.kfp = p;
        m_->force.kfi = i;
        m_->force.kvf = v;
    });
}

void Session::setApproach(double speed, double detect) {
    const CallGuard guard(*this, "setApproach");
    m_->setting("fapproach " + exact(speed) + " " + exact(detect), [&] {
        const double v = Impl::ranged("fapproach", "SPEED", speed);
        const double f = Impl::ranged("fapproach", "DETECT", detect);
        m_->force.approach_speed = v;
        m_->force.detect = f;
    });
}

void Session::setLift(double height) {
    const CallGuard guard(*this, "setLift");
    m_->setting("flift " + exact(height),
                [&] { m_->force.lift = Impl::ranged("flift", "H", height); });
}

void Session::setForceLimit(double newtons) {
    const CallGuard guard(*this, "setForceLimit");
    m_->setting("fmax " + exact(newtons),
                [&] { m_->force.fmax = Impl::ranged("fmax", "N", newtons); });
}

void Session::setForceBound(double newtons) {
    const CallGuard guard(*this, "setForceBound");
    m_->setting("fbound " + exact(newtons), [&] {
        m_->force_bound = Impl::ranged("fbound", "N", newtons);
        m_->sim->setForceBound(m_->force_bound);
    });
}

void Session::setImpedance(double stiffness, double damping, std::optional<double> mass) {
    const CallGuard guard(*this, "setImpedance");
    m_->setting(
        "impedance " + exact(stiffness) + " " + exact(damping) + (mass ? " " + exact(*mass) : ""),
        [&] {
            const double k = Impl::ranged("impedance", "K", stiffness);
            const double d = Impl::ranged("impedance", "D", damping);
            const double m = mass ? Impl::ranged("impedance", "M", *mass) : m_->force.mass;
            m_->force.stiffness = k;
            m_->force.damping = d;
            m_->force.mass = m;
        });
}

void Session::setSensor(const SensorModel& model) {
    const CallGuard guard(*this, "setSensor");
    m_->setting("fsensor " + model.text(), [&] {
        Impl::ranged("fsensor", "NOISE_F", model.noise_force);
        Impl::ranged("fsensor", "NOISE_M", model.noise_moment);
        for (int i = 0; i < 3; ++i) Impl::ranged("fsensor", "BIAS", model.bias[i]);
        if (model.cutoff != 0) Impl::ranged("fsensor", "LOWPASS", model.cutoff);
        m_->sensor = model;
        if (!m_->scene.empty()) m_->sim->setSensor(model);
    });
}

void Session::release() {
    const CallGuard guard(*this, "release");
    m_->setting("release", [&] {
        try {
            m_->sim->releaseContact();
        } catch (const std::invalid_argument& e) {
            throw SessionError(e.what());
        }
    });
}

const ForceTask& Session::forceTask() const {
    const CallGuard guard(*this, "forceTask");
    return m_->force;
}

Eigen::Matrix<double, 6, 1> Session::sensedWrench() const {
    const CallGuard guard(*this, "sensedWrench");
    return m_->sim->sensedWrench();
}

Eigen::Vector3d Session::desiredForce() const {
    const CallGuard guard(*this, "desiredForce");
    return m_->sim->desiredForce();
}

ContactReading Session::contact() const {
    const CallGuard guard(*this, "contact");
    return m_->sim->contact();
}

std::string Session::contactPhase() const {
    const CallGuard guard(*this, "contactPhase");
    return contactPhaseName(m_->sim->controllerMemory().phase);
}

std::string Session::Impl::forceStatus() const {
    if (!contactShown()) return {};
    const ForceTask& f = force;
    std::ostringstream out;
    out << "scene " << (scene.empty() ? std::string("none") : scene.name) << " ("
        << scene.surfaces.size() << " surfaces), fcontrol " << detail::onOff(force_control)
        << ", flaw " << forceLawName(f.law) << ", phase "
        << contactPhaseName(sim->controllerMemory().phase) << "\n"
        << "fdir " << num(f.direction.x()) << " " << num(f.direction.y()) << " "
        << num(f.direction.z()) << ", fdes " << num(f.force) << " N, fgains " << num(f.kfp) << " "
        << num(f.kfi) << " 1/s " << num(f.kvf) << " N s/m, fapproach " << num(f.approach_speed)
        << " m/s " << num(f.detect) << " N, flift " << num(f.lift) << " m, fmax " << num(f.fmax)
        << " N, fbound " << num(force_bound) << " N\n"
        << "impedance " << num(f.stiffness) << " N/m " << num(f.damping) << " N s/m " << num(f.mass)
        << " kg, fsensor " << sensor.text() << "\n";
    return out.str();
}

}  // namespace osclab
