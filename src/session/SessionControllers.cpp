// Controllers of one's own in a Session (Session.h, "controllers of one's own"): the registry,
// and starting one as its shell line does.
#include <algorithm>
#include <cmath>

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

bool builtInMode(const std::string& name) {
    for (int m = 0; m <= static_cast<int>(ControlMode::Track); ++m)
        if (modeName(static_cast<ControlMode>(m)) == name) return true;
    return name == "nxtrack" || name == "xtrack" || name == "user";
}

std::string registered(
    const std::map<std::string, std::shared_ptr<const ControllerDeclaration>>& controllers) {
    if (controllers.empty()) return "none is registered";
    std::string s = "registered:";
    for (const auto& [name, d] : controllers) s += " " + name;
    return s;
}

}  // namespace

void Session::addController(ControllerDeclaration d) {
    const CallGuard guard(*this, "addController");
    const std::string name = d.name;  // a copy: d is moved into the registry below
    if (!validName(name)) {
        throw SessionError("addController: '" + name +
                           "' is not a command's name (lowercase letters, digits and '_', "
                           "starting with a letter, at most 64)");
    }
    if (builtInMode(name))
        throw SessionError("addController: " + name + " is a built-in mode's name");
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
    const std::shared_ptr<const ControllerDeclaration> d = it->second;
    m_->logged(
        [&] { return Impl::Lines{name + m_->controllerArguments(*d, call)}; },
        [&] {
            m_->plan.clear();
            Simulation& s = *m_->sim;
            const OpSpaceData& model = s.controllerModel();
            OperationalVector goal, x_start;
            Eigen::VectorXd q_goal;
            std::vector<double> numbers;
            switch (d->arguments) {
                case ControllerArguments::Pose: {
                    if (!call.pose) throw SessionError(name + ": expected a goal pose");
                    goal = m_->operationalGoal(name, *call.pose).x;
                    x_start = currentPose(m_->params.representation, model);
                    break;
                }
                case ControllerArguments::Joints:
                    q_goal = m_->jointGoal(name, call.q);
                    break;
                case ControllerArguments::Numbers: {
                    if (call.numbers.size() != d->numbers.size()) {
                        std::string names;
                        for (const NumberArgument& a : d->numbers) names += " " + a.name;
                        throw SessionError(name + ": expected " +
                                           std::to_string(d->numbers.size()) + " values (" +
                                           (names.empty() ? " none" : names.substr(1)) + "), got " +
                                           std::to_string(call.numbers.size()));
                    }
                    for (std::size_t i = 0; i < call.numbers.size(); ++i) {
                        const NumberArgument& a = d->numbers[i];
                        const double v = call.numbers[i];
                        if (!(v >= a.low && v <= a.high)) {
                            throw SessionError(name + ": " + a.name + " = " + detail::num(v) +
                                               " is outside the allowed range [" +
                                               detail::num(a.low) + ", " + detail::num(a.high) +
                                               "]" + (a.unit.empty() ? "" : " " + a.unit));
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
            const ControllerParameters parameters = publicParameters(m_->startTask());
            const Eigen::VectorXd q = s.plant().q(s.state());
            const SingularityReport report = computeSingularityFlags(model, parameters.sbound);
            const ControlInput in{s.time(), model, q, report, nullptr, nullptr};
            const ControllerInputView view(in, parameters, s.policy().get());
            const ControllerStart start{view, parameters, goal, q_goal, numbers, x_start};
            std::unique_ptr<UserController> made;
            try {
                made = d->make(start);
            } catch (const std::exception& e) {
                throw SessionError(name + ": " + e.what());
            }
            if (!made) throw SessionError(name + ": its declaration made no controller");
            m_->start(makeUserController(name, d->origin, std::move(made), parameters, s.policy()),
                      name);
        });
}

}  // namespace osclab
