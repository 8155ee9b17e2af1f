// The redundancy study, reduced (--quick): every run completes; the answers the report gives hold
// in the numbers (dynamic consistency to integration error and not under the kinematic
// projector, the self-motion stopped by the posture task and not without null-space control,
// the hierarchy's upper levels untouched); the metrics recomputed from the gather files by
// separate code; and the figures, tables, report and its 3-D views complete.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include "model/Kinematics.h"
#include "model/ModelFile.h"
#include "shell/RunScript.h"
#include "study/RedundancyStudy.h"
#include "support/Browser.h"
#include "support/Claims.h"
#include "support/Reruns.h"
#include "support/StudyChecks.h"

// A namespace of its own: the five study tests are compiled as one unity batch.
namespace osclab::redundancy_study_tests {
namespace {

namespace fs = std::filesystem;
using testing::expectValidPlots;
using testing::inlineSvgCount;
using testing::readText;

const RedundancyStudyResult& study() {
    static const RedundancyStudyResult r = [] {
        RedundancyStudyOptions o;
        o.out_dir =
            (fs::path(::testing::TempDir()) / ("redundancy_" + std::to_string(getpid()))).string();
        o.quick = true;
        std::ostringstream progress;
        RedundancyStudyResult res = runRedundancyStudy(o, progress);
        EXPECT_NE(progress.str().find("[34/34] iiwa track h2_kinematic"), std::string::npos)
            << progress.str();
        return res;
    }();
    return r;
}

fs::path outDir() { return fs::path(study().report_md).parent_path(); }

const RedundancyMetrics& get(const std::string& arm, const std::string& controller,
                             const std::string& variant) {
    for (const RedundancyMetrics& m : study().runs)
        if (m.arm == arm && m.controller == controller && m.variant == variant) return m;
    throw std::runtime_error("no run " + arm + " " + controller + " " + variant);
}

TEST(RedundancyStudy, EveryRunCompletes) {
    ASSERT_EQ(study().runs.size(), 34u);
    for (const RedundancyMetrics& m : study().runs)
        EXPECT_TRUE(m.ok) << m.arm << " " << m.controller << " " << m.variant << ": " << m.error;
}

// Dynamic consistency: with the posture torque acting (it moves the elbow), the tip's path is the
// one without null-space torque to integration error (accuracy 1e-8 here); the kinematic
// projector moves it a hundred times more at least; a 1 kHz servo's hold lies in between.
TEST(RedundancyStudy, ThePostureTorqueLeavesTheTaskAloneOnlyWhenConsistent) {
    for (const std::string arm : {"fr3", "iiwa"}) {
        for (const std::string c : {"track", "goto"}) {
            const RedundancyMetrics &p = get(arm, c, "posture"), &k = get(arm, c, "kinematic"),
                                    &d = get(arm, c, "damping"), &p1 = get(arm, c, "posture_1khz");
            EXPECT_GT(p.peak_null_torque, 0.5) << arm << " " << c;
            EXPECT_GT(p.elbow_difference, 0.01) << arm << " " << c << ": the elbow moved (m)";
            EXPECT_LT(p.task_difference, 1e-7) << arm << " " << c;
            EXPECT_LT(p.orientation_difference, 1e-6) << arm << " " << c;
            EXPECT_LT(d.task_difference, 1e-7) << arm << " " << c;
            EXPECT_GT(k.task_difference, 100 * p.task_difference) << arm << " " << c;
            EXPECT_GT(k.task_difference, 1e-5) << arm << " " << c;
            EXPECT_GT(p1.task_difference, p.task_difference) << arm << " " << c;
        }
    }
}

// Self-motion: without null-space torque the arm keeps moving in its null space; the posture
// task and damping alone both stop it.
TEST(RedundancyStudy, ThePostureTaskStopsTheSelfMotion) {
    for (const std::string arm : {"fr3", "iiwa"}) {
        for (const std::string c : {"track", "goto"}) {
            const RedundancyMetrics &n = get(arm, c, "none"), &p = get(arm, c, "posture"),
                                    &d = get(arm, c, "damping");
            EXPECT_GT(n.final_self_motion, 0.5) << arm << " " << c << " (rad/s)";
            EXPECT_LT(p.final_self_motion, 1e-2) << arm << " " << c;
            EXPECT_LT(d.final_self_motion, 1e-3) << arm << " " << c;
            EXPECT_GT(n.final_posture_error, p.final_posture_error) << arm << " " << c;
            EXPECT_EQ(n.null_energy_in, 0.0);
            EXPECT_GT(p.null_energy_in - p.null_energy_out, 0.0) << "the posture torque did work";
        }
    }
}

// The hierarchy: the posture level (partly achievable) leaves position and orientation alone, the
// orientation level leaves the position alone, and neither under the kinematic projectors.
TEST(RedundancyStudy, AHierarchysLowerLevelsLeaveTheUpperOnesAlone) {
    for (const std::string arm : {"fr3", "iiwa"}) {
        const RedundancyMetrics &h3 = get(arm, "track", "h3"), &h2 = get(arm, "track", "h2"),
                                &h3k = get(arm, "track", "h3_kinematic"),
                                &h2k = get(arm, "track", "h2_kinematic");
        EXPECT_LT(h3.task_difference, 1e-7) << arm;
        EXPECT_LT(h3.orientation_difference, 1e-6) << arm;
        EXPECT_LT(h2.task_difference, 1e-7) << arm;
        EXPECT_GT(h3k.task_difference, 100 * h3.task_difference) << arm;
        EXPECT_GT(h2k.task_difference, 100 * h2.task_difference) << arm;
        EXPECT_GT(h3.elbow_difference, 0.01) << arm << ": the posture level moved the elbow";
        // partly achievable: closer to the posture than without the level, but not at it
        EXPECT_LT(h3.final_hierarchy_posture_distance, h2.final_hierarchy_posture_distance) << arm;
        EXPECT_GT(h3.final_hierarchy_posture_distance, 0.1) << arm;
    }
}

// ---- every number of the report, recomputed from the gather files by the test's own code ----

const testing::Csv& csvOf(const std::string& arm, const std::string& controller,
                          const std::string& variant) {
    static std::map<std::string, std::unique_ptr<testing::Csv>> cache;
    const fs::path f = outDir() / "runs" / variant / (arm + "_" + controller + ".csv");
    auto& c = cache[f.string()];
    if (!c) c = std::make_unique<testing::Csv>(f);
    return *c;
}

Eigen::VectorXd qAt(const testing::Csv& g, std::size_t i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = g["q" + std::to_string(j + 1)][i];
    return q;
}

// The angle between two rotations (w x y z), keeping small angles' digits: 2 atan2 of the half
// angle's sine and cosine.
double angle(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
    const Eigen::Vector4d u = a.normalized(), v = b.normalized();
    const double c = u.dot(v);
    return 2 * std::atan2((u - c * v).norm(), std::abs(c));
}
Eigen::Vector4d quatAt(const testing::Csv& g, const char* prefix, std::size_t i) {
    const std::string p = prefix;
    return {g[p + "w"][i], g[p + "x"][i], g[p + "y"][i], g[p + "z"][i]};
}

// What each variant is compared with (the study's pairs, docs/control.md "The redundancy study").
std::string comparedWith(const std::string& v) {
    static const std::map<std::string, std::string> pairs = {{"posture", "none"},
                                                             {"damping", "none"},
                                                             {"none", "posture"},
                                                             {"kinematic", "none"},
                                                             {"posture_1khz", "none_1khz"},
                                                             {"none_1khz", "posture_1khz"},
                                                             {"h3", "h2"},
                                                             {"h2", "h1"},
                                                             {"h1", "h3"},
                                                             {"h3_kinematic", "h2_kinematic"},
                                                             {"h2_kinematic", "h1"}};
    return pairs.at(v);
}

const RobotModel& modelOf(const std::string& arm) {
    static const RobotModel fr3 = loadModelFile(dataDirectory() + "/models/fr3.yaml"),
                            iiwa = loadModelFile(dataDirectory() + "/models/iiwa14.yaml");
    return arm == "fr3" ? fr3 : iiwa;
}

double redundancyMetric(const std::string& arm, const std::string& c, const std::string& v,
                        const std::string& what) {
    const testing::Csv& g = csvOf(arm, c, v);
    const std::size_t n = g.rows();
    if (what == "task_difference" || what == "orientation_difference" ||
        what == "elbow_difference" || what == "final_elbow_difference") {
        const testing::Csv& h = csvOf(arm, c, comparedWith(v));
        double d = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (what == "task_difference")
                d = std::max(d, std::hypot(g["x"][i] - h["x"][i], g["y"][i] - h["y"][i],
                                           g["z"][i] - h["z"][i]));
            if (what == "orientation_difference")
                d = std::max(d, angle(quatAt(g, "q", i), quatAt(h, "q", i)));
            if (what == "elbow_difference" || (what == "final_elbow_difference" && i + 1 == n)) {
                const Eigen::Vector3d a =
                    computeChainPoses(modelOf(arm), qAt(g, i)).link[3].translation();
                const Eigen::Vector3d b =
                    computeChainPoses(modelOf(arm), qAt(h, i)).link[3].translation();
                d = std::max(d, (a - b).norm());
            }
        }
        return d;
    }
    double v_ = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double dt = i + 1 < n ? g["t"][i + 1] - g["t"][i] : 0;
        double dq = 0;
        for (int j = 1; j <= 7; ++j) dq += std::pow(g["dq" + std::to_string(j)][i], 2);
        if (what == "peak_null_torque") v_ = std::max(v_, g["null_tau"][i]);
        if (what == "peak_self_motion") v_ = std::max(v_, g["self_motion"][i]);
        if (what == "joint_path_length") v_ += std::sqrt(dq) * dt;
        if (what == "null_energy_in") v_ += std::max(0.0, g["null_power"][i]) * dt;
        if (what == "null_energy_out_magnitude") v_ -= std::min(0.0, g["null_power"][i]) * dt;
        if (what == "null_energy_net") v_ += g["null_power"][i] * dt;
        if (what == "rms_orientation_error")
            v_ +=
                std::pow(angle(quatAt(g, "q", i), quatAt(g, "qd", i)), 2) / static_cast<double>(n);
    }
    if (what == "rms_orientation_error") v_ = std::sqrt(v_);
    if (what == "final_self_motion") v_ = g["self_motion"][n - 1];
    if (what == "final_joint_travel") v_ = (qAt(g, n - 1) - qAt(g, 0)).norm();
    if (what == "actuator_work") v_ = g["work"][n - 1] - g["work"][0];
    if (what == "start_posture_error") v_ = g["posture_err"][0];
    if (what == "final_hierarchy_posture_distance") {
        const std::vector<double> qp =
            testing::sidecarOf(outDir() / "runs" / "h3" / (arm + "_track.csv"))["posture"];
        v_ = (qAt(g, n - 1) - Eigen::Map<const Eigen::VectorXd>(qp.data(), 7)).norm();
    }
    return v_;
}

TEST(RedundancyStudy, EveryClaimOfTheReportIsRecomputedFromTheRuns) {
    testing::checkClaims(
        outDir(),
        {{"red\\.(fr3|iiwa)\\.(track|goto)\\.(\\w+)\\.(\\w+)",
          [](const std::smatch& m) { return redundancyMetric(m[1], m[2], m[3], m[4]); }, 1e-9}},
        {"KUKA iiwa 14", "7-joint", "experiment-1", "Lab 4's"});
}

TEST(RedundancyStudy, EveryRunIsRerunByteForByteFromItsSidecar) {
    EXPECT_EQ(testing::expectEveryRunReruns(outDir() / "runs"), 34);
}

// The study builds its runs with the Session API; the scripts of data/experiments/redundancy run
// the same lines from the shell, after the variant's, and give the same gather files byte for
// byte: every motion under the posture variant, and the hierarchy with its posture (h3).
TEST(RedundancyStudy, TheScriptsGiveTheApisGatherFiles) {
    const fs::path scripts = fs::path(dataDirectory()) / "experiments" / "redundancy";
    struct Run {
        std::string arm, controller, variant;
        std::vector<std::string> lines;  // the variant's, as typed
    };
    std::vector<Run> runs;
    for (const char* arm : {"fr3", "iiwa"})
        for (const char* controller : {"track", "goto"})
            runs.push_back({arm, controller, "posture", {"servo continuous", "null dynamic"}});
    runs.push_back(
        {"fr3",
         "track",
         "h3",
         {"servo continuous", "null dynamic", "task hierarchy position orientation posture",
          "posture 33.4 -12.1 -6.6 -116.0 -4.0 87.3 72.5"}});
    runs.push_back({"iiwa", "goto", "none_1khz", {"servo 1000", "null none"}});
    const fs::path dir = outDir().parent_path() / (outDir().filename().string() + "_scripts");
    for (const Run& run : runs) {
        const RobotModel model = loadModelFile(dataDirectory() + "/models/" +
                                               (run.arm == "fr3" ? "fr3.yaml" : "iiwa14.yaml"));
        RunOptions opt;
        opt.out_dir = (dir / run.variant).string();
        opt.settings = {"integrator rkm 1e-08"};  // the quick study's
        opt.settings.insert(opt.settings.end(), run.lines.begin(), run.lines.end());
        const std::string name = run.arm + "_" + run.controller;
        const RunOutcome r = runScript(model, (scripts / (name + ".osc")).string(), opt);
        EXPECT_TRUE(r.ok()) << name << " " << run.variant << ": " << r.describe();
        const std::string shell = readText(dir / run.variant / (name + ".csv")),
                          api = readText(outDir() / "runs" / run.variant / (name + ".csv"));
        EXPECT_GT(shell.size(), 100000u) << name;
        EXPECT_TRUE(shell == api) << name << " " << run.variant
                                  << ": the script's gather file differs from the study's";
    }
}

// What the posture task adds to damping, from the runs: both stop the self-motion (the elbow's
// drift from the run without null-space torque is the task's own, the same for both), and the
// posture task decides where the arm settles.
TEST(RedundancyStudy, ThePostureTaskDecidesWhereTheArmSettlesNotThatItSettles) {
    for (const std::string arm : {"fr3", "iiwa"}) {
        for (const std::string c : {"track", "goto"}) {
            const RedundancyMetrics &p = get(arm, c, "posture"), &d = get(arm, c, "damping");
            EXPECT_NEAR(p.elbow_difference, d.elbow_difference, 0.05 * p.elbow_difference)
                << arm << " " << c;
            EXPECT_GT(d.final_elbow_difference, 0.01) << arm << " " << c;
            EXPECT_GE(p.joint_path_length, p.final_joint_travel) << arm << " " << c;
        }
    }
}

// The energy of the null-space torque and the elbow difference, from the CSV by separate code.
TEST(RedundancyStudy, MetricsRecomputedFromTheGatherFiles) {
    const GatherFile g((outDir() / "runs" / "posture" / "fr3_track.csv").string());
    const GatherFile none((outDir() / "runs" / "none" / "fr3_track.csv").string());
    double in = 0, out = 0, elbow = 0, tip = 0;
    const RobotModel model = loadModelFile(dataDirectory() + "/models/fr3.yaml");
    for (std::size_t i = 0; i < g.size(); ++i) {
        const double dt = i + 1 < g.size() ? g[i + 1].t - g[i].t : 0.0;
        (g[i].null_power > 0 ? in : out) += g[i].null_power * dt;
        const ChainPoses a = computeChainPoses(model, g[i].q),
                         b = computeChainPoses(model, none[i].q);
        elbow = std::max(elbow, (a.link[3].translation() - b.link[3].translation()).norm());
        tip = std::max(tip, (g[i].p - none[i].p).norm());
    }
    const RedundancyMetrics& m = get("fr3", "track", "posture");
    EXPECT_NEAR(m.null_energy_in, in, 1e-9 * std::abs(in) + 1e-15);
    EXPECT_NEAR(m.null_energy_out, out, 1e-9 * std::abs(out) + 1e-15);
    EXPECT_NEAR(m.elbow_difference, elbow, 1e-12);
    EXPECT_NEAR(m.task_difference, tip, 1e-15);
    EXPECT_NE(readText(outDir() / "table_fr3_task.csv").find("track,posture task (dynamic N)"),
              std::string::npos);
}

TEST(RedundancyStudy, PlotsAreValidAndTheReportIsComplete) {
    EXPECT_EQ(study().plots.size(), 12u);  // 6 figures × PNG and SVG
    expectValidPlots(study().plots);
    EXPECT_EQ(inlineSvgCount(readText(study().report_html)), 6u);
    const std::string md = readText(study().report_md);
    for (const char* h : {"## Franka FR3", "## KUKA iiwa 14", "**Dynamic consistency.**",
                          "**Self-motion, and what the posture task adds to damping.**",
                          "**Energy.**", "**Hierarchy.**", "## Franka FR3: every run, the joints",
                          "| parameter | value | source |",
                          "| servo sampled (zero-order hold) | off (26 runs); on (8 runs) |",
                          "| joint path, integral of |dq/dt| (rad) |"})
        EXPECT_NE(md.find(h), std::string::npos) << h;
    EXPECT_EQ(md.find("not every"), std::string::npos);
    EXPECT_EQ(md.find("nan"), std::string::npos);
}

// The report's 3-D views, drawn by a real browser with the frame at t = 1 s pinned.
TEST(RedundancyStudy, ReportViewsDrawInABrowser) {
    testing::expectReportViewsDrawn(study().report_md, study().report_html, "in 3-D:", 4);
}

}  // namespace
}  // namespace osclab::redundancy_study_tests
