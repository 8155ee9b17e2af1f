#pragma once
// The one path from an outcome to an exit code, for the eight osclab subcommands and the five
// study programs: 0 everything ran (or --help), 2 bad input (nothing run, or the run refused a
// value), 1 a failure (a file the disk did not take, a run that failed). The error is one line on
// stderr, "NAME: what".
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>

#include "CommandLine.h"
#include "io/Files.h"
#include "io/Text.h"
#include "model/ModelFile.h"
#include "model/UrdfExport.h"
#include "session/Session.h"
#include "shell/Rerun.h"
#include "sweep/SweepRun.h"
#include "sweep/SweepSpec.h"
#include "trajectory/PoseInput.h"
#include "view/ViewerPage.h"

namespace osclab::cli {

/// What else a command reads as bad input, beyond the common kinds: a std::runtime_error (a
/// gather file it was given that is not one), a std::invalid_argument (a file of another arm).
enum InputKinds : unsigned {
    kCommonInput = 0,
    kRuntimeErrorIsInput = 1,
    kInvalidArgumentIsInput = 2
};

/// Reports the exception in flight on `err` as "NAME: what" and returns its exit code. Failures
/// first (io::FileError, SessionFailure, SweepFailure, view::ViewError: 1), then bad input
/// (UsageError, ModelError, ExportError, PoseInputError, SessionError, SpecError, RerunError, and
/// the `input` kinds: 2), then anything else (1).
inline int exitCodeOfCurrentError(const std::string& name, unsigned input, std::ostream& err) {
    const auto say = [&](const std::exception& e, int code) {
        err << name << ": " << io::printable(e.what()) << "\n";
        return code;
    };
    try {
        throw;
    } catch (const HelpRequested& h) {
        std::cout << h.usage;
        return 0;
    } catch (const io::FileError& e) {
        return say(e, 1);
    } catch (const SessionFailure& e) {
        return say(e, 1);
    } catch (const sweep::SweepFailure& e) {
        return say(e, 1);
    } catch (const view::ViewError& e) {  // three.js missing: the installation, not the input
        return say(e, 1);
    } catch (const UsageError& e) {
        return say(e, 2);
    } catch (const ModelError& e) {
        return say(e, 2);
    } catch (const ExportError& e) {
        return say(e, 2);
    } catch (const PoseInputError& e) {
        return say(e, 2);
    } catch (const SessionError& e) {
        return say(e, 2);
    } catch (const sweep::SpecError& e) {
        return say(e, 2);
    } catch (const RerunError& e) {
        return say(e, 2);
    } catch (const std::invalid_argument& e) {
        return say(e, (input & kInvalidArgumentIsInput) ? 2 : 1);
    } catch (const std::runtime_error& e) {
        return say(e, (input & kRuntimeErrorIsInput) ? 2 : 1);
    } catch (const std::exception& e) {
        return say(e, 1);
    }
}

/// Runs a program's (or subcommand's) body: its return value, or the exit code of what it threw.
inline int runProgram(const std::string& name, const std::function<int()>& body,
                      unsigned input = kCommonInput) {
    try {
        return body();
    } catch (...) {
        return exitCodeOfCurrentError(name, input, std::cerr);
    }
}

}  // namespace osclab::cli
