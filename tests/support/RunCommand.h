#pragma once
// Running the osclab executable as a user would: stdout, stderr and the exit code.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#ifndef OSCLAB_BINARY
#error "OSCLAB_BINARY must name the osclab executable"
#endif

namespace osclab::testing {

struct CommandResult {
    int code;
    std::string out, err;
};

/// Runs `osclab ARGS` with `input` on its stdin (empty: stdin closed) and collects its output. One
/// stderr and stdin file per process: ctest runs tests in parallel.
inline CommandResult runProgram(const std::string& program, const std::string& args,
                                const std::string& input = "");

inline CommandResult runOsclab(const std::string& args, const std::string& input = "") {
    return runProgram(OSCLAB_BINARY, args, input);
}

/// The number of lines of a program's output.
inline int lineCount(const std::string& s) {
    int n = 0;
    for (const char c : s) n += c == '\n';
    return n;
}

/// The same for any program (a path).
inline CommandResult runProgram(const std::string& program, const std::string& args,
                                const std::string& input) {
    const std::string base = ::testing::TempDir() + "osclab_" + std::to_string(getpid());
    const std::string err_file = base + "_err.txt", in_file = base + "_in.txt";
    std::string stdin_from = "/dev/null";
    if (!input.empty()) {
        std::ofstream(in_file) << input;
        stdin_from = in_file;
    }
    const std::string cmd = program + " " + args + " 2>" + err_file + " <" + stdin_from;
    CommandResult r{};
    // popen: the tests write their command lines (the binary, their own temporary paths, and
    // quoting where they mean to); the product itself never runs a shell (issue 26).
    FILE* p = popen(cmd.c_str(), "r");
    std::array<char, 4096> buf{};
    while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    {
        std::ifstream e(err_file);
        r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
    }
    std::remove(err_file.c_str());  // the test's scratch, not left in the temporary directory
    if (!input.empty()) std::remove(in_file.c_str());
    return r;
}

}  // namespace osclab::testing
