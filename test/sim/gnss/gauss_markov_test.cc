#include "sim/gnss/gauss_markov.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test/sim/gnss/gnss_test_util.h"

namespace adt::gnss {
namespace {

using testing::AutoCorrStdErrorAr1;
using testing::AutoCorrelation;
using testing::SigmaStdErrorAr1;
using testing::StdDev;

TEST(GaussMarkovTest, DecayIsExponentialAndZeroForWhite) {
  EXPECT_DOUBLE_EQ(GaussMarkovDecay(0.05, 10.0), std::exp(-0.005));
  EXPECT_DOUBLE_EQ(GaussMarkovDecay(10.0, 10.0), std::exp(-1.0));
  EXPECT_EQ(GaussMarkovDecay(0.05, 0.0), 0.0);
}

// Sigma and autocorrelation at lag tau from one long run at the given rate.
void CheckSigmaAndLagTau(double rate_hz, double* sigma_out, double* rho_out) {
  const double tau_sec = 10.0;
  const double duration_sec = 100000.0;
  const double dt = 1.0 / rate_hz;
  const std::size_t n = static_cast<std::size_t>(duration_sec * rate_hz);
  GaussMarkov3 gm(Eigen::Vector3d(tau_sec, 2.0 * tau_sec, 0.0), RandomStream(42, "test/gm"));
  std::vector<double> x, y, white;
  for (std::size_t k = 0; k < n; ++k) {
    if (k) gm.Step(dt);
    const Eigen::Vector3d v = gm.Scaled({0.3, 2.0, 1.5});
    x.push_back(v.x());
    y.push_back(v.y());
    white.push_back(v.z());
  }
  const double phi = std::exp(-dt / tau_sec);
  const std::size_t lag = static_cast<std::size_t>(std::lround(tau_sec * rate_hz));
  const double sigma = StdDev(x);
  const double rho = AutoCorrelation(x, lag);
  // 4 standard errors; the sample mean's own uncertainty (variance ~ 2 tau / T) is far smaller.
  EXPECT_NEAR(sigma, 0.3, 4.0 * SigmaStdErrorAr1(0.3, phi, n)) << "rate " << rate_hz;
  EXPECT_NEAR(rho, std::exp(-1.0), 4.0 * AutoCorrStdErrorAr1(phi, lag, n)) << "rate " << rate_hz;
  const double phi_y = std::exp(-dt / (2.0 * tau_sec));
  EXPECT_NEAR(StdDev(y), 2.0, 4.0 * SigmaStdErrorAr1(2.0, phi_y, n));
  EXPECT_NEAR(AutoCorrelation(y, 2 * lag), std::exp(-1.0), 4.0 * AutoCorrStdErrorAr1(phi_y, 2 * lag, n));
  // White axis: sigma exact to sampling error, no correlation at lag 1.
  EXPECT_NEAR(StdDev(white), 1.5, 4.0 * SigmaStdErrorAr1(1.5, 0.0, n));
  EXPECT_NEAR(AutoCorrelation(white, 1), 0.0, 4.0 / std::sqrt(static_cast<double>(n)));
  *sigma_out = sigma;
  *rho_out = rho;
}

TEST(GaussMarkovTest, SigmaAndAutocorrelationAtTauAt5And20Hz) {
  double sigma5, rho5, sigma20, rho20;
  CheckSigmaAndLagTau(5.0, &sigma5, &rho5);
  CheckSigmaAndLagTau(20.0, &sigma20, &rho20);
  // Same statistics at both rates (within the combined 4-sigma of the two estimates).
  const double se_sigma = std::hypot(SigmaStdErrorAr1(0.3, std::exp(-0.2 / 10), 500000),
                                     SigmaStdErrorAr1(0.3, std::exp(-0.05 / 10), 2000000));
  EXPECT_NEAR(sigma5, sigma20, 4.0 * se_sigma);
  const double se_rho =
      std::hypot(AutoCorrStdErrorAr1(std::exp(-0.02), 50, 500000), AutoCorrStdErrorAr1(std::exp(-0.005), 200, 2000000));
  EXPECT_NEAR(rho5, rho20, 4.0 * se_rho);
}

TEST(GaussMarkovTest, StartsFromTheStationaryDistribution) {
  // Across independent streams the initial value has unit variance, and so does the value one
  // short step later (a process started at zero would show variance 1 - e^(-2 dt / tau) ~ 0.01).
  const int n = 20000;
  std::vector<double> first, second;
  for (int s = 0; s < n; ++s) {
    GaussMarkov3 gm(Eigen::Vector3d::Constant(100.0), RandomStream(static_cast<std::uint64_t>(s), "test/gm"));
    first.push_back(gm.unit().x());
    gm.Step(0.5);
    second.push_back(gm.unit().x());
  }
  const double se = SigmaStdErrorAr1(1.0, 0.0, n);
  EXPECT_NEAR(StdDev(first), 1.0, 4.0 * se);
  EXPECT_NEAR(StdDev(second), 1.0, 4.0 * se);
}

TEST(GaussMarkovTest, SameStreamSameSequence) {
  GaussMarkov3 a(Eigen::Vector3d(1, 2, 3), RandomStream(7, "x"));
  GaussMarkov3 b(Eigen::Vector3d(1, 2, 3), RandomStream(7, "x"));
  GaussMarkov3 c(Eigen::Vector3d(1, 2, 3), RandomStream(7, "y"));
  for (int k = 0; k < 100; ++k) {
    a.Step(0.1);
    b.Step(0.1);
    c.Step(0.1);
  }
  EXPECT_EQ(a.unit(), b.unit());
  EXPECT_NE(a.unit(), c.unit());
}

}  // namespace
}  // namespace adt::gnss
