#include "study/GatherPlots.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "session/Gather.h"
#include "study/Report.h"
#include "study/Study.h"
#include "view/ViewerPage.h"

namespace osclab {

namespace fs = std::filesystem;

namespace {

// t, the largest |Γ_i|/limit_i over the joints (%), W − W₀, W_f − W_f0 and E − E₀ (J).
void writeEffortSeries(const GatherFile& g, const std::vector<double>& limits, const fs::path& path,
                       double t_origin) {
    std::ostringstream f;
    f << "t,torque_percent,work,friction_work,energy_change\n";
    const GatherRow& r0 = g[0];
    for (const GatherRow& r : g.rows()) {
        double ratio = 0;
        for (std::size_t j = 0; j < limits.size(); ++j)
            ratio = std::max(ratio, std::abs(r.tau[static_cast<Eigen::Index>(j)]) / limits[j]);
        f << r.t - t_origin << "," << 100 * ratio << "," << r.work - r0.work << ","
          << r.fwork - r0.fwork << "," << (r.ke + r.pe) - (r0.ke + r0.pe) << "\n";
    }
    report::writeFile(path, f.str());
}

// One figure's curves: for each file and each (suffix, column, title) its own dash pattern, in
// the file's colour.
struct Curve {
    const char* suffix;  // ".derived.csv", ".effort.csv"
    std::string using_;  // "1:2"
    std::string what;    // appended to the file's name in the key
};
// `data[i]` names file i's data files (of our own making), `titles[i]` its key (the file's name
// as given, quoted for gnuplot).
std::string curves(const fs::path& dir, const std::vector<std::string>& data,
                   const std::vector<std::string>& titles, const std::vector<Curve>& each) {
    std::string s;
    int dash = 0;
    const std::vector<std::string>& palette = view::runColors();
    for (std::size_t i = 0; i < data.size(); ++i) {
        for (const Curve& c : each) {
            s += (s.empty() ? "" : ", ") + report::gnuplotFile(dir / (data[i] + c.suffix)) +
                 " every ::1 using " + c.using_ + " with lines lw 2 dt " +
                 std::to_string(dash++ % 5 + 1) + " lc rgb '" + palette[i % palette.size()] +
                 "' title " + report::gnuplotString(titles[i] + c.what) + " noenhanced";
        }
    }
    return s;
}

// A data file's name for a gather file: its stem with every character but letters, digits,
// '.', '-' and '_' made '_', and a number added when two files would share it.
std::string dataName(const std::string& file, const std::vector<std::string>& taken) {
    std::string name = fs::path(file).stem().string();
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_')
            c = '_';
    if (name.empty() || name[0] == '.' || name[0] == '-') name = "run" + name;
    std::string unique = name;
    for (int k = 2; std::find(taken.begin(), taken.end(), unique) != taken.end(); ++k)
        unique = name + "-" + std::to_string(k);
    return unique;
}

}  // namespace

GatherPlotFiles plotGatherFiles(const std::vector<std::string>& files,
                                const std::vector<RobotModel>& models, const fs::path& out,
                                const GatherPlotOptions& options) {
    if (models.size() != files.size())
        throw std::invalid_argument("plotGatherFiles: " + std::to_string(files.size()) +
                                    " files, " + std::to_string(models.size()) + " models");
    fs::create_directories(out);
    std::vector<std::string> names, titles;
    GatherPlotFiles written;
    for (std::size_t k = 0; k < files.size(); ++k) {
        const std::string& file = files[k];
        const RobotModel& model = models[k];
        const GatherFile g(file);
        if (g.joints() != model.dof()) {
            throw std::runtime_error(file + ": " + std::to_string(g.joints()) +
                                     " joints, the model " + model.name + " has " +
                                     std::to_string(model.dof()));
        }
        if (g.size() < 2) throw std::runtime_error(file + ": too few rows to plot");
        std::vector<double> limits;
        for (const Joint& j : model.joints) limits.push_back(j.torque_limit);
        const std::string name = dataName(file, names);
        // Each run from its own start (its first row), or the session's clock.
        const double t_origin = options.absolute_time ? 0.0 : g[0].t;
        study::writeMotionSeries(g, out / (name + ".derived.csv"), t_origin);
        writeEffortSeries(g, limits, out / (name + ".effort.csv"), t_origin);
        written.data.push_back((out / (name + ".derived.csv")).string());
        written.data.push_back((out / (name + ".effort.csv")).string());
        names.push_back(name);
        titles.push_back(fs::path(file).stem().string());
    }
    report::Plotter p(out);
    const std::string time =
        std::string("set xlabel '") +
        (options.absolute_time ? "t, session time (s)" : "t from the start of each gather (s)") +
        "'\nset key outside below\n";
    const char* d = ".derived.csv";
    const char* e = ".effort.csv";
    p.plot("path_xz",
           "set title 'tip path in the (x, z) plane'\nset xlabel 'x (m)'\n"
           "set ylabel 'z (m)'\nset size ratio -1\nset key outside below\nplot " +
               curves(out, names, titles, {{d, "5:7", ""}}));
    p.plot("path_desired",
           "set title 'tip path against the desired path, (x, z) plane'\nset xlabel 'x (m)'\n"
           "set ylabel 'z (m)'\nset size ratio -1\nset key outside below\nplot " +
               curves(out, names, titles, {{d, "5:7", ": actual"}, {d, "15:17", ": desired"}}));
    p.plot("tracking_error", "set title 'tracking error against the desired pose'\n" + time +
                                 "set ylabel '|p - p_d| (m)'\nset y2label 'angle (deg)'\n"
                                 "set ytics nomirror\nset y2tics\nplot " +
                                 curves(out, names, titles,
                                        {{d, "1:18", ": |p - p_d| (m)"},
                                         {d, "1:19 axes x1y2", ": angle from R_d (deg)"}}));
    p.plot("speed", "set title 'linear speed'\n" + time + "set ylabel '|v| (m/s)'\nplot " +
                        curves(out, names, titles, {{d, "1:2", ""}}));
    p.plot("acceleration", "set title 'linear acceleration'\n" + time +
                               "set ylabel '|a| (m/s^2)'\nplot " +
                               curves(out, names, titles, {{d, "1:3", ""}}));
    p.plot("omega", "set title 'angular speed'\n" + time + "set ylabel '|ω| (rad/s)'\nplot " +
                        curves(out, names, titles, {{d, "1:4", ""}}));
    p.plot("torque", "set title 'largest joint torque against its actuator limit'\n" + time +
                         "set ylabel 'max_i |Γ_i| / limit_i (%)'\nplot " +
                         curves(out, names, titles, {{e, "1:2", ""}}) +
                         ", 100 with lines dt 2 lw 2 lc rgb 'red' title 'limit'");
    p.plot("energy", "set title 'energy flow'\n" + time + "set ylabel 'J'\nplot " +
                         curves(out, names, titles,
                                {{e, "1:3", ": actuator work W"}, {e, "1:5", ": E - E_0"}}));
    written.figures = p.written();
    return written;
}

}  // namespace osclab
