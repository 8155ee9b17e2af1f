// Parameter sweeps (src/sweep/): the spec's cases are a pure function of the spec and the index
// (grid order, stable seeds, draws from the stated distributions), a bad spec is one line, and
// the merged table is byte-identical whether the sweep runs whole, in shards, in job processes,
// resumed, through GNU parallel, or as a Slurm job array on a loopback cluster; a failed case is a
// row with its error, never a lost sweep.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "support/Fixtures.h"
#include "support/LoopbackCluster.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"
#include "sweep/SweepSpec.h"

namespace osclab::testing {
namespace {

std::string writeSpec(const std::string& dir, const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
}

std::string holdScript(const std::string& dir) {
    std::ofstream(dir + "/hold.osc") << "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\n"
                                        "startgather hold.csv 100\nwait 0.3\nstopgather\n";
    return "script: hold.osc\n";
}

TEST(SweepSpec, CasesArePureFunctionsOfTheSpecAndTheIndex) {
    const std::string dir = tempDir("sweep_spec");
    const std::string spec_path =
        writeSpec(dir, "s.yaml",
                  holdScript(dir) +
                      "seed: 11\nsamples: 3\nparameters:\n  - {name: a, values: [1, 2]}\n"
                      "  - {name: b, range: [0, 1, 0.5]}\n  - {name: u, uniform: [2, 3]}\n"
                      "lines: [\"kp {a} op\", \"kv {b}{u} op\"]\n");
    const sweep::Spec spec = sweep::loadSpec(spec_path);
    ASSERT_EQ(sweep::caseCount(spec), 2 * 3 * 3);
    std::set<std::uint64_t> seeds;
    for (long i = 0; i < sweep::caseCount(spec); ++i) {
        const sweep::Case c = sweep::makeCase(spec, i);
        // grid last-fastest, then the sample: a = i / 9, b = (i / 3) % 3
        EXPECT_EQ(c.values[0], 1.0 + static_cast<double>(i / 9));
        EXPECT_EQ(c.values[1], 0.5 * static_cast<double>((i / 3) % 3));
        EXPECT_GE(c.values[2], 2.0);
        EXPECT_LT(c.values[2], 3.0);
        EXPECT_EQ(c.lines[0], "kp " + sweep::formatValue(c.values[0]) + " op");
        seeds.insert(c.seed);
        // the same case again, from a spec loaded again
        const sweep::Case again = sweep::makeCase(sweep::loadSpec(spec_path), i);
        EXPECT_EQ(again.seed, c.seed);
        EXPECT_EQ(again.values, c.values);
        EXPECT_EQ(again.lines, c.lines);
    }
    EXPECT_EQ(seeds.size(), 18u) << "every case its own seed";
    EXPECT_EQ(sweep::makeCase(spec, 5).id, "case-00005");
    EXPECT_THROW(sweep::makeCase(spec, 18), std::out_of_range);
}

// Formula parameters: paired gains (kv = 2 sqrt(kp), critical damping) and draws scaled by a
// grid parameter (a relative error of size eps), evaluated after the grid and the draws.
TEST(SweepSpec, FormulasUseTheParametersBeforeThem) {
    const std::string dir = tempDir("sweep_expr");
    const sweep::Spec spec = sweep::loadSpec(
        writeSpec(dir, "e.yaml",
                  holdScript(dir) +
                      "samples: 5\nparameters:\n  - {name: kp, values: [400, 1600]}\n"
                      "  - {name: eps, values: [0, 0.3]}\n  - {name: u, uniform: [-1, 1]}\n"
                      "  - {name: kv, expr: \"2*sqrt(kp)\"}\n  - {name: m2, expr: \"1 + eps*u\"}\n"
                      "lines: [\"kv {kv} op\", \"perturb 2 mass {m2}\"]\n"));
    ASSERT_EQ(sweep::caseCount(spec), 2 * 2 * 5) << "formulas are no grid";
    for (long i = 0; i < sweep::caseCount(spec); ++i) {
        const sweep::Case c = sweep::makeCase(spec, i);
        EXPECT_EQ(c.values[3], 2 * std::sqrt(c.values[0]));
        EXPECT_EQ(c.values[4], 1 + c.values[1] * c.values[2]);
        if (c.values[1] == 0) {
            EXPECT_EQ(c.values[4], 1.0);
        }
        EXPECT_EQ(c.lines[0], "kv " + sweep::formatValue(c.values[3]) + " op");
    }
    const std::string ok = holdScript(dir) + "parameters:\n  - {name: a, values: [1]}\n";
    const std::pair<std::string, std::string> bad[] = {
        {ok + "  - {name: b, expr: \"2*c\"}\n", "(b).expr '2*c': Unexpected token \"c\""},
        {ok + "  - {name: b, expr: \"c\"}\n  - {name: c, values: [1]}\n",
         "a formula may use the parameters before it"},
        {ok + "  - {name: b, expr: \"2*(a\"}\n", "(b).expr '2*(a': "},
    };
    int k = 0;
    for (const auto& [text, message] : bad) {
        try {
            sweep::loadSpec(writeSpec(dir, "bad" + std::to_string(k++) + ".yaml", text));
            ADD_FAILURE() << "accepted: " << text;
        } catch (const sweep::SpecError& e) {
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
    }
}

// Normal draws have the stated mean and deviation (4000 cases, to 4 standard errors).
TEST(SweepSpec, NormalDrawsHaveTheirMeanAndDeviation) {
    const std::string dir = tempDir("sweep_normal");
    const sweep::Spec spec = sweep::loadSpec(writeSpec(
        dir, "n.yaml",
        holdScript(dir) + "samples: 4000\nparameters:\n  - {name: x, normal: [1.5, 0.2]}\n"));
    double sum = 0, sq = 0;
    const long n = sweep::caseCount(spec);
    for (long i = 0; i < n; ++i) {
        const double x = sweep::makeCase(spec, i).values[0];
        sum += x;
        sq += x * x;
    }
    const double count = static_cast<double>(n);
    const double mean = sum / count, sd = std::sqrt(sq / count - mean * mean);
    EXPECT_NEAR(mean, 1.5, 4 * 0.2 / std::sqrt(count));
    EXPECT_NEAR(sd, 0.2, 4 * 0.2 / std::sqrt(2.0 * count));
}

TEST(SweepSpec, ABadSpecIsOneLine) {
    const std::string dir = tempDir("sweep_bad");
    const std::string ok = holdScript(dir);
    const std::pair<std::string, std::string> bad[] = {
        {"parameters: []\n", "no script:"},
        {"script: missing.osc\n", "script: cannot find"},
        {ok + "colour: red\n", "unknown entry 'colour'"},
        {ok + "parameters:\n  - {name: a, range: [1, 0, 1]}\n", "needs from <= to and step > 0"},
        {ok + "parameters:\n  - {name: a, values: [1, x]}\n", "expected a number"},
        {ok + "parameters:\n  - {name: a, values: [1]}\n  - {name: a, values: [2]}\n",
         "parameter 'a' is named twice"},
        {ok + "parameters:\n  - {name: a, uniform: [3, 2]}\n", "needs lo < hi"},
        {ok + "lines: [\"kp {b}\"]\n", "'{b}' is not a parameter"},
        {ok + "parameters: [\n", "line "},
        // Issue 26: a wrong type is one line naming the entry and the type (it ran, or was
        // yaml-cpp's "bad conversion", exit 1).
        {ok + "parameters:\n  - {name: kp, values: [1]}\nlines: \"kp {kp} op\"\n",
         "lines: expected a list of strings"},
        {ok + "settings: \"kp -5 op\"\n", "settings: expected a list of strings"},
        {ok + "settings: [[kp, -5]]\n", "settings[0]: expected a string"},
        {ok + "seed: abc\n", "seed: expected a whole number"},
        {ok + "seed: -1\n", "seed: expected a whole number"},
        {ok + "samples: many\n", "samples: expected a whole number in [1, 1000000]"},
        {ok + "keep_gather: maybe\n", "keep_gather: expected true or false"},
        {"script: [a, b]\n", "script: expected a string"},
        {"script: .\n", "is a folder, not a script"},
        {ok + "parameters:\n  - {name: a, values: [1], range: [1, 2, 1]}\n",
         "give one of values, range, uniform, normal and expr"},
        {ok + "parameters:\n  - {name: a, values: [1], colour: red}\n", "unknown key 'colour'"},
        {ok + "seed: 1\nseed: 2\n", "'seed' is written twice"},
        {ok + "parameters:\n  - {name: a, name: b, values: [1]}\n", "'name' is written twice"},
        {ok + "parameters:\n  - {name: \"k\\np\", values: [1]}\n", "'k\\np' is not a name"},
        {ok + "parameters:\n  - {name: 2x, values: [1]}\n", "'2x' is not a name"},
        {ok + "settings: [\"load other.osc\"]\n", "load changes the session's files"},
        {ok + "lines: [\"startgather /tmp/x.csv\"]\n", "startgather to an absolute path"},
        {ok + "lines: [\"startgather ../x.csv\"]\n", "startgather outside the case's folder"},
        {ok + "settings: [quit]\n", "quit changes the session's files"},
        {ok + "case_timeout: 0\n", "case_timeout: expected seconds in (0, 1e6]"},
        {ok + "case_timeout: [1]\n", "case_timeout: expected a number"},
        {ok + "base: [a]\n", "base: expected a string"},
    };
    int k = 0;
    for (const auto& [text, message] : bad) {
        const std::string path = writeSpec(dir, "bad" + std::to_string(k++) + ".yaml", text);
        try {
            sweep::loadSpec(path);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const sweep::SpecError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(message), std::string::npos) << what;
            EXPECT_EQ(what.rfind(path, 0), 0u) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
            EXPECT_EQ(what.find("yaml-cpp"), std::string::npos) << what;
        }
        const CommandResult r = runOsclab("sweep " + path + " --out " + dir + "/out");
        EXPECT_EQ(r.code, 2) << text;
    }
}

// The commands that change a session's files run when the spec opts in.
TEST(SweepSpec, SessionCommandsNeedTheSpecsConsent) {
    const std::string dir = tempDir("sweep_consent");
    const std::string path =
        writeSpec(dir, "s.yaml",
                  holdScript(dir) +
                      "settings: [\"load other.osc\", \"startgather /tmp/x.csv\"]\n"
                      "allow_session_commands: true\n");
    const sweep::Spec spec = sweep::loadSpec(path);
    EXPECT_TRUE(spec.allow_session_commands);
    EXPECT_EQ(spec.settings.size(), 2u);
}

// The paths that need other programs: the table they produced, or none after saying in `skipped`
// why they could not run.
std::string skipped;

std::optional<std::string> gnuParallelTable(const std::string& spec, const std::string& dir) {
    // std::system: a shell is the point here (docs/sweeps.md's GNU parallel one-liner, as a user
    // types it); its words are this test's own temporary paths.
    if (std::system("parallel --version > /dev/null 2>&1") != 0) {
        skipped += "GNU parallel is not installed (scripts/setup.sh installs it). ";
        return std::nullopt;
    }
    const std::string line = "parallel --will-cite " + std::string(OSCLAB_BINARY) + " sweep " +
                             spec + " --out " + dir +
                             "/gnu --shard {}/4 ::: 0 1 2 3 > /dev/null 2>&1";
    std::system(line.c_str());
    EXPECT_EQ(runOsclab("sweep merge " + dir + "/gnu --out " + dir + "/gnu.csv").code, 0);
    return readAll(dir + "/gnu.csv");
}

// Submits the sweep to a loopback Slurm cluster as a 4-task array and a dependent merge job,
// waits for the merge, and stops every daemon the cluster started.
std::optional<std::string> slurmArrayTable(const std::string& spec, const std::string& dir) {
    LoopbackCluster cluster(dir + "/cluster");
    if (!cluster.up()) {
        skipped += "Slurm: the loopback cluster did not start: " + cluster.error();
        return std::nullopt;
    }
    EXPECT_EQ(cluster.pids().size(), 3u) << "munged, slurmctld, slurmd";
    // A folder with % (Slurm expands %x, %j in the job's paths: every task failed to launch)
    // and a spec named like an option are refused in one line, exit 2, before any sbatch.
    const std::string submit = "OSCLAB=" + std::string(OSCLAB_BINARY) + " " + OSCLAB_SOURCE_DIR +
                               "/scripts/slurm/submit.sh ";
    const CommandResult pct = cluster.run(submit + spec + " '" + dir + "/slurm%x%j' 2");
    EXPECT_EQ(pct.code, 2) << pct.err;
    EXPECT_NE(pct.err.find("choose a name without %"), std::string::npos) << pct.err;
    EXPECT_EQ(std::count(pct.err.begin(), pct.err.end(), '\n'), 1) << pct.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/slurm%x%j"));
    std::filesystem::copy_file(spec, dir + "/-s.yaml");
    const CommandResult dash = cluster.run("sh -c 'cd " + dir + " && " + submit + "-s.yaml d 2'");
    EXPECT_EQ(dash.code, 2) << dash.err;
    EXPECT_NE(dash.err.find("usage:"), std::string::npos) << dash.err;
    EXPECT_NE(dash.err.find("./-s.yaml"), std::string::npos) << dash.err;
    EXPECT_EQ(std::count(dash.err.begin(), dash.err.end(), '\n'), 1) << dash.err;
    const CommandResult submitted =
        cluster.run("OSCLAB=" + std::string(OSCLAB_BINARY) + " " + OSCLAB_SOURCE_DIR +
                    "/scripts/slurm/submit.sh " + spec + " " + dir + "/slurm 4");
    EXPECT_EQ(submitted.code, 0) << submitted.err;
    std::istringstream ids(submitted.out);
    std::string word, array, merge;
    ids >> word >> array >> word >> merge;
    if (submitted.code != 0 || merge.empty()) return "";  // not the table: the test fails
    EXPECT_EQ(cluster.waitForJob(merge, std::chrono::seconds(120)), "COMPLETED")
        << "merge job " << merge << " of array " << array;
    for (int task = 0; task < 4; ++task) {
        const std::string log =
            readAll(dir + "/slurm/slurm-" + array + "_" + std::to_string(task) + ".out");
        EXPECT_NE(log.find("2 cases in this shard"), std::string::npos)
            << "task " << task << ": " << log;
    }
    EXPECT_TRUE(cluster.stop()) << "a daemon outlived loopback-cluster.sh stop";
    return readAll(dir + "/slurm/table.csv");
}

// One small sweep (a hold on the PUMA under an unmodelled payload, two gains, random link-2
// mass errors; 8 cases, one of them failing), run every way.
TEST(Sweep, TheMergedTableIsTheSameHoweverTheSweepRuns) {
    const std::string dir = tempDir("sweep_run");
    const std::string spec = writeSpec(
        dir, "s.yaml",
        holdScript(dir) +
            "seed: 7\nsamples: 2\nsettings: [\"integrator rkm 1e-5\"]\nparameters:\n"
            "  - {name: payload, values: [0, 2]}\n  - {name: kp, values: [100, -400]}\n"
            "  - {name: mass2, uniform: [0.7, 1.3]}\n"
            "lines: [\"payload {payload}\", \"perturb 2 mass {mass2}\", \"kp {kp} op\"]\n");
    auto sweep = [&](const std::string& args) { return runOsclab("sweep " + spec + " " + args); };
    const CommandResult whole = sweep("--out " + dir + "/whole");
    EXPECT_EQ(whole.code, 1) << "the kp = -400 cases fail: " << whole.err;
    EXPECT_NE(whole.err.find("[8/8] cases"), std::string::npos) << whole.err;
    const std::string table = readAll(dir + "/whole/table.csv");
    std::istringstream rows(table);
    int ok = 0, failed = 0, lines = 0;
    for (std::string row; std::getline(rows, row); ++lines) {
        ok += row.find(",ok,") != std::string::npos;
        failed += row.find(",error,") != std::string::npos;
    }
    EXPECT_EQ(lines, 9);
    EXPECT_EQ(ok, 4);
    EXPECT_EQ(failed, 4);
    EXPECT_NE(table.find("kp: -400 is outside the allowed range"), std::string::npos) << table;

    for (int s = 0; s < 3; ++s)
        sweep("--out " + dir + "/shards --shard " + std::to_string(s) + "/3");
    EXPECT_EQ(runOsclab("sweep merge " + dir + "/shards --out " + dir + "/shards.csv").code, 0);
    EXPECT_EQ(readAll(dir + "/shards.csv"), table);
    // The wall times, apart from the table: one per case, in case order, each > 0.
    std::istringstream walls(readAll(dir + "/shards.walls.csv"));
    std::string wall_row;
    std::getline(walls, wall_row);
    EXPECT_EQ(wall_row, "case,wall_s");
    for (int k = 0; k < 8; ++k) {
        ASSERT_TRUE(std::getline(walls, wall_row));
        EXPECT_EQ(wall_row.substr(0, 11), "case-0000" + std::to_string(k) + ",");
        EXPECT_GT(std::stod(wall_row.substr(11)), 0) << wall_row;
    }
    EXPECT_FALSE(std::getline(walls, wall_row));
    EXPECT_TRUE(std::filesystem::exists(dir + "/whole/table.walls.csv"));

    EXPECT_EQ(sweep("--out " + dir + "/jobs --jobs 2").code, 1);
    EXPECT_EQ(readAll(dir + "/jobs/table.csv"), table);

    // Resume: nothing is run again, and a lost row is run again.
    std::remove((dir + "/jobs/cases/case-00003.csv").c_str());
    const CommandResult resumed = sweep("--out " + dir + "/jobs --resume");
    EXPECT_NE(resumed.out.find("8 cases in this shard, 7 already done"), std::string::npos)
        << resumed.out;
    EXPECT_EQ(readAll(dir + "/jobs/table.csv"), table);

    // Shards in separate directories, one missing: merge says which.
    sweep("--out " + dir + "/a --shard 0/2");
    const CommandResult partial = runOsclab("sweep merge " + dir + "/a --out " + dir + "/p.csv");
    EXPECT_EQ(partial.code, 1);
    EXPECT_NE(partial.err.find("4 of 8 cases have no row (case 1, 3, 5, 7)"), std::string::npos)
        << partial.err;
    sweep("--out " + dir + "/b --shard 1/2");
    EXPECT_EQ(runOsclab("sweep merge " + dir + "/a " + dir + "/b --out " + dir + "/ab.csv").code,
              0);
    EXPECT_EQ(readAll(dir + "/ab.csv"), table);

    // GNU parallel drives four shards into one directory (docs/sweeps.md's one-liner), and a
    // Slurm job array of four tasks and its merge job (scripts/slurm/submit.sh) do the same.
    const std::optional<std::string> gnu = gnuParallelTable(spec, dir);
    const std::optional<std::string> slurm = slurmArrayTable(spec, dir);
    if (gnu) {
        EXPECT_EQ(*gnu, table);
    }
    if (slurm) {
        EXPECT_EQ(*slurm, table);
    }
    if (!gnu || !slurm) GTEST_SKIP() << skipped;
}

// A sweep of a controller of one's own from a plugin (`controllers:` in the spec): the same
// table whole, in shards and with --jobs 2, each case's mode the plugin's; a plugin that does
// not load is one line before any case runs.
TEST(Sweep, APluginControllersSweepIsTheSameTableHoweverItRuns) {
    const std::string dir = tempDir("sweep_plugin");
    std::ofstream(dir + "/track.osc") << "startgather t.csv 100\nwait 1.2\nstopgather\n";
    const std::string spec =
        writeSpec(dir, "s.yaml",
                  "script: track.osc\ncontrollers: [\"" + std::string(OSCLAB_TEST_PLUGIN) +
                      "\"]\nkeep_gather: true\nparameters:\n  - {name: x, values: [0.8, 0.9]}\n"
                      "  - {name: kp, values: [100, 400]}\n"
                      "lines: [\"torqlim off\", \"setx 0.4 0.2 0.7 0.8 0 0.6 0\", \"kp {kp} op\",\n"
                      "        \"plugtrack {x} -0.2 -0.1 0.5 0.5 0.5 0.5\"]\n");
    auto sweep = [&](const std::string& args) { return runOsclab("sweep " + spec + " " + args); };
    const CommandResult whole = sweep("--out " + dir + "/whole");
    ASSERT_EQ(whole.code, 0) << whole.err;
    const std::string table = readAll(dir + "/whole/table.csv");
    EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 5) << table;
    EXPECT_EQ(table.find(",error,"), std::string::npos) << table;
    const std::string gather = readAll(dir + "/whole/runs/case-00003/t.csv");
    EXPECT_NE(gather.find(",plugtrack,"), std::string::npos);
    for (int k = 0; k < 2; ++k)
        EXPECT_EQ(sweep("--out " + dir + "/shards --shard " + std::to_string(k) + "/2").code, 0);
    EXPECT_EQ(runOsclab("sweep merge " + dir + "/shards --out " + dir + "/shards.csv").code, 0);
    EXPECT_EQ(readAll(dir + "/shards.csv"), table);
    EXPECT_EQ(sweep("--out " + dir + "/jobs --jobs 2").code, 0);
    EXPECT_EQ(readAll(dir + "/jobs/table.csv"), table);
    // A library that is not a plugin: one line, exit 2, no case run.
    const CommandResult bad = runOsclab("sweep " + spec + " --out " + dir + "/bad --controllers " +
                                        std::string(OSCLAB_DATA_LIBRARY));
    EXPECT_EQ(bad.code, 2) << bad.err;
    EXPECT_NE(bad.err.find("not an osclab controller plugin"), std::string::npos) << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad/cases"));
}

// A spec or script edited since a directory's rows were written is another sweep: its rows are
// not mixed in (runSweep and merge refuse the directory).
TEST(Sweep, AnEditedSpecIsAnotherSweep) {
    const std::string dir = tempDir("sweep_edited");
    const std::string spec = writeSpec(dir, "s.yaml",
                                       holdScript(dir) +
                                           "parameters:\n  - {name: kp, values: [100]}\n"
                                           "lines: [\"kp {kp} op\"]\n");
    EXPECT_EQ(runOsclab("sweep " + spec + " --out " + dir + "/out").code, 0);
    std::ofstream(dir + "/hold.osc", std::ios::app) << "# edited\n";
    const CommandResult r = runOsclab("sweep " + spec + " --out " + dir + "/out --resume");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("holds another sweep"), std::string::npos) << r.err;
    // ... and says how to go on: another folder, or this one removed.
    EXPECT_NE(r.err.find("give another --out, or remove " + dir + "/out"), std::string::npos)
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Sweep, BadArgumentsAreOneLine) {
    const std::string dir = tempDir("sweep_args");
    const std::string spec = writeSpec(dir, "s.yaml", holdScript(dir));
    for (const std::string& args :
         {std::string(), spec, spec + " --out x --shard 3/2", spec + " --out x --jobs 0",
          spec + " --out x --frob", std::string("merge --out x.csv")}) {
        const CommandResult r = runOsclab("sweep " + args);
        EXPECT_EQ(r.code, 2) << args;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    }
    EXPECT_EQ(runOsclab("sweep --help").code, 0);
}

}  // namespace
}  // namespace osclab::testing
