#pragma once
// What the 3-D views draw, computed by osclab from a model and a run (pure: Eigen and the
// model's forward kinematics, no Simbody): the arm's skeleton at a configuration, and a run's
// frames subsampled from its gather file. Both views use it: the browser viewer (ViewerPage.h)
// and Simbody's live Visualizer (LiveView.h), so the two draw the same arm.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "model/RobotModel.h"
#include "session/Gather.h"

namespace osclab::view {

/// The arm drawn at one configuration, base frame W, m.
///  - `links`: the polyline base origin → joint 1 → … → joint n → tool origin → operational
///    point. Between two joints it turns at the foot of the common normal on the next joint's
///    axis (for a DH chain: the corner between the a and d offsets), so every segment is a
///    length the model holds, not a shortcut.
///  - `joint_origin[i]`, `joint_axis[i]`: a point on joint i's axis and its unit direction.
struct ArmPose {
    std::vector<Eigen::Vector3d> links;
    std::vector<Eigen::Vector3d> joint_origin, joint_axis;   // n each
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // tool frame
    Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();          // operational point (the tip)
};

/// The skeleton at q (size model.dof()). Throws std::invalid_argument on a size mismatch.
ArmPose armPose(const RobotModel& model, const Eigen::VectorXd& q);

/// About 30 frames per second of motion: smooth to the eye, small in a page.
inline constexpr double kFramesPerSecond = 30.0;

/// The rows drawn at `fps` frames per second of motion: the first row, then each row at least
/// 1/fps after the last one taken (to 1e-9 s), and the last row. Empty for no rows. Throws
/// std::invalid_argument unless fps > 0.
std::vector<std::size_t> frameRows(const std::vector<GatherRow>& rows, double fps);

/// One run as the views draw it: per frame (size frames()), the run's own time (as gathered,
/// not re-based), the arm, the desired tip pose, the mode and whether the singularity fallback
/// made the command.
struct ViewRun {
    std::string label;
    std::string color;      ///< "#rrggbb"; empty: the page's palette by the run's place
    std::vector<double> t;  // s, the gather file's times
    std::vector<ArmPose> arm;
    std::vector<Eigen::Vector3d> p_WD;     // desired tip position
    std::vector<Eigen::Quaterniond> R_WD;  // desired tip orientation
    std::vector<Eigen::Quaterniond> R_WT;  // tool orientation (from the arm's kinematics)
    std::vector<int> mode;                 // index into `modes`
    std::vector<std::string> modes;
    std::vector<bool> fallback;
    bool has_desired = true;  ///< false when no row has a desired pose (then none is drawn)
    /// With a scene (the file's contact columns): per frame, the true contact force on the tool
    /// (N, base frame) and the contact point (m); empty without contact columns.
    std::vector<Eigen::Vector3d> force, force_at;
    /// The largest distance between the drawn tip (osclab's kinematics of the gathered q) and
    /// the tip the gather file records (Simbody's), over the frames, m.
    double tip_discrepancy = 0;
    std::size_t frames() const { return t.size(); }
};

/// Frames that differ from the last one kept by at most this (m, and rad for orientations) are
/// left out of a run: a view shows the last frame kept, the same to a tenth of a millimetre.
inline constexpr double kStill = 1e-4;

/// The run of `gather` on `model` at `fps` (default about 30 frames per second of motion),
/// without still frames (kStill); the first and last rows are always frames.
/// Throws std::invalid_argument when the file's joints are not the model's (naming both) or the
/// file has no rows.
ViewRun viewRun(const RobotModel& model, const GatherFile& gather, const std::string& label,
                double fps = kFramesPerSecond);
/// The same from rows (t, q, p, p_d, quat_d, mode, fallback are read); `where` names them in
/// messages. A run whose rows all have a zero quat_d has no desired pose. Throws
/// std::invalid_argument for no rows, a row of other joints or a non-finite t, q or desired pose.
ViewRun viewRun(const RobotModel& model, const std::vector<GatherRow>& rows,
                const std::string& where, const std::string& label, double fps = kFramesPerSecond);

/// The height of the floor the views draw: 5 cm below the lowest point of any arm in `runs`,
/// rounded down to 10 cm, and never above the base (z = 0). m.
double floorHeight(const std::vector<ViewRun>& runs);

}  // namespace osclab::view
