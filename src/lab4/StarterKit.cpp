// The starter kit's files (lab4/StarterKit.h).
#include "lab4/StarterKit.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "io/Files.h"
#include "model/ModelFile.h"

namespace osclab::lab4 {

namespace fs = std::filesystem;

std::vector<std::string> writeStarterKit(const std::string& dir, bool python) {
    const fs::path from = fs::path(dataDirectory()) / "lab4" / "kit" / (python ? "python" : "cpp");
    std::error_code ec;
    if (!fs::is_directory(from, ec))
        throw std::runtime_error("the starter kit is missing from " + from.string());
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(from))
        if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw std::invalid_argument(dir + ": exists and is not a folder");
    for (const fs::path& f : files) {
        if (fs::exists(fs::path(dir) / f.filename(), ec))
            throw std::invalid_argument((fs::path(dir) / f.filename()).string() +
                                        " exists already: nothing written (a kit is written "
                                        "into a new folder)");
    }
    fs::create_directories(dir);
    std::vector<std::string> written;
    for (const fs::path& f : files) {
        const fs::path to = fs::path(dir) / f.filename();
        io::writeWhole(to, io::readWhole(f));
        written.push_back(to.string());
    }
    return written;
}

}  // namespace osclab::lab4
