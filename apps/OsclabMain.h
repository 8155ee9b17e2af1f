#pragma once
// The osclab program's command line (apps/OsclabMain.cpp): its main, and the Python module's
// `_command_line` when a program hands a command line with a Python controller module to it.

namespace osclab::cli {

/// Runs `osclab argv[1] ...`; returns its exit code (0 ok, 1 failure, 2 bad input).
int osclabMain(int argc, char** argv);

}  // namespace osclab::cli
