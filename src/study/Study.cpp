#include "study/Study.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "study/Report.h"

namespace osclab::study {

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

void writeMotionSeries(const GatherFile& g, const std::filesystem::path& path) {
    std::ofstream f(path);
    if (!f) throw std::runtime_error("cannot write " + path.string());
    f << "t,speed,accel,omega,x,y,z,angle,ax_x,ax_y,ax_z,wx,wy,wz\n";
    const Eigen::Vector4d q0 = g[0].quat;
    for (const GatherRow& r : g.rows()) {
        const Eigen::Vector4d& q = r.quat;
        const Eigen::Matrix3d R =
            Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
        f << r.t - g[0].t << "," << velocity(r).norm() << "," << r.accel.norm() << ","
          << omega(r).norm() << "," << r.p.x() << "," << r.p.y() << "," << r.p.z() << ","
          << angleBetween(q0, q) * 180 / M_PI << "," << R(0, 2) << "," << R(1, 2) << "," << R(2, 2)
          << "," << r.twist[3] << "," << r.twist[4] << "," << r.twist[5] << "\n";
    }
}

std::string series(const std::filesystem::path& dir, const std::vector<std::string>& names,
                   const std::string& using_, const char* style) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) {
        s += (s.empty() ? "" : ", ") + std::string("'") +
             (dir / (names[i] + ".derived.csv")).string() + "' every ::1 using " + using_ +
             " with " + style + " dt " + std::to_string(i % 5 + 1) + " title '" + names[i] +
             "' noenhanced";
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
                      const std::vector<std::string>& labels, view::Layout layout, bool tool_axes) {
    view::View v;
    v.id = id;
    v.title = title;
    v.layout = layout;
    v.tool_axes = tool_axes;
    for (std::size_t k = 0; k < files.size(); ++k) {
        if (!std::filesystem::exists(files[k])) continue;
        const GatherFile g(files[k].string());
        if (g.size() > 0) v.runs.push_back(view::viewRun(model, g, labels.at(k)));
    }
    return v;
}

}  // namespace osclab::study
