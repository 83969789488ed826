// Matrix permanents for data association: exact (Ryser's formula in Gray-code order) and the
// association marginals they give, with a K-best (Murty) truncation for blocks too large.
#pragma once

#include <Eigen/Core>
#include <string>

namespace rendezvous::association {

/// Largest number of columns Permanent and AssociationMarginals accept (2^30 subsets).
inline constexpr int kMaxPermanentColumns = 30;

/// per(A) of an n x m matrix with n <= m: the sum over all one-to-one maps pi of rows to
/// columns of prod_i A(i, pi(i)) (Bowman et al. ICRA 2017, footnote 2). Ryser's inclusion-
/// exclusion formula, generalised to rectangular matrices,
///   per(A) = sum_{S subset of columns, |S| <= n} (-1)^(n-|S|) C(m-|S|, n-|S|) prod_i sum_{j in S}
///   A(i, j),
/// visiting the subsets in Gray-code order so each row sum changes by one entry: O(2^m n).
/// per of a 0 x m matrix is 1. Throws ValueError for n > m, m > kMaxPermanentColumns or a
/// non-finite entry.
double Permanent(const Eigen::MatrixXd& a);

/// per([A | diag(c)]) for an n x L matrix A and an n-vector c: every row is matched either to
/// one column of A (one-to-one) or to its own private column (new landmark or clutter) with
/// likelihood c(i). The same Ryser sum, with the 2^n subsets of the private columns summed in
/// closed form for each subset of A's columns (a polynomial in the number of private columns
/// taken, O(n^2)): O(2^L n^2) instead of O(2^(L+n) n). Throws ValueError for mismatched sizes,
/// L > kMaxPermanentColumns or a non-finite entry.
double PermanentWithPrivateColumns(const Eigen::MatrixXd& a, const Eigen::VectorXd& c);

/// Marginals of the associations of n detections (rows) to L landmarks (columns of `a`) or to
/// their own new/clutter column (`c`), each association D having probability proportional to
/// prod_k A(k, D(k)): an n x (L + 1) matrix whose entry (k, j) for j < L is
///   w_kj = A(k, j) per(M without row k and column j) / per(M),   M = [A | diag(c)],
/// and whose last column is the probability that detection k is new or clutter (the weights of
/// Bowman et al. Eq. 5-6 for one keyframe with a uniform association prior). Every row sums to
/// 1. Rows are rescaled to a largest entry of 1 first (the ratios do not change, and Ryser's
/// alternating sum cancels less). Throws ValueError as PermanentWithPrivateColumns, and when
/// some c(k) <= 0 (every detection must be allowed to be new).
Eigen::MatrixXd AssociationMarginals(const Eigen::MatrixXd& a, const Eigen::VectorXd& c);

/// The same marginals from the K most likely associations only (Murty, "An algorithm for
/// ranking all the assignments in order of increasing cost", Operations Research 1968, each
/// subproblem solved by SolveAssignment): w_kj = sum over the K best D with D(k) = j of p(D),
/// normalised over the K. A lower truncation of the exact sums, exact when K covers every
/// association of non-zero probability; for blocks too large for the exact 2^L sum.
/// `num_found` receives how many associations were summed. Takes any number of columns (a
/// block of a real scene can have more than kMaxPermanentColumns landmarks); throws as
/// AssociationMarginals otherwise, and for k < 1.
Eigen::MatrixXd KBestAssociationMarginals(const Eigen::MatrixXd& a, const Eigen::VectorXd& c, int k,
                                          int* num_found = nullptr);

}  // namespace rendezvous::association
