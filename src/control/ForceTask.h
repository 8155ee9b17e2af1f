#pragma once
// The force task's parameters (control/MotionForce.h has the laws they enter): plain values with
// no Simbody, so that the Session's API (session/Session.h) can take them.

#include <Eigen/Core>
#include <string>

namespace osclab {

enum class ForceLaw {
    Unified,           ///< Khatib's unified motion/force control (the force law above)
    ImpedanceNatural,  ///< Hogan's impedance, the arm's own inertia Λ along the task
    ImpedanceShaped,   ///< Hogan's impedance with the target inertia M_d (needs the sensor)
};
/// "unified", "impedance", "impedance-shaped".
std::string forceLawName(ForceLaw law);

/// The force task's parameters (the shell's f* commands; ranges in session/ValueRanges.cpp).
struct ForceTask {
    ForceLaw law = ForceLaw::Unified;
    Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  ///< d, unit, base frame
    double force = 10.0;                                    ///< F_d, N
    double kfp = 0.5;                                       ///< force error gain (dimensionless)
    double kfi = 10.0;                                      ///< force integral gain, 1/s
    double kvf = 600.0;                                     ///< velocity damping along d, N·s/m
    double approach_speed = 0.05;                           ///< v_a, m/s
    double detect = 2.0;                                    ///< contact threshold on f_s, N
    double lift = 0.05;                                     ///< how far the release lifts off, m
    double fmax = 60.0;                                     ///< saturation of the force command, N
    double stiffness = 2000.0;                              ///< impedance K, N/m
    double damping = 120.0;                                 ///< impedance D, N·s/m
    double mass = 4.0;                                      ///< impedance M_d (shaped), kg
};

}  // namespace osclab
