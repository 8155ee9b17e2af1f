// Controllers of one's own from a plugin library (control/ControllerPlugin.h; issue 41): the
// lab's track as a plugin gives the built-in's gather file byte for byte, under --replace even
// its mode column; the sidecar records the library and its SHA-256, a rerun given it again is
// byte for byte, and a rerun without it, or with a changed copy, is refused before anything
// runs; bad libraries are one line. Session::step drives the plant with given torques exactly
// as a controller holding them would.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/Files.h"
#include "model/ModelFile.h"
#include "session/Recorder.h"
#include "session/Session.h"
#include "shell/Rerun.h"
#include "shell/Shell.h"
#include "support/Fixtures.h"
#include "support/GatherChecks.h"
#include "support/TempDir.h"

namespace osclab {
namespace {

namespace fs = std::filesystem;

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Experiment 1's track (A to B) for 1.5 s at 200 Hz through the shell: `command` is the line's
// word (track, plugtrack, ...), with `library` loaded first (replace: --replace).
std::string shellTrack(const std::string& dir, const std::string& command,
                       const std::string& library, bool replace) {
    std::ostringstream out;
    Shell shell(loadModelFile(testing::kitModelPath()), out, dir);
    if (!library.empty()) shell.session().loadControllers(library, replace);
    const std::vector<std::string> lines = {"torqlim off",
                                            "setx 0.4 0.2 0.7 0.8 0 0.6 0",
                                            "startgather g.csv 200 overwrite",
                                            command + " 0.9 -0.2 -0.1 0.5 0.5 0.5 0.5",
                                            "wait 1.5",
                                            "stopgather"};
    for (const std::string& line : lines) shell.execute(line);
    return dir + "/g.csv";
}

TEST(ControllerPlugins, ThePluginsTrackIsTheBuiltInByteForByteAndReplacesItOnlyWhenAsked) {
    const std::string root = testing::tempDir("plugin_track");
    for (const char* d : {"builtin", "plugin", "replaced"}) fs::create_directories(root + "/" + d);
    const std::string built_in = readAll(shellTrack(root + "/builtin", "track", "", false));
    // Under a name of its own: every byte but the mode column's name.
    std::string plugin =
        readAll(shellTrack(root + "/plugin", "plugtrack", OSCLAB_TEST_PLUGIN, false));
    ASSERT_GT(std::count(built_in.begin(), built_in.end(), '\n'), 250);
    for (std::size_t at; (at = plugin.find(",plugtrack,")) != std::string::npos;)
        plugin.replace(at, 11, ",track,");
    EXPECT_TRUE(plugin == built_in) << "the plugin's track differs from the built-in's";
    // In place of the built-in (--replace): the same file, mode column and all.
    const std::string replaced =
        readAll(shellTrack(root + "/replaced", "track", OSCLAB_TEST_REPLACE_PLUGIN, true));
    EXPECT_TRUE(replaced == built_in) << "the replaced track differs from the built-in's";

    // Without --replace, a plugin naming a built-in law loads nothing.
    Session s(loadModelFile(testing::kitModelPath()));
    try {
        s.loadControllers(OSCLAB_TEST_REPLACE_PLUGIN, false);
        ADD_FAILURE() << "loaded";
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find("track is a built-in mode's name (replacing its law "
                                             "needs replace"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_TRUE(s.controllerNames().empty());
    // With it, status, help and the sidecar say whose law runs.
    s.loadControllers(OSCLAB_TEST_REPLACE_PLUGIN, true);
    EXPECT_TRUE(s.replacesBuiltIn("track"));
    EXPECT_FALSE(s.replacesBuiltIn("goto"));
    s.track(Pose::with({0.6, 0.1, 0.5}, Orientation::quaternion(0.8, 0, 0.6, 0)));
    const std::string status = s.status();
    EXPECT_NE(status.find("mode track (a controller of one's own: plugin "), std::string::npos)
        << status;
    EXPECT_NE(status.find("in place of the built-in law"), std::string::npos) << status;
    EXPECT_NE(status.find("law: track's own (plugin "), std::string::npos) << status;
    const nlohmann::json j = nlohmann::json::parse(s.settingsJson());
    ASSERT_TRUE(j.contains("controllers"));
    bool track_recorded = false;
    for (const auto& c : j["controllers"]) {
        if (c["name"] != "track") continue;
        track_recorded = true;
        EXPECT_EQ(c["kind"], "plugin");
        EXPECT_EQ(c["sha256"], io::sha256File(OSCLAB_TEST_REPLACE_PLUGIN));
        EXPECT_EQ(c["file"], fs::canonical(OSCLAB_TEST_REPLACE_PLUGIN).string());
        EXPECT_EQ(c["replaces_built_in"], true);
    }
    EXPECT_TRUE(track_recorded);
}

TEST(ControllerPlugins, APluginRunRerunsByteForByteAndAChangedPluginIsRefused) {
    const std::string dir = testing::tempDir("plugin_rerun");
    const std::string gather = shellTrack(dir, "plugtrack", OSCLAB_TEST_PLUGIN, false);
    std::ostringstream notes;
    const RerunResult r =
        rerunGather(gather + ".json", dir + "/out", notes, true, {OSCLAB_TEST_PLUGIN});
    EXPECT_TRUE(r.compared);
    EXPECT_TRUE(r.identical) << r.difference;

    // Without the library: refused, nothing written (a sidecar loads no code by itself).
    const auto refused = [&](const std::vector<std::string>& libraries, const std::string& said) {
        fs::remove_all(dir + "/again");
        try {
            rerunGather(gather + ".json", dir + "/again", notes, true, libraries);
            ADD_FAILURE() << "reran";
        } catch (const RerunError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(said), std::string::npos) << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        }
        EXPECT_FALSE(fs::exists(dir + "/again/g.csv"));
    };
    refused({}, "the run used the controller plugtrack from the plugin ");
    refused({}, "pass it with --controllers (a sidecar loads no code by itself)");
    // A changed copy (one byte appended: it still loads): another hash, refused.
    const std::string changed = dir + "/libosclab_test_plugin.so";
    fs::copy_file(OSCLAB_TEST_PLUGIN, changed, fs::copy_options::overwrite_existing);
    std::ofstream(changed, std::ios::app | std::ios::binary) << '\n';
    refused({changed}, "is not the one the run used (sha256 ");
    // A tampered sidecar naming a library the user did not pass runs nothing.
    nlohmann::json j = nlohmann::json::parse(readAll(gather + ".json"));
    for (auto& c : j["controllers"]) c["file"] = "/tmp/evil.so";
    io::writeWhole(gather + ".json", j.dump(2));
    refused({}, "from the plugin /tmp/evil.so");
}

TEST(ControllerPlugins, ABadLibraryIsOneLineAndRegistersNothing) {
    const std::string dir = testing::tempDir("plugin_bad");
    Session s(loadModelFile(testing::kitModelPath()));
    io::writeWhole(dir + "/text.so", "not an ELF file\n");
    const auto refused = [&](const std::string& lib, const std::string& said) {
        try {
            s.loadControllers(lib);
            ADD_FAILURE() << lib << " loaded";
        } catch (const SessionError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(said), std::string::npos) << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        }
        EXPECT_TRUE(s.controllerNames().empty());
    };
    refused(dir + "/nothing.so", "nothing.so");
    refused(dir, "is a folder");
    refused(dir + "/text.so", "cannot load it");
    // A shared library that is not a plugin (libosclab_data.so has no entry point).
    refused(OSCLAB_DATA_LIBRARY, "not an osclab controller plugin");
    // Loaded twice: its controllers are already registered.
    s.loadControllers(OSCLAB_TEST_PLUGIN);
    EXPECT_EQ(s.controllerNames(), (std::vector<std::string>{"plugntrack", "plugtrack"}));
    try {
        s.loadControllers(OSCLAB_TEST_PLUGIN);
        ADD_FAILURE() << "loaded twice";
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find("plugtrack is already registered"), std::string::npos)
            << e.what();
    }
}

// Session::step: the torques a jhold commands at each tick, given through step() from a loop of
// one's own, drive the plant exactly as jhold does.
TEST(SessionStep, GivenTorquesDriveThePlantAsTheControllerThatComputedThemDoes) {
    const Eigen::VectorXd q0 = (Eigen::VectorXd(6) << 0.1, -0.4, 0.3, 0.2, 0.5, -0.1).finished();
    Session ref(loadModelFile(testing::kitModelPath()));
    ref.setIntegrator("rk4");
    ref.setQ(q0);
    ref.jointGoto(Eigen::VectorXd::Zero(6));
    Session mine(loadModelFile(testing::kitModelPath()));
    mine.setIntegrator("rk4");
    mine.setQ(q0);
    Session oracle(loadModelFile(testing::kitModelPath()));  // computes jgoto's torques
    oracle.jointGoto(Eigen::VectorXd::Zero(6));
    for (int k = 0; k < 200; ++k) {
        const Eigen::VectorXd tau = oracle.commandAt(mine.time(), mine.q(), mine.dq());
        const Session::JointState st = mine.step(tau);
        ref.run(0.001);
        EXPECT_NEAR(st.t, ref.time(), 1e-12);
    }
    EXPECT_LT((mine.q() - ref.q()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((mine.dq() - ref.dq()).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_GT((mine.q() - q0).norm(), 0.05);  // it moved
    EXPECT_EQ(mine.modeName(), "step");
    // Logged as shell lines: `step T1..T6` reruns.
    const auto log = mine.commandLog();
    ASSERT_FALSE(log.empty());
    EXPECT_EQ(log.back().line.rfind("step ", 0), 0u) << log.back().line;
    // Bad input changes nothing.
    const double t = mine.time();
    EXPECT_THROW(mine.step(Eigen::VectorXd::Zero(5)), SessionError);
    EXPECT_THROW(mine.step(Eigen::VectorXd::Constant(6, std::nan(""))), SessionError);
    EXPECT_THROW(mine.step(Eigen::VectorXd::Constant(6, 1e7)), SessionError);
    EXPECT_EQ(mine.time(), t);
}

}  // namespace
}  // namespace osclab
