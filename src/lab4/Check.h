#pragma once
// `osclab check lab4 DIR` (docs/teaching.md): builds the student's kit (a C++ project, in a
// sandboxed child) or takes its Python module, then runs each item of the handout
// (lab4/CheckItems.h) in a child of its own (lab4/Sandbox.h) and prints one line per item with
// its measured value, its tolerance and pass or fail; writes OUT/grade.json.

#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "lab4/CheckItems.h"
#include "lab4/Sandbox.h"

namespace osclab::lab4 {

struct CheckOptions {
    std::string kit_dir;  ///< the student's folder (osclab lab4 init's)
    std::string out_dir;  ///< where the build, the items' folders and grade.json go
    std::uint64_t seed = 1;
    int pairs = 2;                   ///< seeded random pose pairs per motion item, [0, 20]
    std::string hidden;              ///< an instructor's pose pairs file, or ""
    std::vector<std::string> items;  ///< only these (empty: all)
    SandboxLimits limits;
    /// Experiments 1 and 2 through the Lab 4 study, the student's laws and the reference's (off
    /// with --no-experiments, and when only some items run).
    bool experiments = true;
    /// The program the children run (this one): its path and the words before `check`.
    std::vector<std::string> program;
};

/// The student's code does not build or load: exit code 2, with its compiler's or
/// interpreter's last lines.
class KitError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// The Lab 4 study run twice: on the student's laws and on the reference's (reported, never
/// graded: the items grade).
struct ExperimentRuns {
    bool ran = false;
    std::string student_dir, reference_dir;  ///< each study's output folder
    std::string error;                       ///< why the student's study did not complete
};

struct CheckResult {
    std::string kit;          ///< the plugin or module graded
    std::string confinement;  ///< how the children ran (Sandbox.h)
    std::vector<ItemResult> items;
    ExperimentRuns experiments;
    std::string report;  ///< OUT/report.html
    bool allPassed() const;
};

/// OUT/report.html: the items with their runs, and the experiments' tables and figures, the
/// student's beside the reference's (CheckReport.cpp).
void writeCheckReport(const CheckOptions& options, const CheckResult& result,
                      const std::string& path);

/// `osclab check lab4 --class SUBMISSIONS`: every folder in SUBMISSIONS checked (this shard's:
/// index % shards == shard), `jobs` at a time, each into OUT/NAME; then OUT/class.csv, one row
/// per submission (its status, the items passed, pass or FAIL by item) from every grade.json
/// there, so that shards run apart (GNU parallel, a Slurm array) merge by a last `--merge`.
struct ClassOptions {
    std::string submissions, out_dir;
    int jobs = 1, shard = 0, shards = 1;
    bool merge_only = false;
    std::vector<std::string> check_args;  ///< passed to each check (--seed, --pairs, ...)
    std::vector<std::string> program;     ///< as CheckOptions::program
};
/// Returns the number of submissions whose check could not run (the checker's failure, not the
/// student's: a submission that does not build is a row saying so).
int checkClass(const ClassOptions& options, std::ostream& out, std::ostream& progress);

/// Grades the kit: progress on `progress`, the table on `out`. Throws KitError, or
/// std::invalid_argument for bad options (one line each).
CheckResult checkLab4(const CheckOptions& options, std::ostream& out, std::ostream& progress);

/// What the confined children may read besides the system's folders: osclab's trees (the
/// program's, its data and Python package, a build tree's package and sources), the kit's
/// folder. Never the hidden poses file: the item's own process (osclab's code, unconfined) reads
/// it, and the student's code runs only in the confined children.
std::vector<std::string> childReadable(const std::vector<std::string>& program,
                                       const std::string& kit_dir);

/// The child's side of one item: `osclab check lab4 --item NAME --kit KIT --out DIR`.
/// Writes DIR/result.json whole; returns 0 (the item ran, passed or not).
int runItemChild(const std::string& item, const ItemContext& context);

}  // namespace osclab::lab4
