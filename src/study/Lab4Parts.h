#pragma once
// The Lab 4 study's parts shared by its two files (internal, not installed): the runs and their
// constants, the setup, and what the report (Lab4Report.cpp: tables and narrative) takes from
// the runs, metrics and figures (Lab4Study.cpp).

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "study/Lab4Study.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab::lab4 {

// The names both files use.
namespace fs = std::filesystem;
using Eigen::Vector3d;
using Eigen::Vector4d;
using report::Claims;
using report::fmt;
using report::pct;
using report::Report;
using report::Table;
using report::writeFile;

inline const Eigen::Vector3d kPointB(.9, -.2, -.1);
inline constexpr double kReachMm = 1, kReachRad = 0.01;  // "reached B": within these for good
inline const Eigen::Vector4d kQuatB(.5, .5, .5, .5);

// One run of the study: its script (relative to the scripts folder), where its gather file lands
// (relative to runs/), its label and the command typed.
struct RunSpec {
    std::string script, gather, label, command;
    bool feedforward = false;
};

// Experiment 1: the assignment's five, then osclab's feed-forward pair. Their order is their
// colour in every figure and 3-D view.
inline const std::vector<RunSpec>& exp1Runs() {
    static const std::vector<RunSpec> r = {
        {"exp1_ngoto.osc", "exp1_ngoto.csv", "ngoto", "ngoto"},
        {"exp1_goto.osc", "exp1_goto.csv", "goto", "goto"},
        {"exp1_ntrack.osc", "exp1_ntrack.csv", "ntrack", "ntrack"},
        {"exp1_track.osc", "exp1_track.csv", "track", "track"},
        {"exp1_xtrack.osc", "exp1_xtrack.csv", "xtrack", "xtrack"},
        {"feedforward/exp1_ntrack.osc", "feedforward/exp1_ntrack.csv", "ntrack + feed-forward",
         "ntrack", true},
        {"feedforward/exp1_track.osc", "feedforward/exp1_track.csv", "track + feed-forward",
         "track", true},
    };
    return r;
}
inline constexpr std::size_t kAssignmentControllers = 5;  // the first five of exp1Runs()

// Experiment 2 and the half-turn's variants.
inline const RunSpec kQuaternion{"exp2_quaternion.osc", "exp2_quaternion.csv", "quaternion",
                                 "track"};
inline const RunSpec kEuler{"exp2_euler.osc", "exp2_euler.csv", "euler", "track"};
inline const RunSpec kOtherSign{"half_turn/other_sign.osc", "half_turn/exp2_other_sign.csv",
                                "quaternion, the other sign typed", "track"};
inline const RunSpec kTieTyped{"half_turn/tie_typed.osc", "half_turn/exp2_quaternion.csv",
                               "quaternion, tie typed", "track"};

// A run's label with the mode it ran under when that is not the command typed (xtrack: jtrack).
inline std::string shownLabel(const Exp1Metrics& m) {
    return m.mode.empty() || m.mode == m.command ? m.controller
                                                 : m.controller + " (ran as " + m.mode + ")";
}

// ---- the study's setup and what the narrative takes from the rest ----

struct Lab4Setup {
    study::Dirs dirs;
    RobotModel model;
    MotionLimits limits;  // the scripts' (lab4/settings.osc: the shell's defaults)
    std::string integrator, accuracy;
    std::filesystem::path scripts;         // where the experiment scripts are
    std::vector<double> torque_limits;     // N m, per joint
    std::vector<std::string> controllers;  // loaded into every run (StudyOptions)
    bool replace = false;
};

/// Experiment 1's run labelled `label`, when it ran (null otherwise).
inline const Exp1Metrics* findExp1(const StudyResult& result, const std::string& label) {
    for (const Exp1Metrics& m : result.exp1)
        if (m.controller == label && m.ok) return &m;
    return nullptr;
}

/// Where a run's gather file is (under runs/, or runs/VARIANT/ for a variant's repeat).
std::filesystem::path gatherOf(const Lab4Setup& s, const RunSpec& spec,
                               const std::string& variant = "");
/// Experiment 1's colours, one per run of exp1Runs(), as in every figure and 3-D view.
const std::vector<std::string>& exp1Colors();
// ---- the tables (Lab4Report.cpp) ----
report::Table motionTable(const StudyResult& result);
report::Table trackingTable(const StudyResult& result);
report::Table energyTable(const StudyResult& result);
report::Table torqueTable(const StudyResult& result, const std::vector<double>& limits);
/// Experiment 2: the quaternion run against the Euler run.
report::Table table2(const StudyResult& result);
/// Experiment 2's two geodesics against the Euler run.
report::Table geodesicTable(const StudyResult& result);
/// Experiment 1 with ideal and with saturating actuators, side by side.
report::Table saturationTable(const StudyResult& result);
/// The report: every number from the runs, and recorded as a claim (Lab4Report.cpp).
void narrate(const Lab4Setup& s, StudyResult& result, const std::vector<report::Table>& exp1_tables,
             const report::Table& torques, const report::Table& saturation,
             const report::Table& t2);

}  // namespace osclab::lab4
