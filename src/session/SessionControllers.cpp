// Controllers of one's own in a Session (Session.h, "controllers of one's own"): the registry,
// and starting one as its shell line does.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "control/UserControllers.h"
#include "session/SessionImpl.h"

namespace osclab {

namespace {

// A name the shell can take as a command's word of its own.
bool validName(const std::string& name) {
    if (name.empty() || name.size() > 64 || !std::islower(static_cast<unsigned char>(name[0])))
        return false;
    return std::all_of(name.begin(), name.end(), [](char c) {
        return std::islower(static_cast<unsigned char>(c)) ||
               std::isdigit(static_cast<unsigned char>(c)) || c == '_';
    });
}

}  // namespace

// Every word the shell takes as a command (shell/ShellTable.cpp, ShellForce.cpp): a controller of
// one's own named so would never run from a script or a rerun, the shell running its own command
// under that word. A test checks the list against the shell's table.
const std::vector<std::string>& Session::shellCommandWords() {
    static const std::vector<std::string> words = {
        "alias",       "amax",        "curtime",     "ddqmax",    "divergence", "dqmax",
        "elbow",       "exit",        "fapproach",   "faxes",     "fbound",     "fcontrol",
        "fdes",        "fdir",        "feedforward", "fgains",    "flaw",       "flift",
        "float",       "fmax",        "fprofile",    "fread",     "friction",   "fsensor",
        "goto",        "help",        "hold",        "impedance", "integrator", "jgoto",
        "jhold",       "jlimit",      "jpos",        "jtrack",    "jvel",       "kp",
        "kv",          "limitavoid",  "load",        "ngoto",     "nhold",      "njgoto",
        "njhold",      "njtrack",     "nstiffness",  "ntrack",    "null",       "nxtrack",
        "orientation", "payload",     "perturb",     "plant",     "plotrate",   "policy",
        "posture",     "quit",        "release",     "reset",     "robottype",  "sbound",
        "scene",       "servo",       "setq",        "settle",    "setx",       "simspeed",
        "spline",      "startgather", "startplot",   "status",    "step",       "stopgather",
        "stopplot",    "task",        "tie",         "torq",      "torqlim",    "track",
        "vmax",        "wait",        "wforce",      "wmax",      "xpos",       "xtrack",
        "zerotime"};
    return words;
}

namespace {

bool builtInMode(const std::string& name) {
    for (int m = 0; m <= static_cast<int>(ControlMode::Track); ++m)
        if (modeName(static_cast<ControlMode>(m)) == name) return true;
    return name == "nxtrack" || name == "xtrack" || name == "user" || name == "step";
}

// The arguments of a built-in command a controller of one's own may replace (the lab's laws:
// njhold .. xtrack); none for float and the rest.
std::optional<ControllerArguments> replaceable(const std::string& name) {
    static const std::map<std::string, ControllerArguments> laws = {
        {"njhold", ControllerArguments::None},    {"jhold", ControllerArguments::None},
        {"njgoto", ControllerArguments::Joints},  {"jgoto", ControllerArguments::Joints},
        {"njtrack", ControllerArguments::Joints}, {"jtrack", ControllerArguments::Joints},
        {"nhold", ControllerArguments::None},     {"hold", ControllerArguments::None},
        {"ngoto", ControllerArguments::Pose},     {"goto", ControllerArguments::Pose},
        {"ntrack", ControllerArguments::Pose},    {"track", ControllerArguments::Pose},
        {"nxtrack", ControllerArguments::Pose},   {"xtrack", ControllerArguments::Pose}};
    const auto it = laws.find(name);
    if (it == laws.end()) return std::nullopt;
    return it->second;
}

const char* argumentsName(ControllerArguments a) {
    switch (a) {
        case ControllerArguments::None:
            return "none";
        case ControllerArguments::Joints:
            return "joint angles";
        case ControllerArguments::Pose:
            return "a pose";
        case ControllerArguments::Numbers:
            break;
    }
    return "numbers";
}

std::string registered(
    const std::map<std::string, std::shared_ptr<const ControllerDeclaration>>& controllers) {
    if (controllers.empty()) return "none is registered";
    std::string s = "registered:";
    for (const auto& [name, d] : controllers) s += " " + name;
    return s;
}

}  // namespace

void Session::addController(ControllerDeclaration d, bool replace) {
    const CallGuard guard(*this, "addController");
    const std::string name = d.name;  // a copy: d is moved into the registry below
    if (!validName(name)) {
        throw SessionError("addController: '" + name +
                           "' is not a command's name (lowercase letters, digits and '_', "
                           "starting with a letter, at most 64)");
    }
    const std::optional<ControllerArguments> law = replaceable(name);
    const std::vector<std::string>& words = shellCommandWords();
    if (!law && std::find(words.begin(), words.end(), name) != words.end()) {
        throw SessionError("addController: " + name +
                           " is a shell command's name (a script and a rerun would run that "
                           "command): choose another");
    }
    if (builtInMode(name) && !(replace && law)) {
        throw SessionError("addController: " + name + " is a built-in mode's name" +
                           (law ? std::string(" (replacing its law needs replace: the shell's "
                                              "--replace)")
                                : std::string(" that no controller of one's own replaces")));
    }
    if (law && replace && d.arguments != *law) {
        throw SessionError("addController: " + name + " takes " + argumentsName(*law) +
                           ": its replacement must declare the same arguments, not " +
                           argumentsName(d.arguments));
    }
    if (m_->user_controllers.count(name))
        throw SessionError("addController: " + name + " is already registered");
    if (!d.make) throw SessionError("addController: " + name + ": no factory (make)");
    if (d.arguments != ControllerArguments::Numbers && !d.numbers.empty()) {
        throw SessionError("addController: " + name +
                           ": number arguments declared for a controller that takes none");
    }
    for (const NumberArgument& a : d.numbers) {
        if (a.name.empty() || !(a.low <= a.high) || !std::isfinite(a.to_si) || a.to_si == 0) {
            throw SessionError("addController: " + name + ": the argument '" + a.name +
                               "' needs a name, a range low <= high and a finite non-zero to_si");
        }
    }
    if (d.origin.empty()) d.origin = "C++";
    m_->user_controllers[name] = std::make_shared<const ControllerDeclaration>(std::move(d));
    if (law) m_->replaced.insert(name);
}

bool Session::replacesBuiltIn(const std::string& name) const {
    const CallGuard guard(*this, "replacesBuiltIn");
    return m_->isReplaced(name);
}

bool Session::hasController(const std::string& name) const {
    const CallGuard guard(*this, "hasController");
    return m_->user_controllers.count(name) > 0;
}

const ControllerDeclaration& Session::controllerDeclaration(const std::string& name) const {
    const CallGuard guard(*this, "controllerDeclaration");
    const auto it = m_->user_controllers.find(name);
    if (it == m_->user_controllers.end()) {
        throw SessionError(name + ": no controller of that name (" +
                           registered(m_->user_controllers) + ")");
    }
    return *it->second;
}

std::vector<std::string> Session::controllerNames() const {
    const CallGuard guard(*this, "controllerNames");
    std::vector<std::string> v;
    for (const auto& [name, d] : m_->user_controllers) v.push_back(name);
    return v;
}

std::string Session::controllerOrigin() const {
    const CallGuard guard(*this, "controllerOrigin");
    return m_->sim->controller().origin();
}

std::string Session::Impl::controllerArguments(const ControllerDeclaration& d,
                                               const Session::ControllerCall& call) const {
    switch (d.arguments) {
        case ControllerArguments::Pose:
            return call.pose ? " " + poseText(*call.pose) : std::string();
        case ControllerArguments::Joints:
            return call.q.size() > 0 ? " " + detail::degreeList(call.q) : std::string();
        case ControllerArguments::Numbers: {
            std::string s;
            for (double v : call.numbers) s += " " + detail::exact(v);
            return s;
        }
        case ControllerArguments::None:
            break;
    }
    return {};
}

void Session::startController(const std::string& name, const ControllerCall& call) {
    const CallGuard guard(*this, "startController");
    const auto it = m_->user_controllers.find(name);
    if (it == m_->user_controllers.end()) {
        throw SessionError(name + ": no controller of that name (" +
                           registered(m_->user_controllers) + ")");
    }
    m_->logged([&] { return Impl::Lines{name + m_->controllerArguments(*it->second, call)}; },
               [&] { m_->startUser(name, call); });
}

namespace {
// Session::step's law: the torques it was given, held.
class HeldTorque : public UserController {
  public:
    explicit HeldTorque(Eigen::VectorXd tau) : tau_(std::move(tau)) {}
    void torques(const ControllerInput&, ControllerOutput& out) const override { out.tau = tau_; }

  private:
    Eigen::VectorXd tau_;
};
}  // namespace

Session::JointState Session::step(const Eigen::VectorXd& tau) {
    const CallGuard guard(*this, "step");
    m_->logged(
        [&] {
            std::string line = "step";
            for (Eigen::Index i = 0; i < tau.size(); ++i) line += " " + detail::exact(tau[i]);
            return Impl::Lines{line};
        },
        [&] {
            Simulation& s = *m_->sim;
            const int n = s.plant().dof();
            if (tau.size() != n) {
                throw SessionError("step: expected " + std::to_string(n) +
                                   " torques (N m, one per joint), got " +
                                   std::to_string(tau.size()));
            }
            for (int i = 0; i < n; ++i) {
                if (!std::isfinite(tau[i]) || std::abs(tau[i]) > 1e6) {
                    throw SessionError("step: torque " + std::to_string(i + 1) + " = " +
                                       detail::num(tau[i]) +
                                       " is outside the allowed range [-1e6, 1e6] N m");
                }
            }
            m_->plan.clear();
            const ControllerParameters parameters = publicParameters(m_->params);
            m_->start(makeUserController("step", "Session::step (torques given)",
                                         std::make_unique<HeldTorque>(tau), parameters, s.policy()),
                      "step");
            m_->advance(1.0 / s.options().servo_rate, nullptr);
        });
    const Simulation& s = *m_->sim;
    return JointState{s.time(), s.plant().q(s.state()), s.plant().dq(s.state())};
}

double Session::Impl::startUser(const std::string& name, const Session::ControllerCall& call) {
    const auto it = user_controllers.find(name);
    if (it == user_controllers.end()) {
        throw SessionError(name + ": no controller of that name (" + registered(user_controllers) +
                           ")");
    }
    const std::shared_ptr<const ControllerDeclaration> d = it->second;
    plan.clear();
    Simulation& s = *sim;
    const OpSpaceData& om = s.controllerModel();
    OperationalVector goal, x_start;
    Eigen::VectorXd q_goal;
    std::vector<double> numbers;
    switch (d->arguments) {
        case ControllerArguments::Pose: {
            if (!call.pose) throw SessionError(name + ": expected a goal pose");
            goal = operationalGoal(name, *call.pose).x;
            x_start = currentPose(params.representation, om);
            break;
        }
        case ControllerArguments::Joints:
            q_goal = jointGoal(name, call.q);
            break;
        case ControllerArguments::Numbers: {
            if (call.numbers.size() != d->numbers.size()) {
                std::string names;
                for (const NumberArgument& a : d->numbers) names += " " + a.name;
                throw SessionError(name + ": expected " + std::to_string(d->numbers.size()) +
                                   " values (" + (names.empty() ? " none" : names.substr(1)) +
                                   "), got " + std::to_string(call.numbers.size()));
            }
            for (std::size_t i = 0; i < call.numbers.size(); ++i) {
                const NumberArgument& a = d->numbers[i];
                const double v = call.numbers[i];
                if (!(v >= a.low && v <= a.high)) {
                    throw SessionError(name + ": " + a.name + " = " + detail::num(v) +
                                       " is outside the allowed range [" + detail::num(a.low) +
                                       ", " + detail::num(a.high) + "]" +
                                       (a.unit.empty() ? "" : " " + a.unit));
                }
                numbers.push_back(v * a.to_si);
            }
            break;
        }
        case ControllerArguments::None:
            if (call.pose || call.q.size() > 0 || !call.numbers.empty())
                throw SessionError(name + ": takes no arguments");
            break;
    }
    const ControllerParameters parameters = publicParameters(startTask());
    start_q = s.plant().q(s.state());  // kept: a view a controller takes at its start stays valid
    const SingularityReport report = computeSingularityFlags(om, parameters.sbound);
    const ControlInput in{s.time(), om, start_q, report, nullptr, nullptr};
    const ControllerInputView view(in, parameters, s.policy().get());
    const ControllerStart start{view, parameters, goal, q_goal, numbers, x_start};
    std::unique_ptr<UserController> made;
    try {
        made = d->make(start);
    } catch (const std::exception& e) {
        throw SessionError(name + ": " + e.what());
    }
    if (!made) throw SessionError(name + ": its declaration made no controller");
    DesiredMotion motion;
    const double now = s.time();
    bool moves = false;
    try {
        moves =
            made->desired(now, motion) && motion.end_time > now && std::isfinite(motion.end_time);
    } catch (const std::exception& e) {
        throw SessionError(name + ": its desired motion at the start: " + e.what());
    }
    this->start(makeUserController(name, d->origin, std::move(made), parameters, s.policy()), name);
    return moves ? motion.end_time - now : 0.0;
}

}  // namespace osclab
