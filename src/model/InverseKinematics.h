#pragma once
// Numerical inverse kinematics for any serial arm (no closed form needed): damped least squares
// (Levenberg–Marquardt, the damping adapted to the step's success) on the tip's pose error,
// joint limits kept by projecting each step into them, several seeds, and on a redundant arm a
// step in the null space of J toward a posture, so that the solution stays near it. Pure Eigen
// on the model's kinematics (Kinematics.h).

#include <Eigen/Core>
#include <string>

#include "model/RobotModel.h"

namespace osclab {

struct IkOptions {
    double tolerance = 1e-12;   ///< on ‖p − p_d‖ (m) and the rotation angle (rad)
    int max_iterations = 300;   ///< per seed
    int random_seeds = 16;      ///< after the current q and the posture, seeded (not random)
    double posture_gain = 0.1;  ///< of the null-space step toward the posture, per iteration
};

struct IkResult {
    bool ok = false;
    Eigen::VectorXd q;            ///< the solution (ok), or the best configuration found
    double position_error = 0.0;  ///< m, at q
    double rotation_error = 0.0;  ///< rad, at q
    int iterations = 0;           ///< summed over the seeds tried
    std::string reason;           ///< why not (one line), when !ok
};

/// A configuration within the joint limits whose operational frame is (p, R), base frame:
/// seeds from q_current, then q_posture, then seeded configurations in the limits; of the
/// seeds that converge the solution nearest q_posture (an empty q_posture: q_current) is
/// returned. Not ok, with the reason and the best residual, when none converges.
IkResult solveInverseKinematics(const RobotModel& model, const Eigen::Vector3d& p,
                                const Eigen::Matrix3d& R, const Eigen::VectorXd& q_current,
                                const Eigen::VectorXd& q_posture = Eigen::VectorXd(),
                                const IkOptions& options = {});

}  // namespace osclab
