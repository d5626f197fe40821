// NormalMatrixCovariance (estimator/batch/covariance.h) against
// ceres::Covariance on small problems: both levels of its Schur
// elimination (knot groups, then the per-group selected blocks against the
// campaign blocks), an attitude on So3LeftManifold (covariance in its
// tangent space), a block held constant, and the rank check on a
// rank-deficient normal matrix (in the selected blocks and in a knot chain).
#include <gtest/gtest.h>

#include <ceres/autodiff_cost_function.h>
#include <ceres/cost_function.h>
#include <ceres/covariance.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <random>
#include <string>
#include <vector>

#include "estimator/batch/covariance.h"
#include "estimator/batch/factors/so3_manifold.h"

namespace azt {
namespace batch {
namespace {

// r = sum_i A_i x_i - b: a linear residual over any blocks (ambient size =
// tangent size), Jacobians A_i.
class LinearResidual final : public ceres::CostFunction {
 public:
  LinearResidual(std::vector<Eigen::MatrixXd> a, Eigen::VectorXd b)
      : a_(std::move(a)), b_(std::move(b)) {
    set_num_residuals(static_cast<int>(b_.size()));
    for (const auto& m : a_)
      mutable_parameter_block_sizes()->push_back(static_cast<int>(m.cols()));
  }
  bool Evaluate(double const* const* x, double* residuals,
                double** jacobians) const override {
    Eigen::Map<Eigen::VectorXd> r(residuals, b_.size());
    r = -b_;
    for (std::size_t i = 0; i < a_.size(); ++i) {
      r += a_[i] * Eigen::Map<const Eigen::VectorXd>(x[i], a_[i].cols());
      if (jacobians != nullptr && jacobians[i] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                 Eigen::RowMajor>>(jacobians[i], a_[i].rows(),
                                                   a_[i].cols()) = a_[i];
      }
    }
    return true;
  }

 private:
  std::vector<Eigen::MatrixXd> a_;
  Eigen::VectorXd b_;
};

// r = (C_n_b(q) v_b + [o, 0, 0] - u_n) / sigma: a direction measured in
// the navigation frame, offset by a 1-D campaign parameter o; q in Eigen
// order x y z w on So3LeftManifold.
struct DirectionResidual {
  DirectionResidual(Eigen::Vector3d v_b, Eigen::Vector3d u_n, double sigma)
      : v_b(std::move(v_b)), u_n(std::move(u_n)), sigma(sigma) {}
  template <typename T>
  bool operator()(const T* q, const T* o, T* r) const {
    const Eigen::Quaternion<T> rot(q[3], q[0], q[1], q[2]);
    Eigen::Matrix<T, 3, 1> d = rot * v_b.cast<T>() - u_n.cast<T>();
    d(0) += o[0];
    for (int i = 0; i < 3; ++i) r[i] = d(i) / T(sigma);
    return true;
  }
  Eigen::Vector3d v_b, u_n;
  double sigma;
};

Eigen::MatrixXd Random(std::mt19937* rng, int rows, int cols) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = n(*rng);
  return m;
}

// A small adjustment with the structure of the batch: campaign blocks
// (group -1), two groups with selected blocks (one an attitude on the
// manifold) and knot blocks (not selected), and a block held constant.
struct SmallProblem {
  ceres::Problem problem;
  So3LeftManifold so3;
  // Campaign: c1 (1), c2 (2). Group 0: attitude q0 (4, tangent 3), bias
  // b0 (2), knots k0a, k0b (2 each). Group 1: s1 (1), knot k1 (3).
  // Constant: y (1).
  double c1[1] = {0.1}, c2[2] = {-0.2, 0.3};
  std::array<double, 4> q0{};
  double b0[2] = {0.01, -0.02}, k0a[2] = {0.5, 0.6}, k0b[2] = {-0.4, 0.7};
  double s1[1] = {1.5}, k1[3] = {0.1, 0.2, 0.3}, y[1] = {2.0};
  std::vector<ParameterBlockInfo> blocks;
  std::vector<ceres::ResidualBlockId> residuals;

  SmallProblem() : problem(Options()) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3)
                                                      .normalized()));
    q0 = {q.x(), q.y(), q.z(), q.w()};
    problem.AddParameterBlock(q0.data(), 4, &so3);
    problem.AddParameterBlock(y, 1);
    problem.SetParameterBlockConstant(y);
    blocks = {{c1, 1, "c1", true, -1},       {c2, 2, "c2", true, -1},
              {q0.data(), 3, "q0", true, 0}, {b0, 2, "b0", true, 0},
              {k0a, 2, "k0a", false, 0},     {k0b, 2, "k0b", false, 0},
              {s1, 1, "s1", true, 1},        {k1, 3, "k1", false, 1}};
  }
  static ceres::Problem::Options Options() {
    ceres::Problem::Options o;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }
  void Linear(std::mt19937* rng, std::vector<double*> x,
              std::vector<int> sizes, int rows) {
    std::vector<Eigen::MatrixXd> a;
    for (int s : sizes) a.push_back(Random(rng, rows, s));
    residuals.push_back(problem.AddResidualBlock(
        new LinearResidual(a, Random(rng, rows, 1)), nullptr, x));
  }
  void Direction(const Eigen::Vector3d& v_b, double sigma) {
    residuals.push_back(problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<DirectionResidual, 3, 4, 1>(
            new DirectionResidual(v_b, Eigen::Vector3d(0.1, -0.3, 0.9), sigma)),
        nullptr, q0.data(), c1));
  }
  // Observations that determine every block.
  void AddDetermined(std::mt19937* rng) {
    Direction(Eigen::Vector3d(1, 0, 0), 0.01);
    Direction(Eigen::Vector3d(0, 1, 0.2), 0.02);
    Linear(rng, {c1, c2}, {1, 2}, 3);
    Linear(rng, {b0, q0.data(), c2}, {2, 4, 2}, 3);  // q0 by ambient
    Linear(rng, {k0a, b0, y}, {2, 2, 1}, 3);
    Linear(rng, {k0a, k0b, c1}, {2, 2, 1}, 3);
    Linear(rng, {k0b, b0}, {2, 2}, 2);
    Linear(rng, {s1, k1, c2, y}, {1, 3, 2, 1}, 4);
    Linear(rng, {k1}, {3}, 3);
  }
};

// Ceres' covariance of blocks a and b in tangent space.
Eigen::MatrixXd CeresBlock(ceres::Covariance* cov, const ParameterBlockInfo& a,
                           const ParameterBlockInfo& b) {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(
      a.tangent_size, b.tangent_size);
  EXPECT_TRUE(cov->GetCovarianceBlockInTangentSpace(a.values, b.values,
                                                    m.data()));
  return m;
}

TEST(BatchCovariance, MatchesCeresCovarianceOnSelectedBlocks) {
  std::mt19937 rng(7);
  SmallProblem p;
  p.AddDetermined(&rng);
  NormalMatrixCovariance ours;
  std::string error;
  int deficient = -2;
  ASSERT_TRUE(ours.Compute(&p.problem, p.blocks, p.residuals, 1e-11, &error,
                           &deficient))
      << error;

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance ceres_cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const auto& a : p.blocks)
    for (const auto& b : p.blocks) pairs.emplace_back(a.values, b.values);
  ASSERT_TRUE(ceres_cov.Compute(pairs, &p.problem));

  const Eigen::MatrixXd& Q = ours.selected_covariance();
  ASSERT_EQ(Q.rows(), 1 + 2 + 3 + 2 + 1);  // selected tangent parameters
  double max_abs = Q.cwiseAbs().maxCoeff();
  int compared = 0;
  for (std::size_t i = 0; i < p.blocks.size(); ++i) {
    const int oi = ours.SelectedOffset(static_cast<int>(i));
    EXPECT_EQ(oi >= 0, p.blocks[i].selected) << p.blocks[i].name;
    if (oi < 0) continue;
    for (std::size_t j = 0; j < p.blocks.size(); ++j) {
      const int oj = ours.SelectedOffset(static_cast<int>(j));
      if (oj < 0) continue;
      const Eigen::MatrixXd ref = CeresBlock(&ceres_cov, p.blocks[i],
                                             p.blocks[j]);
      const Eigen::MatrixXd mine =
          Q.block(oi, oj, ref.rows(), ref.cols());
      // Relative to the matrix's scale (1e-9), element by element.
      EXPECT_LE((mine - ref).cwiseAbs().maxCoeff(), 1e-9 * max_abs)
          << p.blocks[i].name << " / " << p.blocks[j].name << "\nours\n"
          << mine << "\nceres\n"
          << ref;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 25);  // 5 selected blocks squared
  // The diagonal, relative to itself.
  for (int k = 0; k < Q.rows(); ++k) EXPECT_GT(Q(k, k), 0.0);
}

TEST(BatchCovariance, ThreadsGiveTheSameBits) {
  // The Jacobian is evaluated block by block on the threads
  // (set_num_threads): residuals, Jacobian and covariance are bit for bit
  // those of one thread.
  std::mt19937 rng(7);
  SmallProblem p;
  p.AddDetermined(&rng);
  NormalMatrixCovariance one, many;
  one.set_num_threads(1);
  many.set_num_threads(4);
  std::string error;
  int deficient = -2;
  ASSERT_TRUE(one.Compute(&p.problem, p.blocks, p.residuals, 1e-11, &error,
                          &deficient))
      << error;
  ASSERT_TRUE(many.Compute(&p.problem, p.blocks, p.residuals, 1e-11, &error,
                           &deficient))
      << error;
  ASSERT_EQ(one.residuals().size(), many.residuals().size());
  ASSERT_GT(one.residuals().size(), 0u);
  for (std::size_t i = 0; i < one.residuals().size(); ++i) {
    EXPECT_EQ(one.residuals()[i], many.residuals()[i]) << i;
  }
  const Eigen::MatrixXd j_one(one.jacobian()), j_many(many.jacobian());
  EXPECT_TRUE(j_one.cwiseEqual(j_many).all());
  const Eigen::MatrixXd& q_one = one.selected_covariance();
  const Eigen::MatrixXd& q_many = many.selected_covariance();
  ASSERT_EQ(q_one.rows(), q_many.rows());
  ASSERT_GT(q_one.rows(), 0);
  EXPECT_TRUE(q_one.cwiseEqual(q_many).all());
}

TEST(BatchCovariance, ConstantBlockIsNotAParameter) {
  // The constant y enters residuals but is no column: the Jacobian has the
  // variable blocks' tangent columns only, and the residuals all rows.
  std::mt19937 rng(11);
  SmallProblem p;
  p.AddDetermined(&rng);
  NormalMatrixCovariance ours;
  std::string error;
  int deficient = -2;
  ASSERT_TRUE(ours.Compute(&p.problem, p.blocks, p.residuals, 1e-11, &error,
                           &deficient));
  EXPECT_EQ(ours.jacobian().cols(), 1 + 2 + 3 + 2 + 2 + 2 + 1 + 3);
  EXPECT_EQ(ours.jacobian().rows(), 3 + 3 + 3 + 3 + 3 + 3 + 2 + 4 + 3);
  EXPECT_EQ(static_cast<int>(ours.residuals().size()), ours.jacobian().rows());
}

TEST(BatchCovariance, RankCheckNamesADeficientSelectedBlock) {
  // Two new campaign blocks c3, c4 enter only as their sum: N is singular
  // in the selected parameters (a null direction c3 + t, c4 - t); Ceres
  // refuses too.
  std::mt19937 rng(3);
  SmallProblem p;
  p.AddDetermined(&rng);
  double c3[1] = {0.0}, c4[1] = {0.0};
  p.blocks.push_back({c3, 1, "c3", true, -1});
  p.blocks.push_back({c4, 1, "c4", true, -1});
  const Eigen::MatrixXd one = Eigen::MatrixXd::Ones(2, 1);
  p.residuals.push_back(p.problem.AddResidualBlock(
      new LinearResidual({one, one}, Eigen::Vector2d(1.0, 2.0)), nullptr,
      std::vector<double*>{c3, c4}));
  NormalMatrixCovariance ours;
  std::string error;
  int deficient = -2;
  EXPECT_FALSE(ours.Compute(&p.problem, p.blocks, p.residuals, 1e-11, &error,
                            &deficient));
  ASSERT_GE(deficient, 0);
  const std::string name = p.blocks[deficient].name;
  EXPECT_TRUE(name == "c3" || name == "c4") << name;
  EXPECT_NE(error.find("cannot determine " + name), std::string::npos)
      << error;
  EXPECT_NE(error.find("rank-deficient normal matrix"), std::string::npos)
      << error;

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance ceres_cov(co);
  std::vector<std::pair<const double*, const double*>> pairs{{c3, c3}};
  EXPECT_FALSE(ceres_cov.Compute(pairs, &p.problem));
}

TEST(BatchCovariance, RankCheckNamesADeficientGroupBlock) {
  // The same inside a group: s2, s3 of group 2 seen only as their sum.
  std::mt19937 rng(4);
  SmallProblem p;
  p.AddDetermined(&rng);
  double s2[1] = {0.0}, s3[1] = {0.0};
  p.blocks.push_back({s2, 1, "s2", true, 2});
  p.blocks.push_back({s3, 1, "s3", true, 2});
  const Eigen::MatrixXd one = Eigen::MatrixXd::Ones(1, 1);
  p.residuals.push_back(p.problem.AddResidualBlock(
      new LinearResidual({one, one}, Eigen::VectorXd::Ones(1)), nullptr,
      std::vector<double*>{s2, s3}));
  NormalMatrixCovariance ours;
  std::string error;
  int deficient = -2;
  EXPECT_FALSE(ours.Compute(&p.problem, p.blocks, p.residuals, 1e-11, &error,
                            &deficient));
  ASSERT_GE(deficient, 0);
  const std::string name = p.blocks[deficient].name;
  EXPECT_TRUE(name == "s2" || name == "s3") << name;
}

// A chain of two knots k2a, k2b in group 2 seen through their difference
// and k2a alone with weight `tie`; a selected s2 beside them, seen alone
// and, when `coupled`, through s2 + k2b.
struct KnotChainCase {
  SmallProblem p;
  double k2a[1] = {0.0}, k2b[1] = {0.0}, s2[1] = {0.0};
  KnotChainCase(double tie, bool coupled) {
    std::mt19937 rng(5);
    p.AddDetermined(&rng);
    p.blocks.push_back({s2, 1, "s2", true, 2});
    p.blocks.push_back({k2a, 1, "k2a", false, 2});
    p.blocks.push_back({k2b, 1, "k2b", false, 2});
    const Eigen::MatrixXd plus = Eigen::MatrixXd::Ones(1, 1);
    p.residuals.push_back(p.problem.AddResidualBlock(
        new LinearResidual({plus, -plus}, Eigen::VectorXd::Ones(1)), nullptr,
        std::vector<double*>{k2a, k2b}));
    p.residuals.push_back(p.problem.AddResidualBlock(
        new LinearResidual({tie * plus}, Eigen::VectorXd::Ones(1)), nullptr,
        std::vector<double*>{k2a}));
    p.residuals.push_back(p.problem.AddResidualBlock(
        new LinearResidual({plus}, Eigen::VectorXd::Ones(1)), nullptr,
        std::vector<double*>{s2}));
    if (coupled) {
      p.residuals.push_back(p.problem.AddResidualBlock(
          new LinearResidual({plus, plus}, Eigen::VectorXd::Ones(1)), nullptr,
          std::vector<double*>{s2, k2b}));
    }
  }
};

TEST(BatchCovariance, RankCheckNamesADeficientKnot) {
  // Tie 1e-7: the knots' common shift is held by a weight of 1e-14 in N,
  // below the rank tolerance after Jacobi scaling: the LDL^T pivot check
  // names a knot.
  KnotChainCase k(1e-7, false);
  NormalMatrixCovariance ours;
  std::string error;
  int deficient = -2;
  EXPECT_FALSE(ours.Compute(&k.p.problem, k.p.blocks, k.p.residuals, 1e-11,
                            &error, &deficient));
  ASSERT_GE(deficient, 0) << error;
  const std::string name = k.p.blocks[deficient].name;
  EXPECT_TRUE(name == "k2a" || name == "k2b") << name;
  EXPECT_NE(error.find("rank-deficient knot chain"), std::string::npos)
      << error;
}

TEST(BatchCovariance, WellTiedKnotChainIsQuietAndMatchesCeres) {
  // The same chain tied with weight 1: determined, and the same matrix as
  // Ceres' for s2.
  KnotChainCase k(1.0, true);
  NormalMatrixCovariance ours;
  std::string error;
  int deficient = -2;
  ASSERT_TRUE(ours.Compute(&k.p.problem, k.p.blocks, k.p.residuals, 1e-11,
                           &error, &deficient))
      << error;
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance ceres_cov(co);
  std::vector<std::pair<const double*, const double*>> pairs{{k.s2, k.s2}};
  ASSERT_TRUE(ceres_cov.Compute(pairs, &k.p.problem));
  double ref = 0.0;
  ASSERT_TRUE(ceres_cov.GetCovarianceBlock(k.s2, k.s2, &ref));
  const int off = ours.SelectedOffset(static_cast<int>(k.p.blocks.size()) - 3);
  ASSERT_GE(off, 0);
  EXPECT_NEAR(ours.selected_covariance()(off, off), ref, 1e-9 * ref);
}

TEST(BatchCovariance, UnobservedBlockIsNamed) {
  // A variable block no residual depends on: zero column of J.
  std::mt19937 rng(9);
  SmallProblem p;
  p.AddDetermined(&rng);
  double lone[2] = {0.0, 0.0};
  p.problem.AddParameterBlock(lone, 2);
  p.blocks.push_back({lone, 2, "lone", true, -1});
  NormalMatrixCovariance ours;
  std::string error;
  int deficient = -2;
  EXPECT_FALSE(ours.Compute(&p.problem, p.blocks, p.residuals, 1e-11, &error,
                            &deficient));
  ASSERT_EQ(deficient, static_cast<int>(p.blocks.size()) - 1);
  EXPECT_NE(error.find("no observation depends on lone"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace batch
}  // namespace azt
