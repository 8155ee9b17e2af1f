// `osclab run` and `osclab shell` as programs: what a user sees on stdout and stderr, the exit
// codes (0 ok, 2 bad input), and the files a run writes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "session/Gather.h"
#include "support/Fixtures.h"
#include "support/GatherChecks.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

namespace fs = std::filesystem;

std::string write(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
    return path;
}

const char* kScript =
    "# a short run\n"
    "setq 10 -30 20 0 60 0\n"
    "jpos\n"
    "jhold\n"
    "startgather g.csv 100\n"
    "wait 0.05\n"
    "stopgather\n";

TEST(RunCommand, RunsAScriptAndWritesItsGatherFile) {
    const std::string dir = tempDir("cmd_run");
    const std::string script = write(dir + "/s.osc", kScript);
    const CommandResult r = runOsclab("run " + script + " --out " + dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(r.out, "10 -30 20 0 60 0\n");
    const GatherFile g(dir + "/g.csv");
    ASSERT_EQ(g.size(), 6u);  // t = 0, 0.01, ..., 0.05
    EXPECT_NEAR(g.rows().back().t, 0.05, 1e-12);
    EXPECT_EQ(g.rows().back().mode, "jhold");
    EXPECT_TRUE(fs::exists(dir + "/g.csv.json"));
}

TEST(RunCommand, ABadLineStopsTheScriptWithOneLineAndExitTwo) {
    const std::string dir = tempDir("cmd_bad");
    const std::string script = write(dir + "/bad.osc",
                                     "setq 10 -30 20 0 60 0\n"
                                     "startgather g.csv 100\n"
                                     "wait 0.02\n"
                                     "frobnicate 3\n"
                                     "wait 1\n");
    const CommandResult r = runOsclab("run " + script + " --out " + dir);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, script + ":4: unknown command 'frobnicate' (type help for the list)\n");
    // The lines before it took effect and the file is complete up to there; the script stopped.
    const GatherFile g(dir + "/g.csv");
    EXPECT_EQ(g.size(), 3u);
    EXPECT_NEAR(g.rows().back().t, 0.02, 1e-12);
}

TEST(RunCommand, KeepGoingRunsEveryLineAndStillExitsTwo) {
    const std::string dir = tempDir("cmd_keep");
    const std::string script = write(dir + "/k.osc", "frob\njpos\nkp -1\ncurtime\n");
    const CommandResult r = runOsclab("run " + script + " --keep-going --out " + dir);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(lineCount(r.err), 2) << r.err;
    EXPECT_NE(r.err.find(":3: kp: -1 is outside the allowed range (0, 1e+06] 1/s^2"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "0 0 0 0 0 0\n0\n");
}

// A disk that takes no more (a file-size limit, as `ulimit -f` sets it): exit 1 with one line
// naming the file and the OS error, the gather file ending with its last whole row, the sidecar
// saying where the gather stopped, and the lines after it not run. Today: exit 0, nothing on
// stderr, the gather file cut mid-number.
TEST(RunCommand, AFullDiskStopsTheRunWithWholeRows) {
    const std::string dir = tempDir("run_full");
    std::ofstream(dir + "/s.osc") << "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\n"
                                     "startgather g.csv 100\nwait 3\nstopgather\n"
                                     "startgather after.csv\nwait 0.1\nstopgather\n";
    const CommandResult r = runProgram(
        "bash", "-c 'ulimit -f 20; cd " + dir + " && exec " + OSCLAB_BINARY + " run s.osc'");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("s.osc:4: cannot write ./g.csv: File too large"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("the gather stopped at t = "), std::string::npos) << r.err;
    EXPECT_EQ(gatherProblem(dir + "/g.csv"), "") << "every row whole, the sidecar readable";
    const std::string text = readAll(dir + "/g.csv");
    EXPECT_LE(text.size(), 20u * 1024);
    EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 10);
    const std::string side = readAll(dir + "/g.csv.json");
    EXPECT_NE(side.find("\"complete\": false"), std::string::npos) << side;
    EXPECT_NE(side.find("\"stopped\": \"cannot write ./g.csv: File too large\""), std::string::npos)
        << side;
    EXPECT_FALSE(std::filesystem::exists(dir + "/after.csv")) << "the script went on";
}

TEST(RunCommand, BadArgumentsExitTwoWithOneLine) {
    for (const std::string args : {"run", "run /nonexistent/script.osc", "run s.osc --frob",
                                   "run s.osc --model /nonexistent.yaml"}) {
        const CommandResult r = runOsclab(args);
        EXPECT_EQ(r.code, 2) << args << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << ": " << r.err;
        EXPECT_EQ(r.out, "") << args;
    }
}

TEST(ShellCommand, ReadsCommandsFromStandardInput) {
    const std::string dir = tempDir("cmd_shell");
    const CommandResult r =
        runOsclab("shell --out " + dir, "setq 0 -45 30 0 45 0\njpos\nwait 0.01\ncurtime\n");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "0 -45 30 0 45 0\n0.01\n");
    EXPECT_EQ(r.err, "");
}

TEST(ShellCommand, ABadLineOnStandardInputNamesItsLineAndExitsTwo) {
    const CommandResult r = runOsclab("shell", "jpos\nvmax 0\njpos\n");
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "stdin:2: vmax: 0 is outside the allowed range [0.0001, 10] m/s\n");
    EXPECT_EQ(r.out, "0 0 0 0 0 0\n");  // stopped at the bad line
    const CommandResult k = runOsclab("shell --keep-going", "jpos\nvmax 0\njpos\n");
    EXPECT_EQ(k.code, 2);
    EXPECT_EQ(k.out, "0 0 0 0 0 0\n0 0 0 0 0 0\n");
}

// `osclab plot` draws the study's figures for any gather file a user wrote.
TEST(PlotCommand, DrawsTheFiguresOfAUsersGatherFiles) {
    const std::string dir = tempDir("cmd_plot");
    const std::string script = write(dir + "/s.osc", kScript);
    ASSERT_EQ(runOsclab("run " + script + " --out " + dir).code, 0);
    const CommandResult r = runOsclab("plot " + dir + "/g.csv --out " + dir + "/plots");
    EXPECT_EQ(r.code, 0) << r.err;
    // Every file written is counted: 8 figures as PNG and SVG, and each gather file's two data
    // files.
    EXPECT_EQ(r.out,
              "wrote 18 files in " + dir + "/plots (8 figures as PNG and SVG, 2 data files)\n");
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(fs::path(dir) / "plots"))
        files += e.path().extension() != ".gp";
    EXPECT_EQ(files, 18u);
    for (const char* f : {"path_xz", "path_desired", "tracking_error", "speed", "acceleration",
                          "omega", "torque", "energy"}) {
        for (const char* ext : {".png", ".svg"}) {
            const fs::path p = fs::path(dir) / "plots" / (std::string(f) + ext);
            ASSERT_TRUE(fs::exists(p)) << p;
            EXPECT_GT(fs::file_size(p), 2000u) << p;
        }
    }
    // W and E − E₀ of one file: the file's colour, two dash patterns (neither hides the other).
    const std::string energy = readAll(dir + "/plots/energy.svg");
    EXPECT_NE(energy.find("stroke-dasharray"), std::string::npos);
    // Each run from its own start: a gather started 0.5 s into the session plots from t = 0
    // (its data's first time 0, its last 0.2), and under --absolute from the session's 0.5.
    const std::string late = write(dir + "/late.osc",
                                   "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\nwait 0.5\n"
                                   "startgather late.csv 100\nwait 0.2\nstopgather\n");
    ASSERT_EQ(runOsclab("run " + late + " --out " + dir).code, 0);
    ASSERT_EQ(runOsclab("plot " + dir + "/late.csv --out " + dir + "/p3").code, 0);
    const std::string derived = readAll(dir + "/p3/late.derived.csv");
    EXPECT_EQ(derived.substr(derived.find('\n') + 1, 2), "0,") << derived.substr(0, 200);
    const std::string last = derived.substr(derived.rfind('\n', derived.size() - 2) + 1);
    EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), 0.2, 1e-9) << last;
    const std::string effort = readAll(dir + "/p3/late.effort.csv");
    EXPECT_EQ(effort.substr(effort.find('\n') + 1, 2), "0,") << effort.substr(0, 200);
    ASSERT_EQ(runOsclab("plot " + dir + "/late.csv --absolute --out " + dir + "/p3a").code, 0);
    const std::string absolute = readAll(dir + "/p3a/late.derived.csv");
    EXPECT_EQ(absolute.substr(absolute.find('\n') + 1, 4), "0.5,") << absolute.substr(0, 200);
    // `zerotime` between runs: the session's clock itself starts the next gather at 0.
    const std::string zeroed = write(dir + "/zeroed.osc",
                                     "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\nwait 0.5\n"
                                     "zerotime\nstartgather zeroed.csv 100\nwait 0.2\n"
                                     "stopgather\n");
    ASSERT_EQ(runOsclab("run " + zeroed + " --out " + dir).code, 0);
    const std::string zcsv = readAll(dir + "/zeroed.csv");
    const std::size_t row = zcsv.find('\n') + 1;
    EXPECT_EQ(zcsv.substr(row, 2), "0,") << zcsv.substr(0, 300);
    // The model from the sidecar: a FR3 gather file plots without --model.
    const std::string fr3 = write(dir + "/fr3.osc",
                                  "setq 0 -45 0 -135 0 90 45\nkv 0.1 joint\njhold\n"
                                  "startgather fr3.csv 100\nwait 0.1\nstopgather\n");
    ASSERT_EQ(runOsclab("run " + fr3 + " --model " + fr3ModelPath() + " --out " + dir).code, 0);
    const CommandResult f = runOsclab("plot " + dir + "/fr3.csv --out " + dir + "/p4");
    EXPECT_EQ(f.code, 0) << f.err;
    const CommandResult bad = runOsclab("plot " + dir + "/missing.csv --out " + dir + "/p2");
    EXPECT_EQ(bad.code, 2);
    EXPECT_EQ(lineCount(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find("missing.csv: cannot read the gather file"), std::string::npos)
        << bad.err;
    // A gather file without its sidecar: its model is named with --model, not guessed.
    fs::copy_file(dir + "/fr3.csv", dir + "/alone.csv");
    const CommandResult alone = runOsclab("plot " + dir + "/alone.csv --out " + dir + "/p5");
    EXPECT_EQ(alone.code, 2);
    EXPECT_EQ(lineCount(alone.err), 1) << alone.err;
    EXPECT_NE(alone.err.find("no sidecar"), std::string::npos) << alone.err;
    EXPECT_NE(alone.err.find("--model"), std::string::npos) << alone.err;
    EXPECT_EQ(
        runOsclab("plot " + dir + "/alone.csv --model " + fr3ModelPath() + " --out " + dir + "/p6")
            .code,
        0);
}

// Files osclab reads are regular files (issue 40): a FIFO given to `scene`, `load` or `osclab
// run`, and a device given to `scene`, are refused in one line at once (a FIFO with no writer
// used to block for ever, /dev/zero to be read for ever), exit 2. Each run is under `timeout`:
// a hang fails the test with 124 instead of hanging it.
TEST(RunCommand, AFifoOrADeviceIsRefusedAtOnce) {
    const std::string dir = tempDir("cmd_fifo");
    const std::string fifo = dir + "/fifo";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    const auto check = [&](const CommandResult& r, const std::string& said) {
        EXPECT_EQ(r.code, 2) << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(said), std::string::npos) << r.err;
    };
    check(runProgram("timeout", "20 " + std::string(OSCLAB_BINARY) + " run " + fifo),
          "is a FIFO, not a script");
    check(runProgram("timeout", "20 " + std::string(OSCLAB_BINARY) + " shell",
                     "scene " + fifo + "\n"),
          "is a FIFO, not a scene file");
    check(
        runProgram("timeout", "20 " + std::string(OSCLAB_BINARY) + " shell", "load " + fifo + "\n"),
        "is a FIFO, not a script");
    check(runProgram("timeout", "20 " + std::string(OSCLAB_BINARY) + " shell", "scene /dev/zero\n"),
          "is a device, not a scene file");
    check(runProgram("timeout", "20 " + std::string(OSCLAB_BINARY) + " shell --model " + fifo),
          "is a FIFO, not a model file");
}

// Ctrl-C ends `osclab run` wherever it is: in a long wait, the file whole, exit 1 (a failure,
// as an interrupted sweep's), never 0.
TEST(RunCommand, CtrlCEndsARunWithExitOne) {
    const std::string dir = tempDir("cmd_sigint");
    const std::string script = write(dir + "/s.osc",
                                     "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\nstartgather "
                                     "g.csv 100\nsimspeed 1\nwait 1000\n");
    const CommandResult r =
        runProgram("timeout", "--preserve-status -s INT -k 20 2 " + std::string(OSCLAB_BINARY) +
                                  " run " + script + " --out " + dir);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("interrupted at t = "), std::string::npos) << r.err;
    const std::string csv = readAll(dir + "/g.csv");
    ASSERT_FALSE(csv.empty());
    EXPECT_EQ(csv.back(), '\n');
}

// Every program answers --help with its usage on stdout and exit code 0.
TEST(Programs, EveryProgramAnswersHelp) {
    for (const std::string sub : {"", "inspect", "plan", "shell", "run", "plot", "sweep"}) {
        const CommandResult r = runOsclab(sub + (sub.empty() ? "" : " ") + "--help");
        EXPECT_EQ(r.code, 0) << sub << ": " << r.err;
        EXPECT_EQ(r.out.rfind("usage: osclab", 0), 0u) << sub << ": " << r.out;
        EXPECT_EQ(r.err, "") << sub;
    }
    for (const std::string program :
         {"study_lab4", "study_integrators", "study_singularity", "study_redundancy"}) {
        const CommandResult r = runProgram(std::string(OSCLAB_APPS_DIR) + "/" + program, "--help");
        EXPECT_EQ(r.code, 0) << program << ": " << r.err;
        EXPECT_EQ(r.out.rfind("usage: " + program, 0), 0u) << program << ": " << r.out;
        EXPECT_EQ(r.err, "") << program;
    }
}

}  // namespace
}  // namespace osclab::testing
