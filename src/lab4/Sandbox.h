#pragma once
// A student's code runs in a child process (docs/teaching.md, "Students' code is untrusted"):
// under limits of CPU time, memory and file size, its own process group (killed whole at its
// wall-clock limit), and -- where bubblewrap can make one -- in a mount namespace that shows it
// only the system's and osclab's files read-only and its own output folder writable, with no
// network. A crash, a hang or an exception is then that child's end, never the checker's.
#include <string>
#include <vector>

namespace osclab::lab4 {

struct SandboxLimits {
    double cpu_seconds = 300;                      ///< RLIMIT_CPU
    unsigned long long memory_bytes = 4ULL << 30;  ///< RLIMIT_AS
    unsigned long long file_bytes = 1ULL << 30;    ///< RLIMIT_FSIZE
    double wall_seconds = 600;                     ///< then SIGKILL to the group
};

struct SandboxResult {
    int exit_code = -1;  ///< the child's, when it exited
    int signal = 0;      ///< the signal that ended it (SIGXCPU: its CPU time; SIGKILL: the wall)
    bool timed_out = false;
    double wall_seconds = 0;
    /// One line: what the child ran in ("exited with 0", "killed by signal 11 (Segmentation
    /// fault)", "ran out of CPU time (300 s)", "did not end within 600 s").
    std::string ending() const;
};

/// How children are confined on this machine: "bubblewrap" when it can make a namespace here,
/// else "limits only (...why)". Probed once per process.
const std::string& confinement();

/// Runs argv[0] (an absolute path) with `argv` in `writable` (its working directory, and the
/// only folder it may write; created), its stdout and stderr into `log`, `readable` visible
/// read-only besides the system's folders. Waits for it.
/// With `confine` false, under the limits only (a child of osclab's own code that itself
/// starts confined children: namespaces do not nest here).
SandboxResult runSandboxed(const std::vector<std::string>& argv, const std::string& writable,
                           const std::vector<std::string>& readable, const std::string& log,
                           const SandboxLimits& limits, bool confine = true);

/// A confined child connected by two pipes: it reads file descriptor 3 and writes 4; the parent
/// writes `to_child` and reads `from_child`. Its process group is `pid`'s.
struct Connected {
    int pid = -1;
    int to_child = -1, from_child = -1;
};
Connected spawnConnected(const std::vector<std::string>& argv, const std::string& writable,
                         const std::vector<std::string>& readable, const std::string& log,
                         const SandboxLimits& limits);

}  // namespace osclab::lab4
