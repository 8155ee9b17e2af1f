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
    /// The program the children run (this one): its path and the words before `check`.
    std::vector<std::string> program;
};

/// The student's code does not build or load: exit code 2, with its compiler's or
/// interpreter's last lines.
class KitError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct CheckResult {
    std::string kit;          ///< the plugin or module graded
    std::string confinement;  ///< how the children ran (Sandbox.h)
    std::vector<ItemResult> items;
    bool allPassed() const;
};

/// Grades the kit: progress on `progress`, the table on `out`. Throws KitError, or
/// std::invalid_argument for bad options (one line each).
CheckResult checkLab4(const CheckOptions& options, std::ostream& out, std::ostream& progress);

/// The child's side of one item: `osclab check lab4 --item NAME --controllers KIT --out DIR`.
/// Writes DIR/result.json whole; returns 0 (the item ran, passed or not).
int runItemChild(const std::string& item, const ItemContext& context);

}  // namespace osclab::lab4
