#pragma once
// A fresh, empty folder per test and process (ctest runs tests in parallel).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace osclab::testing {

inline std::string tempDir(const std::string& name) {
    const std::filesystem::path d = std::filesystem::path(::testing::TempDir()) /
                                    ("osclab_" + name + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d.string();
}

}  // namespace osclab::testing
