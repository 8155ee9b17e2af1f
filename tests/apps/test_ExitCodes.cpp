// The one path from an error to an exit code (apps/ExitCodes.h): each kind maps to its code, and
// every subcommand and study program takes it (a bad flag: exit 2 and one line "NAME: …"; --help:
// exit 0 with the usage on stdout).
#include <gtest/gtest.h>

#include <sstream>

#include "../apps/ExitCodes.h"
#include "support/RunCommand.h"

namespace osclab::testing {
namespace {

int codeOf(const std::function<void()>& f, unsigned input = cli::kCommonInput,
           std::string* said = nullptr) {
    std::ostringstream err;
    try {
        f();
    } catch (...) {
        const int code = cli::exitCodeOfCurrentError("prog", input, err);
        if (said) *said = err.str();
        return code;
    }
    return -1;
}

TEST(ExitCodes, EachKindHasItsCode) {
    std::string said;
    EXPECT_EQ(codeOf([] { throw cli::UsageError("--out: a value is missing"); }, 0, &said), 2);
    EXPECT_EQ(said, "prog: --out: a value is missing\n");
    EXPECT_EQ(codeOf([] { throw ModelError("m.yaml:3: bad"); }), 2);
    EXPECT_EQ(codeOf([] { throw SessionError("goto: goal out of reach"); }), 2);
    EXPECT_EQ(codeOf([] { throw sweep::SpecError("spec.yaml: bad"); }), 2);
    EXPECT_EQ(codeOf([] { throw RerunError("x.json: not JSON"); }), 2);
    EXPECT_EQ(codeOf([] { throw PoseInputError("value 4 is not a finite number"); }), 2);
    // Failures: a disk that takes no more, a run's file, a sweep, the installation.
    EXPECT_EQ(codeOf([] { throw SessionFailure("cannot write g.csv: No space left"); }), 1);
    EXPECT_EQ(codeOf([] { throw io::FileError("cannot write t.csv: File too large"); },
                     cli::kRuntimeErrorIsInput),
              1);  // a failure even where a runtime_error is the input's
    EXPECT_EQ(codeOf([] { throw sweep::SweepFailure("interrupted by signal 2"); }), 1);
    // What else a command reads as its input.
    EXPECT_EQ(codeOf([] { throw std::runtime_error("g.csv:3: 5 cells"); }), 1);
    EXPECT_EQ(
        codeOf([] { throw std::runtime_error("g.csv:3: 5 cells"); }, cli::kRuntimeErrorIsInput), 2);
    EXPECT_EQ(codeOf([] { throw std::invalid_argument("7 joints, the model 6"); }), 1);
    EXPECT_EQ(codeOf([] { throw std::invalid_argument("7 joints, the model 6"); },
                     cli::kInvalidArgumentIsInput),
              2);
    EXPECT_EQ(codeOf([] { throw std::logic_error("a bug"); }), 1);
}

TEST(ExitCodes, EveryProgramTakesThePath) {
    const std::string apps = OSCLAB_APPS_DIR;
    for (const std::string sub :
         {"inspect", "plan", "plot", "view", "export-urdf", "sweep", "run", "shell"}) {
        const CommandResult bad = runOsclab(sub + " --no-such-flag x");
        EXPECT_EQ(bad.code, 2) << sub << ": " << bad.err;
        EXPECT_EQ(bad.err.rfind("osclab " + sub + ":", 0), 0u) << sub << ": " << bad.err;
        EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << sub << ": " << bad.err;
        const CommandResult help = runOsclab(sub + " --help");
        EXPECT_EQ(help.code, 0) << sub;
        EXPECT_NE(help.out.find("usage: osclab " + sub), std::string::npos) << sub << help.out;
    }
    const CommandResult rerun = runOsclab("rerun /no/such/file.csv.json");
    EXPECT_EQ(rerun.code, 2) << rerun.err;
    EXPECT_EQ(rerun.err.rfind("osclab rerun:", 0), 0u) << rerun.err;
    for (const std::string study : {"study_lab4", "study_integrators", "study_singularity",
                                    "study_redundancy", "study_robustness"}) {
        const CommandResult bad = runProgram(apps + "/" + study, "--no-such-flag");
        EXPECT_EQ(bad.code, 2) << study << ": " << bad.err;
        EXPECT_EQ(bad.err.rfind(study + ":", 0), 0u) << study << ": " << bad.err;
        const CommandResult help = runProgram(apps + "/" + study, "--help");
        EXPECT_EQ(help.code, 0) << study;
        EXPECT_NE(help.out.find("usage: " + study), std::string::npos) << study << help.out;
    }
}

}  // namespace
}  // namespace osclab::testing
