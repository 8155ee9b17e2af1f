// The Lab 4 study, reduced (--quick): invariants on its own tables, the tables recomputed from
// the gather files by separate code, and the plots valid and not empty.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/ModelFile.h"
#include "shell/Gather.h"
#include "study/Lab4Study.h"
#include "study/Report.h"
#include "support/Browser.h"

namespace osclab {
namespace {

namespace fs = std::filesystem;

const StudyResult& study() {
    static const StudyResult r = [] {
        StudyOptions o;
        o.out_dir =
            (fs::path(::testing::TempDir()) / ("lab4_" + std::to_string(getpid()))).string();
        o.quick = true;
        std::ostringstream progress;
        StudyResult res = runLab4Study(o, progress);
        EXPECT_NE(progress.str().find("[7/7] exp2_euler: done"), std::string::npos)
            << progress.str();
        return res;
    }();
    return r;
}

fs::path outDir() { return fs::path(study().report_md).parent_path(); }

const Exp1Metrics& exp1(const std::string& c) {
    for (const Exp1Metrics& m : study().exp1)
        if (m.controller == c) return m;
    throw std::runtime_error("no run " + c);
}

TEST(Lab4Study, EveryRunCompletesAndReachesB) {
    ASSERT_EQ(study().exp1.size(), 5u);
    ASSERT_EQ(study().exp2.size(), 2u);
    for (const Exp1Metrics& m : study().exp1) {
        EXPECT_TRUE(m.ok) << m.controller << ": " << m.error;
        EXPECT_LT(m.final_position_error, 1e-3) << m.controller;
        EXPECT_LT(m.final_orientation_error, 0.01) << m.controller;
        EXPECT_FALSE(std::isnan(m.time_to_reach)) << m.controller;
    }
    for (const Exp2Metrics& m : study().exp2) EXPECT_TRUE(m.ok) << m.notation << ": " << m.error;
}

TEST(Lab4Study, DynamicControllersKeepTheLimits) {
    const MotionLimits lim;
    for (const char* c : {"goto", "track"}) {
        EXPECT_NEAR(exp1(c).peak_v, lim.vmax, 0.02 * lim.vmax) << c;
    }
    EXPECT_LE(exp1("track").peak_a, lim.amax * 1.001);
    EXPECT_LT(exp1("track").rms_error * 10, exp1("ntrack").rms_error);
}

TEST(Lab4Study, QuaternionRunTravelsTheGeodesicAndEulerMore) {
    const Exp2Metrics& q = study().exp2[0];
    const Exp2Metrics& e = study().exp2[1];
    ASSERT_EQ(q.notation, "quaternion");
    ASSERT_EQ(e.notation, "euler");
    EXPECT_NEAR(q.angle_desired, q.geodesic, 0.001 * q.geodesic);
    EXPECT_NEAR(q.angle_travelled, q.geodesic, 0.03 * q.geodesic);
    EXPECT_GT(e.angle_travelled, e.geodesic * 1.01);
    EXPECT_GT(study().exp2_max_distance, 0.1);  // the two paths really differ
}

// Separate, plain code: peak speed and final position from the gather CSV's columns.
TEST(Lab4Study, TableNumbersRecomputedFromTheCsvMatch) {
    for (const char* c : {"ngoto", "goto", "ntrack", "track", "xtrack"}) {
        std::ifstream in(outDir() / "runs" / (std::string("exp1_") + c + ".csv"));
        std::string line;
        std::getline(in, line);
        std::vector<std::string> header;
        std::stringstream hs(line);
        for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
        auto col = [&](const std::string& n) {
            return static_cast<std::size_t>(std::find(header.begin(), header.end(), n) -
                                            header.begin());
        };
        double peak = 0, x = 0, y = 0, z = 0;
        while (std::getline(in, line)) {
            std::vector<double> v;
            std::stringstream ls(line);
            for (std::string cell; std::getline(ls, cell, ',');)
                v.push_back(std::atof(cell.c_str()));
            peak =
                std::max(peak, std::sqrt(v[col("vx")] * v[col("vx")] + v[col("vy")] * v[col("vy")] +
                                         v[col("vz")] * v[col("vz")]));
            x = v[col("x")], y = v[col("y")], z = v[col("z")];
        }
        EXPECT_NEAR(exp1(c).peak_v, peak, 1e-12) << c;
        EXPECT_NEAR(exp1(c).final_position_error, std::hypot(std::hypot(x - .9, y + .2), z + .1),
                    1e-12)
            << c;
    }
    // And the written table holds those numbers (4 significant digits).
    std::ifstream t(outDir() / "exp1_table.csv");
    std::string line;
    std::getline(t, line);
    std::getline(t, line);  // ngoto
    std::stringstream ls(line);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    ASSERT_GT(cells.size(), 3u);
    EXPECT_EQ(cells[0], "ngoto");
    EXPECT_NEAR(std::atof(cells[2].c_str()), exp1("ngoto").peak_v, 1e-3 * exp1("ngoto").peak_v);
}

TEST(Lab4Study, PlotsAreValidAndReportsComplete) {
    EXPECT_EQ(study().plots.size(), 18u);  // 9 figures × PNG and SVG
    for (const std::string& p : study().plots) {
        ASSERT_TRUE(fs::exists(p)) << p;
        EXPECT_GT(fs::file_size(p), 5000u) << p;
        std::ifstream f(p, std::ios::binary);
        std::string head(8, '\0');
        f.read(head.data(), 8);
        if (p.size() > 4 && p.substr(p.size() - 4) == ".png") {
            EXPECT_EQ(head, "\x89PNG\r\n\x1a\n") << p;
        } else {
            std::stringstream s;
            s << std::ifstream(p).rdbuf();
            EXPECT_NE(s.str().find("<svg"), std::string::npos) << p;
            EXPECT_NE(s.str().find("</svg>"), std::string::npos) << p;
            EXPECT_NE(s.str().find("<path"), std::string::npos) << p;
        }
    }
    std::stringstream html_stream;
    html_stream << std::ifstream(study().report_html).rdbuf();
    const std::string html = html_stream.str();
    EXPECT_EQ(html.find("<img"), std::string::npos);  // self-contained: inline SVG only
    std::size_t svgs = 0;
    for (std::size_t at = html.find("<svg"); at != std::string::npos;
         at = html.find("<svg", at + 1))
        ++svgs;
    EXPECT_EQ(svgs, 9u);
    EXPECT_NE(html.find("<table>"), std::string::npos);
    // Markdown marks become HTML, and labels are Unicode (browsers do not map Symbol-font "w").
    EXPECT_EQ(html.find('`'), std::string::npos);
    EXPECT_NE(html.find("<code>"), std::string::npos);
    EXPECT_EQ(html.find("font-family=\"Symbol\""), std::string::npos);
    EXPECT_NE(html.find("ω"), std::string::npos);
    std::stringstream md;
    md << std::ifstream(study().report_md).rdbuf();
    EXPECT_NE(md.str().find("## Experiment 2"), std::string::npos);
    EXPECT_NE(md.str().find("y0 = 0.1501"), std::string::npos);
}

TEST(Lab4Study, AFailedRunIsReportedAndTheOthersComplete) {
    // A copy of data/ whose experiment-1 scripts fail at their first line.
    const fs::path data =
        fs::path(::testing::TempDir()) / ("lab4_data_" + std::to_string(getpid()));
    fs::remove_all(data);
    fs::create_directories(data / "experiments");
    fs::copy(fs::path(dataDirectory()) / "models", data / "models", fs::copy_options::recursive);
    for (const auto& e : fs::directory_iterator(fs::path(dataDirectory()) / "experiments")) {
        if (!e.is_regular_file()) continue;  // the other studies' folders
        const std::string name = e.path().filename().string();
        std::ofstream out(data / "experiments" / name);
        if (name.rfind("exp1_", 0) == 0) out << "goto 1 2 3\n";
        out << std::ifstream(e.path()).rdbuf();
    }
    setenv("OSCLAB_DATA", data.c_str(), 1);
    StudyOptions o;
    o.out_dir = (data / "out").string();
    o.quick = true;
    std::ostringstream progress;
    const StudyResult r = runLab4Study(o, progress);
    unsetenv("OSCLAB_DATA");
    for (const Exp1Metrics& m : r.exp1) {
        EXPECT_FALSE(m.ok);
        EXPECT_NE(m.error.find(".osc:1: goto:"), std::string::npos) << m.error;
    }
    for (const Exp2Metrics& m : r.exp2) EXPECT_TRUE(m.ok) << m.error;
    EXPECT_NE(progress.str().find("[1/7] exp1_ngoto: FAILED"), std::string::npos) << progress.str();
    std::stringstream table, md;
    table << std::ifstream(data / "out" / "exp1_table.md").rdbuf();
    md << std::ifstream(r.report_md).rdbuf();
    EXPECT_NE(table.str().find("FAILED"), std::string::npos);
    EXPECT_NE(md.str().find("Not every run of experiment 1 completed"), std::string::npos);
    EXPECT_NE(md.str().find("The quaternion run interpolates by slerp"), std::string::npos);
}

// Experiment 2's half-turn: a tie between two 180° geodesics, reported as such. The Euler path
// comes close to one of them and not to the other; which one the slerp took is the tie rule's
// choice. The assignment's duration rule on the same poses: the chord, 2/π of the time.
TEST(Lab4Study, TheHalfTurnIsReportedAsATieWithBothGeodesics) {
    const HalfTurn& h = study().half_turn;
    EXPECT_TRUE(h.tie) << h.q_dot;
    EXPECT_NEAR(std::max(h.to_taken, h.to_other), M_PI, 0.05);  // opposite ways round mid-path
    EXPECT_LT(std::min(h.to_taken, h.to_other), 1.0);           // close to the other: ~48°
    EXPECT_NEAR(h.lab_duration, 1.5 * 2.0 / MotionLimits{}.wmax, 1e-6);
    EXPECT_NEAR(h.lab_peak_w, M_PI / 2 * MotionLimits{}.wmax, 1e-4);
    const std::string report = report::readFile(outDir() / "report.md");
    EXPECT_NE(report.find("is a tie"), std::string::npos);
    EXPECT_NE(report.find("exp2_geodesics"), std::string::npos);
    EXPECT_EQ(report.find("belongs to another arm model"), std::string::npos);
}

// Energy with its signs: the arm descends from A to B, so the net actuator work is negative (the
// change of potential energy, the same for every controller since all end at rest at B); the
// positive and negative parts add up to it; friction is off; the balance closes.
TEST(Lab4Study, EnergyIsReportedWithItsSigns) {
    for (const Exp1Metrics& m : study().exp1) {
        EXPECT_LT(m.net_work, -50) << m.controller;
        EXPECT_NEAR(m.net_work, exp1("track").net_work, 0.1) << m.controller;
        EXPECT_GE(m.positive_work, 0) << m.controller;
        EXPECT_LE(m.negative_work, 0) << m.controller;
        // the rows' rectangle rule against the integrated state: within 2 % of the flow
        EXPECT_NEAR(m.positive_work + m.negative_work, m.net_work,
                    0.02 * (m.positive_work - m.negative_work))
            << m.controller;
        EXPECT_EQ(m.friction_work, 0.0) << m.controller;
        EXPECT_LT(m.energy_residual, 1e-6) << m.controller;
    }
}

// Peak torque against each joint's limit: ngoto's wrist exceeds the kit's 21.3 N m at joint 6.
TEST(Lab4Study, TorquesAreReportedAgainstTheLimits) {
    const Exp1Metrics& ng = exp1("ngoto");
    ASSERT_EQ(ng.peak_joint_torque.size(), 6u);
    EXPECT_GT(ng.peak_joint_torque[5], 21.3);
    double peak = 0;
    for (const double t : ng.peak_joint_torque) peak = std::max(peak, t);
    EXPECT_DOUBLE_EQ(peak, ng.peak_torque);
    const std::string table = report::readFile(outDir() / "exp1_torques.csv");
    EXPECT_NE(table.find("ngoto,"), std::string::npos);
    EXPECT_NE(table.find("/ 21.3 OVER"), std::string::npos) << table;
}

// Experiment 1 with the actuators saturating: every run still reaches B, no applied torque
// exceeds its limit (read back from the gather files), and only ngoto, whose ideal command
// exceeds joint 6's limit, spends time at a limit.
TEST(Lab4Study, SaturatingActuatorsStayWithinTheirLimits) {
    ASSERT_EQ(study().exp1_saturated.size(), 5u);
    const RobotModel model = loadModelFile(defaultModelPath());
    std::vector<double> limits;
    for (const Joint& j : model.joints) limits.push_back(j.torque_limit);
    for (std::size_t k = 0; k < 5; ++k) {
        const Exp1Metrics& m = study().exp1_saturated[k];
        ASSERT_TRUE(m.ok) << m.controller << ": " << m.error;
        EXPECT_LT(m.final_position_error, 1e-3) << m.controller;
        const GatherFile g(
            (outDir() / "runs" / "torqlim" / ("exp1_" + m.controller + ".csv")).string());
        for (const GatherRow& r : g.rows())
            for (std::size_t j = 0; j < 6; ++j)
                ASSERT_LE(std::abs(r.tau[static_cast<Eigen::Index>(j)]), limits[j] + 1e-9)
                    << m.controller << " joint " << j + 1 << " t " << r.t;
        EXPECT_EQ(study().time_at_limit[k] > 0, m.controller == "ngoto") << m.controller;
    }
}

// --scripts runs edited copies of the experiment scripts: here goto's copy lowers vmax to 0.15 m/s
// and every run waits 4 s; the study's goto peaks at the edited limit, not the default 0.3.
TEST(Lab4Study, RunsStudentsEditedScripts) {
    const fs::path dir =
        fs::path(::testing::TempDir()) / ("lab4_scripts_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "scripts");
    for (const auto& entry : fs::directory_iterator(fs::path(dataDirectory()) / "experiments")) {
        if (entry.path().extension() != ".osc") continue;
        std::ifstream in(entry.path());
        std::ofstream out(dir / "scripts" / entry.path().filename());
        if (entry.path().filename() == "exp1_goto.osc") out << "vmax 0.15\n";
        for (std::string line; std::getline(in, line);)
            out << (line.rfind("wait 20", 0) == 0 ? "wait 4" : line) << "\n";
    }
    StudyOptions o;
    o.out_dir = (dir / "out").string();
    o.quick = true;
    o.scripts_dir = (dir / "scripts").string();
    std::ostringstream progress;
    const StudyResult r = runLab4Study(o, progress);
    for (const Exp1Metrics& m : r.exp1) {
        ASSERT_TRUE(m.ok) << m.controller << ": " << m.error;
        if (m.controller == "goto") {
            EXPECT_NEAR(m.peak_v, 0.15, 0.005);
        }
        if (m.controller == "track") {
            EXPECT_NEAR(m.peak_v, 0.3, 0.01);  // unedited
        }
    }
}

// The report's 3-D views, drawn by a real browser with the frame at t = 1 s pinned.
TEST(Lab4Study, ReportViewsDrawInABrowser) {
    testing::expectReportViewsDrawn(study().report_md, study().report_html, "Experiment 1 in 3-D",
                                    2);
}

}  // namespace
}  // namespace osclab
