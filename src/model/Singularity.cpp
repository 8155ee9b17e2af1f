#include "model/Singularity.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace osclab {

using Eigen::Vector3d;

namespace {

// The point on line (p1, d1) closest to line (p2, d2); p1 itself when they are parallel.
Vector3d closestPointOnFirst(const Vector3d& p1, const Vector3d& d1, const Vector3d& p2,
                             const Vector3d& d2) {
    const Vector3d w = p1 - p2;
    const double a = d1.dot(d1), b = d1.dot(d2), c = d2.dot(d2), d = d1.dot(w), e = d2.dot(w);
    const double den = a * c - b * b;
    if (std::abs(den) < 1e-12) return p1;
    return p1 + ((b * e - c * d) / den) * d1;
}

Vector3d perpendicularTo(const Vector3d& v, const Vector3d& axis) { return v - v.dot(axis) * axis; }

}  // namespace

std::vector<std::string> SingularityReport::names() const {
    std::vector<std::string> out;
    if (wrist_lock) out.emplace_back("wrist");
    if (elbow_lock) out.emplace_back("elbow");
    if (head_lock) out.emplace_back("head");
    return out;
}

namespace {

// The measures from axis points o and directions a (n of them) and J.
SingularityReport classify(const std::vector<Vector3d>& o, const std::vector<Vector3d>& a,
                           const Matrix6Xd& J, double sbound) {
    if (!std::isfinite(sbound) || sbound < 0) {
        throw std::invalid_argument("classifySingularities: sbound must be finite and >= 0, got " +
                                    std::to_string(sbound));
    }
    SingularityReport r;
    r.sbound = sbound;
    if (J.cols() == 6) {  // fixed size: no allocation at every servo tick
        const Eigen::Matrix<double, 6, 6> J6 = J;
        const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(J6);
        r.sigma_max = svd.singularValues()(0);
        r.sigma_min = svd.singularValues()(5);
    } else {
        const Eigen::JacobiSVD<Matrix6Xd> svd(J);
        const auto& s = svd.singularValues();
        r.sigma_max = s.size() > 0 ? s(0) : 0.0;
        r.sigma_min = J.cols() >= 6 ? s(5) : 0.0;  // fewer than 6 joints: rank-deficient
    }
    r.condition =
        r.sigma_min > 0 ? r.sigma_max / r.sigma_min : std::numeric_limits<double>::infinity();

    if (a.size() != 6) return r;
    r.has_named = true;

    const Vector3d wrist_centre = closestPointOnFirst(o[4], a[4], o[3], a[3]);
    r.wrist = a[3].cross(a[5]).norm();

    const Vector3d u = perpendicularTo(o[1] - o[2], a[2]);          // elbow → shoulder axis
    const Vector3d v = perpendicularTo(wrist_centre - o[2], a[2]);  // elbow → wrist centre
    const double reach = u.norm() + v.norm();
    r.elbow = (u.norm() > 0 && v.norm() > 0)
                  ? std::abs(u.cross(v).dot(a[2])) / (u.norm() * v.norm())
                  : 0.0;

    const Vector3d normal = a[0].cross(a[1]);
    r.head = (normal.norm() > 1e-12 && reach > 0)
                 ? std::abs((wrist_centre - o[0]).dot(normal.normalized())) / reach
                 : 0.0;

    r.wrist_lock = r.wrist < sbound;
    r.elbow_lock = r.elbow < sbound;
    r.head_lock = r.head < sbound;
    return r;
}

}  // namespace

SingularityReport classifySingularities(const AxisLines& axes, const Matrix6Xd& J, double sbound) {
    return classify(axes.origin, axes.direction, J, sbound);
}

SingularityReport computeSingularities(const OpSpaceData& data, double sbound) {
    // The joint axis lines are those the fast path loaded into data.chain (the Pins' M frames),
    // so nothing is read from Simbody or allocated here.
    return classify(data.chain.origin, data.chain.axis, data.J, sbound);
}

}  // namespace osclab
