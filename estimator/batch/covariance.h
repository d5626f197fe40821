// Covariance of the batch adjustment from the normal matrix N = J^T J of the
// whitened residuals (a-priori variance factor 1), with a rank check.
//
// Why not ceres::Covariance: the problems hold thousands of knot attitudes
// (3 tangent parameters each) of which only a few hundred parameters are
// wanted (static attitudes, biases, calibration, stations). N is sparse
// (a chain of knots plus a few dense bias/scale columns), so a sparse
// LDL^T of the Jacobi-scaled normal matrix (Eigen SimplicialLDLT, AMD
// ordering) followed by solves for the selected unit vectors gives exactly
// the wanted blocks of N^-1 at O(nnz(L)) per column. The LDL^T pivots also
// reveal rank deficiency: after scaling to unit diagonal, a pivot below
// `rank_tolerance` marks a parameter the data cannot determine (a null
// direction of N), which the caller reports by name instead of returning a
// meaningless value.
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

  // Covariance among the selected blocks' tangent parameters, in the order
  // of `blocks` (selected only).
  const Eigen::MatrixXd& selected_covariance() const { return cov_; }
  // Offset of block i in selected_covariance(), -1 when not selected.
  int SelectedOffset(int block) const { return selected_offset_[block]; }
  // Whitened residuals and Jacobian at the solution.
  const std::vector<double>& residuals() const { return residuals_; }
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& jacobian() const {
    return jacobian_;
  }
  // Block and offset inside the block of each Jacobian column.
  int ColumnBlock(int col) const { return column_block_[col]; }
  int ColumnOffsetInBlock(int col) const { return column_offset_[col]; }

 private:
  Eigen::MatrixXd cov_;
  std::vector<int> selected_offset_;
  std::vector<double> residuals_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> jacobian_;
  std::vector<int> column_block_, column_offset_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_COVARIANCE_H_
