#pragma once
// Running a gather file again from its sidecar: FILE.csv.json records the model (and its
// digest), every setting and the session's commands with their times up to the file's end
// (shell/ShellRecord.cpp); `osclab rerun` runs those commands in a new shell on the same model
// and writes the same gather file, byte for byte, where the code did not change.

#include <iosfwd>
#include <stdexcept>
#include <string>

#include "model/ModelDigest.h"
#include "model/RobotModel.h"

namespace osclab {

/// A sidecar that cannot be rerun: not a sidecar, written before sidecars recorded commands, a
/// model that is gone or changed, a command that fails now. what() is one line.
class RerunError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct RerunResult {
    std::string original;    ///< the gather file the sidecar describes (it may be gone)
    std::string written;     ///< the gather file the rerun wrote (with its own sidecar)
    long commands = 0;       ///< commands run again
    bool compared = false;   ///< the original exists and was compared
    bool identical = false;  ///< byte for byte
    std::string difference;  ///< where they first differ ("line 57"), when they do
};

/// Runs again what `sidecar_path` (FILE.csv.json) describes, writing the gather file into
/// `out_dir` under its file name (the folders a sidecar names are dropped: a sidecar is
/// untrusted) with its sidecar, and compares it with the original when that exists. Other
/// gather files the session wrote go to a scratch folder, removed after; nothing else is
/// written. An existing file there is replaced only with `overwrite`, the original never.
/// Every command is checked before the first runs: one a session does not record (a query,
/// `load`, `startplot`) refuses the sidecar. Notes (a commit other than the one that wrote it,
/// an interrupted original) go to `notes`. Throws RerunError, naming a malformed key.
RerunResult rerunGather(const std::string& sidecar_path, const std::string& out_dir,
                        std::ostream& notes, bool overwrite = false);

}  // namespace osclab
