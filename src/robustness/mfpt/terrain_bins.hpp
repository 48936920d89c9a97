// The Markov chain's terrain for the mean first-passage time (Byl & Tedrake 2009): the landing
// height's distribution cut into bins, each with its probability and one height that stands for it.
// Not installed.
#pragma once

#include <vector>

#include "mfpt_options.hpp"

namespace stridemap::robustness_detail {

struct TerrainBins {
  std::vector<double> h;      // the height each bin stands for (m)
  std::vector<double> p;      // its probability
  std::vector<double> edges;  // bin edges in standard deviations (normal: -inf and +inf outside)
};

// The bins of a terrain of height sd (normal, or uniform of that sd).
TerrainBins make_terrain_bins(double sd, bool uniform, const TerrainBinOptions& options);

// Inverse of the standard normal CDF (Acklam's rational approximation, relative error < 1.2e-9).
double normal_quantile(double p);

}  // namespace stridemap::robustness_detail
