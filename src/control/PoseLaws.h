#pragma once
// The lab's operational-space laws (nhold, hold, ngoto, goto, ntrack, track), written on the
// public controller interface (control/UserController.h) alone: the reference implementation a
// student's or a researcher's controller is measured against, and the laws the built-in commands
// run (makeOperationalHold, makeOperationalGoto, makeOperationalTrack in control/Controllers.h).
// No Simbody.
//
// Each law is its operational force F, the commanded acceleration of the tip [linear; angular]
// (m/s², rad/s²; N and N·m for the non-dynamic laws, which apply it as a force):
//   hold    F = −kp E⁺(x − x_d) − kv v
//   goto    ẋ_d = −(kp/kv) E⁺(x − x_d) saturated to vmax and wmax, F = −kv (v − ẋ_d)
//   track   F = −kp E⁺(x − x_d) − kv (v − E⁺ẋ_d) [+ [a_d; ω̇_d] with feed-forward, osclab's option]
// then the lab's torques from it:
//   dynamic       Γ = OpDynamics(F) = Jᵀ(Λ F + μ + p), the session's policy near singularities
//   non-dynamic   Γ = Jᵀ F + G
// osclab's task options around a law (the position-only task, the task hierarchy, the posture
// task in the null space of a redundant arm, matched stiffness) are the session's: a built-in
// mode under them composes its torques from the law's F (operationalForce).

#include "control/UserController.h"

namespace osclab {

/// An operational-space law: F from the input (force), then the lab's Γ from F (torques).
class OperationalLaw : public UserController {
  public:
    OperationalLaw(bool dynamic, Representation representation, const Gains& gains);
    /// F at this tick (the tip pose read in the law's representation).
    virtual Vector6d force(const ControllerInput& in) const = 0;
    /// Γ = OpDynamics(F) (dynamic; out.fallback from the policy) or Γ = Jᵀ F + G, F = force(in).
    void torques(const ControllerInput& in, ControllerOutput& out) const override;
    /// The same Γ from an F already computed (a controller that also reads F: no second force()).
    void applyForce(const ControllerInput& in, const Vector6d& F, ControllerOutput& out) const;
    bool operationalForce(const ControllerInput& in, Vector6d& F) const override;
    bool dynamic() const { return dynamic_; }
    Representation representation() const { return representation_; }
    const Gains& gains() const { return gains_; }

  protected:
    /// The tip pose x = [p; θ], θ aliased to the goal's orientation parameters.
    OperationalVector pose(const ControllerInput& in, const OperationalVector& goal) const;

  private:
    bool dynamic_;
    Representation representation_;
    Gains gains_;
};

/// nhold / hold at the pose x_d (in the law's representation).
class OperationalHoldLaw : public OperationalLaw {
  public:
    OperationalHoldLaw(OperationalVector x_d, bool dynamic, Representation representation,
                       const Gains& gains);
    Vector6d force(const ControllerInput& in) const override;
    bool desired(double t, DesiredMotion& d) const override;

  private:
    OperationalVector x_d_;
};

/// ngoto / goto to the pose x_d under the velocity bounds vmax (m/s) and wmax (rad/s).
class OperationalGotoLaw : public OperationalLaw {
  public:
    OperationalGotoLaw(OperationalVector x_d, bool dynamic, Representation representation,
                       const Gains& gains, double vmax, double wmax);
    Vector6d force(const ControllerInput& in) const override;
    bool desired(double t, DesiredMotion& d) const override;

  private:
    OperationalVector x_d_;
    double vmax_, wmax_;
};

/// ntrack / track along an operational spline (in its representation); `feedforward` adds the
/// spline's [a_d; ω̇_d] to F (osclab's option).
class OperationalTrackLaw : public OperationalLaw {
  public:
    OperationalTrackLaw(OperationalSpline spline, bool dynamic, const Gains& gains,
                        bool feedforward);
    Vector6d force(const ControllerInput& in) const override;
    bool desired(double t, DesiredMotion& d) const override;
    const OperationalSpline& spline() const { return spline_; }

  private:
    OperationalSpline spline_;
    bool feedforward_;
};

}  // namespace osclab
