#include "model/ModelDigest.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "model/UrdfExport.h"

namespace osclab {

namespace {

std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 0xcbf29ce484222325ULL) {
    for (const unsigned char c : text) {
        h ^= c;
        h *= 0x100000001b3ULL;
    }
    return h;
}

std::string hex(std::uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

std::string fileBytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace

std::string modelDigest(const RobotModel& model) {
    try {
        const UrdfExport e = exportUrdf(model, "model.urdf");
        return "fnv1a64:" + hex(fnv1a(e.overlay, fnv1a(e.urdf)));
    } catch (const ExportError&) {
        return "fnv1a64-file:" + hex(fnv1a(fileBytes(model.source_file)));
    }
}

}  // namespace osclab
