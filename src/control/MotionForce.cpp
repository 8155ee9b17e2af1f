#include "control/MotionForce.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace osclab {

std::string forceLawName(ForceLaw law) {
    switch (law) {
        case ForceLaw::Unified:
            return "unified";
        case ForceLaw::ImpedanceNatural:
            return "impedance";
        case ForceLaw::ImpedanceShaped:
            return "impedance-shaped";
    }
    return "?";
}

double pressingForce(const ControlInput& in, const Eigen::Vector3d& d) {
    return in.wrench ? -d.dot(in.wrench->head<3>()) : 0.0;
}

namespace {

// The force task over a motion controller: the motion law's command, then the force direction's
// part replaced, Γ = Γ_m + Jᵀ ΔF (MotionForce.h gives each law's ΔF).
class MotionForceController : public Controller {
  public:
    MotionForceController(std::unique_ptr<Controller> motion, const ForceTask& task,
                          const ControlParameters& params)
        : motion_(std::move(motion)), task_(task), params_(params) {}

    ControlMode mode() const override { return motion_->mode(); }
    DesiredState desired(double t) const override { return motion_->desired(t); }
    NullSpaceTerms nullSpaceTerms(const ControlInput& in) const override {
        return motion_->nullSpaceTerms(in);
    }
    bool operationalForce(const ControlInput& in, Vector6d& F) const override {
        return motion_->operationalForce(in, F);
    }
    bool readsSingularity() const override { return motion_->readsSingularity(); }
    bool readsSigmaMin() const override { return motion_->readsSigmaMin(); }
    bool hasMemory() const override { return true; }

    ControllerMemory initialMemory(const ControlInput& in,
                                   const ControllerMemory& previous) const override {
        const bool carried =
            (previous.phase == ContactPhase::Contact || previous.phase == ContactPhase::Release) &&
            previous.direction.isApprox(task_.direction, 1e-12);
        if (carried) return previous;
        ControllerMemory m;
        m.direction = task_.direction;
        m.t_phase = in.t;
        m.phase = ContactPhase::Approach;
        if (pressingForce(in, task_.direction) > task_.detect) enterContact(in, m);
        return m;
    }

    void updateMemory(const ControlInput& in, double period, ControllerMemory& m) const override {
        const double f_s = pressingForce(in, task_.direction);
        if (m.phase == ContactPhase::Approach && f_s > task_.detect) {
            enterContact(in, m);
        } else if (m.phase == ContactPhase::Contact && task_.law == ForceLaw::Unified) {
            // The integral, held where k_fi·∫ alone would reach the saturation (anti-windup).
            const double bound = task_.kfi > 0 ? task_.fmax / task_.kfi : 0.0;
            m.integral = std::clamp(m.integral + period * (task_.force - f_s), -bound, bound);
        }
    }

    Eigen::Vector3d desiredForce(const ControllerMemory& memory) const override {
        if (memory.phase != ContactPhase::Contact) return Eigen::Vector3d::Zero();
        return task_.force * task_.direction;
    }

    void command(const ControlInput& in, ControllerWorkspace& ws, Command& out) const override {
        motion_->command(in, ws, out);
        Vector6d Fm;
        motion_->operationalForce(in, Fm);
        const ContactPhase phase = in.memory ? in.memory->phase : ContactPhase::Approach;
        const bool dynamic = isDynamic(mode()) && !out.fallback;
        const OpSpaceData& d = in.model;
        const Eigen::Vector3d& n = task_.direction;
        const Vector6d v = d.J * d.dq;
        const double v_n = n.dot(v.head<3>());
        // The motion law's part along d, as the law applied it (through Λ, or scaled by S).
        Vector6d motion_n = Vector6d::Zero();
        const Vector6d SFm = dynamic ? Fm : Vector6d(params_.stiffness_scale * Fm);
        motion_n.head<3>() = n * n.dot(SFm.head<3>());
        Vector6d dF = Vector6d::Zero();
        if (phase == ContactPhase::Contact && task_.law != ForceLaw::Unified) {
            dF = impedance(in, dynamic, Fm, SFm);
        } else if (phase == ContactPhase::Contact) {
            const double f_s = pressingForce(in, n);
            const double f = std::clamp(task_.force + task_.kfp * (task_.force - f_s) +
                                            task_.kfi * in.memory->integral - task_.kvf * v_n,
                                        -task_.fmax, task_.fmax);
            dF.head<3>() = n * f;
            dF -= dynamic ? Vector6d(d.Lambda * motion_n) : motion_n;
        } else {
            // Approach or release: a velocity law along d, in the motion law's units.
            const Gains& g = params_.operational_gains;
            double v_goal = task_.approach_speed;
            if (phase == ContactPhase::Release) {
                const double s_lift = n.dot(in.memory->p_contact) - task_.lift;
                v_goal = std::clamp(-(g.kp / g.kv) * (n.dot(d.p_WT) - s_lift),
                                    -task_.approach_speed, task_.approach_speed);
            }
            Vector6d a = Vector6d::Zero();
            a.head<3>() = n * (-g.kv * (v_n - v_goal));
            a -= motion_n;
            dF = dynamic ? Vector6d(d.Lambda * a) : a;
        }
        out.tau.noalias() += d.J.transpose() * dF;
    }

  private:
    void enterContact(const ControlInput& in, ControllerMemory& m) const {
        m.phase = ContactPhase::Contact;
        m.t_phase = in.t;
        m.integral = 0.0;
        m.p_contact = in.model.p_WT;
        m.direction = task_.direction;
    }

    // ΔF of the impedance laws in contact.
    Vector6d impedance(const ControlInput& in, bool dynamic, const Vector6d& Fm,
                       const Vector6d& SFm) const {
        const OpSpaceData& d = in.model;
        const Eigen::Vector3d& n = task_.direction;
        const DesiredState want = motion_->desired(in.t);
        Eigen::Vector3d p_r = want.x.head<3>();
        const double s_r = n.dot(in.memory->p_contact) + task_.force / task_.stiffness;
        p_r += n * (s_r - n.dot(p_r));
        const Vector6d v = d.J * d.dq;
        const Eigen::Vector3d e = d.p_WT - p_r, edot = v.head<3>() - want.twist.head<3>();
        const Eigen::Vector3d spring = -task_.stiffness * e - task_.damping * edot;
        Vector6d dF = Vector6d::Zero();
        if (task_.law == ForceLaw::ImpedanceShaped && dynamic) {
            const Eigen::Vector3d f_ext =
                in.wrench ? Eigen::Vector3d(in.wrench->head<3>()) : Eigen::Vector3d::Zero();
            Vector6d a = Vector6d::Zero();
            a.head<3>() = (spring + f_ext) / task_.mass - Fm.head<3>();
            dF = d.Lambda * a;
            dF.head<3>() -= f_ext;
            return dF;
        }
        // Natural inertia: the spring replaces the motion law's translation.
        Vector6d lin = Vector6d::Zero();
        lin.head<3>() = dynamic ? Fm.head<3>() : SFm.head<3>();
        dF.head<3>() = spring;
        dF -= dynamic ? Vector6d(d.Lambda * lin) : lin;
        return dF;
    }

    std::unique_ptr<Controller> motion_;
    ForceTask task_;
    ControlParameters params_;
};

}  // namespace

std::unique_ptr<Controller> makeMotionForce(std::unique_ptr<Controller> motion,
                                            const ForceTask& task,
                                            const ControlParameters& params) {
    if (!motion || !isOperational(motion->mode())) {
        throw std::invalid_argument(
            "a force task needs an operational motion law (hold, goto, track), got " +
            (motion ? modeName(motion->mode()) : std::string("none")));
    }
    if (params.task != TaskSpace::Pose) {
        throw std::invalid_argument("a force task needs the pose task (task pose), got task " +
                                    taskSpaceName(params.task));
    }
    if (std::abs(task.direction.norm() - 1.0) > 1e-9) {
        throw std::invalid_argument("the force direction must be a unit vector, got norm " +
                                    std::to_string(task.direction.norm()));
    }
    if (task.law == ForceLaw::ImpedanceShaped && !isDynamic(motion->mode())) {
        throw std::invalid_argument(
            "the shaped impedance needs a dynamic law (hold, goto, track), got " +
            modeName(motion->mode()));
    }
    return std::make_unique<MotionForceController>(std::move(motion), task, params);
}

}  // namespace osclab
