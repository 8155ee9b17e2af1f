#pragma once
// What the contact does to the tool at one state (contact/PlantContact.h computes it): a plain
// value with no Simbody, for the Session's API.

#include <Eigen/Core>

namespace osclab {

/// What the contact does to the tool at one state (base frame W, SI).
struct ContactReading {
    int contacts = 0;  ///< surfaces touching
    /// The environment's wrench on the tool, [force; moment about the operational point T].
    Eigen::Matrix<double, 6, 1> wrench_T = Eigen::Matrix<double, 6, 1>::Zero();
    /// The same wrench about the sensor's origin S, in the sensor's axes (an ideal wrist sensor).
    Eigen::Matrix<double, 6, 1> wrench_S = Eigen::Matrix<double, 6, 1>::Zero();
    double depth = 0;                                  ///< the deepest contact's depth, m
    Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< its contact point p_WC
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< its surface normal (outward), unit
    double slip = 0;   ///< the tool's tangential speed at that point, m/s
    double power = 0;  ///< the contact wrench's power on the tool F·v_T + m·ω, W
};

}  // namespace osclab
