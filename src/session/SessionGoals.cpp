// The Session's goals (session/Session.h): joint goals within the joints' ranges, typed poses as
// the planner takes them (a point under task position), the inverse kinematics of a pose, and
// the checks an operational goal passes (a task the arm can carry out, a pose within reach).
#include <cmath>
#include <ostream>

#include "model/InverseKinematics.h"
#include "model/Kinematics.h"
#include "model/PumaInverseKinematics.h"
#include "session/SessionImpl.h"
#include "session/ValueRanges.h"
#include "trajectory/PoseInput.h"

namespace osclab {

using detail::num;
using Eigen::VectorXd;

// q (rad) for `command`: n finite angles within the joints' ranges.
VectorXd Session::Impl::jointGoal(const std::string& command, const VectorXd& q,
                                  const std::vector<std::string>& typed) const {
    const int n = sim->plant().dof();
    if (q.size() != n) {
        throw SessionError(command + ": expected " + std::to_string(n) +
                           " joint angles (deg), got " + std::to_string(q.size()));
    }
    for (int i = 0; i < n; ++i) {
        const Joint& j = model.joints[static_cast<std::size_t>(i)];
        const double deg = q[i] / kDeg;
        const bool limited = std::isfinite(j.q_min) && std::isfinite(j.q_max);
        const double lo = limited ? j.q_min / kDeg : -kUnlimitedJointRange;
        const double hi = limited ? j.q_max / kDeg : kUnlimitedJointRange;
        // A goal typed at a limit, rounded as printed, is at it.
        const double slack = 1e-9 * std::max(1.0, std::abs(hi - lo));
        if (!std::isfinite(deg) || deg < lo - slack || deg > hi + slack) {
            const auto k = static_cast<std::size_t>(i);
            const bool as_typed = k < typed.size(), radians = as_typed && isRadianText(typed[k]);
            const std::string value = !as_typed ? num(deg) + " deg"
                                      : radians ? typed[k] + " (" + num(deg) + " deg)"
                                                : typed[k] + " deg";
            throw SessionError(command + ": joint " + std::to_string(i + 1) + " = " + value +
                               " is outside its range [" + num(lo) + ", " + num(hi) + "] deg");
        }
    }
    return q;
}

// The goal as the planner takes it. Under task position a goal is a point: its orientation, if
// one is given, is checked but not pursued, so that it sets neither the motion nor its duration
// (the goal's orientation is the arm's as it is).
TypedPose Session::Impl::typedPose(const std::string& command, const Pose& pose) {
    std::vector<double> v(pose.position.data(), pose.position.data() + 3);
    const Representation rep = pose.orientation && !pose.orientation->session_representation
                                   ? pose.orientation->representation
                                   : typed_rep;
    const bool degrees = pose.orientation && pose.orientation->unit == AngleUnit::Degree;
    if (pose.orientation)
        v.insert(v.end(), pose.orientation->values.begin(), pose.orientation->values.end());
    if (params.task == TaskSpace::Position) {
        TypedPose p;
        if (!pose.orientation) {
            p.representation = params.representation;
        } else {
            try {
                p = parseTypedPose(rep, v, degrees);
            } catch (const PoseInputError& e) {
                throw SessionError(command +
                                   ": under task position a goal is X Y Z (m), or a pose whose "
                                   "orientation is left as it is: " +
                                   e.what() + " (orientation " + representationName(rep) + ")");
            }
            *notes << "note: " << command
                   << ": task position: the orientation typed is not pursued (the arm keeps its "
                      "own)\n";
        }
        p.x = currentPose(params.representation, sim->controllerModel());
        p.p = pose.position;
        p.x.head<3>() = p.p;
        return p;
    }
    try {
        TypedPose p = parseTypedPose(rep, v, degrees);
        for (const std::string& w : p.warnings)
            *notes << "warning: " << command << ": " << w << "\n";
        if (p.representation != params.representation) {
            // A pose in another representation than the session's: its rotation, in the
            // representation the session plans in.
            p.representation = params.representation;
            const OrientationParams th = toParameters(params.representation, p.R);
            p.x.resize(3 + th.size());
            p.x << p.p, th;
        }
        return p;
    } catch (const PoseInputError& e) {
        throw SessionError(command + ": " + e.what() + " (orientation " + representationName(rep) +
                           ")");
    }
}

VectorXd Session::Impl::inverseKinematics(const std::string& command, const TypedPose& pose) const {
    if (!ik) {
        // No closed form (Corke's PUMA, the 7-joint arms): damped least squares from the current
        // configuration, near the posture when one is set.
        const IkResult r = solveInverseKinematics(
            model, pose.p, pose.R, sim->plant().q(sim->state()), params.posture.q_posture);
        if (!r.ok) throw SessionError(command + ": " + r.reason);
        return r.q;
    }
    try {
        const VectorXd q = sim->plant().q(sim->state());
        if (elbow) {
            const int b = *elbow;
            return ik->solveOnBranch(pose.p, pose.R,
                                     IkBranch{(b & 1) == 0, (b & 2) == 0, (b & 4) == 0}, q);
        }
        return ik->solveNear(pose.p, pose.R, q);
    } catch (const IkError& e) {
        throw SessionError(command + ": " + e.what());
    }
}

void Session::Impl::requireReachable(const std::string& command, const TypedPose& pose) const {
    try {
        if (ik && params.task != TaskSpace::Position) {  // a point needs no orientation
            ik->requireReachable(pose.p, pose.R);
            return;
        }
    } catch (const IkError& e) {
        throw SessionError(command + ": " + e.what());
    }
    // Without a closed-form IK: within the chain's reach, every link length and offset in line.
    const double reach = chainReach(model);
    if (!(pose.p.norm() <= reach)) {
        throw SessionError(command + ": goal out of reach: " + num(pose.p.norm()) +
                           " m from the base, beyond the chain's reach of " + num(reach) + " m");
    }
}

// An operational mode needs at least as many joints as its task has rows: a 6-row pose task on
// a 3-joint arm cannot be met (it ended 10 cm off with every tick clamped), so it is refused in
// one line that names the task that fits.
void Session::Impl::requireTaskFits(const std::string& command) const {
    if (params.task == TaskSpace::Hierarchy) return;  // lower levels give way by design
    const int n = sim->plant().dof(), rows = taskRows(params, n);
    if (rows <= n) return;
    throw SessionError(command + ": the " + (params.task == TaskSpace::Pose ? "pose" : "position") +
                       " task has " + std::to_string(rows) + " rows and this arm " +
                       std::to_string(n) + " joint" + (n == 1 ? "" : "s") +
                       (n >= 3 ? ": use task position (3 rows), or joint space (jgoto, jtrack)"
                               : ": use joint space (jhold, jgoto, jtrack)"));
}

void Session::requireJointGoal(const std::string& command, const VectorXd& q,
                               const std::vector<std::string>& typed) const {
    const CallGuard guard(*this, "requireJointGoal");
    m_->jointGoal(command, q, typed);
}

// An operational mode's goal: a task the arm can carry out, a pose that is one, within reach.
TypedPose Session::Impl::operationalGoal(const std::string& command, const Pose& goal) {
    plan.clear();
    requireTaskFits(command);
    const TypedPose p = typedPose(command, goal);
    requireReachable(command, p);
    return p;
}

}  // namespace osclab
