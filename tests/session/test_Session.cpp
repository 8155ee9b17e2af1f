// The typed API under the shell (session/Session.h, session/Recorder.h): the same motion through
// the API and through shell lines gives the same gather file byte for byte; a memory recording
// holds the file's rows; bad values throw the shell's one line and change nothing; sessions are
// independent (their own interrupt flag; two on two threads give the serial results).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "model/ModelFile.h"
#include "model/OperationalSpace.h"
#include "session/Recorder.h"
#include "session/Session.h"
#include "session/SessionImpl.h"
#include "shell/Rerun.h"
#include "shell/Shell.h"
#include "simulation/Simulation.h"
#include "support/Fixtures.h"
#include "support/TempDir.h"

namespace osclab {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;

Eigen::VectorXd degrees(std::initializer_list<double> d) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(d.size()));
    Eigen::Index i = 0;
    for (double v : d) q[i++] = v * kDeg;  // as the shell converts what is typed
    return q;
}

// A motion through every family of the API: joint goto and spline, IK spline, operational goto,
// hold and track, with changed gains and limits, recorded at 100 Hz.
void apiMotion(Session& s, Recorder& r, Recorder* also = nullptr) {
    s.setQ(degrees({10.8, -32.2, 23.5, -10.5, 82.3, -1.6}));
    s.attach(r);
    if (also) s.attach(*also);
    s.setGains(150, 25, GainFamily::Joint);
    s.jointGoto(degrees({0, -20, 30, 0, 40, 0}));
    s.run(0.4);
    s.jointTrack(degrees({5, -25, 35, 5, 45, 5}), Law::NonDynamic);
    s.run(0.4);
    s.hold();
    s.run(0.2);
    s.setVmax(0.3);
    s.gotoPose(Pose::with({0.45, 0.15, 0.45}, Orientation::quaternion(0.8, 0, 0.6, 0)));
    s.run(0.4);
    s.setWmax(45 * kDeg);
    s.setOrientation(Representation::EulerZYZ);  // planned in Euler angles, as typed
    s.track(Pose::with({0.5, 0.1, 0.5},
                       Orientation::of(Representation::EulerZYZ, {10, 40, -5}, AngleUnit::Degree)));
    s.run(0.5);
    s.setOrientation(Representation::Quaternion);
    s.xtrack(Pose::with({0.45, 0.15, 0.45}, Orientation::quaternion(0.8, 0, 0.6, 0)));
    s.run(0.4);
}

const char* kShellMotion[] = {
    "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6",
    "startgather g.csv 100",
    "kp 150 joint",
    "kv 25 joint",
    "jgoto 0 -20 30 0 40 0",
    "wait 0.4",
    "njtrack 5 -25 35 5 45 5",
    "wait 0.4",
    "hold",
    "wait 0.2",
    "vmax 0.3",
    "goto 0.45 0.15 0.45 0.8 0 0.6 0",
    "wait 0.4",
    "wmax 45",
    "orientation euler-zyz",
    "track 0.5 0.1 0.5 10 40 -5",
    "wait 0.5",
    "orientation quaternion",
    "xtrack 0.45 0.15 0.45 0.8 0 0.6 0",
    "wait 0.4",
    "stopgather",
};

TEST(Session, TheApiAndTheShellWriteTheSameGatherFile) {
    const std::string dir = testing::tempDir("session_same_file");
    {
        std::ostringstream out, notes;
        Shell shell(loadModelFile(testing::kitModelPath()), out, dir + "/shell");
        shell.setNotes(notes);
        for (const char* line : kShellMotion) shell.execute(line);
    }
    Session s(loadModelFile(testing::kitModelPath()));
    std::ostringstream notes;
    s.setNotes(notes);
    Recorder file(s, dir + "/api/g.csv", 100);
    apiMotion(s, file);
    s.detach(file);
    const std::string a = testing::readAll(dir + "/shell/g.csv"),
                      b = testing::readAll(dir + "/api/g.csv");
    ASSERT_GT(std::count(a.begin(), a.end(), '\n'), 200);
    EXPECT_TRUE(a == b) << "the API's gather file differs from the shell's";
    // Every mode ran (xtrack runs as a joint spline).
    for (const char* mode : {",jgoto,", ",njtrack,", ",hold,", ",goto,", ",track,", ",jtrack,"})
        EXPECT_NE(a.find(mode), std::string::npos) << mode;
}

// A session driven from C++ logs the shell line of each call (setCallLog): the log is the shell
// motion's, line for line, and the file's sidecar reruns (osclab rerun) to the same file, byte
// for byte: the lines' numbers read back as the doubles the calls were given.
TEST(Session, TheApiLogsTheShellLinesAndItsSidecarReruns) {
    const std::string dir = testing::tempDir("session_log");
    Session s(loadModelFile(testing::kitModelPath()));
    std::ostringstream notes;
    s.setNotes(notes);
    ASSERT_TRUE(s.callLog());
    Recorder file(s, dir + "/api run/g.csv", 100);
    apiMotion(s, file);
    s.detach(file);
    std::vector<std::string> logged;
    for (const LoggedCommand& c : s.commandLog()) logged.push_back(c.line);
    std::vector<std::string> expected(std::begin(kShellMotion), std::end(kShellMotion));
    expected[1] = "startgather " + dir + "/api run/g.csv 100 overwrite";  // as given, a space too
    EXPECT_EQ(logged, expected);
    // The track's plan is logged with its line, as the shell logs it.
    const auto track =
        std::find_if(s.commandLog().begin(), s.commandLog().end(),
                     [](const LoggedCommand& c) { return c.line.rfind("track", 0) == 0; });
    ASSERT_NE(track, s.commandLog().end());
    EXPECT_NE(track->planned.find("\"duration\""), std::string::npos) << track->planned;

    std::ostringstream rerun_notes;
    const RerunResult r = rerunGather(dir + "/api run/g.csv.json", dir + "/rerun", rerun_notes);
    EXPECT_TRUE(r.compared);
    EXPECT_TRUE(r.identical) << r.difference << "\n" << rerun_notes.str();
    EXPECT_EQ(r.commands, static_cast<long>(expected.size()) - 1);  // up to the stopgather
}

// Angles go into the log in degrees that the shell turns back into the very radians given; other
// numbers in their shortest exact text; a call made inside another is not logged apart; a session
// whose driver logs (the shell) logs nothing itself.
TEST(Session, LoggedNumbersReadBackExactly) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> angle(-4 * M_PI, 4 * M_PI), any(-1e3, 1e3);
    int suffixed = 0;
    for (int i = 0; i < 20000; ++i) {
        const double rad = angle(rng), x = any(rng);
        // As the shell reads an angle: degrees, or radians with the suffix rad.
        const std::string text = detail::degrees(rad);
        const bool radians = text.size() > 3 && text.compare(text.size() - 3, 3, "rad") == 0;
        const double back = radians ? std::strtod(text.substr(0, text.size() - 3).c_str(), nullptr)
                                    : std::strtod(text.c_str(), nullptr) * kDeg;
        ASSERT_EQ(back, rad) << rad << " logged as " << text;
        suffixed += radians;
        ASSERT_EQ(std::strtod(detail::exact(x).c_str(), nullptr), x) << x;
    }
    // About one radian value in eleven has no degree text that the shell turns back into it
    // (docs/api.md: 1811 of these 20000).
    EXPECT_GT(suffixed, 1500) << suffixed << " of 20000";
    EXPECT_LT(suffixed, 2200) << suffixed << " of 20000";
    EXPECT_EQ(detail::degrees(30 * kDeg), "30");
    EXPECT_EQ(detail::exact(0.1501), "0.1501");
    EXPECT_EQ(detail::exact(1e-6), "1e-06");

    Session s(loadModelFile(testing::kitModelPath()));
    s.setLimits(0.25, 0.8, 50 * kDeg);  // three setters, each its line
    s.setPolicy(Session::Policy::Damped, 0.04, 0.02);
    s.setIntegrator("rk3", 1e-7);
    s.setPosture(degrees({0, -30, 60, 0, 30, 0}));
    std::vector<std::string> logged;
    for (const LoggedCommand& c : s.commandLog()) logged.push_back(c.line);
    EXPECT_EQ(logged, (std::vector<std::string>{"vmax 0.25", "amax 0.8", "wmax 50",
                                                "policy damped 0.04 0.02", "integrator rk3 1e-07",
                                                "posture 0 -30 60 0 30 0"}));
    // The shell reads an angle with the suffix rad as radians, exactly.
    {
        std::ostringstream out;
        Shell shell(loadModelFile(testing::kitModelPath()), out, ".");
        shell.execute("setq 0.5rad -30 -1.25e-1rad 0 30 0");
        EXPECT_EQ(shell.session().q()[0], 0.5);
        EXPECT_EQ(shell.session().q()[2], -0.125);
        EXPECT_EQ(shell.session().q()[1], -30 * kDeg);
        try {
            shell.execute("setq 0.5xrad 0 0 0 0 0");
            ADD_FAILURE() << "accepted";
        } catch (const ShellError& e) {
            EXPECT_STREQ(e.what(),
                         "setq: '0.5xrad' is not an angle (degrees, or radians as 0.5rad)");
        }
    }
    s.setCallLog(false);
    s.setKp(100);
    EXPECT_EQ(s.commandLog().size(), logged.size());
    // A refused value logs nothing.
    s.setCallLog(true);
    EXPECT_THROW(s.setKp(-1), SessionError);
    EXPECT_EQ(s.commandLog().size(), logged.size());
}

TEST(Session, AMemoryRecordingHoldsTheFileRows) {
    const std::string dir = testing::tempDir("session_memory");
    Session s(loadModelFile(testing::kitModelPath()));
    std::ostringstream notes;
    s.setNotes(notes);
    Recorder file(s, dir + "/g.csv", 100);
    Recorder memory(s, 100);
    apiMotion(s, file, &memory);
    s.detach(file);
    s.detach(memory);
    const GatherFile back(dir + "/g.csv");
    const Eigen::MatrixXd rows = memory.rows();
    ASSERT_EQ(static_cast<std::size_t>(rows.rows()), back.size());
    ASSERT_EQ(memory.columns(), gatherColumns(6));
    const Eigen::Index mode = std::find(memory.columns().begin(), memory.columns().end(), "mode") -
                              memory.columns().begin();
    for (std::size_t i = 0; i < back.size(); ++i) {
        const std::vector<double> v = gatherValues(back[i]);
        for (Eigen::Index j = 0; j < rows.cols(); ++j) {
            if (j == mode) continue;  // text in the file, NaN in memory
            const double x = rows(static_cast<Eigen::Index>(i), j),
                         y = v[static_cast<std::size_t>(j)];
            // The file prints 9 significant digits.
            ASSERT_NEAR(x, y, 1e-8 * std::max(1.0, std::abs(y)))
                << memory.columns()[static_cast<std::size_t>(j)] << " row " << i;
        }
    }
    EXPECT_EQ(memory.column("t").size(), rows.rows());
    EXPECT_THROW(memory.column("no_such_column"), SessionError);
}

TEST(Session, ABadValueThrowsTheShellsLineAndChangesNothing) {
    Session s(loadModelFile(testing::kitModelPath()));
    std::ostringstream notes;
    s.setNotes(notes);
    const std::string before = s.settingsJson();
    auto message = [](auto&& f) {
        try {
            f();
        } catch (const SessionError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    EXPECT_EQ(message([&] { s.setVmax(-1); }).rfind("vmax: -1 is outside the allowed range", 0),
              0u);
    EXPECT_EQ(message([&] { s.setKp(std::nan("")); }).rfind("kp: nan is outside", 0), 0u);
    EXPECT_EQ(message([&] {
                  s.jointGoto(degrees({0, 0, 1e6, 0, 0, 0}));
              }).rfind("jgoto: joint 3 = 1000000 deg is outside its range", 0),
              0u);
    EXPECT_EQ(message([&] {
                  s.jointGoto(degrees({0, 0}));
              }),
              "jgoto: expected 6 joint angles (deg), got 2");
    EXPECT_EQ(message([&] {
                  s.gotoPose(Pose::with({3, 0, 0}, Orientation::quaternion(1, 0, 0, 0)));
              }).rfind("goto: ", 0),
              0u);
    EXPECT_NE(message([&] {
                  s.track(Pose::point(0.4, 0.1, 0.4), Law::NonDynamic);
              }).find("ntrack: a quaternion pose is x y z and 4 orientation values"),
              std::string::npos);
    EXPECT_EQ(message([&] {
                  s.setTask(TaskSpace::Hierarchy, {"position", "nonsense"});
              }).rfind("task: ", 0),
              0u);
    EXPECT_EQ(message([&] { s.setIntegrator("rk9"); }).rfind("integrator: ", 0), 0u);
    EXPECT_EQ(s.settingsJson(), before);
    EXPECT_EQ(s.modeName(), "float");
    EXPECT_EQ(s.time(), 0.0);
}

TEST(Session, UnderTaskPositionAPointIsAWholeGoal) {
    Session s(loadModelFile(dataDirectory() + "/models/fr3.urdf"));
    std::ostringstream notes;
    s.setNotes(notes);
    s.setQ(degrees({0, -30, 0, -120, 0, 90, 45}));
    s.setTask(TaskSpace::Position);
    const Eigen::Vector3d goal(0.45, 0.1, 0.35);
    s.track(Pose::point(goal));
    s.settle(1e-3, 10);
    EXPECT_LT((s.pose(Representation::Quaternion).head<3>() - goal).norm(), 1e-3);
    EXPECT_TRUE(notes.str().empty()) << notes.str();  // no orientation was typed: no note
}

// The gather's singularity columns measure the active task's rows of J: σ_min is σ_3 of the
// linear rows under task position (and σ_6 of all six under task pose), recomputed here by a
// plain SVD at each row's configuration; a 3-joint arm on a position task is not singular
// (before, every row said singular = 1 and σ_min = 0).
TEST(Session, TheSingularityColumnsAreThoseOfTheActiveTask) {
    // The PUMA's first three joints with the tool 0.43 m out along link 3's x axis (the kit's
    // tool sits on axis 3, where the elbow cannot move it: a 3-joint arm of rank 2).
    const std::string kit = testing::readAll(testing::kitModelPath());
    std::string three =
        kit.substr(0, kit.find("  - name: wrist1")) + kit.substr(kit.find("end_effector:"));
    const std::string on_axis = "offset: {alpha: 0, a: 0, d: 0.06";
    ASSERT_NE(three.find(on_axis), std::string::npos);
    three.replace(three.find(on_axis), on_axis.size(), "offset: {alpha: 0, a: 0.43, d: 0.06");
    struct Arm {
        RobotModel model;
        Eigen::VectorXd q0;
        Eigen::Vector3d goal;
    };
    const std::vector<Arm> arms = {
        {parseModelText(three, "arm3.yaml"), degrees({10, -30, 40}), {0.55, 0.25, 0.45}},
        {loadModelFile(dataDirectory() + "/models/fr3.urdf"),
         degrees({0, -30, 0, -120, 0, 90, 45}),
         {0.45, 0.1, 0.35}}};
    for (const Arm& arm : arms) {
        for (const TaskSpace task : {TaskSpace::Position, TaskSpace::Pose}) {
            if (task == TaskSpace::Pose && arm.model.dof() < 6) continue;
            Session s(arm.model);
            std::ostringstream notes;
            s.setNotes(notes);
            s.setQ(arm.q0);
            s.setTask(task);
            Recorder r(s, 100);
            s.attach(r);
            if (task == TaskSpace::Position) {
                s.track(Pose::point(arm.goal));
            } else {
                s.hold();
            }
            s.run(1.0);
            const Eigen::MatrixXd rows = r.rows();
            const auto col = [&](const std::string& name) {
                return std::find(r.columns().begin(), r.columns().end(), name) -
                       r.columns().begin();
            };
            const Plant plant(arm.model);
            OpSpaceData d(plant);
            const int n = arm.model.dof();
            for (Eigen::Index i = 0; i < rows.rows(); ++i) {
                const Eigen::VectorXd q = rows.row(i).segment(1, n).transpose();
                computeOperationalSpace(plant, testing::realizedState(plant, q, q * 0), d);
                const Eigen::MatrixXd Jt = task == TaskSpace::Position
                                               ? Eigen::MatrixXd(d.J.topRows(3))
                                               : Eigen::MatrixXd(d.J);
                const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Jt).singularValues();
                const double expected = sv(std::min<Eigen::Index>(Jt.rows(), n) - 1);
                ASSERT_NEAR(rows(i, col("sigma_min")), expected, 1e-9 * sv(0))
                    << arm.model.name << " " << taskSpaceName(task) << " row " << i;
                ASSERT_EQ(rows(i, col("singular")), 0.0)
                    << arm.model.name << " " << taskSpaceName(task) << " row " << i;
            }
            EXPECT_GT(rows.rows(), 90);
        }
    }
}

TEST(Session, EachSessionHasItsOwnInterruptFlag) {
    Session a(loadModelFile(testing::kitModelPath())), b(loadModelFile(testing::kitModelPath()));
    std::ostringstream notes;
    a.setNotes(notes);
    b.setNotes(notes);
    a.jointHold();
    b.jointHold();
    a.interruptFlag() = true;
    b.run(0.05);  // a's flag does not stop b
    EXPECT_NEAR(b.time(), 0.05, 1e-12);
    try {
        a.run(0.05);
        FAIL() << "a's run was not interrupted";
    } catch (const SessionError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("interrupted at t = 0", 0), 0u) << e.what();
    }
    EXPECT_FALSE(a.interruptFlag().load());  // lowered when the run stopped on it
    a.run(0.05);
    EXPECT_NEAR(a.time(), 0.05, 1e-12);
}

// A run that diverges throws the simulation's DivergenceError (simulation/SimulationErrors.h,
// public with Session.h), not a SessionError, and leaves the state where it stopped. A 10 Hz
// servo holding a 5° joint goto: the sampled loop is unstable (kv T = 4 > 2), and with ideal
// actuators the motion grows until the divergence check stops it.
TEST(Session, ADivergenceThrowsItsOwnErrorAndKeepsTheState) {
    Session s(loadModelFile(testing::kitModelPath()));
    std::ostringstream notes;
    s.setNotes(notes);
    s.setServoRate(10);
    s.setTorqueLimits(false);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
    q[0] = 5 * M_PI / 180;
    s.jointGoto(q);
    bool diverged = false;
    try {
        s.run(60);
    } catch (const SessionError& e) {
        FAIL() << "a divergence came as a SessionError: " << e.what();
    } catch (const DivergenceError& e) {
        diverged = true;
        EXPECT_NE(std::string(e.what()).find("diverged at t = "), std::string::npos) << e.what();
    }
    ASSERT_TRUE(diverged) << "the unstable servo ran 60 s";
    EXPECT_GT(s.time(), 0.0);
    EXPECT_LT(s.time(), 60.0);
    EXPECT_TRUE(s.q().allFinite());
}

TEST(Session, TwoSessionsOnTwoThreadsGiveTheSerialResults) {
    auto once = [] {
        Session s(loadModelFile(testing::kitModelPath()));
        std::ostringstream notes;
        s.setNotes(notes);
        Recorder r(s, 200);
        apiMotion(s, r);
        return r.rows();
    };
    const Eigen::MatrixXd serial = once();
    Eigen::MatrixXd x, y;
    std::thread t1([&] { x = once(); }), t2([&] { y = once(); });
    t1.join();
    t2.join();
    auto same = [](const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) {
        // Equal bit for bit, the mode column (NaN) included.
        return p.rows() == q.rows() && p.cols() == q.cols() &&
               std::memcmp(p.data(), q.data(),
                           sizeof(double) * static_cast<std::size_t>(p.size())) == 0;
    };
    EXPECT_TRUE(same(serial, x));
    EXPECT_TRUE(same(serial, y));
}

// A recorder destroyed while attached is detached (its file's sidecar final), and one that
// outlives its session ends with it: the session never reads a dead recorder, and a recording
// never reads a dead session.
TEST(Session, ARecorderEndsSafelyBeforeOrAfterItsSession) {
    const std::string dir = testing::tempDir("session_recorder_life");
    std::ostringstream notes;
    Session s(loadModelFile(testing::kitModelPath()));
    s.setNotes(notes);
    s.jointHold();
    {
        Recorder early(s, dir + "/early.csv", 100);
        s.attach(early);
        s.run(0.1);
    }  // destroyed attached
    s.run(0.1);
    const nlohmann::json a = nlohmann::json::parse(testing::readAll(dir + "/early.csv.json"));
    EXPECT_EQ(a["gather"]["complete"], true);
    EXPECT_EQ(a["gather"]["rows"], 11);

    auto gone = std::make_unique<Session>(loadModelFile(testing::kitModelPath()));
    gone->setNotes(notes);
    Recorder memory(*gone, 100), file(*gone, dir + "/late.csv", 100);
    gone->attach(memory);
    gone->attach(file);
    EXPECT_THROW(s.attach(memory), SessionError);  // made for another session
    gone->jointHold();
    gone->run(0.1);
    gone.reset();  // the recorders end with it
    EXPECT_TRUE(memory.finished());
    EXPECT_EQ(memory.rows().rows(), 11);
    EXPECT_EQ(memory.column("t").size(), 11);
    EXPECT_DOUBLE_EQ(memory.column("t")[10], memory.rows()(10, 0));
    const nlohmann::json b = nlohmann::json::parse(testing::readAll(dir + "/late.csv.json"));
    EXPECT_EQ(b["gather"]["complete"], true);
    EXPECT_TRUE(notes.str().empty()) << notes.str();
}

TEST(Session, TheModeCommandsAreTheShells) {
    EXPECT_EQ(sessionModeCommands(), Shell::modeCommandNames());
}

// ---- issue 40: one call at a time, values checked where they enter ------------------------------

// Two threads on one session for 5 s (the probe's: one in run(0.05), the other calling status,
// hold, setQ and run): nothing crashes; a call made while the other thread's is under way is
// refused with "session busy" and changes nothing; calls that got the session ran.
TEST(SessionThreads, ASessionSharedByTwoThreadsSerializesItsCalls) {
    Session s(loadModelFile(testing::kitModelPath()));
    std::ostringstream quiet;
    s.setNotes(quiet);
    s.setQ(degrees({0, -45, 160, 0, 45, 0}));
    s.hold();
    std::atomic<bool> stop{false};
    std::atomic<long> runs{0}, busy{0}, other_calls{0}, unexpected{0};
    std::string first_unexpected;
    std::mutex m;
    const auto note = [&](const std::exception& e) {
        if (std::string(e.what()).find("session busy: another thread is in ") !=
            std::string::npos) {
            ++busy;
            return;
        }
        ++unexpected;
        const std::lock_guard<std::mutex> lock(m);
        if (first_unexpected.empty()) first_unexpected = e.what();
    };
    std::thread runner([&] {
        while (!stop) {
            try {
                s.run(0.05);
                ++runs;
            } catch (const std::exception& e) {
                note(e);
            }
        }
    });
    std::thread caller([&] {
        for (long k = 0; !stop; ++k) {
            try {
                switch (k % 4) {
                    case 0:
                        (void)s.status();
                        break;
                    case 1:
                        s.hold();
                        break;
                    case 2:
                        s.setQ(degrees({0, -45, 160, 0, 45, 0}));
                        s.hold();
                        break;
                    default:
                        s.run(0.01);
                        break;
                }
                ++other_calls;
            } catch (const std::exception& e) {
                note(e);
            }
        }
    });
    std::this_thread::sleep_for(std::chrono::seconds(5));
    stop = true;
    runner.join();
    caller.join();
    EXPECT_EQ(unexpected, 0) << first_unexpected;
    EXPECT_GT(runs, 10);
    EXPECT_GT(busy, 10);         // the two did meet
    EXPECT_GT(other_calls, 10);  // and the second thread's calls ran between the runs
    EXPECT_TRUE(s.q().allFinite());
    // A refused call changed nothing: the session is usable and consistent afterwards.
    const double t = s.time();
    s.run(0.01);
    EXPECT_NEAR(s.time(), t + 0.01, 1e-12);
}

// The desired twist in the joint modes is J(q_d) q̇_d, from zero: at rest under jhold it is zero,
// and along a joint spline it is the same in two sessions doing the same (the probe saw
// uninitialised memory: 6.95e-310, another value in every process).
TEST(SessionReadings, TheDesiredTwistInJointModesIsComputedFromZero) {
    const auto twistAt = [](double t_after) {
        Session s(loadModelFile(testing::kitModelPath()));
        std::ostringstream quiet;
        s.setNotes(quiet);
        s.setQ(degrees({0, -45, 160, 0, 45, 0}));
        s.jointHold();
        Eigen::Vector3d p;
        Eigen::Matrix3d R;
        Eigen::Matrix<double, 6, 1> held;
        held.setConstant(std::numeric_limits<double>::quiet_NaN());  // what a caller passes in
        EXPECT_TRUE(s.desiredTip(p, R, &held));
        EXPECT_EQ(held, (Eigen::Matrix<double, 6, 1>::Zero()));
        s.jointTrack(degrees({20, -30, 150, 10, 40, 5}));
        s.run(t_after);
        Eigen::Matrix<double, 6, 1> twist;
        twist.setConstant(1e300);
        EXPECT_TRUE(s.desiredTip(p, R, &twist));
        return twist;
    };
    const Eigen::Matrix<double, 6, 1> a = twistAt(0.3), b = twistAt(0.3);
    EXPECT_TRUE(a.allFinite());
    EXPECT_EQ(a, b);
    EXPECT_GT(a.norm(), 1e-3);  // the spline moves the tip
    EXPECT_LT(a.norm(), 10.0);  // at a speed an arm has, not 1e300 added to
}

// Every value that reaches the plant is checked where it enters, with the shell's one line, and
// a refusal changes nothing.
TEST(SessionValues, ValuesTheShellRefusesTheApiRefusesToo) {
    Session s(loadModelFile(testing::kitModelPath()));
    std::ostringstream quiet;
    s.setNotes(quiet);
    for (const double rate :
         {std::nan(""), -1.0, std::numeric_limits<double>::infinity(), 1e9, 1e-3}) {
        SCOPED_TRACE(rate);
        try {
            Recorder r(s, rate);
            ADD_FAILURE() << "a recorder at " << rate << " Hz";
        } catch (const SessionError& e) {
            EXPECT_NE(std::string(e.what()).find("startgather: "), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("is outside the allowed range [0.01, 100000] Hz"),
                      std::string::npos)
                << e.what();
        }
    }
    const std::string dir = testing::tempDir("session_values");
    const std::string nul = dir + "/run.csv" + std::string(1, '\0') + "x";
    EXPECT_THROW(Recorder(s, nul, 100), SessionError);
    EXPECT_FALSE(fs::exists(dir + "/run.csv"));
    EXPECT_FALSE(fs::exists(dir + "/run.csv.json"));
    try {  // a folder: bad input (exit 2), not a failure (SessionFailure, exit 1)
        Recorder(s, dir, 100);
        ADD_FAILURE() << "a folder was taken as a gather file";
    } catch (const SessionFailure&) {
        ADD_FAILURE() << "a folder as a gather file is a failure (exit 1), not bad input";
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
    }
    // fdir: the direction of huge and of tiny vectors, only all zeros refused.
    s.setForceDirection({1e200, 1e200, 1e200});
    EXPECT_NEAR((s.forceTask().direction - Eigen::Vector3d::Constant(1 / std::sqrt(3.0))).norm(), 0,
                1e-15);
    s.setForceDirection({0, 0, -1e-9});
    EXPECT_EQ(s.forceTask().direction, Eigen::Vector3d(0, 0, -1));
    EXPECT_THROW(s.setForceDirection({0, 0, 0}), SessionError);
    EXPECT_THROW(s.setForceDirection({0, std::nan(""), 1}), SessionError);
    EXPECT_EQ(s.forceTask().direction, Eigen::Vector3d(0, 0, -1));
    // command(q, dq): a speed no run reaches is refused, as a NaN one is; never NaN torques.
    const Eigen::VectorXd q = degrees({0, -45, 160, 0, 45, 0});
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(6);
    s.hold();
    EXPECT_TRUE(s.commandAt(0, q, dq).allFinite());
    dq[2] = 1e308;
    EXPECT_THROW(s.commandAt(0, q, dq), SessionError);
    // A payload too small to be one, and perturbations whose product leaves the range.
    EXPECT_THROW(s.setPayload(5e-324), SessionError);
    EXPECT_THROW(s.setPayload(4.9e-324), SessionError);
    s.setPayload(0);
    EXPECT_THROW(s.setPayload(1e-7), SessionError);
    for (int k = 0; k < 154; ++k) {
        try {
            s.perturb(5, LinkProperty::Mass, 0.01);
        } catch (const SessionError& e) {
            EXPECT_EQ(k, 1) << "refused at the " << k + 1 << "th";
            EXPECT_NE(std::string(e.what()).find("the factors on one link multiply"),
                      std::string::npos)
                << e.what();
            break;
        }
    }
    EXPECT_EQ(s.trueArm().perturbations.size(), 1u);
    s.run(0.01);
    EXPECT_TRUE(s.q().allFinite());
}

// The divergence guard: 1000 rad/s by default; under `divergence limits` each joint's bound is
// ten times its velocity limit (the FR3's joint 7: 52.6 rad/s, where the probe's unstable law
// ran to 129 rad/s and "succeeded"), 1000 rad/s for a joint without one; `divergence SPEED`
// sets one for all; a joint past its velocity limit is warned of once a run, in the notes and
// in the sidecar, whatever the bound.
TEST(SessionValues, TheDivergenceBoundComesFromTheVelocityLimits) {
    Session fr3(loadModelFile(testing::fr3ModelPath()));
    std::ostringstream notes;
    fr3.setNotes(notes);
    EXPECT_DOUBLE_EQ(fr3.simulation().speedBound(6), 1000.0);  // the default
    fr3.setDivergence(0);                                      // `divergence limits`
    const Simulation& sim = fr3.simulation();
    EXPECT_DOUBLE_EQ(sim.speedBound(6), 10 * fr3.model().joints[6].velocity_limit);
    Session puma(loadModelFile(testing::kitModelPath()));
    EXPECT_DOUBLE_EQ(puma.simulation().speedBound(0), 1000.0);
    // An unstable joint law: a huge kv under the non-dynamic joint hold at a slow servo.
    fr3.setTorqueLimits(false);
    fr3.setServoRate(100);
    fr3.setGains(1e6, 1e4, GainFamily::Joint);
    Eigen::VectorXd q0(7);
    q0 << 0, -0.3, 0, -2.0, 0, 1.8, 0.8;
    fr3.setQ(q0);
    const std::string dir = testing::tempDir("session_divergence");
    Recorder rec(fr3, dir + "/d.csv", 100);
    fr3.attach(rec);
    fr3.jointHold(Law::NonDynamic);
    try {
        fr3.run(2.0);
        ADD_FAILURE() << "the unstable law ran its 2 s";
    } catch (const DivergenceError& e) {
        // Stopped at a joint's own bound (26.2 or 52.6 rad/s), not at the old 1000 rad/s.
        const std::string said = e.what();
        EXPECT_TRUE(said.find("beyond the bound of 26.2 rad/s") != std::string::npos ||
                    said.find("beyond the bound of 52.6 rad/s") != std::string::npos ||
                    said.find("beyond the bound of 41.8 rad/s") != std::string::npos)
            << said;
    }
    fr3.detach(rec);
    EXPECT_FALSE(fr3.warnings().empty());
    EXPECT_NE(notes.str().find("passed its velocity limit"), std::string::npos) << notes.str();
    const nlohmann::json side = nlohmann::json::parse(testing::readAll(dir + "/d.csv.json"));
    ASSERT_TRUE(side.contains("warnings"));
    EXPECT_NE(side["warnings"][0].get<std::string>().find("passed its velocity limit"),
              std::string::npos);
    puma.setDivergence(50);
    EXPECT_DOUBLE_EQ(puma.simulation().speedBound(0), 50.0);
    EXPECT_THROW(puma.setDivergence(-1), SessionError);
    EXPECT_THROW(puma.setDivergence(std::nan("")), SessionError);
    EXPECT_DOUBLE_EQ(puma.divergence(), 50.0);
    puma.setDivergence(0);
    EXPECT_DOUBLE_EQ(puma.simulation().speedBound(0), 1000.0);  // no velocity limit
}

// `zerotime` (issue 40): the clock back to 0, the state, mode and settings kept, and a mode that
// does not read the clock runs on exactly as it would have (under rk4, whose steps carry no
// memory, the joint angles agree to round-off with a session that kept its clock). Refused,
// nothing changed, while a Recorder is attached and under a trajectory.
TEST(SessionTime, ZeroTimeSetsTheClockToZeroAndKeepsTheRest) {
    Session a(loadModelFile(testing::kitModelPath())), b(loadModelFile(testing::kitModelPath()));
    for (Session* s : {&a, &b}) {
        s->setIntegrator("rk4");
        s->setQ(degrees({0, -45, 160, 0, 45, 0}));
        s->jointGoto(degrees({20, -30, 140, 10, 30, 5}));
        s->run(0.3);
    }
    a.zeroTime();
    EXPECT_EQ(a.time(), 0.0);
    EXPECT_EQ(a.q(), b.q());
    EXPECT_EQ(a.modeName(), "jgoto");
    a.run(0.4);
    b.run(0.4);
    EXPECT_NEAR(a.time(), 0.4, 1e-12);
    EXPECT_LT((a.q() - b.q()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((a.dq() - b.dq()).cwiseAbs().maxCoeff(), 1e-10);
    const std::vector<LoggedCommand>& log = a.commandLog();
    ASSERT_GE(log.size(), 2u);
    EXPECT_EQ(log[log.size() - 2].line, "zerotime");  // then "wait 0.4"
    // Refused while a Recorder is attached: its rows would run back in time.
    Recorder r(a, 100);
    a.attach(r);
    a.run(0.05);
    try {
        a.zeroTime();
        ADD_FAILURE() << "zerotime while gathering";
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find("a gather is open"), std::string::npos) << e.what();
    }
    a.detach(r);
    EXPECT_NEAR(a.time(), 0.45, 1e-12);
    // Refused under a trajectory (its spline is a function of time), and after it ends.
    a.jointTrack(degrees({0, -45, 160, 0, 45, 0}));
    a.run(0.1);
    try {
        a.zeroTime();
        ADD_FAILURE() << "zerotime under jtrack";
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find("jtrack follows a trajectory in time"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_NEAR(a.time(), 0.55, 1e-12);
    a.hold();
    a.zeroTime();
    EXPECT_EQ(a.time(), 0.0);
    // The shell's line: `zerotime`, its arguments refused.
    Shell shell(loadModelFile(testing::kitModelPath()), std::cout, testing::tempDir("zerotime"));
    shell.execute("jhold");
    shell.execute("wait 0.1");
    shell.execute("zerotime");
    EXPECT_EQ(shell.session().time(), 0.0);
    EXPECT_THROW(shell.execute("zerotime 1"), ShellError);
}

// Rows on integer counts of the period: a recording started at 8 s for 8 s at 100 Hz has the
// 801 rows of one started at 0, the last at the sidecar's t_end.
TEST(SessionRecording, RowsFallOnIntegerCountsOfThePeriod) {
    for (const double start : {0.0, 3.0, 8.0, 13.0}) {
        SCOPED_TRACE(start);
        Session s(loadModelFile(testing::kitModelPath()));
        s.setQ(degrees({0, -45, 160, 0, 45, 0}));
        s.jointHold();
        if (start > 0) s.run(start);
        Recorder r(s, 100);
        s.attach(r);
        s.run(8);
        s.detach(r);
        const Eigen::VectorXd t = r.column("t");
        ASSERT_EQ(t.size(), 801);
        EXPECT_NEAR(t[800], start + 8, 1e-9);
        for (Eigen::Index k = 0; k < t.size(); ++k)
            ASSERT_NEAR(t[k], start + 0.01 * static_cast<double>(k), 1e-9);
    }
}

// An unknown column names the valid ones.
TEST(SessionRecording, AnUnknownColumnListsTheColumns) {
    Session s(loadModelFile(testing::kitModelPath()));
    Recorder r(s, 100);
    try {
        (void)r.column("p_x");
        ADD_FAILURE();
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find("no column 'p_x' (the columns: t q1"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace osclab
