#pragma once
// A plugin library of controllers of one's own (docs/controllers.md, "A plugin"): a shared
// library that `osclab shell|run|sweep|rerun --controllers LIB.so` loads. It defines its
// controllers once, with the macro:
//
//     #include <osclab/control/ControllerPlugin.h>
//     OSCLAB_CONTROLLER_PLUGIN(out) {
//         osclab::ControllerDeclaration d;
//         d.name = "impedance";
//         ...
//         out.push_back(std::move(d));
//     }
//
// The loader checks the plugin's ABI version, records the library's path and SHA-256 as each
// declaration's origin and source (the sidecar's, which reruns require again), and registers
// them; a name of a built-in command's is refused unless the user asked for it (--replace).

#include <vector>

#include "control/UserController.h"

/// The plugin interface's version: a library built against another is refused in one line.
#define OSCLAB_CONTROLLER_PLUGIN_ABI 2

/// Defines the plugin's entry points; the body fills `out` (a std::vector<ControllerDeclaration>&)
/// and may throw std::exception to refuse the load (its message is the user's one line).
#define OSCLAB_CONTROLLER_PLUGIN(out)                                                      \
    extern "C" __attribute__((visibility("default"))) int osclab_controller_plugin_abi() { \
        return OSCLAB_CONTROLLER_PLUGIN_ABI;                                               \
    }                                                                                      \
    extern "C" __attribute__((visibility("default"))) void osclab_controller_plugin(       \
        std::vector<osclab::ControllerDeclaration>& out);                                  \
    extern "C" void osclab_controller_plugin(std::vector<osclab::ControllerDeclaration>& out)
