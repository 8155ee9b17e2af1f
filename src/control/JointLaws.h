#pragma once
// The lab's joint-space laws (jhold, jgoto, jtrack and their n* forms), written on the public
// controller interface (control/UserController.h) alone: the reference implementation a student's
// or a researcher's controller is measured against, and the one the built-in commands run
// (makeJointHold, makeJointGoto, makeJointTrack in control/Controllers.h). No Simbody.
//
//   Γ′ = −kp (q − q_d) − kv (q̇ − q̇_d) [+ q̈_d with feed-forward]
//   dynamic:      Γ = M Γ′ + b + G          non-dynamic:  Γ = Γ′ + G
//
// jgoto's desired velocity depends on q: q̇_d = −(kp/kv)(q − q_d), scaled uniformly so that
// max |q̇_d,i| ≤ dqmax (a straight line in joint space), and Γ′ = −kv (q̇ − q̇_d).
// Each law keeps its intermediates in the run's scratch (ControllerOutput::scratch): no
// allocation after the first tick.

#include <Eigen/Core>

#include "control/UserController.h"
#include "trajectory/CubicSpline.h"

namespace osclab {

/// jhold / njhold at q_d: Γ′ = −kp (q − q_d) − kv q̇.
class JointHoldLaw : public UserController {
  public:
    JointHoldLaw(Eigen::VectorXd q_d, bool dynamic, const Gains& gains);
    void torques(const ControllerInput& in, ControllerOutput& out) const override;
    bool desired(double t, DesiredMotion& d) const override;

  private:
    Eigen::VectorXd q_d_;
    bool dynamic_;
    Gains gains_;
};

/// jgoto / njgoto to q_d under the velocity bound dqmax (rad/s).
class JointGotoLaw : public UserController {
  public:
    JointGotoLaw(Eigen::VectorXd q_d, bool dynamic, const Gains& gains, double dqmax);
    void torques(const ControllerInput& in, ControllerOutput& out) const override;
    bool desired(double t, DesiredMotion& d) const override;

  private:
    Eigen::VectorXd q_d_;
    bool dynamic_;
    Gains gains_;
    double dqmax_;
};

/// jtrack / njtrack along a joint spline; `feedforward` adds q̈_d to Γ′ (osclab's option).
class JointTrackLaw : public UserController {
  public:
    JointTrackLaw(JointSpline spline, bool dynamic, const Gains& gains, bool feedforward);
    void torques(const ControllerInput& in, ControllerOutput& out) const override;
    bool desired(double t, DesiredMotion& d) const override;

  private:
    JointSpline spline_;
    bool dynamic_;
    Gains gains_;
    bool feedforward_;
};

}  // namespace osclab
