#include "study/Study.h"

#include <algorithm>
#include <cmath>
#include <ostream>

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

double angleBetween(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
    return 2.0 * std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

}  // namespace osclab::study
