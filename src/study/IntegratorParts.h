#pragma once
// The integrator study's parts shared by its two files (internal, not installed): the scenarios,
// the setup, the trajectories, and what the report (IntegratorReport.cpp: tables, narrative and
// 3-D views) takes from the runs and figures (IntegratorStudy.cpp).

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "session/Session.h"
#include "study/IntegratorStudy.h"
#include "study/Report.h"
#include "study/Study.h"
#include "view/ViewerPage.h"

namespace osclab {
class Simulation;
}

namespace osclab::integrators {

inline constexpr double kReferenceAccuracy = 1e-13;

struct Scenario {
    std::string name;
    std::string title;
    // The run's setup after the integrator: through the Session API, or (the Lab 4 motion)
    // the lab's script, whose setup (the lines before its first startgather) makes the run.
    std::function<void(Session&)> setup;
    std::string script;
    double hold_after = 0;  // s simulated after the desired motion ends
    double duration = 0;    // s simulated when there is no desired motion
    double sample = 0;      // s between energy samples (the integrator stops there)
    const char* energy_label;
    std::string check_integrator;  // confirms the reference (rkm at kReferenceAccuracy)
    double check_accuracy = 0;
};
std::vector<Scenario> scenarios();  ///< (a) float, (b) track

// The states (q, q̇) at every energy sample and their times, the last one final.
struct Trajectory {
    std::vector<double> t;
    std::vector<Eigen::VectorXd> x;
};
/// The final state (q, q̇) of a simulation.
Eigen::VectorXd finalState(const Simulation& sim);
std::string accuracyText(double a);  ///< "1e-06"
std::string sci(double v);           ///< "%.2e"

struct IntegratorSetup {
    study::Dirs dirs;
    RobotModel model;
    std::vector<Scenario> scenarios;
    std::vector<std::string> names;  // the integrators studied
    std::vector<double> accuracies;
    double cap = 0;
};

struct IntegratorTables {
    report::Table runs, refs, best;
};
IntegratorTables tabulate(const IntegratorStudyResult& result);
/// One run of `integrator` at `accuracy` on the scenario (under the wall-time cap `cap`), its
/// errors against `reference` when given, its samples into `samples` when given.
IntegratorRun runOne(const RobotModel& model, const Scenario& sc, const std::string& integrator,
                     double accuracy, double cap, const Trajectory* reference, Trajectory* samples);
/// The scenario's reference resolution: how far its two references disagree.
double resolutionOf(const IntegratorStudyResult& result, const std::string& scenario);
/// The motion in 3-D with the references and the run that strays furthest from them.
std::vector<view::View> integratorViews(const IntegratorSetup& s,
                                        const std::map<std::string, Trajectory>& reference,
                                        const IntegratorStudyResult& result);
/// The report: every number from the runs, and a claim (claims.json).
void narrate(const IntegratorSetup& s, const IntegratorTables& t,
             const std::vector<view::View>& views, IntegratorStudyResult& result);

}  // namespace osclab::integrators
