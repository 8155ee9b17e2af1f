// The singularity study, reduced (--quick): the motions really reach the singular regions, each
// policy does what it says, the claims the report makes hold in the numbers, the metrics
// recomputed from the gather files by separate code, and the figures and report complete.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "model/ModelFile.h"
#include "shell/RunScript.h"
#include "study/SingularityStudy.h"
#include "support/Browser.h"
#include "support/Claims.h"
#include "support/Reruns.h"
#include "support/StudyChecks.h"

// A namespace of its own: the five study tests are compiled as one unity batch.
namespace osclab::singularity_study_tests {
namespace {

namespace fs = std::filesystem;
using testing::expectValidPlots;
using testing::inlineSvgCount;
using testing::readText;

const SingularityStudyResult& study() {
    static const SingularityStudyResult r = [] {
        SingularityStudyOptions o;
        o.out_dir =
            (fs::path(::testing::TempDir()) / ("singularity_" + std::to_string(getpid()))).string();
        o.quick = true;
        std::ostringstream progress;
        SingularityStudyResult res = runSingularityStudy(o, progress);
        EXPECT_NE(progress.str().find("[18/18] elbow_track policy damped"), std::string::npos)
            << progress.str();
        return res;
    }();
    return r;
}

fs::path outDir() { return fs::path(study().report_md).parent_path(); }

const SingularityMetrics& get(const std::string& motion, const std::string& controller,
                              const std::string& policy) {
    for (const SingularityMetrics& m : study().runs)
        if (m.motion == motion && m.controller == controller && m.policy == policy) return m;
    throw std::runtime_error("no run " + motion + " " + controller + " " + policy);
}

// Every run reaches its singular region and, but one, its goal: under the assignment's law
// without a fallback, track towards the stretched elbow diverges (reported as such, its gather
// file complete up to there).
TEST(SingularityStudy, EveryRunCompletesNearItsSingularity) {
    ASSERT_EQ(study().runs.size(), 18u);
    for (const SingularityMetrics& m : study().runs) {
        EXPECT_TRUE(m.ok) << m.motion << " " << m.controller << " " << m.policy << ": " << m.error;
        EXPECT_LT(m.min_sigma, 0.05) << m.motion << " " << m.controller << " " << m.policy;
        const bool expected_to_diverge =
            m.motion == "elbow" && m.controller == "track" && m.policy == "none";
        EXPECT_EQ(m.diverged, expected_to_diverge)
            << m.motion << " " << m.controller << " " << m.policy << ": " << m.error;
        if (!m.diverged) {
            EXPECT_LT(m.final_error, 1e-3) << m.motion << " " << m.controller << " " << m.policy;
        } else {
            EXPECT_LT(m.diverged_at, 4.0);
            EXPECT_NE(m.error.find("the motion diverged at t = "), std::string::npos) << m.error;
        }
    }
    // wrist_cross goes through q5 = 0: q5 changes sign in the gather file.
    const GatherFile g((outDir() / "runs" / "lab" / "wrist_cross_track.csv").string());
    EXPECT_GT(g.rows().front().q[4], 0.4);  // q5
    EXPECT_LT(g.rows().back().q[4], -0.4);
}

TEST(SingularityStudy, EachPolicyDoesWhatItSays) {
    for (const std::string motion : {"wrist_cross", "wrist_near", "elbow"}) {
        for (const std::string c : {"goto", "track"}) {
            EXPECT_EQ(get(motion, c, "none").time_in_fallback, 0.0) << motion << " " << c;
            EXPECT_GT(get(motion, c, "lab").time_in_fallback, 0.0) << motion << " " << c;
            EXPECT_GT(get(motion, c, "damped").time_in_fallback, 0.0) << motion << " " << c;
        }
    }
}

// What the report argues from: the damped policy bounds the torque near the singularity and
// never jumps like the lab's switch; without fallback the torque grows far beyond the limits.
TEST(SingularityStudy, TheDampedPolicyBoundsAndSmoothsTheTorque) {
    for (const std::string motion : {"wrist_cross", "wrist_near", "elbow"}) {
        for (const std::string c : {"goto", "track"}) {
            const SingularityMetrics &none = get(motion, c, "none"), &lab = get(motion, c, "lab"),
                                     &damped = get(motion, c, "damped");
            EXPECT_LT(damped.peak_torque_near, none.peak_torque_near * 1.0001)
                << motion << " " << c;
            EXPECT_LT(damped.peak_torque_jump, lab.peak_torque_jump) << motion << " " << c;
        }
    }
    EXPECT_GT(get("wrist_near", "track", "none").peak_limit_ratio,
              5 * get("wrist_near", "track", "damped").peak_limit_ratio);
}

// ---- every number of the report, recomputed from the gather files by the test's own code ----

const double kNear = 0.05;  // the test's "near the singularity"

const testing::Csv& csvOf(const std::string& motion, const std::string& controller,
                          const std::string& policy) {
    static std::map<std::string, std::unique_ptr<testing::Csv>> cache;
    const fs::path f = outDir() / "runs" / policy / (motion + "_" + controller + ".csv");
    auto& c = cache[f.string()];
    if (!c) c = std::make_unique<testing::Csv>(f);
    return *c;
}

double norm6(const testing::Csv& g, const char* prefix, std::size_t i) {
    double s = 0;
    for (int j = 1; j <= 6; ++j) s += std::pow(g[prefix + std::to_string(j)][i], 2);
    return std::sqrt(s);
}

std::vector<double> limits() {
    std::vector<double> l;
    for (const Joint& j : loadModelFile(defaultModelPath()).joints) l.push_back(j.torque_limit);
    return l;
}

// One metric of one run, as the study defines it (docs in SingularityStudy.h), from the CSV.
double metric(const testing::Csv& g, const std::string& what) {
    const std::size_t n = g.rows();
    const std::vector<double> lim = limits();
    double v = what == "min_sigma" ? 1e300 : 0;
    const Eigen::Vector3d a(g["x"][0], g["y"][0], g["z"][0]),
        goal(g["xd"][n - 1], g["yd"][n - 1], g["zd"][n - 1]), u = (goal - a).normalized();
    for (std::size_t i = 0; i < n; ++i) {
        const double dt = i + 1 < n ? g["t"][i + 1] - g["t"][i] : 0;
        const Eigen::Vector3d p(g["x"][i], g["y"][i], g["z"][i]),
            pd(g["xd"][i], g["yd"][i], g["zd"][i]);
        double power = 0, ratio = 0, speed = 0;
        for (int j = 1; j <= 6; ++j) {
            const std::string k = std::to_string(j);
            power += g["tau" + k][i] * g["dq" + k][i];
            ratio =
                std::max(ratio, std::abs(g["tau" + k][i]) / lim[static_cast<std::size_t>(j - 1)]);
            speed = std::max(speed, std::abs(g["dq" + k][i]));
        }
        if (what == "min_sigma") v = std::min(v, g["sigma_min"][i]);
        if (what == "peak_torque_near" && g["sigma_min"][i] < kNear)
            v = std::max(v, norm6(g, "tau", i));
        if (what == "peak_torque_jump" && i + 1 < n) {
            double s = 0;
            for (int j = 1; j <= 6; ++j)
                s += std::pow(g["tau" + std::to_string(j)][i + 1] - g["tau" + std::to_string(j)][i],
                              2);
            v = std::max(v, std::sqrt(s));
        }
        if (what == "peak_joint_speed") v = std::max(v, speed);
        if (what == "energy_injected") v += std::max(0.0, power) * dt;
        if (what == "peak_tracking_error") v = std::max(v, (p - pd).norm());
        if (what == "peak_line_distance") {
            const Eigen::Vector3d d = p - a;
            v = std::max(v, (d - d.dot(u) * u).norm());
        }
        if (what == "time_in_fallback") v += g["fallback"][i] * dt;
        if (what == "limit_ratio") v = std::max(v, ratio);
        if (what == "time_over") v += ratio > 1 ? dt : 0;
    }
    if (what == "final_error")
        v = (Eigen::Vector3d(g["x"][n - 1], g["y"][n - 1], g["z"][n - 1]) - goal).norm();
    if (what == "diverged_at") v = g["t"][n - 1];
    return v;
}

// Whether the run diverged: its sidecar's command log says so.
bool diverged(const std::string& motion, const std::string& controller, const std::string& policy) {
    const nlohmann::json side =
        testing::sidecarOf(outDir() / "runs" / policy / (motion + "_" + controller + ".csv"));
    for (const nlohmann::json& c : side["commands"])
        if (c.contains("error") &&
            c["error"].get<std::string>().find("diverged") != std::string::npos)
            return true;
    return false;
}

const char* kMotions[] = {"wrist_cross", "wrist_near", "elbow"};
const char* kCtrls[] = {"goto", "track"};

// A metric over every run of a policy: summed (time_over) or the largest.
double overAll(const std::string& what, const std::string& policy) {
    double v = 0;
    for (const char* m : kMotions)
        for (const char* c : kCtrls) {
            const std::string w = what != "error"             ? what
                                  : std::string(c) == "track" ? "peak_tracking_error"
                                                              : "peak_line_distance";
            if (what == "final_error" && diverged(m, c, policy)) continue;  // completed runs
            const double x = metric(csvOf(m, c, policy), w);
            v = what == "time_over" ? v + x : std::max(v, x);
        }
    return v;
}

double sidecarValue(const char* key) {
    return testing::sidecarOf(outDir() / "runs" / "damped" / "wrist_cross_goto.csv")[key];
}

TEST(SingularityStudy, EveryClaimOfTheReportIsRecomputedFromTheRuns) {
    using M = std::smatch;
    const std::string run = "(wrist_cross|wrist_near|elbow)\\.(goto|track)\\.(none|lab|damped)";
    // The pairs' comparisons, recounted.
    auto count = [](bool jump) {
        double n = 0;
        for (const char* m : kMotions)
            for (const char* c : kCtrls) {
                const double none = metric(csvOf(m, c, "none"), "peak_torque_near"),
                             lab = metric(csvOf(m, c, "lab"), "peak_torque_near"),
                             damped = metric(csvOf(m, c, "damped"), "peak_torque_near");
                n += jump ? metric(csvOf(m, c, "damped"), "peak_torque_jump") <=
                                metric(csvOf(m, c, "lab"), "peak_torque_jump")
                          : damped <= lab && damped <= none;
            }
        return n;
    };
    testing::checkClaims(
        outDir(),
        {{"param\\.sbound", [](const M&) { return sidecarValue("sbound"); }},
         {"param\\.eps2max", [](const M&) { return sidecarValue("policy_eps2max"); }},
         {"param\\.sigma0", [](const M&) { return sidecarValue("policy_sigma0"); }},
         {"def\\.near_sigma", [](const M&) { return kNear; }},
         {"sing\\." + run + "\\.(\\w+)",
          [](const M& m) { return metric(csvOf(m[1], m[2], m[3]), m[4]); }, 1e-9},
         {"sing\\.all\\.pairs", [](const M&) { return 6.0; }},
         {"sing\\.all\\.diverged",
          [](const M&) {
              double n = 0;
              for (const char* m : kMotions)
                  for (const char* c : kCtrls)
                      for (const char* p : {"none", "lab", "damped"}) n += diverged(m, c, p);
              return n;
          }},
         {"sing\\.all\\.damped_lowest_peak", [=](const M&) { return count(false); }},
         {"sing\\.all\\.damped_smaller_jump", [=](const M&) { return count(true); }},
         {"sing\\.all\\.(limit_ratio|time_over|error|final_error)\\.(none|lab|damped)",
          [](const M& m) { return overAll(m[1], m[2]); }, 1e-9}},
        {"PUMA 560", "1/σ²", "1/ε²"});
}

TEST(SingularityStudy, EveryRunIsRerunByteForByteFromItsSidecar) {
    EXPECT_EQ(testing::expectEveryRunReruns(outDir() / "runs"), 18);
}

// The study builds its runs with the Session API; the scripts of data/experiments/singularity run
// the same lines from the shell and give the same gather files, byte for byte: every motion under
// one policy, and every policy for one motion.
TEST(SingularityStudy, TheScriptsGiveTheApisGatherFiles) {
    const RobotModel model = loadModelFile(defaultModelPath());
    const fs::path scripts = fs::path(dataDirectory()) / "experiments" / "singularity";
    std::vector<std::pair<std::string, std::string>> runs = {{"wrist_cross_goto", "none"},
                                                             {"wrist_cross_goto", "lab"}};
    for (const std::string& motion : singularityMotions())
        for (const char* controller : {"goto", "track"})
            runs.emplace_back(motion + "_" + controller, "damped");
    const fs::path dir = outDir().parent_path() / (outDir().filename().string() + "_scripts");
    for (const auto& [name, policy] : runs) {
        RunOptions opt;
        opt.out_dir = (dir / policy).string();
        opt.settings = {"integrator rkm 1e-05", "policy " + policy};  // the quick study's
        const RunOutcome r = runScript(model, (scripts / (name + ".osc")).string(), opt);
        EXPECT_TRUE(r.ok()) << name << " " << policy << ": " << r.describe();
        const std::string shell = readText(dir / policy / (name + ".csv")),
                          api = readText(outDir() / "runs" / policy / (name + ".csv"));
        EXPECT_GT(shell.size(), 100000u) << name;
        EXPECT_TRUE(shell == api) << name << " under " << policy
                                  << ": the script's gather file differs from the study's";
    }
}

// Peak torque near the singularity and time in fallback, from the CSV by separate code.
TEST(SingularityStudy, MetricsRecomputedFromTheGatherFile) {
    const GatherFile g((outDir() / "runs" / "damped" / "wrist_near_track.csv").string());
    double peak_near = 0, fallback = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
        double s = 0;
        for (int j = 0; j < 6; ++j) s += std::pow(g[i].tau[j], 2);
        if (g[i].sigma_min < 0.05) peak_near = std::max(peak_near, std::sqrt(s));
        if (i + 1 < g.size() && g[i].fallback) fallback += g[i + 1].t - g[i].t;
    }
    const SingularityMetrics& m = get("wrist_near", "track", "damped");
    EXPECT_NEAR(m.peak_torque_near, peak_near, 1e-9 * peak_near);
    EXPECT_NEAR(m.time_in_fallback, fallback, 1e-9);
    // and the table holds them
    const std::string table = readText(outDir() / "table_torque.csv");
    EXPECT_NE(table.find("wrist_near,track,damped Lambda,"), std::string::npos) << table;
}

TEST(SingularityStudy, PlotsAreValidAndTheReportIsComplete) {
    EXPECT_EQ(study().plots.size(), 12u);  // 6 figures × PNG and SVG
    expectValidPlots(study().plots);
    EXPECT_EQ(inlineSvgCount(readText(study().report_html)), 6u);
    const std::string md = readText(study().report_md);
    for (const char* h : {"## Which policy", "## Every run: torque", "## Every run: motion",
                          "## Every run: energy", "| parameter | value | source |",
                          "| OpDynamics policy | none (6 runs); lab (6 runs); damped (6 runs) |",
                          "| torque limits (torqlim) | off |"}) {
        EXPECT_NE(md.find(h), std::string::npos) << h;
    }
    // Tables by theme, none as wide as the 17 columns of one table per policy.
    for (const char* t : {"torque", "motion", "energy"}) {
        const std::string text = readText(outDir() / (std::string("table_") + t + ".csv"));
        const std::string header = text.substr(0, text.find('\n'));
        EXPECT_LE(std::count(header.begin(), header.end(), ',') + 1, 11) << t;
        EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 19) << t;  // header and 18 runs
    }
}

// The report's 3-D views, drawn by a real browser with the frame at t = 1 s pinned.
TEST(SingularityStudy, ReportViewsDrawInABrowser) {
    testing::expectReportViewsDrawn(study().report_md, study().report_html,
                                    "in 3-D: the three policies", 6);
}

// A controller of one's own beside goto and track (--controllers LIB --controller NAME): the test
// plugin's plugtrack, the lab's track on the public interface, on every motion under every
// policy. Each of its gather files is track's byte for byte but for the mode column's name (the
// policies reach it through ControllerInput::opDynamics), and it is in the tables and the report.
TEST(SingularityStudyOwnController, RunsBesideGotoAndTrackAsTrackDoes) {
    SingularityStudyOptions o;
    o.out_dir =
        (fs::path(::testing::TempDir()) / ("singularity_own_" + std::to_string(getpid()))).string();
    o.quick = true;
    o.controllers = OSCLAB_TEST_PLUGIN;
    o.controller = "plugtrack";
    std::ostringstream progress;
    const SingularityStudyResult r = runSingularityStudy(o, progress);
    ASSERT_EQ(r.runs.size(), 27u);
    int compared = 0;
    for (const std::string& motion : singularityMotions()) {
        for (const std::string& policy : singularityPolicies()) {
            const fs::path runs = fs::path(o.out_dir) / "runs" / policy;
            std::string mine = readText(runs / (motion + "_plugtrack.csv"));
            const std::string track = readText(runs / (motion + "_track.csv"));
            ASSERT_GT(track.size(), 10000u) << motion << " " << policy;
            for (std::size_t at; (at = mine.find(",plugtrack,")) != std::string::npos;)
                mine.replace(at, 11, ",track,");
            EXPECT_TRUE(mine == track) << motion << " under " << policy << ": plugtrack differs";
            ++compared;
        }
    }
    EXPECT_EQ(compared, 9);
    const std::string md = readText(r.report_md);
    EXPECT_NE(md.find("**plugtrack.**"), std::string::npos);
    EXPECT_NE(readText(fs::path(o.out_dir) / "table_torque.csv").find("plugtrack"),
              std::string::npos);
    o.controller = "nosuch";
    EXPECT_THROW(runSingularityStudy(o, progress), std::invalid_argument);
}

}  // namespace
}  // namespace osclab::singularity_study_tests
