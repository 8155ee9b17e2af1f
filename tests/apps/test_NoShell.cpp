// No user text reaches a shell or gnuplot unquoted: `osclab plot` on gather files and output
// folders named with quotes, $(), backticks, ;, newlines and % runs no command (the two
// reproducers of issue 26 made gnuplot and the shell run `touch`), and gnuplotString's quoting
// is checked by gnuplot itself, which must print every string back as it was.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "study/Report.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

namespace fs = std::filesystem;

// `program ARGS` run in `cwd` with an argument vector (no shell of ours in between); exit code.
int runIn(const std::string& cwd, const std::vector<std::string>& args, const std::string& log) {
    const pid_t pid = fork();
    if (pid == 0) {
        if (chdir(cwd.c_str()) != 0) _exit(126);
        std::vector<char*> argv;
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        if (!freopen(log.c_str(), "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(125);
        execvp(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const std::vector<std::string>& hostileNames() {
    static const std::vector<std::string> names = {
        "x', '<touch PWNED.csv",  // the reproducer: closes gnuplot's string, pipes from touch
        "q\"uote'd.csv",         "$(touch PWNED).csv", "`touch PWNED`.csv",
        "a;touch PWNED;.csv",    "new\nline.csv",      "100%x%j.csv",
        "|touch PWNED.csv",      "<touch PWNED.csv",   "@macro.csv",
    };
    return names;
}

bool pwned(const std::string& dir) {
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().rfind("PWNED", 0) == 0 && e.path().extension() != ".csv")
            return true;
    return false;
}

// A short gather file and its sidecar.
std::string gathered(const std::string& dir) {
    std::ofstream(dir + "/s.osc") << "setq 10 -30 20 0 60 0\njhold\nstartgather g.csv 100\n"
                                     "jgoto 0 -30 20 0 60 0\nwait 0.3\nstopgather\n";
    EXPECT_EQ(runOsclab("run " + dir + "/s.osc --out " + dir).code, 0);
    return dir + "/g.csv";
}

TEST(NoShell, HostileGatherFileNamesRunNoCommand) {
    const std::string dir = tempDir("noshell_names");
    const std::string g = gathered(dir);
    int k = 0;
    for (const std::string& name : hostileNames()) {
        const std::string sub = dir + "/n" + std::to_string(k++);
        fs::create_directories(sub);
        fs::copy_file(g, sub + "/" + name);
        fs::copy_file(g + ".json", sub + "/" + name + ".json");
        const int code = runIn(sub, {OSCLAB_BINARY, "plot", name, "--out", "figs"}, sub + "/log");
        EXPECT_EQ(code, 0) << name << ": " << readAll(sub + "/log");
        EXPECT_FALSE(pwned(sub)) << name << " ran a command";
        EXPECT_TRUE(fs::exists(sub + "/figs/path_xz.png")) << name;
    }
}

TEST(NoShell, HostileOutputFoldersRunNoCommand) {
    const std::string dir = tempDir("noshell_out");
    const std::string g = gathered(dir);
    int k = 0;
    for (std::string name : hostileNames()) {
        name = name.substr(0, name.size() - 4);  // a folder: "o'$(touch PWNED)'" and the like
        const std::string sub = dir + "/o" + std::to_string(k++);
        fs::create_directories(sub);
        const int code = runIn(sub, {OSCLAB_BINARY, "plot", g, "--out", name}, sub + "/log");
        EXPECT_EQ(code, 0) << name << ": " << readAll(sub + "/log");
        EXPECT_FALSE(pwned(sub)) << name << " ran a command";
        EXPECT_TRUE(fs::exists(fs::path(sub) / name / "path_xz.png")) << name;
    }
    // The second reproducer, as typed.
    const std::string sub = dir + "/typed";
    fs::create_directories(sub);
    EXPECT_EQ(runIn(sub, {OSCLAB_BINARY, "plot", g, "--out", "o'$(touch PWNED)'"}, sub + "/log"),
              0);
    EXPECT_FALSE(pwned(sub));
}

// gnuplot reads every quoted string back as the text itself, newlines too.
TEST(NoShell, GnuplotReadsQuotedStringsBackAsTheText) {
    const std::string dir = tempDir("noshell_gnuplot");
    std::string script = "set print '" + dir + "/printed.txt'\n";
    std::string expected;
    std::vector<std::string> texts = hostileNames();
    texts.insert(texts.end(), {"back\\slash\\n", "tab\there", "'single' \"double\"", "x@m"});
    script += "m = \"system('touch PWNED_macro')\"\n";
    for (const std::string& name : texts) {
        script += "print " + report::gnuplotString(name) + "\n";
        expected += name + "\n";
    }
    std::ofstream(dir + "/s.gp") << script;
    ASSERT_EQ(runIn(dir, {"gnuplot", dir + "/s.gp"}, dir + "/log"), 0) << readAll(dir + "/log");
    EXPECT_EQ(readAll(dir + "/printed.txt"), expected);
    EXPECT_FALSE(pwned(dir));
    // A file is an absolute path, so never read as "<command" or "|command".
    EXPECT_EQ(report::gnuplotFile("<touch x").substr(0, 2), "\"/");
}

}  // namespace
}  // namespace osclab::testing
