// The covariance's Jacobian and normal matrix (estimator/batch/
// normal_matrix.h) against Eigen's general sparse operations, which the
// covariance used before: the same structure and the same bits, on
// block-structured Jacobians like the adjustment's, with values over
// sixteen orders of magnitude, exact and negative zeros, rows whose columns
// Ceres would not have sorted, columns no row touches and empty rows.
#include "estimator/batch/normal_matrix.h"

#include <ceres/crs_matrix.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace azt {
namespace batch {
namespace {

using RowMajorMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// A Jacobian in Ceres' compressed rows: parameter blocks of 3 or 4
// columns, residual blocks of 3 rows on 1-4 of them (the first `unused`
// blocks never), and `empty_rows` rows without entries at the end. With
// `shuffle`, some rows list their columns out of order.
ceres::CRSMatrix RandomCrs(std::mt19937* rng, int num_blocks, int unused,
                           int residual_blocks, int empty_rows, bool shuffle) {
  std::vector<int> block_start{0};
  std::uniform_int_distribution<int> width(3, 4);
  for (int b = 0; b < num_blocks; ++b)
    block_start.push_back(block_start.back() + width(*rng));
  std::uniform_int_distribution<int> block(unused, num_blocks - 1);
  std::uniform_int_distribution<int> touched(1, 4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  ceres::CRSMatrix crs;
  crs.num_cols = block_start.back();
  crs.rows.push_back(0);
  for (int rb = 0; rb < residual_blocks; ++rb) {
    std::vector<int> blocks;
    for (int t = touched(*rng); t > 0; --t) blocks.push_back(block(*rng));
    std::sort(blocks.begin(), blocks.end());
    blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
    for (int r = 0; r < 3; ++r) {
      std::vector<std::pair<int, double>> row;
      for (int b : blocks) {
        for (int c = block_start[b]; c < block_start[b + 1]; ++c) {
          const double kind = u(*rng);
          double v = normal(*rng) * std::pow(10.0, 16.0 * u(*rng) - 8.0);
          if (kind < 0.05) v = 0.0;
          if (kind > 0.98) v = -0.0;
          row.emplace_back(c, v);
        }
      }
      if (shuffle && u(*rng) < 0.1) std::shuffle(row.begin(), row.end(), *rng);
      for (const auto& [c, v] : row) {
        crs.cols.push_back(c);
        crs.values.push_back(v);
      }
      crs.rows.push_back(static_cast<int>(crs.cols.size()));
    }
  }
  for (int r = 0; r < empty_rows; ++r) crs.rows.push_back(crs.rows.back());
  crs.num_rows = static_cast<int>(crs.rows.size()) - 1;
  return crs;
}

// What the covariance did before: triplets into a row-major matrix.
RowMajorMatrix TripletJacobian(const ceres::CRSMatrix& crs) {
  std::vector<Eigen::Triplet<double>> trip;
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k)
      trip.emplace_back(r, crs.cols[k], crs.values[k]);
  RowMajorMatrix J(crs.num_rows, crs.num_cols);
  J.setFromTriplets(trip.begin(), trip.end());
  return J;
}

// Same size, same stored entries in the same order, same bits (so +0 and
// -0 differ).
template <int Order>
void ExpectSameBits(const Eigen::SparseMatrix<double, Order>& expected,
                    const Eigen::SparseMatrix<double, Order>& actual) {
  ASSERT_EQ(expected.rows(), actual.rows());
  ASSERT_EQ(expected.cols(), actual.cols());
  ASSERT_TRUE(actual.isCompressed());
  ASSERT_EQ(expected.nonZeros(), actual.nonZeros());
  const Eigen::Index outer = expected.outerSize();
  const Eigen::Index nnz = expected.nonZeros();
  EXPECT_TRUE(std::equal(expected.outerIndexPtr(),
                         expected.outerIndexPtr() + outer + 1,
                         actual.outerIndexPtr()));
  EXPECT_TRUE(std::equal(expected.innerIndexPtr(),
                         expected.innerIndexPtr() + nnz,
                         actual.innerIndexPtr()));
  Eigen::Index differing = 0;
  for (Eigen::Index k = 0; k < nnz; ++k) {
    if (std::memcmp(expected.valuePtr() + k, actual.valuePtr() + k,
                    sizeof(double)) != 0) {
      ++differing;
    }
  }
  EXPECT_EQ(differing, 0) << "of " << nnz << " entries";
}

TEST(NormalMatrix, JacobianIsTheTripletMatrix) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const ceres::CRSMatrix crs =
        RandomCrs(&rng, 40, trial % 3, 60, trial % 2, /*shuffle=*/true);
    RowMajorMatrix J;
    detail::JacobianFromCrs(crs, &J);
    ExpectSameBits(TripletJacobian(crs), J);
  }
}

TEST(NormalMatrix, IsEigensProductBitForBit) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const ceres::CRSMatrix crs =
        RandomCrs(&rng, 20 + 10 * trial, trial % 3, 30 + 15 * trial, trial % 2,
                  /*shuffle=*/false);
    RowMajorMatrix Jr;
    detail::JacobianFromCrs(crs, &Jr);
    const Eigen::SparseMatrix<double> J(Jr);
    const Eigen::SparseMatrix<double> Jt = J.transpose();
    const Eigen::SparseMatrix<double> expected = Jt * J;
    Eigen::SparseMatrix<double> N;
    detail::NormalMatrix(Jr, &N);
    ExpectSameBits(expected, N);
    // The sums are rounded, so the bits hold the order: summed over the
    // rows in reverse, some entries differ.
    if (trial == 19) {
      Eigen::MatrixXd reversed = Eigen::MatrixXd::Zero(N.rows(), N.cols());
      for (int r = crs.num_rows - 1; r >= 0; --r)
        for (int a = crs.rows[r]; a < crs.rows[r + 1]; ++a)
          for (int b = crs.rows[r]; b < crs.rows[r + 1]; ++b)
            reversed(crs.cols[a], crs.cols[b]) += crs.values[a] * crs.values[b];
      int differing = 0;
      for (Eigen::Index j = 0; j < N.outerSize(); ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(N, j); it; ++it)
          if (it.value() != reversed(it.row(), j)) ++differing;
      EXPECT_GT(differing, 0);
    }
  }
}

TEST(NormalMatrix, NothingStoredGivesAnEmptyMatrix) {
  ceres::CRSMatrix crs;
  crs.num_rows = 3;
  crs.num_cols = 5;
  crs.rows = {0, 0, 0, 0};
  RowMajorMatrix J;
  detail::JacobianFromCrs(crs, &J);
  Eigen::SparseMatrix<double> N;
  detail::NormalMatrix(J, &N);
  EXPECT_EQ(N.rows(), 5);
  EXPECT_EQ(N.cols(), 5);
  EXPECT_EQ(N.nonZeros(), 0);
}

TEST(NormalMatrix, ScalingIsTheDiagonalProducts) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const ceres::CRSMatrix crs =
        RandomCrs(&rng, 50, 0, 80, 0, /*shuffle=*/false);
    RowMajorMatrix J;
    detail::JacobianFromCrs(crs, &J);
    Eigen::SparseMatrix<double> N;
    detail::NormalMatrix(J, &N);
    Eigen::VectorXd scale(N.rows());
    for (Eigen::Index i = 0; i < scale.size(); ++i)
      scale(i) = std::pow(10.0, 12.0 * u(rng) - 6.0) * (1.0 + u(rng));
    Eigen::SparseMatrix<double> expected = N;
    expected = scale.asDiagonal() * expected * scale.asDiagonal();
    detail::ScaleRowsAndColumns(scale, &N);
    ExpectSameBits(expected, N);
  }
}

}  // namespace
}  // namespace batch
}  // namespace azt
