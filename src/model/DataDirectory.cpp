// Where osclab's data (models/, experiments/) is: dataDirectory() (model/ModelFile.h). In a
// shared library of its own, libosclab_data.so, so that it can find the installed data relative
// to itself (an installed tree is relocatable: the prefix is never compiled in).
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "model/ModelFile.h"

#ifndef OSCLAB_SOURCE_DATA_DIR
#error "OSCLAB_SOURCE_DATA_DIR must be defined by the build"
#endif
#if !defined(OSCLAB_LIB_TO_PYTHON) || !defined(OSCLAB_BUILD_PYTHON_DIR) || \
    !defined(OSCLAB_BUILD_PACKAGE_DIR)
#error \
    "OSCLAB_LIB_TO_PYTHON, OSCLAB_BUILD_PYTHON_DIR, OSCLAB_BUILD_PACKAGE_DIR: defined by the build"
#endif
#ifndef OSCLAB_LIB_TO_DATA
#error \
    "OSCLAB_LIB_TO_DATA (the data folder relative to the lib folder) must be defined by the build"
#endif

namespace osclab {

namespace {

namespace fs = std::filesystem;

// `relative` from the lib folder holding this library, when `marker` is there; else "".
std::string besideThisLibrary(const char* relative, const char* marker) {
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&dataDirectory), &info) != 0 && info.dli_fname) {
        std::error_code ec;
        const fs::path lib = fs::canonical(info.dli_fname, ec);
        if (!ec) {
            const fs::path installed = (lib.parent_path() / relative).lexically_normal();
            if (fs::is_regular_file(installed / marker, ec)) return installed.string();
        }
    }
    return "";
}

}  // namespace

std::string dataDirectory() {
    if (const char* env = std::getenv("OSCLAB_DATA"); env != nullptr && *env != '\0') return env;
    const std::string installed = besideThisLibrary(OSCLAB_LIB_TO_DATA, "models/puma560.yaml");
    return installed.empty() ? OSCLAB_SOURCE_DATA_DIR : installed;
}

std::string pythonDirectory() {
    const std::string installed = besideThisLibrary(OSCLAB_LIB_TO_PYTHON, "osclab/__init__.py");
    if (!installed.empty()) return installed;
    std::error_code ec;
    if (fs::is_regular_file(fs::path(OSCLAB_BUILD_PYTHON_DIR) / "osclab" / "__init__.py", ec))
        return OSCLAB_BUILD_PYTHON_DIR;
    return "";
}

std::string packageDirectory() {
    const std::string installed = besideThisLibrary("cmake/osclab", "osclabConfig.cmake");
    return installed.empty() ? OSCLAB_BUILD_PACKAGE_DIR : installed;
}

}  // namespace osclab
