#include "shell/Shell.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <sstream>

#include "model/Kinematics.h"
#include "trajectory/PoseInput.h"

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

struct CommandHelp {
    const char* usage;
    const char* text;
};

// Every command, its arguments and one line of help.
const std::map<std::string, CommandHelp>& commandTable() {
    static const std::map<std::string, CommandHelp> t = {
        {"float", {"float", "no control torque (the arm falls)"}},
        {"njhold", {"njhold", "hold the joint configuration, non-dynamic (G = G' + G)"}},
        {"jhold", {"jhold", "hold the joint configuration, dynamic (M G' + b + G)"}},
        {"njgoto", {"njgoto Q1..Q6", "joint goto (deg), velocity saturated at dqmax, non-dynamic"}},
        {"jgoto", {"jgoto Q1..Q6", "joint goto (deg), velocity saturated at dqmax, dynamic"}},
        {"njtrack", {"njtrack Q1..Q6", "joint cubic spline (dqmax, ddqmax), non-dynamic"}},
        {"jtrack", {"jtrack Q1..Q6", "joint cubic spline (dqmax, ddqmax), dynamic"}},
        {"nhold", {"nhold", "hold the tip pose, non-dynamic (J^T F + G)"}},
        {"hold", {"hold", "hold the tip pose, dynamic (OpDynamics)"}},
        {"ngoto",
         {"ngoto X Y Z ORIENTATION..", "straight line at v <= vmax, w <= wmax, non-dynamic"}},
        {"goto", {"goto X Y Z ORIENTATION..", "straight line at v <= vmax, w <= wmax, dynamic"}},
        {"ntrack",
         {"ntrack X Y Z ORIENTATION..", "cubic spline under vmax, amax, wmax, non-dynamic"}},
        {"track", {"track X Y Z ORIENTATION..", "cubic spline under vmax, amax, wmax, dynamic"}},
        {"nxtrack", {"nxtrack X Y Z ORIENTATION..", "IK of the goal, then njtrack"}},
        {"xtrack", {"xtrack X Y Z ORIENTATION..", "IK of the goal, then jtrack"}},
        {"kp", {"kp VALUE [joint|op]", "position gain (1/s^2) of both or one mode family"}},
        {"kv", {"kv VALUE [joint|op]", "velocity gain (1/s) of both or one mode family"}},
        {"vmax", {"vmax M/S", "linear speed limit"}},
        {"amax", {"amax M/S^2", "linear acceleration limit"}},
        {"wmax", {"wmax DEG/S", "angular speed limit"}},
        {"dqmax", {"dqmax DEG/S", "joint speed limit"}},
        {"ddqmax", {"ddqmax DEG/S^2", "joint acceleration limit"}},
        {"sbound", {"sbound VALUE", "singularity threshold (dimensionless, default 0.05)"}},
        {"policy",
         {"policy lab|none|damped [SIGMA0 EPS2MAX]",
          "what OpDynamics does near singularities (controllers made from now on)"}},
        {"orientation",
         {"orientation NAME",
          "representation of typed poses: quaternion, euler-zyz, euler-zxz, rpy, rotvec, dcm, "
          "axis-angle"}},
        {"robottype", {"robottype NAME", "alias of orientation"}},
        {"setq", {"setq Q1..Q6", "place the arm at rest at a configuration (deg)"}},
        {"setx",
         {"setx X Y Z ORIENTATION..", "place the arm at rest at a pose (IK, current branch)"}},
        {"wait", {"wait T", "advance simulated time by T seconds"}},
        {"settle",
         {"settle [TOL] [TIMEOUT]",
          "advance until the tip is still and at its goal (m, s; default 0.001, 20)"}},
        {"jpos", {"jpos", "joint angles (deg)"}},
        {"jvel", {"jvel", "joint velocities (deg/s)"}},
        {"torq", {"torq", "joint torques applied (N m)"}},
        {"xpos", {"xpos", "tip pose in the current representation (m, deg)"}},
        {"curtime", {"curtime", "simulated time (s)"}},
        {"status", {"status", "mode, parameters, integrator, plant effects, singularity"}},
        {"startgather",
         {"startgather FILE [RATE] [overwrite]",
          "record to CSV (+ FILE.json) at RATE Hz (default: every servo tick)"}},
        {"stopgather", {"stopgather", "close the gather file"}},
        {"integrator",
         {"integrator NAME [ACCURACY]",
          "rkm, rk3, rk2, euler, semi-euler2, verlet, cpodes-bdf, cpodes-adams, cvode-bdf, "
          "cvode-adams, rk4 (one step per servo tick; no friction or stops)"}},
        {"servo",
         {"servo HZ|continuous",
          "sample the controller at HZ (zero-order hold), or evaluate it continuously"}},
        {"friction", {"friction on|off", "joint friction in the plant"}},
        {"torqlim", {"torqlim on|off", "actuator torque limits"}},
        {"jlimit", {"jlimit on|off", "joint-limit stops in the plant"}},
        {"load", {"load SCRIPT", "run the commands of a script file"}},
        {"reset", {"reset", "back to the initial state and default parameters"}},
        {"help", {"help [CMD]", "this list, or one command"}},
        {"quit", {"quit", "leave (also exit)"}},
        {"exit", {"exit", "leave"}},
    };
    return t;
}

bool onOff(const std::string& cmd, const std::vector<std::string>& args) {
    if (args.size() != 1 || (args[0] != "on" && args[0] != "off")) {
        throw ShellError(cmd + ": expected on or off");
    }
    return args[0] == "on";
}

}  // namespace

std::atomic<bool>& Shell::interrupted() {
    static std::atomic<bool> flag{false};
    return flag;
}

// ---- Gather ------------------------------------------------------------------------------------

const std::vector<std::string>& Gather::columns() {
    static const std::vector<std::string> c = [] {
        std::vector<std::string> v{"t"};
        for (const char* p : {"q", "dq", "tau"})
            for (int i = 1; i <= 6; ++i) v.push_back(p + std::to_string(i));
        for (const char* s :
             {"x",        "y",    "z",        "qw",   "qx",   "qy",        "qz",
              "vx",       "vy",   "vz",       "wx",   "wy",   "wz",        "ax",
              "ay",       "az",   "xd",       "yd",   "zd",   "qdw",       "qdx",
              "qdy",      "qdz",  "vdx",      "vdy",  "vdz",  "wdx",       "wdy",
              "wdz",      "mode", "singular", "ke",   "pe",   "sigma_min", "cond_lambda",
              "fallback", "work", "fwork",    "ebal", "qerr", "uerr"})
            v.emplace_back(s);
        return v;
    }();
    return c;
}

Gather::Gather(const std::string& path, double rate, bool overwrite,
               const std::string& sidecar_json)
    : path_(path), rate_(rate) {
    if (!overwrite && fs::exists(path)) {
        throw ShellError("startgather: " + path + " exists (add 'overwrite' to replace it)");
    }
    const fs::path parent = fs::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty()) fs::create_directories(parent, ec);
    out_.open(path, std::ios::trunc);
    if (!out_) throw ShellError("startgather: cannot write " + path);
    std::ofstream side(path + ".json", std::ios::trunc);
    if (!side) throw ShellError("startgather: cannot write " + path + ".json");
    side << sidecar_json << "\n";
    std::string header;
    for (const std::string& c : columns()) header += (header.empty() ? "" : ",") + c;
    out_ << header << "\n" << std::flush;
}

void Gather::write(const std::vector<std::string>& cells) {
    std::string row;
    for (const std::string& c : cells) row += (row.empty() ? "" : ",") + c;
    out_ << row << "\n" << std::flush;
}

// ---- Shell -------------------------------------------------------------------------------------

Shell::Shell(RobotModel model, std::ostream& out, std::string out_dir)
    : model_(std::move(model)), out_(out), out_dir_(std::move(out_dir)) {
    try {
        ik_ = std::make_unique<PumaInverseKinematics>(model_);
    } catch (const std::invalid_argument&) {
        ik_.reset();  // xtrack then reports that this model has no closed-form IK
    }
    resetSimulation();
}

Shell::~Shell() = default;

void Shell::resetSimulation() {
    SimulationOptions opt;
    opt.integrator = integrator_;
    opt.accuracy = accuracy_;
    opt.servo_rate = servo_;
    sim_ = std::make_unique<Simulation>(model_, opt);
    params_ = ControlParameters{};
    params_.representation = planningRepresentation(typed_rep_);
    sim_->setParameters(params_);
}

std::vector<double> Shell::numbers(const std::vector<std::string>& args, std::size_t from,
                                   const std::string& cmd) const {
    std::vector<double> v;
    for (std::size_t i = from; i < args.size(); ++i) {
        char* end = nullptr;
        const double x = std::strtod(args[i].c_str(), &end);
        if (args[i].empty() || end != args[i].c_str() + args[i].size()) {
            throw ShellError(cmd + ": '" + args[i] + "' is not a number");
        }
        if (!std::isfinite(x)) throw ShellError(cmd + ": '" + args[i] + "' is not finite");
        v.push_back(x);
    }
    return v;
}

bool Shell::execute(const std::string& raw) {
    std::string line = raw.substr(0, raw.find('#'));
    std::istringstream in(line);
    std::string cmd;
    if (!(in >> cmd)) return true;
    std::transform(cmd.begin(), cmd.end(), cmd.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    std::vector<std::string> args;
    for (std::string a; in >> a;) args.push_back(a);
    if (cmd == "quit" || cmd == "exit") return false;
    if (commandTable().count(cmd) == 0) {
        throw ShellError("unknown command '" + cmd + "' (type help for the list)");
    }
    command(cmd, args);
    return true;
}

void Shell::advance(double duration) {
    // In chunks: the gather rate (or 10 ms), so that rows land on time and Ctrl-C is noticed.
    const double t_end = sim_->time() + duration;
    while (sim_->time() < t_end - 1e-12) {
        if (interrupted().exchange(false))
            throw ShellError("interrupted at t = " + num(sim_->time()));
        double next = std::min(t_end, sim_->time() + 0.01);
        if (gather_) next = std::min(next, next_gather_);
        if (next > sim_->time()) sim_->advance(next - sim_->time());
        if (gather_ && sim_->time() >= next_gather_ - 1e-12) {
            gatherRow();
            next_gather_ += 1.0 / gather_->rate();
        }
    }
}

void Shell::gatherRow() {
    const Simulation& s = *sim_;
    const SimTK::State& st = s.state();
    const OpSpaceData& d = s.model();  // computed once for the whole row
    const SingularityReport sr = computeSingularities(s.plant(), st, d, params_.sbound);
    s.plant().system().realize(st, SimTK::Stage::Acceleration);
    VectorXd ddq(6);
    for (int i = 0; i < 6; ++i) ddq[i] = st.getUDot()[i];
    const Vector6d twist = d.J * d.dq;
    const Vector6d accel = d.J * ddq + d.Jdot_qdot;
    Eigen::Quaterniond q(d.R_WT);
    if (q.w() < 0) q.coeffs() *= -1;

    // Desired pose and twist: the controller's, in the base frame.
    const DesiredState ds = s.controller().desired(s.time());
    Eigen::Vector3d p_d = d.p_WT;
    Eigen::Matrix3d R_d = d.R_WT;
    Vector6d twist_d = Vector6d::Zero();
    if (ds.operational && ds.x.size() > 3) {
        const int k = parameterCount(params_.representation);
        p_d = ds.x.head<3>();
        R_d = toRotation(params_.representation, ds.x.tail(k));
        twist_d = ds.twist;
    } else if (ds.q.size() == 6) {
        const ChainPoses c = computeChainPoses(s.plant().model(), ds.q);
        p_d = c.p_op;
        R_d = c.tool.linear();
        for (int i = 0; i < 6; ++i) {
            twist_d.head<3>() += c.axis[i].cross(c.p_op - c.axis_origin[i]) * ds.dq[i];
            twist_d.tail<3>() += c.axis[i] * ds.dq[i];
        }
    }
    Eigen::Quaterniond qd(R_d);
    if (qd.w() < 0) qd.coeffs() *= -1;

    std::vector<std::string> row{num(s.time())};
    const VectorXd qv = s.plant().q(st), tau = s.appliedTorque();
    for (int i = 0; i < 6; ++i) row.push_back(num(qv[i]));
    for (int i = 0; i < 6; ++i) row.push_back(num(d.dq[i]));
    for (int i = 0; i < 6; ++i) row.push_back(num(tau[i]));
    for (int i = 0; i < 3; ++i) row.push_back(num(d.p_WT[i]));
    for (const double c : {q.w(), q.x(), q.y(), q.z()}) row.push_back(num(c));
    for (int i = 0; i < 6; ++i) row.push_back(num(twist[i]));
    for (int i = 0; i < 3; ++i) row.push_back(num(accel[i]));
    for (int i = 0; i < 3; ++i) row.push_back(num(p_d[i]));
    for (const double c : {qd.w(), qd.x(), qd.y(), qd.z()}) row.push_back(num(c));
    for (int i = 0; i < 6; ++i) row.push_back(num(twist_d[i]));
    row.push_back(modeName(s.controller().mode()));
    row.push_back(sr.singular() ? "1" : "0");
    const double ke = s.kineticEnergy(), pe = s.potentialEnergy();
    const double w = s.actuatorWork(), wf = s.frictionWork();
    row.push_back(num(ke));
    row.push_back(num(pe));
    row.push_back(num(sr.sigma_min));
    const double cond = lambdaCondition(d);
    row.push_back(std::isfinite(cond) ? num(cond) : "inf");
    row.push_back(s.controller().usedFallback() ? "1" : "0");
    row.push_back(num(w));
    row.push_back(num(wf));
    // Energy balance since the gather started: zero up to integration error.
    row.push_back(
        num((ke + pe - gather_energy_[0]) - (w - gather_energy_[1]) - (wf - gather_energy_[2])));
    const ConstraintErrors ce = s.plant().constraintErrors(s.state());
    row.push_back(num(ce.position));
    row.push_back(num(ce.velocity));
    gather_->write(row);
}

std::string Shell::sidecar() const {
    const Simulation& s = *sim_;
    std::ostringstream j;
    j << "{\"model\": \"" << model_.source_file << "\", \"model_name\": \"" << model_.name
      << "\", \"mode\": \"" << modeName(s.controller().mode())
      << "\", \"joint_kp\": " << num(params_.joint_gains.kp)
      << ", \"joint_kv\": " << num(params_.joint_gains.kv)
      << ", \"op_kp\": " << num(params_.operational_gains.kp)
      << ", \"op_kv\": " << num(params_.operational_gains.kv)
      << ", \"vmax\": " << num(params_.limits.vmax) << ", \"amax\": " << num(params_.limits.amax)
      << ", \"wmax\": " << num(params_.limits.wmax) << ", \"dqmax\": " << num(params_.dqmax)
      << ", \"ddqmax\": " << num(params_.ddqmax) << ", \"sbound\": " << num(params_.sbound)
      << ", \"representation\": \"" << representationName(typed_rep_) << "\", \"integrator\": \""
      << s.options().integrator << "\", \"accuracy\": " << num(s.options().accuracy)
      << ", \"servo_rate\": " << num(s.options().servo_rate)
      << ", \"sampled\": " << (s.options().sampled ? "true" : "false") << ", \"policy\": \""
      << s.policy()->name()
      << "\", \"constraints\": " << s.plant().constraintErrors(s.state()).constraints << "}";
    return j.str();
}

void Shell::command(const std::string& cmd, const std::vector<std::string>& args) {
    auto expectArgs = [&](std::size_t lo, std::size_t hi) {
        if (args.size() < lo || args.size() > hi) {
            throw ShellError(cmd + ": usage: " + commandTable().at(cmd).usage);
        }
    };
    auto positive = [&](const std::string& what) {
        expectArgs(1, 1);
        const double v = numbers(args, 0, cmd)[0];
        if (!(v > 0)) throw ShellError(cmd + ": " + what + " must be positive, got " + args[0]);
        return v;
    };
    auto jointGoal = [&]() {
        const std::vector<double> v = numbers(args, 0, cmd);
        if (v.size() != 6) {
            throw ShellError(cmd + ": expected 6 joint angles (deg), got " +
                             std::to_string(v.size()));
        }
        VectorXd q(6);
        for (int i = 0; i < 6; ++i) q[i] = v[i] * kDeg;
        return q;
    };
    auto typedPose = [&]() {
        try {
            TypedPose p = parseTypedPose(typed_rep_, numbers(args, 0, cmd), true);
            for (const std::string& w : p.warnings) out_ << "warning: " << cmd << ": " << w << "\n";
            return p;
        } catch (const PoseInputError& e) {
            throw ShellError(cmd + ": " + e.what() + " (orientation " +
                             representationName(typed_rep_) + ")");
        }
    };
    const bool dynamic = cmd[0] != 'n';
    Simulation& s = *sim_;
    s.setParameters(params_);

    if (cmd == "float") {
        expectArgs(0, 0);
        s.setController(makeFloat(6));
    } else if (cmd == "njhold" || cmd == "jhold") {
        expectArgs(0, 0);
        s.setController(makeJointHold(s.plant().q(s.state()), dynamic, params_));
    } else if (cmd == "njgoto" || cmd == "jgoto") {
        s.setController(makeJointGoto(jointGoal(), dynamic, params_));
    } else if (cmd == "njtrack" || cmd == "jtrack" || cmd == "nxtrack" || cmd == "xtrack") {
        VectorXd q_goal;
        if (cmd == "njtrack" || cmd == "jtrack") {
            q_goal = jointGoal();
        } else {
            const TypedPose p = typedPose();
            if (!ik_) throw ShellError(cmd + ": this model has no closed-form inverse kinematics");
            try {
                q_goal = ik_->solveNear(p.p, p.R, s.plant().q(s.state()));
            } catch (const IkError& e) {
                throw ShellError(cmd + ": " + e.what());
            }
        }
        const JointSpline spline(s.plant().q(s.state()), q_goal,
                                 VectorXd::Constant(6, params_.dqmax),
                                 VectorXd::Constant(6, params_.ddqmax), s.time());
        s.setController(makeJointTrack(spline, dynamic, params_));
    } else if (cmd == "nhold" || cmd == "hold") {
        expectArgs(0, 0);
        s.setController(makeOperationalHold(currentPose(params_.representation, s.model()), dynamic,
                                            params_, s.policy()));
    } else if (cmd == "ngoto" || cmd == "goto") {
        s.setController(makeOperationalGoto(typedPose().x, dynamic, params_, s.policy()));
    } else if (cmd == "ntrack" || cmd == "track") {
        const TypedPose p = typedPose();
        const int k = parameterCount(params_.representation);
        const OperationalVector goal = p.x;
        const OrientationParams ref = goal.tail(k);
        const OperationalSpline spline(params_.representation,
                                       currentPose(params_.representation, s.model(), &ref), goal,
                                       params_.limits, s.time());
        s.setController(makeOperationalTrack(spline, dynamic, params_, s.policy()));
        out_ << cmd << ": duration " << num(spline.duration()) << " s, set by "
             << bindingLimitName(spline.binding()) << "\n";
    } else if (cmd == "kp" || cmd == "kv") {
        expectArgs(1, 2);
        const double v = numbers({args[0]}, 0, cmd).at(0);
        if (!(v > 0)) throw ShellError(cmd + ": must be positive, got " + args[0]);
        const std::string family = args.size() == 2 ? args[1] : "both";
        if (family != "both" && family != "joint" && family != "op") {
            throw ShellError(cmd + ": family must be joint or op, got '" + family + "'");
        }
        for (Gains* g : {&params_.joint_gains, &params_.operational_gains}) {
            const bool is_joint = g == &params_.joint_gains;
            if (family == "both" || (family == "joint") == is_joint)
                (cmd == "kp" ? g->kp : g->kv) = v;
        }
    } else if (cmd == "vmax") {
        params_.limits.vmax = positive("vmax");
    } else if (cmd == "amax") {
        params_.limits.amax = positive("amax");
    } else if (cmd == "wmax") {
        params_.limits.wmax = positive("wmax") * kDeg;
    } else if (cmd == "dqmax") {
        params_.dqmax = positive("dqmax") * kDeg;
    } else if (cmd == "ddqmax") {
        params_.ddqmax = positive("ddqmax") * kDeg;
    } else if (cmd == "sbound") {
        expectArgs(1, 1);
        const double v = numbers(args, 0, cmd)[0];
        if (v < 0) throw ShellError("sbound: must be >= 0, got " + args[0]);
        params_.sbound = v;
    } else if (cmd == "policy") {
        expectArgs(1, 3);
        const std::string& name = args[0];
        if (name == "lab" || name == "none") {
            expectArgs(1, 1);
            if (name == "lab") {
                sim_->setPolicy(std::make_shared<LabFallbackPolicy>());
            } else {
                sim_->setPolicy(std::make_shared<NoFallbackPolicy>());
            }
        } else if (name == "damped") {
            if (args.size() == 2)
                throw ShellError(std::string("policy: usage: ") + commandTable().at(cmd).usage);
            double sigma0 = 0.05, eps2 = 0.01;
            if (args.size() == 3) {
                const std::vector<double> v = numbers(args, 1, cmd);
                if (v[0] <= 0 || v[1] <= 0) {
                    throw ShellError("policy: SIGMA0 and EPS2MAX must be > 0");
                }
                sigma0 = v[0];
                eps2 = v[1];
            }
            sim_->setPolicy(std::make_shared<DampedLambdaPolicy>(sigma0, eps2));
        } else {
            throw ShellError("policy: unknown policy '" + name + "' (lab, none or damped)");
        }
    } else if (cmd == "orientation" || cmd == "robottype") {
        expectArgs(1, 1);
        try {
            typed_rep_ = parseRepresentation(args[0]);
        } catch (const std::invalid_argument& e) {
            throw ShellError(cmd + ": " + e.what());
        }
        params_.representation = planningRepresentation(typed_rep_);
    } else if (cmd == "setq") {
        const VectorXd q = jointGoal();
        s.setConfiguration(q);
        s.setController(makeFloat(6));
    } else if (cmd == "setx") {
        const TypedPose p = typedPose();
        if (!ik_) throw ShellError("setx: this model has no closed-form inverse kinematics");
        VectorXd q;
        try {
            q = ik_->solveNear(p.p, p.R, s.plant().q(s.state()));
        } catch (const IkError& e) {
            throw ShellError(std::string("setx: ") + e.what());
        }
        s.setConfiguration(q);
        s.setController(makeFloat(6));
    } else if (cmd == "wait") {
        expectArgs(1, 1);
        const double t = numbers(args, 0, cmd)[0];
        if (t < 0) throw ShellError("wait: T must be >= 0, got " + args[0]);
        advance(t);
    } else if (cmd == "settle") {
        expectArgs(0, 2);
        const std::vector<double> v = numbers(args, 0, cmd);
        const double tol = v.size() > 0 ? v[0] : 1e-3, timeout = v.size() > 1 ? v[1] : 20.0;
        if (!(tol > 0) || !(timeout > 0))
            throw ShellError("settle: TOL and TIMEOUT must be positive");
        const double t_end = s.time() + timeout;
        while (true) {
            const DesiredState ds = s.controller().desired(s.time());
            const OpSpaceData& d = s.model();
            double err = 0;
            if (ds.operational && ds.x.size() > 3) {
                err = (d.p_WT - ds.x.head<3>()).norm();
            } else if (ds.q.size() == 6) {
                err = (computeChainPoses(s.plant().model(), ds.q).p_op - d.p_WT).norm();
            }
            const double speed = (d.J * d.dq).head<3>().norm();
            // At the goal, still, and the desired motion itself finished (a spline's end).
            const bool finished = s.time() >= ds.end_time;
            if (err < tol && speed < tol && finished) break;
            if (s.time() >= t_end) {
                throw ShellError("settle: not settled within " + num(timeout) + " s (error " +
                                 num(err) + " m, speed " + num(speed) + " m/s)");
            }
            advance(0.01);
        }
    } else if (cmd == "jpos") {
        out_ << joinNumbers(s.plant().q(s.state()), 1 / kDeg) << "\n";
    } else if (cmd == "jvel") {
        out_ << joinNumbers(s.plant().dq(s.state()), 1 / kDeg) << "\n";
    } else if (cmd == "torq") {
        out_ << joinNumbers(s.appliedTorque()) << "\n";
    } else if (cmd == "xpos") {
        const OpSpaceData& d = s.model();
        const OrientationParams th = toParameters(typed_rep_, d.R_WT);
        VectorXd shown(th.size());
        for (Eigen::Index i = 0; i < th.size(); ++i) {
            const bool angle =
                hasAngles(typed_rep_) && (typed_rep_ != Representation::AxisAngle || i == 3);
            shown[i] = angle ? th[i] / kDeg : th[i];
        }
        out_ << joinNumbers(d.p_WT) << " " << joinNumbers(shown) << "\n";
    } else if (cmd == "curtime") {
        out_ << num(s.time()) << "\n";
    } else if (cmd == "status") {
        const SingularityReport sr = s.singularity();
        out_ << "mode " << modeName(s.controller().mode()) << ", t = " << num(s.time())
             << " s, orientation " << representationName(typed_rep_) << "\n"
             << "kp " << num(params_.joint_gains.kp) << " / " << num(params_.operational_gains.kp)
             << " (joint / op), kv " << num(params_.joint_gains.kv) << " / "
             << num(params_.operational_gains.kv) << ", vmax " << num(params_.limits.vmax)
             << " m/s, amax " << num(params_.limits.amax) << " m/s^2, wmax "
             << num(params_.limits.wmax / kDeg) << " deg/s, dqmax " << num(params_.dqmax / kDeg)
             << " deg/s, ddqmax " << num(params_.ddqmax / kDeg) << " deg/s^2, sbound "
             << num(params_.sbound) << ", policy " << s.policy()->name() << "\n"
             << "integrator " << s.options().integrator << " " << num(s.options().accuracy)
             << ", servo " << num(s.options().servo_rate) << " Hz"
             << (s.options().sampled ? " (sampled)" : " (continuous)") << ", friction "
             << (s.plant().frictionEnabled(s.state()) ? "on" : "off") << ", torqlim "
             << (s.plant().torqueLimitsEnabled(s.state()) ? "on" : "off") << " ("
             << s.torqueLimitTicks() << " ticks clamped), jlimit "
             << (s.plant().jointLimitsEnabled(s.state()) ? "on" : "off") << "\n"
             << "singular " << (sr.singular() ? "yes" : "no") << " (wrist " << num(sr.wrist)
             << ", elbow " << num(sr.elbow) << ", head " << num(sr.head) << "), gather "
             << (gather_ ? gather_->path() : std::string("off")) << "\n";
    } else if (cmd == "startgather") {
        expectArgs(1, 3);
        // FILE, then optionally a rate and/or the word overwrite, in either order.
        double rate = s.options().servo_rate;
        bool overwrite = false;
        for (std::size_t i = 1; i < args.size(); ++i) {
            if (args[i] == "overwrite") {
                overwrite = true;
                continue;
            }
            rate = numbers({args[i]}, 0, cmd).at(0);
            if (!(rate > 0)) throw ShellError("startgather: RATE must be positive");
        }
        const std::string path =
            fs::path(args[0]).is_absolute() ? args[0] : (fs::path(out_dir_) / args[0]).string();
        gather_.reset();
        gather_ = std::make_unique<Gather>(path, rate, overwrite, sidecar());
        gather_energy_ = {s.kineticEnergy() + s.potentialEnergy(), s.actuatorWork(),
                          s.frictionWork()};
        gatherRow();
        next_gather_ = s.time() + 1.0 / rate;
    } else if (cmd == "stopgather") {
        expectArgs(0, 0);
        gather_.reset();
    } else if (cmd == "integrator") {
        expectArgs(1, 2);
        const double acc = args.size() == 2 ? numbers(args, 1, cmd)[0] : s.options().accuracy;
        try {
            s.setIntegrator(args[0], acc);
        } catch (const std::invalid_argument& e) {
            throw ShellError(std::string("integrator: ") + e.what());
        }
        integrator_ = args[0];
        accuracy_ = acc;
    } else if (cmd == "servo" || cmd == "friction" || cmd == "torqlim" || cmd == "jlimit") {
        // The simulation refuses what its integrator cannot do (rk4: continuous control,
        // friction, stops): one line naming the command, and nothing changed.
        try {
            if (cmd == "servo") {
                expectArgs(1, 1);
                if (args[0] == "continuous") {
                    s.setSampled(false);
                } else {
                    const double rate = positive("servo rate");
                    s.setServoRate(rate);
                    s.setSampled(true);
                    servo_ = rate;
                }
            } else if (cmd == "friction") {
                s.setFriction(onOff(cmd, args));
            } else if (cmd == "torqlim") {
                s.setTorqueLimits(onOff(cmd, args));
            } else {
                s.setJointLimits(onOff(cmd, args));
            }
        } catch (const std::invalid_argument& e) {
            throw ShellError(cmd + ": " + e.what());
        }
    } else if (cmd == "load") {
        expectArgs(1, 1);
        fs::path p = args[0];
        if (p.is_relative() && !script_dirs_.empty()) p = fs::path(script_dirs_.back()) / p;
        std::ostringstream err;
        const int failed = runScript(p.string(), err, false);
        if (failed != 0) {
            std::string msg = err.str();
            if (!msg.empty() && msg.back() == '\n') msg.pop_back();
            throw ShellError("load: " + msg);
        }
    } else if (cmd == "reset") {
        expectArgs(0, 0);
        gather_.reset();
        typed_rep_ = Representation::Quaternion;
        integrator_ = "rkm";
        accuracy_ = 1e-6;
        servo_ = 1000.0;
        resetSimulation();
    } else if (cmd == "help") {
        expectArgs(0, 1);
        if (args.size() == 1) {
            const auto it = commandTable().find(args[0]);
            if (it == commandTable().end())
                throw ShellError("help: unknown command '" + args[0] + "'");
            out_ << it->second.usage << "\n  " << it->second.text << "\n";
        } else {
            for (const auto& [name, h] : commandTable()) {
                char buf[200];
                std::snprintf(buf, sizeof buf, "%-36s %s\n", h.usage, h.text);
                out_ << buf;
            }
        }
    }
}

int Shell::runScript(const std::string& path, std::ostream& err, bool keep_going) {
    std::ifstream in(path);
    if (!in) {
        err << path << ": cannot read script\n";
        return -1;
    }
    script_dirs_.push_back(fs::path(path).parent_path().string());
    int failed = 0, line_no = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_no;
        try {
            if (!execute(line)) break;
        } catch (const std::exception& e) {
            err << path << ":" << line_no << ": " << e.what() << "\n";
            ++failed;
            if (!keep_going) break;
        }
    }
    script_dirs_.pop_back();
    return failed;
}

}  // namespace osclab
