#pragma once
// A command line with a Python controller module (`--controllers mine.py`, or a sweep spec's
// `controllers:` naming one) runs under Python: the C++ programs embed no interpreter, so they
// hand the same command line to /usr/bin/python3, whose osclab module runs the same program in
// its process with the module's controllers registered (docs/controllers.md, "From the command
// line"). One process either way: the program becomes the interpreter (execv), its exit code
// and Ctrl-C the program's own.
#include <string>
#include <vector>

namespace osclab::cli {

/// The command line a hand-off runs again: `program` is "osclab" or a study program's name,
/// argv[1..] its arguments. Every main keeps its own first.
void keepCommandLine(const std::string& program, int argc, char** argv);

/// The values of every `--controllers V` on a command line.
std::vector<std::string> controllersGiven(int argc, char** argv);

/// When one of `controllers` is a Python module and this process cannot import one (a C++
/// program, not the Python module's): replaces the process with /usr/bin/python3 running the
/// kept command line (PYTHONPATH naming osclab's Python package first). Returns when no
/// hand-off is needed; throws UsageError (one line) when Python cannot take it.
void handOffToPythonIfNeeded(const std::vector<std::string>& controllers);

}  // namespace osclab::cli
