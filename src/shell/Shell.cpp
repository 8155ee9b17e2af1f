#include "shell/Shell.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <thread>

#include "control/SampledDamping.h"
#include "model/InverseKinematics.h"
#include "model/Kinematics.h"
#include "model/ModelFile.h"
#include "model/ModelPerturbation.h"
#include "shell/LivePlot.h"
#include "shell/Rerun.h"
#include "shell/ValueRanges.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::VectorXd;

namespace {

constexpr double kDeg = M_PI / 180.0;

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

// Unit quaternion (w, x, y, z) of R with w ≥ 0.
Eigen::Vector4d quaternionOf(const Eigen::Matrix3d& R) {
    Eigen::Quaterniond q(R);
    if (q.w() < 0) q.coeffs() *= -1;
    return {q.w(), q.x(), q.y(), q.z()};
}

}  // namespace

struct Shell::Command {
    const char* name;
    const char* usage;
    const char* help;
    void (Shell::*run)(const Args&);
    /// Reports or displays only: not in the session's command log (commandLog, the sidecar).
    bool query = false;
};

// Every command: name, arguments, one line of help, handler, in `help`'s order: the control
// modes, then the parameters, settings and the rest.
const std::vector<Shell::Command>& Shell::commands() {
    static const std::vector<Command> t = [] {
        std::vector<Command> all = modeCommands();
        const std::vector<Command> rest = settingCommands();
        all.insert(all.end(), rest.begin(), rest.end());
        return all;
    }();
    return t;
}

std::vector<Shell::Command> Shell::modeCommands() {
    return {
        {"float", "float", "no control torque (the arm falls)", &Shell::cmdFloat},
        {"njhold", "njhold", "hold the joint configuration, non-dynamic (G = G' + G)",
         &Shell::cmdJointHold},
        {"jhold", "jhold", "hold the joint configuration, dynamic (M G' + b + G)",
         &Shell::cmdJointHold},
        {"njgoto", "njgoto Q1..Qn", "joint goto (deg), velocity saturated at dqmax, non-dynamic",
         &Shell::cmdJointGoto},
        {"jgoto", "jgoto Q1..Qn", "joint goto (deg), velocity saturated at dqmax, dynamic",
         &Shell::cmdJointGoto},
        {"njtrack", "njtrack Q1..Qn",
         "joint cubic spline (dqmax, ddqmax), non-dynamic (G' + G), G' = -kp(q - q_d) - kv(dq - "
         "dq_d), the assignment's law (feedforward on adds ddq_d)",
         &Shell::cmdJointTrack},
        {"jtrack", "jtrack Q1..Qn",
         "joint cubic spline (dqmax, ddqmax), dynamic (M G' + b + G), G' = -kp(q - q_d) - kv(dq "
         "- dq_d), the assignment's law (feedforward on adds ddq_d)",
         &Shell::cmdJointTrack},
        {"nhold", "nhold", "hold the tip pose, non-dynamic (J^T F + G)", &Shell::cmdHold},
        {"hold", "hold", "hold the tip pose, dynamic (OpDynamics)", &Shell::cmdHold},
        {"ngoto", "ngoto X Y Z ORIENTATION..", "straight line at v <= vmax, w <= wmax, non-dynamic",
         &Shell::cmdGoto},
        {"goto", "goto X Y Z ORIENTATION..", "straight line at v <= vmax, w <= wmax, dynamic",
         &Shell::cmdGoto},
        {"ntrack", "ntrack X Y Z ORIENTATION..",
         "cubic spline under vmax, amax, wmax, non-dynamic (J^T F + G), F = -kp E+(x - x_d) - "
         "kv(v - E+ dx_d), the assignment's law (feedforward on adds a_d)",
         &Shell::cmdTrack},
        {"track", "track X Y Z ORIENTATION..",
         "cubic spline under vmax, amax, wmax, dynamic (J^T(Lambda F + mu + p)), F = -kp E+(x - "
         "x_d) - kv(v - E+ dx_d), the assignment's law (feedforward on adds a_d)",
         &Shell::cmdTrack},
        {"nxtrack", "nxtrack X Y Z ORIENTATION..", "IK of the goal, then njtrack",
         &Shell::cmdJointTrack},
        {"xtrack", "xtrack X Y Z ORIENTATION..", "IK of the goal, then jtrack",
         &Shell::cmdJointTrack},
    };
}

// Over 100 lines on purpose: it is the command table's data (one entry per command: name,
// usage, help, handler), read as a table; splitting it would scatter the table, not simplify it.
std::vector<Shell::Command> Shell::settingCommands() {
    return {
        {"kp", "kp VALUE [joint|op|posture]",
         "position gain (1/s^2) of both mode families, one of them, or the posture task",
         &Shell::cmdGain},
        {"kv", "kv VALUE [joint|op|posture]",
         "velocity gain (1/s) of both mode families, one of them, or the posture task",
         &Shell::cmdGain},
        {"posture", "posture Q1..Qn|on|off",
         "the posture task in the null space (deg; on: at each task's start; off: damping only)",
         &Shell::cmdPosture},
        {"task", "task pose|position|hierarchy [LEVEL..]",
         "what the operational modes control: the tip's pose, its position, or prioritized levels",
         &Shell::cmdTask},
        {"payload", "payload MASS [CX CY CZ]",
         "an unmodelled load (kg) at the tool (m, tool frame) in the plant only",
         &Shell::cmdPayload},
        {"perturb", "perturb LINK mass|com|inertia FACTOR",
         "scale a link's mass, centre of mass or inertia in the plant only", &Shell::cmdPerturb},
        {"plant", "plant FILE|same", "the true arm from another model file, or the model again",
         &Shell::cmdPlant},
        {"limitavoid", "limitavoid on|off [MARGIN]",
         "the null-space joint-limit task: push joints within MARGIN deg (10) of a limit back",
         &Shell::cmdLimitAvoid},
        {"null", "null dynamic|kinematic|none",
         "the null-space projector of the posture task: dynamically consistent, kinematic "
         "(1 - J+ J), or no null-space torque",
         &Shell::cmdNull},
        {"vmax", "vmax M/S", "linear speed limit", &Shell::cmdVmax},
        {"amax", "amax M/S^2", "linear acceleration limit", &Shell::cmdAmax},
        {"wmax", "wmax DEG/S", "angular speed limit", &Shell::cmdWmax},
        {"dqmax", "dqmax DEG/S", "joint speed limit", &Shell::cmdDqmax},
        {"ddqmax", "ddqmax DEG/S^2", "joint acceleration limit", &Shell::cmdDdqmax},
        {"sbound", "sbound VALUE", "singularity threshold (dimensionless, default 0.05)",
         &Shell::cmdSbound},
        {"spline", "spline lab|exact",
         "track's duration for wmax: the assignment's 1.5|E+ dtheta|/wmax (lab, default) or "
         "the path's peak |w| (exact)",
         &Shell::cmdSpline},
        {"feedforward", "feedforward on|off",
         "add the desired acceleration to every tracking law (off, default: the assignment's)",
         &Shell::cmdFeedforward},
        {"nstiffness", "nstiffness unit|lambda",
         "non-dynamic modes: J^T F + G (unit, default) or J^T L0 F + G, L0 = Lambda at the start",
         &Shell::cmdStiffness},
        {"tie", "tie handout|typed",
         "slerp's goal sign: negated when q_f.q_i < 0 (handout, default) or < -1e-9 (typed)",
         &Shell::cmdTie},
        {"alias", "alias typed|nearest",
         "3-parameter goals as typed (default) or the equivalent nearest the start",
         &Shell::cmdAlias},
        {"elbow", "elbow BITS|current",
         "IK branch of setx, xtrack: 1 shoulder back, 2 elbow down, 4 wrist flip (kit PUMA)",
         &Shell::cmdElbow},
        {"policy", "policy lab|none|damped [SIGMA0 EPS2MAX]",
         "what OpDynamics does near singularities (controllers made from now on)",
         &Shell::cmdPolicy},
        {"orientation", "orientation NAME",
         "representation of typed poses: quaternion, euler-zyz, euler-zxz, rpy, rotvec, dcm, "
         "axis-angle",
         &Shell::cmdOrientation},
        {"robottype", "robottype NAME", "alias of orientation", &Shell::cmdOrientation},
        {"setq", "setq Q1..Qn", "place the arm at rest at a configuration (deg)", &Shell::cmdSetq},
        {"setx", "setx X Y Z ORIENTATION..", "place the arm at rest at a pose (IK, current branch)",
         &Shell::cmdSetx},
        {"wait", "wait T", "advance simulated time by T seconds", &Shell::cmdWait},
        {"settle", "settle [TOL] [TIMEOUT]",
         "advance until the tip is still and at its goal (m, s; default 0.001, 20)",
         &Shell::cmdSettle},
        {"jpos", "jpos", "joint angles (deg)", &Shell::cmdJpos, true},
        {"jvel", "jvel", "joint velocities (deg/s)", &Shell::cmdJvel, true},
        {"torq", "torq", "joint torques applied (N m)", &Shell::cmdTorq, true},
        {"xpos", "xpos", "tip pose in the current representation (m, deg)", &Shell::cmdXpos, true},
        {"wforce", "wforce", "the operational force F commanded and the wrench at the tool",
         &Shell::cmdWforce, true},
        {"curtime", "curtime", "simulated time (s)", &Shell::cmdCurtime, true},
        {"simspeed", "simspeed [RATE|max]",
         "simulated s per wall s of the last run; RATE paces runs at most RATE x real time",
         &Shell::cmdSimspeed, true},
        {"status", "status", "mode, law, parameters, integrator, plant effects, singularity",
         &Shell::cmdStatus, true},
        {"startgather", "startgather FILE [RATE] [overwrite]",
         "record to CSV (+ FILE.json) at RATE Hz (default: every servo tick)",
         &Shell::cmdStartGather},
        {"stopgather", "stopgather", "close the gather file", &Shell::cmdStopGather},
        {"startplot", "startplot COLUMN..",
         "plot gather columns live in a gnuplot window (needs a display)", &Shell::cmdStartPlot,
         true},
        {"stopplot", "stopplot", "close the live plot", &Shell::cmdStopPlot, true},
        {"plotrate", "plotrate HZ", "live plot redraws per second of wall time (default 5)",
         &Shell::cmdPlotRate, true},
        {"integrator", "integrator NAME [ACCURACY]",
         "rkm, rk3, rk2, euler, semi-euler2, verlet, cpodes-bdf, cpodes-adams, cvode-bdf, "
         "cvode-adams, rk4 (one step per servo tick; no friction or stops)",
         &Shell::cmdIntegrator},
        {"servo", "servo HZ|continuous",
         "sample the controller at HZ (zero-order hold), or evaluate it continuously",
         &Shell::cmdServo},
        {"friction", "friction on|off", "joint friction in the plant", &Shell::cmdPlantEffect},
        {"torqlim", "torqlim on|off", "actuator torque limits", &Shell::cmdPlantEffect},
        {"jlimit", "jlimit on|off", "joint-limit stops in the plant", &Shell::cmdPlantEffect},
        {"load", "load SCRIPT", "run the commands of a script file", &Shell::cmdLoad, true},
        {"reset", "reset", "back to the initial state and default parameters", &Shell::cmdReset},
        {"help", "help [CMD]", "this list, or one command", &Shell::cmdHelp, true},
        {"quit", "quit", "leave (also exit)", nullptr, true},
        {"exit", "exit", "leave", nullptr, true},
    };
}

std::vector<std::string> Shell::commandNames() {
    std::vector<std::string> names;
    for (const Command& c : commands()) names.emplace_back(c.name);
    return names;
}

const std::vector<std::pair<std::string, std::vector<std::string>>>& Shell::commandThemes() {
    static const std::vector<std::pair<std::string, std::vector<std::string>>> themes = {
        {"motion in operational space",
         {"nhold", "hold", "ngoto", "goto", "ntrack", "track", "nxtrack", "xtrack", "float"}},
        {"motion in joint space", {"njhold", "jhold", "njgoto", "jgoto", "njtrack", "jtrack"}},
        {"gains and limits",
         {"kp", "kv", "vmax", "amax", "wmax", "dqmax", "ddqmax", "sbound", "nstiffness", "torqlim",
          "jlimit"}},
        {"laws and rules",
         {"spline", "feedforward", "tie", "alias", "policy", "orientation", "elbow"}},
        {"task and null space", {"task", "posture", "null", "limitavoid"}},
        {"the arm and the plant",
         {"setq", "setx", "payload", "perturb", "plant", "friction", "robottype", "reset"}},
        {"time and integration", {"wait", "settle", "integrator", "servo", "simspeed"}},
        {"what the arm is doing", {"jpos", "jvel", "torq", "xpos", "wforce", "curtime", "status"}},
        {"recording", {"startgather", "stopgather", "startplot", "stopplot", "plotrate"}},
        {"the session", {"load", "help", "quit", "exit"}},
    };
    return themes;
}

std::vector<std::string> Shell::nearestCommands(const std::string& word, std::size_t count) {
    // Levenshtein distance, one row at a time.
    auto distance = [](const std::string& a, const std::string& b) {
        std::vector<std::size_t> row(b.size() + 1);
        for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
        for (std::size_t i = 1; i <= a.size(); ++i) {
            std::size_t diagonal = row[0];
            row[0] = i;
            for (std::size_t j = 1; j <= b.size(); ++j) {
                const std::size_t up = row[j];
                row[j] = std::min(
                    {row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
                diagonal = up;
            }
        }
        return row[b.size()];
    };
    std::vector<std::pair<std::size_t, std::string>> near;
    for (const Command& c : commands()) {
        const std::size_t d = distance(word, c.name);
        if (d <= 2) near.emplace_back(d, c.name);
    }
    std::stable_sort(near.begin(), near.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<std::string> names;
    for (const auto& n : near)
        if (names.size() < count) names.push_back(n.second);
    return names;
}

std::vector<std::string> Shell::modeCommandNames() {
    std::vector<std::string> names;
    for (const Command& c : modeCommands()) names.emplace_back(c.name);
    return names;
}

std::atomic<bool>& Shell::interrupted() {
    static std::atomic<bool> flag{false};
    return flag;
}

Shell::Shell(RobotModel model, std::ostream& out, std::string out_dir)
    : model_(std::move(model)), out_(out), notes_(&std::cerr), out_dir_(std::move(out_dir)) {
    try {
        ik_ = std::make_unique<PumaInverseKinematics>(model_);
    } catch (const std::invalid_argument&) {
        ik_.reset();  // xtrack then reports that this model has no closed-form IK
    }
    model_digest_ = modelDigest(model_);
    resetSimulation();
}

Shell::~Shell() {
    try {
        closeGather();
    } catch (const std::exception& e) {  // the rows are written; only the final sidecar is lost
        *notes_ << "warning: " << e.what() << "\n";
    }
}

void Shell::resetSimulation() {
    SimulationOptions opt;
    opt.integrator = integrator_;
    opt.accuracy = accuracy_;
    opt.servo_rate = servo_;
    sim_ = std::make_unique<Simulation>(model_, opt);
    true_arm_ = TrueArm{};
    sim_->setInterruptFlag(&interrupted());
    // The actuators saturate by default, as the real arm's amplifiers do (`torqlim off` for
    // ideal actuators, e.g. to see what a law commands).
    sim_->setTorqueLimits(true);
    params_ = ControlParameters{};
    params_.representation = planningRepresentation(typed_rep_);
    sim_->setParameters(params_);
}

bool Shell::execute(const std::string& line) {
    // A UTF-8 byte-order mark (an editor's, at the start of a file) is not part of a command.
    const std::string raw = line.rfind("\xEF\xBB\xBF", 0) == 0 ? line.substr(3) : line;
    std::istringstream in(raw.substr(0, raw.find('#')));
    std::string name;
    if (!(in >> name)) return true;
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const auto& table = commands();
    const auto it =
        std::find_if(table.begin(), table.end(), [&](const Command& c) { return name == c.name; });
    if (it == table.end()) {
        throw ShellError("unknown command '" + name + "' (type help for the list)");
    }
    if (it->run == nullptr) return false;  // quit, exit
    Args a{*it, name, {}};
    for (std::string w; in >> w;) a.words.push_back(w);
    sim_->setParameters(params_);
    // The session's record of the command (not of a query): the line as run, its times, and
    // why it ended early when it failed after moving time on. A line refused as bad input
    // changed nothing and is not recorded.
    const double t0 = sim_->time();
    record_line_.clear();
    record_planned_.clear();
    auto record = [&](const std::string& error) {
        if (it->query || name == "reset") return;
        std::string as_run = record_line_;
        if (as_run.empty()) {
            as_run = name;
            for (const std::string& w : a.words) as_run += " " + w;
        }
        const bool interrupted = error.rfind("interrupted at", 0) == 0 ||
                                 error.find(": interrupted at") != std::string::npos;
        log_.push_back({t0, sim_->time(), as_run, error, interrupted, record_planned_});
        updateSidecar();
    };
    try {
        (this->*(it->run))(a);
    } catch (const SimulationError& e) {
        watchFrame();
        const ShellError failed(name + ": " + e.what());  // the integrator failed, it diverged
        if (sim_->time() != t0) record(failed.what());
        throw failed;
    } catch (const ShellError& e) {
        if (sim_->time() != t0) record(e.what());  // a settle that timed out, Ctrl-C
        throw;
    }
    record("");
    if (plot_) plot_->redraw();
    watchFrame();
    return true;
}

// ---- argument helpers ---------------------------------------------------------------------------

void Shell::expectArgs(const Args& a, std::size_t lo, std::size_t hi) const {
    if (a.size() < lo || a.size() > hi) {
        throw ShellError(a.name() + ": usage: " + a.command.usage);
    }
}

std::vector<double> Shell::numbers(const Args& a, std::size_t from) const {
    std::vector<double> v;
    for (std::size_t i = from; i < a.size(); ++i) v.push_back(number(a, i));
    return v;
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

double Shell::ranged(const Args& a, std::size_t i, const char* value) const {
    const double v = number(a, i);
    const ValueRange& r = valueRange(a.command.name, value);
    if (!r.contains(v)) {
        // The value's name where the command takes several (settle: TOL, TIMEOUT).
        int ranges = 0;
        for (const ValueRange& x : valueRanges())
            ranges += a.command.name == std::string(x.command);
        const std::string what = ranges > 1 ? std::string(value) + " " : std::string();
        throw ShellError(a.name() + ": " + what + a[i] + " is outside the allowed range " +
                         r.text());
    }
    return v;
}

double Shell::rangedValue(const Args& a, const char* value) const {
    expectArgs(a, 1, 1);
    return ranged(a, 0, value);
}

bool Shell::onOff(const Args& a) const {
    if (a.size() != 1 || (a[0] != "on" && a[0] != "off")) {
        throw ShellError(a.name() + ": expected on or off");
    }
    return a[0] == "on";
}

VectorXd Shell::jointGoal(const Args& a) const {
    const std::vector<double> v = numbers(a, 0);
    const int n = sim_->plant().dof();
    if (static_cast<int>(v.size()) != n) {
        throw ShellError(a.name() + ": expected " + std::to_string(n) +
                         " joint angles (deg), got " + std::to_string(v.size()));
    }
    VectorXd q(n);
    for (int i = 0; i < n; ++i) {
        const Joint& j = model_.joints[static_cast<std::size_t>(i)];
        const double deg = v[static_cast<std::size_t>(i)];
        const bool limited = std::isfinite(j.q_min) && std::isfinite(j.q_max);
        const double lo = limited ? j.q_min / kDeg : -kUnlimitedJointRange;
        const double hi = limited ? j.q_max / kDeg : kUnlimitedJointRange;
        // A goal typed at a limit, rounded as printed, is at it.
        const double slack = 1e-9 * std::max(1.0, std::abs(hi - lo));
        if (deg < lo - slack || deg > hi + slack) {
            throw ShellError(a.name() + ": joint " + std::to_string(i + 1) + " = " + a[i] +
                             " deg is outside its range [" + num(lo) + ", " + num(hi) + "] deg");
        }
        q[i] = deg * kDeg;
    }
    return q;
}

// Under `task position` a goal is a point: x y z alone is a whole command, and an orientation
// typed after it is checked but not pursued, so that it sets neither the motion nor its duration
// (the goal's orientation is the arm's as it is).
TypedPose Shell::positionGoal(const Args& a) {
    const std::vector<double> v = numbers(a, 0);
    TypedPose p;
    if (v.size() == 3) {
        p.representation = params_.representation;
    } else {
        try {
            p = parseTypedPose(typed_rep_, v, true);
        } catch (const PoseInputError& e) {
            throw ShellError(a.name() +
                             ": under task position a goal is X Y Z (m), or a pose whose "
                             "orientation is left as it is: " +
                             e.what() + " (orientation " + representationName(typed_rep_) + ")");
        }
        *notes_
            << "note: " << a.name()
            << ": task position: the orientation typed is not pursued (the arm keeps its own)\n";
    }
    p.x = currentPose(params_.representation, sim_->controllerModel());
    p.p = Eigen::Vector3d(v[0], v[1], v[2]);
    p.x.head<3>() = p.p;
    return p;
}

TypedPose Shell::typedPose(const Args& a) {
    if (params_.task == TaskSpace::Position) return positionGoal(a);
    try {
        TypedPose p = parseTypedPose(typed_rep_, numbers(a, 0), true);
        for (const std::string& w : p.warnings)
            *notes_ << "warning: " << a.name() << ": " << w << "\n";
        return p;
    } catch (const PoseInputError& e) {
        throw ShellError(a.name() + ": " + e.what() + " (orientation " +
                         representationName(typed_rep_) + ")");
    }
}

VectorXd Shell::inverseKinematics(const Args& a, const TypedPose& pose) const {
    if (!ik_) {
        // No closed form (Corke's PUMA, the 7-joint arms): damped least squares from the current
        // configuration, near the posture when one is set.
        const IkResult r = solveInverseKinematics(
            model_, pose.p, pose.R, sim_->plant().q(sim_->state()), params_.posture.q_posture);
        if (!r.ok) throw ShellError(a.name() + ": " + r.reason);
        return r.q;
    }
    try {
        const VectorXd q = sim_->plant().q(sim_->state());
        if (elbow_) return ik_->solveOnBranch(pose.p, pose.R, *elbow_, q);
        return ik_->solveNear(pose.p, pose.R, q);
    } catch (const IkError& e) {
        throw ShellError(a.name() + ": " + e.what());
    }
}

void Shell::requireReachable(const Args& a, const TypedPose& pose) const {
    try {
        if (ik_ && params_.task != TaskSpace::Position) {  // a point needs no orientation
            ik_->requireReachable(pose.p, pose.R);
            return;
        }
    } catch (const IkError& e) {
        throw ShellError(a.name() + ": " + e.what());
    }
    // Without a closed-form IK: within the chain's reach, every link length and offset in line.
    const double reach = chainReach(model_);
    if (!(pose.p.norm() <= reach)) {
        throw ShellError(a.name() + ": goal out of reach: " + num(pose.p.norm()) +
                         " m from the base, beyond the chain's reach of " + num(reach) + " m");
    }
}

// ---- control modes ------------------------------------------------------------------------------

namespace {
// The n* variant of a command is the non-dynamic one.
bool dynamicVariant(const std::string& name) { return name[0] != 'n'; }
}  // namespace

// One line when the damping of the mode just started diverges under the servo's hold
// (SampledDamping.h): the arm would chatter at its torque limits instead of holding.
void Shell::warnIfDampingUnstable(const std::string& command) {
    const Simulation& s = *sim_;
    const ControlMode mode = s.controller().mode();
    if (!s.options().sampled || mode == ControlMode::Float) return;
    const OpSpaceData& d = s.model();
    const int n = s.plant().dof();
    const bool operational = isOperational(mode);
    const double kv = operational ? params_.operational_gains.kv : params_.joint_gains.kv;
    Eigen::MatrixXd D1;
    if (isDynamic(mode)) {
        D1 = d.M;  // kv M (joint), about kv JᵀΛJ, at most kv M (operational)
    } else {
        D1 = operational ? Eigen::MatrixXd(d.J.transpose() * d.J) : Eigen::MatrixXd::Identity(n, n);
    }
    const SampledDamping sd = sampledDamping(d.M, D1, kv, 1.0 / s.options().servo_rate);
    if (sd.ratio <= 1.0) return;
    *notes_ << "warning: " << command << ": at the " << num(s.options().servo_rate)
            << " Hz servo the damping kv = " << num(kv) << " diverges along joint " << sd.joint + 1
            << " (" << model_.joints[static_cast<std::size_t>(sd.joint)].name << "): it needs kv < "
            << num(sd.kv_max)
            << (isDynamic(mode) ? "" : " here, or the dynamic mode, which scales it by M") << "\n";
}

void Shell::cmdFloat(const Args& a) {
    expectArgs(a, 0, 0);
    sim_->setController(makeFloat(sim_->plant().dof()));
}

void Shell::cmdJointHold(const Args& a) {
    expectArgs(a, 0, 0);
    Simulation& s = *sim_;
    s.setController(makeJointHold(s.plant().q(s.state()), dynamicVariant(a.name()), params_));
    warnIfDampingUnstable(a.name());
}

void Shell::cmdJointGoto(const Args& a) {
    sim_->setController(makeJointGoto(jointGoal(a), dynamicVariant(a.name()), params_));
    warnIfDampingUnstable(a.name());
}

void Shell::cmdJointTrack(const Args& a) {
    const bool from_pose = a.name() == "nxtrack" || a.name() == "xtrack";
    const VectorXd q_goal = from_pose ? inverseKinematics(a, typedPose(a)) : jointGoal(a);
    Simulation& s = *sim_;
    const int n = s.plant().dof();
    const JointSpline spline(s.plant().q(s.state()), q_goal, VectorXd::Constant(n, params_.dqmax),
                             VectorXd::Constant(n, params_.ddqmax), s.time());
    s.setController(makeJointTrack(spline, dynamicVariant(a.name()), params_));
    warnIfDampingUnstable(a.name());
    nlohmann::ordered_json plan;
    plan["t0"] = spline.startTime();
    plan["duration"] = spline.duration();
    plan["binding_joint"] = spline.bindingJoint() + 1;
    plan["binding"] = spline.bindingIsSpeed() ? "dqmax" : "ddqmax";
    plan["q_goal"] = std::vector<double>(q_goal.data(), q_goal.data() + q_goal.size());
    record_planned_ = plan.dump();
}

// An operational mode needs at least as many joints as its task has rows: a 6-row pose task on
// a 3-joint arm cannot be met (it ended 10 cm off with every tick clamped), so it is refused in
// one line that names the task that fits.
void Shell::requireTaskFits(const Args& a) const {
    if (params_.task == TaskSpace::Hierarchy) return;  // lower levels give way by design
    const int n = sim_->plant().dof(), rows = taskRows(params_, n);
    if (rows <= n) return;
    throw ShellError(a.name() + ": the " + (params_.task == TaskSpace::Pose ? "pose" : "position") +
                     " task has " + std::to_string(rows) + " rows and this arm " +
                     std::to_string(n) + " joint" + (n == 1 ? "" : "s") +
                     (n >= 3 ? ": use task position (3 rows), or joint space (jgoto, jtrack)"
                             : ": use joint space (jhold, jgoto, jtrack)"));
}

void Shell::cmdHold(const Args& a) {
    expectArgs(a, 0, 0);
    requireTaskFits(a);
    Simulation& s = *sim_;
    s.setController(makeOperationalHold(currentPose(params_.representation, s.controllerModel()),
                                        dynamicVariant(a.name()), taskParameters(), s.policy()));
    warnIfDampingUnstable(a.name());
}

void Shell::cmdGoto(const Args& a) {
    requireTaskFits(a);
    const TypedPose p = typedPose(a);
    requireReachable(a, p);
    sim_->setController(
        makeOperationalGoto(p.x, dynamicVariant(a.name()), taskParameters(), sim_->policy()));
    warnIfDampingUnstable(a.name());
}

void Shell::cmdTrack(const Args& a) {
    requireTaskFits(a);
    const TypedPose p = typedPose(a);
    requireReachable(a, p);
    Simulation& s = *sim_;
    const int k = parameterCount(params_.representation);
    // From the arm's orientation as it is (principal values: a quaternion with w >= 0), to the
    // goal as typed; the spline applies the tie and alias rules.
    const OperationalSpline spline(params_.representation,
                                   currentPose(params_.representation, s.controllerModel()), p.x,
                                   params_.limits, s.time());
    s.setController(
        makeOperationalTrack(spline, dynamicVariant(a.name()), taskParameters(), s.policy()));
    warnIfDampingUnstable(a.name());
    out_ << a.name() << ": duration " << num(spline.duration()) << " s, set by "
         << bindingLimitName(spline.binding()) << "\n";
    nlohmann::ordered_json plan;
    plan["t0"] = spline.startTime();
    plan["duration"] = spline.duration();
    plan["binding"] = bindingLimitName(spline.binding());
    plan["rule"] = durationRuleName(params_.limits.rule);
    plan["geodesic"] = spline.rotationAngle();
    plan["path_angle"] = spline.pathAngle();
    plan["peak_w"] = spline.peakAngularSpeed();
    plan["start"] =
        std::vector<double>(spline.start().data(), spline.start().data() + spline.start().size());
    plan["goal"] =
        std::vector<double>(spline.goal().data(), spline.goal().data() + spline.goal().size());
    plan["goal_changed"] = spline.goalChanged();
    if (params_.representation == Representation::Quaternion) {
        plan["q_dot"] = spline.quaternionDot();
        plan["tie"] = tieRuleName(params_.limits.tie);
        plan["slerp_angle"] = spline.slerpAngle();
        plan["slerp_axis"] = {spline.slerpAxis().x(), spline.slerpAxis().y(),
                              spline.slerpAxis().z()};
    }
    record_planned_ = plan.dump();
    if (spline.goalChanged()) {
        // What the rule did to the goal typed, in the units typed.
        const OrientationParams typed = p.x.tail(k), used = spline.goal().tail(k);
        const bool deg = hasAngles(params_.representation);
        std::string was, now;
        for (int i = 0; i < k; ++i) {
            was += (i ? " " : "") + num(deg ? typed[i] / kDeg : typed[i]);
            now += (i ? " " : "") + num(deg ? used[i] / kDeg : used[i]);
        }
        if (params_.representation == Representation::Quaternion) {
            *notes_ << "note: " << a.name() << ": the goal quaternion " << was << " was negated to "
                    << now << " (q_f.q_i = " << num(spline.quaternionDot()) << " < 0, tie "
                    << tieRuleName(params_.limits.tie) << ")\n";
        } else {
            *notes_ << "note: " << a.name() << ": the goal angles " << was
                    << " deg were wrapped to " << now << " deg (alias nearest)\n";
        }
    }
    if (spline.peakAngularSpeed() > params_.limits.wmax * (1 + 1e-9)) {
        *notes_ << "warning: " << a.name() << ": the " << durationRuleName(params_.limits.rule)
                << " rule plans |w| up to " << num(spline.peakAngularSpeed() / kDeg)
                << " deg/s, over wmax = " << num(params_.limits.wmax / kDeg) << " deg/s\n";
    }
}

// ---- parameters ---------------------------------------------------------------------------------

void Shell::cmdGain(const Args& a) {
    expectArgs(a, 1, 2);
    const double v = ranged(a, 0, "VALUE");
    const std::string family = a.size() == 2 ? a[1] : "both";
    if (family != "both" && family != "joint" && family != "op" && family != "posture") {
        throw ShellError(a.name() + ": family must be joint, op or posture, got '" + family + "'");
    }
    const bool kp = a.name() == "kp";
    if (family == "posture") {
        (kp ? params_.posture.gains.kp : params_.posture.gains.kv) = v;
        return;
    }
    if (family != "op") (kp ? params_.joint_gains.kp : params_.joint_gains.kv) = v;
    if (family != "joint") (kp ? params_.operational_gains.kp : params_.operational_gains.kv) = v;
}

void Shell::cmdVmax(const Args& a) { params_.limits.vmax = rangedValue(a, "M/S"); }
void Shell::cmdAmax(const Args& a) { params_.limits.amax = rangedValue(a, "M/S^2"); }
void Shell::cmdWmax(const Args& a) { params_.limits.wmax = rangedValue(a, "DEG/S") * kDeg; }
void Shell::cmdDqmax(const Args& a) { params_.dqmax = rangedValue(a, "DEG/S") * kDeg; }
void Shell::cmdDdqmax(const Args& a) { params_.ddqmax = rangedValue(a, "DEG/S^2") * kDeg; }
void Shell::cmdSbound(const Args& a) { params_.sbound = rangedValue(a, "VALUE"); }

void Shell::cmdSpline(const Args& a) {
    expectArgs(a, 1, 1);
    try {
        params_.limits.rule = parseDurationRule(a[0]);
    } catch (const std::invalid_argument& e) {
        throw ShellError("spline: " + std::string(e.what()));
    }
}

void Shell::cmdFeedforward(const Args& a) { params_.feedforward = onOff(a); }

void Shell::cmdStiffness(const Args& a) {
    expectArgs(a, 1, 1);
    if (a[0] != "unit" && a[0] != "lambda")
        throw ShellError("nstiffness: expected unit or lambda, got '" + a[0] + "'");
    matched_stiffness_ = a[0] == "lambda";
}

void Shell::cmdTie(const Args& a) {
    expectArgs(a, 1, 1);
    try {
        params_.limits.tie = parseTieRule(a[0]);
    } catch (const std::invalid_argument& e) {
        throw ShellError("tie: " + std::string(e.what()));
    }
}

void Shell::cmdAlias(const Args& a) {
    expectArgs(a, 1, 1);
    try {
        params_.limits.alias = parseAliasRule(a[0]);
    } catch (const std::invalid_argument& e) {
        throw ShellError("alias: " + std::string(e.what()));
    }
}

// The kit's bit field: bit 0 the shoulder behind, bit 1 the elbow down, bit 2 the wrist flipped
// (sin q5 < 0); `current` keeps the arm's own branch (osclab's default).
void Shell::cmdElbow(const Args& a) {
    expectArgs(a, 1, 1);
    if (!ik_) {
        throw ShellError("elbow: " + model_.name +
                         " has no closed-form IK (its numerical IK looks near the configuration)");
    }
    if (a[0] == "current") {
        elbow_.reset();
        return;
    }
    const double bits = number(a, 0);
    if (bits != std::floor(bits) || bits < 0 || bits > 7)
        throw ShellError("elbow: expected 0 to 7 or current, got '" + a[0] + "'");
    const int b = static_cast<int>(bits);
    elbow_ = IkBranch{(b & 1) == 0, (b & 2) == 0, (b & 4) == 0};
}

void Shell::cmdPolicy(const Args& a) {
    expectArgs(a, 1, 3);
    const std::string& name = a[0];
    if (name == "lab" || name == "none") {
        expectArgs(a, 1, 1);
        if (name == "lab") {
            sim_->setPolicy(std::make_shared<LabFallbackPolicy>());
        } else {
            sim_->setPolicy(std::make_shared<NoFallbackPolicy>());
        }
    } else if (name == "damped") {
        if (a.size() == 2) throw ShellError(std::string("policy: usage: ") + a.command.usage);
        double sigma0 = 0.05, eps2 = 0.01;
        if (a.size() == 3) {
            sigma0 = ranged(a, 1, "SIGMA0");
            eps2 = ranged(a, 2, "EPS2MAX");
        }
        sim_->setPolicy(std::make_shared<DampedLambdaPolicy>(sigma0, eps2));
    } else {
        throw ShellError("policy: unknown policy '" + name + "' (lab, none or damped)");
    }
}

void Shell::cmdPosture(const Args& a) {
    expectArgs(a, 1, static_cast<std::size_t>(sim_->plant().dof()));
    if (a.size() == 1 && (a[0] == "on" || a[0] == "off")) {
        params_.posture.posture = a[0] == "on";
        params_.posture.q_posture.resize(0);  // on: the configuration when each task starts
        return;
    }
    params_.posture.q_posture = jointGoal(a);
    params_.posture.posture = true;
}

void Shell::cmdTask(const Args& a) {
    expectArgs(a, 1, 5);
    try {
        const TaskSpace task = parseTaskSpace(a[0]);
        if (task != TaskSpace::Hierarchy) {
            expectArgs(a, 1, 1);
            params_.task = task;
            return;
        }
        std::vector<std::string> levels;
        for (std::size_t i = 1; i < a.size(); ++i) levels.push_back(a[i]);
        if (levels.empty()) levels = defaultHierarchy();
        checkHierarchy(levels);
        params_.task = task;
        params_.hierarchy = levels;
    } catch (const std::invalid_argument& e) {
        throw ShellError("task: " + std::string(e.what()));
    }
}

// ---- the true arm (the plant) beside the controller's model ---------------------------------

void Shell::cmdPayload(const Args& a) {
    if (a.size() != 1 && a.size() != 4)
        throw ShellError(std::string("payload: usage: ") + a.command.usage);
    TrueArm next = true_arm_;
    next.payload_mass = ranged(a, 0, "MASS");
    next.payload_com.setZero();
    for (std::size_t i = 1; i < a.size(); ++i)
        next.payload_com[static_cast<Eigen::Index>(i - 1)] = ranged(a, i, "C");
    installTrueArm(a.name(), next);
}

void Shell::cmdPerturb(const Args& a) {
    expectArgs(a, 3, 3);
    const int joint = jointIndex(model_, a[0]);
    if (joint < 0) {
        throw ShellError("perturb: no link '" + a[0] + "' (1.." + std::to_string(model_.dof()) +
                         " or a joint's name)");
    }
    TrueArm next = true_arm_;
    try {
        next.perturbations.push_back({joint, parseLinkProperty(a[1]), ranged(a, 2, "FACTOR")});
    } catch (const std::invalid_argument& e) {
        throw ShellError("perturb: " + std::string(e.what()));
    }
    installTrueArm(a.name(), next);
}

void Shell::cmdPlant(const Args& a) {
    expectArgs(a, 1, 1);
    TrueArm next;  // `same`: no file, no payload, no perturbation
    if (a[0] != "same") {
        fs::path p = a[0];
        if (p.is_relative() && !script_dirs_.empty() && !fs::exists(p))
            p = fs::path(script_dirs_.back()) / p;
        next.file = p.string();
        std::error_code ec;
        const fs::path absolute = fs::absolute(p, ec);
        record_line_ = "plant " + (ec ? p : absolute).string();  // rerun from anywhere
    }
    installTrueArm(a.name(), next);
}

RobotModel Shell::TrueArm::build(const RobotModel& model) const {
    RobotModel arm = file.empty() ? model : loadModelFile(file);
    for (const Perturbation& p : perturbations)
        arm = withPerturbedLink(arm, p.joint, p.property, p.factor);
    return withPayload(arm, payload_mass, payload_com);
}

// A new plant for the true arm `next`, the arm at rest where it is, time back at 0, under float;
// the settings (parameters, integrator, servo, policy, plant switches) kept. Refused, changing
// nothing, while a gather file is open or when the arm cannot be built.
void Shell::installTrueArm(const std::string& command, const TrueArm& next) {
    if (gather_) throw ShellError(command + ": stop the gather first (the plant is rebuilt)");
    const Simulation& old = *sim_;
    std::unique_ptr<Simulation> sim;
    try {
        const RobotModel arm = next.build(model_);
        if (arm.dof() != model_.dof()) {
            throw std::invalid_argument(arm.source_file + " has " + std::to_string(arm.dof()) +
                                        " joints, the model " + std::to_string(model_.dof()));
        }
        sim = std::make_unique<Simulation>(arm, old.options());
        if (!next.same()) sim->setControllerModel(&model_);
    } catch (const std::exception& e) {
        throw ShellError(command + ": " + e.what());
    }
    sim->setInterruptFlag(&interrupted());
    sim->setTorqueLimits(old.plant().torqueLimitsEnabled(old.state()));
    sim->setFriction(old.plant().frictionEnabled(old.state()));
    sim->setJointLimits(old.plant().jointLimitsEnabled(old.state()));
    sim->setPolicy(old.policy());
    sim->setParameters(params_);
    sim->setConfiguration(old.plant().q(old.state()));
    sim_ = std::move(sim);
    true_arm_ = next;
}

void Shell::cmdLimitAvoid(const Args& a) {
    expectArgs(a, 1, 2);
    JointLimitAvoidance& l = params_.posture.limits;
    if (a[0] != "on" && a[0] != "off")
        throw ShellError("limitavoid: expected on or off, got '" + a[0] + "'");
    if (a[0] == "off") {
        expectArgs(a, 1, 1);
        l.on = false;
        return;
    }
    if (a.size() == 2) l.margin = ranged(a, 1, "MARGIN") * kDeg;
    l.on = true;
}

void Shell::cmdNull(const Args& a) {
    expectArgs(a, 1, 1);
    try {
        params_.null_space = parseNullSpacePolicy(a[0]);
    } catch (const std::invalid_argument& e) {
        throw ShellError("null: " + std::string(e.what()));
    }
}

// The parameters an operational task starts with: the posture, unless one was given, is the
// configuration now. Kept for the gather file's null-space columns.
const ControlParameters& Shell::taskParameters() {
    task_params_ = params_;
    if (task_params_.posture.q_posture.size() == 0)
        task_params_.posture.q_posture = sim_->plant().q(sim_->state());
    JointLimitAvoidance& limits = task_params_.posture.limits;
    const int n = sim_->plant().dof();
    limits.q_min.resize(n);
    limits.q_max.resize(n);
    for (int i = 0; i < n; ++i) {
        limits.q_min[i] = model_.joints[static_cast<std::size_t>(i)].q_min;
        limits.q_max[i] = model_.joints[static_cast<std::size_t>(i)].q_max;
    }
    // nstiffness lambda: the non-dynamic laws scaled by the controller's Λ here, at the start.
    task_params_.stiffness_scale = Matrix6d::Identity();
    if (matched_stiffness_) {
        if (params_.task != TaskSpace::Pose)
            throw ShellError("nstiffness lambda applies to pose tasks (task pose), not to '" +
                             taskSpaceName(params_.task) + "'");
        task_params_.stiffness_scale = sim_->controllerModel().Lambda;
    }
    return task_params_;
}

void Shell::cmdOrientation(const Args& a) {
    expectArgs(a, 1, 1);
    try {
        typed_rep_ = parseRepresentation(a[0]);
    } catch (const std::invalid_argument& e) {
        throw ShellError(a.name() + ": " + e.what());
    }
    params_.representation = planningRepresentation(typed_rep_);
}

// ---- time ---------------------------------------------------------------------------------------

void Shell::cmdSetq(const Args& a) {
    const VectorXd q = jointGoal(a);
    sim_->setConfiguration(q);
    sim_->setController(makeFloat(sim_->plant().dof()));
}

void Shell::cmdSetx(const Args& a) {
    const VectorXd q = inverseKinematics(a, typedPose(a));
    sim_->setConfiguration(q);
    sim_->setController(makeFloat(sim_->plant().dof()));
}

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
}  // namespace

void Shell::cmdWait(const Args& a) {
    const double t = rangedValue(a, "T");
    const bool long_wait = t > kLongWait;
    if (long_wait) {
        *notes_ << "wait: " << num(t) << " s of simulated time (" << humanDuration(t)
                << "); progress every few seconds, Ctrl-C stops it\n";
    }
    advance(t, long_wait ? "wait" : nullptr);
}

double Shell::goalDistance() const {
    const Simulation& s = *sim_;
    const DesiredState ds = s.controller().desired(s.time());
    const OpSpaceData& d = s.model();
    if (ds.operational && ds.x.size() > 3) return (d.p_WT - ds.x.head<3>()).norm();
    if (ds.q.size() == s.plant().dof()) {
        return (computeChainPoses(s.plant().model(), ds.q).p_op - d.p_WT).norm();
    }
    return 0.0;
}

void Shell::cmdSettle(const Args& a) {
    expectArgs(a, 0, 2);
    const double tol = a.size() > 0 ? ranged(a, 0, "TOL") : 1e-3;
    const double timeout = a.size() > 1 ? ranged(a, 1, "TIMEOUT") : 20.0;
    Simulation& s = *sim_;
    const double t_end = s.time() + timeout;
    while (true) {
        const double err = goalDistance();
        const OpSpaceData& d = s.model();
        const double speed = (d.J * d.dq).head<3>().norm();
        // At the goal, still, and the desired motion itself finished (a spline's end).
        const bool finished = s.time() >= s.controller().desired(s.time()).end_time;
        if (err < tol && speed < tol && finished) break;
        if (s.time() >= t_end) {
            throw ShellError("settle: not settled within " + num(timeout) + " s (error " +
                             num(err) + " m, speed " + num(speed) + " m/s)");
        }
        advance(0.01);
    }
}

void Shell::advance(double duration, const char* progress) {
    // In chunks: the gather rate (or 10 ms), so that rows land on time and Ctrl-C is noticed.
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    Clock::time_point last_report = start;
    const double t_start = sim_->time();
    const double t_end = sim_->time() + duration;
    while (sim_->time() < t_end - 1e-12) {
        if (progress != nullptr && Clock::now() - last_report > std::chrono::seconds(5)) {
            last_report = Clock::now();
            const double done = (sim_->time() - t_start) / duration;
            const double wall = std::chrono::duration<double>(last_report - start).count();
            *notes_ << progress << ": " << num(std::round(done * 1000) / 10)
                    << "% (t = " << num(sim_->time()) << " s), about "
                    << humanDuration(wall * (1 - done) / done) << " of wall time left\n";
        }
        if (interrupted().exchange(false))
            throw ShellError("interrupted at t = " + num(sim_->time()));
        double next = std::min(t_end, sim_->time() + 0.01);
        if (gather_) next = std::min(next, next_gather_);
        if (next > sim_->time()) {
            try {
                sim_->advance(next - sim_->time());
            } catch (const SimulationInterrupted& e) {
                interrupted() = false;
                throw ShellError(e.what());
            }
        }
        if (gather_ && sim_->time() >= next_gather_ - 1e-12) {
            gatherRow();
            next_gather_ += 1.0 / gather_->rate();
        }
        watchFrame();
        // simspeed RATE: no faster than RATE × real time (it changes nothing in the run).
        // Slept in slices of at most 50 ms, so that Ctrl-C stops a slow-motion run at once.
        if (pace_ > 0) {
            const double due = (sim_->time() - t_start) / pace_;
            for (double wall = std::chrono::duration<double>(Clock::now() - start).count();
                 due > wall && !interrupted().load();
                 wall = std::chrono::duration<double>(Clock::now() - start).count())
                std::this_thread::sleep_for(
                    std::chrono::duration<double>(std::min(0.05, due - wall)));
        }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    if (wall > 0 && sim_->time() > t_start) measured_speed_ = (sim_->time() - t_start) / wall;
}

// ---- queries ------------------------------------------------------------------------------------

void Shell::cmdJpos(const Args&) {
    out_ << joinNumbers(sim_->plant().q(sim_->state()), 1 / kDeg) << "\n";
}
void Shell::cmdJvel(const Args&) {
    out_ << joinNumbers(sim_->plant().dq(sim_->state()), 1 / kDeg) << "\n";
}
void Shell::cmdTorq(const Args&) { out_ << joinNumbers(sim_->appliedTorque()) << "\n"; }
void Shell::cmdCurtime(const Args&) { out_ << num(sim_->time()) << "\n"; }

// F as the mode's law commands it at this instant, and the wrench at the operational point
// beyond gravity's compensation, f = J̄ᵀ(Γ − G) with the controller's J̄ and G (= ΛF + μ under
// OpDynamics, F under JᵀF + G; J⁻ᵀ(Γ − G) for the PUMA's square J).
void Shell::cmdWforce(const Args& a) {
    expectArgs(a, 0, 0);
    const Simulation& s = *sim_;
    const OpSpaceData& cm = s.controllerModel();
    const SingularityReport sr = computeSingularities(cm, params_.sbound);
    const VectorXd q = s.plant().q(s.state());
    Vector6d F;
    if (s.controller().operationalForce(ControlInput{s.time(), cm, q, sr}, F)) {
        out_ << "F " << joinNumbers(F) << "   (" << modeName(s.controller().mode())
             << "'s law: " << (isDynamic(s.controller().mode()) ? "m/s^2, rad/s^2" : "N, N m")
             << ")\n";
    } else {
        out_ << "F none   (" << modeName(s.controller().mode()) << " is not an operational mode)\n";
    }
    // With the controller's model: what the actuators exert beyond its gravity compensation
    // (an unmodelled load's weight shows here).
    const Vector6d f = cm.Jbar.transpose() * (s.appliedTorque() - cm.G);
    out_ << "f " << joinNumbers(f)
         << "   (N, N m at the operational point, base frame, beyond gravity)\n";
}

void Shell::cmdSimspeed(const Args& a) {
    expectArgs(a, 0, 1);
    if (a.size() == 1) {
        pace_ = a[0] == "max" ? 0.0 : ranged(a, 0, "RATE");
        return;
    }
    out_ << (measured_speed_ > 0 ? num(measured_speed_) : std::string("none yet"))
         << "   (simulated s per wall s of the last run; paced "
         << (pace_ > 0 ? "at most " + num(pace_) + " x real time" : std::string("no")) << ")\n";
}

void Shell::cmdStartPlot(const Args& a) {
    if (a.size() == 0) throw ShellError("startplot: usage: " + std::string(a.command.usage));
    if (!gather_)
        throw ShellError(
            "startplot: no gather file is open (startgather first: it plots its rows)");
    const std::vector<std::string> columns = gatherColumns(sim_->plant().dof());
    for (const std::string& w : a.words)
        if (std::find(columns.begin(), columns.end(), w) == columns.end() || w == "mode")
            throw ShellError("startplot: '" + w + "' is not a gather column (docs/shell.md)");
    plot_.reset();
    try {
        plot_ = std::make_unique<LivePlot>(a.words, plot_rate_);
    } catch (const LivePlotUnavailable& e) {
        // Not an error: the run goes on, recorded in its gather file.
        *notes_ << "startplot: " << e.what() << "; plot the gather file afterwards (osclab plot)\n";
    }
}

void Shell::cmdStopPlot(const Args& a) {
    expectArgs(a, 0, 0);
    plot_.reset();
}

void Shell::cmdPlotRate(const Args& a) {
    plot_rate_ = rangedValue(a, "HZ");
    if (plot_) plot_->setRate(plot_rate_);
}

void Shell::cmdXpos(const Args&) {
    const OpSpaceData& d = sim_->model();
    const OrientationParams th = toParameters(typed_rep_, d.R_WT);
    VectorXd shown(th.size());
    for (Eigen::Index i = 0; i < th.size(); ++i) {
        const bool angle =
            hasAngles(typed_rep_) && (typed_rep_ != Representation::AxisAngle || i == 3);
        shown[i] = angle ? th[i] / kDeg : th[i];
    }
    out_ << joinNumbers(d.p_WT) << " " << joinNumbers(shown) << "\n";
}

// The status line of a redundant arm's null space ("" for n <= 6).
std::string Shell::nullSpaceStatus() const {
    if (sim_->plant().dof() <= taskRows(params_, sim_->plant().dof())) return "";
    const PostureTask& t = params_.posture;
    std::string posture = "the configuration at each task's start";
    if (!t.posture) {
        posture = "off (damping only)";
    } else if (t.q_posture.size() > 0) {
        posture.clear();
        for (Eigen::Index i = 0; i < t.q_posture.size(); ++i)
            posture += (i ? " " : "") + num(t.q_posture[i] / kDeg);
        posture += " deg";
    }
    std::string task = taskSpaceName(params_.task);
    if (params_.task == TaskSpace::Hierarchy)
        for (const std::string& level : params_.hierarchy) task += " " + level;
    return "task " + task + ", null " + nullSpacePolicyName(params_.null_space) + ", posture " +
           posture + ", kp " + num(t.gains.kp) + " / kv " + num(t.gains.kv) +
           " (posture), limitavoid " +
           (t.limits.on ? "on (" + num(t.limits.margin / kDeg) + " deg)" : std::string("off")) +
           "\n";
}

std::string Shell::lawStatus() const {
    const ControlParameters& p = params_;
    const char* handout = " (the assignment's)";
    const char* option = " (osclab's option)";
    std::string s = "law: tracking F = -kp E+(x - x_d) - kv(v - E+ dx_d)";
    s += p.feedforward ? " + a_d, feedforward on" + std::string(option)
                       : ", feedforward off" + std::string(handout);
    s += "; spline " + durationRuleName(p.limits.rule) +
         (p.limits.rule == DurationRule::Lab ? handout : option);
    s += ", tie " + tieRuleName(p.limits.tie) +
         (p.limits.tie == TieRule::Handout ? handout : option);
    s += ", alias " + aliasRuleName(p.limits.alias) +
         (p.limits.alias == AliasRule::Typed ? handout : option);
    s += ", nstiffness " + std::string(matched_stiffness_ ? "lambda" : "unit") +
         (matched_stiffness_ ? option : handout);
    if (ik_)
        s += ", elbow " +
             (elbow_ ? std::to_string((elbow_->shoulder_front ? 0 : 1) +
                                      (elbow_->elbow_up ? 0 : 2) + (elbow_->wrist_positive ? 0 : 4))
                     : std::string("current"));
    return s + "\n";
}

void Shell::cmdStatus(const Args&) {
    const Simulation& s = *sim_;
    const SingularityReport sr = s.singularity();
    const ControlParameters& p = params_;
    out_ << "mode " << modeName(s.controller().mode()) << ", t = " << num(s.time())
         << " s, orientation " << representationName(typed_rep_) << "\n"
         << "kp " << num(p.joint_gains.kp) << " / " << num(p.operational_gains.kp)
         << " (joint / op), kv " << num(p.joint_gains.kv) << " / " << num(p.operational_gains.kv)
         << ", vmax " << num(p.limits.vmax) << " m/s, amax " << num(p.limits.amax)
         << " m/s^2, wmax " << num(p.limits.wmax / kDeg) << " deg/s, dqmax " << num(p.dqmax / kDeg)
         << " deg/s, ddqmax " << num(p.ddqmax / kDeg) << " deg/s^2, sbound " << num(p.sbound)
         << ", policy " << s.policy()->name() << ", spline " << durationRuleName(p.limits.rule)
         << "\n"
         << lawStatus() << "integrator " << s.options().integrator << " "
         << num(s.options().accuracy) << ", servo " << num(s.options().servo_rate) << " Hz"
         << (s.options().sampled ? " (sampled)" : " (continuous)") << ", friction "
         << (s.plant().frictionEnabled(s.state()) ? "on" : "off") << ", torqlim "
         << (s.plant().torqueLimitsEnabled(s.state()) ? "on" : "off") << " ("
         << s.torqueLimitTicks() << " ticks clamped), jlimit "
         << (s.plant().jointLimitsEnabled(s.state()) ? "on" : "off") << "\n"
         << nullSpaceStatus() << "singular " << (sr.singular() ? "yes" : "no")
         << (sr.has_named ? " (wrist " + num(sr.wrist) + ", elbow " + num(sr.elbow) + ", head " +
                                num(sr.head) + ")"
                          : " (scaled sigma_min " + num(sr.sigma_scaled) + ")")
         << ", gather " << (gather_ ? gather_->path() : std::string("off")) << "\n";
}

// ---- gather files -------------------------------------------------------------------------------

void Shell::cmdStartGather(const Args& a) {
    expectArgs(a, 1, 3);
    // FILE, then optionally a rate and/or the word overwrite, in either order.
    double rate = sim_->options().servo_rate;
    bool overwrite = false;
    for (std::size_t i = 1; i < a.size(); ++i) {
        if (a[i] == "overwrite") {
            overwrite = true;
            continue;
        }
        rate = ranged(a, i, "RATE");
    }
    const std::string path =
        fs::path(a[0]).is_absolute() ? a[0] : (fs::path(out_dir_) / a[0]).string();
    // The running gather's own file is replaced only on request (it then restarts there).
    if (gather_ && fs::path(path) == fs::path(gather_->path())) {
        if (!overwrite) {
            throw ShellError("startgather: " + path +
                             " is being written (add 'overwrite' to restart it)");
        }
        closeGather();
    }
    // The new file is opened before the running one is closed: a refused startgather changes
    // nothing. Its record starts now: the settings, the mode, and this command's place in the
    // log (pushed when the command returns).
    GatherRecord record{
        settingsJson(), sim_->time(), log_.size(), modeName(sim_->controller().mode()), path, rate};
    std::unique_ptr<GatherWriter> next;
    try {
        next = std::make_unique<GatherWriter>(path, sim_->plant().dof(), rate, overwrite,
                                              sidecar(record, nullptr));
    } catch (const io::FileError& e) {
        throw ShellFailure(std::string("startgather: ") + e.what());
    } catch (const std::runtime_error& e) {
        throw ShellError(std::string("startgather: ") + e.what());
    }
    closeGather();
    gather_record_ = std::move(record);
    gather_ = std::move(next);
    const Simulation& s = *sim_;
    gather_energy_ = {s.kineticEnergy() + s.potentialEnergy(), s.actuatorWork(), s.frictionWork()};
    gatherRow();
    next_gather_ = s.time() + 1.0 / rate;
}

void Shell::cmdStopGather(const Args& a) {
    expectArgs(a, 0, 0);
    closeGather();
}

namespace {

// The controller's desired tip pose (and twist) now, in the base frame: x_d in the operational
// modes, the kinematics of q_d in the joint modes. False, leaving the outputs, without one.
bool desiredTip(const Simulation& s, Representation rep, Eigen::Vector3d& p_d, Eigen::Matrix3d& R_d,
                Vector6d* twist_d) {
    const DesiredState ds = s.controller().desired(s.time());
    const int n = s.plant().dof();
    if (ds.operational && ds.x.size() > 3) {
        const int k = parameterCount(rep);
        p_d = ds.x.head<3>();
        R_d = toRotation(rep, ds.x.tail(k));
        if (twist_d) *twist_d = ds.twist;
        return true;
    }
    if (ds.q.size() != n) return false;
    const ChainPoses c = computeChainPoses(s.plant().model(), ds.q);
    p_d = c.p_op;
    R_d = c.tool.linear();
    for (int i = 0; i < n && twist_d; ++i) {
        twist_d->head<3>() += c.axis[i].cross(c.p_op - c.axis_origin[i]) * ds.dq[i];
        twist_d->tail<3>() += c.axis[i] * ds.dq[i];
    }
    return true;
}

}  // namespace

void Shell::watchFrame() const {
    if (watcher_ == nullptr) return;
    const Simulation& s = *sim_;
    ShellFrame f;
    f.t = s.time();
    f.model = &s.plant().model();
    f.q = s.plant().q(s.state());
    f.has_desired = desiredTip(s, params_.representation, f.p_WD, f.R_WD, nullptr);
    f.mode = modeName(s.controller().mode());
    f.fallback = s.usedFallback();
    watcher_->frame(f);
}

// The gather ends where the disk stopped taking rows; the run stops with it.
void Shell::gatherFailed(const io::FileError& e) {
    const std::unique_ptr<GatherWriter> closing = std::move(gather_);
    const std::string why = e.what();
    try {
        closing->close();
        closing->writeSidecar(sidecar(gather_record_, closing.get(), why));
    } catch (const io::FileError&) {
        // The disk takes nothing more: the sidecar stays the one written after the last
        // command, and the rows are whole.
    }
    throw ShellFailure(why + " (the gather stopped at t = " + num(sim_->time()) + " s; its " +
                       std::to_string(closing->rows()) + " rows are whole)");
}

// One row from the current state: the model computed once for the whole row.
void Shell::gatherRow() {
    const Simulation& s = *sim_;
    const SimTK::State& st = s.state();
    const OpSpaceData& d = s.model();
    const SingularityReport sr = computeSingularities(d, params_.sbound);
    s.plant().system().realize(st, SimTK::Stage::Acceleration);
    const int n = s.plant().dof();
    VectorXd ddq(n);
    for (int i = 0; i < n; ++i) ddq[i] = st.getUDot()[i];

    GatherRow r;
    r.t = s.time();
    r.q = s.plant().q(st);
    r.dq = d.dq;
    r.tau = s.appliedTorque();
    r.p = d.p_WT;
    r.quat = quaternionOf(d.R_WT);
    r.twist = d.J * d.dq;
    r.accel = (d.J * ddq + d.Jdot_qdot).head<3>();

    // Desired pose and twist: the controller's, in the base frame (the tip's own without one).
    Eigen::Matrix3d R_d = d.R_WT;
    r.p_d = d.p_WT;
    desiredTip(s, params_.representation, r.p_d, R_d, &r.twist_d);
    r.quat_d = quaternionOf(R_d);
    r.mode = modeName(s.controller().mode());
    r.singular = sr.singular();
    r.ke = s.kineticEnergy();
    r.pe = s.potentialEnergy();
    r.sigma_min = sr.sigma_min;
    r.cond_lambda = lambdaCondition(d);
    r.fallback = s.usedFallback();
    r.work = s.actuatorWork();
    r.fwork = s.frictionWork();
    // Energy balance since the gather started: zero up to integration error.
    r.ebal = (r.ke + r.pe - gather_energy_[0]) - (r.work - gather_energy_[1]) -
             (r.fwork - gather_energy_[2]);
    const ConstraintErrors ce = s.plant().constraintErrors(st);
    r.qerr = ce.position;
    r.uerr = ce.velocity;
    if (isOperational(s.controller().mode())) {
        // What the command does below the task, evaluated by the controller at this row's state.
        // (With a controller model that is not the plant, the controller's own quantities.)
        const OpSpaceData& cm = s.controllerModel();
        const SingularityReport csr =
            s.hasControllerModel() ? computeSingularities(cm, params_.sbound) : sr;
        const NullSpaceTerms t = s.controller().nullSpaceTerms(ControlInput{r.t, cm, r.q, csr});
        r.null_tau = t.torque_norm;
        r.posture_err = t.posture_error;
        r.self_motion = t.self_motion;
        r.null_power = t.power;
    }
    try {
        gather_->write(r);
    } catch (const io::FileError& e) {
        gatherFailed(e);
    }
    if (plot_) {
        // The live plot's columns, by their place in the gather file's header.
        const std::vector<std::string> names = gatherColumns(n);
        const std::vector<double> all = gatherValues(r);
        std::vector<double> v;
        for (const std::string& c : plot_->columns())
            v.push_back(all[static_cast<std::size_t>(std::find(names.begin(), names.end(), c) -
                                                     names.begin())]);
        plot_->add(r.t, v);
    }
}

// ---- simulation settings ------------------------------------------------------------------------

void Shell::cmdIntegrator(const Args& a) {
    expectArgs(a, 1, 2);
    const double acc = a.size() == 2 ? ranged(a, 1, "ACCURACY") : sim_->options().accuracy;
    try {
        sim_->setIntegrator(a[0], acc);
    } catch (const std::invalid_argument& e) {
        throw ShellError(std::string("integrator: ") + e.what());
    }
    integrator_ = a[0];
    accuracy_ = acc;
}

// The simulation refuses what its integrator cannot do (rk4: continuous control, friction,
// stops): one line naming the command, and nothing changed.
void Shell::cmdServo(const Args& a) {
    expectArgs(a, 1, 1);
    try {
        if (a[0] == "continuous") {
            sim_->setSampled(false);
        } else {
            const double rate = ranged(a, 0, "HZ");
            sim_->setServoRate(rate);
            sim_->setSampled(true);
            servo_ = rate;
        }
    } catch (const std::invalid_argument& e) {
        throw ShellError(a.name() + ": " + e.what());
    }
}

void Shell::cmdPlantEffect(const Args& a) {
    const bool on = onOff(a);
    try {
        if (a.name() == "friction") {
            sim_->setFriction(on);
        } else if (a.name() == "torqlim") {
            sim_->setTorqueLimits(on);
        } else {
            sim_->setJointLimits(on);
        }
    } catch (const std::invalid_argument& e) {
        throw ShellError(a.name() + ": " + e.what());
    }
}

// ---- session ------------------------------------------------------------------------------------

void Shell::cmdLoad(const Args& a) {
    expectArgs(a, 1, 1);
    if (script_dirs_.size() >= kMaxScriptDepth) {
        throw ShellError("load: scripts nested " + std::to_string(kMaxScriptDepth) +
                         " deep (does a script load itself?)");
    }
    fs::path p = a[0];
    if (p.is_relative() && !script_dirs_.empty()) p = fs::path(script_dirs_.back()) / p;
    std::ostringstream err;
    const ScriptStatus st = runScriptLines(p.string(), err, false, setup_only_);
    if (st.failed != 0) {
        std::string msg = err.str();
        if (!msg.empty() && msg.back() == '\n') msg.pop_back();
        if (st.failure) throw ShellFailure("load: " + msg);  // the scripts around it stop too
        throw ShellError("load: " + msg);
    }
}

void Shell::cmdReset(const Args& a) {
    expectArgs(a, 0, 0);
    closeGather();
    log_.clear();  // a fresh session: the commands before it make nothing after it
    elbow_.reset();
    matched_stiffness_ = false;
    typed_rep_ = Representation::Quaternion;
    integrator_ = "rkm";
    accuracy_ = 1e-6;
    servo_ = 1000.0;
    resetSimulation();
}

void Shell::cmdHelp(const Args& a) {
    expectArgs(a, 0, 1);
    const auto& table = commands();
    if (a.size() == 1) {
        const auto it = std::find_if(table.begin(), table.end(),
                                     [&](const Command& c) { return a[0] == c.name; });
        if (it == table.end()) throw ShellError("help: unknown command '" + a[0] + "'");
        out_ << it->usage << "\n  " << it->help << "\n";
        for (const ValueRange& r : valueRanges()) {
            if (a[0] == r.command) out_ << "  " << r.value << " in " << r.text() << "\n";
        }
        return;
    }
    // By theme, in the table's order within each (help CMD gives one command's ranges).
    bool first = true;
    for (const auto& [theme, names] : commandThemes()) {
        out_ << (first ? "" : "\n") << theme << ":\n";
        first = false;
        for (const std::string& name : names) {
            const auto it = std::find_if(table.begin(), table.end(),
                                         [&](const Command& c) { return name == c.name; });
            if (it == table.end()) continue;
            char buf[200];
            std::snprintf(buf, sizeof buf, "  %-36s %s\n", it->usage, it->help);
            out_ << buf;
        }
    }
}

int Shell::runScript(const std::string& path, std::ostream& err, bool keep_going) {
    return runScriptLines(path, err, keep_going, false).failed;
}

Shell::ScriptStatus Shell::runScriptLines(const std::string& path, std::ostream& err,
                                          bool keep_going, bool setup_only) {
    ScriptStatus st;
    std::error_code ec;
    const bool folder = fs::is_directory(path, ec);
    std::ifstream in(path);
    if (!in || folder) {
        st.failed = -1;
        st.first_where = path;
        st.first_message =
            folder ? "cannot read script: it is a folder (give a .osc file)" : "cannot read script";
        err << path << ": " << st.first_message << "\n";
        return st;
    }
    script_dirs_.push_back(fs::path(path).parent_path().string());
    // setup_only holds for the scripts this one loads too: the first startgather at any depth
    // ends them all.
    const bool outermost = setup_only && !setup_only_;
    if (setup_only) setup_only_ = true;
    int line_no = 0;
    for (std::string line; std::getline(in, line) && !stopped_at_gather_;) {
        ++line_no;
        if (setup_only_ &&
            line.substr(0, line.find('#')).find("startgather") != std::string::npos) {
            stopped_at_gather_ = true;
            break;
        }
        try {
            if (!execute(line)) break;
        } catch (const std::exception& e) {
            const std::string where = path + ":" + std::to_string(line_no);
            err << where << ": " << e.what() << "\n";
            if (st.failed++ == 0) {
                st.first_where = where;
                st.first_message = e.what();
            }
            // A file the disk does not take stops the script whatever keep_going: the next
            // lines would fail the same way.
            if (dynamic_cast<const ShellFailure*>(&e) != nullptr) {
                st.failure = true;
                break;
            }
            if (!keep_going) break;
        }
    }
    script_dirs_.pop_back();
    if (outermost) setup_only_ = stopped_at_gather_ = false;
    return st;
}

}  // namespace osclab
