#pragma once
// How close the arm is to a singular configuration: σ_min(J), the condition number of J, and the
// PUMA's three named singularities (the course kit's WRIST_LOCK, ELBOW_LOCK and HEAD_LOCK).

#include <string>
#include <vector>

#include "model/OperationalSpace.h"

namespace osclab {

/// Joint axes as lines in the base frame (pure geometry, no Simbody).
struct AxisLines {
    std::vector<Eigen::Vector3d> origin;     ///< a point on each axis
    std::vector<Eigen::Vector3d> direction;  ///< unit direction of each axis
};

/// The singularity measures of one configuration. Each measure is dimensionless and 0 exactly
/// at its singularity; a flag is set when its measure is below the threshold `sbound`.
///  - wrist: |a4 × a6|, the sine of the angle between axes 4 and 6 (|sin q5| on the PUMA);
///  - elbow: the sine of the angle at axis 3 between axis 2 and the wrist centre, in the plane
///    normal to axis 3 (0 when the arm is stretched or folded);
///  - head: the distance of the wrist centre from the plane through axis 1 parallel to axis 2,
///    divided by the arm's reach (link 2 + forearm); 0 when the wrist centre is over the base
///    axis (or, with a shoulder offset, in that plane).
/// The named measures exist for 6-joint arms with a spherical wrist; other arms have the scaled
/// σ_min below.
struct SingularityReport {
    double sigma_min = 0.0;  ///< smallest singular value of J (mixed units: m and rad)
    double sigma_max = 0.0;
    double condition = 0.0;  ///< σ_max / σ_min (∞ when σ_min = 0)
    bool has_named = false;  ///< the wrist / elbow / head measures below are meaningful
    double wrist = 1.0, elbow = 1.0, head = 1.0;
    bool wrist_lock = false, elbow_lock = false, head_lock = false;
    /// Arms without the named measures (not 6 joints with a spherical wrist: the 7-joint arms),
    /// and the 3-row tasks: σ_min of the task's rows of J with the linear rows divided by the
    /// chain's length Σ|o_{i+1} − o_i| (dimensionless), and its flag against sbound.
    double sigma_scaled = 1.0;
    bool sigma_lock = false;
    double sbound = 0.0;

    /// The lab's g_singularities: nonzero when any flag is set.
    bool singular() const { return wrist_lock || elbow_lock || head_lock || sigma_lock; }
    /// Names of the set flags: "wrist", "elbow", "head".
    std::vector<std::string> names() const;
};

/// Which rows of J the measures are taken over: the active task's (the first level's in a
/// hierarchy). Pose: all six, with the named measures on an arm that has them; Position: the
/// three linear rows; Orientation: the three angular rows. The named measures are the PUMA's
/// pose singularities and are left out of the 3-row tasks.
enum class TaskJacobian { Pose, Position, Orientation };

/// Default threshold for the named measures (≈ 2.9° for the wrist).
constexpr double kDefaultSbound = 0.05;

/// Whether an arm with these axis lines (at any configuration) has the named measures: 6 joints
/// whose last three axes meet in one point (a spherical wrist, to 1e-9 of their offsets).
bool hasNamedSingularities(const AxisLines& axes);

/// The measures from axis lines and the Jacobian. Pure. Throws std::invalid_argument when
/// sbound is negative or not finite.
SingularityReport classifySingularities(const AxisLines& axes, const Matrix6Xd& J, double sbound);
/// The flags alone from axis lines and J, as computeSingularityFlags below.
SingularityReport classifySingularityFlags(const AxisLines& axes, const Matrix6Xd& J,
                                           double sbound);

/// The measures at the configuration `data` was computed for (its J and the joint axis lines in
/// data.chain, from either path of OperationalSpace.h), over the rows of `task`: nothing is read
/// from Simbody or allocated. σ_min is the k-th singular value of those rows, k = min(rows, n):
/// an arm with fewer joints than the task has rows is measured by how close it is to losing one
/// of its own. Throws std::invalid_argument when sbound is negative or not finite.
SingularityReport computeSingularities(const OpSpaceData& data, double sbound = kDefaultSbound,
                                       TaskJacobian task = TaskJacobian::Pose);

/// The flags alone, for a servo whose law reads nothing else (the lab's fallback policy): the
/// measures behind them (the named ones on an arm that has them, else σ_scaled) and the flags,
/// exactly as computeSingularities gives them, with σ_min, σ_max and the condition left 0. On
/// the PUMA this skips the 6×6 SVD of J, a third of an rk4 tick (docs/performance.md).
SingularityReport computeSingularityFlags(const OpSpaceData& data, double sbound = kDefaultSbound);

}  // namespace osclab
