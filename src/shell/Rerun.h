#pragma once
// Running a gather file again from its sidecar: FILE.csv.json records the model (and its
// digest), every setting and the session's commands with their times up to the file's end
// (shell/ShellRecord.cpp); `osclab rerun` runs those commands in a new shell on the same model
// and writes the same gather file, byte for byte, where the code did not change.

#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/ModelDigest.h"
#include "model/RobotModel.h"

namespace osclab {

/// A sidecar that cannot be rerun: not a sidecar, written before sidecars recorded commands, a
/// model that is gone or changed, a command that fails now. what() is one line.
class RerunError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class Session;

/// A controller of one's own as a sidecar records it (its "controllers" list).
struct RecordedController {
    std::string name, kind, origin, file, sha256, class_name, arguments;
    bool replaces = false;  ///< it replaced the built-in law of its name
};

/// Registers in `session` a recorded controller that is not a plugin (Python's osclab.rerun
/// gives the objects, and checks their source against `recorded.sha256`); throws RerunError
/// (one line) to refuse the rerun.
using RegisterRecorded = std::function<void(Session& session, const RecordedController& recorded)>;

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
/// `controllers`: the plugin libraries the run's controllers of one's own came from (`osclab
/// rerun --controllers`): each one the sidecar names must be given, with the SHA-256 it
/// records; a sidecar naming one that was not given, or given changed, is refused in one line
/// before anything runs (a sidecar never loads code by itself). `others`, when given, registers
/// the run's controllers of other kinds (Python's); without it a run that used one is refused.
RerunResult rerunGather(const std::string& sidecar_path, const std::string& out_dir,
                        std::ostream& notes, bool overwrite = false,
                        const std::vector<std::string>& controllers = {},
                        const RegisterRecorded& others = {});

}  // namespace osclab
