// The force task's laws on the public controller interface (ForceLaws.h).
#include "control/ForceLaws.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace osclab {

double pressingForce(const ControllerInput& in, const Eigen::Vector3d& d) {
    return -d.dot(in.sensedWrench().head<3>());
}

ForceTaskLaw::ForceTaskLaw(const ForceTask& task, const Gains& motion_gains)
    : task_(task), gains_(motion_gains) {}

ControllerMemory ForceTaskLaw::initialMemory(const ControllerInput& in,
                                             const ControllerMemory& previous) const {
    const bool carried =
        (previous.phase == ContactPhase::Contact || previous.phase == ContactPhase::Release) &&
        previous.direction.isApprox(task_.direction, 1e-12);
    if (carried) return previous;
    ControllerMemory m;
    m.direction = task_.direction;
    m.t_phase = in.t();
    m.phase = ContactPhase::Approach;
    if (pressingForce(in, task_.direction) > task_.detect) enterContact(in, m);
    return m;
}

void ForceTaskLaw::updateMemory(const ControllerInput& in, double period,
                                ControllerMemory& m) const {
    const double f_s = pressingForce(in, task_.direction);
    if (m.phase == ContactPhase::Approach && f_s > task_.detect) {
        enterContact(in, m);
    } else if (m.phase == ContactPhase::Contact && task_.law == ForceLaw::Unified) {
        // The integral, held where k_fi·∫ alone would reach the saturation (anti-windup).
        const double bound = task_.kfi > 0 ? task_.fmax / task_.kfi : 0.0;
        m.integral = std::clamp(m.integral + period * (task_.force - f_s), -bound, bound);
    }
}

Eigen::Vector3d ForceTaskLaw::desiredForce(const ControllerMemory& memory) const {
    if (memory.phase != ContactPhase::Contact) return Eigen::Vector3d::Zero();
    return task_.force * task_.direction;
}

void ForceTaskLaw::enterContact(const ControllerInput& in, ControllerMemory& m) const {
    m.phase = ContactPhase::Contact;
    m.t_phase = in.t();
    m.integral = 0.0;
    m.p_contact = in.position();
    m.direction = task_.direction;
}

bool ForceTaskLaw::needsDesired(const ControllerMemory& memory) const {
    return memory.phase == ContactPhase::Contact && task_.law != ForceLaw::Unified;
}

Vector6d ForceTaskLaw::correction(const ControllerInput& in, const Vector6d& Fm, bool dynamic,
                                  const Matrix6d& S, const DesiredMotion* desired) const {
    const ControllerMemory& memory = in.memory();
    const ContactPhase phase = memory.phase;
    const Eigen::Vector3d& n = task_.direction;
    const Vector6d& v = in.twist();
    const double v_n = n.dot(v.head<3>());
    // The motion law's part along d, as the law applied it (through Λ, or scaled by S).
    Vector6d motion_n = Vector6d::Zero();
    const Vector6d SFm = dynamic ? Fm : Vector6d(S * Fm);
    motion_n.head<3>() = n * n.dot(SFm.head<3>());
    Vector6d dF = Vector6d::Zero();
    if (needsDesired(memory)) {
        if (desired == nullptr)
            throw std::invalid_argument("the impedance law needs the motion law's desired motion");
        dF = impedance(in, dynamic, Fm, SFm, *desired);
    } else if (phase == ContactPhase::Contact) {
        const double f_s = pressingForce(in, n);
        const double f = std::clamp(task_.force + task_.kfp * (task_.force - f_s) +
                                        task_.kfi * memory.integral - task_.kvf * v_n,
                                    -task_.fmax, task_.fmax);
        dF.head<3>() = n * f;
        dF -= dynamic ? Vector6d(in.Lambda() * motion_n) : motion_n;
    } else {
        // Approach or release: a velocity law along d, in the motion law's units.
        double v_goal = task_.approach_speed;
        if (phase == ContactPhase::Release) {
            const double s_lift = n.dot(memory.p_contact) - task_.lift;
            v_goal = std::clamp(-(gains_.kp / gains_.kv) * (n.dot(in.position()) - s_lift),
                                -task_.approach_speed, task_.approach_speed);
        }
        Vector6d a = Vector6d::Zero();
        a.head<3>() = n * (-gains_.kv * (v_n - v_goal));
        a -= motion_n;
        dF = dynamic ? Vector6d(in.Lambda() * a) : a;
    }
    return dF;
}

// ΔF of the impedance laws in contact.
Vector6d ForceTaskLaw::impedance(const ControllerInput& in, bool dynamic, const Vector6d& Fm,
                                 const Vector6d& SFm, const DesiredMotion& want) const {
    const Eigen::Vector3d& n = task_.direction;
    Eigen::Vector3d p_r = want.x.head<3>();
    const double s_r = n.dot(in.memory().p_contact) + task_.force / task_.stiffness;
    p_r += n * (s_r - n.dot(p_r));
    const Vector6d& v = in.twist();
    const Eigen::Vector3d e = in.position() - p_r, edot = v.head<3>() - want.twist.head<3>();
    const Eigen::Vector3d spring = -task_.stiffness * e - task_.damping * edot;
    Vector6d dF = Vector6d::Zero();
    if (task_.law == ForceLaw::ImpedanceShaped && dynamic) {
        const Eigen::Vector3d f_ext = in.sensedWrench().head<3>();
        Vector6d a = Vector6d::Zero();
        a.head<3>() = (spring + f_ext) / task_.mass - Fm.head<3>();
        dF = in.Lambda() * a;
        dF.head<3>() -= f_ext;
        return dF;
    }
    // Natural inertia: the spring replaces the motion law's translation.
    Vector6d lin = Vector6d::Zero();
    lin.head<3>() = dynamic ? Fm.head<3>() : SFm.head<3>();
    dF.head<3>() = spring;
    dF -= dynamic ? Vector6d(in.Lambda() * lin) : lin;
    return dF;
}

void checkForceTask(const ForceTask& task, bool dynamic, const std::string& motion_name) {
    if (std::abs(task.direction.norm() - 1.0) > 1e-9) {
        throw std::invalid_argument("the force direction must be a unit vector, got norm " +
                                    std::to_string(task.direction.norm()));
    }
    if (task.law == ForceLaw::ImpedanceShaped && !dynamic) {
        throw std::invalid_argument(
            "the shaped impedance needs a dynamic law (hold, goto, track), got " + motion_name);
    }
}

MotionForceLaw::MotionForceLaw(std::shared_ptr<const OperationalLaw> motion, const ForceTask& task)
    : motion_(std::move(motion)), force_(task, motion_ ? motion_->gains() : Gains{}) {
    if (!motion_) throw std::invalid_argument("a force task needs a motion law, got none");
    checkForceTask(task, motion_->dynamic(), "a non-dynamic law");
}

void MotionForceLaw::torques(const ControllerInput& in, ControllerOutput& out) const {
    // The motion law's own torques (a law derived from OperationalLaw may change them), then its
    // F once more for ΔF.
    motion_->torques(in, out);
    const Vector6d Fm = motion_->force(in);
    DesiredMotion want;
    const bool needs = force_.needsDesired(in.memory());
    if (needs) motion_->desired(in.t(), want);
    const Vector6d dF = force_.correction(in, Fm, motion_->dynamic() && !out.fallback,
                                          Matrix6d::Identity(), needs ? &want : nullptr);
    out.tau.noalias() += in.J().transpose() * dF;
}

}  // namespace osclab
