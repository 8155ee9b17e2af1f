#pragma once
// Reading a serial chain from a URDF file (Debian's liburdfdom) into a RobotModel of general
// joint frames (docs/model-format.md, "URDF").

#include <string>

#include "model/RobotModel.h"

namespace osclab {

/// Which chain to take from a URDF file.
struct UrdfChain {
    std::string base;  ///< the link fixed to the world; empty: the URDF's root
    std::string tip;   ///< the last link; empty: the single leaf below the base
};

/// The chain base → tip of the URDF file `path`:
///  - revolute, continuous and prismatic joints on the path become the model's joints, with
///    their origins (xyz, rpy) and axes, `<limit>` (position, velocity, effort) and
///    `<dynamics damping friction>` (viscous and Coulomb friction, link side);
///  - fixed joints are merged: a fixed link's mass properties join its parent's, exactly (mass,
///    centre of mass, inertia about it, with each inertial's own origin and orientation);
///  - a branch off the path (a gripper's fingers) is frozen at q = 0 (clamped into its limits)
///    and merged into the link it hangs from, with a warning naming it;
///  - a link without `<inertial>` is massless. The tool frame is the tip link's frame.
/// Links above the base are the world's and are ignored. Throws ModelError, one line naming the
/// file, the element and what is wrong: XML the parser refuses, a base or tip that is not a link
/// or not on one path, several leaves without a tip named, a floating, planar or mimic joint, a
/// zero axis, a negative mass or an inertia that is not positive semi-definite, a value that is
/// not finite, a moving chain with no mass.
RobotModel loadUrdfChain(const std::string& path, const UrdfChain& chain = {});

}  // namespace osclab
