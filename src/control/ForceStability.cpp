#include "control/ForceStability.h"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

namespace osclab {

double sampledSpectralRadius(const ForceLoop& l, double T) {
    // Φ and Γ from one exponential of the augmented [A B; 0 0] T.
    Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();
    aug(0, 1) = 1.0;
    aug(1, 0) = -l.k_e / l.m;
    aug(1, 1) = -l.c_e / l.m;
    aug(1, 2) = 1.0 / l.m;
    const Eigen::Matrix3d E = (aug * T).exp();
    const Eigen::Matrix2d Phi = E.topLeftCorner<2, 2>();
    const Eigen::Vector2d Gam = E.topRightCorner<2, 1>();
    // z = [x, v, I_{k−1}]: I_k = I_{k−1} − T f_k, f_k = k_e x + c_e v.
    const Eigen::RowVector3d f(l.k_e, l.c_e, 0.0);
    const Eigen::RowVector3d I = Eigen::RowVector3d(0, 0, 1) - T * f;
    const Eigen::RowVector3d u = -l.kfp * f + l.kfi * I - Eigen::RowVector3d(0, l.kvf, 0);
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    M.topLeftCorner<2, 2>() = Phi;
    M.topRows<2>() += Gam * u;
    M.row(2) = I;
    return M.eigenvalues().cwiseAbs().maxCoeff();
}

double continuousAbscissa(const ForceLoop& l) {
    // The companion matrix of s³ + a s² + b s + c.
    const double a = (l.kvf + l.c_e * (1 + l.kfp)) / l.m;
    const double b = (l.k_e * (1 + l.kfp) + l.kfi * l.c_e) / l.m;
    const double c = l.kfi * l.k_e / l.m;
    Eigen::Matrix3d C;
    C << -a, -b, -c, 1, 0, 0, 0, 1, 0;
    return C.eigenvalues().real().maxCoeff();
}

}  // namespace osclab
