#pragma once
// The robustness study's parts shared by its two files (internal, not installed): the sweeps,
// the grid, the study's state, and what the report (RobustnessReport.cpp: tables and narrative)
// takes from the runs and figures (RobustnessStudy.cpp).

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "study/RobustnessStudy.h"
#include "study/Study.h"

namespace osclab::robustness {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SweepDef {
    const char* name;
    const char* arm;
    const char* title;
    const char* controller;
    const char* model_file;  // in data/models; empty: the default (the kit PUMA)
    const char* script;      // data/experiments/robustness/SCRIPT.osc
    const char* setting;     // a shell line before the case's lines (osclab's options), or ""
    const char* label;       // in figures and tables
};
// The assignment's track and ntrack at equal gain numbers; ntrack at track's closed-loop
// stiffness (its F scaled by the model's Λ at the start: track's kp is an acceleration gain,
// its stiffness kp·Λ); track with osclab's feed-forward; and track on the FR3.
inline const SweepDef kSweeps[] = {
    {"puma_track", "puma", "kit PUMA 560", "track", "", "puma_track", "", "PUMA track"},
    {"puma_ntrack", "puma", "kit PUMA 560", "ntrack", "", "puma_ntrack", "", "PUMA ntrack"},
    {"puma_ntrack_lambda", "puma", "kit PUMA 560", "ntrack at matched stiffness", "", "puma_ntrack",
     "nstiffness lambda", "PUMA ntrack, stiffness kp Lambda"},
    {"puma_track_ff", "puma", "kit PUMA 560", "track with feed-forward", "", "puma_track",
     "feedforward on", "PUMA track + feed-forward"},
    {"fr3_track", "fr3", "Franka FR3", "track", "fr3.yaml", "fr3_track", "", "FR3 track"},
};

// The grid: the lab's gains and two stiffer sets (kv = 2√kp, critical damping), error sizes,
// payloads, and samples of the link errors per grid point.
struct Grid {
    std::vector<double> kp, eps, payload;
    int samples = 1;
    /// Every case's integrator and accuracy: Dormand-Prince 5(4) on osclab's own dynamics, the
    /// fast path (the study's arms run without friction, stops or contact).
    std::string integrator = "dopri5";
    double accuracy = 1e-6;
    bool keep_gather = false;  // the quick study keeps every case's gather file (to rerun)
};

struct Study {
    RobustnessStudyOptions o;
    study::Dirs dirs;
    Grid g;
    RobustnessStudyResult r;
    std::map<std::string, std::string> tables;  // sweep name -> table text
    // The sweeps: kSweeps, then a controller of one's own (--controller NAME from a plugin,
    // --controllers LIB) on the PUMA's track, its texts kept here (a SweepDef points into them).
    std::vector<SweepDef> sweeps;
    std::string user_name, user_title, user_script, user_label;
};

/// The study's sweeps: kSweeps, and the user's controller's when o.controller is set (its
/// script written under the output folder). Throws std::invalid_argument for a bad name.
void defineSweeps(Study& s);

// The units of a sweep's gains. track's kp is an acceleration gain (1/s^2: Λ turns its F into a
// force); the assignment's ntrack applies F as a force, so the same number is a stiffness (N/m
// along the position, N m/rad about the orientation); under `nstiffness lambda` ntrack's F is
// scaled by Λ_A and kp is an acceleration gain again.
struct GainUnits {
    const char* kp;
    const char* kv;
};

/// The cell of `sweep` at (kp, eps, payload), or null.
const RobustnessCell* cell(const Study& s, const std::string& sweep, double kp, double eps,
                           double payload);
/// Its median RMS error (m; NaN without the cell).
double median(const Study& s, const std::string& sweep, double kp, double eps, double payload);
std::string kpName(double kp);  ///< "kp 400"
/// The gains' units of `sweep`: ntrack's are N/m and N s/m, track's 1/s^2 and 1/s.
GainUnits gainUnits(const std::string& sweep);
/// "kp 400 1/s^2, kv 40 1/s"
std::string gainsTitle(double kp, const std::string& sweep);
/// The tables and the report, every number a claim (RobustnessReport.cpp).
void writeReport(Study& s);

}  // namespace osclab::robustness
