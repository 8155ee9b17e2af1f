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

Eigen::Matrix3d forceFrameRotation(const ForceTask& task, const Eigen::Matrix3d& R_WT) {
    switch (task.axes.frame) {
        case ForceFrame::Base:
            return Eigen::Matrix3d::Identity();
        case ForceFrame::Tool:
            return R_WT;
        case ForceFrame::Surface: {
            const Eigen::Vector3d z = task.direction;
            Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
            if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - z * z.y();
            x.normalize();
            Eigen::Matrix3d R;
            R.col(0) = x;
            R.col(1) = z.cross(x);
            R.col(2) = z;
            return R;
        }
    }
    return Eigen::Matrix3d::Identity();
}

Matrix6d forceSelection(const ForceTask& task, const Eigen::Matrix3d& R_WT) {
    Matrix6d S = Matrix6d::Zero();
    if (!task.axes.on) {
        S.topLeftCorner<3, 3>() = task.direction * task.direction.transpose();
        return S;
    }
    const Eigen::Matrix3d R = forceFrameRotation(task, R_WT);
    Eigen::Matrix3d f = Eigen::Matrix3d::Zero(), m = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) {
        if (task.axes.force[static_cast<std::size_t>(i)]) f += R.col(i) * R.col(i).transpose();
        if (task.axes.moment[static_cast<std::size_t>(i)]) m += R.col(i) * R.col(i).transpose();
    }
    S.topLeftCorner<3, 3>() = f;
    S.bottomRightCorner<3, 3>() = m;
    return S;
}

Vector6d desiredWrench(const ForceTask& task, double F_d, const Eigen::Matrix3d& R_WT) {
    Vector6d W = Vector6d::Zero();
    W.head<3>() = F_d * task.direction;
    if (task.axes.on) {
        // d's axis (the one most nearly along d: d itself in the base and surface frames) takes
        // F_d; each other selected force axis its own desired force.
        const Eigen::Matrix3d R = forceFrameRotation(task, R_WT);
        Eigen::Index along_d = 0;
        (R.transpose() * task.direction).cwiseAbs().maxCoeff(&along_d);
        for (int i = 0; i < 3; ++i) {
            if (task.axes.force[static_cast<std::size_t>(i)] && i != along_d)
                W.head<3>() += task.axes.force_other[i] * R.col(i);
        }
    }
    return W;
}

ForceTaskLaw::ForceTaskLaw(const ForceTask& task, const Gains& motion_gains)
    : task_(task), gains_(motion_gains) {}

void ForceTaskLaw::retune(const ForceTask& task) {
    const Eigen::Vector3d d = task_.direction;
    task_ = task;
    task_.direction = d;
}

ControllerMemory ForceTaskLaw::initialMemory(const ControllerInput& in,
                                             const ControllerMemory& previous) const {
    const bool carried =
        (previous.phase == ContactPhase::Contact || previous.phase == ContactPhase::Release) &&
        previous.direction.isApprox(task_.direction, 1e-12);
    if (carried) {
        ControllerMemory m = previous;
        m.force_desired = task_.forceAt(in.t());
        m.wrench_desired = desiredWrench(task_, m.force_desired, in.rotation());
        return m;
    }
    ControllerMemory m;
    m.direction = task_.direction;
    m.t_phase = in.t();
    m.force_desired = task_.forceAt(in.t());
    m.phase = ContactPhase::Approach;
    if (pressingForce(in, task_.direction) > task_.detect) enterContact(in, m);
    return m;
}

void ForceTaskLaw::updateMemory(const ControllerInput& in, double period,
                                ControllerMemory& m) const {
    const double f_s = pressingForce(in, task_.direction);
    m.force_desired = task_.forceAt(in.t());
    if (m.phase == ContactPhase::Approach && f_s > task_.detect) {
        enterContact(in, m);
    } else if (m.phase == ContactPhase::Contact && task_.axes.on) {
        // Several axes: ∫ Ω̃ (W_d − W_s), each component held where its gain alone would
        // command F_max through λ (the force axes; the moment axes at F_max · 1 m).
        const Matrix6d S = forceSelection(task_, in.rotation());
        const Vector6d W_s = -in.sensedWrench();
        m.wrench_desired = desiredWrench(task_, m.force_desired, in.rotation());
        m.wrench_integral += period * (S * (m.wrench_desired - W_s));
        const double lambda = in.Lambda().topLeftCorner<3, 3>().trace() / 3;
        const double lambda_m = in.Lambda().bottomRightCorner<3, 3>().trace() / 3;
        for (int i = 0; i < 6; ++i) {
            const double k = i < 3 ? task_.unified.kfi : task_.moment.kfi;
            const double bound = k > 0 ? task_.fmax / (k * (i < 3 ? lambda : lambda_m)) : 0.0;
            m.wrench_integral[i] = std::clamp(m.wrench_integral[i], -bound, bound);
        }
    } else if (m.phase == ContactPhase::Contact && hasForceLoop(task_.law)) {
        // The integral, held where k_fi·∫ alone would command F_max along d (anti-windup):
        // through λ = dᵀΛd under Khatib's law, directly under the direct laws.
        const Eigen::Vector3d& n = task_.direction;
        const double kfi = task_.gains().kfi;
        const double lambda =
            task_.law == ForceLaw::Unified ? n.dot(in.Lambda().topLeftCorner<3, 3>() * n) : 1.0;
        const double bound = kfi > 0 ? task_.fmax / (kfi * lambda) : 0.0;
        m.integral = std::clamp(m.integral + period * (m.force_desired - f_s), -bound, bound);
    }
}

Eigen::Vector3d ForceTaskLaw::desiredForce(const ControllerMemory& memory) const {
    if (memory.phase != ContactPhase::Contact) return Eigen::Vector3d::Zero();
    if (task_.axes.on) return memory.wrench_desired.head<3>();
    return memory.force_desired * task_.direction;
}

void ForceTaskLaw::enterContact(const ControllerInput& in, ControllerMemory& m) const {
    m.phase = ContactPhase::Contact;
    m.t_phase = in.t();
    m.integral = 0.0;
    m.wrench_integral.setZero();
    m.wrench_desired = desiredWrench(task_, m.force_desired, in.rotation());
    m.p_contact = in.position();
    m.direction = task_.direction;
}

bool ForceTaskLaw::needsDesired(const ControllerMemory& memory) const {
    return memory.phase == ContactPhase::Contact && !hasForceLoop(task_.law);
}

Vector6d ForceTaskLaw::severalAxes(const ControllerInput& in, const Matrix6d& A,
                                   const Vector6d& Fm) const {
    // Khatib's law over several axes: F = A Ω F*_m + Ω̃ W_d + A Ω̃ F*_f, F*_f = Ω̃ (K_p e +
    // K_i ∫e − K_v ẋ) with e = Ω̃ (W_d − W_s), the force block's gains k_f·, the moment
    // block's k_m·; the force part's norm held within F_max.
    const Matrix6d Sf = forceSelection(task_, in.rotation());  // Ω̃
    const Vector6d W_d = desiredWrench(task_, task_.forceAt(in.t()), in.rotation());
    const Vector6d e = Sf * (W_d + in.sensedWrench());
    const Vector6d& I = in.memory().wrench_integral;
    const Vector6d& v = in.twist();
    const ForceGains &f = task_.unified, &mo = task_.moment;
    Vector6d u;
    u.head<3>() = f.kfp * e.head<3>() + f.kfi * I.head<3>() - f.kvf * v.head<3>();
    u.tail<3>() = mo.kfp * e.tail<3>() + mo.kfi * I.tail<3>() - mo.kvf * v.tail<3>();
    u = Sf * u;
    // The force the task's axes command, Ω̃ W_d + A u, held within F_max by scaling F*_f:
    // the largest s in [0, 1] with ‖(Ω̃ W_d + s A u)_f‖ ≤ F_max.
    const Eigen::Vector3d base = (Sf * W_d).head<3>(), grow = (A * u).head<3>();
    if ((base + grow).norm() > task_.fmax) {
        const double a = grow.squaredNorm(), b = 2 * base.dot(grow),
                     c = base.squaredNorm() - task_.fmax * task_.fmax;
        const double scale =
            c <= 0 && a > 0 ? std::clamp((-b + std::sqrt(b * b - 4 * a * c)) / (2 * a), 0.0, 1.0)
                            : 0.0;
        u *= scale;
    }
    return A * (u - Sf * Fm) + Sf * W_d;
}

Vector6d ForceTaskLaw::correction(const ControllerInput& in, const Vector6d& Fm, bool dynamic,
                                  const Matrix6d& S, const DesiredMotion* desired) const {
    const ControllerMemory& memory = in.memory();
    const ContactPhase phase = memory.phase;
    const Eigen::Vector3d& n = task_.direction;
    // The motion law applied A F*_m: A = Λ (its dynamic law), else S (the non-dynamic law's
    // stiffness scale); the force laws put A where Khatib's law has Λ.
    const Matrix6d& A = dynamic ? in.Lambda() : S;
    const double v_n = n.dot(in.twist().head<3>());
    Vector6d Fm_n = Vector6d::Zero();  // Ω̃ F*_m
    Fm_n.head<3>() = n * n.dot(Fm.head<3>());
    if (needsDesired(memory)) {
        if (desired == nullptr)
            throw std::invalid_argument("the impedance law needs the motion law's desired motion");
        return impedance(in, dynamic, A, Fm, *desired);
    }
    Vector6d dF = Vector6d::Zero();
    if (phase == ContactPhase::Contact && task_.axes.on) return severalAxes(in, A, Fm);
    if (phase == ContactPhase::Contact) {
        const double F_d = task_.forceAt(in.t());
        const double e = F_d - pressingForce(in, n);
        const ForceGains& g = task_.gains();
        if (task_.law == ForceLaw::Unified) {
            // F = A Ω F*_m + Ω̃ F_d + A Ω̃ F*_f, F*_f = d (k_fp e + k_fi ∫e − k_vf d·v): an
            // acceleration, saturated where the force along d, F_d + λ F*_f, reaches ±F_max.
            const double lambda = n.dot(A.topLeftCorner<3, 3>() * n);
            const double a = std::clamp(g.kfp * e + g.kfi * memory.integral - g.kvf * v_n,
                                        (-task_.fmax - F_d) / lambda, (task_.fmax - F_d) / lambda);
            Vector6d u = -Fm_n;
            u.head<3>() += n * a;
            dF = A * u;
            dF.head<3>() += n * F_d;
        } else {
            // F = A Ω F*_m + Ω̃ F*_f (direct), or Ω A Ω F*_m + Ω̃ F*_f (projected), F*_f = d f.
            const double f = std::clamp(F_d + g.kfp * e + g.kfi * memory.integral - g.kvf * v_n,
                                        -task_.fmax, task_.fmax);
            dF = -(A * Fm_n);
            if (task_.law == ForceLaw::DirectProjected) {
                const Vector6d AOFm = A * (Fm - Fm_n);
                dF.head<3>() -= n * n.dot(AOFm.head<3>());
            }
            dF.head<3>() += n * f;
        }
    } else {
        // Approach or release: a velocity law along d, through A as the motion law's.
        double v_goal = task_.approach_speed;
        if (phase == ContactPhase::Release) {
            const double s_lift = n.dot(memory.p_contact) - task_.lift;
            v_goal = std::clamp(-(gains_.kp / gains_.kv) * (n.dot(in.position()) - s_lift),
                                -task_.approach_speed, task_.approach_speed);
        }
        Vector6d u = -Fm_n;
        u.head<3>() += n * (-gains_.kv * (v_n - v_goal));
        dF = A * u;
    }
    return dF;
}

// ΔF of the impedance laws in contact (A: Λ, or the non-dynamic law's S).
Vector6d ForceTaskLaw::impedance(const ControllerInput& in, bool dynamic, const Matrix6d& A,
                                 const Vector6d& Fm, const DesiredMotion& want) const {
    const Eigen::Vector3d& n = task_.direction;
    Eigen::Vector3d p_r = want.x.head<3>();
    const double s_r = n.dot(in.memory().p_contact) + task_.forceAt(in.t()) / task_.stiffness;
    p_r += n * (s_r - n.dot(p_r));
    const Vector6d& v = in.twist();
    const Eigen::Vector3d e = in.position() - p_r, edot = v.head<3>() - want.twist.head<3>();
    const Eigen::Vector3d spring = -task_.stiffness * e - task_.damping * edot;
    Vector6d dF = Vector6d::Zero();
    if (task_.law == ForceLaw::ImpedanceShaped && dynamic) {  // at a fallback tick: natural
        const Eigen::Vector3d f_ext = in.sensedWrench().head<3>();
        Vector6d a = Vector6d::Zero();
        a.head<3>() = (spring + f_ext) / task_.mass - Fm.head<3>();
        dF = A * a;
        dF.head<3>() -= f_ext;
        return dF;
    }
    // Natural inertia: the spring replaces the motion law's translation, F = A [0; F*_m,ω] +
    // [spring; 0].
    Vector6d lin = Vector6d::Zero();
    lin.head<3>() = Fm.head<3>();
    dF = -(A * lin);
    dF.head<3>() += spring;
    return dF;
}

void checkForceTask(const ForceTask& task, bool dynamic, const std::string& motion_name) {
    if (task.axes.on) {
        if (task.law != ForceLaw::Unified) {
            throw std::invalid_argument("several force axes (faxes) need flaw unified, got flaw " +
                                        forceLawName(task.law));
        }
        const Matrix6d S = forceSelection(task, Eigen::Matrix3d::Identity());
        if (task.axes.frame != ForceFrame::Tool &&
            (S.topLeftCorner<3, 3>() * task.direction - task.direction).norm() > 1e-9) {
            throw std::invalid_argument(
                "the pressing direction d must be one of the force axes (faxes)");
        }
    }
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
