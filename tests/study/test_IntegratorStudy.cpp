// The integrator study, reduced (--quick, three integrators, a short wall-time cap): its
// reference confirmed, convergence where it must be, its bookkeeping recomputed by a separate
// path (the Simulation API instead of the shell), the cheapest-run table consistent with the
// runs, a capped run reported, and its figures and report complete.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "model/ModelFile.h"
#include "session/Session.h"
#include "shell/RunScript.h"
#include "simulation/Simulation.h"
#include "study/IntegratorParts.h"
#include "study/IntegratorStudy.h"
#include "support/Browser.h"
#include "support/Claims.h"
#include "support/StudyChecks.h"

// A namespace of its own: the five study tests are compiled as one unity batch.
namespace osclab::integrator_study_tests {
namespace {

namespace fs = std::filesystem;
using testing::expectValidPlots;
using testing::inlineSvgCount;
using testing::readText;

const std::vector<std::string> kIntegrators = {"rkm", "cvode-adams", "euler"};

const IntegratorStudyResult& study() {
    static const IntegratorStudyResult r = [] {
        IntegratorStudyOptions o;
        o.out_dir =
            (fs::path(::testing::TempDir()) / ("integrators_" + std::to_string(getpid()))).string();
        o.quick = true;
        o.integrators = kIntegrators;
        o.cap_seconds = 3.0;
        std::ostringstream progress;
        IntegratorStudyResult res = runIntegratorStudy(o, progress);
        EXPECT_NE(progress.str().find("[18/18] track euler 1e-09"), std::string::npos)
            << progress.str();
        return res;
    }();
    return r;
}

const IntegratorRun& run(const std::string& scenario, const std::string& integrator,
                         double accuracy) {
    for (const IntegratorRun& r : study().runs)
        if (r.scenario == scenario && r.integrator == integrator &&
            std::abs(r.accuracy / accuracy - 1) < 1e-9)
            return r;
    throw std::runtime_error("no run " + scenario + " " + integrator);
}

// ---- every number of the report, recomputed from its tables by the test's own code ---------

// A table the study wrote, as rows of name -> text.
std::vector<std::map<std::string, std::string>> table(const std::string& name) {
    return testing::tableRows(fs::path(study().report_md).parent_path() / name);
}

double disagreement(const std::string& scenario) {
    for (const auto& r : table("references.csv"))
        if (r.at("scenario") == scenario) return std::stod(r.at("disagreement along the run"));
    return std::nan("");
}

// The final error of a run as a number: "<= X (reference)" is below X.
double finalError(const std::map<std::string, std::string>& r) {
    const std::string e = r.at("final-state error");
    return e.rfind("<= ", 0) == 0 ? 0.0 : std::stod(e);
}

TEST(IntegratorStudy, EveryClaimOfTheReportIsRecomputedFromItsTables) {
    using M = std::smatch;
    const auto runs = table("runs.csv");
    auto eligible = [&](const std::string& sc, double level) {
        std::vector<std::map<std::string, std::string>> v;
        for (const auto& r : runs)
            if (r.at("scenario") == sc && r.at("status") == "ok" && finalError(r) <= level)
                v.push_back(r);
        return v;
    };
    auto find = [&](const std::string& sc, const std::string& n, const std::string& acc) {
        for (const auto& r : runs)
            if (r.at("scenario") == sc && r.at("integrator") == n && r.at("accuracy") == acc)
                return r;
        ADD_FAILURE() << "no run " << sc << " " << n << " " << acc;
        return runs.front();
    };
    testing::checkClaims(
        fs::path(study().report_md).parent_path(),
        {// an error level the study names: resolved by the reference (10 times its disagreement)
         {"int\\.(float|track)\\.level\\.(.+)",
          [&](const M& m) {
              const double level = std::stod(m[2]);
              return level >= 10 * disagreement(m[1]) ? level : std::nan("");
          }},
         // the cheapest run's wall time is the least among the runs reaching the level
         {"int\\.(float|track)\\.best\\.([^.]+\\.?[^.]*)\\.([a-z0-9-]+)\\.(1e-\\d+)\\.wall",
          [&](const M& m) {
              double least = 1e300;
              for (const auto& r : eligible(m[1], std::stod(m[2])))
                  least = std::min(least, std::stod(r.at("wall time (s)")));
              return least;
          }},
         {"int\\.(float|track)\\.best\\.([^.]+\\.?[^.]*)\\.([a-z0-9-]+)\\.(1e-\\d+)\\.evaluations",
          [&](const M& m) { return std::stod(find(m[1], m[3], m[4]).at("evaluations")); }},
         {"int\\.(float|track)\\.best\\.([^.]+\\.?[^.]*)\\.([a-z0-9-]+)\\.(1e-\\d+)\\.accuracy",
          [&](const M& m) { return std::stod(m[4]); }},
         {"int\\.(float|track)\\.stopped",
          [&](const M& m) {
              double n = 0;
              for (const auto& r : runs)
                  n += r.at("scenario") == m.str(1) && r.at("status") != "ok" &&
                       r.at("status").rfind("not run", 0) != 0;
              return n;
          }},
         {"int\\.tightest",
          [&](const M&) {
              double t = 1;
              for (const auto& r : runs) t = std::min(t, std::stod(r.at("accuracy")));
              return t;
          }},
         {"int\\.(float|track)\\.energy_(min|max)",
          [&](const M& m) {
              double lo = 1e300, hi = 0;
              for (const auto& r : runs)
                  if (r.at("scenario") == m.str(1) && r.at("status") == "ok" &&
                      r.at("accuracy") == "1e-09") {
                      lo = std::min(lo, std::stod(r.at("peak energy residual (J)")));
                      hi = std::max(hi, std::stod(r.at("peak energy residual (J)")));
                  }
              return m[2] == "min" ? lo : hi;
          }},
         // the track scenario runs to the end of experiment 1's spline: 1.5 |A − B| / vmax
         {"int\\.track\\.ticks",
          [&](const M&) { return std::round(1.5 * std::sqrt(1.05) / 0.3 * 1000); }},
         {"int\\.track\\.([a-z0-9-]+)\\.loosest_steps",
          [&](const M& m) {
              for (const auto& r : runs)  // the first (loosest) accuracy of the integrator
                  if (r.at("scenario") == "track" && r.at("integrator") == m.str(1) &&
                      r.at("status") == "ok")
                      return std::stod(r.at("steps"));
              return std::nan("");
          }},
         {"int\\.track\\.([a-z0-9-]+)\\.more_steps_from",
          [&](const M& m) {
              double loosest = 0;
              for (const auto& r : runs) {
                  if (r.at("scenario") != "track" || r.at("integrator") != m.str(1) ||
                      r.at("status") != "ok")
                      continue;
                  if (loosest == 0) {
                      loosest = std::stod(r.at("steps"));
                  } else if (std::stod(r.at("steps")) > 1.05 * loosest) {
                      return std::stod(r.at("accuracy"));
                  }
              }
              return std::nan("");
          }}},
        {"PUMA 560"});
}

TEST(IntegratorStudy, ReferencesAreConfirmedByASecondIntegrator) {
    ASSERT_EQ(study().references.size(), 2u);
    for (const IntegratorReference& ref : study().references) {
        ::testing::Test::RecordProperty(ref.scenario + "_reference_disagreement",
                                        std::to_string(ref.disagreement));
        EXPECT_TRUE(ref.confirmed) << ref.scenario << " " << ref.disagreement;
        EXPECT_NE(ref.integrator, ref.check_integrator);
        EXPECT_GT(ref.disagreement, 0.0) << "two different integrators cannot agree exactly";
    }
    EXPECT_EQ(study().runs.size(), 2 * kIntegrators.size() * 3);
}

TEST(IntegratorStudy, ErrorsFallAsTheAccuracyTightens) {
    for (const std::string n : {"rkm", "cvode-adams"}) {
        const double e3 = run("float", n, 1e-3).final_error, e9 = run("float", n, 1e-9).final_error;
        EXPECT_LT(e9, e3 / 100) << n;
        EXPECT_LT(e9, 1e-4) << n;
        EXPECT_LT(run("float", n, 1e-9).energy_residual, run("float", n, 1e-3).energy_residual)
            << n;
        EXPECT_GE(run("float", n, 1e-9).evaluations, run("float", n, 1e-3).evaluations) << n;
    }
    // Under the 1 kHz servo the multistep method restarts at every tick: still convergent.
    EXPECT_LT(run("track", "cvode-adams", 1e-9).final_error,
              run("track", "cvode-adams", 1e-3).final_error);
}

// The float scenario again, through the Simulation API rather than the shell, with the same
// sampling: the study's final error and energy drift are the numbers this computes.
// Scenario (a) is built with the Session API; data/experiments/integrators/float.osc runs the
// same lines from the shell: the same settings, and the same fall, bit for bit.
TEST(IntegratorStudy, TheFloatScenarioIsItsScript) {
    const RobotModel model = loadModelFile(defaultModelPath());
    const integrators::Scenario sc = integrators::scenarios()[0];
    ASSERT_EQ(sc.name, "float");
    ASSERT_TRUE(sc.setup);
    Session api(model);
    api.setIntegrator("rkm", 1e-6);
    sc.setup(api);
    RunOptions opt;
    opt.settings = {"integrator rkm 1e-06"};
    opt.setup_only = true;
    const RunOutcome r =
        runScript(model, dataDirectory() + "/experiments/integrators/float.osc", opt);
    ASSERT_TRUE(r.ok()) << r.describe();
    Simulation &a = api.simulation(), &b = r.shell->simulation();
    EXPECT_FALSE(a.options().sampled);
    EXPECT_EQ(a.options().sampled, b.options().sampled);
    EXPECT_EQ(a.plant().frictionEnabled(a.state()), b.plant().frictionEnabled(b.state()));
    EXPECT_EQ(a.plant().torqueLimitsEnabled(a.state()), b.plant().torqueLimitsEnabled(b.state()));
    EXPECT_EQ(a.plant().jointLimitsEnabled(a.state()), b.plant().jointLimitsEnabled(b.state()));
    EXPECT_EQ(api.modeName(), r.shell->session().modeName());
    a.advance(1.0);
    b.advance(1.0);
    const Eigen::VectorXd qa = a.plant().q(a.state()), qb = b.plant().q(b.state());
    Eigen::VectorXd q0(6);
    q0 << 10, -35, 25, 20, 50, -15;
    EXPECT_GT((qa - q0 * M_PI / 180).norm(), 0.1);  // it fell
    for (Eigen::Index i = 0; i < qa.size(); ++i) {
        EXPECT_EQ(qa[i], qb[i]) << "q" << i + 1;
        EXPECT_EQ(a.plant().dq(a.state())[i], b.plant().dq(b.state())[i]) << "dq" << i + 1;
    }
}

TEST(IntegratorStudy, FloatNumbersRecomputedThroughTheSimulationApi) {
    auto final = [](const std::string& integrator, double accuracy, double* drift) {
        SimulationOptions o;
        o.integrator = integrator;
        o.accuracy = accuracy;
        o.sampled = false;
        Simulation sim(loadModelFile(defaultModelPath()), o);
        Eigen::VectorXd q(6);
        q << 10, -35, 25, 20, 50, -15;
        sim.setConfiguration(q * M_PI / 180);
        const double E0 = sim.kineticEnergy() + sim.potentialEnergy();
        *drift = 0;
        for (int i = 0; i < 100; ++i) {
            sim.advance(0.05);
            *drift = std::max(*drift, std::abs(sim.kineticEnergy() + sim.potentialEnergy() - E0));
        }
        Eigen::VectorXd x(12);
        x << sim.plant().q(sim.state()), sim.plant().dq(sim.state());
        return x;
    };
    double drift_ref = 0, drift = 0;
    const Eigen::VectorXd ref = final("rkm", 1e-13, &drift_ref);
    const Eigen::VectorXd x = final("rkm", 1e-6, &drift);
    const IntegratorRun& r = run("float", "rkm", 1e-6);
    const double error = (x - ref).cwiseAbs().maxCoeff();
    EXPECT_NEAR(r.final_error, error, 1e-6 * error);
    EXPECT_NEAR(r.energy_residual, drift, 1e-6 * drift);
}

TEST(IntegratorStudy, CheapestRunPerLevelIsConsistentWithTheRuns) {
    ASSERT_FALSE(study().best.empty());
    for (const auto& b : study().best) {
        const IntegratorRun& chosen = run(b.scenario, b.integrator, b.accuracy);
        EXPECT_TRUE(chosen.ok);
        EXPECT_LE(chosen.final_error, b.level);
        for (const IntegratorRun& r : study().runs) {
            if (r.scenario == b.scenario && r.ok && r.final_error <= b.level) {
                EXPECT_GE(r.wall, b.wall) << r.integrator << " " << r.accuracy;
            }
        }
    }
    const std::string md = readText(fs::path(study().report_md));
    EXPECT_NE(md.find("the cheapest is"), std::string::npos);
}

TEST(IntegratorStudy, ARunOverTheCapIsReportedAndTheOthersComplete) {
    const IntegratorRun& capped = run("float", "euler", 1e-9);  // millions of steps
    EXPECT_FALSE(capped.ok);
    EXPECT_NE(capped.error.find("wall-time cap"), std::string::npos) << capped.error;
    EXPECT_GT(capped.reached, 0.0);
    EXPECT_LT(capped.reached, 5.0);
    EXPECT_TRUE(run("track", "euler", 1e-3).ok);
    const std::string csv = readText(fs::path(study().report_md).parent_path() / "runs.csv");
    EXPECT_NE(csv.find("stopped at t = "), std::string::npos);
}

TEST(IntegratorStudy, PlotsAreValidAndTheReportIsComplete) {
    EXPECT_EQ(study().plots.size(), 16u);  // 2 scenarios × 4 figures × PNG and SVG
    expectValidPlots(study().plots);
    EXPECT_EQ(inlineSvgCount(readText(study().report_html)), 8u);
    const std::string md = readText(study().report_md);
    EXPECT_NE(md.find("## (a) float"), std::string::npos);
    EXPECT_NE(md.find("## (b) track"), std::string::npos);
    EXPECT_NE(md.find("confirmed"), std::string::npos);
}

// The report's 3-D views, drawn by a real browser with the frame at t = 1 s pinned.
TEST(IntegratorStudy, ReportViewsDrawInABrowser) {
    testing::expectReportViewsDrawn(study().report_md, study().report_html,
                                    "in 3-D: the reference motion", 2);
}

}  // namespace
}  // namespace osclab::integrator_study_tests
