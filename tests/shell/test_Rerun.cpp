// Every gather file can be run again from its sidecar (src/shell/Rerun.cpp, ShellRecord.cpp):
// the sidecar records every setting and the session's commands with their times, and `osclab
// rerun` writes the same file byte for byte, also for sessions that change settings while they
// gather, write other files first, run a continuous servo under an adaptive integrator (where
// the chunks of the run decide the steps), or were stopped by Ctrl-C. A sidecar that cannot be
// rerun is refused in one line.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "model/ModelFile.h"
#include "shell/CommandTable.h"
#include "shell/Rerun.h"
#include "shell/Shell.h"
#include "support/Claims.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab {
namespace {

namespace fs = std::filesystem;
using testing::readAll;

// The flag the sessions of these tests read (Session::useInterruptFlag), as a program's SIGINT
// handler raises one.
std::atomic<bool> g_interrupt{false};

// Runs `lines` in a new shell on the kit PUMA, gathering into dir.
void session(const std::string& dir, const std::vector<std::string>& lines,
             ShellWatcher* watcher = nullptr) {
    std::ostringstream out, notes;
    Shell shell(loadModelFile(testing::kitModelPath()), out, dir);
    shell.setNotes(notes);
    shell.setWatcher(watcher);
    shell.session().useInterruptFlag(g_interrupt);
    for (const std::string& l : lines) {
        try {
            shell.execute(l);
        } catch (const ShellError&) {  // the interrupted command of the Ctrl-C test
        }
    }
}

RerunResult rerun(const std::string& sidecar, const std::string& out) {
    std::ostringstream notes;
    return rerunGather(sidecar, out, notes);
}

// The issue's example: a gather started under float, then driven by goto and track, with the
// settings changed on the way; the sidecar names the modes with their goals, and the rerun is
// the same file.
TEST(Rerun, ASessionThatChangesItsSettingsWhileGatheringIsTheSameFileAgain) {
    const std::string dir = testing::tempDir("rerun_session");
    session(dir, {"torqlim off", "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6", "startgather g.csv 100",
                  "wait 0.2", "goto .5 .1 .5 .8 0 .6 0", "wait 0.5", "kp 900 op", "kv 60 op",
                  "feedforward on", "track .55 0 .45 .8 0 .6 0", "wait 1.5", "friction on",
                  "wait 0.3", "stopgather"});
    const nlohmann::json side = nlohmann::json::parse(readAll(dir + "/g.csv.json"));
    EXPECT_EQ(side["mode_at_start"], "float");
    ASSERT_EQ(side["modes"].size(), 3u);
    EXPECT_EQ(side["modes"][1]["command"], "goto .5 .1 .5 .8 0 .6 0");
    EXPECT_EQ(side["modes"][2]["command"], "track .55 0 .45 .8 0 .6 0");
    EXPECT_DOUBLE_EQ(side["modes"][2]["t"].get<double>(), 0.7);
    EXPECT_EQ(side["torqlim"], false);
    EXPECT_EQ(side["gather"]["complete"], true);
    EXPECT_EQ(side["gather"]["rows"], 251);
    const RerunResult r = rerun(dir + "/g.csv.json", dir + "/again");
    EXPECT_TRUE(r.compared);
    EXPECT_TRUE(r.identical) << r.difference;
    EXPECT_EQ(readAll(r.written), readAll(dir + "/g.csv"));
    EXPECT_GT(readAll(r.written).size(), 10000u);
}

// Other gather files before this one (at other rates: the shell advances in chunks up to each
// gather row) and a continuous servo under an adaptive integrator, whose steps the chunks
// decide: the rerun replays them all, writing the others elsewhere.
TEST(Rerun, OtherGatherFilesAndAnAdaptiveIntegratorAreReplayed) {
    const std::string dir = testing::tempDir("rerun_chunks");
    session(dir, {"servo continuous", "integrator rkm 1e-5", "setq 0 -45 160 0 45 0", "hold",
                  "startgather first.csv 37", "goto 0.5 0.2 0.3 0 1 0 0", "wait 0.6",
                  "startgather second.csv 73", "wait 0.4", "stopgather", "wait 0.1",
                  "startgather third.csv", "jgoto 0 -30 150 0 40 10", "wait 0.5"});
    for (const char* f : {"first", "second", "third"}) {
        const RerunResult r = rerun(dir + "/" + f + ".csv.json", dir + "/again");
        EXPECT_TRUE(r.identical) << f << ": " << r.difference;
        EXPECT_EQ(fs::path(r.written).filename(), std::string(f) + ".csv");
    }
    // The third file was never stopped: the shell closed it when the session ended.
    EXPECT_EQ(nlohmann::json::parse(readAll(dir + "/third.csv.json"))["gather"]["complete"], true);
    // Not the same file when the chunks differ: the same commands without the first gather.
    const std::string other = testing::tempDir("rerun_chunks_other");
    session(other, {"servo continuous", "integrator rkm 1e-5", "setq 0 -45 160 0 45 0", "hold",
                    "goto 0.5 0.2 0.3 0 1 0 0", "wait 0.6", "startgather second.csv 73", "wait 0.4",
                    "stopgather"});
    EXPECT_NE(readAll(other + "/second.csv"), readAll(dir + "/second.csv"))
        << "the chunks did not matter: this test proves nothing";
}

// Ctrl-C (here raised by a watcher at t = 0.3 s, between two chunks) ends the wait early; the
// sidecar records where, and the rerun goes exactly as far.
struct InterruptAt : ShellWatcher {
    double t;
    explicit InterruptAt(double at) : t(at) {}
    void frame(const ShellFrame& f) override {
        if (f.t >= t - 1e-12 && t > 0) {
            g_interrupt = true;
            t = -1;
        }
    }
};

TEST(Rerun, AnInterruptedWaitIsRerunAsFarAsItWent) {
    const std::string dir = testing::tempDir("rerun_interrupt");
    InterruptAt ctrl_c(0.3);
    session(dir,
            {"setq 10.8 -32.2 23.5 -10.5 82.3 -1.6", "startgather g.csv",
             "track .5 .1 .5 .8 0 .6 0", "wait 5", "stopgather"},
            &ctrl_c);
    const nlohmann::json side = nlohmann::json::parse(readAll(dir + "/g.csv.json"));
    const nlohmann::json& wait = side["commands"][3];
    EXPECT_EQ(wait["line"], "wait 5");
    EXPECT_EQ(wait["interrupted"], true);
    EXPECT_NEAR(wait["t_end"].get<double>(), 0.3, 1e-9);
    const RerunResult r = rerun(dir + "/g.csv.json", dir + "/again");
    EXPECT_TRUE(r.identical) << r.difference;
}

// The sidecar records the plant's switches: the same script with and without torque limits no
// longer has identical sidecars (the issue's exp1_ngoto, 21.3 N m against the table's 41.06).
TEST(Rerun, TheSidecarRecordsEverySettingThatChangesThePhysics) {
    const std::string dir = testing::tempDir("rerun_settings");
    const std::vector<std::string> run = {"setq 10.8 -32.2 23.5 -10.5 82.3 -1.6",
                                          "ngoto .9 -.2 -.1 .5 .5 .5 .5", "startgather g.csv 200",
                                          "wait 0.2", "stopgather"};
    std::vector<std::string> ideal = run;
    ideal.insert(ideal.begin(), "torqlim off");
    session(dir + "/on", run);
    session(dir + "/off", ideal);
    const nlohmann::json on = nlohmann::json::parse(readAll(dir + "/on/g.csv.json"));
    const nlohmann::json off = nlohmann::json::parse(readAll(dir + "/off/g.csv.json"));
    EXPECT_EQ(on["torqlim"], true);
    EXPECT_EQ(off["torqlim"], false);
    EXPECT_NE(readAll(dir + "/on/g.csv"), readAll(dir + "/off/g.csv"));
    for (const char* key : {"friction", "jlimit", "feedforward", "spline", "tie", "alias", "policy",
                            "integrator", "accuracy", "servo_rate", "sampled", "model",
                            "model_digest", "plant", "osclab", "commit", "null_space", "task"})
        EXPECT_TRUE(on.contains(key)) << key;
    EXPECT_TRUE(rerun(dir + "/off/g.csv.json", dir + "/again").identical);
}

// A sidecar that cannot be rerun gets one line: not JSON, no commands (an old file), a model
// whose content changed since the run, a rerun over the original itself.
TEST(Rerun, WhatCannotBeRerunIsRefusedInOneLine) {
    const std::string dir = testing::tempDir("rerun_bad");
    std::ofstream(dir + "/junk.csv.json") << "not json";
    std::ofstream(dir + "/old.csv.json") << R"({"model": "x.yaml", "mode": "track"})";
    EXPECT_THROW(rerun(dir + "/junk.csv.json", dir), RerunError);
    try {
        rerun(dir + "/old.csv.json", dir);
        ADD_FAILURE() << "an old sidecar was rerun";
    } catch (const RerunError& e) {
        EXPECT_NE(std::string(e.what()).find("records no commands"), std::string::npos);
    }
    // A copy of the kit's model, then the copy's first link made heavier.
    const std::string model = dir + "/arm.yaml";
    fs::copy_file(testing::kitModelPath(), model);
    std::ofstream(dir + "/s.osc") << "setq 0 -45 160 0 45 0\nhold\nstartgather g.csv 100\n"
                                     "wait 0.1\nstopgather\n";
    ASSERT_EQ(testing::runOsclab("run " + dir + "/s.osc --model " + model + " --out " + dir).code,
              0);
    EXPECT_EQ(testing::runOsclab("rerun " + dir + "/g.csv --out " + dir + "/again").code, 0);
    EXPECT_THROW(rerun(dir + "/g.csv.json", dir), RerunError);  // over the original
    std::string text = readAll(model);
    const std::size_t at = text.find("mass: 17.40");  // link 2's
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 11, "mass: 17.41");
    std::ofstream(model) << text;
    const testing::CommandResult r =
        testing::runOsclab("rerun " + dir + "/g.csv.json --out " + dir + "/changed");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("is not the one the run used"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// `osclab rerun` as a user runs it: exit 0 and "byte-identical" for the same file, 1 naming the
// first differing line when the original was edited afterwards.
TEST(Rerun, TheCommandSaysWhetherTheFilesAreTheSame) {
    const std::string dir = testing::tempDir("rerun_cli");
    std::ofstream(dir + "/s.osc") << "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\n"
                                     "startgather g.csv 100\nwait 0.3\nstopgather\n";
    ASSERT_EQ(testing::runOsclab("run " + dir + "/s.osc --out " + dir).code, 0);
    const testing::CommandResult same =
        testing::runOsclab("rerun " + dir + "/g.csv.json --out " + dir + "/a");
    EXPECT_EQ(same.code, 0) << same.err;
    EXPECT_NE(same.out.find("byte-identical to " + dir + "/g.csv"), std::string::npos) << same.out;
    std::string csv = readAll(dir + "/g.csv");
    const std::size_t line5 = [&] {
        std::size_t p = 0;
        for (int i = 0; i < 4; ++i) p = csv.find('\n', p) + 1;
        return p;
    }();
    csv[line5] = csv[line5] == '0' ? '1' : '0';  // the time of row 4
    std::ofstream(dir + "/g.csv") << csv;
    const testing::CommandResult edited =
        testing::runOsclab("rerun " + dir + "/g.csv.json --out " + dir + "/b");
    EXPECT_EQ(edited.code, 1);
    EXPECT_NE(edited.out.find("differs from " + dir + "/g.csv from line 5"), std::string::npos)
        << edited.out;
    EXPECT_EQ(testing::runOsclab("rerun").code, 2);
    EXPECT_EQ(testing::runOsclab("rerun --help").code, 0);
}

// ---- a sidecar is untrusted (issue 40): the rerun writes only under --out ----------------------

// Every file below `root`, relative, with its size: what a rerun may not change outside --out.
std::map<std::string, std::uintmax_t> filesBelow(const fs::path& root) {
    std::map<std::string, std::uintmax_t> files;
    for (const auto& e : fs::recursive_directory_iterator(root))
        if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = e.file_size();
    return files;
}

// A gather file and its sidecar, run once; returns the sidecar's JSON.
nlohmann::json recordedSidecar(const std::string& dir) {
    session(dir,
            {"setq 0 -45 160 0 45 0", "hold", "startgather g.csv 100", "wait 0.05", "stopgather"});
    return nlohmann::json::parse(readAll(dir + "/g.csv.json"));
}

// The probe's three tampered sidecars: an absolute path, a "../" path and the original's own
// path in gather.file. Each rerun writes its file under --out by its file name, and nothing
// else changes anywhere in the tree around it: the victim file and the original keep their
// bytes.
TEST(Rerun, ATamperedSidecarWritesOnlyUnderOut) {
    const std::string dir = testing::tempDir("rerun_tampered");
    const std::string runs = dir + "/runs";
    fs::create_directories(runs);
    nlohmann::json j = recordedSidecar(runs);
    const std::string original = readAll(runs + "/g.csv");
    const std::string victim = dir + "/victim.csv";
    std::ofstream(victim) << "precious\n";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"absolute", victim},
        {"dotdot", "../../victim.csv"},
        {"own", runs + "/g.csv"},
    };
    for (const auto& [name, file] : cases) {
        SCOPED_TRACE(name);
        j["gather"]["file"] = file;
        const std::string sidecar = runs + "/" + name + ".csv.json";
        std::ofstream(sidecar) << j.dump(2);
        const auto before = filesBelow(dir);
        const std::string out = dir + "/out_" + name;
        const RerunResult r = rerun(sidecar, out);
        EXPECT_EQ(fs::path(r.written).parent_path(), fs::absolute(out).lexically_normal());
        EXPECT_EQ(fs::path(r.written).filename(), fs::path(file).filename());
        EXPECT_EQ(readAll(victim), "precious\n");
        EXPECT_EQ(readAll(runs + "/g.csv"), original);
        // Only out_NAME/FILE and its sidecar are new; nothing else changed.
        auto after = filesBelow(dir);
        for (const auto& [f, size] : before) {
            ASSERT_TRUE(after.count(f)) << f << " is gone";
            EXPECT_EQ(after[f], size) << f << " changed";
            after.erase(f);
        }
        const std::string stem = "out_" + name + "/" + fs::path(file).filename().string();
        EXPECT_EQ(after.size(), 2u);
        EXPECT_TRUE(after.count(stem)) << stem;
        EXPECT_TRUE(after.count(stem + ".json")) << stem;
        // The rerun of the same file is the same bytes as the original run.
        EXPECT_EQ(readAll(r.written), original);
    }
}

// A file already under --out is replaced only with overwrite, given on the rerun's own command
// line (the sidecar's own startgather line says overwrite: that is not the user's consent), and
// the original never, overwrite or not.
TEST(Rerun, AnExistingFileIsReplacedOnlyWithOverwriteAndTheOriginalNever) {
    const std::string dir = testing::tempDir("rerun_overwrite");
    recordedSidecar(dir);
    fs::create_directories(dir + "/out");
    std::ofstream(dir + "/out/g.csv") << "mine\n";
    try {
        rerun(dir + "/g.csv.json", dir + "/out");
        ADD_FAILURE() << "an existing file was replaced without overwrite";
    } catch (const RerunError& e) {
        EXPECT_NE(std::string(e.what()).find("exists: give --overwrite"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(readAll(dir + "/out/g.csv"), "mine\n");
    std::ostringstream notes;
    const RerunResult r = rerunGather(dir + "/g.csv.json", dir + "/out", notes, true);
    EXPECT_TRUE(r.identical);
    EXPECT_NE(readAll(dir + "/out/g.csv"), "mine\n");
    const std::string original = readAll(dir + "/g.csv");
    EXPECT_THROW(rerunGather(dir + "/g.csv.json", dir, notes, true), RerunError);
    EXPECT_EQ(readAll(dir + "/g.csv"), original);
    const testing::CommandResult cli =
        testing::runOsclab("rerun " + dir + "/g.csv.json --out " + dir + "/out");
    EXPECT_EQ(cli.code, 2) << cli.err;
    EXPECT_EQ(
        testing::runOsclab("rerun " + dir + "/g.csv.json --out " + dir + "/out --overwrite").code,
        0);
}

// A sidecar whose commands hold a line a session never records (`load` of another script, which
// could write anywhere; a live plot; a query) or a control character is refused before its first
// command runs: nothing is written, not even the rerun's own file. A key of the wrong type is
// named, not left to the JSON library's words.
TEST(Rerun, ASidecarWithALineNoSessionRecordsRunsNothing) {
    const std::string dir = testing::tempDir("rerun_lines");
    const nlohmann::json j = recordedSidecar(dir);
    std::ofstream(dir + "/evil.osc") << "startgather " << dir << "/evil.csv\nwait 0.01\n";
    const std::vector<std::string> lines = {"load " + dir + "/evil.osc", "startplot q1", "jpos",
                                            "help", "wait 0.01\rwait 5"};
    for (const std::string& line : lines) {
        SCOPED_TRACE(line);
        nlohmann::json t = j;
        t["commands"].insert(t["commands"].begin(),
                             nlohmann::json::object({{"t", 0.0}, {"line", line}}));
        t["gather"]["command"] = t["gather"]["command"].get<int>() + 1;
        std::ofstream(dir + "/t.csv.json") << t.dump(2);
        try {
            rerun(dir + "/t.csv.json", dir + "/out");
            ADD_FAILURE() << "rerun";
        } catch (const RerunError& e) {
            const std::string said = e.what();
            EXPECT_TRUE(said.find("command 1 ('") != std::string::npos ||
                        said.find("command 1 holds a control character") != std::string::npos)
                << said;
        }
        EXPECT_FALSE(fs::exists(dir + "/out/g.csv"));
        EXPECT_FALSE(fs::exists(dir + "/evil.csv"));
    }
    const std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>> broken = {
        {"\"gather.file\" must be a string, is null",
         [](nlohmann::json& t) { t["gather"]["file"] = nullptr; }},
        {"\"commands[0].line\" must be a string, is number",
         [](nlohmann::json& t) { t["commands"][0]["line"] = 3; }},
        {"\"commands[0].t\" must be a number, is string",
         [](nlohmann::json& t) { t["commands"][0]["t"] = "0"; }},
        {"\"gather.command\"", [](nlohmann::json& t) { t["gather"]["command"] = 99; }},
        {"\"model\" must be a string, is array",
         [](nlohmann::json& t) { t["model"] = nlohmann::json::array(); }},
        {"has no file name", [](nlohmann::json& t) { t["gather"]["file"] = "/tmp/.."; }},
    };
    for (const auto& [said, edit] : broken) {
        SCOPED_TRACE(said);
        nlohmann::json t = j;
        edit(t);
        std::ofstream(dir + "/b.csv.json") << t.dump(2);
        try {
            rerun(dir + "/b.csv.json", dir + "/out");
            ADD_FAILURE() << "rerun";
        } catch (const RerunError& e) {
            EXPECT_NE(std::string(e.what()).find(said), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
        }
    }
    EXPECT_FALSE(fs::exists(dir + "/out/g.csv"));
}

}  // namespace
}  // namespace osclab

namespace osclab {
namespace {

// Two force axes (faxes, issue 43): the PUMA in the corner of data/scenes/corner.yaml presses
// 10 N down on the table and 5 N forward on the block's face at once, each within 0.05 N at
// rest, with the desired wrench recorded; the sidecar's faxes and moment gains rerun it bit for
// bit. In the shell a bad frame, a bad flag and a wrong count are one line each.
TEST(Rerun, TwoForceAxesInACornerRerunBitForBit) {
    const std::string dir = testing::tempDir("rerun_faxes");
    session(dir,
            {"torqlim off", "scene " + dataDirectory() + "/scenes/corner.yaml", "fcontrol on",
             "elbow 2", "setx 0.54 0.1 0.13 0 1 0 0", "faxes surface 1 0 1 0 0 0 5 0 0",
             "fgains moment 4 0 30", "startgather g.csv 500", "hold", "wait 1.5", "stopgather"});
    const RerunResult r = rerun(dir + "/g.csv.json", dir + "/again");
    EXPECT_TRUE(r.identical) << r.difference;
    const testing::Csv g(dir + "/g.csv");
    const std::size_t last = g.rows() - 1;
    EXPECT_EQ(g["phase"][last], 2);
    EXPECT_NEAR(g["fsz"][last], 10.0, 0.05);  // the table pushes up
    EXPECT_NEAR(-g["fsx"][last], 5.0, 0.05);  // the face pushes back towards −x
    EXPECT_EQ(g["fdx"][last], 5.0);
    EXPECT_EQ(g["fdz"][last], -10.0);

    std::ostringstream out;
    Shell shell(loadModelFile(testing::kitModelPath()), out, dir);
    for (const auto& [line, said] : std::vector<std::pair<std::string, std::string>>{
             {"faxes wall 1 0 1 0 0 0", "faxes: expected base, tool, surface or off, got 'wall'"},
             {"faxes surface 1 0 2 0 0 0", "faxes: each axis is 0 or 1, got '2'"},
             {"faxes surface 1 0 1 0 0", "faxes: usage: faxes base|tool|surface"},
             {"faxes surface 1 0 1 0 0 0 5 0", "faxes: usage: faxes base|tool|surface"},
             {"faxes surface 1 0 1 0 0 0 five 0 0", "faxes: 'five' is not a number"},
             {"fgains moment 1 2", "fgains: usage: fgains KFP KFI KVF | fgains moment"}}) {
        try {
            shell.execute(line);
            ADD_FAILURE() << "accepted: " << line;
        } catch (const ShellError& e) {
            EXPECT_EQ(std::string(e.what()).rfind(said, 0), 0u) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
    }
    EXPECT_FALSE(shell.session().forceTask().axes.on);
}

// A force profile read from a file (issue 43) is recorded as its points, so that the rerun reads
// no file of the run's: the file removed, the rerun is the same gather file; with live force
// settings during the task (fdes ramp, fgains, flaw) on the way. A bad profile file is one line
// naming the file and the line.
TEST(Rerun, AForceProfileFromAFileIsRecordedAsItsPoints) {
    const std::string dir = testing::tempDir("rerun_fprofile");
    std::ofstream(dir + "/p.txt") << "# t (s)  F (N)\n0 10\n0.2 16\n\n0.4 12  # held after\n";
    session(dir, {"torqlim off", "scene " + dataDirectory() + "/scenes/table.yaml", "fcontrol on",
                  "elbow 2", "setx 0.6 0.1 0.12 0 1 0 0", "hold", "wait 1", "startgather g.csv 500",
                  "fprofile " + dir + "/p.txt", "wait 0.5", "fdes ramp 8 0.2", "fgains 0.1 1 80",
                  "wait 0.3", "flaw direct", "wait 0.2", "stopgather"});
    fs::remove(dir + "/p.txt");
    const nlohmann::json side = nlohmann::json::parse(readAll(dir + "/g.csv.json"));
    bool recorded = false;
    for (const auto& c : side["commands"])
        recorded = recorded || c["line"] == "fprofile 0 10 0.2 16 0.4 12";
    EXPECT_TRUE(recorded) << side["commands"].dump();
    const RerunResult r = rerun(dir + "/g.csv.json", dir + "/again");
    EXPECT_TRUE(r.identical) << r.difference;
    // the profile is in the recorded desired force (fdz = -F_d): 13 N at 0.1 s into it, 14 N
    // at 0.3 s (within a tick's change)
    const testing::Csv g(dir + "/g.csv");
    ASSERT_GT(g.rows(), 200u);
    const double t0 = g["t"][0];
    int seen = 0;
    for (std::size_t i = 0; i < g.rows(); ++i) {
        if (std::abs(g["t"][i] - t0 - 0.1) < 1e-6) {
            EXPECT_NEAR(g["fdz"][i], -13.0, 0.031);
            ++seen;
        }
        if (std::abs(g["t"][i] - t0 - 0.3) < 1e-6) {
            EXPECT_NEAR(g["fdz"][i], -14.0, 0.021);
            ++seen;
        }
    }
    EXPECT_EQ(seen, 2);

    std::ofstream(dir + "/bad.txt") << "0 10\n0.5 12 7\n";
    std::ostringstream out;
    Shell shell(loadModelFile(testing::kitModelPath()), out, dir);
    try {
        shell.execute("fprofile " + dir + "/bad.txt");
        ADD_FAILURE() << "accepted";
    } catch (const ShellError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "fprofile: " + dir + "/bad.txt:2: expected 't F' (two numbers), got 3");
    }
    for (const auto& [line, said] : std::vector<std::pair<std::string, std::string>>{
             {"fprofile 0 10 1", "fprofile: expected pairs T F, got 3 numbers"},
             {"fprofile " + dir + "/none.txt", "fprofile: "},
             {"fdes ramp 10", "fdes"},
             {"fdes ramp 10 0", "fdes: T 0 is outside"}}) {
        try {
            shell.execute(line);
            ADD_FAILURE() << "accepted: " << line;
        } catch (const ShellError& e) {  // a SessionError too
            EXPECT_EQ(std::string(e.what()).rfind(said, 0), 0u) << e.what();
        }
    }
}

}  // namespace
}  // namespace osclab
