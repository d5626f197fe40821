// Cost functors of the batch adjustment: Jacobians against numeric
// differentiation (ceres::GradientChecker), the attitude manifold, and the
// pre-integration against the exact attitude history.
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "estimator/batch/factors/ac_factor.h"
#include "estimator/batch/factors/gyro_factor.h"
#include "estimator/batch/factors/prior_factor.h"
#include "estimator/batch/factors/so3_manifold.h"
#include "estimator/batch/factors/static_accel_factor.h"
#include "estimator/batch/preintegration.h"
#include "models/angle.h"
#include "models/conventions.h"
#include "models/earth.h"
#include "models/imu_noise.h"
#include "tests/estimator/batch_synthetic.h"
#include "tests/test_util.h"

namespace azt {
namespace batch {
namespace {

// Relative agreement of autodiff and the GradientChecker's central
// differences (step 1e-6 relative, or absolute at a zero tangent): smooth
// functions agree to ~1e-8; 1e-6 leaves margin for round-off.
constexpr double kJacobianRelTol = 1e-6;
constexpr double kNumericRelStep = 1e-6;

Eigen::Quaterniond RandomAttitude(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  return ExpQuaternion(Eigen::Vector3d(u(*rng), u(*rng), u(*rng))).normalized();
}

// An attitude whose quaternion components all exceed 0.15 in magnitude: the
// checker's ambient steps are relative to each component, and a component
// near zero would get a step so small that round-off dominates.
Eigen::Quaterniond CheckerAttitude(std::mt19937* rng) {
  for (;;) {
    const Eigen::Quaterniond q = RandomAttitude(rng);
    if (q.coeffs().cwiseAbs().minCoeff() > 0.15) return q;
  }
}

// The cost function seen in the tangent space of its manifold blocks at a
// base point x0: f(Plus(x0, delta)), parameters delta. Its Jacobian at
// delta = 0 is the user Jacobian times PlusJacobian(x0) - exactly what the
// solver uses. Checking this Euclidean function with GradientChecker
// differentiates along the manifold; the checker's own manifold mode
// differentiates the ambient quaternion instead, off the unit sphere, where
// its step control proved unreliable for residuals scaled by 1/sigma ~ 1e6.
class TangentCostFunction : public ceres::CostFunction {
 public:
  TangentCostFunction(const ceres::CostFunction* f,
                      std::vector<const ceres::Manifold*> manifolds,
                      std::vector<std::vector<double>> x0)
      : f_(f), manifolds_(std::move(manifolds)), x0_(std::move(x0)) {
    set_num_residuals(f->num_residuals());
    for (std::size_t i = 0; i < x0_.size(); ++i) {
      mutable_parameter_block_sizes()->push_back(
          manifolds_[i] ? manifolds_[i]->TangentSize()
                        : static_cast<int>(x0_[i].size()));
    }
  }
  bool Evaluate(double const* const* delta, double* residuals,
                double** jacobians) const override {
    const std::size_t n = x0_.size();
    std::vector<std::vector<double>> x(n), jamb(n);
    std::vector<const double*> xp(n);
    std::vector<double*> jp(n, nullptr);
    for (std::size_t i = 0; i < n; ++i) {
      x[i].resize(x0_[i].size());
      if (manifolds_[i]) {
        manifolds_[i]->Plus(x0_[i].data(), delta[i], x[i].data());
      } else {
        for (std::size_t k = 0; k < x[i].size(); ++k) x[i][k] = delta[i][k];
      }
      xp[i] = x[i].data();
      if (jacobians && jacobians[i]) {
        jamb[i].resize(num_residuals() * x[i].size());
        jp[i] = jamb[i].data();
      }
    }
    if (!f_->Evaluate(xp.data(), residuals, jacobians ? jp.data() : nullptr))
      return false;
    if (!jacobians) return true;
    for (std::size_t i = 0; i < n; ++i) {
      if (!jacobians[i]) continue;
      const int amb = static_cast<int>(x[i].size());
      if (!manifolds_[i]) {
        std::copy(jamb[i].begin(), jamb[i].end(), jacobians[i]);
        continue;
      }
      const int tan = manifolds_[i]->TangentSize();
      std::vector<double> pj(amb * tan);
      manifolds_[i]->PlusJacobian(x[i].data(), pj.data());
      for (int r = 0; r < num_residuals(); ++r) {
        for (int c = 0; c < tan; ++c) {
          double v = 0.0;
          for (int k = 0; k < amb; ++k)
            v += jamb[i][r * amb + k] * pj[k * tan + c];
          jacobians[i][r * tan + c] = v;
        }
      }
    }
    return true;
  }

 private:
  const ceres::CostFunction* f_;
  std::vector<const ceres::Manifold*> manifolds_;
  std::vector<std::vector<double>> x0_;
};

void ExpectGradientsOk(const ceres::CostFunction* f,
                       const std::vector<const ceres::Manifold*>& manifolds,
                       std::vector<std::vector<double>>& params) {
  TangentCostFunction g(f, manifolds, params);
  std::vector<std::vector<double>> delta;
  for (std::size_t i = 0; i < params.size(); ++i) {
    delta.push_back(manifolds[i]
                        ? std::vector<double>(manifolds[i]->TangentSize(), 0.0)
                        : params[i]);
  }
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = kNumericRelStep;
  const std::vector<const ceres::Manifold*> euclidean(params.size(), nullptr);
  ceres::GradientChecker checker(&g, &euclidean, nd);
  std::vector<double*> ptrs;
  for (auto& p : delta) ptrs.push_back(p.data());
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(ptrs.data(), kJacobianRelTol, &results))
      << results.error_log;
}

std::vector<double> QVec(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}

// A tumbling sample stream (exact increments of a known history).
std::vector<ImuSample> TumblingSamples(double rate_hz, int n,
                                       Eigen::Vector3d bias_c,
                                       Eigen::Vector3d scale) {
  std::vector<ImuSample> s(n);
  const double dt = 1.0 / rate_hz;
  auto C_of = [](double t) {
    return EulerToRotation(0.3 * std::sin(0.7 * t), 0.2 * std::cos(1.1 * t),
                           1.5 * t);
  };
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d dR = C_of(i * dt).transpose() * C_of((i + 1) * dt);
    const Eigen::Vector3d w_c = CaseToBody() * LogSO3(Matrix3<double>(dR)) / dt;
    s[i].time_s = i * dt;
    s[i].omega_ib_c_rad_s =
        (Eigen::Vector3d::Ones() + scale).cwiseProduct(w_c) + bias_c;
  }
  return s;
}

TEST(BatchFactors, GyroBetweenGradient) {
  std::mt19937 rng(3);
  const auto samples =
      TumblingSamples(100.0, 40, Eigen::Vector3d(1e-5, -2e-5, 3e-6),
                      Eigen::Vector3d(1e-4, -2e-4, 5e-5));
  const PreintegratedRotation pre = Preintegrate(
      samples, 0, 30, 100.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  std::unique_ptr<ceres::CostFunction> f(
      GyroBetweenFactor::Create(&pre, EarthRateNed(0.8), 1e-6));
  So3LeftManifold so3;
  const Eigen::Vector3d w_ie = EarthRateNed(0.8);
  for (int trial = 0; trial < 5; ++trial) {
    // q_k1 near the prediction Exp(-w dt) q_k dR (residual of a few sigma).
    const Eigen::Quaterniond q_k = CheckerAttitude(&rng);
    const Eigen::Quaterniond q_k1 =
        ExpQuaternion(Eigen::Vector3d(-w_ie * pre.dt_s)) * q_k * pre.delta_q_b *
        ExpQuaternion(Eigen::Vector3d(3e-6, -2e-6, 1e-6));
    std::vector<std::vector<double>> params = {
        QVec(q_k), QVec(q_k1), {2e-5, -1e-5, 4e-6}, {3e-4, -1e-4, 2e-4}};
    ExpectGradientsOk(f.get(), {&so3, &so3, nullptr, nullptr}, params);
  }
}

// GyroResidual as it was written with Jet constants (T(c) * x, M.cast<T>()
// products): the reference its Jet path must equal bit for bit.
struct ReferenceGyroBetween {
  const PreintegratedRotation* pre;
  Eigen::Quaterniond q_earth;
  double sqrt_info;
  template <typename T>
  bool operator()(const T* q_k_raw, const T* q_k1_raw, const T* bias_raw,
                  const T* scale_raw, T* residual) const {
    const Eigen::Quaternion<T> q_k =
        Eigen::Map<const Eigen::Quaternion<T>>(q_k_raw).normalized();
    const Eigen::Quaternion<T> q_k1 =
        Eigen::Map<const Eigen::Quaternion<T>>(q_k1_raw).normalized();
    const Eigen::Map<const Vector3<T>> bias_c(bias_raw), scale(scale_raw);
    const Vector3<T> correction =
        pre->d_bias.cast<T>() * (bias_c - pre->bias_lin_c_rad_s.cast<T>()) +
        pre->d_scale.cast<T>() * (scale - pre->scale_lin.cast<T>());
    const Eigen::Quaternion<T> q_meas =
        pre->delta_q_b.cast<T>() * ExpQuaternion(correction);
    const Eigen::Quaternion<T> q_pred =
        q_k.conjugate() * q_earth.cast<T>() * q_k1;
    const Vector3<T> r =
        LogQuaternion(Eigen::Quaternion<T>(q_meas.conjugate() * q_pred));
    for (int i = 0; i < 3; ++i) residual[i] = T(sqrt_info) * r(i);
    return true;
  }
};

TEST(BatchFactors, GyroResidualKeepsTheBitsOfJetConstants) {
  // Residuals and Jacobians of GyroBetweenFactor, as Ceres evaluates them,
  // against the reference: every bit, the signs of zero derivatives too
  // (d_scale zero, as when the scale is not estimated, and exact zeros in
  // d_bias and in the parameters).
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 9);
  int compared = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    PreintegratedRotation pre;
    pre.dt_s = 0.1 + std::abs(u(rng));
    pre.delta_q_b = RandomAttitude(&rng);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        pre.d_bias(i, j) = pick(rng) == 0 ? 0.0 : u(rng) * pre.dt_s;
        pre.d_scale(i, j) = trial % 3 == 0 ? 0.0 : u(rng) * 1e-2;
      }
      pre.bias_lin_c_rad_s(i) = u(rng) * 1e-4;
      pre.scale_lin(i) = trial % 3 == 0 ? 0.0 : u(rng) * 1e-4;
    }
    const Eigen::Vector3d omega(u(rng) * 1e-4, u(rng) * 1e-4, u(rng) * 1e-4);
    const double sigma = 1e-6 * (1.0 + std::abs(u(rng)));
    std::unique_ptr<ceres::CostFunction> fast(
        GyroBetweenFactor::Create(&pre, omega, sigma));
    ceres::AutoDiffCostFunction<ReferenceGyroBetween, 3, 4, 4, 3, 3> reference(
        new ReferenceGyroBetween{
            &pre, ExpQuaternion(Eigen::Vector3d(omega * pre.dt_s)),
            1.0 / sigma});
    // Parameters near the measurement (small residuals) or anywhere.
    const Eigen::Quaterniond qa = RandomAttitude(&rng);
    const Eigen::Quaterniond qb = trial % 2 == 0
                                      ? Eigen::Quaterniond(qa * pre.delta_q_b)
                                      : RandomAttitude(&rng);
    double q_k[4] = {qa.x(), qa.y(), qa.z(), qa.w()};
    double q_k1[4] = {qb.x() * 1.3, qb.y() * 1.3, qb.z() * 1.3, qb.w() * 1.3};
    double bias[3], scale[3];
    for (int i = 0; i < 3; ++i) {
      bias[i] = pick(rng) == 0 ? 0.0 : u(rng) * 1e-4;
      scale[i] = pick(rng) == 0 ? 0.0 : u(rng) * 1e-4;
    }
    const double* params[4] = {q_k, q_k1, bias, scale};
    double r_fast[3], r_ref[3];
    double j_fast[4][12] = {}, j_ref[4][12] = {};  // blocks 2, 3: 9 used
    double* jf[4] = {j_fast[0], j_fast[1], j_fast[2], j_fast[3]};
    double* jr[4] = {j_ref[0], j_ref[1], j_ref[2], j_ref[3]};
    ASSERT_TRUE(fast->Evaluate(params, r_fast, jf));
    ASSERT_TRUE(reference.Evaluate(params, r_ref, jr));
    EXPECT_EQ(std::memcmp(r_fast, r_ref, sizeof(r_fast)), 0) << trial;
    EXPECT_EQ(std::memcmp(j_fast, j_ref, sizeof(j_fast)), 0) << trial;
    // Without Jacobians (the double path).
    ASSERT_TRUE(fast->Evaluate(params, r_fast, nullptr));
    ASSERT_TRUE(reference.Evaluate(params, r_ref, nullptr));
    EXPECT_EQ(std::memcmp(r_fast, r_ref, sizeof(r_fast)), 0) << trial;
    ++compared;
  }
  EXPECT_EQ(compared, 2000);
}

TEST(BatchFactors, GyroStaticGradient) {
  std::mt19937 rng(4);
  const auto samples = TumblingSamples(100.0, 120, Eigen::Vector3d(1e-5, 0, 0),
                                       Eigen::Vector3d::Zero());
  const PreintegratedRotation pre = Preintegrate(
      samples, 0, 100, 100.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  std::unique_ptr<ceres::CostFunction> f(
      GyroStaticFactor::Create(&pre, EarthRateNed(0.8), 2e-6));
  So3LeftManifold so3;
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<std::vector<double>> params = {
        QVec(CheckerAttitude(&rng)), {1e-5, 2e-5, -3e-5}, {1e-4, 0, -1e-4}};
    ExpectGradientsOk(f.get(), {&so3, nullptr, nullptr}, params);
  }
}

TEST(BatchFactors, StaticAccelGradientAndZeroAtTruth) {
  std::mt19937 rng(5);
  So3LeftManifold so3;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Quaterniond q = RandomAttitude(&rng);
    const Eigen::Vector3d f_c =
        CaseToBody() * (q.conjugate() * Eigen::Vector3d(0, 0, -9.81));
    std::unique_ptr<ceres::CostFunction> f(
        StaticAccelFactor::Create(f_c, 1e-5));
    std::vector<std::vector<double>> params = {QVec(q)};
    double r[2];
    const double* p[] = {params[0].data()};
    ASSERT_TRUE(f->Evaluate(p, r, nullptr));
    EXPECT_NEAR(r[0], 0.0, 1e-9);
    EXPECT_NEAR(r[1], 0.0, 1e-9);
    // In the tangent space the heading column is structurally zero (the
    // accelerometers are blind to heading), which a relative comparison
    // cannot judge; check the ambient Jacobian, and the zero column here.
    std::vector<std::vector<double>> perturbed = {
        QVec(ExpQuaternion(Eigen::Vector3d(1e-3, -2e-3, 0.5)) * q)};
    ExpectGradientsOk(f.get(), {nullptr}, perturbed);
    double J[8];
    double* jac[] = {J};
    const double* pp[] = {perturbed[0].data()};
    ASSERT_TRUE(f->Evaluate(pp, r, jac));
    double PJ[12];
    so3.PlusJacobian(perturbed[0].data(), PJ);
    for (int row = 0; row < 2; ++row) {
      double heading_col = 0.0;
      for (int i = 0; i < 4; ++i) heading_col += J[row * 4 + i] * PJ[i * 3 + 2];
      EXPECT_NEAR(heading_col, 0.0, 1e-9);
    }
  }
}

TEST(BatchFactors, StaticAccelResidualIsTiltOverSigma) {
  // Level truth, attitude rolled by 1e-4 rad: |r| = 1e-4 / sigma.
  const Eigen::Vector3d f_c(0, 0, 9.81);
  std::unique_ptr<ceres::CostFunction> f(StaticAccelFactor::Create(f_c, 1e-5));
  const Eigen::Quaterniond q = ExpQuaternion(Eigen::Vector3d(1e-4, 0, 0));
  std::vector<double> qv = QVec(q);
  const double* p[] = {qv.data()};
  double r[2];
  ASSERT_TRUE(f->Evaluate(p, r, nullptr));
  EXPECT_NEAR(std::hypot(r[0], r[1]), 10.0, 1e-6);
}

TEST(BatchFactors, AcGradientAndZeroAtTruth) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> tilt(-0.03, 0.03), any(-3.0, 3.0);
  So3LeftManifold so3;
  for (int trial = 0; trial < 10; ++trial) {
    // Large tilts (the model holds for any pose the sight line can meet)
    // keep all quaternion components away from zero, see CheckerAttitude.
    Eigen::Quaterniond q;
    do {
      q = EulerToQuaternion(EulerZyx{20 * tilt(rng), 20 * tilt(rng), any(rng)});
    } while (q.coeffs().cwiseAbs().minCoeff() < 0.15);
    const double delta = any(rng), eps = tilt(rng), o = any(rng),
                 v = GonToRad(99.5);
    double a = 0.0;
    ASSERT_TRUE(AutocollimationAzimuth(Eigen::Matrix3d(q.toRotationMatrix()),
                                       delta, eps, v, &a));
    const double hz = WrapRad0To2Pi(a - o);
    std::unique_ptr<ceres::CostFunction> f(
        AcFactor::Create(hz, v, MgonToRad(0.5)));
    std::vector<std::vector<double>> params = {QVec(q), {delta}, {eps}, {o}};
    std::vector<const double*> p;
    for (auto& x : params) p.push_back(x.data());
    double r = 1.0;
    ASSERT_TRUE(f->Evaluate(p.data(), &r, nullptr));
    EXPECT_NEAR(r, 0.0, 1e-6);       // 1e-6 sigma = 5e-7 mgon
    params[3][0] += MgonToRad(1.0);  // 1 mgon off: residual 2 sigma
    p[3] = params[3].data();
    ASSERT_TRUE(f->Evaluate(p.data(), &r, nullptr));
    EXPECT_NEAR(r, 2.0, 1e-6);
    ExpectGradientsOk(f.get(), {&so3, nullptr, nullptr, nullptr}, params);
  }
}

TEST(BatchFactors, AcWrapsAtZero) {
  // Hz + o just below 2 pi against an azimuth just above 0.
  const Eigen::Quaterniond q =
      EulerToQuaternion(EulerZyx{0, 0, MgonToRad(0.2)});
  std::unique_ptr<ceres::CostFunction> f(AcFactor::Create(
      2 * kPi - MgonToRad(0.3), GonToRad(100), MgonToRad(0.5)));
  std::vector<double> qv = QVec(q), d{0.0}, e{0.0}, o{0.0};
  const double* p[] = {qv.data(), d.data(), e.data(), o.data()};
  double r = 0.0;
  ASSERT_TRUE(f->Evaluate(p, &r, nullptr));
  EXPECT_NEAR(r, -1.0, 1e-6);  // (-0.3 - 0.2) mgon / 0.5 mgon
}

TEST(BatchFactors, PriorGradient) {
  std::unique_ptr<ceres::CostFunction> f(PriorFactor<3>::Create(
      Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0.2, 0.3)));
  std::vector<std::vector<double>> params = {{1.1, 2.4, 2.7}};
  const double* p[] = {params[0].data()};
  double r[3];
  ASSERT_TRUE(f->Evaluate(p, r, nullptr));
  EXPECT_NEAR(r[0], 1.0, 1e-12);
  EXPECT_NEAR(r[1], 2.0, 1e-12);
  EXPECT_NEAR(r[2], -1.0, 1e-12);
  ExpectGradientsOk(f.get(), {nullptr}, params);
}

TEST(BatchFactors, ManifoldPlusMinusRoundTripAndJacobians) {
  std::mt19937 rng(8);
  So3LeftManifold so3;
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<double> x = QVec(RandomAttitude(&rng));
    const double d[3] = {u(rng), u(rng), u(rng)};
    double y[4], back[3];
    so3.Plus(x.data(), d, y);
    so3.Minus(y, x.data(), back);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(back[k], d[k], test::kRotationTolRad);
    // Heading: phi = (0, 0, t) adds t to the yaw of a level attitude.
    // Jacobians: Minus * Plus = I, and Plus against finite differences.
    double jp[12], jm[12];
    so3.PlusJacobian(x.data(), jp);
    so3.MinusJacobian(x.data(), jm);
    const Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> JP(jp);
    const Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> JM(jm);
    EXPECT_TRUE((JM * JP).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    const double h = 1e-7;
    for (int k = 0; k < 3; ++k) {
      double dp[3] = {0, 0, 0}, dm[3] = {0, 0, 0}, yp[4], ym[4];
      dp[k] = h;
      dm[k] = -h;
      so3.Plus(x.data(), dp, yp);
      so3.Plus(x.data(), dm, ym);
      for (int r = 0; r < 4; ++r)
        EXPECT_NEAR((yp[r] - ym[r]) / (2 * h), JP(r, k), 1e-8);
    }
  }
  const std::vector<double> level =
      QVec(EulerToQuaternion(EulerZyx{0, 0, 0.3}));
  const double dz[3] = {0, 0, 0.1};
  double y[4];
  so3.Plus(level.data(), dz, y);
  EXPECT_NEAR(
      QuaternionToEuler(Eigen::Quaterniond(y[3], y[0], y[1], y[2])).yaw_rad,
      0.4, 1e-14);
}

TEST(BatchPreintegration, MatchesExactHistoryWithEarthRotation) {
  // The synthetic ride's gyro samples are the exact increments of its
  // attitude history; the pre-integrated knot-to-knot rotation must
  // reproduce C(t_k)^T Exp(w_ie dt) C(t_k+1) for any knot spacing.
  test::SyntheticConfig c;
  c.gyro_noise = c.accel_noise = c.ac_noise = false;
  c.rate_hz = 250.0;
  c.static_s = 2.0;
  c.ride_s = 10.0;
  const SetData set = test::MakeSyntheticSet(c, "exact");
  const Eigen::Vector3d bias_c = c.bias_c_deg_per_h * DegPerHToRadPerS(1.0);
  const Eigen::Vector3d w_ie = EarthRateNed(DegToRad(c.latitude_deg));
  for (std::size_t step : {1, 25, 250, 1000}) {
    for (std::size_t a = 400; a + step <= 3000; a += 333) {
      const PreintegratedRotation p = Preintegrate(
          set.samples, a, a + step, c.rate_hz, bias_c, Eigen::Vector3d::Zero());
      const double ta = set.samples[a].time_s, tb = ta + p.dt_s;
      const Eigen::Matrix3d expected =
          test::SyntheticAttitude(c, ta).transpose() *
          ExpSO3(Eigen::Vector3d(w_ie * p.dt_s)) *
          test::SyntheticAttitude(c, tb);
      const Eigen::Vector3d err = LogSO3(Matrix3<double>(
          Eigen::Matrix3d(p.delta_q_b.toRotationMatrix()).transpose() *
          expected));
      EXPECT_LT(err.norm(), 1e-11) << "step " << step << " at " << a;
    }
  }
}

TEST(BatchPreintegration, SharedSineAndCosineKeepTheBits) {
  // ExpAndRightJacobianSO3 (Preintegrate's) against ExpSO3 and
  // RightJacobianSO3 called one after the other, each with its own sine
  // and cosine: angles from 1e-9 rad (the small-angle branches) to 1 rad.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    const double size = std::pow(10.0, -9.0 + 9.0 * (k % 97) / 96.0);
    const Eigen::Vector3d phi =
        Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * size;
    Eigen::Matrix3d exp, jr;
    ExpAndRightJacobianSO3(phi, &exp, &jr);
    const Eigen::Matrix3d exp_expected = ExpSO3(phi);
    const Eigen::Matrix3d jr_expected = RightJacobianSO3(phi);
    ASSERT_EQ(std::memcmp(exp.data(), exp_expected.data(), sizeof(exp)), 0)
        << k;
    ASSERT_EQ(std::memcmp(jr.data(), jr_expected.data(), sizeof(jr)), 0) << k;
  }
}

TEST(BatchPreintegration, FirstOrderJacobiansMatchReintegration) {
  const auto samples = TumblingSamples(250.0, 2600, Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d::Zero());
  const Eigen::Vector3d b0(1e-5, -1e-5, 2e-5), s0(1e-4, 0, -1e-4);
  const PreintegratedRotation p = Preintegrate(samples, 0, 2500, 250.0, b0, s0);
  // A bias change of 1 deg/h and a scale change of 100 ppm over 10 s of
  // tumbling: the first-order update must agree with re-integration to
  // second order, |J d|^2 ~ (5e-5 + 1.5e-3)^2 ~ 2e-6 rad.
  const Eigen::Vector3d db =
      Eigen::Vector3d(1, -1, 0.5) * DegPerHToRadPerS(1.0);
  const Eigen::Vector3d ds(1e-4, -1e-4, 1e-4);
  const PreintegratedRotation p2 =
      Preintegrate(samples, 0, 2500, 250.0, b0 + db, s0 + ds);
  const Eigen::Quaterniond q_lin =
      p.delta_q_b * ExpQuaternion(p.Correction(b0 + db, s0 + ds));
  const double err =
      LogQuaternion(Eigen::Quaterniond(q_lin.conjugate() * p2.delta_q_b))
          .norm();
  const double first =
      LogQuaternion(Eigen::Quaterniond(p.delta_q_b.conjugate() * p2.delta_q_b))
          .norm();
  EXPECT_GT(first, 1e-4);        // the change is real
  EXPECT_LT(err, 5e-3 * first);  // and the update removes it to second order
  // Bias only (the size of realistic bias corrections): far tighter.
  const PreintegratedRotation p3 =
      Preintegrate(samples, 0, 2500, 250.0, b0 + db, s0);
  const Eigen::Quaterniond q3 =
      p.delta_q_b * ExpQuaternion(p.Correction(b0 + db, s0));
  EXPECT_LT(
      LogQuaternion(Eigen::Quaterniond(q3.conjugate() * p3.delta_q_b)).norm(),
      1e-9);
}

}  // namespace
}  // namespace batch
}  // namespace azt
