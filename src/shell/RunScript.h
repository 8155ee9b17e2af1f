#pragma once
// Running one lab script for a study or a benchmark: a fresh shell on the model, a few setting
// lines first (integrator, policy, ...), then the script, or only its setup (the lines before
// its first startgather) when the caller drives the simulation itself.

#include <atomic>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "shell/Shell.h"

namespace osclab {

struct RunOptions {
    std::string out_dir = ".";          ///< where the script's gather files land
    std::vector<std::string> settings;  ///< shell lines run before the script
    bool setup_only = false;            ///< stop before the script's first startgather
    /// A flag that stops the run between integrator steps when raised (not owned; null: the
    /// session's own).
    std::atomic<bool>* interrupt = nullptr;
    /// Controller plugins loaded into the session first (Session::loadControllers), with
    /// `replace` for the built-in laws they name.
    std::vector<std::string> controllers;
    bool replace = false;
};

/// What came of a run. The shell stays alive for the caller (its simulation at the end state).
struct RunOutcome {
    std::string error;  ///< empty on success; else the first error's message
    std::string
        where;  ///< "FILE:LINE" of that error, empty when a setting line or the shell failed
    /// The error is a failure of the run's files (a disk that takes no more: ShellFailure),
    /// not of its input.
    bool failure = false;
    double wall = 0;                             ///< s
    std::unique_ptr<std::ostringstream> output;  ///< what the shell printed
    std::unique_ptr<Shell> shell;                ///< null only when the shell could not be made
    bool ok() const { return error.empty(); }
    /// "FILE:LINE: message", or the message alone.
    std::string describe() const { return where.empty() ? error : where + ": " + error; }
};

/// Runs `script` on a new shell over `model`. Never throws for a failing line: the outcome says
/// what failed and where, and the lines before it took effect.
RunOutcome runScript(const RobotModel& model, const std::string& script,
                     const RunOptions& options = {});

}  // namespace osclab
