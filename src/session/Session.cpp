// The Session's modes, parameters and the true arm (session/Session.h). Its run loop, queries
// and record are in SessionRun.cpp.
#include "session/Session.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "control/MotionForce.h"
#include "control/SampledDamping.h"
#include "model/ModelDigest.h"
#include "model/ModelFile.h"
#include "model/PumaInverseKinematics.h"
#include "session/Recorder.h"
#include "session/SessionImpl.h"
#include "session/ValueRanges.h"
#include "trajectory/PoseInput.h"

namespace osclab {

using detail::num;
using Eigen::VectorXd;

namespace {
// The command's name for a law: the n* variant is the non-dynamic one.
std::string named(const char* command, Law law) {
    return (law == Law::NonDynamic ? "n" : "") + std::string(command);
}
}  // namespace

Session::Session(RobotModel model) : m_(std::make_unique<Impl>(std::move(model))) {}
// A recorder still attached ends here, its file's sidecar final (a disk that takes no more is
// said on the notes stream: a destructor does not throw); it records nothing after.
Session::~Session() {
    for (Recorder* r : m_->recorders) {
        r->attached_ = nullptr;
        try {
            r->finish();
        } catch (const std::exception& e) {
            *m_->notes << "warning: " << e.what() << "\n";
        }
    }
}

Session::Impl::Impl(RobotModel m) : model(std::move(m)) {
    try {
        ik = std::make_unique<PumaInverseKinematics>(model);
    } catch (const std::invalid_argument&) {
        ik.reset();  // xtrack then reports that this model has no closed-form IK
    }
    digest = osclab::modelDigest(model);
    resetSimulation();
}

Session::Impl::~Impl() = default;

std::unique_ptr<Simulation> Session::Impl::makeSimulation(const RobotModel& arm,
                                                          const SimulationOptions& options) const {
    auto s = std::make_unique<Simulation>(arm, options, scene);
    if (!scene.empty()) s->setSensor(sensor);
    s->setForceBound(force_bound);
    return s;
}

void Session::Impl::resetSimulation() {
    // A fresh session: free space (the scene goes with the true arm), the force task's defaults.
    scene = Scene{};
    force = ForceTask{};
    force_control = false;
    sensor = SensorModel{};
    force_bound = Simulation::kDefaultForceBound;
    sim = makeSimulation(model, SimulationOptions{});  // rkm 1e-6, 1000 Hz sampled
    true_arm = TrueArm{};
    sim->setInterruptFlag(interrupt);
    // The actuators saturate by default, as the real arm's amplifiers do (`torqlim off` for
    // ideal actuators, e.g. to see what a law commands).
    sim->setTorqueLimits(true);
    params = ControlParameters{};
    params.representation = planningRepresentation(typed_rep);
    sim->setParameters(params);
}

// A value of command `command` within its range (ValueRanges.h, in the units typed: `scale`
// converts SI to them).
double Session::Impl::ranged(const char* command, const char* value, double v, double scale) {
    const double typed = v * scale;
    if (!std::isfinite(v) || !valueRange(command, value).contains(typed))
        throw SessionError(outOfRange(command, value, num(typed)));
    return v;
}

// One line when the damping of the mode just started diverges under the servo's hold
// (SampledDamping.h): the arm would chatter at its torque limits instead of holding.
void Session::Impl::warnIfDampingUnstable(const std::string& command) const {
    const Simulation& s = *sim;
    const ControlMode mode = s.controller().mode();
    // A controller of one's own has its own damping, which this check cannot know.
    if (!s.options().sampled || mode == ControlMode::Float || mode == ControlMode::User) return;
    const OpSpaceData& d = s.model();
    const int n = s.plant().dof();
    const bool operational = isOperational(mode);
    const double kv = operational ? params.operational_gains.kv : params.joint_gains.kv;
    Eigen::MatrixXd D1;
    if (isDynamic(mode)) {
        D1 = d.M;  // kv M (joint), about kv JᵀΛJ, at most kv M (operational)
    } else {
        D1 = operational ? Eigen::MatrixXd(d.J.transpose() * d.J) : Eigen::MatrixXd::Identity(n, n);
    }
    const SampledDamping sd = sampledDamping(d.M, D1, kv, 1.0 / s.options().servo_rate);
    if (sd.ratio <= 1.0) return;
    *notes << "warning: " << command << ": at the " << num(s.options().servo_rate)
           << " Hz servo the damping kv = " << num(kv) << " diverges along joint " << sd.joint + 1
           << " (" << model.joints[static_cast<std::size_t>(sd.joint)].name << "): it needs kv < "
           << num(sd.kv_max)
           << (isDynamic(mode) ? "" : " here, or the dynamic mode, which scales it by M") << "\n";
}

// The parameters an operational task starts with: the posture, unless one was given, is the
// configuration now. Kept for the gather file's null-space columns.
const ControlParameters& Session::Impl::startTask() {
    task_params = params;
    if (task_params.posture.q_posture.size() == 0)
        task_params.posture.q_posture = sim->plant().q(sim->state());
    JointLimitAvoidance& limits = task_params.posture.limits;
    const int n = sim->plant().dof();
    limits.q_min.resize(n);
    limits.q_max.resize(n);
    for (int i = 0; i < n; ++i) {
        limits.q_min[i] = model.joints[static_cast<std::size_t>(i)].q_min;
        limits.q_max[i] = model.joints[static_cast<std::size_t>(i)].q_max;
    }
    // nstiffness lambda: the non-dynamic laws scaled by the controller's Λ here, at the start.
    task_params.stiffness_scale = Matrix6d::Identity();
    if (matched_stiffness) {
        if (params.task != TaskSpace::Pose)
            throw SessionError("nstiffness lambda applies to pose tasks (task pose), not to '" +
                               taskSpaceName(params.task) + "'");
        task_params.stiffness_scale = sim->controllerModel().Lambda;
    }
    return task_params;
}

void Session::Impl::start(std::unique_ptr<Controller> controller, const std::string& command) {
    if (force_control && isOperational(controller->mode())) {
        try {
            controller = makeMotionForce(std::move(controller), force, task_params);
        } catch (const std::invalid_argument& e) {
            throw SessionError(command + ": " + e.what());
        }
    }
    sim->setController(std::move(controller));
    warnIfDampingUnstable(command);
}

// ---- the control modes --------------------------------------------------------------------------

namespace {
// A built-in command's arguments as a replacing controller's call (Session::addController).
Session::ControllerCall joints(const VectorXd& q) {
    Session::ControllerCall c;
    c.q = q;
    return c;
}
Session::ControllerCall posed(const Pose& goal) {
    Session::ControllerCall c;
    c.pose = goal;
    return c;
}
}  // namespace

void Session::floatArm() {
    const CallGuard guard(*this, "floatArm");
    m_->logged([] { return Impl::Lines{"float"}; },
               [&] {
                   m_->plan.clear();
                   m_->sim->setController(makeFloat(m_->sim->plant().dof()));
               });
}

void Session::jointHold(Law law) {
    const CallGuard guard(*this, "jointHold");
    const std::string command = named("jhold", law);
    m_->logged([&] { return Impl::Lines{command}; },
               [&] {
                   if (m_->isReplaced(command))
                       return static_cast<void>(m_->startUser(command, {}));
                   m_->plan.clear();
                   Simulation& s = *m_->sim;
                   m_->start(makeJointHold(s.plant().q(s.state()), law == Law::Dynamic, m_->params),
                             command);
               });
}

void Session::jointGoto(const VectorXd& q, Law law) {
    const CallGuard guard(*this, "jointGoto");
    const std::string command = named("jgoto", law);
    m_->logged([&] { return Impl::Lines{command + " " + detail::degreeList(q)}; },
               [&] {
                   if (m_->isReplaced(command))
                       return static_cast<void>(m_->startUser(command, joints(q)));
                   m_->plan.clear();
                   m_->start(
                       makeJointGoto(m_->jointGoal(command, q), law == Law::Dynamic, m_->params),
                       command);
               });
}

double Session::Impl::jointSpline(const std::string& command, const VectorXd& q_goal, Law law) {
    Simulation& s = *sim;
    const int n = s.plant().dof();
    const JointSpline spline(s.plant().q(s.state()), q_goal, VectorXd::Constant(n, params.dqmax),
                             VectorXd::Constant(n, params.ddqmax), s.time());
    start(makeJointTrack(spline, law == Law::Dynamic, params), command);
    nlohmann::ordered_json p;
    p["t0"] = spline.startTime();
    p["duration"] = spline.duration();
    p["binding_joint"] = spline.bindingJoint() + 1;
    p["binding"] = spline.bindingIsSpeed() ? "dqmax" : "ddqmax";
    p["q_goal"] = std::vector<double>(q_goal.data(), q_goal.data() + q_goal.size());
    plan = p.dump();
    return spline.duration();
}

double Session::jointTrack(const VectorXd& q, Law law) {
    const CallGuard guard(*this, "jointTrack");
    const std::string command = named("jtrack", law);
    return m_->logged([&] { return Impl::Lines{command + " " + detail::degreeList(q)}; },
                      [&] {
                          if (m_->isReplaced(command)) return m_->startUser(command, joints(q));
                          m_->plan.clear();
                          return m_->jointSpline(command, m_->jointGoal(command, q), law);
                      });
}

double Session::xtrack(const Pose& goal, Law law) {
    const CallGuard guard(*this, "xtrack");
    const std::string command = named("xtrack", law);
    return m_->logged([&] { return Impl::Lines{command + " " + m_->poseText(goal)}; },
                      [&] {
                          if (m_->isReplaced(command)) return m_->startUser(command, posed(goal));
                          m_->plan.clear();
                          return m_->jointSpline(
                              command, m_->inverseKinematics(command, m_->typedPose(command, goal)),
                              law);
                      });
}

void Session::hold(Law law) {
    const CallGuard guard(*this, "hold");
    const std::string command = named("hold", law);
    m_->logged(
        [&] { return Impl::Lines{command}; },
        [&] {
            if (m_->isReplaced(command)) return static_cast<void>(m_->startUser(command, {}));
            m_->plan.clear();
            m_->requireTaskFits(command);
            Simulation& s = *m_->sim;
            const OperationalVector x = currentPose(m_->params.representation, s.controllerModel());
            m_->start(makeOperationalHold(x, law == Law::Dynamic, m_->startTask(), s.policy()),
                      command);
        });
}

void Session::gotoPose(const Pose& goal, Law law) {
    const CallGuard guard(*this, "gotoPose");
    const std::string command = named("goto", law);
    m_->logged([&] { return Impl::Lines{command + " " + m_->poseText(goal)}; },
               [&] {
                   if (m_->isReplaced(command))
                       return static_cast<void>(m_->startUser(command, posed(goal)));
                   const TypedPose p = m_->operationalGoal(command, goal);
                   m_->start(makeOperationalGoto(p.x, law == Law::Dynamic, m_->startTask(),
                                                 m_->sim->policy()),
                             command);
               });
}

TrackPlan Session::track(const Pose& goal, Law law) {
    const CallGuard guard(*this, "track");
    const std::string command = named("track", law);
    return m_->logged(
        [&] { return Impl::Lines{command + " " + m_->poseText(goal)}; },
        [&] {
            if (m_->isReplaced(command))
                return TrackPlan{m_->startUser(command, posed(goal)), "its own law (replaced)"};
            return m_->operationalSpline(command, m_->operationalGoal(command, goal), law);
        });
}

// ---- gains and limits ---------------------------------------------------------------------------

namespace {
void setGain(ControlParameters& params, bool kp, double v, GainFamily family) {
    if (family == GainFamily::Posture) {
        (kp ? params.posture.gains.kp : params.posture.gains.kv) = v;
        return;
    }
    if (family != GainFamily::Operational) (kp ? params.joint_gains.kp : params.joint_gains.kv) = v;
    if (family != GainFamily::Joint)
        (kp ? params.operational_gains.kp : params.operational_gains.kv) = v;
}

// The shell's gain line: "kp 400", "kv 40 op".
std::string gainLine(const char* name, double v, GainFamily family) {
    static const char* const suffix[] = {"", " joint", " op", " posture"};
    return name + (" " + detail::exact(v)) + suffix[static_cast<int>(family)];
}
}  // namespace

void Session::setKp(double kp, GainFamily family) {
    const CallGuard guard(*this, "setKp");
    m_->logged([&] { return Impl::Lines{gainLine("kp", kp, family)}; },
               [&] {
                   setGain(m_->params, true, Impl::ranged("kp", "VALUE", kp), family);
                   m_->changed();
               });
}
void Session::setKv(double kv, GainFamily family) {
    const CallGuard guard(*this, "setKv");
    m_->logged([&] { return Impl::Lines{gainLine("kv", kv, family)}; },
               [&] {
                   setGain(m_->params, false, Impl::ranged("kv", "VALUE", kv), family);
                   m_->changed();
               });
}
void Session::setGains(double kp, double kv, GainFamily family) {
    const CallGuard guard(*this, "setGains");
    m_->logged(
        [&] {
            return Impl::Lines{gainLine("kp", kp, family), gainLine("kv", kv, family)};
        },
        [&] {
            Impl::ranged("kp", "VALUE", kp);
            Impl::ranged("kv", "VALUE", kv);
            setKp(kp, family);
            setKv(kv, family);
        });
}

// A parameter's setter: `value` within its range (`scale` to the typed unit) into `field`, and
// its shell line "NAME TEXT" logged (TEXT in the typed unit: degrees for an angular one).
void Session::Impl::setParameter(const char* name, const char* value, double& field, double v,
                                 double scale) {
    logged(
        [&] {
            return Lines{std::string(name) + " " +
                         (scale == 1.0 ? detail::exact(v) : detail::degrees(v))};
        },
        [&] {
            field = ranged(name, value, v, scale);
            changed();
        });
}

void Session::setVmax(double v) {
    const CallGuard guard(*this, "setVmax");
    m_->setParameter("vmax", "M/S", m_->params.limits.vmax, v);
}
void Session::setAmax(double a) {
    const CallGuard guard(*this, "setAmax");
    m_->setParameter("amax", "M/S^2", m_->params.limits.amax, a);
}
void Session::setWmax(double w) {
    const CallGuard guard(*this, "setWmax");
    m_->setParameter("wmax", "DEG/S", m_->params.limits.wmax, w, 1 / kDeg);
}
void Session::setDqmax(double dq) {
    const CallGuard guard(*this, "setDqmax");
    m_->setParameter("dqmax", "DEG/S", m_->params.dqmax, dq, 1 / kDeg);
}
void Session::setDdqmax(double ddq) {
    const CallGuard guard(*this, "setDdqmax");
    m_->setParameter("ddqmax", "DEG/S^2", m_->params.ddqmax, ddq, 1 / kDeg);
}
void Session::setLimits(double vmax, double amax, double wmax) {
    const CallGuard guard(*this, "setLimits");
    // Checked first, so that a refused value changes none of the three.
    Impl::ranged("vmax", "M/S", vmax);
    Impl::ranged("amax", "M/S^2", amax);
    Impl::ranged("wmax", "DEG/S", wmax, 1 / kDeg);
    setVmax(vmax);
    setAmax(amax);
    setWmax(wmax);
}
void Session::setSbound(double sbound) {
    const CallGuard guard(*this, "setSbound");
    m_->setParameter("sbound", "VALUE", m_->params.sbound, sbound);
}

// ---- laws and rules -----------------------------------------------------------------------------

using detail::onOff;

void Session::setDurationRule(DurationRule rule) {
    const CallGuard guard(*this, "setDurationRule");
    m_->setting("spline " + durationRuleName(rule), [&] {
        m_->params.limits.rule = rule;
        m_->changed();
    });
}
void Session::setFeedforward(bool on) {
    const CallGuard guard(*this, "setFeedforward");
    m_->setting(std::string("feedforward ") + onOff(on), [&] {
        m_->params.feedforward = on;
        m_->changed();
    });
}
void Session::setMatchedStiffness(bool on) {
    const CallGuard guard(*this, "setMatchedStiffness");
    m_->setting(std::string("nstiffness ") + (on ? "lambda" : "unit"),
                [&] { m_->matched_stiffness = on; });
}
void Session::setTieRule(TieRule rule) {
    const CallGuard guard(*this, "setTieRule");
    m_->setting("tie " + tieRuleName(rule), [&] {
        m_->params.limits.tie = rule;
        m_->changed();
    });
}
void Session::setAliasRule(AliasRule rule) {
    const CallGuard guard(*this, "setAliasRule");
    m_->setting("alias " + aliasRuleName(rule), [&] {
        m_->params.limits.alias = rule;
        m_->changed();
    });
}

// The kit's bit field: bit 0 the shoulder behind, bit 1 the elbow down, bit 2 the wrist flipped
// (sin q5 < 0); none keeps the arm's own branch (osclab's default).
void Session::setElbow(ElbowBits bits) {
    const CallGuard guard(*this, "setElbow");
    m_->setting(bits ? "elbow " + std::to_string(*bits) : "elbow current",
                [&] { m_->setElbowBits(bits); });
}

void Session::Impl::setElbowBits(ElbowBits bits) {
    if (!ik) {
        throw SessionError(
            "elbow: " + model.name +
            " has no closed-form IK (its numerical IK looks near the configuration)");
    }
    if (bits && (*bits < 0 || *bits > 7))
        throw SessionError("elbow: expected 0 to 7 or current, got '" + std::to_string(*bits) +
                           "'");
    elbow = bits;
}

void Session::setPolicy(Policy policy, double sigma0, double eps2max) {
    const CallGuard guard(*this, "setPolicy");
    const std::string line = policy == Policy::Lab    ? "policy lab"
                             : policy == Policy::None ? "policy none"
                                                      : "policy damped " + detail::exact(sigma0) +
                                                            " " + detail::exact(eps2max);
    m_->setting(line, [&] {
        if (policy == Policy::Lab) {
            m_->sim->setPolicy(std::make_shared<LabFallbackPolicy>());
        } else if (policy == Policy::None) {
            m_->sim->setPolicy(std::make_shared<NoFallbackPolicy>());
        } else {
            Impl::ranged("policy", "SIGMA0", sigma0);
            Impl::ranged("policy", "EPS2MAX", eps2max);
            m_->sim->setPolicy(std::make_shared<DampedLambdaPolicy>(sigma0, eps2max));
        }
    });
}

void Session::setOrientation(Representation rep) {
    const CallGuard guard(*this, "setOrientation");
    m_->setting("orientation " + representationName(rep), [&] {
        m_->typed_rep = rep;
        m_->params.representation = planningRepresentation(rep);
        m_->changed();
    });
}

// ---- the task and the null space ----------------------------------------------------------------

void Session::setTask(TaskSpace task, std::vector<std::string> levels) {
    const CallGuard guard(*this, "setTask");
    std::string line = "task " + taskSpaceName(task);
    for (const std::string& l : levels) line += " " + l;
    m_->setting(line, [&] { m_->setTaskLevels(task, std::move(levels)); });
}

void Session::Impl::setTaskLevels(TaskSpace task, std::vector<std::string> levels) {
    if (task != TaskSpace::Hierarchy) {
        if (!levels.empty())
            throw SessionError("task: usage: task pose|position|hierarchy [LEVEL..]");
        params.task = task;
        changed();
        return;
    }
    if (levels.empty()) levels = defaultHierarchy();
    try {
        checkHierarchy(levels);
    } catch (const std::invalid_argument& e) {
        throw SessionError("task: " + std::string(e.what()));
    }
    params.task = task;
    params.hierarchy = std::move(levels);
    changed();
}

void Session::setPosture(bool on) {
    const CallGuard guard(*this, "setPosture");
    m_->setting(std::string("posture ") + onOff(on), [&] {
        m_->params.posture.posture = on;
        m_->params.posture.q_posture.resize(0);  // on: the configuration when each task starts
        m_->changed();
    });
}

void Session::setPosture(const VectorXd& q) {
    const CallGuard guard(*this, "setPosture");
    m_->setting("posture " + detail::degreeList(q), [&] {
        m_->params.posture.q_posture = m_->jointGoal("posture", q);
        m_->params.posture.posture = true;
        m_->changed();
    });
}

void Session::setNullSpace(NullSpacePolicy policy) {
    const CallGuard guard(*this, "setNullSpace");
    m_->setting("null " + nullSpacePolicyName(policy), [&] {
        m_->params.null_space = policy;
        m_->changed();
    });
}

void Session::setLimitAvoidance(bool on, std::optional<double> margin) {
    const CallGuard guard(*this, "setLimitAvoidance");
    std::string line = std::string("limitavoid ") + onOff(on);
    if (on && margin) line += " " + detail::degrees(*margin);
    m_->setting(line, [&] {
        JointLimitAvoidance& l = m_->params.posture.limits;
        if (on && margin) l.margin = Impl::ranged("limitavoid", "MARGIN", *margin, 1 / kDeg);
        l.on = on;
        m_->changed();
    });
}

// ---- the arm's state ----------------------------------------------------------------------------

void Session::setQ(const VectorXd& q) {
    const CallGuard guard(*this, "setQ");
    m_->logged([&] { return Impl::Lines{"setq " + detail::degreeList(q)}; },
               [&] {
                   m_->plan.clear();
                   m_->sim->setConfiguration(m_->jointGoal("setq", q));
                   m_->sim->setController(makeFloat(m_->sim->plant().dof()));
               });
}

void Session::setX(const Pose& pose) {
    const CallGuard guard(*this, "setX");
    m_->logged([&] { return Impl::Lines{"setx " + m_->poseText(pose)}; },
               [&] {
                   m_->plan.clear();
                   const VectorXd q = m_->inverseKinematics("setx", m_->typedPose("setx", pose));
                   m_->sim->setConfiguration(q);
                   m_->sim->setController(makeFloat(m_->sim->plant().dof()));
               });
}

}  // namespace osclab
