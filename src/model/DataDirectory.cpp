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
#ifndef OSCLAB_LIB_TO_DATA
#error \
    "OSCLAB_LIB_TO_DATA (the data folder relative to the lib folder) must be defined by the build"
#endif

namespace osclab {

std::string dataDirectory() {
    if (const char* env = std::getenv("OSCLAB_DATA"); env != nullptr && *env != '\0') return env;
    namespace fs = std::filesystem;
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&dataDirectory), &info) != 0 && info.dli_fname) {
        std::error_code ec;
        const fs::path lib = fs::canonical(info.dli_fname, ec);
        if (!ec) {
            const fs::path installed = (lib.parent_path() / OSCLAB_LIB_TO_DATA).lexically_normal();
            if (fs::is_regular_file(installed / "models" / "puma560.yaml", ec)) return installed;
        }
    }
    return OSCLAB_SOURCE_DATA_DIR;
}

}  // namespace osclab
