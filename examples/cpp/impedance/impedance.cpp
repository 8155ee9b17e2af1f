// A Cartesian impedance controller as an osclab plugin (docs/controllers.md, "A plugin"): the
// tip pulled along the lab's operational spline to the goal by a spring and a damper,
//
//     F = K e + D (v_d - v),   e = -E+(x - x_d)  (the lab's pose error), K = diag(k_t I, k_r I)
//     D = zeta (Lambda^1/2 K^1/2 + K^1/2 Lambda^1/2)                     (damping design)
//     Gamma = J^T F + b + G + N^T (k_n (q_0 - q) - 2 sqrt(k_n diag M) dq)
//
// with b and G the model's Coriolis and gravity torques and the posture q_0 (the joints at the
// start) held in the dynamically consistent null space. The stiffness K is the same in every
// configuration (N/m, N m/rad) and the apparent inertia is the arm's own: Lambda enters only the
// damping, as in DLR's and Franka's impedance controllers. A fixed damping matrix would not do
// on the FR3: its last link's inertia about the tool axis is about 1.2e-4 kg m^2, and a damping
// above 2 * 1.2e-4 / T = 0.24 N m s/rad at the 1 ms servo is unstable, far below what the
// heavier axes need.
//
//     osclab run impedance.osc --model fr3.urdf --controllers build/libimpedance.so
//
// `cimpedance` (Cartesian impedance) takes the goal pose as `goto` does.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "control/ControllerPlugin.h"  // <osclab/control/ControllerPlugin.h>

namespace {

using namespace osclab;

struct ImpedanceGains {
    double k_t = 600.0;  ///< N/m
    double k_r = 30.0;   ///< N m/rad
    double zeta = 0.7;   ///< the damping ratio
    double k_n = 10.0;   ///< N m/rad, the posture in the null space
};

class CartesianImpedance : public UserController {
  public:
    CartesianImpedance(OperationalSpline spline, Eigen::VectorXd q0, Representation rep,
                       ImpedanceGains g)
        : spline_(std::move(spline)), q0_(std::move(q0)), rep_(rep), g_(g) {}

    void torques(const ControllerInput& in, ControllerOutput& out) const override {
        const OperationalSample s = spline_.evaluate(in.t());
        const OrientationParams reference = s.x.tail(parameterCount(rep_));
        const Vector6d e = -poseError(rep_, in.pose(&reference), s.x);
        Vector6d k, sqrt_k;
        k << g_.k_t, g_.k_t, g_.k_t, g_.k_r, g_.k_r, g_.k_r;
        sqrt_k = k.cwiseSqrt();
        // Lambda^1/2 by its eigen-decomposition (symmetric, positive definite away from a
        // singularity; its eigenvalues clamped at 0).
        const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(in.Lambda());
        const Matrix6d root = eig.eigenvectors() *
                              eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
                              eig.eigenvectors().transpose();
        const Matrix6d D = g_.zeta * (root * sqrt_k.asDiagonal() + sqrt_k.asDiagonal() * root);
        const Vector6d F = k.cwiseProduct(e) + D * (s.twist - in.twist());
        out.tau.noalias() = in.J().transpose() * F;
        out.tau += in.b() + in.G() + nullSpaceTorque(in);
    }

    bool desired(double t, DesiredMotion& d) const override {
        const OperationalSample s = spline_.evaluate(t);
        d.x = s.x;
        d.twist = s.twist;
        d.end_time = spline_.endTime();
        return true;
    }

    // The posture's torque, filtered by N^T = I - J^T Jbar^T: no force at the tip. Its damping
    // is critical for each joint's own inertia M_ii.
    Eigen::VectorXd nullSpaceTorque(const ControllerInput& in) const override {
        const Eigen::VectorXd d = 2.0 * (g_.k_n * in.M().diagonal()).cwiseSqrt();
        const Eigen::VectorXd tau0 = g_.k_n * (q0_ - in.q()) - d.cwiseProduct(in.dq());
        return in.N().transpose() * tau0;
    }

  private:
    OperationalSpline spline_;
    Eigen::VectorXd q0_;
    Representation rep_;
    ImpedanceGains g_;
};

}  // namespace

OSCLAB_CONTROLLER_PLUGIN(out) {
    ControllerDeclaration d;
    d.name = "cimpedance";
    d.help = "Cartesian impedance along the lab's spline to the pose (K 600 N/m, 30 N m/rad)";
    d.arguments = ControllerArguments::Pose;
    d.make = [](const ControllerStart& s) -> std::unique_ptr<UserController> {
        return std::make_unique<CartesianImpedance>(s.spline(), s.now.q(),
                                                    s.parameters.representation, ImpedanceGains{});
    };
    out.push_back(std::move(d));
}
