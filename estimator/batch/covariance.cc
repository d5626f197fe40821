#include "estimator/batch/covariance.h"

#include <ceres/crs_matrix.h>
#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "estimator/batch/normal_matrix.h"

namespace azt {
namespace batch {

namespace {

// A rank-deficiency report: the block to name (-1 unknown) and the text.
struct Deficiency {
  int block = -1;
  std::string error;
};

// The columns of N: Jacobi scale, and the partition into the selected
// parameters (index in s) and the knot columns (group, index in the group).
struct Columns {
  int n = 0;
  Eigen::VectorXd scale;
  std::vector<int> selected_cols;  // selected index -> column
  std::vector<int> sel_index, group_of, local_index;
  std::map<int, int> group_size;
};

// N = J^T J scaled to unit diagonal (D^-1/2 N D^-1/2); a zero diagonal
// is a block no observation depends on.
bool JacobiScaledNormal(const Eigen::SparseMatrix<double, Eigen::RowMajor>& Jr,
                        const std::vector<ParameterBlockInfo>& blocks,
                        const std::vector<int>& column_block, Columns* cols,
                        Eigen::SparseMatrix<double>* N, Deficiency* def) {
  detail::NormalMatrix(Jr, N);
  const int n = cols->n;
  cols->scale.resize(n);
  for (int i = 0; i < n; ++i) {
    const double d = N->coeff(i, i);
    if (!(d > 0.0)) {
      def->block = column_block[i];
      std::ostringstream s;
      s << "no observation depends on " << blocks[column_block[i]].name;
      def->error = s.str();
      return false;
    }
    cols->scale(i) = 1.0 / std::sqrt(d);
  }
  detail::ScaleRowsAndColumns(cols->scale, N);
  return true;
}

// Partition: selected columns -> index in s; knot columns -> (group, index).
void Partition(const std::vector<ParameterBlockInfo>& blocks,
               const std::vector<int>& column_block, Columns* c) {
  c->sel_index.assign(c->n, -1);
  c->group_of.assign(c->n, -1);
  c->local_index.assign(c->n, -1);
  for (int j = 0; j < static_cast<int>(c->selected_cols.size()); ++j)
    c->sel_index[c->selected_cols[j]] = j;
  for (int col = 0; col < c->n; ++col) {
    if (c->sel_index[col] >= 0) continue;
    const int g = blocks[column_block[col]].group;
    c->group_of[col] = g;
    c->local_index[col] = c->group_size[g]++;
  }
}

// First level: N_red = N_ss - sum_g N_sg N_gg^-1 N_gs, each knot group's
// N_gg factorised (sparse LDL^T) with the pivot check.
bool EliminateKnots(const Eigen::SparseMatrix<double>& N,
                    const std::vector<ParameterBlockInfo>& blocks,
                    const std::vector<int>& column_block, const Columns& cl,
                    double rank_tolerance, Eigen::MatrixXd* Nred_out,
                    Deficiency* def) {
  const int n = cl.n;
  const int m = static_cast<int>(cl.selected_cols.size());
  Eigen::MatrixXd& Nred = *Nred_out;
  Nred = Eigen::MatrixXd::Zero(m, m);
  std::map<int, std::vector<Eigen::Triplet<double>>> kk, ks;
  for (int c = 0; c < n; ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(N, c); it; ++it) {
      const int r = static_cast<int>(it.row());
      if (cl.sel_index[r] >= 0 && cl.sel_index[c] >= 0) {
        Nred(cl.sel_index[r], cl.sel_index[c]) = it.value();
      } else if (cl.sel_index[r] < 0 && cl.sel_index[c] < 0) {
        CHECK_EQ(cl.group_of[r], cl.group_of[c])
            << "knots of different groups are coupled";
        kk[cl.group_of[c]].emplace_back(cl.local_index[r], cl.local_index[c],
                                        it.value());
      } else if (cl.sel_index[r] < 0) {  // knot row, selected column
        ks[cl.group_of[r]].emplace_back(cl.local_index[r], cl.sel_index[c],
                                        it.value());
      }
    }
  }
  for (auto& [g, size] : cl.group_size) {
    Eigen::SparseMatrix<double> Ngg(size, size);
    Ngg.setFromTriplets(kk[g].begin(), kk[g].end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Ngg);
    if (ldlt.info() != Eigen::Success) {
      def->error = "the normal matrix of a knot chain cannot be factorised";
      def->block = -1;
      return false;
    }
    const Eigen::VectorXd& D = ldlt.vectorD();
    for (int i = 0; i < size; ++i) {
      if (!(D(i) > rank_tolerance)) {
        int block = -1;
        for (int c = 0; c < n; ++c) {
          if (cl.group_of[c] == g &&
              ldlt.permutationP().indices()(cl.local_index[c]) == i) {
            block = column_block[c];
          }
        }
        def->block = block;
        def->error = "the data cannot determine " +
                     (block >= 0 ? blocks[block].name
                                 : std::string("a knot attitude")) +
                     " (rank-deficient knot chain)";
        return false;
      }
    }
    // Selected columns this group touches.
    std::vector<int> cols;
    for (const auto& t : ks[g]) cols.push_back(t.col());
    std::sort(cols.begin(), cols.end());
    cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
    if (cols.empty()) continue;
    std::map<int, int> col_pos;
    for (std::size_t j = 0; j < cols.size(); ++j)
      col_pos[cols[j]] = static_cast<int>(j);
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(size, cols.size());
    for (const auto& t : ks[g]) B(t.row(), col_pos[t.col()]) += t.value();
    const Eigen::MatrixXd Y = ldlt.solve(B);
    const Eigen::MatrixXd C = B.transpose() * Y;
    for (std::size_t a = 0; a < cols.size(); ++a)
      for (std::size_t b = 0; b < cols.size(); ++b)
        Nred(cols[a], cols[b]) -= C(a, b);
  }
  Nred = 0.5 * (Nred + Nred.transpose()).eval();
  return true;
}

// Eigen-decomposition with the rank check; `index` maps rows to selected
// indices for naming the worst parameter.
bool CheckedInverse(const Eigen::MatrixXd& A, const std::vector<int>& index,
                    const std::vector<ParameterBlockInfo>& blocks,
                    const std::vector<int>& column_block, const Columns& cl,
                    double rank_tolerance, Eigen::MatrixXd* inv,
                    Deficiency* def) {
  if (A.rows() == 0) {
    inv->resize(0, 0);
    return true;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
  if (eig.info() != Eigen::Success) {
    def->error = "the reduced normal matrix cannot be decomposed";
    def->block = -1;
    return false;
  }
  const Eigen::VectorXd& lambda = eig.eigenvalues();  // ascending
  if (!(lambda(0) > rank_tolerance)) {
    int worst = 0;
    eig.eigenvectors().col(0).cwiseAbs().maxCoeff(&worst);
    def->block = column_block[cl.selected_cols[index[worst]]];
    std::ostringstream msg;
    msg << "the data cannot determine " << blocks[def->block].name
        << " (rank-deficient normal matrix, scaled eigenvalue " << lambda(0)
        << ")";
    def->error = msg.str();
    return false;
  }
  const Eigen::MatrixXd& V = eig.eigenvectors();
  *inv = V * lambda.cwiseInverse().asDiagonal() * V.transpose();
  return true;
}

// The selected indices of each group and the campaign's (group -1); all
// campaign when the groups are coupled (a coupling the model does not
// have: treat as one group).
void SecondLevelGroups(const Eigen::MatrixXd& Nred,
                       const std::vector<ParameterBlockInfo>& blocks,
                       const std::vector<int>& column_block, const Columns& cl,
                       std::map<int, std::vector<int>>* members,
                       std::vector<int>* campaign) {
  const int m = static_cast<int>(cl.selected_cols.size());
  std::vector<int> sel_group(m, -1);
  for (int j = 0; j < m; ++j) {
    sel_group[j] = blocks[column_block[cl.selected_cols[j]]].group;
    if (sel_group[j] >= 0) {
      (*members)[sel_group[j]].push_back(j);
    } else {
      campaign->push_back(j);
    }
  }
  bool separable = true;
  for (int a = 0; a < m && separable; ++a) {
    if (sel_group[a] < 0) continue;
    for (int b = 0; b < m; ++b) {
      if (sel_group[b] >= 0 && sel_group[b] != sel_group[a] &&
          Nred(a, b) != 0.0) {
        separable = false;
        break;
      }
    }
  }
  if (!separable) {
    members->clear();
    campaign->resize(m);
    for (int j = 0; j < m; ++j) (*campaign)[j] = j;
  }
}

// Second level: the selected parameters of one group (a set's static
// attitudes and bias) share no residual with those of another group, so
// with the campaign parameters c (calibration, stations) last,
//   N_red = [D  B; B^T  C],  D = blockdiag(D_g),
//   S = C - sum_g B_g^T D_g^-1 B_g,    Q_cc = S^-1,
//   Q_gc = -D_g^-1 B_g Q_cc,  Q_gh = delta_gh D_g^-1 + K_g Q_cc K_h^T
// with K_g = D_g^-1 B_g: O(sum m_g^3 + c^3 + m^2 c) instead of O(m^3).
// D_g and S are decomposed by eigenvalues with the rank check
// (N_red is singular exactly when a D_g or S is).
bool InvertReduced(const Eigen::MatrixXd& Nred,
                   const std::vector<ParameterBlockInfo>& blocks,
                   const std::vector<int>& column_block, const Columns& cl,
                   double rank_tolerance, Eigen::MatrixXd* Qs_out,
                   Deficiency* def) {
  const int m = static_cast<int>(cl.selected_cols.size());
  std::map<int, std::vector<int>> members;  // group -> selected indices
  std::vector<int> campaign;
  SecondLevelGroups(Nred, blocks, column_block, cl, &members, &campaign);
  auto inverse = [&](const Eigen::MatrixXd& A, const std::vector<int>& index,
                     Eigen::MatrixXd* inv) {
    return CheckedInverse(A, index, blocks, column_block, cl, rank_tolerance,
                          inv, def);
  };
  const int nc = static_cast<int>(campaign.size());
  Eigen::MatrixXd S(nc, nc);
  for (int a = 0; a < nc; ++a)
    for (int b = 0; b < nc; ++b) S(a, b) = Nred(campaign[a], campaign[b]);
  std::vector<Eigen::MatrixXd> Dinv, K;
  std::vector<const std::vector<int>*> group_index;
  for (const auto& [g, idx] : members) {
    const int ng = static_cast<int>(idx.size());
    Eigen::MatrixXd D(ng, ng), B(ng, nc);
    for (int a = 0; a < ng; ++a) {
      for (int b = 0; b < ng; ++b) D(a, b) = Nred(idx[a], idx[b]);
      for (int b = 0; b < nc; ++b) B(a, b) = Nred(idx[a], campaign[b]);
    }
    Eigen::MatrixXd Di;
    if (!inverse(D, idx, &Di)) return false;
    K.push_back(Di * B);
    S.noalias() -= B.transpose() * K.back();
    Dinv.push_back(std::move(Di));
    group_index.push_back(&idx);
  }
  S = 0.5 * (S + S.transpose()).eval();
  Eigen::MatrixXd Qcc;
  if (!inverse(S, campaign, &Qcc)) return false;
  Eigen::MatrixXd& Qs = *Qs_out;
  Qs.resize(m, m);
  for (int a = 0; a < nc; ++a)
    for (int b = 0; b < nc; ++b) Qs(campaign[a], campaign[b]) = Qcc(a, b);
  std::vector<Eigen::MatrixXd> L(K.size());  // K_g Q_cc
  for (std::size_t g = 0; g < K.size(); ++g) {
    L[g] = K[g] * Qcc;
    const std::vector<int>& ig = *group_index[g];
    for (std::size_t a = 0; a < ig.size(); ++a) {
      for (int b = 0; b < nc; ++b) {
        Qs(ig[a], campaign[b]) = -L[g](a, b);
        Qs(campaign[b], ig[a]) = -L[g](a, b);
      }
    }
  }
  for (std::size_t g = 0; g < K.size(); ++g) {
    const std::vector<int>& ig = *group_index[g];
    for (std::size_t h = g; h < K.size(); ++h) {
      const std::vector<int>& ih = *group_index[h];
      Eigen::MatrixXd Qgh = L[g] * K[h].transpose();
      if (g == h) Qgh += Dinv[g];
      for (std::size_t a = 0; a < ig.size(); ++a) {
        for (std::size_t b = 0; b < ih.size(); ++b) {
          Qs(ig[a], ih[b]) = Qgh(a, b);
          Qs(ih[b], ig[a]) = Qgh(a, b);
        }
      }
    }
  }
  return true;
}

}  // namespace

bool NormalMatrixCovariance::EvaluateJacobian(
    ceres::Problem* problem, const std::vector<ParameterBlockInfo>& blocks,
    const std::vector<ceres::ResidualBlockId>& residual_blocks,
    std::vector<int>* selected_cols) {
  ceres::Problem::EvaluateOptions eval;
  for (const auto& b : blocks) eval.parameter_blocks.push_back(b.values);
  eval.residual_blocks = residual_blocks;
  eval.apply_loss_function = false;
  eval.num_threads = num_threads_;
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem->Evaluate(eval, &cost, &residuals_, nullptr, &crs)) {
    return false;
  }
  const int n = crs.num_cols;
  column_block_.assign(n, -1);
  column_offset_.assign(n, 0);
  selected_offset_.assign(blocks.size(), -1);
  selected_cols->clear();
  int col = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i].selected)
      selected_offset_[i] = static_cast<int>(selected_cols->size());
    for (int k = 0; k < blocks[i].tangent_size; ++k, ++col) {
      column_block_[col] = static_cast<int>(i);
      column_offset_[col] = k;
      if (blocks[i].selected) selected_cols->push_back(col);
    }
  }
  CHECK_EQ(col, n);
  detail::JacobianFromCrs(crs, &jacobian_);
  return true;
}

bool NormalMatrixCovariance::Compute(
    ceres::Problem* problem, const std::vector<ParameterBlockInfo>& blocks,
    const std::vector<ceres::ResidualBlockId>& residual_blocks,
    double rank_tolerance, std::string* error, int* deficient_block) {
  Columns cl;
  if (!EvaluateJacobian(problem, blocks, residual_blocks, &cl.selected_cols)) {
    *error = "the adjustment cannot be evaluated at its solution";
    return false;
  }
  cl.n = static_cast<int>(jacobian_.cols());
  Deficiency def;
  Eigen::SparseMatrix<double> N;
  Eigen::MatrixXd Nred, Qs;
  bool ok = JacobiScaledNormal(jacobian_, blocks, column_block_, &cl, &N, &def);
  if (ok) {
    Partition(blocks, column_block_, &cl);
    ok = EliminateKnots(N, blocks, column_block_, cl, rank_tolerance, &Nred,
                        &def) &&
         InvertReduced(Nred, blocks, column_block_, cl, rank_tolerance, &Qs,
                       &def);
  }
  if (!ok) {
    *error = def.error;
    *deficient_block = def.block;
    return false;
  }
  // Back from the Jacobi scaling.
  const int m = static_cast<int>(cl.selected_cols.size());
  cov_.resize(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      cov_(i, j) = cl.scale(cl.selected_cols[i]) * Qs(i, j) *
                   cl.scale(cl.selected_cols[j]);
  cov_ = 0.5 * (cov_ + cov_.transpose()).eval();
  return true;
}

}  // namespace batch
}  // namespace azt
