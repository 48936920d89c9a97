// The chain's terrain bins for the mean first-passage time (Byl & Tedrake 2009): Q bins of equal
// probability, each represented by its conditional mean (conditional_mean) or by those means scaled
// so that their variance is sd^2 (variance_matched: the conditional means lose the within-bin
// variance, 3.6% of sd^2 at Q = 11, and the chain then falls too rarely). With split tails each outer
// bin is cut into tail_bins, of equal width out to +-tail_sd and the rest of the tail beyond, each
// with its own probability: the paper's controlled gait falls from the tails that equal-probability
// bins cut off at about 2 sd (docs/mfpt.md).
#include "terrain_bins.hpp"

#include <cmath>

namespace stridemap::robustness_detail {

double normal_quantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double pl = 0.02425;
  if (p < pl) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - pl) return -normal_quantile(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

namespace {

// The equal-probability edges with each outer bin cut into `split` bins: equal widths from its inner
// edge out to +-tail, and the rest of the tail beyond.
std::vector<double> split_tail_edges(const std::vector<double>& edges, int split, double tail) {
  const int Q = int(edges.size()) - 1;
  const double inner = edges[Q - 1];
  std::vector<double> e;
  e.push_back(-INFINITY);
  for (int k = split - 1; k >= 1; --k) e.push_back(-(inner + (tail - inner) * double(k) / double(split - 1)));
  for (int q = 1; q < Q; ++q) e.push_back(edges[q]);
  for (int k = 1; k <= split - 1; ++k) e.push_back(inner + (tail - inner) * double(k) / double(split - 1));
  e.push_back(INFINITY);
  return e;
}

}  // namespace

TerrainBins make_terrain_bins(double sd, bool uniform, const TerrainBinOptions& options) {
  int Q = options.nodes;
  TerrainBins t;
  t.h.resize(static_cast<size_t>(Q));
  t.p.assign(static_cast<size_t>(Q), 1.0 / Q);
  t.edges.resize(static_cast<size_t>(Q + 1));
  const double phi0 = 1.0 / std::sqrt(2.0 * M_PI);
  auto pdf = [&](double z) { return std::isfinite(z) ? phi0 * std::exp(-0.5 * z * z) : 0.0; };
  auto quantile = [&](double c) {
    if (uniform) return std::sqrt(3.0) * (2.0 * c - 1.0);
    return c <= 0.0 ? -INFINITY : c >= 1.0 ? INFINITY : normal_quantile(c);
  };
  for (int q = 0; q <= Q; ++q) t.edges[q] = quantile(double(q) / Q);
  const int split_tails = options.split_tails ? options.tail_bins : 1;
  const bool split = split_tails > 1 && !uniform && Q >= 3;
  if (split) {
    t.edges = split_tail_edges(t.edges, split_tails, options.tail_sd);
    Q = int(t.edges.size()) - 1;
    t.h.assign(size_t(Q), 0.0);
    t.p.assign(size_t(Q), 0.0);
  }
  for (int q = 0; q < Q; ++q) {
    if (uniform) {
      t.h[q] = std::sqrt(3.0) * sd * (2.0 * (q + 0.5) / Q - 1.0);  // bins of a uniform: midpoints are the means
      continue;
    }
    if (split)
      t.p[q] = 0.5 * (std::erfc(-t.edges[q + 1] / std::sqrt(2.0)) - std::erfc(-t.edges[q] / std::sqrt(2.0)));
    t.h[q] = sd * (pdf(t.edges[q]) - pdf(t.edges[q + 1])) / t.p[q];  // E[z | bin] = (pdf(za) - pdf(zb)) / P(bin)
  }
  if (options.variance_matched) {
    double m2 = 0.0;
    for (int q = 0; q < Q; ++q) m2 += t.h[q] * t.h[q] * t.p[q];
    for (double& v : t.h) v *= sd / std::sqrt(m2);
  }
  return t;
}

}  // namespace stridemap::robustness_detail
