// Lab 4, the reference solution written as a student writes it: in the kit's names, through
// the starter kit (osclab lab4 init). For instructors: `osclab check lab4` passes every item on
// it (tests/lab4/test_lab4_check.py), and its mutants fail the items they should.
#include <osclab/lab4/Kit.h>

#include <algorithm>
#include <cmath>

namespace {

// ---- shared by the controllers ----

// F = -kp E+(x - x_d) - kv (v - v_d): the handout's PD law in operational space.
PrVector pdForce(const PrVector& xd, const PrVector& vd) {
    return -g_kp * (g_Einverse * (g_x - xd)) - g_kv * (g_dx - vd);
}

// Velocity saturation: dx_d = -(kp/kv) E+(x - x_d), its linear part scaled to vmax and its
// angular part to wmax; F = -kv (v - dx_d).
PrVector saturatedForce(const PrVector& goal) {
    PrVector vd = -(g_kp / g_kv) * (g_Einverse * (g_x - goal));
    const double v = vd.head(3).norm(), w = vd.tail(3).norm();
    if (v > g_dxmax) vd.head(3) *= g_dxmax / v;
    if (w > g_wmax) vd.tail(3) *= g_wmax / w;
    g_xd = goal;
    g_dxd = vd;
    return -g_kv * (g_dx - vd);
}

// Quaternion products, (w, x, y, z).
Eigen::Vector4d qmul(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
    Eigen::Vector4d r;
    r[0] = a[0] * b[0] - a.tail<3>().dot(b.tail<3>());
    r.tail<3>() = a[0] * b.tail<3>() + b[0] * a.tail<3>() + a.tail<3>().cross(b.tail<3>());
    return r;
}
Eigen::Vector4d conj(const Eigen::Vector4d& q) {
    return Eigen::Vector4d(q[0], -q[1], -q[2], -q[3]);
}

// The cubic spline from x0 to xf with zero end velocities: s(tau) = 3 tau^2 - 2 tau^3.
struct Spline {
    PrVector x0, xf;
    double t0 = 0, T = 0;
    // slerp: the axis u and the angle phi of q_if = conj(q_i) q_f
    Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
    double phi = 0;

    void plan(const PrVector& from, const PrVector& to) {
        x0 = from;
        xf = to;
        t0 = g_time;
        if (g_quaternion) {
            Eigen::Vector4d qi = x0.tail(4).normalized(), qf = xf.tail(4).normalized();
            if (qf.dot(qi) < 0) qf = -qf;  // the short way around
            xf.tail(4) = qf;
            const Eigen::Vector4d qif = qmul(conj(qi), qf);
            const double s = qif.tail<3>().norm();
            phi = 2 * std::atan2(s, qif[0]);
            if (s > 1e-12) u = qif.tail<3>() / s;
        }
        const double dp = (xf.head(3) - x0.head(3)).norm();
        const double dtheta = (g_Einverse * (xf - x0)).tail(3).norm();
        T = std::max({1.5 * dp / g_dxmax, std::sqrt(6 * dp / g_ddxmax), 1.5 * dtheta / g_wmax});
    }
    // x_d and v_d = E+ dx_d at g_time
    void evaluate(PrVector& xd, PrVector& vd) const {
        const double tau = T > 0 ? std::clamp((g_time - t0) / T, 0.0, 1.0) : 1.0;
        const double s = 3 * tau * tau - 2 * tau * tau * tau;
        const double ds = T > 0 ? 6 * tau * (1 - tau) / T : 0.0;
        xd = x0 + s * (xf - x0);
        PrVector dxd = ds * (xf - x0);
        if (g_quaternion) {
            const Eigen::Vector4d qi = x0.tail(4).normalized();
            const double a = s * phi;
            Eigen::Vector4d qn(std::cos(a / 2), 0, 0, 0), dqn(-std::sin(a / 2) / 2, 0, 0, 0);
            qn.tail<3>() = u * std::sin(a / 2);
            dqn.tail<3>() = u * std::cos(a / 2) / 2;
            xd.tail(4) = qmul(qi, qn);
            dxd.tail(4) = qmul(qi, dqn) * (phi * ds);
        }
        vd = osclab::lab4::Einverse(xd) * dxd;
    }
};

Spline g_spline;

void trackForce(PrVector& F) {
    PrVector xd, vd;
    g_spline.evaluate(xd, vd);
    g_xd = xd;
    g_dxd = vd;
    F = pdForce(xd, vd);
}

PrVector g_hold;  // the pose a hold keeps

// The non-dynamic law: Gamma = J^T F + G.
void nondynamic(const PrVector& force) { g_tau = g_J.transpose() * force + g_G; }

}  // namespace

// Gamma = J^T (Lambda F + mu + p); near a singularity Gamma = J^T F + G.
void OpDynamics(const PrVector& force) {
    if (g_singularities != 0)
        g_tau = g_J.transpose() * force + g_G;
    else
        g_tau = g_J.transpose() * (g_Lambda * force + g_mu + g_p);
}

void initNholdControl() { g_hold = g_x; }
void nholdControl() {
    g_xd = g_hold;
    nondynamic(pdForce(g_hold, PrVector::Zero(6)));
}

void initNgotoControl() { g_xd = g_goal; }
void ngotoControl() { nondynamic(saturatedForce(g_goal)); }

void initNtrackControl() { g_spline.plan(g_x, g_goal); }
void ntrackControl() {
    PrVector F;
    trackForce(F);
    nondynamic(F);
}

void initHoldControl() { g_hold = g_x; }
void holdControl() {
    g_xd = g_hold;
    OpDynamics(pdForce(g_hold, PrVector::Zero(6)));
}

void initGotoControl() { g_xd = g_goal; }
void gotoControl() { OpDynamics(saturatedForce(g_goal)); }

void initTrackControl() { g_spline.plan(g_x, g_goal); }
void trackControl() {
    PrVector F;
    trackForce(F);
    OpDynamics(F);
}

OSCLAB_LAB4_KIT()
