#pragma once
// The force-control study (docs/control.md): the kit PUMA approaches the table
// (data/scenes/table.yaml), presses with 10 N, slides 20 cm along a line holding the force and
// lifts off, under Khatib's unified law (dynamic), its non-dynamic counterpart and Hogan's
// impedance; the stability map of environment stiffness × force gain at the 1 kHz servo and
// continuous, against the closed-loop model's prediction (control/ForceStability.h); the
// integrators on the stiff impact-and-slide run, their energy residual as the accuracy; and the
// FR3 wiping a tilted plane with its null-space posture task. Analysed from the gather files.

#include <iosfwd>
#include <string>
#include <vector>

#include "session/Gather.h"
#include "study/Study.h"

namespace osclab {

/// One press-slide-lift run, from its gather file (every servo tick).
struct ForceMetrics {
    std::string arm, law;  ///< "puma" | "fr3"; "unified", "nonunified", "impedance"
    bool ok = false;
    std::string error;
    double t_contact = 0;    ///< s, the first row in the contact phase
    double impact_peak = 0;  ///< N, the largest pressing force within 0.3 s of contact
    double settle_time = 0;  ///< s after contact until |f_s − F_d| stays below 5 % of F_d
    double force_rms = 0, force_peak = 0;  ///< N, |f_s − F_d| over the slide
    double path_rms = 0, path_peak = 0;    ///< m, the tip's error along the surface, the slide
    double slide_length = 0;               ///< m, how far the contact point moved, the slide
    double friction_ratio = 0;             ///< mean |f_t| / f_n over the slide's middle third
    double lift = 0;                  ///< m, the tip's height above the contact point at the end
    double peak_energy_residual = 0;  ///< J, largest |ebal|
    double posture_rms = 0;           ///< rad, ‖q − q_p‖ over the slide (a redundant arm)
};

/// The metrics of a run's gather file: `force` the desired force (N), the slide between t0 and
/// t1 (s), `normal` the surface's outward normal. Throws std::runtime_error for a file too
/// short or without the contact columns.
ForceMetrics analyzeForceRun(const GatherFile& g, double force, double t0, double t1,
                             const Eigen::Vector3d& normal);

/// One cell of the stability map.
struct StabilityCell {
    double stiffness = 0;  ///< the surface's k (Pa)
    double kfp = 0;
    bool sampled = true;  ///< the 1 kHz servo (false: continuous)
    bool ok = false;      ///< the run finished (no divergence, no bound)
    std::string error;
    double force_swing = 0;  ///< N, max − min of f_s over the last 0.3 s (1.2–1.5 s)
    double force_mean = 0;   ///< N, its mean there
    /// measured: the run finished and the swing is below 5 % of F_d or below half the swing
    /// over 0.6–0.9 s (still decaying)
    bool stable = false;
    double k_e = 0, m = 0;  ///< the loop's contact stiffness (N/m) and mass (kg)
    double predicted = 0;   ///< spectral radius (sampled) or pole abscissa (continuous, 1/s)
    bool predicted_stable = false;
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
};

/// The laws compared, in order; the map's stiffnesses and gains (quick: a subset).
const std::vector<std::string>& forceLaws();
std::vector<double> mapStiffnesses(bool quick);
std::vector<double> mapGains(bool quick);

/// A power of ten as its run names write it: "1e7".
std::string decadeName(double v);

/// Runs the study under options.out_dir, one progress line per run. Throws std::runtime_error
/// when output cannot be written or gnuplot fails.
ForceStudyResult runForceStudy(const ForceStudyOptions& options, std::ostream& progress);

/// The report's figures, tables and findings (ForceReport.cpp); returns the figures written.
std::vector<std::string> writeForceReport(const ForceStudyResult& r, const ForceStudyOptions& o);

}  // namespace osclab
