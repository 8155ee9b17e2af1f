#pragma once
// The robustness study: how much model error operational-space control survives. The controller
// computes Λ, μ, p and J̄ from the model while the plant carries an unmodelled payload at the tool
// (0–5 kg) and link mass and centre-of-mass errors of up to ±eps (seeded draws, eps up to 30 %),
// under track and ntrack on the kit PUMA and track on the Franka FR3, each at the lab's gains and
// two stiffer sets (kv = 2√kp). Built on sweeps (src/sweep/): one spec per arm and controller,
// written under DIR/specs/ so that the full study can be submitted to a cluster as it is, and
// every case a row of DIR/sweeps/NAME/table.csv. The track and ntrack specs share their grid,
// seed and draws, so case k of one is case k of the other under the other controller: the
// comparison is paired. It answers: how the tracking error grows with the payload and the link
// errors, which gains keep it small, whether and where track stops beating ntrack, and why
// (the statics of an unmodelled weight under each law).
#include <iosfwd>
#include <string>
#include <vector>

#include "study/Study.h"

namespace osclab {

/// One arm under one controller: a sweep of the study.
struct RobustnessSweep {
    std::string name;        ///< puma_track, puma_ntrack, fr3_track
    std::string arm, title;  ///< puma, "kit PUMA 560"
    std::string controller;  ///< track, ntrack
    std::string spec_path, table_path;
    long cases = 0, failed = 0;
    double cpu_seconds = 0;  ///< the cases' wall times summed (their ID.wall files)
};

/// The cases of one grid point (kp, eps, payload) of one sweep: the samples of the link errors.
struct RobustnessCell {
    std::string sweep;
    double kp = 0, eps = 0, payload = 0;
    int cases = 0, failed = 0;
    /// RMS ‖p − p_d‖ over the run (m): median and the 10th and 90th percentiles over the samples.
    double median = 0, p10 = 0, p90 = 0;
    double median_final = 0;  ///< m, ‖p − p_d‖ at the end
    double reached = 0;       ///< fraction of samples within 1 mm of the goal for good
    double peak_torque = 0;   ///< largest |Γ_i| / limit_i over the samples
};

/// The q-quantile (0 ≤ q ≤ 1) by linear interpolation between order statistics (R's type 7).
/// Throws std::invalid_argument for no values.
double quantile(std::vector<double> values, double q);

/// The cells of a sweep's table (CSV text, as `osclab sweep` writes it), in the table's order
/// of first appearance. Pure. Throws std::runtime_error when a column is missing.
std::vector<RobustnessCell> summarizeSweep(const std::string& table_csv, const std::string& sweep);

/// Two sweeps of one grid compared case by case (the same grid point and the same draws), the
/// first ("track") against the second ("ntrack").
struct PairedComparison {
    long pairs = 0;         ///< cases both ran
    long track_better = 0;  ///< cases where the first's RMS error is the smaller
    /// The smallest ratio second RMS / first RMS over the cases, and its case's grid point.
    double min_ratio = 0, at_kp = 0, at_eps = 0, at_payload = 0;
    double median_ratio = 0, max_ratio = 0;
};
/// Pure. Throws std::runtime_error when the tables are not of one grid (the case ids and grid
/// values differ).
PairedComparison comparePaired(const std::string& track_csv, const std::string& ntrack_csv);

/// Where a ratio curve r(x) (x increasing) first falls through 1, by linear interpolation
/// between the points that bracket it; NaN when it never does.
double crossing(const std::vector<double>& x, const std::vector<double>& ratio);

/// The statics of an unmodelled weight m g at the tool frame's origin (where `payload M` puts
/// it), at the goal B on the PUMA (the model without errors). At the operational point it is the
/// wrench w = [m g; r × m g] (r from the operational point to the load), which the plant's
/// gravity torque adds as −Jᵀw. At rest, Γ = Jᵀ(Λ F + p) with F = −kp e balances it when
/// Λ F = −w: e = Λ⁻¹ w / kp; Γ = JᵀF + G balances it when F = −w: e = w / kp. ‖e_p‖ for
/// m = 1 kg and kp = 1 s⁻² (m); a case's is m / kp times this.
struct PayloadStatics {
    bool ok = false;
    std::string error;
    double track = 0, ntrack = 0;
    /// ntrack at matched stiffness (`nstiffness lambda`): its F scaled by Λ at the start A, so
    /// it balances the load when Λ_A F = −w: e = Λ_A⁻¹ w / kp.
    double ntrack_lambda = 0;
};
PayloadStatics payloadStatics();

/// quick: 108 cases instead of 6336 (see the .cpp), accuracy 1e-5. The sweeps set their own
/// integrator: integrator and accuracy must be left empty.
struct RobustnessStudyOptions : study::Options {
    RobustnessStudyOptions() { out_dir = "out/robustness"; }
    int jobs = 0;             ///< cases at a time (threads); 0: one per core
    bool specs_only = false;  ///< write the specs (and say how to submit them), run nothing
    /// A controller of one's own beside the built-ins: the plugin library (`--controllers`) and
    /// its command (`--controller NAME`, taking a pose as track does), run on the PUMA's track
    /// sweep as `puma_NAME`; empty: none.
    std::string controllers, controller;
};

/// complete: no case failed.
struct RobustnessStudyResult : study::Result {
    std::vector<RobustnessSweep> sweeps;
    std::vector<RobustnessCell> cells;
    PairedComparison paired;  ///< PUMA track against PUMA ntrack (equal gain numbers)
    /// PUMA track against ntrack at matched stiffness (its F scaled by Λ at the start)
    PairedComparison paired_lambda;
    /// PUMA track with feed-forward against track without (track_better: with it is better)
    PairedComparison paired_ff;
    PayloadStatics statics;
    long full_cases = 0;  ///< the cases of the full study (what --quick reduces)
};

/// Writes the specs, runs every sweep (resuming: rows already in DIR are kept, so a study whose
/// sweeps ran on a cluster into DIR only analyses), and writes figures, tables and the report.
/// Progress on `progress`. Throws std::runtime_error when output cannot be written or gnuplot
/// fails; failed cases are rows with their error, counted in the report.
RobustnessStudyResult runRobustnessStudy(const RobustnessStudyOptions& options,
                                         std::ostream& progress);

}  // namespace osclab
