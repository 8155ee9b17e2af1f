// The shell's command table: every command's name, usage, one line of help and handler, their
// themes for `help`, and the nearest names for a typo (shell/Shell.h).
#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "session/ValueRanges.h"
#include "shell/CommandTable.h"

namespace osclab {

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
         &Shell::cmdXtrack},
        {"xtrack", "xtrack X Y Z ORIENTATION..", "IK of the goal, then jtrack", &Shell::cmdXtrack},
    };
}

// The table's second part: the parameters, laws, task and orientation, then the arm, time,
// queries, recording and the session.
std::vector<Shell::Command> Shell::settingCommands() {
    std::vector<Command> all = parameterCommands();
    const std::vector<Command> rest = sessionCommands();
    all.insert(all.end(), rest.begin(), rest.end());
    const std::vector<Command> force = forceCommands();
    all.insert(all.end(), force.begin(), force.end());
    return all;
}

// Gains, limits, laws and rules, the task and null space, the true arm, the orientation.
std::vector<Shell::Command> Shell::parameterCommands() {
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
    };
}

// The arm's state, time, queries, recording, integration and the session.
std::vector<Shell::Command> Shell::sessionCommands() {
    return {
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
        {"step", "step T1..Tn",
         "hold the joint torques T (N m) for one servo period: the plant driven directly",
         &Shell::cmdStep},
        {"zerotime", "zerotime",
         "set the simulated clock to 0, all else kept (not while gathering or tracking)",
         &Shell::cmdZerotime},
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
         "cvode-adams, rk4 (one step per servo tick), dopri5 (error-controlled; rk4 and dopri5 on "
         "osclab's own dynamics: sampled servo, no friction, stops or contact)",
         &Shell::cmdIntegrator},
        {"servo", "servo HZ|continuous | servo delay N",
         "sample the controller at HZ (zero-order hold), or evaluate it continuously; delay: "
         "each tick's command applied N ticks later (0, the lab's)",
         &Shell::cmdServo},
        {"friction", "friction on|off", "joint friction in the plant", &Shell::cmdPlantEffect},
        {"divergence", "divergence SPEED|limits",
         "stop a run as diverged past SPEED rad/s (default 1000; limits: 10 x each velocity limit)",
         &Shell::cmdDivergence},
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
        {"time and integration",
         {"wait", "settle", "step", "zerotime", "integrator", "servo", "simspeed", "divergence"}},
        {"what the arm is doing", {"jpos", "jvel", "torq", "xpos", "wforce", "curtime", "status"}},
        {"recording", {"startgather", "stopgather", "startplot", "stopplot", "plotrate"}},
        {"contact and force",
         {"scene", "fcontrol", "flaw", "fdir", "fdes", "fprofile", "faxes", "fgains", "fapproach",
          "flift", "fmax", "fbound", "impedance", "fsensor", "release", "fread"}},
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

namespace {
// A controller of one's own's usage line, from its declared arguments.
std::string userUsage(const ControllerDeclaration& d) {
    switch (d.arguments) {
        case ControllerArguments::Pose:
            return d.name + " X Y Z ORIENTATION..";
        case ControllerArguments::Joints:
            return d.name + " Q1..Qn";
        case ControllerArguments::Numbers: {
            std::string s = d.name;
            for (const NumberArgument& n : d.numbers) {
                std::string upper = n.name;
                for (char& c : upper)
                    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
                s += " " + upper;
            }
            return s;
        }
        case ControllerArguments::None:
            break;
    }
    return d.name;
}
}  // namespace

void Shell::cmdHelp(const Args& a) {
    expectArgs(a, 0, 1);
    const auto& table = commands();
    if (a.size() == 1) {
        const auto it = std::find_if(table.begin(), table.end(),
                                     [&](const Command& c) { return a[0] == c.name; });
        if (session_->hasController(a[0])) {  // a replaced built-in's help is its replacement's
            const ControllerDeclaration& d = session_->controllerDeclaration(a[0]);
            out_ << userUsage(d) << "\n  " << d.help << " (a controller of one's own: " << d.origin
                 << (session_->replacesBuiltIn(a[0]) ? ", in place of the built-in law" : "")
                 << ")\n";
            for (const NumberArgument& n : d.numbers)
                out_ << "  " << n.name << " in [" << n.low << ", " << n.high << "] " << n.unit
                     << "\n";
            return;
        }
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
            // (No fixed buffer: a long usage and help stay whole, with their line break.)
            std::ostringstream line;
            line << "  " << std::left << std::setw(36) << it->usage << " "
                 << (session_->replacesBuiltIn(name)
                         ? "REPLACED by " + session_->controllerDeclaration(name).origin
                         : it->help)
                 << "\n";
            out_ << line.str();
        }
    }
    // The controllers of one's own (Session::addController), after the built-ins.
    const std::vector<std::string> own = session_->controllerNames();
    if (own.empty()) return;
    out_ << "\ncontrollers of one's own:\n";
    for (const std::string& name : own) {
        const ControllerDeclaration& d = session_->controllerDeclaration(name);
        std::ostringstream line;
        line << "  " << std::left << std::setw(36) << userUsage(d) << " " << d.help << " ("
             << d.origin << ")\n";
        out_ << line.str();
    }
}

}  // namespace osclab
