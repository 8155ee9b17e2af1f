// The robustness study, reduced (--quick, 108 cases): every case runs; the cells are the tables'
// medians (recounted here from the rows by separate code); the physics the report states holds
// in the numbers (the statics of the unmodelled weight predict where the runs end, errors grow
// with the payload and the link errors and fall with the gain, track beats ntrack case by case);
// the study resumes without running a case again; the specs of the full study are what it says.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include "model/ModelFile.h"
#include "model/OperationalSpace.h"
#include "model/Plant.h"
#include "model/PumaInverseKinematics.h"
#include "study/RobustnessStudy.h"
#include "support/Claims.h"
#include "support/Fixtures.h"
#include "support/Reruns.h"
#include "support/RunCommand.h"
#include "support/StudyChecks.h"
#include "sweep/SweepSpec.h"

// A namespace of its own: the five study tests are compiled as one unity batch.
namespace osclab::robustness_study_tests {
namespace {

namespace fs = std::filesystem;
using testing::expectValidPlots;
using testing::inlineSvgCount;
using testing::readText;

fs::path outDir() {
    return fs::path(::testing::TempDir()) / ("robustness_" + std::to_string(getpid()));
}

const RobustnessStudyResult& study() {
    static const RobustnessStudyResult r = [] {
        RobustnessStudyOptions o;
        o.out_dir = outDir().string();
        o.quick = true;
        std::ostringstream progress;
        return runRobustnessStudy(o, progress);
    }();
    return r;
}

const RobustnessCell& cell(const std::string& sweep, double kp, double eps, double payload) {
    for (const RobustnessCell& c : study().cells)
        if (c.sweep == sweep && c.kp == kp && c.eps == eps && c.payload == payload) return c;
    throw std::runtime_error("no cell " + sweep);
}

// The rows of a table as column name -> text (ok rows hold no quoted error text).
std::vector<std::map<std::string, std::string>> rows(const std::string& table_path) {
    return testing::tableRows(table_path);
}

const double kKp[] = {400, 1600, 6400}, kEps[] = {0, 0.3}, kPayload[] = {0, 2.5, 5};
const char* const kSweepNames[] = {"puma_track", "puma_ntrack", "puma_ntrack_lambda",
                                   "puma_track_ff", "fr3_track"};

TEST(RobustnessStudy, EveryCaseRuns) {
    ASSERT_EQ(study().sweeps.size(), 5u);
    for (const RobustnessSweep& w : study().sweeps) {
        EXPECT_EQ(w.cases, 36) << w.name;
        EXPECT_EQ(w.failed, 0) << w.name;
        EXPECT_EQ(rows(w.table_path).size(), 36u) << w.name;
        EXPECT_GT(w.cpu_seconds, 0) << w.name;
    }
    EXPECT_EQ(study().cells.size(), 5u * 3 * 2 * 3);
    EXPECT_EQ(study().full_cases, 10560);
}

// Each cell's median, 10 % and 90 % are those of its two samples' RMS errors, recounted here.
TEST(RobustnessStudy, TheCellsAreTheTablesQuantiles) {
    for (const RobustnessSweep& w : study().sweeps) {
        std::map<std::string, std::vector<double>> by_cell;
        for (const auto& r : rows(w.table_path)) {
            ASSERT_EQ(r.at("status"), "ok") << r.at("case");
            by_cell[r.at("kp") + "/" + r.at("eps") + "/" + r.at("payload")].push_back(
                std::stod(r.at("rms_error_m")));
        }
        for (const RobustnessCell& c : study().cells) {
            if (c.sweep != w.name) continue;
            std::ostringstream key;
            key << c.kp << "/" << c.eps << "/" << c.payload;
            std::vector<double> v = by_cell.at(key.str());
            ASSERT_EQ(v.size(), 2u);
            std::sort(v.begin(), v.end());
            EXPECT_NEAR(c.median, 0.5 * (v[0] + v[1]), 1e-15 * v[1]) << key.str();
            EXPECT_NEAR(c.p10, v[0] + 0.1 * (v[1] - v[0]), 1e-15 * v[1]) << key.str();
            EXPECT_NEAR(c.p90, v[0] + 0.9 * (v[1] - v[0]), 1e-15 * v[1]) << key.str();
        }
    }
}

// The unmodelled weight's statics predict where the runs end (links exact, the stiffest gains:
// settled by the end): ntrack at w/kp, track at Λ⁻¹w/kp.
TEST(RobustnessStudy, TheStaticsOfTheUnmodelledWeightPredictTheRuns) {
    const PayloadStatics& st = study().statics;
    ASSERT_TRUE(st.ok) << st.error;
    const double m = 5, kp = 6400;
    EXPECT_NEAR(cell("puma_ntrack", kp, 0, m).median_final, m * 9.81 / kp, 0.01 * m * 9.81 / kp);
    EXPECT_NEAR(cell("puma_track", kp, 0, m).median_final, st.track * m / kp,
                0.01 * st.track * m / kp);
    EXPECT_GT(st.ntrack / st.track, 2) << "Λ divides the load's displacement";
    // ntrack at matched stiffness: its F scaled by Λ at A, e = Λ_A⁻¹ w / kp.
    EXPECT_NEAR(cell("puma_ntrack_lambda", kp, 0, m).median_final, st.ntrack_lambda * m / kp,
                0.01 * st.ntrack_lambda * m / kp);
}

TEST(RobustnessStudy, ErrorsGrowWithTheModelErrorAndFallWithTheGain) {
    for (const char* s : kSweepNames) {
        for (double eps : kEps) {
            for (double kp : kKp) {
                EXPECT_LT(cell(s, kp, eps, 0).median, cell(s, kp, eps, 2.5).median) << s << kp;
                EXPECT_LT(cell(s, kp, eps, 2.5).median, cell(s, kp, eps, 5).median) << s << kp;
            }
            for (double m : kPayload) {
                EXPECT_GT(cell(s, 400, eps, m).median, 2 * cell(s, 1600, eps, m).median) << s;
                EXPECT_GT(cell(s, 1600, eps, m).median, 2 * cell(s, 6400, eps, m).median) << s;
            }
        }
        // The link errors add to every error; with the feed-forward track's own error without
        // them is integration error and the hold's, far below (without it, the lag behind the
        // spline's acceleration).
        const double factor = std::string(s).find("_ff") != std::string::npos ? 100 : 1;
        for (double kp : kKp)
            EXPECT_GT(cell(s, kp, 0.3, 0).median, factor * cell(s, kp, 0, 0).median) << s << kp;
    }
}

// Case k of the track sweep is case k of the ntrack sweep (the same grid point and draws).
TEST(RobustnessStudy, TrackBeatsNtrackCaseByCase) {
    const auto track = rows(study().sweeps[0].table_path);
    const auto ntrack = rows(study().sweeps[1].table_path);
    ASSERT_EQ(track.size(), ntrack.size());
    long better = 0;
    double min_ratio = 1e300;
    for (std::size_t i = 0; i < track.size(); ++i) {
        for (const char* same : {"case", "seed", "kp", "eps", "payload", "mass2", "com3"})
            ASSERT_EQ(track[i].at(same), ntrack[i].at(same)) << same;
        const double t = std::stod(track[i].at("rms_error_m")),
                     n = std::stod(ntrack[i].at("rms_error_m"));
        better += t < n;
        min_ratio = std::min(min_ratio, n / t);
    }
    const PairedComparison& p = study().paired;
    EXPECT_EQ(p.pairs, 36);
    EXPECT_EQ(p.track_better, better);
    EXPECT_DOUBLE_EQ(p.min_ratio, min_ratio);
    EXPECT_EQ(better, 36);
    const std::string md = readText(study().report_md);
    EXPECT_NE(md.find("track's RMS error is the smaller in 36 of 36 cases"), std::string::npos);
}

// ---- every number of the report, recomputed from the sweeps' tables by the test's own code ----

// R's type-7 quantile, written here.
double quantile7(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double h = q * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(h), hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::string tablePath(const std::string& sweep) {
    return (outDir() / "sweeps" / sweep / "table.csv").string();
}

// The values of a column over one grid point's cases.
std::vector<double> cellValues(const std::string& sweep, double kp, double eps, double payload,
                               const char* column) {
    std::vector<double> v;
    for (const auto& r : rows(tablePath(sweep)))
        if (std::stod(r.at("kp")) == kp && std::stod(r.at("eps")) == eps &&
            std::stod(r.at("payload")) == payload)
            v.push_back(std::stod(r.at(column)));
    return v;
}

// A grid's values from a spec's text: "{name: kp, values: [400, 1600, 6400]}".
std::vector<double> gridValues(const fs::path& spec, const std::string& name) {
    const std::string text = readText(spec);
    const std::size_t at = text.find("{name: " + name + ", values: [");
    EXPECT_NE(at, std::string::npos) << name;
    std::istringstream in(text.substr(text.find('[', at) + 1));
    std::vector<double> v;
    for (std::string x; std::getline(in, x, ',');) {
        v.push_back(std::stod(x));
        if (x.find(']') != std::string::npos) break;
    }
    return v;
}
std::vector<double> quickGrid(const std::string& name) {
    return gridValues(outDir() / "specs" / "puma_track.yaml", name);
}

// Case by case: the first sweep's RMS error against the second's.
struct Paired {
    double better = 0, pairs = 0, median = 0, min = 1e300, max = 0;
};
Paired paired(const std::string& first, const std::string& second) {
    const auto a = rows(tablePath(first)), b = rows(tablePath(second));
    Paired p;
    std::vector<double> ratios;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double x = std::stod(a[i].at("rms_error_m")), y = std::stod(b[i].at("rms_error_m"));
        ++p.pairs;
        p.better += x < y;
        ratios.push_back(y / x);
        p.min = std::min(p.min, y / x);
        p.max = std::max(p.max, y / x);
    }
    p.median = quantile7(ratios, 0.5);
    return p;
}

// The statics of a 1 kg weight at the tool frame's origin, with Λ⁻¹ = J M⁻¹ Jᵀ from Simbody's
// own operators (the study takes the fast path) at A and at B: |(Λ⁻¹w)_p| at B (track), |w_p|
// (ntrack), |(Λ_A⁻¹ w)_p| (ntrack at matched stiffness).
struct Statics {
    double track, ntrack, lambda;
};
Statics statics() {
    const RobotModel model = loadModelFile(defaultModelPath());
    Plant plant(model);
    Eigen::VectorXd q_a(6);
    q_a << 10.8, -32.2, 23.5, -10.5, 82.3, -1.6;
    q_a *= M_PI / 180;
    const Eigen::VectorXd q_b = PumaInverseKinematics(model).solveNear(
        {0.9, -0.2, -0.1}, Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5).toRotationMatrix(), q_a);
    OpSpaceData b(plant), a(plant);
    computeOperationalSpace(plant, testing::realizedState(plant, q_b, Eigen::VectorXd::Zero(6)), b);
    computeOperationalSpace(plant, testing::realizedState(plant, q_a, Eigen::VectorXd::Zero(6)), a);
    const Eigen::Vector3d r = b.R_WT * (-model.tool.p_tool_op);
    Eigen::Matrix<double, 6, 1> w;
    w << model.gravity, r.cross(model.gravity);
    return {(b.Lambda_inv * w).head<3>().norm(), w.head<3>().norm(),
            (a.Lambda_inv * w).head<3>().norm()};
}

TEST(RobustnessStudy, EveryClaimOfTheReportIsRecomputedFromTheRuns) {
    using M = std::smatch;
    {  // the full study's specs, whose grid the size sentence states
        RobustnessStudyOptions o;
        o.out_dir = (outDir() / "full").string();
        o.specs_only = true;
        std::ostringstream progress;
        runRobustnessStudy(o, progress);
    }
    const std::string sweep = "(puma_track|puma_ntrack|puma_ntrack_lambda|puma_track_ff|fr3_track)";
    auto at = [](const char* name, const std::string& i) { return quickGrid(name)[std::stoul(i)]; };
    const Statics st = statics();
    testing::checkClaims(
        outDir(),
        {{"grid\\.(kp|payload)\\.(\\d+)", [=](const M& m) { return at(m.str(1).c_str(), m[2]); }},
         {"grid\\.eps\\.(\\d+)", [=](const M& m) { return 100 * at("eps", m[1]); }},
         {"cell\\." + sweep + "\\.(\\d)\\.(\\d)\\.(\\d)\\.(median|median_final)_mm",
          [=](const M& m) {
              return 1e3 * quantile7(cellValues(m[1], at("kp", m[2]), at("eps", m[3]),
                                                at("payload", m[4]),
                                                m[5] == "median" ? "rms_error_m" : "final_error_m"),
                                     0.5);
          }},
         {"cell\\." + sweep + "\\.(\\d)\\.p90_mm",
          [=](const M& m) {
              const std::vector<double> e = quickGrid("eps");
              return 1e3 *
                     quantile7(cellValues(m[1], at("kp", m[2]), e.back(), 0, "rms_error_m"), 0.9);
          }},
         {"payload\\.gain_ratio",
          [](const M&) { return quickGrid("kp").back() / quickGrid("kp").front(); }},
         {"payload\\.divides\\." + sweep,
          [](const M& m) {
              const std::vector<double> kp = quickGrid("kp"), pl = quickGrid("payload");
              return quantile7(cellValues(m[1], kp.front(), 0, pl.back(), "rms_error_m"), 0.5) /
                     quantile7(cellValues(m[1], kp.back(), 0, pl.back(), "rms_error_m"), 0.5);
          }},
         {"statics\\.r_m",
          [](const M&) { return loadModelFile(defaultModelPath()).tool.p_tool_op.norm(); }},
         {"statics\\.(track|ntrack|ntrack_lambda)_mm",
          [=](const M& m) {
              const double v = m[1] == "track"    ? st.track
                               : m[1] == "ntrack" ? st.ntrack
                                                  : st.lambda;
              return 1e3 * v * quickGrid("payload").back() / quickGrid("kp").back();
          },
          1e-6},
         {"statics\\.lambda_ratio", [=](const M&) { return st.ntrack / st.track; }, 1e-6},
         {"paired\\.(gains|stiffness|ff)\\.(track_better|better|pairs|median_ratio|min_ratio|max_"
          "ratio)",
          [](const M& m) {
              const Paired p = m[1] == "gains"       ? paired("puma_track", "puma_ntrack")
                               : m[1] == "stiffness" ? paired("puma_track", "puma_ntrack_lambda")
                                                     : paired("puma_track_ff", "puma_track");
              const std::string w = m[2];
              return w == "pairs"          ? p.pairs
                     : w == "median_ratio" ? p.median
                     : w == "min_ratio"    ? p.min
                     : w == "max_ratio"    ? p.max
                                           : p.better;
          }},
         {"size\\.(cases|sweeps|failed|cpu_s|per_case_s|full_cases|full_cpu_hours|full_hours_per_"
          "core)",
          [](const M& m) {
              double cases = 0, failed = 0, cpu = 0;
              for (const char* w : kSweepNames) {
                  for (const auto& r : rows(tablePath(w))) {
                      ++cases;
                      failed += r.at("status") != "ok";
                  }
                  for (const auto& r : rows((outDir() / "sweeps" / w / "table.walls.csv").string()))
                      cpu += std::stod(r.at("wall_s"));
              }
              // The full grid: the product of the full specs' value counts and the draws.
              const double full =
                  5.0 *
                  static_cast<double>(
                      gridValues(outDir() / "full" / "specs" / "puma_track.yaml", "kp").size() *
                      gridValues(outDir() / "full" / "specs" / "puma_track.yaml", "eps").size() *
                      gridValues(outDir() / "full" / "specs" / "puma_track.yaml", "payload")
                          .size()) *
                  16;
              const std::string w = m[1];
              const double hours = full * cpu / cases / 3600;
              return w == "cases"        ? cases
                     : w == "sweeps"     ? 5.0
                     : w == "failed"     ? failed
                     : w == "cpu_s"      ? cpu
                     : w == "per_case_s" ? cpu / cases
                     : w == "full_cases" ? full
                     : w == "full_cpu_hours"
                         ? hours
                         : hours / std::max(1u, std::thread::hardware_concurrency());
          },
          1e-9},
         {"def\\.survive_mm", [](const M&) { return 1.0; }}},
        {"PUMA 560", "Lab 4's", "experiment-1", "1 + eps·u", "[−1, 1)", "2√kp", "1/s²"});
}

// Every case's gather file (the quick study keeps them) rerun from its sidecar, byte for byte.
TEST(RobustnessStudy, EveryRunIsRerunByteForByteFromItsSidecar) {
    EXPECT_EQ(testing::expectEveryRunRerunsWithTheCommand(outDir() / "sweeps", 2), 180);
}

TEST(RobustnessStudy, ATableWithABrokenRowIsOneError) {
    const std::string table = readText(study().sweeps[0].table_path);
    const std::string broken = table.substr(0, table.find('\n', table.find('\n') + 1)) + ",1\n";
    try {
        summarizeSweep(broken, "puma_track");
        ADD_FAILURE() << "accepted a row with an extra field";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("row 1 has"), std::string::npos) << e.what();
    }
}

TEST(RobustnessStudy, CrossingInterpolatesTheFirstFallThroughOne) {
    EXPECT_DOUBLE_EQ(crossing({0, 1, 2}, {3, 2, 0.5}), 1 + 1.0 / 1.5);
    EXPECT_TRUE(std::isnan(crossing({0, 1, 2}, {3, 2, 1.5})));
    EXPECT_EQ(crossing({0, 1}, {0.5, 2}), 0);
}

TEST(RobustnessStudy, FiguresTablesAndReportAreComplete) {
    expectValidPlots(study().plots);
    EXPECT_EQ(study().plots.size(), 6u) << "three figures, PNG and SVG";
    const std::string md = readText(study().report_md), html = readText(study().report_html);
    for (const char* part :
         {"## Findings", "**Payload.**", "**Link errors.**", "**What \"equal gains\" compares.**",
          "**The feed-forward's share.**", "**Which gains survive.**", "**Size.**", "## Gains",
          "## Running it on a cluster", "scripts/slurm/submit.sh", "| parameter | value | source |",
          "| feed-forward a_d | off (4 runs); on (1 runs) |",
          "| non-dynamic stiffness (nstiffness) | unit (4 runs); lambda (1 runs) |"})
        EXPECT_NE(md.find(part), std::string::npos) << part;
    EXPECT_EQ(md.find("nan"), std::string::npos) << "every number computed";
    EXPECT_EQ(inlineSvgCount(html), 3u);
    for (const char* f :
         {"gains.csv", "puma_track_cells.csv", "puma_ntrack_cells.csv",
          "puma_ntrack_lambda_cells.csv", "puma_track_ff_cells.csv", "fr3_track_cells.csv"})
        EXPECT_TRUE(fs::exists(outDir() / f)) << f;
}

// Run again into the same folder: every row is kept (their files untouched), and the report is
// the same.
TEST(RobustnessStudy, RunAgainItOnlyAnalyses) {
    const std::string md = readText(study().report_md);
    const fs::path row = outDir() / "sweeps" / "puma_track" / "cases" / "case-00000.csv";
    const auto written = fs::last_write_time(row);
    RobustnessStudyOptions o;
    o.out_dir = outDir().string();
    o.quick = true;
    std::ostringstream progress;
    runRobustnessStudy(o, progress);
    EXPECT_EQ(fs::last_write_time(row), written);
    EXPECT_EQ(readText(study().report_md), md);
}

// --specs-only writes the full study's specs, which load as sweeps of the stated size.
TEST(RobustnessStudy, TheFullStudysSpecsAreWhatItSays) {
    RobustnessStudyOptions o;
    o.out_dir = (outDir() / "full").string();
    o.specs_only = true;
    std::ostringstream progress;
    const RobustnessStudyResult r = runRobustnessStudy(o, progress);
    long total = 0;
    for (const RobustnessSweep& w : r.sweeps) {
        const sweep::Spec spec = sweep::loadSpec(w.spec_path);
        EXPECT_EQ(sweep::caseCount(spec), 2112) << w.name;
        EXPECT_EQ(readText(w.spec_path).find("keep_gather"), std::string::npos) << w.name;
        // The report's method sentence: every case under dopri5 (osclab's fast path).
        EXPECT_NE(readText(w.spec_path).find("settings: [\"integrator dopri5 1e-06\""),
                  std::string::npos)
            << w.name;
        total += sweep::caseCount(spec);
        EXPECT_FALSE(fs::exists(fs::path(w.table_path).parent_path())) << "nothing ran";
    }
    EXPECT_EQ(total, r.full_cases);
}

// The program: bad arguments are one line and exit code 2; --help is the usage.
TEST(RobustnessStudy, TheProgramSaysWhatIsWrongInOneLine) {
    const std::string program =
        (fs::path(OSCLAB_BINARY).parent_path() / "study_robustness").string();
    for (const char* args : {"--jobs 0", "--jobs x", "--out", "--frob"}) {
        const testing::CommandResult r = testing::runProgram(program, args);
        EXPECT_EQ(r.code, 2) << args;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    }
    const testing::CommandResult help = testing::runProgram(program, "--help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("usage: study_robustness"), std::string::npos);
}

// A controller of one's own beside the built-ins (--controllers LIB --controller NAME): the test
// plugin's plugtrack, the lab's track on the public interface, run as its own sweep puma_plugtrack
// (the built-ins' rows kept, resumed): its table is puma_track's byte for byte, and it is in
// every table and figure. Last in the file: it rewrites the study's report with the new sweep.
TEST(RobustnessStudy, AControllerOfOnesOwnRunsBesideTheBuiltIns) {
    study();
    RobustnessStudyOptions o;
    o.out_dir = outDir().string();
    o.quick = true;
    o.controllers = OSCLAB_TEST_PLUGIN;
    o.controller = "plugtrack";
    std::ostringstream progress;
    const RobustnessStudyResult r = runRobustnessStudy(o, progress);
    ASSERT_EQ(r.sweeps.size(), 6u);
    const RobustnessSweep& mine = r.sweeps.back();
    EXPECT_EQ(mine.name, "puma_plugtrack");
    EXPECT_EQ(mine.failed, 0);
    EXPECT_EQ(readText(mine.table_path), readText(r.sweeps.front().table_path))
        << "the plugin's track differs from the built-in track";
    EXPECT_EQ(r.cells.size(), 6u * 3 * 2 * 3);
    const std::string md = readText(r.report_md);
    EXPECT_NE(md.find("kit PUMA 560, plugtrack"), std::string::npos);
    const std::string spec = readText(mine.spec_path);
    EXPECT_NE(spec.find("controllers: [\"" + std::string(OSCLAB_TEST_PLUGIN) + "\"]"),
              std::string::npos)
        << spec;
    bool in_heat_map = false;
    for (const std::string& f : r.plots) in_heat_map = in_heat_map || f.find("heat") != f.npos;
    EXPECT_TRUE(in_heat_map);
    EXPECT_TRUE(fs::exists(outDir() / "plots" / "heat_puma_plugtrack.dat"));
    // A name the plugin does not declare: one line, nothing run.
    o.controller = "nosuch";
    EXPECT_THROW(runRobustnessStudy(o, progress), std::invalid_argument);
}

}  // namespace
}  // namespace osclab::robustness_study_tests
