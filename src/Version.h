#pragma once
// What built this osclab: the project's version and the source tree's commit (12 hex digits, with
// "+changes" when the tree had uncommitted changes, "unknown" outside a git checkout). Recorded
// in every gather file's sidecar and printed by `osclab --version`.

namespace osclab {

const char* version();  ///< "0.1.0"
const char* commit();   ///< "71a46cc0d2e4", "71a46cc0d2e4+changes" or "unknown"

}  // namespace osclab
