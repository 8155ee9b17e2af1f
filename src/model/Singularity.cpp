#include "model/Singularity.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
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
    if (sigma_lock) out.emplace_back("sigma");
    return out;
}

namespace {

// Whether the last three axes meet in one point (the PUMA's wrist), to 1e-9 of their offsets.
bool sphericalWrist(const std::vector<Vector3d>& o, const std::vector<Vector3d>& a) {
    auto distance = [&](int i, int j) {
        const Vector3d n = a[i].cross(a[j]);
        if (n.norm() < 1e-12) return (o[j] - o[i] - (o[j] - o[i]).dot(a[i]) * a[i]).norm();
        return std::abs((o[j] - o[i]).dot(n.normalized()));
    };
    const double scale = 1.0 + (o[5] - o[3]).norm();
    if (distance(3, 4) > 1e-9 * scale || distance(4, 5) > 1e-9 * scale) return false;
    // And in the same point: the foot of axis 4 on axis 5 lies on axis 6.
    const Vector3d c = closestPointOnFirst(o[4], a[4], o[3], a[3]);
    return (c - o[5] - (c - o[5]).dot(a[5]) * a[5]).norm() <= 1e-9 * scale;
}

// The measures from axis points o and directions a (n of them) and J; the named ones when
// `named` (6 joints with a spherical wrist: constant for an arm, decided by the caller).
// `sigma`: whether σ_min, σ_max and the condition are computed (they decide no flag).
SingularityReport classify(const std::vector<Vector3d>& o, const std::vector<Vector3d>& a,
                           const Matrix6Xd& J, double sbound, bool named, bool sigma = true) {
    if (!std::isfinite(sbound) || sbound < 0) {
        throw std::invalid_argument("classifySingularities: sbound must be finite and >= 0, got " +
                                    std::to_string(sbound));
    }
    SingularityReport r;
    r.sbound = sbound;
    if (!sigma) {
        // Left 0: no flag depends on them.
    } else if (J.cols() == 6) {  // fixed size: no allocation at every servo tick
        const Eigen::Matrix<double, 6, 6> J6 = J;
        const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(J6);
        r.sigma_max = svd.singularValues()(0);
        r.sigma_min = svd.singularValues()(5);
    } else {
        const Eigen::JacobiSVD<Matrix6Xd> svd(J);
        const auto& s = svd.singularValues();
        r.sigma_max = s.size() > 0 ? s(0) : 0.0;
        // Fewer than 6 joints: the smallest of the arm's own (J has rank n at most).
        r.sigma_min = s.size() > 0 ? s(std::min<Eigen::Index>(6, J.cols()) - 1) : 0.0;
    }
    if (sigma) {
        r.condition =
            r.sigma_min > 0 ? r.sigma_max / r.sigma_min : std::numeric_limits<double>::infinity();
    }

    if (!named) {
        // Any other arm: σ_min of J with its linear rows over the chain's length L = Σ|o_{i+1} −
        // o_i| (constant: both points are fixed in link i), dimensionless.
        double L = 0;
        for (std::size_t i = 0; i + 1 < o.size(); ++i) L += (o[i + 1] - o[i]).norm();
        Matrix6Xd Js = J;
        if (L > 0) Js.topRows<3>() /= L;
        const Eigen::JacobiSVD<Matrix6Xd> svd(Js);
        const auto& s = svd.singularValues();
        r.sigma_scaled = s.size() > 0 ? s(std::min<Eigen::Index>(6, J.cols()) - 1) : 0.0;
        r.sigma_lock = r.sigma_scaled < sbound;
        return r;
    }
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

bool hasNamedSingularities(const AxisLines& axes) {
    return axes.direction.size() == 6 && sphericalWrist(axes.origin, axes.direction);
}

SingularityReport classifySingularities(const AxisLines& axes, const Matrix6Xd& J, double sbound) {
    return classify(axes.origin, axes.direction, J, sbound, hasNamedSingularities(axes));
}

SingularityReport classifySingularityFlags(const AxisLines& axes, const Matrix6Xd& J,
                                           double sbound) {
    return classify(axes.origin, axes.direction, J, sbound, hasNamedSingularities(axes), false);
}

namespace {

// A 3-row task's measures: the singular values of its rows (the linear ones over the chain's
// length L for the scaled σ). Transposed, n × 3 with at most 64 rows (the chain's bound): fixed
// maximum sizes, no allocation.
SingularityReport classifyRows(const std::vector<Vector3d>& o, const Matrix6Xd& J, double sbound,
                               bool linear) {
    if (!std::isfinite(sbound) || sbound < 0) {
        throw std::invalid_argument("classifySingularities: sbound must be finite and >= 0, got " +
                                    std::to_string(sbound));
    }
    using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 64, 3>;
    const Rows Jt = (linear ? J.topRows<3>() : J.bottomRows<3>()).transpose();
    SingularityReport r;
    r.sbound = sbound;
    const Eigen::Index k = std::min<Eigen::Index>(3, J.cols());
    const Eigen::JacobiSVD<Rows> svd(Jt);
    r.sigma_max = k > 0 ? svd.singularValues()(0) : 0.0;
    r.sigma_min = k > 0 ? svd.singularValues()(k - 1) : 0.0;
    r.condition =
        r.sigma_min > 0 ? r.sigma_max / r.sigma_min : std::numeric_limits<double>::infinity();
    double L = 0;
    for (std::size_t i = 0; i + 1 < o.size(); ++i) L += (o[i + 1] - o[i]).norm();
    r.sigma_scaled = linear && L > 0 ? r.sigma_min / L : r.sigma_min;
    r.sigma_lock = r.sigma_scaled < sbound;
    return r;
}

}  // namespace

SingularityReport computeSingularities(const OpSpaceData& data, double sbound, TaskJacobian task) {
    // The joint axis lines are those the fast path loaded into data.chain (the Pins' M frames),
    // so nothing is read from Simbody or allocated here.
    if (task != TaskJacobian::Pose)
        return classifyRows(data.chain.origin, data.J, sbound, task == TaskJacobian::Position);
    return classify(data.chain.origin, data.chain.axis, data.J, sbound, data.named_singularities);
}

SingularityReport computeSingularityFlags(const OpSpaceData& data, double sbound) {
    return classify(data.chain.origin, data.chain.axis, data.J, sbound, data.named_singularities,
                    false);
}

}  // namespace osclab
