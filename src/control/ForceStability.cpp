#include "control/ForceStability.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <unsupported/Eigen/MatrixFunctions>

namespace osclab {

double sampledSpectralRadius(const ForceLoop& l, double T, int delay) {
    // Φ and Γ from one exponential of the augmented [A B; 0 0] T.
    Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();
    aug(0, 1) = 1.0;
    aug(1, 0) = -l.k_e / l.m;
    aug(1, 1) = -l.c_e / l.m;
    aug(1, 2) = 1.0 / l.m;
    const Eigen::Matrix3d E = (aug * T).exp();
    const Eigen::Matrix2d Phi = E.topLeftCorner<2, 2>();
    const Eigen::Vector2d Gam = E.topRightCorner<2, 1>();
    // z = [x, v, I_{k−1}, u_{k−1} … u_{k−N}]: I_k = I_{k−1} − T f_k, f_k = k_e x + c_e v, the
    // command u_k from them, the one applied u_{k−N}.
    const int N = std::max(delay, 0), n = 3 + N;
    Eigen::RowVectorXd f = Eigen::RowVectorXd::Zero(n), I = Eigen::RowVectorXd::Zero(n);
    f(0) = l.k_e;
    f(1) = l.c_e;
    I(2) = 1.0;
    I -= T * f;
    Eigen::RowVectorXd u = -l.kfp * f + l.kfi * I;
    u(1) -= l.kvf;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
    M.topLeftCorner<2, 2>() = Phi;
    if (N == 0) {
        M.topRows<2>() += Gam * u;
    } else {
        M.block(0, n - 1, 2, 1) = Gam;  // u_{k−N}
        M.row(3) = u;                   // u_k, the next tick's u_{k−1}
        for (int j = 1; j < N; ++j) M(3 + j, 2 + j) = 1.0;
    }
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
