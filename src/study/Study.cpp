#include "study/Study.h"

#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "session/Session.h"
#include "study/Report.h"

namespace osclab::study {

CapturedStderr::CapturedStderr(bool on) {
    if (!on) return;
    std::fflush(stderr);
    file_ = std::tmpfile();
    if (file_ == nullptr) return;  // nothing captured: stderr as it is
    saved_ = ::dup(2);
    if (saved_ < 0 || ::dup2(::fileno(file_), 2) < 0) {
        if (saved_ >= 0) ::close(saved_);
        saved_ = -1;
        std::fclose(file_);
        file_ = nullptr;
    }
}

CapturedStderr::~CapturedStderr() {
    if (saved_ >= 0) {
        std::fflush(stderr);
        ::dup2(saved_, 2);
        ::close(saved_);
    }
    if (file_ != nullptr) std::fclose(file_);
}

std::string CapturedStderr::text() {
    if (file_ == nullptr) return {};
    std::fflush(stderr);
    std::string out;
    std::rewind(file_);
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, file_)) > 0 && out.size() < (1u << 20);)
        out.append(buf, n);
    std::fseek(file_, 0, SEEK_END);
    return out;
}

Dirs::Dirs(const std::filesystem::path& o, bool with_runs)
    : out(o), runs(o / "runs"), plots(o / "plots") {
    if (with_runs) std::filesystem::create_directories(runs);
    std::filesystem::create_directories(plots);
}

void progress(std::ostream& os, std::size_t k, std::size_t total, const std::string& what,
              const std::string& status, double seconds) {
    os << "[" << k << "/" << total << "] " << what << ": " << status << " ("
       << report::fmt(seconds, "%.1f") << " s)\n"
       << std::flush;
}

double power(const GatherRow& r) {
    double p = 0;
    for (Eigen::Index j = 0; j < r.tau.size(); ++j) p += r.tau[j] * r.dq[j];
    return p;
}

void writeMotionSeries(const GatherFile& g, const std::filesystem::path& path, double t_origin) {
    std::ostringstream f;
    f << "t,speed,accel,omega,x,y,z,angle,ax_x,ax_y,ax_z,wx,wy,wz,xd,yd,zd,error,angle_error\n";
    const Eigen::Vector4d q0 = g[0].quat;
    for (const GatherRow& r : g.rows()) {
        const Eigen::Vector4d& q = r.quat;
        const Eigen::Matrix3d R =
            Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
        // Time from t_origin (0: the session's clock), and the tracking error against the desired
        // pose.
        f << r.t - t_origin << "," << velocity(r).norm() << "," << r.accel.norm() << ","
          << omega(r).norm() << "," << r.p.x() << "," << r.p.y() << "," << r.p.z() << ","
          << angleBetween(q0, q) * 180 / M_PI << "," << R(0, 2) << "," << R(1, 2) << "," << R(2, 2)
          << "," << r.twist[3] << "," << r.twist[4] << "," << r.twist[5] << "," << r.p_d.x() << ","
          << r.p_d.y() << "," << r.p_d.z() << "," << (r.p - r.p_d).norm() << ","
          << (r.quat_d.norm() > 0.5 ? angleBetween(r.quat_d, q) * 180 / M_PI : 0.0) << "\n";
    }
    report::writeFile(path, f.str());
}

std::string series(const std::filesystem::path& dir, const std::vector<std::string>& names,
                   const std::string& using_, const char* style,
                   const std::vector<std::string>& colors, const std::vector<std::string>& titles) {
    std::string s;
    const std::vector<std::string>& palette = view::runColors();
    for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string color = i < colors.size() ? colors[i] : palette[i % palette.size()];
        const std::string title = i < titles.size() ? titles[i] : names[i];
        s += (s.empty() ? "" : ", ") + report::gnuplotFile(dir / (names[i] + ".derived.csv")) +
             " every ::1 using " + using_ + " with " + style + " dt " + std::to_string(i % 5 + 1) +
             " lc rgb '" + color + "' title " + report::gnuplotString(title) + " noenhanced";
    }
    return s;
}

double angleBetween(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
    // 2 atan2(sin, cos) of the half angle: sin from the part of a orthogonal to b, so that small
    // angles keep their precision (acos of a dot product near 1 loses half the digits).
    const Eigen::Vector4d ua = a.normalized(), ub = b.normalized();
    const double c = ua.dot(ub);
    return 2.0 * std::atan2((ua - c * ub).norm(), std::abs(c));
}

view::View gatherView(const std::string& id, const std::string& title, const RobotModel& model,
                      const std::vector<std::filesystem::path>& files,
                      const std::vector<std::string>& labels, view::Layout layout, bool tool_axes,
                      const std::vector<std::string>& colors) {
    view::View v;
    v.id = id;
    v.title = title;
    v.layout = layout;
    v.tool_axes = tool_axes;
    for (std::size_t k = 0; k < files.size(); ++k) {
        if (!std::filesystem::exists(files[k])) continue;
        const GatherFile g(files[k].string());
        if (g.size() == 0) continue;
        v.runs.push_back(view::viewRun(model, g, labels.at(k)));
        // The k-th file's colour whether or not the ones before it ran: as in the 2-D figures.
        const std::vector<std::string>& palette = view::runColors();
        v.runs.back().color = k < colors.size() ? colors[k] : palette[k % palette.size()];
    }
    return v;
}

}  // namespace osclab::study

namespace osclab::study {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string sidecarText(const fs::path& gather_csv) {
    const fs::path side = gather_csv.string() + ".json";
    if (!fs::exists(side)) throw std::runtime_error(side.string() + ": no sidecar");
    return report::readFile(side);
}

PlannedSpline plannedSpline(const fs::path& gather_csv) {
    const json j = json::parse(sidecarText(gather_csv), nullptr, false);
    PlannedSpline p;
    if (!j.is_object() || !j.contains("commands")) return p;
    // The last spline command that started before the file's end.
    for (const json& c : j["commands"]) {
        if (!c.contains("planned")) continue;
        const json& x = c["planned"];
        p.found = true;
        p.command = c.value("line", "");
        p.t0 = x.value("t0", 0.0);
        p.duration = x.value("duration", 0.0);
        p.binding = x.value("binding", "");
        p.rule = x.value("rule", "");
        p.geodesic = x.value("geodesic", 0.0);
        p.path_angle = x.value("path_angle", 0.0);
        p.peak_w = x.value("peak_w", 0.0);
        p.q_dot = x.value("q_dot", 0.0);
        p.goal_changed = x.value("goal_changed", false);
        p.slerp_angle = x.value("slerp_angle", 0.0);
        if (x.contains("slerp_axis"))
            for (int i = 0; i < 3; ++i) p.slerp_axis[i] = x["slerp_axis"][i].get<double>();
        p.start = x.value("start", std::vector<double>{});
        p.goal = x.value("goal", std::vector<double>{});
    }
    return p;
}

namespace {

// A setting's value as the table shows it, in the user's units (angles in degrees).
std::string shown(const std::string& key, const json& v) {
    char buf[96];
    if (v.is_boolean()) return v.get<bool>() ? "on" : "off";
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number()) {
        const double x = v.get<double>();
        if (key == "wmax" || key == "dqmax") {  // deg/s as typed, rad/s as in the tables
            std::snprintf(buf, sizeof buf, "%.4g deg/s (%.4g rad/s)", x * 180 / M_PI, x);
        } else if (key == "ddqmax") {
            std::snprintf(buf, sizeof buf, "%.4g deg/s^2 (%.4g rad/s^2)", x * 180 / M_PI, x);
        } else {
            std::snprintf(buf, sizeof buf, "%.4g", x);
        }
        return buf;
    }
    return v.dump();
}

}  // namespace

report::Table parametersTable(const std::vector<fs::path>& files,
                              const std::vector<std::vector<std::string>>& extra) {
    std::vector<json> sides;
    for (const fs::path& f : files)
        if (fs::exists(f.string() + ".json")) sides.push_back(json::parse(sidecarText(f)));
    // parameter, sidecar key, unit; the default as shown, and the source when every run has
    // the default and when not
    struct Row {
        const char* name;
        const char* key;
        const char* unit;
        const char* deflt;
        const char* when_default;
        const char* otherwise;
    };
    const Row rows[] = {
        {"model", "model_name", "", "", "the model file (docs/model-format.md)", ""},
        {"operational kp", "op_kp", " 1/s^2", "400 1/s^2", "the kit's default",
         "the study's (the kit's default: 400)"},
        {"operational kv", "op_kv", " 1/s", "40 1/s", "the kit's default (critically damped)",
         "the study's (the kit's default: 40)"},
        {"joint kp", "joint_kp", " 1/s^2", "400 1/s^2", "the kit's default", "the study's"},
        {"joint kv", "joint_kv", " 1/s", "40 1/s", "the kit's default", "the study's"},
        {"vmax", "vmax", " m/s", "0.3 m/s", "osclab's default (the handout's g_dxmax has no value)",
         "the study's (osclab's default: 0.3)"},
        {"amax", "amax", " m/s^2", "1 m/s^2", "osclab's default", "the study's"},
        {"wmax", "wmax", "", "60 deg/s (1.047 rad/s)",
         "osclab's default (the handout's g_wmax has no value)", "the study's"},
        {"dqmax", "dqmax", "", "57.3 deg/s (1 rad/s)", "osclab's default", "the study's"},
        {"ddqmax", "ddqmax", "", "114.6 deg/s^2 (2 rad/s^2)", "osclab's default", "the study's"},
        {"sbound", "sbound", "", "0.05", "osclab's default", "the study's"},
        {"servo rate", "servo_rate", " Hz", "1000 Hz", "the course's 1 kHz servo", "the study's"},
        {"servo sampled (zero-order hold)", "sampled", "", "on", "the course's servo",
         "the study's (continuous: the controller at every force evaluation)"},
        {"integrator", "integrator", "", "rkm", "osclab's default (Runge-Kutta-Merson)",
         "the study's"},
        {"integrator accuracy", "accuracy", "", "1e-06", "osclab's default", "the study's"},
        {"torque limits (torqlim)", "torqlim", "", "on",
         "the shell's default: the kit's actuator limits", "the study's (off: ideal actuators)"},
        {"friction", "friction", "", "off", "the shell's default", "the study's"},
        {"joint-limit stops (jlimit)", "jlimit", "", "off", "the shell's default", "the study's"},
        {"feed-forward a_d", "feedforward", "", "off", "the assignment's law (none)",
         "osclab's option where on"},
        {"spline duration rule", "spline", "", "lab", "the assignment's rule",
         "osclab's option (exact) where not lab"},
        {"slerp tie rule", "tie", "", "handout", "the assignment's step 2",
         "osclab's option (typed) where not handout"},
        {"3-parameter goal", "alias", "", "typed", "the assignment's (angles as typed)",
         "osclab's option (nearest) where not typed"},
        {"non-dynamic stiffness (nstiffness)", "nstiffness", "", "unit",
         "the assignment's J^T F + G", "osclab's option (J^T L0 F + G) where lambda"},
        {"OpDynamics policy", "policy", "", "lab", "the assignment's (fallback to J^T F + G)",
         "osclab's policies where not lab"},
        {"task", "task", "", "pose", "the assignment's (the tip's pose)", "osclab's option"},
        {"null space", "null_space", "", "dynamic", "osclab's default (redundant arms)",
         "the study's"},
    };
    report::Table t{{"parameter", "value", "source"}, {}};
    for (const Row& r : rows) {
        // Each distinct value with the number of runs that have it.
        std::vector<std::pair<std::string, int>> values;
        for (const json& j : sides) {
            if (!j.contains(r.key)) continue;
            const std::string v = shown(r.key, j[r.key]) + r.unit;
            auto it = std::find_if(values.begin(), values.end(),
                                   [&](const auto& x) { return x.first == v; });
            if (it == values.end()) {
                values.emplace_back(v, 1);
            } else {
                ++it->second;
            }
        }
        if (values.empty()) continue;
        std::string cell;
        for (const auto& [v, n] : values)
            cell += (cell.empty() ? "" : "; ") + v +
                    (values.size() > 1 ? " (" + std::to_string(n) + " runs)" : "");
        const bool is_default = values.size() == 1 && (values[0].first == r.deflt || !*r.deflt);
        t.rows.push_back({r.name, cell, is_default ? r.when_default : r.otherwise});
    }
    for (const std::vector<std::string>& e : extra) t.rows.push_back(e);
    return t;
}

}  // namespace osclab::study

namespace osclab::study {

void requirePoseController(const RobotModel& model, const std::string& library,
                           const std::string& name, const char* like) {
    if (name.empty() || library.empty())
        throw std::invalid_argument("--controller NAME and --controllers LIB.so go together");
    Session probe(model);
    probe.loadControllers(library);
    if (!probe.hasController(name))
        throw std::invalid_argument("--controller: " + library + " declares no " + name);
    if (probe.controllerDeclaration(name).arguments != ControllerArguments::Pose)
        throw std::invalid_argument("--controller: " + name + " must take a pose, " + like);
}

}  // namespace osclab::study
