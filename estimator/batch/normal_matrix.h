#ifndef AZT_ESTIMATOR_BATCH_NORMAL_MATRIX_H_
#define AZT_ESTIMATOR_BATCH_NORMAL_MATRIX_H_

// The Jacobian at the solution and its normal matrix N = J^T J, for
// NormalMatrixCovariance (estimator/batch/covariance.cc). Internal: in a
// header of its own so that the tests can hold both against Eigen's
// general sparse operations, which give the same bits.

#include <ceres/crs_matrix.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace azt {
namespace batch {
namespace detail {

// J from Ceres' compressed rows, entry for entry (explicit zeros kept),
// each row's columns in increasing order: what
// SparseMatrix::setFromTriplets makes of the same entries, without the
// triplets.
void JacobianFromCrs(const ceres::CRSMatrix& crs,
                     Eigen::SparseMatrix<double, Eigen::RowMajor>* J);

// N = J^T J, column-major with each column's rows in increasing order, and
// every entry summed as Eigen's sparse product sums it:
//   N(i, j) = J(k1, i) J(k1, j) + J(k2, i) J(k2, j) + ...,  k1 < k2 < ...
// over the rows k where both J(k, i) and J(k, j) are stored (explicit zeros
// included), left to right. So `N` is bit for bit
// `SparseMatrix<double>(J).transpose() * SparseMatrix<double>(J)`, in one
// pass over J's rows per column of N instead of two copies of J and two of
// N.
void NormalMatrix(const Eigen::SparseMatrix<double, Eigen::RowMajor>& J,
                  Eigen::SparseMatrix<double>* N);

// N(i, j) <- (scale(i) N(i, j)) scale(j) in place: the bits of
// `scale.asDiagonal() * N * scale.asDiagonal()`.
void ScaleRowsAndColumns(const Eigen::VectorXd& scale,
                         Eigen::SparseMatrix<double>* N);

}  // namespace detail
}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_NORMAL_MATRIX_H_
