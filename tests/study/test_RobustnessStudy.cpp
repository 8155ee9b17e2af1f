// The robustness study, reduced (--quick, 108 cases): every case runs; the cells are the tables'
// medians (recounted here from the rows by separate code); the physics the report states holds
// in the numbers (the statics of the unmodelled weight predict where the runs end, errors grow
// with the payload and the link errors and fall with the gain, track beats ntrack case by case);
// the study resumes without running a case again; the specs of the full study are what it says.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "study/RobustnessStudy.h"
#include "support/RunCommand.h"
#include "support/StudyChecks.h"
#include "sweep/SweepSpec.h"

namespace osclab {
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

// The rows of a table as column name -> text, read with the plain comma split (ok rows hold no
// quoted error text).
std::vector<std::map<std::string, std::string>> rows(const std::string& table_path) {
    std::istringstream in(readText(table_path));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    for (std::istringstream h(line); std::getline(h, line, ',');) header.push_back(line);
    std::vector<std::map<std::string, std::string>> out;
    while (std::getline(in, line)) {
        std::map<std::string, std::string> r;
        std::istringstream f(line);
        for (const std::string& name : header) std::getline(f, r[name], ',');
        out.push_back(r);
    }
    return out;
}

const double kKp[] = {400, 1600, 6400}, kEps[] = {0, 0.3}, kPayload[] = {0, 2.5, 5};
const char* const kSweepNames[] = {"puma_track", "puma_ntrack", "fr3_track"};

TEST(RobustnessStudy, EveryCaseRuns) {
    ASSERT_EQ(study().sweeps.size(), 3u);
    for (const RobustnessSweep& w : study().sweeps) {
        EXPECT_EQ(w.cases, 36) << w.name;
        EXPECT_EQ(w.failed, 0) << w.name;
        EXPECT_EQ(rows(w.table_path).size(), 36u) << w.name;
        EXPECT_GT(w.cpu_seconds, 0) << w.name;
    }
    EXPECT_EQ(study().cells.size(), 3u * 3 * 2 * 3);
    EXPECT_EQ(study().full_cases, 6336);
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
        // The link errors add to every error; track's own error without them is integration
        // error and the hold's, far below.
        const double factor = std::string(s).find("ntrack") == std::string::npos ? 100 : 1;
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
    EXPECT_NE(md.find("track does not stop beating ntrack anywhere in this range"),
              std::string::npos);
    EXPECT_NE(md.find("36 of 36 paired cases"), std::string::npos);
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
    for (const char* part : {"## Findings", "**Payload.**", "**Link errors.**",
                             "**The crossover.**", "**Which gains survive.**", "**Size.**",
                             "## Gains", "## Running it on a cluster", "scripts/slurm/submit.sh"})
        EXPECT_NE(md.find(part), std::string::npos) << part;
    EXPECT_EQ(md.find("nan"), std::string::npos) << "every number computed";
    EXPECT_EQ(inlineSvgCount(html), 3u);
    for (const char* f :
         {"gains.csv", "puma_track_cells.csv", "puma_ntrack_cells.csv", "fr3_track_cells.csv"})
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

}  // namespace
}  // namespace osclab
