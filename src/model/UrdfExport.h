#pragma once
// Writing any RobotModel as URDF plus the YAML overlay that carries what URDF cannot
// (docs/model-format.md, "Exporting a model as URDF"). Pure text, no Simbody.

#include <stdexcept>
#include <string>

#include "model/RobotModel.h"

namespace osclab {

/// A model that URDF cannot express (a prismatic joint without position limits: URDF requires
/// them). what() is one line naming the joint.
class ExportError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// The two texts of an export.
struct UrdfExport {
    std::string urdf;  ///< the chain: links base, link1..linkN, tool; joints by the model's names
    std::string overlay;  ///< the YAML model file naming the URDF, with the rest of the model
};

/// `model` as a URDF file named `urdf_file_name` (the overlay's `urdf:` key, relative to the
/// overlay) and its overlay. Loading the overlay gives back the model: every joint frame,
/// mass property, limit, motor inertia and friction law, the tool frame, tool body and
/// operational point, gravity, the friction smoothing and the joint stops.
///  - Joint i is the joint of the model's name, from link i−1 to link i, its origin X_PJ
///    (xyz, rpy) and its axis; a standard-DH joint's X_ML is a fixed joint `NAME_dh` after it,
///    so that link i is the DH table's frame i.
///  - `<limit>` holds the position, velocity and torque limits (0: none given); a revolute joint
///    without position limits is `continuous`. `<dynamics>` holds the viscous and Coulomb
///    friction (the overlay has the whole law).
///  - The tool is the link `tool` on a fixed joint from the last link, with the tool body's
///    `<inertial>`: a reader of the URDF alone gets the arm's whole mass.
/// `header` (the source file's leading comments, a licence note) opens both texts, commented.
/// Throws ExportError for a model URDF cannot express.
UrdfExport exportUrdf(const RobotModel& model, const std::string& urdf_file_name,
                      const std::string& header = "");

/// URDF's rpy (R = Rz(yaw)·Ry(pitch)·Rx(roll)) of a rotation matrix; yaw = 0 taken at pitch
/// ±π/2, where only roll ± yaw is defined.
Eigen::Vector3d rpyOf(const Eigen::Matrix3d& R);

}  // namespace osclab
