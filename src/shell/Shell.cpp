// The shell's dispatch and its handlers: each parses its line and calls one Session method
// (shell/Shell.h). The table is in ShellTable.cpp, recording and scripts in ShellRecord.cpp.
#include "shell/Shell.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <ostream>
#include <sstream>

#include "control/Controllers.h"
#include "model/Kinematics.h"
#include "session/ValueRanges.h"
#include "shell/CommandTable.h"
#include "shell/LivePlot.h"
#include "simulation/Simulation.h"
#include "trajectory/PoseInput.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::VectorXd;

namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v == 0.0 ? 0.0 : v);
    return buf;
}

std::string joinNumbers(const VectorXd& v, double scale = 1.0) {
    std::string s;
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? " " : "") + num(v[i] * scale);
    return s;
}

}  // namespace

Shell::Shell(RobotModel model, std::ostream& out, std::string out_dir)
    : out_(out),
      out_dir_(std::move(out_dir)),
      session_(std::make_unique<Session>(std::move(model))) {
    session_->setCallLog(false);  // the shell logs each line as it was typed (execute)
}

Shell::~Shell() {
    try {
        closeGather();
    } catch (const std::exception& e) {  // the rows are written; only the final sidecar is lost
        session_->notes() << "warning: " << e.what() << "\n";
    }
}

const Shell::Command* Shell::findCommand(const std::string& line, std::string* word) {
    std::istringstream in(line.substr(0, line.find('#')));
    std::string name;
    in >> name;
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (word != nullptr) *word = name;
    for (const Command& c : commands())
        if (name == c.name) return &c;
    return nullptr;
}

bool Shell::execute(const std::string& line) {
    // A UTF-8 byte-order mark (an editor's, at the start of a file) is not part of a command.
    const std::string raw = line.rfind("\xEF\xBB\xBF", 0) == 0 ? line.substr(3) : line;
    std::istringstream in(raw.substr(0, raw.find('#')));
    std::string name;
    if (!(in >> name)) return true;
    const Command* it = findCommand(name, &name);
    // A controller of one's own (Session::addController): a command of its own, after the
    // built-ins.
    const Command user{"", "", "", &Shell::cmdUserController};
    if (it == nullptr && session_->hasController(name)) it = &user;
    if (it == nullptr) {
        throw ShellError("unknown command '" + name + "' (type help for the list)");
    }
    if (it->run == nullptr) return false;  // quit, exit
    Args a{*it, name, {}};
    for (std::string w; in >> w;) a.words.push_back(w);
    // The session's record of the command (not of a query): the line as run, its times, and
    // why it ended early when it failed after moving time on. A line refused as bad input
    // changed nothing and is not recorded.
    Session& s = *session_;
    const double t0 = s.time();
    record_line_.clear();
    s.clearLastPlan();
    auto record = [&](const std::string& error) {
        if (it->query || name == "reset") return;
        std::string as_run = record_line_;
        if (as_run.empty()) {
            as_run = name;
            for (const std::string& w : a.words) as_run += " " + w;
        }
        s.logCommand({t0, s.time(), as_run, error, isInterruption(error), s.lastPlan()});
    };
    try {
        (this->*(it->run))(a);
    } catch (const SimulationError& e) {
        s.watchFrame();
        const ShellError failed(name + ": " + e.what());  // the integrator failed, it diverged
        if (s.time() != t0) record(failed.what());
        throw failed;
    } catch (const ShellFailure& e) {
        if (gather_ && gather_->failed()) gather_.reset();  // its file ended, whole
        if (s.time() != t0) record(e.what());
        throw;
    } catch (const ShellError& e) {
        if (s.time() != t0) record(e.what());  // a settle that timed out, Ctrl-C
        throw;
    }
    record("");
    if (plot_) plot_->redraw();
    s.watchFrame();
    return true;
}

// ---- argument helpers ---------------------------------------------------------------------------

void Shell::expectArgs(const Args& a, std::size_t lo, std::size_t hi) const {
    if (a.size() < lo || a.size() > hi) {
        throw ShellError(a.name() + ": usage: " + a.command.usage);
    }
}

double Shell::number(const Args& a, std::size_t i) const {
    const std::string& w = a[i];
    char* end = nullptr;
    const double x = std::strtod(w.c_str(), &end);
    if (w.empty() || end != w.c_str() + w.size()) {
        throw ShellError(a.name() + ": '" + w + "' is not a number");
    }
    if (!std::isfinite(x)) throw ShellError(a.name() + ": '" + w + "' is not finite");
    return x;
}

// An angle word: degrees, or radians with the suffix rad ("0.5rad", what the session's own log
// writes for a radian value no degree text gives back exactly). Radians.
double Shell::angle(const Args& a, std::size_t i) const {
    const std::string& w = a[i];
    if (isRadianText(w)) {
        const std::string bare = w.substr(0, w.size() - 3);
        char* end = nullptr;
        const double x = std::strtod(bare.c_str(), &end);
        if (end != bare.c_str() + bare.size())
            throw ShellError(a.name() + ": '" + w +
                             "' is not an angle (degrees, or radians as 0.5rad)");
        if (!std::isfinite(x)) throw ShellError(a.name() + ": '" + w + "' is not finite");
        return x;
    }
    return number(a, i) * kDeg;
}

// An angle (rad) within the range of `value`, which is in degrees.
double Shell::rangedAngle(const Args& a, std::size_t i, const char* value) const {
    const double v = angle(a, i), degrees = isRadianText(a[i]) ? v / kDeg : number(a, i);
    if (!valueRange(a.command.name, value).contains(degrees))
        throw ShellError(outOfRange(a.command.name, value, a[i]));
    return v;
}

double Shell::ranged(const Args& a, std::size_t i, const char* value) const {
    const double v = number(a, i);
    if (!valueRange(a.command.name, value).contains(v))
        throw ShellError(outOfRange(a.command.name, value, a[i]));
    return v;
}

double Shell::rangedValue(const Args& a, const char* value) const {
    expectArgs(a, 1, 1);
    return ranged(a, 0, value);
}

double Shell::rangedAngleValue(const Args& a, const char* value) const {
    expectArgs(a, 1, 1);
    return rangedAngle(a, 0, value);
}

bool Shell::onOff(const Args& a) const {
    if (a.size() != 1 || (a[0] != "on" && a[0] != "off")) {
        throw ShellError(a.name() + ": expected on or off");
    }
    return a[0] == "on";
}

// n angles in degrees, as radians, within the joints' ranges (named as typed when not).
VectorXd Shell::jointGoal(const Args& a) const {
    VectorXd q(static_cast<Eigen::Index>(a.size()));
    for (std::size_t i = 0; i < a.size(); ++i) q[static_cast<Eigen::Index>(i)] = angle(a, i);
    session_->requireJointGoal(a.name(), q, a.words);
    return q;
}

// x y z (m) and the orientation's values in the representation typed (degrees for angles).
// Under task position x y z alone is a point; under task pose the orientation is needed.
Pose Shell::typedPose(const Args& a) const {
    const Representation rep = session_->orientation();
    std::vector<double> v;  // the angles in rad (as parseTypedPose turns degrees into rad)
    for (std::size_t i = 0; i < a.size(); ++i) {
        const bool is_angle =
            i >= 3 && hasAngles(rep) && (rep != Representation::AxisAngle || i == 6);
        v.push_back(is_angle ? angle(a, i) : number(a, i));
    }
    if (v.size() < 3) {
        try {  // fewer numbers than a position: the pose reader says what a pose is
            parseTypedPose(rep, v, false);
        } catch (const PoseInputError& e) {
            throw ShellError(a.name() + ": " + e.what() + " (orientation " +
                             representationName(rep) + ")");
        }
    }
    Pose p = Pose::point(v[0], v[1], v[2]);
    if (v.size() > 3 || session_->parameters().task != TaskSpace::Position)
        p.orientation = Orientation::of(rep, {v.begin() + 3, v.end()}, AngleUnit::Radian);
    return p;
}

Law Shell::law(const Args& a) const { return a.name()[0] == 'n' ? Law::NonDynamic : Law::Dynamic; }

template <class Parse>
auto Shell::parsed(const Args& a, Parse&& parse) const -> decltype(parse(std::string())) {
    expectArgs(a, 1, 1);
    try {
        return parse(a[0]);
    } catch (const std::invalid_argument& e) {
        throw ShellError(a.name() + ": " + e.what());
    }
}

// ---- control modes ------------------------------------------------------------------------------

void Shell::cmdFloat(const Args& a) {
    expectArgs(a, 0, 0);
    session_->floatArm();
}

void Shell::cmdJointHold(const Args& a) {
    expectArgs(a, 0, 0);
    session_->jointHold(law(a));
}

void Shell::cmdJointGoto(const Args& a) { session_->jointGoto(jointGoal(a), law(a)); }
void Shell::cmdJointTrack(const Args& a) { session_->jointTrack(jointGoal(a), law(a)); }
void Shell::cmdXtrack(const Args& a) { session_->xtrack(typedPose(a), law(a)); }

void Shell::cmdHold(const Args& a) {
    expectArgs(a, 0, 0);
    session_->hold(law(a));
}

// NAME ARGS..: the registered controller, its arguments as its declaration says.
void Shell::cmdUserController(const Args& a) {
    const ControllerDeclaration& d = session_->controllerDeclaration(a.name());
    Session::ControllerCall call;
    switch (d.arguments) {
        case ControllerArguments::Pose:
            call.pose = typedPose(a);
            break;
        case ControllerArguments::Joints:
            call.q = jointGoal(a);
            break;
        case ControllerArguments::Numbers:
            for (std::size_t i = 0; i < a.size(); ++i) call.numbers.push_back(number(a, i));
            break;
        case ControllerArguments::None:
            if (a.size() > 0) throw ShellError(a.name() + ": takes no arguments");
            break;
    }
    session_->startController(a.name(), call);
}

void Shell::cmdGoto(const Args& a) { session_->gotoPose(typedPose(a), law(a)); }

void Shell::cmdTrack(const Args& a) {
    const TrackPlan plan = session_->track(typedPose(a), law(a));
    out_ << a.name() << ": duration " << num(plan.duration) << " s, set by " << plan.binding
         << "\n";
}

// ---- parameters ---------------------------------------------------------------------------------

void Shell::cmdGain(const Args& a) {
    expectArgs(a, 1, 2);
    const double v = ranged(a, 0, "VALUE");
    const std::string family = a.size() == 2 ? a[1] : "both";
    GainFamily f = GainFamily::Both;
    if (family == "joint") {
        f = GainFamily::Joint;
    } else if (family == "op") {
        f = GainFamily::Operational;
    } else if (family == "posture") {
        f = GainFamily::Posture;
    } else if (family != "both") {
        throw ShellError(a.name() + ": family must be joint, op or posture, got '" + family + "'");
    }
    if (a.name() == "kp") {
        session_->setKp(v, f);
    } else {
        session_->setKv(v, f);
    }
}

void Shell::cmdVmax(const Args& a) { session_->setVmax(rangedValue(a, "M/S")); }
void Shell::cmdAmax(const Args& a) { session_->setAmax(rangedValue(a, "M/S^2")); }
void Shell::cmdWmax(const Args& a) { session_->setWmax(rangedAngleValue(a, "DEG/S")); }
void Shell::cmdDqmax(const Args& a) { session_->setDqmax(rangedAngleValue(a, "DEG/S")); }
void Shell::cmdDdqmax(const Args& a) { session_->setDdqmax(rangedAngleValue(a, "DEG/S^2")); }
void Shell::cmdSbound(const Args& a) { session_->setSbound(rangedValue(a, "VALUE")); }
void Shell::cmdSpline(const Args& a) { session_->setDurationRule(parsed(a, parseDurationRule)); }
void Shell::cmdFeedforward(const Args& a) { session_->setFeedforward(onOff(a)); }
void Shell::cmdTie(const Args& a) { session_->setTieRule(parsed(a, parseTieRule)); }
void Shell::cmdAlias(const Args& a) { session_->setAliasRule(parsed(a, parseAliasRule)); }
void Shell::cmdNull(const Args& a) { session_->setNullSpace(parsed(a, parseNullSpacePolicy)); }

void Shell::cmdStiffness(const Args& a) {
    expectArgs(a, 1, 1);
    if (a[0] != "unit" && a[0] != "lambda")
        throw ShellError("nstiffness: expected unit or lambda, got '" + a[0] + "'");
    session_->setMatchedStiffness(a[0] == "lambda");
}

void Shell::cmdElbow(const Args& a) {
    expectArgs(a, 1, 1);
    if (a[0] == "current" || !session_->hasClosedFormIk()) {
        session_->setElbow(std::nullopt);  // refused without a closed-form IK
        return;
    }
    const double bits = number(a, 0);
    if (bits != std::floor(bits) || bits < 0 || bits > 7)
        throw ShellError("elbow: expected 0 to 7 or current, got '" + a[0] + "'");
    session_->setElbow(static_cast<int>(bits));
}

void Shell::cmdPolicy(const Args& a) {
    expectArgs(a, 1, 3);
    const std::string& name = a[0];
    if (name == "lab" || name == "none") {
        expectArgs(a, 1, 1);
        session_->setPolicy(name == "lab" ? Session::Policy::Lab : Session::Policy::None);
    } else if (name == "damped") {
        if (a.size() == 2) throw ShellError(std::string("policy: usage: ") + a.command.usage);
        if (a.size() == 3) {
            session_->setPolicy(Session::Policy::Damped, ranged(a, 1, "SIGMA0"),
                                ranged(a, 2, "EPS2MAX"));
        } else {
            session_->setPolicy(Session::Policy::Damped);
        }
    } else {
        throw ShellError("policy: unknown policy '" + name + "' (lab, none or damped)");
    }
}

void Shell::cmdPosture(const Args& a) {
    expectArgs(a, 1, static_cast<std::size_t>(session_->dof()));
    if (a.size() == 1 && (a[0] == "on" || a[0] == "off")) {
        session_->setPosture(a[0] == "on");
        return;
    }
    session_->setPosture(jointGoal(a));
}

void Shell::cmdTask(const Args& a) {
    expectArgs(a, 1, 5);
    const TaskSpace task = parsed(Args{a.command, a.command_name, {a[0]}}, parseTaskSpace);
    if (task != TaskSpace::Hierarchy) expectArgs(a, 1, 1);
    session_->setTask(task, {a.words.begin() + 1, a.words.end()});
}

void Shell::cmdLimitAvoid(const Args& a) {
    expectArgs(a, 1, 2);
    if (a[0] != "on" && a[0] != "off")
        throw ShellError("limitavoid: expected on or off, got '" + a[0] + "'");
    if (a[0] == "off") expectArgs(a, 1, 1);
    std::optional<double> margin;
    if (a.size() == 2) margin = rangedAngle(a, 1, "MARGIN");
    session_->setLimitAvoidance(a[0] == "on", margin);
}

void Shell::cmdOrientation(const Args& a) {
    session_->setOrientation(parsed(a, parseRepresentation));
}

// ---- the true arm (the plant) beside the controller's model ---------------------------------

void Shell::cmdPayload(const Args& a) {
    if (a.size() != 1 && a.size() != 4)
        throw ShellError(std::string("payload: usage: ") + a.command.usage);
    const double mass = ranged(a, 0, "MASS");
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    for (std::size_t i = 1; i < a.size(); ++i)
        com[static_cast<Eigen::Index>(i - 1)] = ranged(a, i, "C");
    session_->setPayload(mass, com);
}

void Shell::cmdPerturb(const Args& a) {
    expectArgs(a, 3, 3);
    const RobotModel& model = session_->model();
    const int joint = jointIndex(model, a[0]);
    if (joint < 0) {
        throw ShellError("perturb: no link '" + a[0] + "' (1.." + std::to_string(model.dof()) +
                         " or a joint's name)");
    }
    const LinkProperty property =
        parsed(Args{a.command, a.command_name, {a[1]}}, parseLinkProperty);
    session_->perturb(joint, property, ranged(a, 2, "FACTOR"));
}

std::string Shell::fileArgument(const Args& a, const char* none_word) const {
    expectArgs(a, 1, 1);
    if (a[0] == none_word) return {};
    fs::path p = a[0];
    if (p.is_relative() && !script_dirs_.empty() && !fs::exists(p))
        p = fs::path(script_dirs_.back()) / p;
    return p.string();
}

void Shell::recordFileLine(const Args& a, const std::string& file) {
    if (file.empty()) return;
    std::error_code ec;
    const fs::path absolute = fs::absolute(file, ec);
    record_line_ = a.name() + " " + (ec ? fs::path(file) : absolute).string();
}

void Shell::cmdPlant(const Args& a) {
    const std::string file = fileArgument(a, "same");  // `same`: no file, payload, perturbation
    session_->setPlant(file);
    recordFileLine(a, file);
}

void Shell::cmdPlantEffect(const Args& a) {
    const bool on = onOff(a);
    if (a.name() == "friction") {
        session_->setFriction(on);
    } else if (a.name() == "torqlim") {
        session_->setTorqueLimits(on);
    } else {
        session_->setJointLimits(on);
    }
}

void Shell::cmdSetq(const Args& a) { session_->setQ(jointGoal(a)); }
void Shell::cmdSetx(const Args& a) { session_->setX(typedPose(a)); }

// ---- time and integration -----------------------------------------------------------------------

void Shell::cmdWait(const Args& a) { session_->run(rangedValue(a, "T")); }

void Shell::cmdSettle(const Args& a) {
    expectArgs(a, 0, 2);
    const double tol = a.size() > 0 ? ranged(a, 0, "TOL") : 1e-3;
    const double timeout = a.size() > 1 ? ranged(a, 1, "TIMEOUT") : 20.0;
    session_->settle(tol, timeout);
}

void Shell::cmdIntegrator(const Args& a) {
    expectArgs(a, 1, 2);
    std::optional<double> accuracy;
    if (a.size() == 2) accuracy = ranged(a, 1, "ACCURACY");
    session_->setIntegrator(a[0], accuracy);
}

void Shell::cmdServo(const Args& a) {
    if (a.size() >= 1 && a[0] == "delay") {
        expectArgs(a, 2, 2);
        const double n = ranged(a, 1, "N");
        if (n != std::floor(n))
            throw ShellError("servo delay: N must be a whole number of ticks, got " + a[1]);
        return session_->setServoDelay(static_cast<int>(n));
    }
    expectArgs(a, 1, 1);
    if (a[0] == "continuous") {
        session_->setContinuous();
    } else {
        session_->setServoRate(ranged(a, 0, "HZ"));
    }
}

void Shell::cmdSimspeed(const Args& a) {
    expectArgs(a, 0, 1);
    if (a.size() == 1) {
        session_->setPace(a[0] == "max" ? 0.0 : ranged(a, 0, "RATE"));
        return;
    }
    const double speed = session_->measuredSpeed(), pace = session_->pace();
    out_ << (speed > 0 ? num(speed) : std::string("none yet"))
         << "   (simulated s per wall s of the last run; paced "
         << (pace > 0 ? "at most " + num(pace) + " x real time" : std::string("no")) << ")\n";
}

void Shell::cmdDivergence(const Args& a) {
    expectArgs(a, 1, 1);
    session_->setDivergence(a[0] == "limits" ? 0.0 : ranged(a, 0, "SPEED"));
}

void Shell::cmdReset(const Args& a) {
    expectArgs(a, 0, 0);
    closeGather();
    session_->reset();
}

// ---- queries ------------------------------------------------------------------------------------

void Shell::cmdJpos(const Args&) { out_ << joinNumbers(session_->q(), 1 / kDeg) << "\n"; }
void Shell::cmdJvel(const Args&) { out_ << joinNumbers(session_->dq(), 1 / kDeg) << "\n"; }
void Shell::cmdTorq(const Args&) { out_ << joinNumbers(session_->torque()) << "\n"; }
void Shell::cmdCurtime(const Args&) { out_ << num(session_->time()) << "\n"; }
void Shell::cmdZerotime(const Args& a) {
    expectArgs(a, 0, 0);
    session_->zeroTime();
}
void Shell::cmdStep(const Args& a) {
    const int n = session_->dof();
    expectArgs(a, n, n);
    Eigen::VectorXd tau(n);
    for (int i = 0; i < n; ++i) tau[i] = number(a, i);
    session_->step(tau);
}
void Shell::cmdXpos(const Args&) { out_ << joinNumbers(session_->poseShown()) << "\n"; }

void Shell::cmdWforce(const Args& a) {
    expectArgs(a, 0, 0);
    const std::string mode = session_->modeName();
    Vector6d F;
    if (session_->operationalForce(F)) {
        const bool dynamic = mode[0] != 'n';
        out_ << "F " << joinNumbers(F) << "   (" << mode << "'s law: ";
        if (session_->controllerOrigin() != "built-in") {
            out_ << "as the controller of one's own reports it)\n";
        } else {
            out_ << (dynamic ? "m/s^2, rad/s^2" : "N, N m") << ")\n";
        }
    } else {
        out_ << "F none   (" << mode << " is not an operational mode)\n";
    }
    // With the controller's model: what the actuators exert beyond its gravity compensation
    // (an unmodelled load's weight shows here).
    out_ << "f " << joinNumbers(session_->tipWrench())
         << "   (N, N m at the operational point, base frame, beyond gravity)\n";
}

void Shell::cmdStatus(const Args&) {
    out_ << session_->status() << ", gather " << (gather_ ? gather_->path() : std::string("off"))
         << "\n";
}

}  // namespace osclab
