// Covariance of the batch adjustment from the normal matrix N = J^T J of the
// whitened residuals (a-priori variance factor 1), with a rank check.
//
// Why not ceres::Covariance: the problems hold thousands of knot attitudes
// (3 tangent parameters each) of which only a few hundred parameters are
// wanted (static attitudes, biases, calibration, stations). With N
// Jacobi-scaled to unit diagonal and partitioned into the selected
// parameters s and the knots k, the covariance of s is the inverse of the
// Schur complement
//   N_red = N_ss - sum_g N_sg N_gg^-1 N_gs,
// and the knots of different sets (groups g) share no residual, so each
// N_gg (a chain: banded) is factorised on its own (sparse LDL^T) and solved
// only for the few selected columns it touches: linear in the number of
// sets and samples. N_red (m x m) has the same structure one level up: the
// selected parameters of a set (static attitudes, bias) couple with other
// sets only through the few campaign parameters (calibration, stations),
// so each set's block is eliminated on its own too and only the campaign
// block is inverted whole (covariance.cc); the dense m x m covariance is
// then filled in O(m^2 c) rather than inverted in O(m^3). The blocks are
// inverted by their eigen-decompositions; an eigenvalue below
// `rank_tolerance` (or an LDL^T pivot of a knot chain below it) is a null
// direction of N, and the parameter with the largest share in that
// eigenvector is reported by name instead of returning a meaningless value.
#ifndef AZT_ESTIMATOR_BATCH_COVARIANCE_H_
#define AZT_ESTIMATOR_BATCH_COVARIANCE_H_

#include <ceres/problem.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

namespace azt {
namespace batch {

struct ParameterBlockInfo {
  double* values = nullptr;
  int tangent_size = 0;
  std::string name;
  bool selected = false;  // its covariance is wanted
  // Blocks of different groups share no residual (the knots and the
  // per-set parameters of one set), which lets them be eliminated group by
  // group. Non-selected blocks need a group >= 0; selected ones with
  // group -1 are the campaign parameters that couple the groups.
  int group = -1;
};

class NormalMatrixCovariance {
 public:
  // Evaluates the Jacobian of `residual_blocks` (in that row order; loss
  // functions off) w.r.t. `blocks` (the problem's variable blocks, in that
  // column order), factorises N and computes the covariance of the selected
  // blocks. Returns false and names the undetermined parameter in *error on
  // rank deficiency.
  bool Compute(ceres::Problem* problem,
               const std::vector<ParameterBlockInfo>& blocks,
               const std::vector<ceres::ResidualBlockId>& residual_blocks,
               double rank_tolerance, std::string* error, int* deficient_block);

  // Threads of the Jacobian evaluation in Compute (Ceres; each residual
  // block is evaluated alone, so the Jacobian does not depend on them).
  void set_num_threads(int num_threads) { num_threads_ = num_threads; }

  // Covariance among the selected blocks' tangent parameters, in the order
  // of `blocks` (selected only).
  const Eigen::MatrixXd& selected_covariance() const { return cov_; }
  // Offset of block i in selected_covariance(), -1 when not selected.
  int SelectedOffset(int block) const { return selected_offset_[block]; }
  // Takes one observation out of the normal matrix: with q = Q a for its
  // whitened Jacobian row a (selected parameters only) and r = 1 - a^T q,
  // Q' = Q + q q^T / r (Sherman-Morrison).
  void RemoveObservation(const Eigen::VectorXd& q, double r) {
    cov_.noalias() += q * q.transpose() / r;
  }
  // Whitened residuals and Jacobian at the solution.
  const std::vector<double>& residuals() const { return residuals_; }
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& jacobian() const {
    return jacobian_;
  }
  // Block and offset inside the block of each Jacobian column.
  int ColumnBlock(int col) const { return column_block_[col]; }
  int ColumnOffsetInBlock(int col) const { return column_offset_[col]; }

 private:
  // Fills residuals_, jacobian_ and the column maps; the columns of the
  // selected blocks in *selected_cols. False when Ceres cannot evaluate.
  bool EvaluateJacobian(
      ceres::Problem* problem, const std::vector<ParameterBlockInfo>& blocks,
      const std::vector<ceres::ResidualBlockId>& residual_blocks,
      std::vector<int>* selected_cols);

  Eigen::MatrixXd cov_;
  std::vector<int> selected_offset_;
  std::vector<double> residuals_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> jacobian_;
  std::vector<int> column_block_, column_offset_;
  int num_threads_ = 1;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_COVARIANCE_H_
