#include "peers/OpSpaceSet.h"

#include <cmath>

namespace osclab::peers {

namespace {

template <typename A, typename B>
double rel(const A& a, const B& b, double floor) {
    const double scale = std::max(floor, a.cwiseAbs().maxCoeff());
    return (a - b).cwiseAbs().maxCoeff() / scale;
}

}  // namespace

double relativeDifference(const OpSpaceSet& a, const OpSpaceSet& b, std::string* which,
                          double floor) {
    double worst = 0;
    auto check = [&](const char* name, double d) {
        if (!(d <= worst)) {  // NaN counts as worst
            worst = std::isnan(d) ? INFINITY : d;
            if (which) *which = name;
        }
    };
    check("p_WT", rel(a.p_WT, b.p_WT, floor));
    check("R_WT", rel(a.R_WT, b.R_WT, floor));
    check("J", rel(a.J, b.J, floor));
    check("Jdot_qdot", rel(a.Jdot_qdot, b.Jdot_qdot, floor));
    check("M", rel(a.M, b.M, floor));
    check("b", rel(a.b, b.b, floor));
    check("G", rel(a.G, b.G, floor));
    check("Lambda", rel(a.Lambda, b.Lambda, floor));
    check("mu", rel(a.mu, b.mu, floor));
    check("p", rel(a.p, b.p, floor));
    return worst;
}

Eigen::Matrix4d dhTransform(DhConvention c, const DhRow& r, double q) {
    const double th = q + r.theta_offset;
    const double ct = std::cos(th), st = std::sin(th), ca = std::cos(r.alpha),
                 sa = std::sin(r.alpha);
    Eigen::Matrix4d T;
    if (c == DhConvention::Modified) {         // RotX(α) TransX(a) RotZ(θ) TransZ(d)
        T << ct, -st, 0, r.a,                  //
            st * ca, ct * ca, -sa, -sa * r.d,  //
            st * sa, ct * sa, ca, ca * r.d,    //
            0, 0, 0, 1;
    } else {                                   // RotZ(θ) TransZ(d) TransX(a) RotX(α)
        T << ct, -st * ca, st * sa, r.a * ct,  //
            st, ct * ca, -ct * sa, r.a * st,   //
            0, sa, ca, r.d,                    //
            0, 0, 0, 1;
    }
    return T;
}

}  // namespace osclab::peers
