#pragma once
// The redundancy study's parts shared by its two files (internal, not installed): the arms and
// the variants, the setup, and what the report (RedundancyReport.cpp: tables and narrative)
// takes from the runs and figures (RedundancyStudy.cpp).

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "control/TaskSpace.h"
#include "study/RedundancyStudy.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab::redundancy {

inline const char* kControllers[] = {"track", "goto"};

// A variant: its null-space settings and the run it is compared with.
struct Variant {
    std::string name, title, compare_with;
    double servo_hz = 0;  // 0: the controller evaluated continuously
    NullSpacePolicy null = NullSpacePolicy::Dynamic;
    bool posture = true;                 // off: damping only in the null space
    std::vector<std::string> hierarchy;  // the task hierarchy's levels (empty: the pose task)
};
/// The null-space variants of each controller, and the hierarchy runs (track).
const std::vector<Variant>& variants();
const std::vector<Variant>& hierarchies();
/// The variant named `name` among both.
const Variant& variantNamed(const std::string& name);

struct Arm {
    std::string name, title, model_file;
    // The hierarchy's posture (deg): the configuration at A (after the script's setx) moved 40°
    // along its self-motion direction, then 15° on joint 2. The pose leaves the posture level one
    // dimension, so only part of it can be reached.
    std::string hierarchy_posture;
};
const std::vector<Arm>& arms();  ///< the FR3 and the iiwa

struct RedundancySetup {
    study::Dirs dirs;
    std::map<std::string, RobotModel> models;  // by arm
    std::string integrator;
    std::string accuracy;  // as typed to the shell
};

/// Where a run's gather file is: runs/VARIANT/ARM_CONTROLLER.csv.
std::filesystem::path gatherPath(const RedundancySetup& s, const std::string& arm,
                                 const std::string& controller, const std::string& variant);

/// One arm's tables by theme (task, joints, energy), and the report (RedundancyReport.cpp).
std::vector<std::pair<std::string, report::Table>> tables(const RedundancyStudyResult& r,
                                                          const std::string& arm);
void narrate(const RedundancySetup& s, RedundancyStudyResult& result);

}  // namespace osclab::redundancy
