// The io layer (src/io/Files.h) on a file system that takes no more: under a file-size limit
// (RLIMIT_FSIZE, as `ulimit -f` sets it; no root, no LD_PRELOAD), every failed write is a
// FileError naming the file and the OS error, a whole-file write leaves the old file as it was
// and no part beside it, and a line file keeps only whole lines. Each check runs in a child
// process, whose limit leaves the test runner's alone.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "io/Files.h"
#include "support/Fixtures.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

namespace fs = std::filesystem;

// Runs `body` in a child with a file-size limit of `bytes`; the child's exit code (0: passed).
int underFileSizeLimit(rlim_t bytes, const std::function<int()>& body) {
    const pid_t pid = fork();
    if (pid == 0) {
        io::reportFileSizeLimitAsError();
        const rlimit lim{bytes, bytes};
        if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(90);
        int code = 91;
        try {
            code = body();
        } catch (...) {
            code = 92;
        }
        _exit(code);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

TEST(Files, AWholeWriteThatFailsLeavesTheOldFile) {
    const std::string dir = tempDir("io_whole");
    const fs::path file = fs::path(dir) / "table.csv";
    io::writeWhole(file, "old\n");
    const int code = underFileSizeLimit(1000, [&] {
        try {
            io::writeWhole(file, std::string(5000, 'x'));
            return 1;  // not refused
        } catch (const io::FileError& e) {
            const std::string what = e.what();
            if (what != "cannot write " + file.string() + ": File too large") return 2;
            return 0;
        }
    });
    EXPECT_EQ(code, 0) << "1: accepted, 2: another message, 100+: killed by a signal";
    EXPECT_EQ(readAll(file.string()), "old\n");
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename(), "table.csv") << "a part left beside it";
}

TEST(Files, ALineFileKeepsOnlyWholeLines) {
    const std::string dir = tempDir("io_lines");
    const fs::path file = fs::path(dir) / "g.csv";
    const std::string line = "0.001,1.5,2.5,3.25\n";  // 19 bytes
    const int code = underFileSizeLimit(200, [&] {
        io::LineFile f(file);
        int written = 0;
        try {
            for (; written < 100; ++written) f.append(line);
            return 1;
        } catch (const io::FileError& e) {
            if (std::string(e.what()).find(file.string() + ": File too large") == std::string::npos)
                return 2;
            if (f.size() != static_cast<off_t>(written * line.size())) return 3;
            return 0;
        }
    });
    EXPECT_EQ(code, 0) << "1: accepted, 2: another message, 3: size, 100+: killed";
    const std::string text = readAll(file.string());
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.size() % line.size(), 0u) << "a cut line";
    EXPECT_EQ(text.back(), '\n');
    EXPECT_EQ(text.size(), 200 / line.size() * line.size()) << "every whole line that fit";
}

TEST(Files, ReadingWhatIsNotThereNamesIt) {
    try {
        io::readWhole("/nonexistent/x.csv");
        ADD_FAILURE() << "read";
    } catch (const io::FileError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "cannot read /nonexistent/x.csv: No such file or directory");
    }
}

}  // namespace
}  // namespace osclab::testing
