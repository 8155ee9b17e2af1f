// The Session's run loop, its queries, its status and its record (session/Session.h); the modes
// and parameters are in Session.cpp.
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "Version.h"
#include "model/Kinematics.h"
#include "model/ModelDigest.h"
#include "session/Recorder.h"
#include "session/SessionImpl.h"

namespace osclab {

namespace fs = std::filesystem;
using detail::num;
using Eigen::VectorXd;
using json = nlohmann::ordered_json;

namespace {
// "90 s", "16.7 minutes", "2.78 hours", "11.6 days"
std::string humanDuration(double s) {
    char buf[48];
    if (s < 120) {
        std::snprintf(buf, sizeof buf, "%.3g s", s);
    } else if (s < 7200) {
        std::snprintf(buf, sizeof buf, "%.3g minutes", s / 60);
    } else if (s < 172800) {
        std::snprintf(buf, sizeof buf, "%.3g hours", s / 3600);
    } else {
        std::snprintf(buf, sizeof buf, "%.3g days", s / 86400);
    }
    return buf;
}

std::string absolutePath(const std::string& path) {
    if (path.empty()) return path;
    std::error_code ec;
    const fs::path a = fs::absolute(path, ec);
    return ec ? path : a.lexically_normal().string();
}

std::string policyName(const OpDynamicsPolicy& p) {
    if (dynamic_cast<const LabFallbackPolicy*>(&p)) return "lab";
    if (dynamic_cast<const NoFallbackPolicy*>(&p)) return "none";
    if (dynamic_cast<const DampedLambdaPolicy*>(&p)) return "damped";
    return p.name();
}
}  // namespace

std::string detail::num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v == 0.0 ? 0.0 : v);
    return buf;
}

// ---- the operational spline ---------------------------------------------------------------------

TrackPlan Session::Impl::operationalSpline(const std::string& command, const TypedPose& p,
                                           Law law) {
    Simulation& s = *sim;
    const int k = parameterCount(params.representation);
    // From the arm's orientation as it is (principal values: a quaternion with w >= 0), to the
    // goal as typed; the spline applies the tie and alias rules.
    const OperationalSpline spline(params.representation,
                                   currentPose(params.representation, s.controllerModel()), p.x,
                                   params.limits, s.time());
    start(makeOperationalTrack(spline, law == Law::Dynamic, startTask(), s.policy()), command);
    json j;
    j["t0"] = spline.startTime();
    j["duration"] = spline.duration();
    j["binding"] = bindingLimitName(spline.binding());
    j["rule"] = durationRuleName(params.limits.rule);
    j["geodesic"] = spline.rotationAngle();
    j["path_angle"] = spline.pathAngle();
    j["peak_w"] = spline.peakAngularSpeed();
    j["start"] =
        std::vector<double>(spline.start().data(), spline.start().data() + spline.start().size());
    j["goal"] =
        std::vector<double>(spline.goal().data(), spline.goal().data() + spline.goal().size());
    j["goal_changed"] = spline.goalChanged();
    if (params.representation == Representation::Quaternion) {
        j["q_dot"] = spline.quaternionDot();
        j["tie"] = tieRuleName(params.limits.tie);
        j["slerp_angle"] = spline.slerpAngle();
        j["slerp_axis"] = {spline.slerpAxis().x(), spline.slerpAxis().y(), spline.slerpAxis().z()};
    }
    plan = j.dump();
    if (spline.goalChanged()) {
        // What the rule did to the goal typed, in the units typed.
        const OrientationParams typed = p.x.tail(k), used = spline.goal().tail(k);
        const bool deg = hasAngles(params.representation);
        std::string was, now;
        for (int i = 0; i < k; ++i) {
            was += (i ? " " : "") + num(deg ? typed[i] / kDeg : typed[i]);
            now += (i ? " " : "") + num(deg ? used[i] / kDeg : used[i]);
        }
        if (params.representation == Representation::Quaternion) {
            *notes << "note: " << command << ": the goal quaternion " << was << " was negated to "
                   << now << " (q_f.q_i = " << num(spline.quaternionDot()) << " < 0, tie "
                   << tieRuleName(params.limits.tie) << ")\n";
        } else {
            *notes << "note: " << command << ": the goal angles " << was << " deg were wrapped to "
                   << now << " deg (alias nearest)\n";
        }
    }
    if (spline.peakAngularSpeed() > params.limits.wmax * (1 + 1e-9)) {
        *notes << "warning: " << command << ": the " << durationRuleName(params.limits.rule)
               << " rule plans |w| up to " << num(spline.peakAngularSpeed() / kDeg)
               << " deg/s, over wmax = " << num(params.limits.wmax / kDeg) << " deg/s\n";
    }
    return {spline.duration(), bindingLimitName(spline.binding())};
}

// ---- time ---------------------------------------------------------------------------------------

void Session::run(double seconds) {
    const CallGuard guard(*this, "run");
    m_->logged([&] { return Impl::Lines{"wait " + detail::exact(seconds)}; },
               [&] {
                   Impl::ranged("wait", "T", seconds);
                   const bool long_run = seconds > kLongRun;
                   if (long_run) {
                       *m_->notes << "wait: " << num(seconds) << " s of simulated time ("
                                  << humanDuration(seconds)
                                  << "); progress every few seconds, Ctrl-C stops it\n";
                   }
                   m_->advance(seconds, long_run ? "wait" : nullptr);
               });
}

void Session::settle(double tol, double timeout) {
    const CallGuard guard(*this, "settle");
    m_->logged(
        [&] { return Impl::Lines{"settle " + detail::exact(tol) + " " + detail::exact(timeout)}; },
        [&] { m_->settle(tol, timeout); });
}

void Session::Impl::settle(double tol, double timeout) {
    Impl::ranged("settle", "TOL", tol);
    Impl::ranged("settle", "TIMEOUT", timeout);
    Simulation& s = *sim;
    const double t_end = s.time() + timeout;
    while (true) {
        const double err = goalDistance();
        const OpSpaceData& d = s.model();
        const double speed = (d.J * d.dq).head<3>().norm();
        // At the goal, still, and the desired motion itself finished (a spline's end).
        const bool finished = s.time() >= s.controller().desired(s.time()).end_time;
        if (err < tol && speed < tol && finished) break;
        if (s.time() >= t_end) {
            throw NotSettled("not settled within " + num(timeout) + " s (error " + num(err) +
                             " m, speed " + num(speed) + " m/s)");
        }
        advance(0.01, nullptr);
    }
}

void Session::Impl::advance(double duration, const char* progress) {
    // In chunks: the recorders' next rows (or 10 ms), so that rows land on time and an
    // interrupt is noticed.
    using Clock = std::chrono::steady_clock;
    const Clock::time_point t_wall0 = Clock::now();
    Clock::time_point last_report = t_wall0;
    const double t_start = sim->time();
    const double t_end = sim->time() + duration;
    sim->clearVelocityLimitPasses();  // each run warns of each joint once
    warned.assign(static_cast<std::size_t>(sim->plant().dof()), false);
    while (sim->time() < t_end - 1e-12) {
        if (progress != nullptr && Clock::now() - last_report > std::chrono::seconds(5)) {
            last_report = Clock::now();
            const double done = (sim->time() - t_start) / duration;
            const double wall = std::chrono::duration<double>(last_report - t_wall0).count();
            *notes << progress << ": " << num(std::round(done * 1000) / 10)
                   << "% (t = " << num(sim->time()) << " s), about "
                   << humanDuration(wall * (1 - done) / done) << " of wall time left\n";
        }
        if (interrupt->exchange(false))
            throw SessionError("interrupted at t = " + num(sim->time()));
        double next = std::min(t_end, sim->time() + 0.01);
        for (const Recorder* r : recorders) next = std::min(next, r->nextTime());
        if (next > sim->time()) {
            try {
                sim->advance(next - sim->time());
            } catch (const SimulationInterrupted& e) {
                *interrupt = false;
                warnOfVelocityLimits();
                throw SessionError(e.what());
            } catch (const DivergenceError&) {
                warnOfVelocityLimits();
                throw;
            }
            warnOfVelocityLimits();
        }
        for (std::size_t i = 0; i < recorders.size(); ++i) {
            Recorder* r = recorders[i];
            if (sim->time() < r->nextTime() - 1e-12) continue;
            try {
                r->sample();
            } catch (const SessionFailure&) {
                recorders.erase(recorders.begin() + static_cast<std::ptrdiff_t>(i));
                r->attached_ = nullptr;
                throw;
            }
        }
        for (const Recorder* r : recorders) r->flushSidecar();
        watch();
        // A pace: no faster than `pace` × real time (it changes nothing in the run). Slept in
        // slices of at most 50 ms, so that an interrupt stops a slow-motion run at once.
        if (pace > 0) {
            const double due = (sim->time() - t_start) / pace;
            for (double wall = std::chrono::duration<double>(Clock::now() - t_wall0).count();
                 due > wall && !interrupt->load();
                 wall = std::chrono::duration<double>(Clock::now() - t_wall0).count())
                std::this_thread::sleep_for(
                    std::chrono::duration<double>(std::min(0.05, due - wall)));
        }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t_wall0).count();
    if (wall > 0 && sim->time() > t_start) measured_speed = (sim->time() - t_start) / wall;
}

void Session::Impl::warnOfVelocityLimits() {
    const std::vector<double>& passed = sim->velocityLimitPasses();
    warned.resize(passed.size(), false);
    for (std::size_t i = 0; i < passed.size(); ++i) {
        if (std::isnan(passed[i]) || warned[i]) continue;
        warned[i] = true;
        const std::string line =
            "warning: joint " + std::to_string(i + 1) + " passed its velocity limit of " +
            num(sim->plant().model().joints[i].velocity_limit) + " rad/s at t = " + num(passed[i]) +
            " s (the run stops as diverged past " + num(sim->speedBound(static_cast<int>(i))) +
            " rad/s)";
        warnings.push_back(line);
        *notes << line << "\n";
    }
}

double Session::pace() const {
    const CallGuard guard(*this, "pace");
    return m_->pace;
}
double Session::measuredSpeed() const {
    const CallGuard guard(*this, "measuredSpeed");
    return m_->measured_speed;
}

// ---- queries ------------------------------------------------------------------------------------

void Session::zeroTime() {
    const CallGuard guard(*this, "zeroTime");
    m_->setting("zerotime", [&] {
        if (!m_->recorders.empty()) {
            throw SessionError(
                "zerotime: a gather is open (stopgather first): its rows would "
                "run back in time");
        }
        const Controller& c = m_->sim->controller();
        const ControlMode mode = c.mode();
        const bool tracks = mode == ControlMode::NJTrack || mode == ControlMode::JTrack ||
                            mode == ControlMode::NTrack || mode == ControlMode::Track;
        if (tracks || c.hasMemory()) {
            throw SessionError("zerotime: " + osclab::modeName(mode) +
                               (tracks ? " follows a trajectory in time"
                                       : " keeps a memory in time (the force task)") +
                               ": hold, goto or float first (they do not read the clock)");
        }
        m_->sim->resetTime();
    });
}

double Session::time() const {
    const CallGuard guard(*this, "time");
    return m_->sim->time();
}
int Session::dof() const {
    const CallGuard guard(*this, "dof");
    return m_->sim->plant().dof();
}
VectorXd Session::q() const {
    const CallGuard guard(*this, "q");
    return m_->sim->plant().q(m_->sim->state());
}
VectorXd Session::dq() const {
    const CallGuard guard(*this, "dq");
    return m_->sim->plant().dq(m_->sim->state());
}
VectorXd Session::torque() const {
    const CallGuard guard(*this, "torque");
    return m_->sim->appliedTorque();
}
std::string Session::modeName() const {
    const CallGuard guard(*this, "modeName");
    return m_->sim->controller().name();
}

VectorXd Session::pose(Representation rep) const {
    const CallGuard guard(*this, "pose");
    const OpSpaceData& d = m_->sim->model();
    const OrientationParams th = toParameters(rep, d.R_WT);
    VectorXd x(3 + th.size());
    x << d.p_WT, th;
    return x;
}

VectorXd Session::poseShown() const {
    const CallGuard guard(*this, "poseShown");
    const Representation rep = m_->typed_rep;
    VectorXd x = pose(rep);
    for (Eigen::Index i = 3; i < x.size(); ++i) {
        const bool angle = hasAngles(rep) && (rep != Representation::AxisAngle || i == 6);
        if (angle) x[i] /= kDeg;
    }
    return x;
}

// F as the mode's law commands it at this instant, and the wrench at the operational point
// beyond gravity's compensation, f = J̄ᵀ(Γ − G) with the controller's J̄ and G (= ΛF + μ under
// OpDynamics, F under JᵀF + G; J⁻ᵀ(Γ − G) for the PUMA's square J).
bool Session::operationalForce(Vector6d& F) const {
    const CallGuard guard(*this, "operationalForce");
    const Simulation& s = *m_->sim;
    const OpSpaceData& cm = s.controllerModel();
    const SingularityReport sr = computeSingularities(cm, m_->params.sbound);
    const VectorXd q = s.plant().q(s.state());
    return s.controller().operationalForce(ControlInput{s.time(), cm, q, sr}, F);
}

VectorXd Session::commandAt(double t, const VectorXd& q, const VectorXd& dq, bool* fallback) const {
    const CallGuard guard(*this, "commandAt");
    const int n = dof();
    for (const auto& [name, v] : {std::pair<const char*, const VectorXd*>{"q", &q}, {"dq", &dq}}) {
        if (v->size() != n) {
            throw SessionError(std::string("command: ") + name + ": expected " + std::to_string(n) +
                               " values (one per joint), got " + std::to_string(v->size()));
        }
        if (!v->allFinite()) throw SessionError(std::string("command: ") + name + " is not finite");
    }
    if (!std::isfinite(t)) throw SessionError("command: t is not finite");
    // A state no run reaches (dq = 1e308 rad/s) is refused, not answered with NaN torques.
    for (int i = 0; i < n; ++i) {
        if (std::abs(dq[i]) > m_->sim->speedBound(i)) {
            throw SessionError("command: dq" + std::to_string(i + 1) + " = " + num(dq[i]) +
                               " rad/s is beyond the divergence bound of " +
                               num(m_->sim->speedBound(i)) + " rad/s");
        }
        if (std::abs(q[i]) > kMaxJointAngle) {
            throw SessionError("command: q" + std::to_string(i + 1) + " = " + num(q[i]) +
                               " rad is beyond " + num(kMaxJointAngle) + " rad");
        }
    }
    const Command c = m_->sim->commandAt(t, q, dq);
    if (!c.tau.allFinite())
        throw SessionError("command: the law's torques are not finite at this state");
    if (fallback != nullptr) *fallback = c.fallback;
    return c.tau;
}

Vector6d Session::tipWrench() const {
    const CallGuard guard(*this, "tipWrench");
    const Simulation& s = *m_->sim;
    const OpSpaceData& cm = s.controllerModel();
    return cm.Jbar.transpose() * (s.appliedTorque() - cm.G);
}

bool Session::desiredTip(Eigen::Vector3d& p_d, Eigen::Matrix3d& R_d, Vector6d* twist_d) const {
    const CallGuard guard(*this, "desiredTip");
    return m_->desiredTip(p_d, R_d, twist_d);
}

bool Session::Impl::desiredTip(Eigen::Vector3d& p_d, Eigen::Matrix3d& R_d,
                               Vector6d* twist_d) const {
    const Simulation& s = *sim;
    const DesiredState ds = s.controller().desired(s.time());
    const int n = s.plant().dof();
    if (ds.operational && ds.x.size() > 3) {
        const int k = parameterCount(params.representation);
        p_d = ds.x.head<3>();
        R_d = toRotation(params.representation, ds.x.tail(k));
        if (twist_d) *twist_d = ds.twist;
        return true;
    }
    if (ds.q.size() != n) return false;
    const ChainPoses c = computeChainPoses(s.plant().model(), ds.q);
    p_d = c.p_op;
    R_d = c.tool.linear();
    if (!twist_d) return true;
    // The joint motion's twist at the tip, J(q_d) q̇_d, summed over the joints from zero (a
    // joint mode at rest has no q̇_d: the twist is zero).
    twist_d->setZero();
    for (int i = 0; i < n && ds.dq.size() == n; ++i) {
        twist_d->head<3>() += c.axis[i].cross(c.p_op - c.axis_origin[i]) * ds.dq[i];
        twist_d->tail<3>() += c.axis[i] * ds.dq[i];
    }
    return true;
}

double Session::goalDistance() const {
    const CallGuard guard(*this, "goalDistance");
    return m_->goalDistance();
}

double Session::Impl::goalDistance() const {
    const Simulation& s = *sim;
    const DesiredState ds = s.controller().desired(s.time());
    const OpSpaceData& d = s.model();
    if (ds.operational && ds.x.size() > 3) return (d.p_WT - ds.x.head<3>()).norm();
    if (ds.q.size() == s.plant().dof()) {
        return (computeChainPoses(s.plant().model(), ds.q).p_op - d.p_WT).norm();
    }
    return 0.0;
}

// ---- status -------------------------------------------------------------------------------------

// The status line of a redundant arm's null space ("" when the task leaves none).
std::string Session::Impl::nullSpaceStatus() const {
    if (sim->plant().dof() <= taskRows(params, sim->plant().dof())) return "";
    const PostureTask& t = params.posture;
    std::string posture = "the configuration at each task's start";
    if (!t.posture) {
        posture = "off (damping only)";
    } else if (t.q_posture.size() > 0) {
        posture.clear();
        for (Eigen::Index i = 0; i < t.q_posture.size(); ++i)
            posture += (i ? " " : "") + num(t.q_posture[i] / kDeg);
        posture += " deg";
    }
    std::string task = taskSpaceName(params.task);
    if (params.task == TaskSpace::Hierarchy)
        for (const std::string& level : params.hierarchy) task += " " + level;
    return "task " + task + ", null " + nullSpacePolicyName(params.null_space) + ", posture " +
           posture + ", kp " + num(t.gains.kp) + " / kv " + num(t.gains.kv) +
           " (posture), limitavoid " +
           (t.limits.on ? "on (" + num(t.limits.margin / kDeg) + " deg)" : std::string("off")) +
           "\n";
}

std::string Session::Impl::lawStatus() const {
    const ControlParameters& p = params;
    const char* handout = " (the assignment's)";
    const char* option = " (osclab's option)";
    // Under a controller of one's own, the law is its own: the rules below are what the session
    // hands it (its spline, the goal's tie and alias), not a law that runs.
    const Controller& active = sim->controller();
    std::string s = active.mode() == ControlMode::User
                        ? "law: " + active.name() + "'s own (" + active.origin() +
                              "); the session's rules it is given: built-in tracking"
                        : std::string("law: tracking");
    s += " F = -kp E+(x - x_d) - kv(v - E+ dx_d)";
    s += p.feedforward ? " + a_d, feedforward on" + std::string(option)
                       : ", feedforward off" + std::string(handout);
    s += "; spline " + durationRuleName(p.limits.rule) +
         (p.limits.rule == DurationRule::Lab ? handout : option);
    s += ", tie " + tieRuleName(p.limits.tie) +
         (p.limits.tie == TieRule::Handout ? handout : option);
    s += ", alias " + aliasRuleName(p.limits.alias) +
         (p.limits.alias == AliasRule::Typed ? handout : option);
    s += ", nstiffness " + std::string(matched_stiffness ? "lambda" : "unit") +
         (matched_stiffness ? option : handout);
    if (ik) s += ", elbow " + (elbow ? std::to_string(*elbow) : std::string("current"));
    return s + "\n";
}

std::string Session::status() const {
    const CallGuard guard(*this, "status");
    const Simulation& s = *m_->sim;
    const SingularityReport sr = s.singularity();
    const ControlParameters& p = m_->params;
    std::ostringstream out;
    const Controller& active = s.controller();
    out << "mode " << active.name()
        << (active.mode() == ControlMode::User
                ? " (a controller of one's own: " + active.origin() +
                      (m_->isReplaced(active.name()) ? ", in place of the built-in law" : "") + ")"
                : std::string())
        << ", t = " << num(s.time()) << " s, orientation " << representationName(m_->typed_rep)
        << "\n"
        << "kp " << num(p.joint_gains.kp) << " / " << num(p.operational_gains.kp)
        << " (joint / op), kv " << num(p.joint_gains.kv) << " / " << num(p.operational_gains.kv)
        << ", vmax " << num(p.limits.vmax) << " m/s, amax " << num(p.limits.amax) << " m/s^2, wmax "
        << num(p.limits.wmax / kDeg) << " deg/s, dqmax " << num(p.dqmax / kDeg) << " deg/s, ddqmax "
        << num(p.ddqmax / kDeg) << " deg/s^2, sbound " << num(p.sbound) << ", policy "
        << s.policy()->name() << ", spline " << durationRuleName(p.limits.rule) << "\n"
        << m_->lawStatus() << "integrator " << s.options().integrator << " "
        << num(s.options().accuracy) << ", servo " << num(s.options().servo_rate) << " Hz"
        << (s.options().sampled ? " (sampled)" : " (continuous)")
        << (s.options().servo_delay > 0
                ? ", delay " + std::to_string(s.options().servo_delay) + " ticks (osclab's option)"
                : std::string())
        << ", friction " << (s.plant().frictionEnabled(s.state()) ? "on" : "off") << ", torqlim "
        << (s.plant().torqueLimitsEnabled(s.state()) ? "on" : "off") << " (" << s.torqueLimitTicks()
        << " ticks clamped), jlimit " << (s.plant().jointLimitsEnabled(s.state()) ? "on" : "off")
        << ", divergence "
        << (s.options().divergence > 0
                ? num(s.options().divergence) + " rad/s"
                : "limits (" + num(Simulation::kDivergenceFactor) + " x velocity limit, else " +
                      num(Simulation::kMaxJointSpeed) + " rad/s)")
        << "\n"
        << m_->forceStatus() << m_->nullSpaceStatus() << "singular "
        << (sr.singular() ? "yes" : "no")
        << (sr.has_named ? " (wrist " + num(sr.wrist) + ", elbow " + num(sr.elbow) + ", head " +
                               num(sr.head) + ")"
                         : " (scaled sigma_min " + num(sr.sigma_scaled) + ")");
    return out.str();
}

// ---- the record ---------------------------------------------------------------------------------

namespace {

// The true arm as the sidecar records it: "same", or its model, payload and perturbations.
json plantJson(const Session::TrueArm& arm, const RobotModel& model, const RobotModel& plant) {
    if (arm.same()) return "same";  // the plant is the controller's model
    json j;
    j["model"] = arm.file.empty() ? absolutePath(model.source_file) : absolutePath(arm.file);
    j["model_digest"] = osclab::modelDigest(plant);
    j["payload_kg"] = arm.payload_mass;
    j["payload_com"] = {arm.payload_com.x(), arm.payload_com.y(), arm.payload_com.z()};
    std::vector<std::string> perturbed;
    for (const Session::TrueArm::Perturbation& x : arm.perturbations) {
        char factor[32];
        std::snprintf(factor, sizeof factor, "%.9g", x.factor);
        perturbed.push_back(model.joints[static_cast<std::size_t>(x.joint)].name + " " +
                            linkPropertyName(x.property) + " x" + factor);
    }
    j["perturbations"] = perturbed;
    return j;
}

// The sidecar's "contact": the scene and the force task's settings, SI units.
json contactJson(const ForceTask& f, const Scene& scene, bool fcontrol, double force_bound,
                 const SensorModel& sensor) {
    json c;
    c["scene"] = scene.source_file.empty() ? std::string("none") : absolutePath(scene.source_file);
    c["fcontrol"] = fcontrol;
    c["flaw"] = forceLawName(f.law);
    c["fdir"] = {f.direction.x(), f.direction.y(), f.direction.z()};
    c["fdes_N"] = f.force;
    c["fgains_unified"] = {f.unified.kfp, f.unified.kfi, f.unified.kvf};  // 1/kg, 1/(kg s), 1/s
    c["fgains_direct"] = {f.direct.kfp, f.direct.kfi, f.direct.kvf};      // -, 1/s, N s/m
    if (!f.profile.empty()) c["fdes_profile"] = f.profile;
    if (f.axes.on) {
        c["faxes"] = {
            {"frame", forceFrameName(f.axes.frame)},
            {"force", f.axes.force},
            {"moment", f.axes.moment},
            {"forces_N", {f.axes.force_other.x(), f.axes.force_other.y(), f.axes.force_other.z()}}};
        c["fgains_moment"] = {f.moment.kfp, f.moment.kfi, f.moment.kvf};  // 1/(kg m^2) ...
    }
    c["fapproach"] = {f.approach_speed, f.detect};
    c["flift_m"] = f.lift;
    c["fmax_N"] = f.fmax;
    c["fbound_N"] = force_bound;
    c["impedance"] = {f.stiffness, f.damping, f.mass};
    c["fsensor"] = sensor.text();
    return c;
}

}  // namespace

// The controllers of one's own registered, as the sidecar records them (Session.h).
std::string Session::controllersJson() const {
    const CallGuard guard(*this, "controllersJson");
    if (m_->user_controllers.empty()) return {};
    json list = json::array();
    for (const auto& [name, d] : m_->user_controllers) {
        json c;
        c["name"] = name;
        c["origin"] = d->origin;
        c["kind"] = d->source.kind;
        if (!d->source.file.empty()) c["file"] = d->source.file;
        if (!d->source.sha256.empty()) c["sha256"] = d->source.sha256;
        if (!d->source.class_name.empty()) c["class"] = d->source.class_name;
        if (!d->source.arguments.empty()) c["arguments"] = d->source.arguments;
        c["replaces_built_in"] = m_->isReplaced(name);
        list.push_back(c);
    }
    return list.dump();
}

// Every setting that changes the physics or the control, SI units and radians.
std::string Session::settingsJson() const {
    const CallGuard guard(*this, "settingsJson");
    const Simulation& s = *m_->sim;
    const ControlParameters& p = m_->params;
    const RobotModel& model = m_->model;
    const TrueArm& arm = m_->true_arm;
    json j;
    j["osclab"] = version();
    j["commit"] = commit();
    j["model"] = absolutePath(model.source_file);
    j["model_name"] = model.name;
    j["model_digest"] = m_->digest;
    if (!model.chain_tip.empty()) {
        j["base"] = model.chain_base;
        j["tip"] = model.chain_tip;
    }
    j["plant"] = plantJson(arm, model, s.plant().model());
    j["representation"] = representationName(m_->typed_rep);
    j["feedforward"] = p.feedforward;
    j["spline"] = durationRuleName(p.limits.rule);
    j["tie"] = tieRuleName(p.limits.tie);
    j["alias"] = aliasRuleName(p.limits.alias);
    j["nstiffness"] = m_->matched_stiffness ? "lambda" : "unit";
    j["joint_kp"] = p.joint_gains.kp;
    j["joint_kv"] = p.joint_gains.kv;
    j["op_kp"] = p.operational_gains.kp;
    j["op_kv"] = p.operational_gains.kv;
    j["vmax"] = p.limits.vmax;
    j["amax"] = p.limits.amax;
    j["wmax"] = p.limits.wmax;
    j["dqmax"] = p.dqmax;
    j["ddqmax"] = p.ddqmax;
    j["sbound"] = p.sbound;
    j["policy"] = policyName(*s.policy());
    if (const auto* d = dynamic_cast<const DampedLambdaPolicy*>(s.policy().get())) {
        j["policy_sigma0"] = d->sigma0();
        j["policy_eps2max"] = d->epsilon2Max();
    }
    j["integrator"] = s.options().integrator;
    j["accuracy"] = s.options().accuracy;
    j["servo_rate"] = s.options().servo_rate;
    if (s.options().servo_delay > 0) j["servo_delay_ticks"] = s.options().servo_delay;  // else 0
    if (s.options().divergence != Simulation::kMaxJointSpeed)
        j["divergence_rad_s"] = s.options().divergence;  // 0: the velocity limits' (limits)
    j["sampled"] = s.options().sampled;
    j["friction"] = s.plant().frictionEnabled(s.state());
    j["torqlim"] = s.plant().torqueLimitsEnabled(s.state());
    j["jlimit"] = s.plant().jointLimitsEnabled(s.state());
    if (m_->ik) {
        if (m_->elbow) {
            j["elbow"] = *m_->elbow;
        } else {
            j["elbow"] = "current";
        }
    }
    const std::string controllers = controllersJson();
    if (!controllers.empty()) j["controllers"] = json::parse(controllers);  // none: as it was
    if (m_->contactShown())  // free space: the sidecar as it was
        j["contact"] =
            contactJson(m_->force, m_->scene, m_->force_control, m_->force_bound, m_->sensor);
    j["task"] = taskSpaceName(p.task);
    if (p.task == TaskSpace::Hierarchy) j["hierarchy"] = p.hierarchy;
    j["null_space"] = nullSpacePolicyName(p.null_space);
    j["posture_kp"] = p.posture.gains.kp;
    j["posture_kv"] = p.posture.gains.kv;
    if (!p.posture.posture) {
        j["posture"] = "off";
    } else if (p.posture.q_posture.size() == 0) {
        j["posture"] = "task start";
    } else {
        j["posture"] = std::vector<double>(p.posture.q_posture.data(),
                                           p.posture.q_posture.data() + p.posture.q_posture.size());
    }
    j["limit_avoidance"] = p.posture.limits.on ? p.posture.limits.margin : 0.0;
    j["constraints"] = s.plant().constraintErrors(s.state()).constraints;
    j["units"] = "SI; angles in rad (wmax rad/s, posture and limit_avoidance rad)";
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

// ---- recording and watching ---------------------------------------------------------------------

// A file recorder's start and end are the shell's startgather and stopgather in the log (the
// startgather at the index its sidecar names); a memory recorder has no line.
void Session::attach(Recorder& recorder) {
    const CallGuard guard(*this, "attach");
    if (recorder.session_ != this) throw SessionError("recorder: it was made for another session");
    if (recorder.attached_ == this || recorder.finished()) return;
    auto attach = [&] {
        recorder.start();
        m_->recorders.push_back(&recorder);
        recorder.attached_ = this;
    };
    if (!recorder.toFile()) return attach();
    m_->logged(
        [&] {
            return Impl::Lines{"startgather " + recorder.path() + " " +
                               detail::exact(recorder.rate()) + " overwrite"};
        },
        attach);
}

void Session::detach(Recorder& recorder) {
    const CallGuard guard(*this, "detach");
    const auto it = std::find(m_->recorders.begin(), m_->recorders.end(), &recorder);
    const bool was_attached = it != m_->recorders.end();
    auto detach = [&] {
        if (was_attached) m_->recorders.erase(it);
        recorder.attached_ = nullptr;
        recorder.finish();
    };
    if (!was_attached || !recorder.toFile()) return detach();
    m_->logged([] { return Impl::Lines{"stopgather"}; }, detach);
}

void Session::Impl::watch() const {
    if (watcher == nullptr) return;
    const Simulation& s = *sim;
    SessionFrame f;
    f.t = s.time();
    f.model = &s.plant().model();
    f.q = s.plant().q(s.state());
    f.has_desired = desiredTip(f.p_WD, f.R_WD, nullptr);
    f.mode = s.controller().name();
    f.fallback = s.usedFallback();
    watcher->frame(f);
}

void Session::setWatcher(SessionWatcher* watcher) {
    const CallGuard guard(*this, "setWatcher");
    m_->watcher = watcher;
}
void Session::watchFrame() const {
    const CallGuard guard(*this, "watchFrame");
    m_->watch();
}

void Session::setNotes(std::ostream& notes) {
    const CallGuard guard(*this, "setNotes");
    m_->notes = &notes;
}
std::ostream& Session::notes() const { return *m_->notes; }
const std::vector<LoggedCommand>& Session::commandLog() const {
    const CallGuard guard(*this, "commandLog");
    return m_->log;
}

void Session::logCommand(LoggedCommand command) {
    const CallGuard guard(*this, "logCommand");
    m_->append(std::move(command));
}

const std::string& Session::lastPlan() const {
    const CallGuard guard(*this, "lastPlan");
    return m_->plan;
}
void Session::clearLastPlan() {
    const CallGuard guard(*this, "clearLastPlan");
    m_->plan.clear();
}
std::atomic<bool>& Session::interruptFlag() { return *m_->interrupt; }

void Session::useInterruptFlag(std::atomic<bool>& flag) {
    const CallGuard guard(*this, "useInterruptFlag");
    m_->interrupt = &flag;
    m_->sim->setInterruptFlag(&flag);
}

const RobotModel& Session::model() const {
    const CallGuard guard(*this, "model");
    return m_->model;
}
const Simulation& Session::simulation() const {
    const CallGuard guard(*this, "simulation");
    return *m_->sim;
}
Simulation& Session::simulation() {
    const CallGuard guard(*this, "simulation");
    return *m_->sim;
}
const ControlParameters& Session::parameters() const {
    const CallGuard guard(*this, "parameters");
    return m_->params;
}
const ControlParameters& Session::taskParameters() const {
    const CallGuard guard(*this, "taskParameters");
    return m_->task_params;
}
Representation Session::orientation() const {
    const CallGuard guard(*this, "orientation");
    return m_->typed_rep;
}
bool Session::hasClosedFormIk() const {
    const CallGuard guard(*this, "hasClosedFormIk");
    return m_->ik != nullptr;
}
ElbowBits Session::elbow() const {
    const CallGuard guard(*this, "elbow");
    return m_->elbow;
}
bool Session::matchedStiffness() const {
    const CallGuard guard(*this, "matchedStiffness");
    return m_->matched_stiffness;
}
const Session::TrueArm& Session::trueArm() const {
    const CallGuard guard(*this, "trueArm");
    return m_->true_arm;
}
const std::string& Session::modelDigest() const {
    const CallGuard guard(*this, "modelDigest");
    return m_->digest;
}

void Session::exclusive(const char* call, const std::function<void()>& f) const {
    const CallGuard guard(*this, call);
    f();
}

}  // namespace osclab
