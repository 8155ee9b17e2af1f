// `osclab check lab4` (lab4/Check.h): the parent that builds the kit and runs the items in
// sandboxed children, and the child's side of one item.
#include "lab4/Check.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "io/Files.h"
#include "io/Text.h"
#include "lab4/RemoteKit.h"
#include "model/ModelFile.h"
#include "session/Session.h"
#include "sweep/SweepRun.h"

namespace osclab::lab4 {

namespace {

namespace fs = std::filesystem;

// The last `count` lines of a file.
std::string tail(const fs::path& path, int count) {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(io::printable(line));
    std::string out;
    const std::size_t from = lines.size() > static_cast<std::size_t>(count)
                                 ? lines.size() - static_cast<std::size_t>(count)
                                 : 0;
    for (std::size_t i = from; i < lines.size(); ++i) out += "  " + lines[i] + "\n";
    return out;
}

std::string lastLine(const fs::path& path) {
    std::ifstream in(path);
    std::string last;
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) last = line;
    return io::printable(last);
}

// What the children may read besides the system's folders: osclab's own trees.
std::vector<std::string> osclabTrees(const std::vector<std::string>& program) {
    std::vector<std::string> r;
    std::error_code ec;
    const fs::path exe = fs::canonical(program.front(), ec);
    if (!ec) r.push_back(exe.parent_path().parent_path().string());  // build/ or the prefix
    const fs::path data = dataDirectory();
    r.push_back(data.string());
    const std::string python = pythonDirectory();
    if (!python.empty()) r.push_back(python);
    const std::string package = packageDirectory();
    if (!package.empty()) r.push_back(package);
    // a build tree's package names the sources' headers (src/, include/)
    if (fs::exists(data.parent_path() / "src" / "lab4" / "Kit.h", ec)) {
        r.push_back((data.parent_path() / "src").string());
        r.push_back((data.parent_path() / "include").string());
    }
    return r;
}

// The hidden poses file: each line 14 numbers (from, to), '#' comments.
void checkHidden(const std::string& path) {
    if (path.empty()) return;
    io::requireInputFile(path, "hidden poses file");
    std::ifstream in(path);
    int n = 0, pairs = 0;
    for (std::string line; std::getline(in, line);) {
        ++n;
        std::istringstream words(line.substr(0, line.find('#')));
        std::vector<double> v;
        std::string w;
        while (words >> w) {
            char* end = nullptr;
            const double x = std::strtod(w.c_str(), &end);
            if (*end != '\0' || !std::isfinite(x))
                throw std::invalid_argument("--hidden " + path + ":" + std::to_string(n) + ": '" +
                                            io::printable(w) + "' is not a number");
            v.push_back(x);
        }
        if (v.empty()) continue;
        if (v.size() != 14)
            throw std::invalid_argument("--hidden " + path + ":" + std::to_string(n) +
                                        ": expected 14 numbers (the pose "
                                        "from, x y z qw qx qy qz, and the pose to), got " +
                                        std::to_string(v.size()));
        ++pairs;
    }
    if (pairs == 0) throw std::invalid_argument("--hidden " + path + ": no pose pair in it");
}

std::vector<std::string> childArgs(const CheckOptions& o, const std::string& item,
                                   const std::string& kit, const std::string& dir) {
    std::vector<std::string> a = o.program;
    a.insert(a.end(), {"check", "lab4", "--item", item, "--kit", kit, "--out", dir, "--seed",
                       std::to_string(o.seed), "--pairs", std::to_string(o.pairs), "--cpu",
                       std::to_string(static_cast<long>(o.limits.cpu_seconds)), "--memory",
                       std::to_string(o.limits.memory_bytes >> 20)});
    if (!o.hidden.empty()) a.insert(a.end(), {"--hidden", o.hidden});
    return a;
}

// Runs one item in its child; a child that ended without its result is a failed item.
ItemResult runChild(const CheckOptions& o, const std::string& item, const std::string& kit,
                    const std::vector<std::string>& readable) {
    const fs::path dir = fs::path(o.out_dir) / "items" / item;
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir);
    const fs::path log = dir / "log.txt";
    // The item's process runs osclab's code only (the plant, the measurement, the result): under
    // the limits, not confined, since it starts the confined child that runs the student's code.
    SandboxLimits l = o.limits;
    l.wall_seconds = std::max(l.wall_seconds, 2 * l.cpu_seconds + 120);
    const SandboxResult s = runSandboxed(childArgs(o, item, kit, dir.string()), dir.string(),
                                         readable, log.string(), l, false);
    const fs::path result = dir / "result.json";
    if (s.exit_code == 0 && fs::exists(result, ec)) {
        try {
            return itemFromJson(io::readWhole(result));
        } catch (const std::exception&) {  // the student's code wrote there: not a result
        }
    }
    ItemResult r;
    r.item = item;
    for (const ItemInfo& i : checkItems())
        if (item == i.name) r.requirement = i.requirement;
    r.measured = INFINITY;
    const std::string said = lastLine(log);
    r.detail = "the child " + s.ending() + (said.empty() ? "" : ": " + said);
    return r;
}

std::string measuredText(const ItemResult& r) {
    if (!std::isfinite(r.measured)) return "-";
    std::ostringstream s;
    s << std::setprecision(3) << r.measured << (r.unit.empty() ? "" : " " + r.unit);
    return s.str();
}

void printTable(const CheckResult& c, std::ostream& out) {
    out << std::left << std::setw(20) << "item" << std::setw(20) << "measured" << std::setw(20)
        << "tolerance"
        << "result\n";
    for (const ItemResult& r : c.items) {
        std::ostringstream tol;
        tol << std::setprecision(3) << r.tolerance << (r.unit.empty() ? "" : " " + r.unit);
        out << std::left << std::setw(20) << r.item << std::setw(20) << measuredText(r)
            << std::setw(20) << tol.str() << (r.passed ? "pass" : "FAIL") << "  " << r.detail
            << "\n";
        for (const std::string& line : r.lines) out << "    " << line << "\n";
    }
    long passed =
        std::count_if(c.items.begin(), c.items.end(), [](const ItemResult& r) { return r.passed; });
    out << passed << " of " << c.items.size() << " items pass\n";
}

std::string gradeJson(const CheckOptions& o, const CheckResult& c) {
    nlohmann::ordered_json j;
    j["kit"] = c.kit;
    j["seed"] = o.seed;
    j["pairs"] = o.pairs;
    j["hidden"] = o.hidden;
    j["confinement"] = c.confinement;
    nlohmann::ordered_json items = nlohmann::ordered_json::array();
    long passed = 0;
    for (const ItemResult& r : c.items) {
        items.push_back(nlohmann::ordered_json::parse(itemJson(r)));
        passed += r.passed;
    }
    j["passed"] = passed;
    j["failed"] = static_cast<long>(c.items.size()) - passed;
    j["items"] = items;
    if (c.experiments.ran) {
        j["experiments"] = {{"student", c.experiments.student_dir + "/report.html"},
                            {"reference", c.experiments.reference_dir + "/report.html"},
                            {"error", c.experiments.error}};
    }
    return j.dump(2) + "\n";
}

// The program that runs a study: study_lab4 beside this one, or under Python `-m osclab`.
std::vector<std::string> studyProgram(const CheckOptions& o) {
    if (o.program.size() > 1) {  // python3 -m osclab
        std::vector<std::string> p = o.program;
        p.push_back("study_lab4");
        return p;
    }
    return {(fs::path(o.program.front()).parent_path() / "study_lab4").string()};
}

// Experiments 1 and 2 through the Lab 4 study: on the student's laws (in a child like the
// items') and on the reference's.
ExperimentRuns runExperiments(const CheckOptions& o, const std::string& kit,
                              const std::vector<std::string>& readable, std::ostream& progress) {
    ExperimentRuns e;
    const fs::path base = fs::path(o.out_dir) / "experiments";
    e.student_dir = (base / "student").string();
    e.reference_dir = (base / "reference").string();
    SandboxLimits l = o.limits;
    l.cpu_seconds = std::max(l.cpu_seconds, 900.0);
    l.wall_seconds = std::max(l.wall_seconds, 2 * l.cpu_seconds + 60);
    for (const auto& [dir, laws] :
         {std::pair<std::string, std::string>{e.student_dir, kit}, {e.reference_dir, ""}}) {
        progress << "experiments 1 and 2 (the Lab 4 study) on "
                 << (laws.empty() ? "the reference's" : "your") << " laws: " << dir << "\n"
                 << std::flush;
        std::error_code ec;
        fs::remove_all(dir, ec);
        std::vector<std::string> argv = studyProgram(o);
        argv.insert(argv.end(), {"--quick", "--out", dir});
        if (!laws.empty()) argv.insert(argv.end(), {"--controllers", laws, "--replace"});
        const SandboxResult r = runSandboxed(argv, dir, readable, dir + ".log", l);
        if (r.exit_code != 0 && !laws.empty()) {
            e.error = "the study on your laws " + r.ending() + ": " + lastLine(dir + ".log");
        } else if (r.exit_code != 0) {
            e.error = "the reference's study " + r.ending() + ": " + lastLine(dir + ".log");
        }
    }
    e.ran = true;
    return e;
}

}  // namespace

std::vector<std::string> childReadable(const std::vector<std::string>& program,
                                       const std::string& kit_dir) {
    std::vector<std::string> r = osclabTrees(program);
    r.push_back(kit_dir);
    return r;
}

bool CheckResult::allPassed() const {
    return std::all_of(items.begin(), items.end(), [](const ItemResult& r) { return r.passed; });
}

CheckResult checkLab4(const CheckOptions& options, std::ostream& out, std::ostream& progress) {
    CheckOptions o = options;
    std::error_code ec;
    if (!fs::is_directory(o.kit_dir, ec))
        throw std::invalid_argument(o.kit_dir + ": not a folder (osclab lab4 init DIR makes one)");
    if (o.pairs < 0 || o.pairs > 20)
        throw std::invalid_argument("--pairs: " + std::to_string(o.pairs) + " is not in [0, 20]");
    checkHidden(o.hidden);
    if (!o.hidden.empty()) o.hidden = fs::canonical(o.hidden).string();
    for (const std::string& item : o.items) {
        const auto& all = checkItems();
        if (std::none_of(all.begin(), all.end(),
                         [&](const ItemInfo& i) { return item == i.name; })) {
            std::string names;
            for (const ItemInfo& i : all)
                names += (names.empty() ? "" : ", ") + std::string(i.name);
            throw std::invalid_argument("--items: no item '" + io::printable(item) + "' (" + names +
                                        ")");
        }
    }
    const fs::path kit_dir = fs::canonical(o.kit_dir);
    o.out_dir = fs::absolute(o.out_dir).lexically_normal().string();
    fs::create_directories(o.out_dir);
    std::vector<std::string> readable = childReadable(o.program, kit_dir.string());

    CheckResult c;
    c.confinement = confinement();
    if (fs::exists(kit_dir / "lab4.py", ec)) {
        c.kit = (kit_dir / "lab4.py").string();
    } else if (fs::exists(kit_dir / "CMakeLists.txt", ec)) {
        const fs::path build = fs::path(o.out_dir) / "build";
        const std::string package = packageDirectory();
        progress << "building " << kit_dir.string() << " (" << (build / "build.log").string()
                 << ")\n"
                 << std::flush;
        const fs::path log = fs::path(o.out_dir) / "build.log";
        SandboxLimits l = o.limits;
        l.cpu_seconds = std::max(l.cpu_seconds, 600.0);
        const SandboxResult configure =
            runSandboxed({"/usr/bin/cmake", "-S", kit_dir.string(), "-B", build.string(),
                          "-DCMAKE_BUILD_TYPE=Release", "-Dosclab_DIR=" + package},
                         build.string(), readable, log.string(), l);
        const fs::path log2 = fs::path(o.out_dir) / "build2.log";
        const SandboxResult made = configure.exit_code == 0
                                       ? runSandboxed({"/usr/bin/cmake", "--build", build.string()},
                                                      build.string(), readable, log2.string(), l)
                                       : configure;
        if (configure.exit_code != 0 || made.exit_code != 0) {
            const fs::path shown = configure.exit_code != 0 ? log : log2;
            throw KitError(kit_dir.string() + " does not build (" + shown.string() + "):\n" +
                           tail(shown, 25));
        }
        c.kit = (build / "liblab4.so").string();
        if (!fs::exists(c.kit, ec))
            throw KitError(kit_dir.string() + ": its build made no liblab4.so (" + log2.string() +
                           ")");
    } else {
        throw std::invalid_argument(kit_dir.string() +
                                    ": holds neither lab4.py nor CMakeLists.txt (osclab lab4 "
                                    "init DIR makes one)");
    }
    const ItemResult loaded = runChild(o, "load", c.kit, readable);
    if (!loaded.passed) throw KitError(c.kit + " does not load: " + loaded.detail);

    std::vector<std::string> items = o.items;
    if (items.empty())
        for (const ItemInfo& i : checkItems()) items.push_back(i.name);
    for (std::size_t k = 0; k < items.size(); ++k) {
        progress << "[" << k + 1 << "/" << items.size() << "] " << items[k] << "\n" << std::flush;
        c.items.push_back(runChild(o, items[k], c.kit, readable));
    }
    if (o.experiments && o.items.empty())
        c.experiments = runExperiments(o, c.kit, readable, progress);
    out << "osclab check lab4: " << c.kit << " (seed " << o.seed << ", " << o.pairs
        << " random pose pairs" << (o.hidden.empty() ? "" : ", the hidden pairs of " + o.hidden)
        << "; children: " << c.confinement << ")\n";
    printTable(c, out);
    if (c.experiments.ran)
        out << "experiments 1 and 2 (reported, not graded): " << c.experiments.student_dir
            << "/report.html beside " << c.experiments.reference_dir << "/report.html"
            << (c.experiments.error.empty() ? "" : " (" + c.experiments.error + ")") << "\n";
    c.report = (fs::path(o.out_dir) / "report.html").string();
    writeCheckReport(o, c, c.report);
    io::writeWhole(fs::path(o.out_dir) / "grade.json", gradeJson(o, c));
    out << "grade: " << (fs::path(o.out_dir) / "grade.json").string() << ", report: " << c.report
        << "\n";
    return c;
}

int runItemChild(const std::string& item, const ItemContext& context) {
    ItemResult r;
    if (item == "load") {
        r.item = "load";
        r.requirement = "the kit loads: its controllers registered under the lab's names";
        try {
            KitServer server(context.program, context.kit, (fs::path(context.out) / "kit").string(),
                             context.readable, context.limits);
            Session s(loadModelFile(defaultModelPath()));
            for (ControllerDeclaration& d : server.declarations())
                s.addController(std::move(d), true);
            std::string missing;
            for (const char* name :
                 {"nhold", "ngoto", "ntrack", "hold", "goto", "track", "opdynamics"})
                if (!s.hasController(name)) missing += std::string(" ") + name;
            r.passed = missing.empty();
            r.detail = missing.empty() ? "loaded" : "it declares no" + missing;
        } catch (const std::exception& e) {
            r.detail = io::printable(e.what());
        }
    } else {
        r = runItem(item, context);
    }
    io::writeWhole(fs::path(context.out) / "result.json", itemJson(r));
    return 0;
}

namespace {

// Runs argv (the checker itself: trusted) with its output into `log`; its exit code (-1: it
// did not start or did not exit).
int runLogged(const std::vector<std::string>& argv, const std::string& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> v;
    for (const std::string& a : argv) v.push_back(const_cast<char*>(a.c_str()));
    v.push_back(nullptr);
    pid_t pid = 0;
    const int started = posix_spawn(&pid, v[0], &actions, nullptr, v.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (started != 0) return -1;
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> submissionsIn(const std::string& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw std::invalid_argument("--class " + dir + ": not a folder of submissions");
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        if (e.is_directory() && e.path().filename().string()[0] != '.')
            names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    if (names.empty()) throw std::invalid_argument("--class " + dir + ": holds no folder");
    return names;
}

std::string csvField(const std::string& v) {
    if (v.find_first_of(",\"\n") == std::string::npos) return v;
    std::string q = "\"";
    for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
}

// class.csv from what OUT holds: each submission's grade.json, else its status line.
std::string classTable(const std::string& out_dir, const std::vector<std::string>& names) {
    std::string t = "student,status,passed,failed";
    for (const ItemInfo& i : checkItems()) t += std::string(",") + i.name;
    t += "\n";
    for (const std::string& name : names) {
        const fs::path grade = fs::path(out_dir) / name / "grade.json";
        const fs::path status = fs::path(out_dir) / (name + ".status");
        std::error_code ec;
        std::string row = csvField(name);
        std::vector<std::string> cells(checkItems().size());
        if (fs::exists(grade, ec)) {
            const nlohmann::json g = nlohmann::json::parse(io::readWhole(grade));
            row += ",graded," + std::to_string(g.at("passed").get<long>()) + "," +
                   std::to_string(g.at("failed").get<long>());
            for (const auto& item : g.at("items")) {
                for (std::size_t k = 0; k < checkItems().size(); ++k)
                    if (item.at("item").get<std::string>() == checkItems()[k].name)
                        cells[k] = item.at("passed").get<bool>() ? "pass" : "FAIL";
            }
        } else {
            const std::string said = fs::exists(status, ec) ? lastLine(status) : "not checked";
            row += "," + csvField(said) + ",,";
        }
        for (const std::string& c : cells) row += "," + c;
        t += row + "\n";
    }
    return t;
}

}  // namespace

int checkClass(const ClassOptions& o, std::ostream& out, std::ostream& progress) {
    const std::vector<std::string> names = submissionsIn(o.submissions);
    if (o.jobs < 1 || o.jobs > 256)
        throw std::invalid_argument("--jobs: " + std::to_string(o.jobs) + " is not in [1, 256]");
    const std::string out_dir = fs::absolute(o.out_dir).lexically_normal().string();
    fs::create_directories(out_dir);
    int failures = 0;
    if (!o.merge_only) {
        std::vector<std::string> mine;
        for (std::size_t k = 0; k < names.size(); ++k)
            if (static_cast<int>(k % static_cast<std::size_t>(o.shards)) == o.shard)
                mine.push_back(names[k]);
        std::mutex m;
        std::size_t next = 0, done = 0;
        const auto worker = [&] {
            while (true) {
                std::string name;
                {
                    const std::lock_guard<std::mutex> lock(m);
                    if (next == mine.size()) return;
                    name = mine[next++];
                }
                const fs::path dir = fs::path(out_dir) / name;
                std::error_code ec;
                fs::remove(dir / "grade.json", ec);
                std::vector<std::string> argv = o.program;
                argv.insert(argv.end(), {"check", "lab4", (fs::path(o.submissions) / name).string(),
                                         "--out", dir.string()});
                argv.insert(argv.end(), o.check_args.begin(), o.check_args.end());
                const std::string log = (fs::path(out_dir) / (name + ".log")).string();
                const int code = runLogged(argv, log);
                std::string status = code == 0 || code == 1 ? "graded"
                                     : code == 2 ? "does not build or load: " + lastLine(log)
                                                 : "the check failed: " + lastLine(log);
                io::writeWhole(fs::path(out_dir) / (name + ".status"), status + "\n");
                const std::lock_guard<std::mutex> lock(m);
                if (code != 0 && code != 1 && code != 2) ++failures;
                progress << "[" << ++done << "/" << mine.size() << "] " << name << ": " << status
                         << "\n"
                         << std::flush;
            }
        };
        std::vector<std::thread> pool;
        for (int j = 0; j < std::min<int>(o.jobs, static_cast<int>(mine.size())); ++j)
            pool.emplace_back(worker);
        for (std::thread& t : pool) t.join();
    }
    const fs::path table = fs::path(out_dir) / "class.csv";
    io::writeWhole(table, classTable(out_dir, names));
    out << table.string() << ": " << names.size() << " submissions\n";
    return failures;
}

}  // namespace osclab::lab4
