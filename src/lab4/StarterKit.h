#pragma once
// `osclab lab4 init DIR [--python]` (docs/teaching.md): a student's Lab 4 project, copied from
// the data folder's lab4/kit/: C++ (CMakeLists.txt on find_package(osclab), lab4.cpp with the
// handout's functions as stubs in the kit's names, README.md) or Python (lab4.py, README.md).
#include <string>
#include <vector>

namespace osclab::lab4 {

/// Writes the kit into `dir` (created); returns the files written. Throws std::invalid_argument
/// (one line, nothing written) when one of them exists already: a student's work is never
/// overwritten.
std::vector<std::string> writeStarterKit(const std::string& dir, bool python);

}  // namespace osclab::lab4
