// A controller of one's own (issue 41): the lab's track and ntrack written outside the library on
// the public interface alone (control/UserController.h: no Simbody, no internal header) give the
// built-in's gather file byte for byte, every column but the mode's name; the registry and the
// shell's line refuse bad names and arguments in one line; a controller that throws or returns
// NaN or the wrong size stops the run with one line naming it and the tick, the file whole.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "control/LabTrack.h"
#include "control/UserController.h"
#include "model/ModelFile.h"
#include "session/Recorder.h"
#include "session/Session.h"
#include "shell/Shell.h"
#include "support/Fixtures.h"
#include "support/GatherChecks.h"
#include "support/TempDir.h"

namespace osclab {
namespace {

using testing::labTrack;

namespace fs = std::filesystem;

// The gather file without its mode column (the one thing that names the law).
std::string withoutMode(const std::string& path) {
    std::ifstream in(path);
    std::string line, out;
    std::size_t mode = std::string::npos;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
        if (mode == std::string::npos)
            mode = static_cast<std::size_t>(std::find(cells.begin(), cells.end(), "mode") -
                                            cells.begin());
        for (std::size_t i = 0; i < cells.size(); ++i)
            if (i != mode) out += cells[i] + ",";
        out += "\n";
    }
    return out;
}

std::string modeColumn(const std::string& path, int row) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
    const auto mode = std::find(header.begin(), header.end(), "mode") - header.begin();
    for (int r = 0; r <= row; ++r) std::getline(in, line);
    std::stringstream ss(line);
    std::string c;
    for (long i = 0; i <= mode; ++i) std::getline(ss, c, ',');
    return c;
}

// Experiment 1's track (A to B), 3 s at 200 Hz, by the built-in law or by `controller`.
std::string gathered(const std::string& dir, const std::string& file, bool dynamic,
                     const std::string& controller) {
    Session s(loadModelFile(testing::kitModelPath()));
    s.setTorqueLimits(false);
    s.setX(Pose::with({0.4, 0.2, 0.7}, Orientation::quaternion(0.8, 0, 0.6, 0)));
    const Pose B = Pose::with({0.9, -0.2, -0.1}, Orientation::quaternion(0.5, 0.5, 0.5, 0.5));
    Recorder r(s, dir + "/" + file, 200, true);
    s.attach(r);
    if (controller.empty()) {
        s.track(B, dynamic ? Law::Dynamic : Law::NonDynamic);
    } else {
        s.addController(labTrack(controller, dynamic));
        Session::ControllerCall call;
        call.pose = B;
        s.startController(controller, call);
    }
    s.run(3.0);
    s.detach(r);
    return dir + "/" + file;
}

TEST(UserController, TheLabsTrackOnThePublicInterfaceIsTheBuiltInByteForByte) {
    const std::string dir = testing::tempDir("user_track");
    for (const bool dynamic : {true, false}) {
        SCOPED_TRACE(dynamic ? "track" : "ntrack");
        const std::string built_in = gathered(dir, "builtin.csv", dynamic, "");
        const std::string mine = gathered(dir, "mine.csv", dynamic, "mytrack");
        EXPECT_EQ(modeColumn(built_in, 10), dynamic ? "track" : "ntrack");
        EXPECT_EQ(modeColumn(mine, 10), "mytrack");
        const std::string a = withoutMode(built_in), b = withoutMode(mine);
        ASSERT_GT(std::count(a.begin(), a.end(), '\n'), 600);
        EXPECT_TRUE(a == b) << "the two gather files differ";
    }
}

// The registry refuses what the shell could not take as a command, in one line, registering
// nothing; the shell runs a registered controller by its name, and status says whose law runs.
TEST(UserController, TheRegistryAndTheShellLineRefuseBadInputInOneLine) {
    Session s(loadModelFile(testing::kitModelPath()));
    auto refused = [&](ControllerDeclaration d, const std::string& said) {
        try {
            s.addController(std::move(d));
            ADD_FAILURE() << "accepted: " << said;
        } catch (const SessionError& e) {
            EXPECT_NE(std::string(e.what()).find(said), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        }
    };
    refused(labTrack("Bad Name", true), "is not a command's name");
    refused(labTrack("track", true), "is a built-in mode's name");
    ControllerDeclaration none = labTrack("nofactory", true);
    none.make = nullptr;
    refused(none, "no factory");
    EXPECT_TRUE(s.controllerNames().empty());
    s.addController(labTrack("mytrack", true));
    refused(labTrack("mytrack", true), "already registered");

    std::ostringstream out;
    Shell shell(loadModelFile(testing::kitModelPath()), out, testing::tempDir("user_shell"));
    shell.session().addController(labTrack("mytrack", true));
    shell.execute("setx 0.4 0.2 0.7 0.8 0 0.6 0");
    shell.execute("mytrack 0.6 0.1 0.5 0.8 0 0.6 0");
    shell.execute("wait 0.1");
    EXPECT_EQ(shell.session().modeName(), "mytrack");
    EXPECT_NE(shell.session().status().find("mode mytrack (a controller of one's own: the test's "
                                            "C++)"),
              std::string::npos)
        << shell.session().status();
    EXPECT_THROW(shell.execute("mytrack 9 9 9 1 0 0 0"), ShellError);  // unreachable
    EXPECT_THROW(shell.execute("mytrack 0.6 x 0.5 1 0 0 0"), ShellError);
    EXPECT_THROW(shell.execute("nosuch 1 2"), ShellError);
    EXPECT_EQ(shell.session().modeName(), "mytrack");  // the refusals changed nothing
    // help lists it after the built-ins, and `help NAME` gives its usage.
    shell.execute("help");
    EXPECT_NE(out.str().find("controllers of one's own:"), std::string::npos) << out.str();
    EXPECT_NE(out.str().find("mytrack X Y Z ORIENTATION.."), std::string::npos);
    // Its line is in the session's log as typed.
    bool logged = false;
    for (const LoggedCommand& c : shell.session().commandLog())
        logged = logged || c.line.rfind("mytrack 0.6 0.1 0.5", 0) == 0;
    EXPECT_TRUE(logged);
}

// A controller that throws, returns NaN or the wrong size: one line naming it and the tick, the
// recording whole up to there.
// No controller of one's own takes a shell command's word (the shell would run its own command
// under it, and a rerun too): the session's list is the shell's table, every word refused.
TEST(UserController, AShellCommandsWordIsRefused) {
    const std::vector<std::string>& reserved = Session::shellCommandWords();
    for (const std::string& word : Shell::commandNames()) {
        EXPECT_NE(std::find(reserved.begin(), reserved.end(), word), reserved.end())
            << word << " is a shell command the session does not know of";
    }
    Session s(loadModelFile(testing::kitModelPath()));
    for (const char* word : {"impedance", "status", "wait", "fdes"}) {
        ControllerDeclaration d = labTrack(word, true);
        try {
            s.addController(d);
            ADD_FAILURE() << word << " registered";
        } catch (const SessionError& e) {
            EXPECT_NE(std::string(e.what()).find("shell command's name"), std::string::npos)
                << e.what();
        }
    }
    EXPECT_TRUE(s.controllerNames().empty());
}

TEST(UserController, ABadControllerStopsTheRunInOneLine) {
    struct Faulty : UserController {
        int how;
        explicit Faulty(int h) : how(h) {}
        void torques(const ControllerInput& in, ControllerOutput& out) const override {
            out.tau = in.G();
            if (in.t() < 0.05) return;
            if (how == 0) throw std::runtime_error("my law broke");
            if (how == 1) out.tau[2] = std::nan("");
            if (how == 2) out.tau.resize(3);
        }
    };
    const char* said[] = {"my law broke", "torque 3 is NaN", "torques of size 3"};
    // Under the sampled servo (rkm), and under CVODE with the controller at every evaluation
    // (its error passes through CVODE's callback as it was).
    for (int k = 0; k < 6; ++k) {
        const int how = k % 3;
        const bool cvode = k >= 3;
        SCOPED_TRACE(std::to_string(how) + (cvode ? " cvode-bdf continuous" : " rkm sampled"));
        Session s(loadModelFile(testing::kitModelPath()));
        if (cvode) {
            s.setIntegrator("cvode-bdf");
            s.setContinuous();
        }
        ControllerDeclaration d;
        d.name = "bad";
        d.make = [how](const ControllerStart&) { return std::make_unique<Faulty>(how); };
        s.addController(d);
        const std::string dir = testing::tempDir("user_bad");
        Recorder r(s, dir + "/b.csv", 100, true);
        s.attach(r);
        s.startController("bad");
        try {
            s.run(0.2);
            ADD_FAILURE() << "ran";
        } catch (const ControllerError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(cvode ? "bad (C++): at t = 0.0" : "bad (C++): at t = 0.05"),
                      std::string::npos)
                << m;
            EXPECT_NE(m.find(said[how]), std::string::npos) << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        }
        s.detach(r);
        if (cvode) {  // the last step CVODE accepted before the evaluation that threw
            EXPECT_LE(s.time(), 0.05 + 1e-9);
            EXPECT_GT(s.time(), 0.03);
        } else {
            EXPECT_NEAR(s.time(), 0.05, 1e-9);
        }
        EXPECT_EQ(testing::gatherProblem(dir + "/b.csv", 6), "");
    }
}

}  // namespace
}  // namespace osclab
