// The io layer (src/io/Files.h) on a file system that takes no more: under a file-size limit
// (RLIMIT_FSIZE, as `ulimit -f` sets it; no root, no LD_PRELOAD), every failed write is a
// FileError naming the file and the OS error, a whole-file write leaves the old file as it was
// and no part beside it, and a line file keeps only whole lines. Each check runs in a child
// process, whose limit leaves the test runner's alone.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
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

// ---- input files (issue 40): a regular file of bounded size, or one line -----------------------

std::string refusalOf(const std::function<void()>& read) {
    try {
        read();
    } catch (const io::InputError& e) {
        return e.what();
    }
    return "";
}

// A FIFO is refused at once (opening it does not wait for a writer), as are a device, a folder,
// a file over its limit, a missing file and a path with a NUL; a regular file reads whole.
TEST(InputFiles, OnlyARegularFileOfBoundedSizeIsRead) {
    const std::string dir = tempDir("input_files");
    const std::string fifo = dir + "/fifo";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_NE(refusalOf([&] { io::readInput(fifo, "scene file"); }).find("is a FIFO, not a scene"),
              std::string::npos);
    EXPECT_NE(refusalOf([&] { io::requireInputFile(fifo, "model file"); }).find("is a FIFO"),
              std::string::npos);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
    EXPECT_NE(refusalOf([&] { io::readInput("/dev/zero", "script"); }).find("is a device"),
              std::string::npos);
    EXPECT_NE(refusalOf([&] { io::readInput(dir, "script"); }).find("is a folder"),
              std::string::npos);
    EXPECT_NE(refusalOf([&] {
                  io::readInput(dir + "/none", "script");
              }).find("cannot read the script: No such file"),
              std::string::npos);
    std::ofstream(dir + "/big") << std::string(3 << 20, 'x');
    EXPECT_NE(refusalOf([&] {
                  io::readInput(dir + "/big", "sidecar", 1 << 20);
              }).find("is 3 MiB, over the 1 MiB limit for a sidecar"),
              std::string::npos);
    EXPECT_EQ(io::readInput(dir + "/big", "sidecar").size(), std::size_t{3} << 20);
    const std::string nul = dir + "/big" + std::string(1, '\0') + "more";
    EXPECT_NE(refusalOf([&] { io::readInput(nul, "scene file"); }).find("holds a NUL"),
              std::string::npos);
    for (const std::string& r : {refusalOf([&] { io::readInput(fifo, "scene file"); }),
                                 refusalOf([&] { io::readInput(dir, "scene file"); })})
        EXPECT_EQ(r.find('\n'), std::string::npos) << r;
}

}  // namespace
}  // namespace osclab::testing
