#include "sim/truck/terrain.h"

#include <cmath>
#include <complex>
#include <utility>

#include "core/angles.h"
#include "core/rng.h"

namespace adt::sim {
namespace {

// Gradient (dh/dx, dh/dy) of the kind's surface.
Eigen::Vector2d KindGradient(const TerrainOptions& t, double x, double y) {
  switch (t.kind) {
    case TerrainKind::kFlat:
      return Eigen::Vector2d::Zero();
    case TerrainKind::kSlope: {
      const double g = t.slope_grade_pct / 100.0;
      const double d = DegToRad(t.slope_direction_deg);
      return Eigen::Vector2d(g * std::cos(d), g * std::sin(d));
    }
    case TerrainKind::kHeightfield: {
      const double k = 2.0 * kPi / t.heightfield_wavelength_m;
      const double a = t.heightfield_amplitude_m;
      return Eigen::Vector2d(a * k * std::cos(k * x) * std::sin(k * y), a * k * std::sin(k * x) * std::cos(k * y));
    }
  }
  return Eigen::Vector2d::Zero();
}

// The crossfall plane's gradient: rising to the left of the ascent direction.
Eigen::Vector2d CrossfallGradient(const TerrainOptions& t) {
  const double c = t.crossfall_pct / 100.0;
  const double d = DegToRad(t.slope_direction_deg);
  return Eigen::Vector2d(-c * std::sin(d), c * std::cos(d));
}

Eigen::Vector2d BaseGradient(const TerrainOptions& t, double x, double y) {
  Eigen::Vector2d g = KindGradient(t, x, y);
  if (t.crossfall_pct != 0.0) g += CrossfallGradient(t);
  return g;
}

// The block's profile along one axis: 1 on the flat top, 0 outside, a C1 cubic on the edges.
// Returns the value and writes its derivative.
double BlockProfile(double u, double half, double ramp, double* d) {
  const double a = std::abs(u);
  if (a <= half) {
    *d = 0.0;
    return 1.0;
  }
  if (a >= half + ramp) {
    *d = 0.0;
    return 0.0;
  }
  const double s = 1.0 - (a - half) / ramp;  // 1 at the top's edge, 0 at the foot
  *d = -(6.0 * s * (1.0 - s) / ramp) * (u < 0 ? -1.0 : 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// Height of the block and its gradient.
double Bump(const TerrainOptions& t, double x, double y, Eigen::Vector2d* grad) {
  if (t.bump_height_m == 0.0) {
    grad->setZero();
    return 0.0;
  }
  double dx, dy;
  const double half = 0.5 * t.bump_size_m;
  const double px = BlockProfile(x - t.bump_x_m, half, t.bump_ramp_m, &dx);
  const double py = BlockProfile(y - t.bump_y_m, half, t.bump_ramp_m, &dy);
  *grad = t.bump_height_m * Eigen::Vector2d(dx * py, px * dy);
  return t.bump_height_m * px * py;
}

// In-place radix-2 inverse (e^{+i...}, unnormalised) complex FFT of n = 2^m contiguous values;
// twiddle[j] = e^{+i 2 pi j / n} for j < n / 2.
void InverseFft(std::complex<double>* a, int n, const std::vector<std::complex<double>>& twiddle) {
  for (int i = 1, j = 0; i < n; ++i) {
    int bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (int len = 2; len <= n; len <<= 1) {
    const int step = n / len;
    for (int i = 0; i < n; i += len) {
      for (int k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k];
        const std::complex<double> v = a[i + k + len / 2] * twiddle[static_cast<std::size_t>(k) * step];
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

// Catmull-Rom weights of the four nodes around t in [0, 1) and their derivatives in t.
void CatmullRom(double t, double w[4], double dw[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
  w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
  w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
  dw[0] = 0.5 * (-3.0 * t2 + 4.0 * t - 1.0);
  dw[1] = 0.5 * (9.0 * t2 - 10.0 * t);
  dw[2] = 0.5 * (-9.0 * t2 + 8.0 * t + 1.0);
  dw[3] = 0.5 * (3.0 * t2 - 2.0 * t);
}

}  // namespace

double Iso8608Gd0(RoughnessClass c) {
  switch (c) {
    case RoughnessClass::kNone:
      return 0.0;
    case RoughnessClass::kA:
      return 16e-6;
    case RoughnessClass::kB:
      return 64e-6;
    case RoughnessClass::kC:
      return 256e-6;
    case RoughnessClass::kD:
      return 1024e-6;
    case RoughnessClass::kE:
      return 4096e-6;
  }
  return 0.0;
}

Terrain::Terrain(const TerrainOptions& options) : options_(options) {
  if (options_.iso8608_class == RoughnessClass::kNone) return;
  const int n = options_.iso8608_grid_points;
  n_ = n;
  const double dk = 1.0 / options_.iso8608_period_m();  // harmonic spacing, cycles/m
  const double lo = options_.iso8608_min_cycles_per_m;
  const double hi = options_.iso8608_max_cycles_per_m;
  // Two-sided 2-D PSD S2(k) = a |k|^-3: its integral across a line, a * 2 / n^2 two-sided, is the
  // one-sided Gd(n) = Gd(n0) n0^2 / n^2 for a = Gd(n0) n0^2 / 4.
  const double a = Iso8608Gd0(options_.iso8608_class) * kIso8608N0CyclesPerM * kIso8608N0CyclesPerM / 4.0;
  std::vector<std::complex<double>> spectrum(static_cast<std::size_t>(n) * n);
  RandomStream rng(options_.iso8608_seed, "terrain/iso8608");
  for (int j = 0; j < n; ++j) {
    const double ky = (j <= n / 2 ? j : j - n) * dk;
    for (int i = 0; i < n; ++i) {
      const double kx = (i <= n / 2 ? i : i - n) * dk;
      const double re = rng.Normal();
      const double im = rng.Normal();
      const double k = std::hypot(kx, ky);
      if (k < lo || k > hi) continue;
      // h = Re(sum c e^{i 2 pi k.x}) has variance sum E|c|^2 / 2 = sum S2 dk^2.
      const double sigma = std::sqrt(a * dk * dk / (k * k * k));
      spectrum[static_cast<std::size_t>(j) * n + i] = std::complex<double>(sigma * re, sigma * im);
    }
  }
  // Twiddles computed directly, not by recurrence: no rounding drift along long transforms.
  std::vector<std::complex<double>> twiddle(static_cast<std::size_t>(n / 2));
  for (int j = 0; j < n / 2; ++j) twiddle[j] = std::polar(1.0, 2.0 * kPi * j / n);
  // Rows first, skipping the rows outside the band (|ky| > max: all zero, and so their transform);
  // then the columns, each copied to a contiguous buffer.
  for (int j = 0; j < n; ++j) {
    if (std::abs((j <= n / 2 ? j : j - n) * dk) > hi) continue;
    InverseFft(&spectrum[static_cast<std::size_t>(j) * n], n, twiddle);
  }
  grid_.resize(spectrum.size());
  std::vector<std::complex<double>> column(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) column[j] = spectrum[static_cast<std::size_t>(j) * n + i];
    InverseFft(column.data(), n, twiddle);
    for (int j = 0; j < n; ++j) grid_[static_cast<std::size_t>(j) * n + i] = column[j].real();
  }
}

double Terrain::Roughness(double x_m, double y_m, Eigen::Vector2d* grad) const {
  if (n_ == 0) {
    if (grad) grad->setZero();
    return 0.0;
  }
  const double h = options_.iso8608_grid_spacing_m;
  const double u = x_m / h, v = y_m / h;
  const double fu = std::floor(u), fv = std::floor(v);
  double wx[4], dwx[4], wy[4], dwy[4];
  CatmullRom(u - fu, wx, dwx);
  CatmullRom(v - fv, wy, dwy);
  // Periodic indices of the 4 x 4 nodes around (u, v).
  auto wrap = [n = n_](double f, int k) {
    const long long i = (static_cast<long long>(f) + k - 1) % n;
    return static_cast<int>(i < 0 ? i + n : i);
  };
  double z = 0.0, dzdu = 0.0, dzdv = 0.0;
  for (int b = 0; b < 4; ++b) {
    const double* row = &grid_[static_cast<std::size_t>(wrap(fv, b)) * n_];
    double r = 0.0, dr = 0.0;
    for (int c = 0; c < 4; ++c) {
      const double g = row[wrap(fu, c)];
      r += wx[c] * g;
      dr += dwx[c] * g;
    }
    z += wy[b] * r;
    dzdu += wy[b] * dr;
    dzdv += dwy[b] * r;
  }
  if (grad) *grad = Eigen::Vector2d(dzdu / h, dzdv / h);
  return z;
}

double Terrain::Height(double x_m, double y_m) const {
  const double z = TerrainHeight(options_, x_m, y_m);
  return n_ == 0 ? z : z + Roughness(x_m, y_m);
}

Eigen::Vector3d Terrain::Normal(double x_m, double y_m) const {
  if (n_ == 0) return TerrainNormal(options_, x_m, y_m);
  Eigen::Vector2d g_bump, g_rough;
  Bump(options_, x_m, y_m, &g_bump);
  Roughness(x_m, y_m, &g_rough);
  const Eigen::Vector2d g = BaseGradient(options_, x_m, y_m) + g_bump + g_rough;
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

double TerrainHeight(const TerrainOptions& t, double x, double y) {
  Eigen::Vector2d unused;
  return BaseHeight(t, x, y) + Bump(t, x, y, &unused);
}

double BaseHeight(const TerrainOptions& t, double x, double y) {
  double z = 0.0;
  switch (t.kind) {
    case TerrainKind::kFlat:
      break;
    case TerrainKind::kSlope: {
      const Eigen::Vector2d g = KindGradient(t, x, y);
      z = g.x() * x + g.y() * y;
      break;
    }
    case TerrainKind::kHeightfield: {
      const double k = 2.0 * kPi / t.heightfield_wavelength_m;
      z = t.heightfield_amplitude_m * std::sin(k * x) * std::sin(k * y);
      break;
    }
  }
  if (t.crossfall_pct != 0.0) {
    const Eigen::Vector2d c = CrossfallGradient(t);
    z += c.x() * x + c.y() * y;
  }
  return z;
}

Eigen::Vector3d TerrainNormal(const TerrainOptions& t, double x, double y) {
  Eigen::Vector2d g_bump;
  Bump(t, x, y, &g_bump);
  const Eigen::Vector2d g = BaseGradient(t, x, y) + g_bump;
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

}  // namespace adt::sim
