#include "model/SerialChainDynamics.h"

#include <Eigen/Geometry>

#include "model/Flatten.h"

namespace osclab {

using Eigen::Matrix3d;
using Eigen::Vector3d;

SerialChainDynamics::SerialChainDynamics(int dof, int bodies)
    : axis(dof, Vector3d::UnitZ()),
      origin(dof, Vector3d::Zero()),
      body(bodies),
      prismatic(dof, 0),
      moment_(dof, Vector3d::Zero()),
      body_inertia_(bodies),
      composite_(dof),
      force_n_(dof),
      force_f_(dof),
      w_(dof),
      v_(dof),
      aw_(dof),
      av_(dof) {}

OSCLAB_FLATTEN void SerialChainDynamics::updateInertias() {
    // I_O = I_c + m(|c|²1 − c cᵀ), h = m c.
    for (std::size_t k = 0; k < body.size(); ++k) {
        const ChainBody& b = body[k];
        Spatial& s = body_inertia_[k];
        const Vector3d& c = b.com_W;
        s.m = b.mass;
        s.h = b.mass * c;
        s.I_O = b.inertia_com_W;
        s.I_O.diagonal().array() += b.mass * c.squaredNorm();
        s.I_O.noalias() -= b.mass * c * c.transpose();
    }
    const int n = static_cast<int>(axis.size());
    for (int i = 0; i < n; ++i) {
        composite_[i].I_O.setZero();
        composite_[i].h.setZero();
        composite_[i].m = 0.0;
    }
    for (std::size_t k = 0; k < body.size(); ++k) {
        Spatial& c = composite_[body[k].joint];
        c.I_O += body_inertia_[k].I_O;
        c.h += body_inertia_[k].h;
        c.m += body_inertia_[k].m;
    }
    for (int i = n - 2; i >= 0; --i) {
        composite_[i].I_O += composite_[i + 1].I_O;
        composite_[i].h += composite_[i + 1].h;
        composite_[i].m += composite_[i + 1].m;
    }
}

OSCLAB_FLATTEN void SerialChainDynamics::computeMassMatrix(Eigen::MatrixXd& M) const {
    const int n = static_cast<int>(axis.size());
    for (int j = 0; j < n; ++j) {
        // Force of composite j moving along S_j: (I_O ω + h × v, m v − h × ω).
        const Spatial& c = composite_[j];
        Vector3d w, v;
        motion(j, w, v);
        const Vector3d n_O = c.I_O * w + c.h.cross(v);
        const Vector3d f = c.m * v - c.h.cross(w);
        for (int i = 0; i <= j; ++i) {
            const double Mij = project(i, n_O, f);
            M(i, j) = Mij;
            M(j, i) = Mij;
        }
    }
}

void SerialChainDynamics::computeGravity(const Vector3d& g, Eigen::VectorXd& G) const {
    const int n = static_cast<int>(axis.size());
    for (int i = 0; i < n; ++i) {
        const Spatial& c = composite_[i];
        G[i] =
            prismatic[i] ? -c.m * axis[i].dot(g) : -axis[i].dot((c.h - c.m * origin[i]).cross(g));
    }
}

OSCLAB_FLATTEN void SerialChainDynamics::computeVelocityProducts(const Eigen::VectorXd& dq) {
    const int n = static_cast<int>(axis.size());
    Vector3d w = Vector3d::Zero(), v = Vector3d::Zero();
    Vector3d aw = Vector3d::Zero(), av = Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
        Vector3d sw, sv;
        motion(i, sw, sv);
        w += sw * dq[i];
        v += sv * dq[i];
        // Ṡ q̇ = (V ×m S) q̇, (ω, v) ×m (ω', v') = (ω × ω', ω × v' + v × ω')
        aw += w.cross(sw) * dq[i];
        av += (w.cross(sv) + v.cross(sw)) * dq[i];
        w_[i] = w;
        v_[i] = v;
        aw_[i] = aw;
        av_[i] = av;
    }
}

OSCLAB_FLATTEN void SerialChainDynamics::computeBias(Eigen::VectorXd& b) {
    const int n = static_cast<int>(axis.size());
    std::size_t k = 0;
    for (int i = 0; i < n; ++i) {
        const Vector3d &w = w_[i], &v = v_[i], &aw = aw_[i], &av = av_[i];
        force_n_[i].setZero();
        force_f_[i].setZero();
        for (; k < body.size() && body[k].joint == i; ++k) {
            const Spatial& I = body_inertia_[k];
            // I·X = (I_O ω + h × v, m v − h × ω)
            const Vector3d Ia_n = I.I_O * aw + I.h.cross(av);
            const Vector3d Ia_f = I.m * av - I.h.cross(aw);
            const Vector3d Iv_n = I.I_O * w + I.h.cross(v);
            const Vector3d Iv_f = I.m * v - I.h.cross(w);
            // V ×f (n, f) = (ω × n + v × f, ω × f)
            force_n_[i] += Ia_n + w.cross(Iv_n) + v.cross(Iv_f);
            force_f_[i] += Ia_f + w.cross(Iv_f);
        }
    }
    // Backward: each joint carries the forces of everything outboard.
    Vector3d f_n = Vector3d::Zero(), f_f = Vector3d::Zero();
    for (int i = n - 1; i >= 0; --i) {
        f_n += force_n_[i];
        f_f += force_f_[i];
        b[i] = project(i, f_n, f_f);
    }
}

Eigen::Matrix<double, 6, 1> SerialChainDynamics::tipBiasAcceleration(const Vector3d& p_W) const {
    const int last = static_cast<int>(axis.size()) - 1;
    const Vector3d &w = w_[last], &v = v_[last], &aw = aw_[last], &av = av_[last];
    Eigen::Matrix<double, 6, 1> out;
    out.head<3>() = av + aw.cross(p_W) + w.cross(v + w.cross(p_W));
    out.tail<3>() = aw;
    return out;
}

}  // namespace osclab
