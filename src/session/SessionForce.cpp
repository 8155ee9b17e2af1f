// The Session's contact and force commands (session/Session.h): the scene, the force task's
// parameters, the wrist sensor, the release (docs/control.md).
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>

#include "control/ForceLaws.h"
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

// A change of the force task: checked against the task running now (if any), then the
// session's, and the running task's from its next tick on.
void Session::Impl::changeForce(const std::function<void(ForceTask&)>& change) {
    ForceTask next = force;
    change(next);
    Controller& running = sim->controller();
    const ForceTask* now = runningForceTask(running);
    if (now != nullptr) {
        try {
            // a controller of one's own checked its law at its start
            const bool dynamic = isDynamic(running.mode()) || running.mode() == ControlMode::User;
            checkForceTask(next, dynamic, osclab::modeName(running.mode()));
        } catch (const std::invalid_argument& e) {
            throw SessionError(std::string("a force task is running: ") + e.what());
        }
    }
    force = std::move(next);
    if (now != nullptr) retuneForceTask(running, force);
}

namespace {

// faxes's arguments: "off", or the frame, the six flags and, when any, the three forces.
std::string forceAxesText(const ForceAxes& axes) {
    if (!axes.on) return "off";
    std::string line = forceFrameName(axes.frame);
    for (bool b : axes.force) line += b ? " 1" : " 0";
    for (bool b : axes.moment) line += b ? " 1" : " 0";
    if (!axes.force_other.isZero())
        for (int i = 0; i < 3; ++i) line += " " + exact(axes.force_other[i]);
    return line;
}

}  // namespace

void Session::setForceLaw(ForceLaw law) {
    const CallGuard guard(*this, "setForceLaw");
    m_->setting("flaw " + forceLawName(law), [&] {
        if (m_->force.axes.on && law != ForceLaw::Unified) {
            throw SessionError("flaw: several force axes (faxes " + forceAxesText(m_->force.axes) +
                               ") need flaw unified; `faxes off` first");
        }
        m_->changeForce([&](ForceTask& f) { f.law = law; });
    });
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
        const Eigen::Vector3d n = (d / scale).normalized();
        const ForceTask* running = runningForceTask(m_->sim->controller());
        if (running != nullptr && !running->direction.isApprox(n, 1e-12)) {
            const Eigen::Vector3d& r = running->direction;
            throw SessionError("fdir: a force task is running along " + num(r.x()) + " " +
                               num(r.y()) + " " + num(r.z()) +
                               "; a new direction takes effect at the next mode command "
                               "(release and lift off first)");
        }
        m_->force.direction = n;
    });
}

void Session::setDesiredForce(double newtons) {
    const CallGuard guard(*this, "setDesiredForce");
    m_->setting("fdes " + exact(newtons), [&] {
        const double v = Impl::ranged("fdes", "N", newtons);
        m_->changeForce([&](ForceTask& f) {
            f.force = v;
            f.profile.clear();
        });
    });
}

void Session::setForceRamp(double newtons, double seconds) {
    const CallGuard guard(*this, "setForceRamp");
    m_->setting("fdes ramp " + exact(newtons) + " " + exact(seconds), [&] {
        const double v = Impl::ranged("fdes", "N", newtons);
        const double T = Impl::ranged("fdes", "T", seconds);
        const double now = m_->sim->time();
        m_->changeForce([&](ForceTask& f) {
            const double from = f.forceAt(now);
            f.profile = {{now, from}, {now + T, v}};
            f.force = v;
        });
    });
}

void Session::setForceProfile(const std::vector<std::pair<double, double>>& points) {
    const CallGuard guard(*this, "setForceProfile");
    std::string line = "fprofile";
    for (const auto& [t, F] : points) line += " " + exact(t) + " " + exact(F);
    m_->setting(line, [&] {
        if (points.size() < 2 || points.size() > 100000) {
            throw SessionError("fprofile: expected 2 to 100000 (t, F) points, got " +
                               std::to_string(points.size()));
        }
        const double now = m_->sim->time();
        std::vector<std::pair<double, double>> profile;
        double last = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const auto& [t, F] = points[i];
            const std::string where = "fprofile: point " + std::to_string(i + 1) + ": ";
            if (!std::isfinite(t) || t < last || t > 1e6) {
                throw SessionError(where + "t " + num(t) + " s must be in [" + num(last) +
                                   ", 1e6] (from 0, non-decreasing)");
            }
            if (!std::isfinite(F) || !valueRange("fdes", "N").contains(F)) {
                throw SessionError(where + "F " + num(F) + " N is outside fdes's " +
                                   valueRange("fdes", "N").text());
            }
            last = t;
            profile.emplace_back(now + t, F);
        }
        m_->changeForce([&](ForceTask& f) {
            f.profile = profile;
            f.force = profile.back().second;
        });
    });
}

void Session::setForceGains(double kfp, double kfi, double kvf) {
    const CallGuard guard(*this, "setForceGains");
    m_->setting("fgains " + exact(kfp) + " " + exact(kfi) + " " + exact(kvf), [&] {
        const ForceLaw law = m_->force.law;
        if (!hasForceLoop(law)) {
            throw SessionError("fgains: flaw " + forceLawName(law) +
                               " has no force loop (`impedance K D [M]` sets its gains)");
        }
        const bool khatib = law == ForceLaw::Unified;
        const double p = Impl::ranged("fgains", khatib ? "KFP" : "KFP (direct)", kfp);
        const double i = Impl::ranged("fgains", khatib ? "KFI" : "KFI (direct)", kfi);
        const double v = Impl::ranged("fgains", khatib ? "KVF" : "KVF (direct)", kvf);
        m_->changeForce([&](ForceTask& f) { f.gains() = ForceGains{p, i, v}; });
    });
}

void Session::setMomentGains(double kmp, double kmi, double kmv) {
    const CallGuard guard(*this, "setMomentGains");
    m_->setting("fgains moment " + exact(kmp) + " " + exact(kmi) + " " + exact(kmv), [&] {
        const double p = Impl::ranged("fgains", "KMP (moment)", kmp);
        const double i = Impl::ranged("fgains", "KMI (moment)", kmi);
        const double v = Impl::ranged("fgains", "KMV (moment)", kmv);
        m_->changeForce([&](ForceTask& f) { f.moment = ForceGains{p, i, v}; });
    });
}

void Session::setForceAxes(const ForceAxes& axes) {
    const CallGuard guard(*this, "setForceAxes");
    m_->setting("faxes " + forceAxesText(axes), [&] {
        if (runningForceTask(m_->sim->controller()) != nullptr)
            throw SessionError(
                "faxes: a force task is running; its axes take effect at the next "
                "mode command (release and lift off first)");
        ForceTask next = m_->force;
        next.axes = axes;
        if (axes.on) {
            static const char* names[] = {"x", "y", "z"};
            const Eigen::Vector3d in_frame =
                forceFrameRotation(next, Eigen::Matrix3d::Identity()).transpose() * next.direction;
            Eigen::Index along_d = 0;
            in_frame.cwiseAbs().maxCoeff(&along_d);
            for (int i = 0; i < 3; ++i) {
                const double F = axes.force_other[i];
                const std::string what = std::string("faxes: the force on ") +
                                         forceFrameName(axes.frame) + " " + names[i] + ", " +
                                         num(F) + " N, ";
                if (!std::isfinite(F) || !valueRange("faxes", "F").contains(F))
                    throw SessionError(what + "is outside " + valueRange("faxes", "F").text());
                if (F != 0 && !axes.force[static_cast<std::size_t>(i)])
                    throw SessionError(what + "is on an axis not under force control");
                if (F != 0 && i == along_d && axes.frame != ForceFrame::Tool)
                    throw SessionError(what + "is on d's own axis, whose force fdes sets");
            }
        }
        try {
            checkForceTask(next, true, "hold");
        } catch (const std::invalid_argument& e) {
            throw SessionError(std::string("faxes: ") + e.what());
        }
        m_->force = next;
    });
}

void Session::setApproach(double speed, double detect) {
    const CallGuard guard(*this, "setApproach");
    m_->setting("fapproach " + exact(speed) + " " + exact(detect), [&] {
        const double v = Impl::ranged("fapproach", "SPEED", speed);
        const double f = Impl::ranged("fapproach", "DETECT", detect);
        m_->changeForce([&](ForceTask& t) {
            t.approach_speed = v;
            t.detect = f;
        });
    });
}

void Session::setLift(double height) {
    const CallGuard guard(*this, "setLift");
    m_->setting("flift " + exact(height), [&] {
        const double h = Impl::ranged("flift", "H", height);
        m_->changeForce([&](ForceTask& t) { t.lift = h; });
    });
}

void Session::setForceLimit(double newtons) {
    const CallGuard guard(*this, "setForceLimit");
    m_->setting("fmax " + exact(newtons), [&] {
        const double v = Impl::ranged("fmax", "N", newtons);
        m_->changeForce([&](ForceTask& t) { t.fmax = v; });
    });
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
            m_->changeForce([&](ForceTask& t) {
                t.stiffness = k;
                t.damping = d;
                t.mass = m;
            });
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
    const char* origin = f.law == ForceLaw::Unified ? " (Khatib's, the default)"
                         : hasForceLoop(f.law)      ? " (osclab's option)"
                                                    : "";
    const double now = sim->time();
    std::ostringstream out;
    out << "scene " << (scene.empty() ? std::string("none") : scene.name) << " ("
        << scene.surfaces.size() << " surfaces), fcontrol " << detail::onOff(force_control)
        << ", flaw " << forceLawName(f.law) << origin << ", phase "
        << contactPhaseName(sim->controllerMemory().phase) << "\n"
        << "fdir " << num(f.direction.x()) << " " << num(f.direction.y()) << " "
        << num(f.direction.z()) << ", fdes " << num(f.forceAt(now)) << " N";
    if (!f.profile.empty()) {
        out << " (a profile of " << f.profile.size() << " points, " << num(f.profile.front().first)
            << " to " << num(f.profile.back().first) << " s, then " << num(f.force) << " N)";
    }
    out << ", fgains " << num(f.unified.kfp) << " 1/kg " << num(f.unified.kfi) << " 1/(kg s) "
        << num(f.unified.kvf) << " 1/s (unified), " << num(f.direct.kfp) << " " << num(f.direct.kfi)
        << " 1/s " << num(f.direct.kvf) << " N s/m (direct)\n"
        << "fapproach " << num(f.approach_speed) << " m/s " << num(f.detect) << " N, flift "
        << num(f.lift) << " m, fmax " << num(f.fmax) << " N, fbound " << num(force_bound)
        << " N, impedance " << num(f.stiffness) << " N/m " << num(f.damping) << " N s/m "
        << num(f.mass) << " kg, fsensor " << sensor.text() << "\n";
    const ForceGains moment_defaults = ForceTask{}.moment;
    if (f.axes.on || f.moment.kfp != moment_defaults.kfp || f.moment.kfi != moment_defaults.kfi ||
        f.moment.kvf != moment_defaults.kvf)
        out << "faxes " << forceAxesText(f.axes)
            << (f.axes.on ? " (osclab's option: several axes under Khatib's law)" : " (fdir alone)")
            << ", moment gains " << num(f.moment.kfp) << " 1/(kg m^2) " << num(f.moment.kfi)
            << " 1/(kg m^2 s) " << num(f.moment.kvf) << " 1/s\n";
    return out.str();
}

}  // namespace osclab
