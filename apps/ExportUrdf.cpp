// osclab export-urdf: any model as a URDF file and the YAML overlay that names it.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <system_error>

#include "CommandLine.h"
#include "ExitCodes.h"
#include "model/ModelFile.h"
#include "model/UrdfExport.h"
#include "study/Report.h"

namespace {

using osclab::cli::UsageError;
namespace fs = std::filesystem;

const char* kUsage =
    "usage: osclab export-urdf [--model FILE] [--base LINK] [--tip LINK] [--out FILE.urdf]\n"
    "                          [--overlay FILE.yaml]\n"
    "  Writes the model as URDF (default: the model file's name with .urdf, in the current\n"
    "  folder) and, beside it, the YAML overlay with what URDF does not carry: motor inertia,\n"
    "  the friction law, the operational point, gravity (default: NAME_urdf.yaml). Loading the\n"
    "  overlay gives the same model (docs/model-format.md, \"Exporting a model as URDF\").\n";

struct Options {
    osclab::cli::ModelChoice model;
    std::string out, overlay;
};

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (osclab::cli::isHelp(a))
            throw osclab::cli::HelpRequested{std::string(kUsage) + osclab::cli::kModelFlags};
        if (o.model.take(argc, argv, i)) continue;
        if (a == "--out" || a == "--overlay") {
            if (i + 1 >= argc) throw UsageError(a + ": a value is missing");
            (a == "--out" ? o.out : o.overlay) = argv[++i];
        } else {
            throw UsageError("unknown argument '" + a + "'");
        }
    }
    if (o.out.empty()) o.out = fs::path(o.model.path).stem().string() + ".urdf";
    if (fs::path(o.out).extension() != ".urdf")
        throw UsageError("--out: '" + o.out + "' does not end in .urdf");
    if (o.overlay.empty())
        o.overlay =
            (fs::path(o.out).parent_path() / (fs::path(o.out).stem().string() + "_urdf.yaml"))
                .string();
    if (fs::path(o.overlay).extension() != ".yaml")
        throw UsageError("--overlay: '" + o.overlay + "' does not end in .yaml");
    std::error_code ec;
    for (const std::string* target : {&o.out, &o.overlay}) {
        if (fs::is_directory(*target, ec))
            throw UsageError("'" + *target + "' is a folder, not a file");
        if (fs::equivalent(*target, o.model.path, ec))
            throw UsageError("'" + *target + "' is the model file being exported");
    }
    return o;
}

// The model file's opening comments (its source and licence), "# " taken off; the provenance.
std::string header(const std::string& model_path) {
    std::string text;
    if (fs::path(model_path).extension() != ".urdf") {
        std::ifstream in(model_path);
        for (std::string line; std::getline(in, line) && line.rfind('#', 0) == 0;)
            text += line.substr(line.rfind("# ", 0) == 0 ? 2 : 1) + "\n";
        if (!text.empty()) text += "\n";
    }
    return text + "Exported by osclab export-urdf from " +
           fs::path(model_path).filename().string() + ".\n";
}

// Written beside and renamed: each file is either the old one or complete.
void writeComplete(const std::string& path, const std::string& text) {
    const fs::path tmp = path + ".part";
    osclab::report::writeFile(tmp, text);
    fs::rename(tmp, path);
}

int exportUrdf(const Options& o) {
    const osclab::RobotModel model = o.model.load();
    for (const std::string& w : model.warnings) std::cerr << "warning: " << w << "\n";
    const fs::path relative =
        fs::relative(fs::absolute(o.out), fs::absolute(o.overlay).parent_path());
    const osclab::UrdfExport e = osclab::exportUrdf(model, relative.string(), header(o.model.path));
    try {
        writeComplete(o.out, e.urdf);
        writeComplete(o.overlay, e.overlay);
    } catch (const std::exception& err) {  // a full disk, a folder not writable
        std::cerr << "osclab export-urdf: " << err.what() << "\n";
        return 1;
    }
    std::cout << "wrote " << o.out << " (" << model.dof() << " joints) and " << o.overlay << "\n";
    return 0;
}

}  // namespace

int runExportUrdf(int argc, char** argv) {
    return osclab::cli::runProgram("osclab export-urdf",
                                   [&] { return exportUrdf(parse(argc, argv)); });
}
