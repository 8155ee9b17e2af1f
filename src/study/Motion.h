#pragma once
// One motion of a study built with the Session API (session/Session.h), as a study's script
// would run it: at rest at a configuration, a controller toward a goal pose, recorded for a few
// seconds. The singularity and redundancy studies build their runs this way; the scripts in
// data/experiments/ that run the same lines from the shell give the same gather files byte for
// byte (tests/study).

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <string>

#include "session/Pose.h"
#include "session/Session.h"

namespace osclab::study {

/// The shell's degree: an angle typed as d degrees is d × kDeg rad.
inline constexpr double kDeg = M_PI / 180.0;

struct Motion {
    Eigen::VectorXd start;   ///< rad: the arm at rest there (setq)
    Pose goal;               ///< a quaternion pose, base frame
    std::string controller;  ///< goto | ngoto | track | ntrack, or a registered controller's name
    double rate = 0;         ///< Hz of the gather file (0: every servo tick)
    double duration = 4;     ///< s recorded after the controller starts
};

/// Angles typed in degrees, in rad as the shell reads them (deg × π/180).
Eigen::VectorXd degrees(const std::string& text);

/// Runs `motion` on `session` (its settings made): orientation quaternion, the start, the
/// controller, then `duration` s gathered to `gather` (overwritten, sidecar beside it). Returns
/// "" on success, or "wait: WHAT" when the integrator failed or the run diverged (a result:
/// the file is complete up to it). Throws SessionError for a refused goal, SessionFailure when
/// the file cannot be written.
std::string runMotion(Session& session, const Motion& motion, const std::filesystem::path& gather);

}  // namespace osclab::study
