#include "control/MotionForce.h"

#include <algorithm>
#include <stdexcept>

#include "control/ForceLaws.h"
#include "control/UserControllers.h"

namespace osclab {

std::string forceLawName(ForceLaw law) {
    switch (law) {
        case ForceLaw::Unified:
            return "unified";
        case ForceLaw::Direct:
            return "direct";
        case ForceLaw::DirectProjected:
            return "direct-projected";
        case ForceLaw::ImpedanceNatural:
            return "impedance";
        case ForceLaw::ImpedanceShaped:
            return "impedance-shaped";
    }
    return "?";
}

std::string forceFrameName(ForceFrame frame) {
    switch (frame) {
        case ForceFrame::Base:
            return "base";
        case ForceFrame::Tool:
            return "tool";
        case ForceFrame::Surface:
            return "surface";
    }
    return "?";
}

const std::vector<ForceLaw>& allForceLaws() {
    static const std::vector<ForceLaw> v = {ForceLaw::Unified, ForceLaw::Direct,
                                            ForceLaw::DirectProjected, ForceLaw::ImpedanceNatural,
                                            ForceLaw::ImpedanceShaped};
    return v;
}

ForceLaw parseForceLaw(const std::string& name) {
    std::string names;
    for (ForceLaw law : allForceLaws()) {
        if (name == forceLawName(law)) return law;
        names += (names.empty() ? "" : ", ") + forceLawName(law);
    }
    throw std::invalid_argument("flaw: expected " + names + ", got '" + name + "'");
}

bool hasForceLoop(ForceLaw law) {
    return law == ForceLaw::Unified || law == ForceLaw::Direct || law == ForceLaw::DirectProjected;
}

double ForceTask::forceAt(double t) const {
    if (profile.empty()) return force;
    if (t <= profile.front().first) return profile.front().second;
    if (t >= profile.back().first) return profile.back().second;
    const auto next =
        std::upper_bound(profile.begin(), profile.end(), t,
                         [](double x, const std::pair<double, double>& p) { return x < p.first; });
    const auto prev = next - 1;
    const double s = (t - prev->first) / (next->first - prev->first);
    return prev->second + s * (next->second - prev->second);
}

namespace {

// The force task over a built-in motion controller: the motion controller's command (the lab's
// law, or osclab's composition on a redundant arm), then Γ += Jᵀ ΔF with the force task's law
// (ForceLaws.h, the public interface) computing ΔF and the memory.
class MotionForceController : public Controller {
  public:
    MotionForceController(std::unique_ptr<Controller> motion, const ForceTask& task,
                          const ControlParameters& params)
        : motion_(std::move(motion)),
          force_(task, params.operational_gains),
          stiffness_scale_(params.stiffness_scale),
          public_(publicParameters(params)) {}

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
    const ForceTask* forceTask() const override { return &force_.task(); }
    bool retuneForceTask(const ForceTask& task) override {
        force_.retune(task);
        return true;
    }

    ControllerMemory initialMemory(const ControlInput& in,
                                   const ControllerMemory& previous) const override {
        return force_.initialMemory(view(in), previous);
    }
    void updateMemory(const ControlInput& in, double period, ControllerMemory& m) const override {
        force_.updateMemory(view(in), period, m);
    }
    Eigen::Vector3d desiredForce(const ControllerMemory& memory) const override {
        return force_.desiredForce(memory);
    }

    void command(const ControlInput& in, ControllerWorkspace& ws, Command& out) const override {
        ws.has_force = false;
        motion_->command(in, ws, out);
        Vector6d Fm = ws.force;  // the motion law's F, as its command computed it
        if (!ws.has_force) motion_->operationalForce(in, Fm);
        const ControllerInputView v = view(in);
        DesiredMotion want;
        const bool needs = force_.needsDesired(v.memory());
        if (needs) {
            const DesiredState d = motion_->desired(in.t);
            want.x = d.x;
            want.twist = d.twist;
        }
        const bool dynamic = isDynamic(mode()) && !out.fallback;
        const Vector6d dF =
            force_.correction(v, Fm, dynamic, stiffness_scale_, needs ? &want : nullptr);
        out.tau.noalias() += in.model.J.transpose() * dF;
    }

  private:
    ControllerInputView view(const ControlInput& in) const {
        return ControllerInputView(in, public_, nullptr);
    }

    std::unique_ptr<Controller> motion_;
    ForceTaskLaw force_;
    Matrix6d stiffness_scale_;  // S of the non-dynamic motion law (the task's, at its start)
    ControllerParameters public_;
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
    checkForceTask(task, isDynamic(motion->mode()), modeName(motion->mode()));
    return std::make_unique<MotionForceController>(std::move(motion), task, params);
}

bool retuneForceTask(Controller& controller, const ForceTask& task) {
    return controller.retuneForceTask(task);
}

const ForceTask* runningForceTask(const Controller& controller) { return controller.forceTask(); }

}  // namespace osclab
