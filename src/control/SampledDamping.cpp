#include "control/SampledDamping.h"

#include <Eigen/Eigenvalues>

namespace osclab {

SampledDamping sampledDamping(const Eigen::MatrixXd& M, const Eigen::MatrixXd& D1, double kv,
                              double period) {
    // D1 v = λ M v: the eigenvalues of M⁻¹ D1, with M-orthonormal eigenvectors.
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(D1, M);
    SampledDamping s;
    const Eigen::Index top = eig.eigenvalues().size() - 1;  // ascending
    const double lambda = eig.eigenvalues()[top];
    if (!(lambda > 0)) return s;
    s.ratio = 0.5 * period * kv * lambda;
    s.kv_max = 2.0 / (period * lambda);
    eig.eigenvectors().col(top).cwiseAbs().maxCoeff(&s.joint);
    return s;
}

}  // namespace osclab
