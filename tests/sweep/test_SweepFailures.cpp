// A sweep as an unlucky user runs it (docs/sweeps.md, "What a sweep leaves"): out of space, two at
// once in one folder, its parent killed with -9, a case that never ends, Ctrl-C, a row cut short
// on disk. In every case the rows on disk are whole, no process outlives the sweep, and
// `--resume` ends with the table of an undisturbed run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "model/ModelFile.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

namespace fs = std::filesystem;

// A sweep of `cases` holds of `seconds` each (kp varies, so the rows differ).
std::string writeSweep(const std::string& dir, int cases, double seconds,
                       const std::string& extra = "") {
    std::ofstream(dir + "/hold.osc") << "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\n"
                                        "startgather hold.csv 100\nwait "
                                     << seconds << "\nstopgather\n";
    std::string values;
    for (int k = 0; k < cases; ++k) values += (k ? ", " : "") + std::to_string(100 + 10 * k);
    std::ofstream(dir + "/s.yaml") << "script: hold.osc\nparameters:\n  - {name: kp, values: ["
                                   << values << "]}\nlines: [\"kp {kp} op\"]\n"
                                   << extra;
    return dir + "/s.yaml";
}

int countLines(const std::string& s) {
    return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

// Files in DIR/cases that a finished sweep must not leave: parts, claims, empty rows.
std::string leftovers(const std::string& dir) {
    std::string found;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir + "/cases", ec)) {
        const std::string name = e.path().filename().string();
        if (name.find(".part") != std::string::npos || e.path().extension() == ".lock" ||
            fs::file_size(e.path()) == 0)
            found += name + " ";
    }
    return found;
}

// The processes whose command line names `marker` (a sweep's unique folder).
int processesNaming(const std::string& marker) {
    int n = 0;
    for (const auto& e : fs::directory_iterator("/proc")) {
        const std::string pid = e.path().filename().string();
        if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
        std::ifstream f(e.path() / "cmdline");
        std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        std::replace(cmd.begin(), cmd.end(), '\0', ' ');
        if (cmd.find(marker) != std::string::npos && cmd.find("osclab") != std::string::npos &&
            cmd.find("bash") == std::string::npos)
            ++n;
    }
    return n;
}

// Starts `osclab ARGS` in the background (stderr to `err_file`, stdout to `out_file`); its pid.
pid_t spawnOsclab(const std::vector<std::string>& args, const std::string& err_file,
                  const std::string& out_file = "/dev/null") {
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> argv{const_cast<char*>(OSCLAB_BINARY)};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        freopen(err_file.c_str(), "w", stderr);
        freopen(out_file.c_str(), "w", stdout);
        execv(OSCLAB_BINARY, argv.data());
        _exit(127);
    }
    return pid;
}

int waitFor(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The reference: the sweep run undisturbed.
std::string referenceTable(const std::string& spec, const std::string& dir) {
    EXPECT_EQ(runOsclab("sweep " + spec + " --out " + dir + "/reference").code, 0);
    return readAll(dir + "/reference/table.csv");
}

// Out of space (a file-size limit: each case's gather file is larger than it): exit 1, one line
// naming the file and the OS error, no row at all (not empty rows counted as done), and a resume
// with room writes the reference table. Today: exit 0, "0 failed", every row 0 bytes.
TEST(SweepFailures, AFullDiskIsAFailureAndLosesNoRow) {
    const std::string dir = tempDir("sweep_full");
    const std::string spec = writeSweep(dir, 3, 0.3);
    const std::string table = referenceTable(spec, dir);
    const CommandResult full =
        runProgram("bash", "-c 'ulimit -f 4; exec " + std::string(OSCLAB_BINARY) + " sweep " +
                               spec + " --out " + dir + "/full'");
    EXPECT_EQ(full.code, 1) << full.err;
    const std::string last = full.err.substr(full.err.rfind("osclab sweep:"));
    EXPECT_EQ(countLines(last), 1) << full.err;
    EXPECT_NE(last.find("File too large"), std::string::npos) << last;
    EXPECT_NE(last.find("hold.csv"), std::string::npos) << "names the file: " << last;
    EXPECT_NE(last.find("--resume"), std::string::npos) << "says how to go on: " << last;
    EXPECT_FALSE(fs::exists(dir + "/full/table.csv"));
    EXPECT_FALSE(fs::exists(dir + "/full/cases/case-00000.csv"));
    EXPECT_EQ(leftovers(dir + "/full"), "");
    // Nor the failed cases' run files (issue 40: they were left behind).
    if (fs::exists(dir + "/full/runs")) {
        for (const auto& e : fs::recursive_directory_iterator(dir + "/full/runs")) {
            EXPECT_FALSE(e.is_regular_file()) << e.path() << " left behind";
        }
    }
    const CommandResult resumed = runOsclab("sweep " + spec + " --out " + dir + "/full --resume");
    EXPECT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_NE(resumed.out.find("0 already done"), std::string::npos) << resumed.out;
    EXPECT_EQ(readAll(dir + "/full/table.csv"), table);
}

// A row on disk that is not whole (empty, cut, of other columns) is not done: --resume runs it
// again and merge refuses it (today merge said "0 cases", exit 0). --retry-errors runs the
// error rows again.
TEST(SweepFailures, ResumeCountsOnlyWholeRows) {
    const std::string dir = tempDir("sweep_rows");
    const std::string spec = writeSweep(dir, 4, 0.2);
    const std::string table = referenceTable(spec, dir);
    const std::string out = dir + "/reference";
    std::ofstream(out + "/cases/case-00000.csv").close();  // 0 bytes
    const std::string row1 = readAll(out + "/cases/case-00001.csv");
    std::ofstream(out + "/cases/case-00001.csv") << row1.substr(0, row1.size() - 9);  // cut
    const CommandResult merged = runOsclab("sweep merge " + out + " --out " + dir + "/m.csv");
    EXPECT_EQ(merged.code, 1) << merged.out;
    EXPECT_NE(merged.err.find("case-00000.csv: not a whole row"), std::string::npos) << merged.err;
    EXPECT_EQ(countLines(merged.err), 1) << merged.err;
    const CommandResult resumed = runOsclab("sweep " + spec + " --out " + out + " --resume");
    EXPECT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_NE(resumed.out.find("4 cases in this shard, 2 already done"), std::string::npos)
        << resumed.out;
    EXPECT_EQ(readAll(out + "/table.csv"), table);

    // An error row (an infrastructure error of old, say) stays with --resume, and runs again
    // with --retry-errors.
    std::string row2 = readAll(out + "/cases/case-00002.csv");
    const std::string header = row2.substr(0, row2.find('\n') + 1);
    std::ofstream(out + "/cases/case-00002.csv")
        << header << "case-00002,0,120,error,,,,,,,,,,,\"directory iterator cannot open\"\n";
    EXPECT_EQ(runOsclab("sweep " + spec + " --out " + out + " --resume").code, 1);
    EXPECT_EQ(runOsclab("sweep " + spec + " --out " + out + " --retry-errors").code, 2)
        << "--retry-errors goes with --resume";
    const CommandResult retried =
        runOsclab("sweep " + spec + " --out " + out + " --resume --retry-errors");
    EXPECT_EQ(retried.code, 0) << retried.err;
    EXPECT_NE(retried.out.find("3 already done, 0 failed"), std::string::npos) << retried.out;
    EXPECT_EQ(readAll(out + "/table.csv"), table);
}

// Two sweeps of one spec in one folder at once: each case runs once (claimed), both end 0 with
// the reference table, no error rows, no claims left. Today 9 of 16 rows were error rows.
TEST(SweepFailures, TwoSweepsShareAFolderByClaimingCases) {
    const std::string dir = tempDir("sweep_two");
    const std::string spec = writeSweep(dir, 8, 3);
    const std::string table = referenceTable(spec, dir);
    const std::string out = dir + "/two";
    const pid_t a = spawnOsclab({"sweep", spec, "--out", out}, dir + "/a.err", dir + "/a.out");
    const pid_t b =
        spawnOsclab({"sweep", spec, "--out", out, "--jobs", "2"}, dir + "/b.err", dir + "/b.out");
    EXPECT_EQ(waitFor(a), 0) << readAll(dir + "/a.err");
    EXPECT_EQ(waitFor(b), 0) << readAll(dir + "/b.err");
    EXPECT_EQ(readAll(out + "/table.csv"), table);
    EXPECT_EQ(leftovers(out), "");
    // Between them they ran each case once: what one ran, the other counts as done.
    auto alreadyDone = [&](const std::string& file) {
        const std::string said =
            readAll(file);  // "DIR: 8 cases in this shard, K already done, ..."
        const std::size_t at = said.find("cases in this shard, ");
        return at == std::string::npos ? -1 : std::atoi(said.c_str() + at + 21);
    };
    const int done_a = alreadyDone(dir + "/a.out"), done_b = alreadyDone(dir + "/b.out");
    EXPECT_EQ((8 - done_a) + (8 - done_b), 8)
        << "runs by a: " << 8 - done_a << ", by b: " << 8 - done_b;
    const std::string both = readAll(dir + "/a.err") + readAll(dir + "/b.err");
    EXPECT_EQ(both.find("holds another sweep"), std::string::npos) << both;
}

// kill -9 of a --jobs 2 sweep: its cases (threads of the sweep's one process) die with it, none
// is left writing, and an immediate --resume ends with the reference table, no error row.
TEST(SweepFailures, AKilledSweepLeavesNoProcessAndResumes) {
    const std::string dir = tempDir("sweep_kill9");
    const std::string spec = writeSweep(dir, 6, 15);
    const std::string out = dir + "/killed";
    const pid_t sweep = spawnOsclab({"sweep", spec, "--out", out, "--jobs", "2"}, dir + "/k.err");
    // Until the first row is on disk (the others running), then kill -9.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(out + "/cases/case-00000.csv") &&
           !fs::exists(out + "/cases/case-00001.csv") && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the next cases started
    EXPECT_EQ(processesNaming(out), 1) << "the sweep, its two cases on threads of its own";
    kill(sweep, SIGKILL);
    EXPECT_EQ(waitFor(sweep), 128 + SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    EXPECT_EQ(processesNaming(out), 0) << "a case process outlived its sweep";
    const CommandResult resumed = runOsclab("sweep " + spec + " --out " + out + " --resume");
    EXPECT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_NE(resumed.out.find("0 failed"), std::string::npos) << resumed.out;
    const std::string table = readAll(out + "/table.csv");
    EXPECT_EQ(table.find(",error,"), std::string::npos) << table;
    EXPECT_EQ(table, referenceTable(spec, dir));
    EXPECT_EQ(leftovers(out), "");
}

// A case that never ends is ended at the case timeout (the flag over the spec's case_timeout)
// as an error row "timed out after N s"; the sweep goes on. Today: "about 32 hours".
TEST(SweepFailures, ACaseThatNeverEndsTimesOut) {
    const std::string dir = tempDir("sweep_timeout");
    std::ofstream(dir + "/forever.osc") << "hold\nstartgather g.csv 10\nwait 1e6\n";
    std::ofstream(dir + "/s.yaml") << "script: forever.osc\ncase_timeout: 1.5\n"
                                      "parameters:\n  - {name: kp, values: [100, 200]}\n"
                                      "lines: [\"kp {kp} op\"]\n";
    const auto start = std::chrono::steady_clock::now();
    const CommandResult r = runOsclab("sweep " + dir + "/s.yaml --out " + dir + "/out --jobs 2");
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_LT(took, 30) << "the spec's case_timeout: 1.5 ended it";
    const std::string table = readAll(dir + "/out/table.csv");
    EXPECT_EQ(countLines(table), 3) << table;
    EXPECT_NE(table.find("case-00000,"), std::string::npos);
    EXPECT_NE(table.find("\"timed out after 1.5 s\""), std::string::npos) << table;
    EXPECT_NE(table.find("case-00001,"), std::string::npos);
    // The flag is over the spec's entry.
    const CommandResult flag =
        runOsclab("sweep " + dir + "/s.yaml --out " + dir + "/flag --case-timeout 0.5 --shard 0/2");
    EXPECT_EQ(flag.code, 1);
    EXPECT_NE(readAll(dir + "/flag/cases/case-00000.csv").find("timed out after 0.5 s"),
              std::string::npos);
    for (const char* bad : {"0", "-1", "nan", "2e6", "abc"}) {
        const CommandResult b =
            runOsclab("sweep " + dir + "/s.yaml --out " + dir + "/bad --case-timeout " + bad);
        EXPECT_EQ(b.code, 2) << bad;
        EXPECT_NE(b.err.find("--case-timeout"), std::string::npos) << b.err;
    }
}

// Ctrl-C (SIGINT) or Slurm's SIGTERM: the sweep stops between rows with exit 1 and one line, the
// interrupted cases have no row (not error rows), and --resume finishes the table.
TEST(SweepFailures, AnInterruptedSweepResumes) {
    const std::string dir = tempDir("sweep_int");
    const std::string spec = writeSweep(dir, 4, 15);
    const std::string out = dir + "/int";
    for (int sig : {SIGINT, SIGTERM}) {
        fs::remove_all(out);
        const pid_t sweep =
            spawnOsclab({"sweep", spec, "--out", out, "--jobs", "2"}, dir + "/i.err");
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (!fs::exists(out + "/cases/case-00000.csv") &&
               std::chrono::steady_clock::now() < give_up)
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        kill(sweep, sig);
        EXPECT_EQ(waitFor(sweep), 1) << readAll(dir + "/i.err");
        const std::string err = readAll(dir + "/i.err");
        const std::string last = err.substr(err.rfind("osclab sweep:"));
        EXPECT_NE(last.find("interrupted by signal " + std::to_string(sig)), std::string::npos)
            << last;
        EXPECT_EQ(countLines(last), 1) << last;
        for (const auto& e : fs::directory_iterator(out + "/cases"))
            if (e.path().extension() == ".csv") {
                EXPECT_EQ(readAll(e.path().string()).find(",error,"), std::string::npos)
                    << e.path();
            }
        EXPECT_EQ(processesNaming(out), 0);
        const CommandResult resumed = runOsclab("sweep " + spec + " --out " + out + " --resume");
        EXPECT_EQ(resumed.code, 0) << resumed.err;
        EXPECT_EQ(leftovers(out), "");
    }
}

// A refused start leaves nothing behind: no folder, no sweep.json that would refuse the
// corrected spec as "another sweep".
TEST(SweepFailures, ARefusedStartLeavesNothing) {
    const std::string dir = tempDir("sweep_refused");
    const std::string spec = writeSweep(dir, 2, 0.1, "model: missing.yaml\n");
    const CommandResult r = runOsclab("sweep " + spec + " --out " + dir + "/out");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(countLines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out"));
    // A URDF chain the model lacks (--tip), the same.
    const std::string fr3 = writeSweep(dir, 2, 0.1, "model: " + fr3ModelPath() + "\n");
    const CommandResult tip = runOsclab("sweep " + fr3 + " --out " + dir + "/out --tip nolink");
    EXPECT_EQ(tip.code, 2) << tip.err;
    EXPECT_NE(tip.err.find("nolink"), std::string::npos) << tip.err;
    EXPECT_FALSE(fs::exists(dir + "/out"));
}

// A spec names a URDF model's chain (base:, tip:), and --base/--tip on the command line take
// precedence; a chain is part of the sweep's identity.
TEST(SweepFailures, ASpecNamesTheChain) {
    const std::string dir = tempDir("sweep_chain");
    std::ofstream(dir + "/hold.osc") << "jhold\nstartgather g.csv 100\nwait 0.2\nstopgather\n";
    const std::string urdf = dataDirectory() + "/models/fr3.urdf";
    std::ofstream(dir + "/s.yaml") << "script: hold.osc\nmodel: " << urdf
                                   << "\nbase: base\ntip: fr3_link8\n"
                                      "parameters:\n  - {name: kp, values: [100]}\n"
                                      "lines: [\"kp {kp} joint\"]\n";
    const CommandResult ok = runOsclab("sweep " + dir + "/s.yaml --out " + dir + "/out");
    EXPECT_EQ(ok.code, 0) << ok.err;
    EXPECT_NE(readAll(dir + "/out/sweep.json").find("\"tip\": \"fr3_link8\""), std::string::npos);
    // The flag over the spec: the same folder is now another sweep (another arm).
    const CommandResult other =
        runOsclab("sweep " + dir + "/s.yaml --out " + dir + "/out --tip fr3_link7");
    EXPECT_EQ(other.code, 2) << other.err;
    EXPECT_NE(other.err.find("holds another sweep"), std::string::npos) << other.err;
    // A tip the URDF lacks, in the spec: refused, nothing written.
    std::ofstream(dir + "/n.yaml") << "script: hold.osc\nmodel: " << urdf << "\ntip: fr3_link9\n";
    const CommandResult none = runOsclab("sweep " + dir + "/n.yaml --out " + dir + "/none");
    EXPECT_EQ(none.code, 2) << none.err;
    EXPECT_NE(none.err.find("tip 'fr3_link9': is not a link of the file"), std::string::npos)
        << none.err;
    EXPECT_FALSE(fs::exists(dir + "/none"));
}

}  // namespace
}  // namespace osclab::testing
