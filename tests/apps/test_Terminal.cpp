// `osclab shell` on a terminal, through a pseudo-terminal as a person would use it: a typed
// line, an arrow-up recall, tab completion of a command and of a file name, the history kept in
// the home folder across sessions, the nearest names for a typo, and a line saying that a
// motion started. On a pipe none of it happens (the shell behaves as for a script).
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

// An osclab shell on a pseudo-terminal, HOME set to `home`.
class TerminalSession {
  public:
    explicit TerminalSession(const std::string& home) {
        winsize ws{};
        ws.ws_row = 40;
        ws.ws_col = 200;
        pid_ = forkpty(&fd_, nullptr, nullptr, &ws);
        if (pid_ == 0) {
            setenv("HOME", home.c_str(), 1);
            unsetenv("OSCLAB_HISTORY");
            setenv("TERM", "xterm", 1);
            if (chdir(home.c_str()) != 0) _exit(126);
            execl(OSCLAB_BINARY, OSCLAB_BINARY, "shell", static_cast<char*>(nullptr));
            _exit(127);
        }
    }
    ~TerminalSession() {
        if (pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
        if (fd_ >= 0) close(fd_);
    }
    bool started() const { return pid_ > 0 && fd_ >= 0; }

    void type(const std::string& keys) {
        ASSERT_EQ(write(fd_, keys.data(), keys.size()), static_cast<ssize_t>(keys.size()));
    }

    // What the terminal shows until `marker` has appeared `count` times in the whole transcript
    // (or 20 s): the transcript so far.
    const std::string& until(const std::string& marker, int count = 1) {
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (occurrences(marker) < count && std::chrono::steady_clock::now() < give_up) {
            pollfd p{fd_, POLLIN, 0};
            if (poll(&p, 1, 100) <= 0) continue;
            char buf[4096];
            const ssize_t n = read(fd_, buf, sizeof buf);
            if (n <= 0) break;
            seen_.append(buf, static_cast<std::size_t>(n));
        }
        return seen_;
    }
    int occurrences(const std::string& s) const {
        int n = 0;
        for (std::size_t at = seen_.find(s); at != std::string::npos; at = seen_.find(s, at + 1))
            ++n;
        return n;
    }
    int exitCode() {
        int status = 0;
        waitpid(pid_, &status, 0);
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }

  private:
    pid_t pid_ = -1;
    int fd_ = -1;
    std::string seen_;
};

TEST(Terminal, EditsRecallsCompletesAndKeepsHistory) {
    const std::string home = tempDir("terminal");
    std::ofstream(home + "/myscript.osc") << "curtime\n";
    {
        TerminalSession t(home);
        ASSERT_TRUE(t.started());
        t.until("osclab> ");
        // A typed line, with a typo mended by Backspace (line editing): curtime runs (the
        // terminal shows the mend as redraws, so the line's effect is what is checked: t = 0).
        t.type(
            "curtimx\x7f"
            "e\r");
        t.until("osclab> ", 2);
        EXPECT_EQ(t.occurrences("0\r\n"), 1) << t.until("");
        EXPECT_EQ(t.occurrences("unknown command"), 0) << t.until("");
        // Arrow up recalls it: it runs again.
        t.type("\x1b[A\r");
        t.until("osclab> ", 3);
        EXPECT_EQ(t.occurrences("0\r\n"), 2) << t.until("");
        // Tab completes a command name (stat -> status) ...
        t.type("stat\t\r");
        EXPECT_NE(t.until("mode float").find("mode float"), std::string::npos) << t.until("");
        t.until("osclab> ", 4);
        // ... and a file name after load (mysc -> myscript.osc, whose curtime prints 0).
        t.type("load mysc\t\r");
        t.until("osclab> ", 5);
        EXPECT_EQ(t.occurrences("0\r\n"), 3) << t.until("");
        EXPECT_EQ(t.occurrences("cannot read"), 0) << t.until("");
        // A typo gets the nearest names; a motion says it started.
        t.type("nhld\r");
        EXPECT_NE(t.until("did you mean nhold").find("did you mean nhold"), std::string::npos)
            << t.until("");
        t.type("jtrack 0 -30 20 0 60 0\r");
        const std::string& shown = t.until("wait or settle to run it");
        EXPECT_NE(shown.find("jtrack: started, "), std::string::npos) << shown;
        t.type("quit\r");
        EXPECT_EQ(t.exitCode(), 0);
    }
    // The history is in the home folder, for the next session: arrow up there gives the last
    // line of this one.
    const std::string history = readAll(home + "/.osclab_history");
    EXPECT_NE(history.find("curtime"), std::string::npos) << history;
    EXPECT_NE(history.find("status"), std::string::npos) << history;
    TerminalSession again(home);
    again.until("osclab> ");
    again.type("\x1b[A\x1b[A\r");  // quit, then the jtrack before it
    EXPECT_NE(again.until("wait or settle to run it").find("jtrack: started"), std::string::npos)
        << again.until("");
    again.type("quit\r");
    EXPECT_EQ(again.exitCode(), 0);
}

// On a pipe: no prompt, no "started" line, no suggestions, no history file.
TEST(Terminal, APipeGetsNoneOfIt) {
    const std::string home = tempDir("terminal_pipe");
    const CommandResult r = runProgram("env HOME=" + home + " " + std::string(OSCLAB_BINARY),
                                       "shell --keep-going", "jtrack 0 -30 20 0 60 0\nnhld\n");
    EXPECT_EQ(r.out.find("osclab> "), std::string::npos);
    EXPECT_EQ(r.out.find("started"), std::string::npos) << r.out;
    EXPECT_EQ(r.err, "stdin:2: unknown command 'nhld' (type help for the list)\n");
    EXPECT_FALSE(std::filesystem::exists(home + "/.osclab_history"));
}

}  // namespace
}  // namespace osclab::testing
