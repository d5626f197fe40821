#include "estimator/batch/normal_matrix.h"

#include <glog/logging.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <utility>
#include <vector>

namespace azt {
namespace batch {
namespace detail {

void JacobianFromCrs(const ceres::CRSMatrix& crs,
                     Eigen::SparseMatrix<double, Eigen::RowMajor>* J) {
  const int rows = crs.num_rows;
  const std::size_t nnz = crs.values.size();
  CHECK_EQ(crs.rows.size(), static_cast<std::size_t>(rows) + 1);
  CHECK_EQ(crs.cols.size(), nnz);
  CHECK_EQ(static_cast<std::size_t>(crs.rows[rows]), nnz);
  J->resize(rows, crs.num_cols);
  J->resizeNonZeros(static_cast<Eigen::Index>(nnz));
  std::copy(crs.rows.begin(), crs.rows.end(), J->outerIndexPtr());
  std::copy(crs.cols.begin(), crs.cols.end(), J->innerIndexPtr());
  std::copy(crs.values.begin(), crs.values.end(), J->valuePtr());
  // Ceres writes a row's parameter blocks in the order of the evaluation's
  // blocks, so the columns increase; a row that does not is sorted here
  // (its entries are distinct columns, so the order is the only change).
  int* col = J->innerIndexPtr();
  double* value = J->valuePtr();
  std::vector<std::pair<int, double>> row;
  for (int r = 0; r < rows; ++r) {
    const int b = crs.rows[r];
    const int e = crs.rows[r + 1];
    if (std::is_sorted(col + b, col + e)) continue;
    row.clear();
    for (int p = b; p < e; ++p) row.emplace_back(col[p], value[p]);
    std::sort(
        row.begin(), row.end(),
        [](const std::pair<int, double>& x, const std::pair<int, double>& y) {
          return x.first < y.first;
        });
    for (int p = b; p < e; ++p) {
      col[p] = row[p - b].first;
      value[p] = row[p - b].second;
    }
  }
}

void NormalMatrix(const Eigen::SparseMatrix<double, Eigen::RowMajor>& J,
                  Eigen::SparseMatrix<double>* N) {
  CHECK(J.isCompressed());
  const int rows = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  const int* row_start = J.outerIndexPtr();
  const int* row_col = J.innerIndexPtr();
  const double* row_value = J.valuePtr();
  const std::size_t nnz = static_cast<std::size_t>(row_start[rows]);

  // J's columns, each with its rows in increasing order (counting sort).
  std::vector<int> col_start(static_cast<std::size_t>(n) + 1, 0);
  for (std::size_t p = 0; p < nnz; ++p) ++col_start[row_col[p] + 1];
  for (int c = 0; c < n; ++c) col_start[c + 1] += col_start[c];
  std::vector<int> col_row(nnz);
  std::vector<double> col_value(nnz);
  {
    std::vector<int> next(col_start.begin(), col_start.end() - 1);
    for (int r = 0; r < rows; ++r) {
      for (int p = row_start[r]; p < row_start[r + 1]; ++p) {
        const int q = next[row_col[p]]++;
        col_row[q] = r;
        col_value[q] = row_value[p];
      }
    }
  }

  // An upper bound of N's entries (each row k adds at most nnz_k^2).
  std::size_t bound = 0;
  for (int r = 0; r < rows; ++r) {
    const std::size_t m =
        static_cast<std::size_t>(row_start[r + 1] - row_start[r]);
    bound += m * m;
  }
  bound = std::min(bound,
                   static_cast<std::size_t>(n) * static_cast<std::size_t>(n));

  // Column j of N: the rows k of J's column j in increasing order, each
  // adding J(k, i) J(k, j) to the rows i of J's row k; the first product
  // of an entry is assigned, the later ones added.
  N->resize(n, n);
  N->reserve(static_cast<Eigen::Index>(bound));
  std::vector<char> touched(n, 0);
  std::vector<double> sum(n);
  std::vector<int> entries;
  entries.reserve(n);
  for (int j = 0; j < n; ++j) {
    N->startVec(j);
    entries.clear();
    for (int q = col_start[j]; q < col_start[j + 1]; ++q) {
      const int k = col_row[q];
      const double y = col_value[q];
      for (int p = row_start[k]; p < row_start[k + 1]; ++p) {
        const int i = row_col[p];
        const double x = row_value[p];
        if (!touched[i]) {
          touched[i] = 1;
          sum[i] = x * y;
          entries.push_back(i);
        } else {
          sum[i] += x * y;
        }
      }
    }
    std::sort(entries.begin(), entries.end());
    for (int i : entries) {
      N->insertBack(i, j) = sum[i];
      touched[i] = 0;
    }
  }
  N->finalize();
}

void ScaleRowsAndColumns(const Eigen::VectorXd& scale,
                         Eigen::SparseMatrix<double>* N) {
  CHECK_EQ(scale.size(), N->rows());
  CHECK_EQ(scale.size(), N->cols());
  for (Eigen::Index j = 0; j < N->outerSize(); ++j) {
    const double s_j = scale(j);
    for (Eigen::SparseMatrix<double>::InnerIterator it(*N, j); it; ++it)
      it.valueRef() = (scale(it.row()) * it.value()) * s_j;
  }
}

}  // namespace detail
}  // namespace batch
}  // namespace azt
