#include "estimator/batch/covariance.h"

#include <ceres/crs_matrix.h>
#include <glog/logging.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <sstream>

namespace azt {
namespace batch {

bool NormalMatrixCovariance::Compute(
    ceres::Problem* problem, const std::vector<ParameterBlockInfo>& blocks,
    const std::vector<ceres::ResidualBlockId>& residual_blocks,
    double rank_tolerance, std::string* error, int* deficient_block) {
  ceres::Problem::EvaluateOptions eval;
  for (const auto& b : blocks) eval.parameter_blocks.push_back(b.values);
  eval.residual_blocks = residual_blocks;
  eval.apply_loss_function = false;
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem->Evaluate(eval, &cost, &residuals_, nullptr, &crs)) {
    *error = "the adjustment cannot be evaluated at its solution";
    return false;
  }
  const int n = crs.num_cols;
  column_block_.assign(n, -1);
  column_offset_.assign(n, 0);
  selected_offset_.assign(blocks.size(), -1);
  std::vector<int> selected_cols;
  int col = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i].selected)
      selected_offset_[i] = static_cast<int>(selected_cols.size());
    for (int k = 0; k < blocks[i].tangent_size; ++k, ++col) {
      column_block_[col] = static_cast<int>(i);
      column_offset_[col] = k;
      if (blocks[i].selected) selected_cols.push_back(col);
    }
  }
  CHECK_EQ(col, n);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(crs.values.size());
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      trip.emplace_back(r, crs.cols[k], crs.values[k]);
    }
  }
  jacobian_.resize(crs.num_rows, n);
  jacobian_.setFromTriplets(trip.begin(), trip.end());

  const Eigen::SparseMatrix<double> J(jacobian_);
  Eigen::SparseMatrix<double> N = (J.transpose() * J).pruned();
  Eigen::VectorXd scale(n);
  for (int i = 0; i < n; ++i) {
    const double d = N.coeff(i, i);
    if (!(d > 0.0)) {
      *deficient_block = column_block_[i];
      std::ostringstream s;
      s << "no observation depends on " << blocks[column_block_[i]].name;
      *error = s.str();
      return false;
    }
    scale(i) = 1.0 / std::sqrt(d);
  }
  N = scale.asDiagonal() * N * scale.asDiagonal();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  if (ldlt.info() != Eigen::Success) {
    *error = "the normal matrix cannot be factorised";
    *deficient_block = -1;
    return false;
  }
  // vectorD() is in the permuted order: permuted row indices(i) is row i.
  const Eigen::VectorXd& D = ldlt.vectorD();
  const auto& perm = ldlt.permutationP().indices();
  for (int i = 0; i < n; ++i) {
    if (!(D(perm(i)) > rank_tolerance)) {
      *deficient_block = column_block_[i];
      std::ostringstream s;
      s << "the data cannot determine " << blocks[column_block_[i]].name
        << " (rank-deficient normal matrix, scaled pivot " << D(perm(i)) << ")";
      *error = s.str();
      return false;
    }
  }
  const int m = static_cast<int>(selected_cols.size());
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, m);
  for (int j = 0; j < m; ++j) E(selected_cols[j], j) = scale(selected_cols[j]);
  const Eigen::MatrixXd X = ldlt.solve(E);
  cov_.resize(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      cov_(i, j) = scale(selected_cols[i]) * X(selected_cols[i], j);
    }
  }
  cov_ = 0.5 * (cov_ + cov_.transpose()).eval();
  return true;
}

}  // namespace batch
}  // namespace azt
