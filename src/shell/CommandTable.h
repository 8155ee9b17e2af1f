#pragma once
// The shell's command table entry (shell/Shell.h): shared by the table (ShellTable.cpp) and the
// dispatch (Shell.cpp).

#include "shell/Shell.h"

namespace osclab {

struct Shell::Command {
    const char* name;
    const char* usage;
    const char* help;
    void (Shell::*run)(const Args&);
    /// Reports or displays only: not in the session's command log (commandLog, the sidecar).
    bool query = false;
};

}  // namespace osclab
