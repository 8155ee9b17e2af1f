#pragma once
// The integrator study: every integrator at accuracies from 1e-2 to 1e-10 on two scenarios of
// the kit PUMA, measured against a reference solution that two different integrators confirm.
//   (a) float: the arm falls from a non-equilibrium pose for 5 s, friction off, no servo;
//   (b) track: the Lab 4 experiment-1 track motion (data/experiments/exp1_track.osc) under a
//       1 kHz zero-order-hold servo, to the end of the spline.
// Measured per run: final-state error, peak energy drift (a) or energy-balance residual (b),
// steps, derivative evaluations, error-test failures, wall time. Written under out_dir:
// work-precision diagrams (PNG, SVG), tables (CSV, Markdown) and a report (Markdown, HTML).

#include <iosfwd>
#include <string>
#include <vector>

#include "study/Study.h"

namespace osclab {

struct IntegratorRun {
    std::string scenario;  ///< "float" or "track"
    std::string integrator;
    double accuracy = 0;
    bool ok = false;
    std::string error;   ///< why it stopped: the integrator's failure or the wall-time cap
    double reached = 0;  ///< simulated time reached, s
    /// max over joints of |q − q_ref| (rad) and |q̇ − q̇_ref| (rad/s) at the end
    double final_error = 0;
    double peak_error = 0;  ///< the same, largest over the samples along the run
    /// peak over samples of |E − E₀ − W − W_f|, J (for float W = W_f = 0: the energy drift)
    double energy_residual = 0;
    long steps = 0, evaluations = 0, error_test_failures = 0;
    double wall = 0;         ///< s
    int printed_errors = 0;  ///< error messages the integrator printed (CPodes), captured
};

struct IntegratorReference {
    std::string scenario;
    std::string integrator, check_integrator;  ///< the reference and the one confirming it
    double accuracy = 0, check_accuracy = 0;
    double disagreement = 0;  ///< largest state difference along the run: every error's resolution
    bool confirmed = false;   ///< disagreement ≤ kReferenceTolerance
};

/// quick: three accuracies (1e-3, 1e-6, 1e-9) and a 2 s wall-time cap per run. The study runs
/// every integrator at every accuracy: integrator and accuracy must be left empty.
struct IntegratorStudyOptions : study::Options {
    IntegratorStudyOptions() { out_dir = "out/integrators"; }
    std::vector<std::string> integrators;  ///< empty: all of integratorNames()
    double cap_seconds = 10;               ///< wall-time cap per run (quick: 2)
};

/// complete: every reference confirmed.
struct IntegratorStudyResult : study::Result {
    std::vector<IntegratorReference> references;
    std::vector<IntegratorRun> runs;
    /// Per scenario and error level: the cheapest run (by wall time) reaching it.
    struct Best {
        std::string scenario;
        double level = 0;  ///< final-state error ≤ level
        std::string integrator;
        double accuracy = 0, wall = 0;
        long evaluations = 0;
    };
    std::vector<Best> best;
};

constexpr double kReferenceTolerance = 1e-8;

/// The accuracies studied: 1e-2 ... 1e-10 (quick: 1e-3, 1e-6, 1e-9).
std::vector<double> studiedAccuracies(bool quick);

/// Runs the study; one progress line per run on `progress`. Throws std::invalid_argument for an
/// unknown integrator name, std::runtime_error when output cannot be written, gnuplot fails, or
/// the reference integrators fail.
IntegratorStudyResult runIntegratorStudy(const IntegratorStudyOptions& options,
                                         std::ostream& progress);

}  // namespace osclab
