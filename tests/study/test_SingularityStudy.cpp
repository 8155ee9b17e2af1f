// The singularity study, reduced (--quick): the motions really reach the singular regions, each
// policy does what it says, the claims the report makes hold in the numbers, the metrics
// recomputed from the gather files by separate code, and the figures and report complete.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "study/SingularityStudy.h"
#include "support/Browser.h"
#include "support/StudyChecks.h"

namespace osclab {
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

TEST(SingularityStudy, EveryRunCompletesNearItsSingularity) {
    ASSERT_EQ(study().runs.size(), 18u);
    for (const SingularityMetrics& m : study().runs) {
        EXPECT_TRUE(m.ok) << m.motion << " " << m.controller << " " << m.policy << ": " << m.error;
        EXPECT_LT(m.min_sigma, 0.05) << m.motion << " " << m.controller << " " << m.policy;
        EXPECT_LT(m.final_error, 1e-3) << m.motion << " " << m.controller << " " << m.policy;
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
    const std::string table = readText(outDir() / "table_damped.csv");
    EXPECT_NE(table.find("wrist_near,track,"), std::string::npos);
}

TEST(SingularityStudy, PlotsAreValidAndTheReportIsComplete) {
    EXPECT_EQ(study().plots.size(), 12u);  // 6 figures × PNG and SVG
    expectValidPlots(study().plots);
    EXPECT_EQ(inlineSvgCount(readText(study().report_html)), 6u);
    const std::string md = readText(study().report_md);
    for (const char* h : {"## Which policy", "## Policy: no fallback", "## Policy: lab fallback",
                          "## Policy: damped Lambda"}) {
        EXPECT_NE(md.find(h), std::string::npos) << h;
    }
    for (const char* p : {"none", "lab", "damped"}) {
        EXPECT_TRUE(fs::exists(outDir() / (std::string("table_") + p + ".csv"))) << p;
    }
}

// The report's 3-D views, drawn by a real browser with the frame at t = 1 s pinned.
TEST(SingularityStudy, ReportViewsDrawInABrowser) {
    testing::expectReportViewsDrawn(study().report_md, study().report_html,
                                    "in 3-D: the three policies", 6);
}

}  // namespace
}  // namespace osclab
