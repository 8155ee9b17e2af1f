#pragma once
// The lab's track (and ntrack) written outside the library, on the public interface only
// (control/UserController.h): the test of issue 41's interface, and the controller of the test
// plugin (tests/control/plugin/). No Simbody, no internal header.
#include <memory>
#include <string>

#include "control/UserController.h"

namespace osclab::testing {

// The lab's track (and ntrack) as a student writes it: F = −kp E⁺(x − x_d) − kv(v − E⁺ẋ_d) along
// the operational spline, Γ = OpDynamics(F) (dynamic) or Γ = JᵀF + G.
class LabTrack : public UserController {
  public:
    LabTrack(OperationalSpline spline, bool dynamic, const ControllerParameters& p)
        : spline_(std::move(spline)), dynamic_(dynamic), p_(p) {}
    void torques(const ControllerInput& in, ControllerOutput& out) const override {
        const OperationalSample s = spline_.evaluate(in.t());
        const OrientationParams reference = s.x.tail(parameterCount(p_.representation));
        const Vector6d F = pdForce(p_.representation, in.pose(&reference), in.twist(), s.x, s.twist,
                                   Vector6d::Zero(), p_.operational);
        if (dynamic_) {
            out.fallback = in.opDynamics(F, out.tau);
        } else {
            out.tau.noalias() = in.J().transpose() * F;
            out.tau += in.G();
        }
    }
    bool desired(double t, DesiredMotion& d) const override {
        const OperationalSample s = spline_.evaluate(t);
        d.x = s.x;
        d.twist = s.twist;
        d.end_time = spline_.endTime();
        return true;
    }

  private:
    OperationalSpline spline_;
    bool dynamic_;
    ControllerParameters p_;
};

inline ControllerDeclaration labTrack(const std::string& name, bool dynamic) {
    ControllerDeclaration d;
    d.name = name;
    d.help = "the lab's track, written on the public interface";
    d.arguments = ControllerArguments::Pose;
    d.origin = "the test's C++";
    d.make = [dynamic](const ControllerStart& s) {
        return std::make_unique<LabTrack>(s.spline(), dynamic, s.parameters);
    };
    return d;
}

}  // namespace osclab::testing
