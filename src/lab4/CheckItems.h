#pragma once
// The items `osclab check lab4` grades (docs/teaching.md): each requirement of the handout, run
// on the plant from the student's controllers (the kit's plugin or module, loaded with
// --replace) beside osclab's reference laws on the same plant, measured from the plant, never
// from what the student's code reports. One item runs in one child process (lab4/Sandbox.h);
// this is the child's side.

#include <cstdint>
#include <string>
#include <vector>

#include "lab4/Sandbox.h"

namespace osclab::lab4 {

/// One item's outcome: its measured value against its tolerance, and the runs behind it.
struct ItemResult {
    std::string item;         ///< "opdynamics.regular", "goto", ...
    std::string requirement;  ///< the handout's words for it
    bool passed = false;
    bool reported_only = false;  ///< measured and shown, never failed (ngoto's deviation)
    double measured = 0, tolerance = 0;
    std::string unit;
    std::string detail;              ///< one line: what was measured, or why it failed
    std::vector<std::string> lines;  ///< one per run or sub-check: its values
};

/// An item's name, the handout's requirement and what it measures.
struct ItemInfo {
    const char* name;
    const char* requirement;
};
/// The items, in the order the checker runs and prints them.
const std::vector<ItemInfo>& checkItems();

class KitServer;

/// What an item runs on.
struct ItemContext {
    std::string kit;  ///< the student's plugin (.so) or module (.py)
    std::string out;  ///< the item's own folder
    std::uint64_t seed = 1;
    int pairs = 2;       ///< seeded random pose pairs beside the handout's
    std::string hidden;  ///< an instructor's pose pairs (one per line: 14 numbers), or ""
    /// The student's controllers run in a confined child (lab4/RemoteKit.h) that runItem starts
    /// from `program` (this program) with `readable` and `limits`.
    std::vector<std::string> program, readable;
    SandboxLimits limits;
    KitServer* server = nullptr;  ///< set by runItem
};

/// Runs `item` (one of checkItems()); an error of the student's code (an exception, a NaN, a
/// diverged run) is a failed item, never an exception. Throws std::invalid_argument for an
/// unknown item name.
ItemResult runItem(const std::string& item, const ItemContext& context);

/// The result as JSON (what the child writes and the parent reads), and back.
std::string itemJson(const ItemResult& r);
ItemResult itemFromJson(const std::string& text);

}  // namespace osclab::lab4
