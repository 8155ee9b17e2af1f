#pragma once
// The force-control study (docs/control.md): the kit PUMA approaches the table
// (data/scenes/table.yaml), presses with 10 N, slides 20 cm along a line holding the force and
// lifts off, under Khatib's unified law (dynamic), its non-dynamic counterpart and Hogan's
// impedance; the stability map of environment stiffness × force gain at the 1 kHz servo and
// continuous, against the closed-loop model's prediction (control/ForceStability.h); the
// integrators on the stiff impact-and-slide run, their energy residual as the accuracy; and the
// FR3 wiping a tilted plane with its null-space posture task, and pressing into a corner along
// two axes (several force axes under Khatib's law). Analysed from the gather files.

#include <iosfwd>
#include <string>
#include <vector>

#include "session/Gather.h"
#include "study/Study.h"

namespace osclab {

/// The slip (m/s) above which a row of the slide counts as sliding: below it the tool is at rest
/// on the surface (the track's stop and the hold after it).
constexpr double kSlidingSlip = 0.01;

/// |f_s − F_d| (N) and the tip's error along the surface (m) over one window of a run.
struct WindowMetrics {
    double duration = 0;                       ///< s, the window's rows × the row period
    double force_rms = 0, force_peak = 0;      ///< N
    double path_rms = 0, path_peak = 0;        ///< m
    double posture_rms = 0, posture_peak = 0;  ///< rad, ‖q − q_p‖ (a redundant arm)
};

/// One press-slide-lift run, from its gather file (every servo tick).
struct ForceMetrics {
    std::string arm, law;  ///< "puma" | "fr3"; forceLaws()
    bool ok = false;
    std::string error;
    double t_contact = 0;    ///< s, the first row in the contact phase
    double impact_peak = 0;  ///< N, the largest pressing force within 0.3 s of contact
    double settle_time = 0;  ///< s after contact until |f_s − F_d| stays below 5 % of F_d
    /// The slide's window (track to release) in two: the rows whose slip exceeds kSlidingSlip
    /// (sliding), and the rows after the last of them (the stop and the hold).
    WindowMetrics sliding, holding;
    double slide_length = 0;    ///< m, how far the contact point moved, track to release
    double friction_ratio = 0;  ///< mean |f_t| / f_n over the sliding rows of the middle third
    double lift = 0;            ///< m, the tip's height above the contact point at the end
    double peak_energy_residual = 0;                        ///< J, largest |ebal|
    double mass_along_d = 0;                                ///< kg, 1 / dᵀ Λ⁻¹ d at the start
    double impedance_stiffness = 0, impedance_damping = 0;  ///< N/m, N·s/m: the task's
    std::string gains;    ///< the law's gains, SI units (the table's text)
    std::string footing;  ///< how the run is compared with the others
};

/// The metrics of a run's gather file: `force` the desired force (N), the slide's window
/// between t0 (track) and t1 (release) (s), `normal` the surface's outward normal. Throws
/// std::runtime_error for a file too short or without the contact columns.
ForceMetrics analyzeForceRun(const GatherFile& g, double force, double t0, double t1,
                             const Eigen::Vector3d& normal);

/// The FR3 pressing into the corner of data/scenes/corner.yaml (the table and the block's face
/// x = 0.55 meeting along y) along two axes, `faxes surface 1 0 1 0 0 0 F 0 0`: F_d down on the
/// table and F forward on the face under Khatib's law, while it slides along the edge.
constexpr double kCornerFaceForce = 5.0;  // N, F on the face
struct CornerMetrics {
    bool ok = false;
    std::string error;
    double table_force = 0, face_force = 0;  ///< N, F_d and F, the desired forces
    double t_contact = 0;                    ///< s, the first row in the contact phase
    /// Over the rows of the slide (track to release) whose slip exceeds kSlidingSlip:
    double sliding_s = 0;                  ///< s, their duration
    double table_rms = 0, table_peak = 0;  ///< N, |f_table − F_d|, f_table = f_s·z
    double face_rms = 0, face_peak = 0;    ///< N, |f_face − F|, f_face = −f_s·x
    double table_min = 0, face_min = 0;    ///< N, the smallest of each force
    double face_max = 0;                   ///< N, the largest face force
    double path_rms = 0, path_peak = 0;    ///< m, the tip's error along the edge (y)
    /// The mean over the sliding rows of |f_y| / (f_z − f_x), the true wrench: the friction
    /// along the edge against the two contacts' normal forces together.
    double friction_ratio = 0;
    double slide_length = 0;  ///< m, the contact point's travel, track to release
};
/// The corner run's metrics from its gather file: F_d on the table, `face` on the face (N), the
/// slide between t0 (track) and t1 (release) (s). Throws std::runtime_error as analyzeForceRun.
CornerMetrics analyzeCornerRun(const GatherFile& g, double table, double face, double t0,
                               double t1);

/// The FR3 pressing a flat tool (data/scenes/disc.yaml: three spheres on a 3 cm ring) on the
/// tilted plane, its face 15° off the plane at the start, and sliding along it: with the surface
/// frame's x and y moments under zero-moment control (`faxes surface 0 0 1 1 1 0`, orientation
/// compliance) or with fdir alone (the orientation under the motion law).
struct DiscMetrics {
    bool ok = false;
    std::string error;
    double tilt_start = 0;    ///< deg, the tool's z against −n at the first row
    double tilt_contact = 0;  ///< deg, at the track (after the press)
    /// Over the rows of the slide whose slip exceeds kSlidingSlip:
    double sliding_s = 0;
    double tilt_rms = 0, tilt_peak = 0;      ///< deg
    double moment_rms = 0, moment_peak = 0;  ///< N·m, the sensed moment's part normal to n
    double force_rms = 0;                    ///< N, |n·f_s − F_d|
    double slide_length = 0;                 ///< m, the tip's travel from the track to the release
};
/// The angle (deg) between a row's tool z axis and −normal: a flat tool's tilt off the surface.
double tiltDegrees(const GatherRow& r, const Eigen::Vector3d& normal);
/// The disc run's metrics: `normal` the plane's, F_d (N), the slide from t0 to t1 (s).
DiscMetrics analyzeDiscRun(const GatherFile& g, const Eigen::Vector3d& normal, double force,
                           double t0, double t1);

/// The map's judgement of a run: stable when the pressing force's peak-to-peak over the last
/// 0.5 s is below kSettledSwing, or at most kDecayRatio of that over the 0.5 s before (it still
/// decays, by at least 5 % in 0.5 s: a rate of 0.1/s) with the contact held there (the force
/// above zero throughout); a swing that holds or grows is a sustained oscillation, however
/// small, and one that loses the contact a limit cycle, however it decays. Both windows start 0.5 s
/// after the press, past its first transient (the press starts 20 % off its force).
constexpr double kSettledSwing = 1e-3;  // N
constexpr double kDecayRatio = 0.95;
struct MapWindows {
    double first_from = 0.5, first_to = 1.0, last_from = 1.0, last_to = 1.5;  // s
};

/// Where a map is pressed: the pose (the tool on the table), the desired force.
struct MapConfiguration {
    std::string name;                              ///< "press" (the study's), "reach"
    Eigen::Vector3d at = Eigen::Vector3d::Zero();  ///< the tool's x, y (z: on the table)
    double force = 10;                             ///< N
};
const std::vector<MapConfiguration>& mapConfigurations();

/// One cell of the stability map.
struct StabilityCell {
    std::string configuration = "press";
    double force = 10;        ///< F_d, N
    double stiffness = 0;     ///< the surface's k (Pa)
    double kfp = 0;           ///< Khatib's k_fp, 1/kg
    double kfi = 0, kvf = 0;  ///< Khatib's k_fi (1/(kg·s)) and k_vf (1/s), the defaults
    double kp = 0, kv = 0;    ///< the motion law's gains (1/s², 1/s)
    bool sampled = true;      ///< the 1 kHz servo (false: continuous)
    int delay = 0;            ///< servo ticks between the sample and its command
    bool ok = false;          ///< the run finished (no divergence, no bound)
    std::string error;
    double swing_first = 0;     ///< N, max − min of f_s over MapWindows' first window
    double force_swing = 0;     ///< N, max − min of f_s over the last window
    double force_mean = 0;      ///< N, its mean there
    bool contact_held = false;  ///< the pressing force above zero throughout the last window
    bool stable = false;        ///< measured (kSettledSwing)
    double k_e = 0, m = 0;      ///< the loop's contact stiffness (N/m) and mass along d (kg)
    double predicted = 0;       ///< spectral radius (sampled) or pole abscissa (continuous, 1/s)
    bool predicted_stable = false;
    /// Two candidate criteria, each a number against one threshold: √(k_e k_fp) T (Khatib's law:
    /// the mass cancels) and √(k_e (1 + m k_fp) / m) T (the contact's frequency in the loop).
    double criterion_gain = 0, criterion_frequency = 0;
};

/// One integrator run on the impact-and-slide motion.
struct ForceIntegratorRun {
    std::string integrator;
    double accuracy = 0, stiffness = 0;
    bool ok = false;
    std::string error;
    double energy_residual = 0;  ///< J, largest |ebal|
    long steps = 0, evaluations = 0;
    double wall = 0;  ///< s
};

struct ForceStudyOptions : study::Options {
    ForceStudyOptions() { out_dir = "out/force"; }
};

struct ForceStudyResult : study::Result {
    std::vector<ForceMetrics> runs;
    std::vector<StabilityCell> map;
    std::vector<ForceIntegratorRun> integrators;
    CornerMetrics corner;
    /// The same slide with fdir alone (faxes off): the face under the motion law.
    CornerMetrics corner_fdir;
    /// The flat tool on the tilted plane: free to turn (zero moment), and held by the motion law.
    DiscMetrics disc_free, disc_held;
    Eigen::Vector3d disc_moment_gains = Eigen::Vector3d::Zero();  ///< the free run's k_m·
};

/// The laws compared, in order; the map's stiffnesses and gains (quick: a subset).
const std::vector<std::string>& forceLaws();
std::vector<double> mapStiffnesses(bool quick);
std::vector<double> mapGains(bool quick);

/// What CPODES printed of its failures in `printed` (a run's stderr): each "[CPODES ERROR]"
/// block, to its blank line, is one; `first` the first one's text on a line. `rest`: the other
/// lines, as they were.
struct CpodesFailures {
    long count = 0;
    std::string first;
};
CpodesFailures cpodesFailures(const std::string& printed, std::string& rest);

/// A power of ten as its run names write it: "1e7".
std::string decadeName(double v);

/// Runs the study under options.out_dir, one progress line per run. Throws std::runtime_error
/// when output cannot be written or gnuplot fails.
ForceStudyResult runForceStudy(const ForceStudyOptions& options, std::ostream& progress);

/// The report's figures, tables and findings (ForceReport.cpp); returns the figures written.
std::vector<std::string> writeForceReport(const ForceStudyResult& r, const ForceStudyOptions& o);

}  // namespace osclab
