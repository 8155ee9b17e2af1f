// Controller plugins (control/ControllerPlugin.h): a shared library of controllers of one's own,
// loaded once per process and registered in a session with its path and SHA-256; and controller
// modules (a Python file), which the process's module loader reads (the Python module's).
#include <dlfcn.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include "control/ControllerPlugin.h"
#include "io/Files.h"
#include "io/Text.h"
#include "session/SessionImpl.h"

namespace osclab {

namespace {

namespace fs = std::filesystem;

using AbiFunction = int (*)();
using PluginFunction = void (*)(std::vector<ControllerDeclaration>&);

struct LoadedLibrary {
    std::string sha256;
    PluginFunction declare = nullptr;
};

// The libraries this process loaded, by absolute path. Never unloaded: a controller's code (its
// virtual functions, its factory) lives in its library, and a session may hold one until it ends.
std::mutex g_mutex;
std::map<std::string, LoadedLibrary> g_loaded;

LoadedLibrary& load(const std::string& path, const std::string& sha256) {
    std::lock_guard<std::mutex> lock(g_mutex);
    const auto it = g_loaded.find(path);
    if (it != g_loaded.end()) {
        if (it->second.sha256 != sha256) {
            throw SessionError("--controllers " + path +
                               ": the file changed since this process loaded it (sha256 " +
                               sha256.substr(0, 12) + ", loaded " +
                               it->second.sha256.substr(0, 12) +
                               "): start a new process to load the new one");
        }
        return it->second;
    }
    // RTLD_LOCAL: the plugin's own symbols (its copy of osclab's helpers) stay its own.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
        const char* why = dlerror();
        throw SessionError("--controllers " + path +
                           ": cannot load it: " + io::printable(why ? why : "unknown error"));
    }
    const auto abi = reinterpret_cast<AbiFunction>(dlsym(handle, "osclab_controller_plugin_abi"));
    const auto declare =
        reinterpret_cast<PluginFunction>(dlsym(handle, "osclab_controller_plugin"));
    if (abi == nullptr || declare == nullptr) {
        dlclose(handle);
        throw SessionError("--controllers " + path +
                           ": not an osclab controller plugin (it defines no "
                           "OSCLAB_CONTROLLER_PLUGIN, control/ControllerPlugin.h)");
    }
    const int version = abi();
    if (version != OSCLAB_CONTROLLER_PLUGIN_ABI) {
        dlclose(handle);
        throw SessionError("--controllers " + path + ": built for the plugin ABI " +
                           std::to_string(version) + ", this osclab's is " +
                           std::to_string(OSCLAB_CONTROLLER_PLUGIN_ABI) + ": rebuild it");
    }
    return g_loaded[path] = LoadedLibrary{sha256, declare};
}

Session::ControllerModuleLoader& moduleLoader() {
    static Session::ControllerModuleLoader loader;
    return loader;
}

// A plugin's declarations, each with the library's path and SHA-256 as its origin and source.
std::vector<ControllerDeclaration> pluginDeclarations(const std::string& path,
                                                      const std::string& sha256) {
    const LoadedLibrary& lib = load(path, sha256);
    std::vector<ControllerDeclaration> declared;
    try {
        lib.declare(declared);
    } catch (const std::exception& e) {
        throw SessionError("--controllers " + path +
                           ": its plugin refused to load: " + io::printable(e.what()));
    }
    if (declared.empty())
        throw SessionError("--controllers " + path + ": the plugin declares no controller");
    for (ControllerDeclaration& d : declared) {
        d.origin = "plugin " + path + " (sha256 " + sha256.substr(0, 12) + ")";
        d.source = ControllerSource{"plugin", path, sha256, "", ""};
    }
    return declared;
}

}  // namespace

void Session::setControllerModuleLoader(ControllerModuleLoader loader) {
    moduleLoader() = std::move(loader);
}

bool Session::canLoadControllerModules() { return static_cast<bool>(moduleLoader()); }

bool Session::isControllerModule(const std::string& path) {
    return fs::path(path).extension() == ".py";
}

std::vector<std::string> Session::loadControllers(const std::string& library, bool replace) {
    const bool module = isControllerModule(library);
    std::string path;
    std::string sha256;
    try {
        io::requireInputFile(library, module ? "controller module" : "controller plugin");
        path = fs::canonical(library).string();
        sha256 = io::sha256File(path);
    } catch (const std::exception& e) {
        throw SessionError("--controllers: " + std::string(e.what()));
    }
    std::vector<ControllerDeclaration> declared;
    if (!module) {
        declared = pluginDeclarations(path, sha256);
    } else if (!canLoadControllerModules()) {
        throw SessionError("--controllers " + path +
                           ": a Python controller module runs only under Python: this program "
                           "cannot load it (`/usr/bin/python3 -m osclab ...` can, "
                           "docs/controllers.md)");
    } else {
        declared = moduleLoader()(path, sha256, *this);
        if (declared.empty())
            throw SessionError("--controllers " + path + ": the module declares no controller");
    }
    // Every declaration checked before any is registered: all or none.
    std::set<std::string> names;
    for (const ControllerDeclaration& d : declared) {
        if (!names.insert(d.name).second) {
            throw SessionError("--controllers " + path + ": declares " + d.name + " twice");
        }
        if (hasController(d.name)) {
            throw SessionError("--controllers " + path + ": " + d.name +
                               " is already registered (from " +
                               controllerDeclaration(d.name).origin + ")");
        }
    }
    std::vector<std::string> added;
    try {
        for (ControllerDeclaration& d : declared) {
            const std::string name = d.name;
            addController(std::move(d), replace);
            added.push_back(name);
        }
    } catch (const SessionError& e) {
        for (const std::string& name : added) {
            m_->user_controllers.erase(name);
            m_->replaced.erase(name);
        }
        throw SessionError("--controllers " + path + ": " + e.what());
    }
    return added;
}

}  // namespace osclab
