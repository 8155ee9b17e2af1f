#pragma once
// Triangular substitutions for the fixed sizes of the arms osclab knows (6 and 7 joints), written
// out: pure Eigen, no Simbody. Eigen routes small matrix right-hand sides through its blocked
// level-3 solver and small dynamic-size vectors through its general kernels, which cost more than
// the arithmetic here. Each function gives the doubles of the computation it replaces, bit for bit
// (tests/model/test_Triangular.cpp), so that a faster path changes no output:
//   forwardSubstitute, backSubstituteTransposed   a column-by-column substitution
//   choleskyFactor                                Eigen::LLT's factor (below 32×32)
//   choleskySolve                                 Eigen::LLT<Eigen::MatrixXd>::solve
// All four assume what IEEE arithmetic without fused multiply-adds gives (osclab's build: no
// -march, no -ffast-math); the tests say so if a compiler setting breaks it.
#include <Eigen/Core>
#include <cmath>

namespace osclab::triangular {

/// Row-major storage for an N×C right-hand side (a vector stays a column).
template <int N, int C>
using RowsOf = Eigen::Matrix<double, N, C, C == 1 ? Eigen::ColMajor : Eigen::RowMajor>;

/// B ← L⁻¹ B for a lower-triangular L (its upper part is not read). Row by row, every column at
/// once: entry (r, c) is B(r, c), less L(r, k)·B(k, c) for k = 0 … r−1 in order, over L(r, r): the
/// operations of a column-by-column substitution in its order, with the columns side by side in
/// the vector registers.
template <int N, int C>
void forwardSubstitute(const Eigen::Matrix<double, N, N>& L, Eigen::Matrix<double, N, C>& B) {
    RowsOf<N, C> R = B;
    for (int r = 0; r < N; ++r) {
        for (int k = 0; k < r; ++k) R.row(r) -= L(r, k) * R.row(k);
        R.row(r) /= L(r, r);
    }
    B = R;
}

/// B ← L⁻ᵀ B for a lower-triangular L, the same way from the last row: entry (r, c) is B(r, c),
/// less L(k, r)·B(k, c) for k = r+1 … N−1 in order, over L(r, r).
template <int N, int C>
void backSubstituteTransposed(const Eigen::Matrix<double, N, N>& L,
                              Eigen::Matrix<double, N, C>& B) {
    RowsOf<N, C> R = B;
    for (int r = N - 1; r >= 0; --r) {
        for (int k = r + 1; k < N; ++k) R.row(r) -= L(k, r) * R.row(k);
        R.row(r) /= L(r, r);
    }
    B = R;
}

namespace detail {

// Σ a_j b_j over j < k as Eigen 3.4's vectorized reduction of a contiguous dynamic-size segment
// sums it with two-double packets (Redux.h, LinearVectorizedTraversal, alignment start 0): the
// pairs in two accumulators four terms at a time, the accumulators added, a last pair added, the
// two lanes added, then the odd term.
inline double pairwiseDot(const double* a, const double* b, int k) {
    if (k < 2) return a[0] * b[0];
    const int aligned = k / 2 * 2, aligned4 = k / 4 * 4;
    double r0 = a[0] * b[0], r1 = a[1] * b[1];
    if (aligned > 2) {
        double s0 = a[2] * b[2], s1 = a[3] * b[3];
        for (int j = 4; j < aligned4; j += 4) {
            r0 = r0 + a[j] * b[j];
            r1 = r1 + a[j + 1] * b[j + 1];
            s0 = s0 + a[j + 2] * b[j + 2];
            s1 = s1 + a[j + 3] * b[j + 3];
        }
        r0 = r0 + s0;
        r1 = r1 + s1;
        if (aligned > aligned4) {
            r0 = r0 + a[aligned4] * b[aligned4];
            r1 = r1 + a[aligned4 + 1] * b[aligned4 + 1];
        }
    }
    double sum = r0 + r1;
    for (int j = aligned; j < k; ++j) sum = sum + a[j] * b[j];
    return sum;
}

}  // namespace detail

/// M = L Lᵀ in place: L into the lower triangle of A, which holds M (its upper part is not read
/// or written). The doubles of Eigen::LLT's factorization (llt_inplace::unblocked, which it runs
/// below 32×32), column by column: the diagonal less its row's squares summed in order, its
/// square root, then the column below less each row's products with that row summed in order,
/// over the diagonal. Stops where Eigen's stops, returning false, at a diagonal ≤ 0.
template <int N>
bool choleskyFactor(Eigen::Matrix<double, N, N>& A) {
    for (int k = 0; k < N; ++k) {
        double x = A(k, k);
        if (k > 0) {
            double squares = A(k, 0) * A(k, 0);
            for (int j = 1; j < k; ++j) squares = squares + A(k, j) * A(k, j);
            x -= squares;
        }
        if (x <= 0.0) return false;
        A(k, k) = x = std::sqrt(x);
        if (k > 0) {
            for (int r = k + 1; r < N; ++r) {
                double products = A(r, 0) * A(k, 0);
                for (int j = 1; j < k; ++j) products = products + A(r, j) * A(k, j);
                A(r, k) -= products;
            }
        }
        for (int r = k + 1; r < N; ++r) A(r, k) /= x;
    }
    return true;
}

/// x ← (L Lᵀ)⁻¹ x for the Cholesky factor L in the lower triangle of LLT (choleskyFactor's, or
/// an Eigen::LLT's matrixLLT(); the upper part is not read), N ≤ 8: the doubles of
/// Eigen::LLT<Eigen::MatrixXd>:: solve. Its two substitutions, each in one panel (8 wide) of
/// triangular_solve_vector: L y = x column by column (a zero entry skipped), then Lᵀ x = y row by
/// row from the last, each row's sum taken as detail::pairwiseDot takes it (a zero entry not
/// divided).
template <int N>
void choleskySolve(const Eigen::Matrix<double, N, N>& LLT, Eigen::Matrix<double, N, 1>& x) {
    static_assert(N <= 8, "one panel of Eigen's triangular_solve_vector");
    for (int i = 0; i < N; ++i) {
        if (x[i] != 0.0) {
            x[i] /= LLT(i, i);
            for (int r = i + 1; r < N; ++r) x[r] -= x[i] * LLT(r, i);
        }
    }
    for (int i = N - 1; i >= 0; --i) {
        const int k = N - 1 - i;
        if (k > 0) x[i] -= detail::pairwiseDot(&LLT(i + 1, i), &x[i + 1], k);
        if (x[i] != 0.0) x[i] /= LLT(i, i);
    }
}

}  // namespace osclab::triangular
