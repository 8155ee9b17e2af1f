// The written-out triangular substitutions (model/Triangular.h) give the doubles of what they
// replace, bit for bit, on seeded random factors: the column-by-column substitutions the
// operational-space terms used before, and Eigen's dynamic-size LLT solve that rk4 and dopri5
// used. And, by another path, that they solve what they say they solve.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstring>
#include <random>

#include "model/Triangular.h"

namespace osclab::testing {
namespace {

template <typename A, typename B>
bool sameDoubles(const A& a, const B& b) {
    return a.size() == b.size() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) ==
               0;
}

// A symmetric positive-definite N×N matrix as a joint-space inertia is one: entries of mixed
// scales, some exact zeros off the diagonal.
template <int N>
Eigen::Matrix<double, N, N> randomInertia(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0), scale(-3.0, 1.0);
    Eigen::Matrix<double, N, N> A;
    for (int i = 0; i < N * N; ++i) A.data()[i] = u(rng) * std::pow(10.0, scale(rng));
    Eigen::Matrix<double, N, N> M = A * A.transpose();
    M.diagonal().array() += 1e-3;
    return M;
}

// The column-by-column loops the operational-space terms ran before (the reference).
template <int N, int C>
void columnForward(const Eigen::Matrix<double, N, N>& L, Eigen::Matrix<double, N, C>& B) {
    for (int c = 0; c < C; ++c) {
        for (int r = 0; r < N; ++r) {
            double x = B(r, c);
            for (int k = 0; k < r; ++k) x -= L(r, k) * B(k, c);
            B(r, c) = x / L(r, r);
        }
    }
}
template <int N, int C>
void columnBackTransposed(const Eigen::Matrix<double, N, N>& L, Eigen::Matrix<double, N, C>& B) {
    for (int c = 0; c < C; ++c) {
        for (int r = N - 1; r >= 0; --r) {
            double x = B(r, c);
            for (int k = r + 1; k < N; ++k) x -= L(k, r) * B(k, c);
            B(r, c) = x / L(r, r);
        }
    }
}

template <int N, int C>
void checkSubstitutions(int trials) {
    std::mt19937 rng(100 * N + C);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int t = 0; t < trials; ++t) {
        const Eigen::Matrix<double, N, N> L =
            Eigen::LLT<Eigen::Matrix<double, N, N>>(randomInertia<N>(rng)).matrixL();
        Eigen::Matrix<double, N, C> B;
        for (int i = 0; i < N * C; ++i) B.data()[i] = t % 5 == 0 && i % 3 == 0 ? 0.0 : u(rng);
        if (t == 1) B = Eigen::Matrix<double, N, C>::Identity();  // Λ's L⁻¹
        Eigen::Matrix<double, N, C> fast = B, reference = B;
        triangular::forwardSubstitute(L, fast);
        columnForward(L, reference);
        ASSERT_TRUE(sameDoubles(fast, reference)) << "forward, N " << N << ", C " << C;
        // Another path: L · (L⁻¹ B) = B.
        ASSERT_LT((L * fast - B).norm(), 1e-9 * (1 + B.norm()) * L.norm() * fast.norm());
        fast = B;
        reference = B;
        triangular::backSubstituteTransposed(L, fast);
        columnBackTransposed(L, reference);
        ASSERT_TRUE(sameDoubles(fast, reference)) << "back, N " << N << ", C " << C;
        ASSERT_LT((L.transpose() * fast - B).norm(),
                  1e-9 * (1 + B.norm()) * L.norm() * fast.norm());
    }
}

TEST(Triangular, RowByRowSubstitutionsAreTheColumnLoopsBitForBit) {
    checkSubstitutions<6, 1>(500);
    checkSubstitutions<6, 2>(500);
    checkSubstitutions<6, 6>(500);
    checkSubstitutions<7, 1>(500);
    checkSubstitutions<7, 2>(500);
    checkSubstitutions<7, 6>(500);
}

// Every size of one panel (1 to 8): the factor of the fixed-size LLT, choleskyFactor's and the
// solve, against Eigen::LLT<Eigen::MatrixXd>.
template <int N>
void checkCholeskySolve(int trials) {
    std::mt19937 rng(7 + N);
    std::uniform_real_distribution<double> u(-50.0, 50.0);
    for (int t = 0; t < trials; ++t) {
        const Eigen::Matrix<double, N, N> M = randomInertia<N>(rng);
        Eigen::Matrix<double, N, 1> b;
        for (int i = 0; i < N; ++i) b[i] = t % 4 == 0 && i % 2 == 1 ? 0.0 : u(rng);
        const Eigen::MatrixXd Md = M;
        const Eigen::VectorXd bd = b;
        const Eigen::LLT<Eigen::MatrixXd> dynamic(Md);
        const Eigen::VectorXd reference = dynamic.solve(bd);
        const Eigen::LLT<Eigen::Matrix<double, N, N>> fixed(M);
        const Eigen::MatrixXd Ld = dynamic.matrixL(), Lf = fixed.matrixL();
        ASSERT_TRUE(sameDoubles(Ld, Lf)) << "factor, N " << N << ", trial " << t;
        Eigen::Matrix<double, N, N> A = M;
        ASSERT_TRUE(triangular::choleskyFactor(A));
        const Eigen::MatrixXd La = A.template triangularView<Eigen::Lower>();
        ASSERT_TRUE(sameDoubles(Ld, La)) << "choleskyFactor, N " << N << ", trial " << t;
        Eigen::Matrix<double, N, 1> x = b;
        triangular::choleskySolve(A, x);
        ASSERT_TRUE(sameDoubles(x, reference)) << "solve, N " << N << ", trial " << t;
        // Another path: M x = b.
        ASSERT_LT((M * x - b).norm(), 1e-8 * M.norm() * x.norm() + 1e-12 * b.norm());
    }
}

// Where M is not positive definite, choleskyFactor stops at the column where Eigen's stops,
// with the same partial factor.
template <int N>
void checkIndefinite(int trials) {
    std::mt19937 rng(31 + N);
    for (int t = 0; t < trials; ++t) {
        Eigen::Matrix<double, N, N> M = randomInertia<N>(rng);
        const int bad = t % N;
        M(bad, bad) = -M(bad, bad) * (t % 3 == 0 ? 1e-9 : 1.0);
        Eigen::Matrix<double, N, N> eigen = M, ours = M;
        const Eigen::Index stop =
            Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(eigen);
        ASSERT_GE(stop, 0);
        ASSERT_FALSE(triangular::choleskyFactor(ours));
        const Eigen::MatrixXd Le = eigen.template triangularView<Eigen::Lower>();
        const Eigen::MatrixXd Lo = ours.template triangularView<Eigen::Lower>();
        ASSERT_TRUE(sameDoubles(Le, Lo)) << "N " << N << ", stop " << stop;
    }
}

TEST(Triangular, CholeskyFactorStopsWhereEigensStops) {
    checkIndefinite<3>(100);
    checkIndefinite<6>(300);
    checkIndefinite<7>(300);
}

TEST(Triangular, CholeskySolveIsEigensDynamicLltSolveBitForBit) {
    checkCholeskySolve<1>(200);
    checkCholeskySolve<2>(500);
    checkCholeskySolve<3>(500);
    checkCholeskySolve<4>(500);
    checkCholeskySolve<5>(500);
    checkCholeskySolve<6>(2000);
    checkCholeskySolve<7>(2000);
    checkCholeskySolve<8>(500);
}

}  // namespace
}  // namespace osclab::testing
