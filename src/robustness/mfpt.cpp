// Mean first-passage time on random terrain (Byl & Tedrake, "Metastable walking machines", IJRR 28(8),
// 2009): the expected number of steps walked from the limit cycle before a fall, two ways.
//
// Monte Carlo: robustness.mfpt.samples walks from the cycle, each on its own terrain (its own random
// stream), until a fall or robustness.mfpt.max_steps. Without censored walks the estimate is the mean
// of the steps walked, with a normal-approximation interval mean +- z s / sqrt(n). With censored walks
// it is the geometric maximum-likelihood estimate C / F (C steps walked in all, F falls), the interval
// from Wilson-Hilferty bounds on F (exact enough for F >= 5).
//
// Markov chain (robustness.mfpt.chain = sampled, the default: nodes that are true states, refined
// where the chain's error is, mfpt_sampled.cpp; chain = mesh, below): the one-step map x_{k+1} = P(x_k, h_k) on post-impact states (biped3d: mirrored to
// the starting side, which needs a symmetric gait), h_k the landing height of step k drawn
// independently each step. A post-impact state after uneven ground is off the flat-ground section
// (by a component proportional to h), so the chain state remembers the last terrain node:
//   state (s, qp), s a node of a mesh of d = 1 to 3 coordinates along eigendirections of dP/dx at
//   the cycle (a complex pair: real and imaginary parts): the dominant mode's (mesh_dims 0), or the
//   modes by modulus that fill mesh_dims (robustness.mfpt.mesh nodes per axis of the dominant mode,
//   mesh_minor per axis of the others), qp one of Q terrain nodes,
//   stands for x(s, qp) = P(x* + V s, h_qp), a true post-impact state (stage 1 simulates it);
//   a step from it with terrain node q (probability p_q) falls or walks to x' = P(x(s, qp), h_q)
//   (stage 2 simulates it and keeps x''s mesh coordinates t' = R (x' - x*), R the spectral
//   projection onto the mesh modes), and the chain goes to the state (s', q) spread over the
//   neighbouring mesh nodes by (bi)linear or cubic weights; outside the mesh the walk ends (counted
//   as a fall after the step it walked), plus an absorbing fall state. The walk starts on the cycle.
// Which s' represents x' (robustness.mfpt.reduction):
//   image (the default): the s' whose state has x''s mesh coordinates, F_q(s') = t' with
//     F_q(s) = R (x(s, q) - x*) interpolated over the stage-1 states (Newton on the interpolant).
//     x' and x(s', q) then differ only in the modes off the mesh; the mesh modes' own nonlinear
//     dependence on those is not dropped. Where no s' in the mesh solves it (x' beyond what any
//     stand-in in the mesh reaches, or the inversion fails), the spectral s'.
//   spectral: s' = R (x(s, qp) - x*), the projection of the state the step started from: exact to
//     first order, but the step's dependence on the dropped part of x(s, qp) is lost at second
//     order, and on the compass gait that costs 9% (measured below).
//   regression: spectral with V replaced by the regression of the state on s (tried, not the fix).
// The expected steps before absorption m solve (I - T) m = T 1 (BiCGSTAB, a sparse LU if it fails).
// The mesh spans +- mesh_sigmas standard deviations of the linearised stationary spread
// (x_{k+1} - x* = A (x_k - x*) + b h_k).
//
// The mesh should span every mode a step remembers (the summary's dropped_multiplier: the largest
// multiplier off the mesh; the command prints a note when it is 1% of the dominant or more). The
// compass gait's complex pair (0.58) leaves its third mode (0.13) off a 2-D mesh, and that is what
// its 2-D chain's error below is: the projected Monte Carlo (32000 walks, the Monte Carlo's
// streams; Monte Carlo 41.90 [41.50, 42.30]) gives 43.30 on the 2-D mesh (+3.3%, about 4 standard
// errors of the paired difference) and 41.73 on the 3-D one (mesh_dims 3: -0.4%, inside). The
// 3-D chain (compass gait, height sd 2.5 mm; mesh / mesh_minor / Q):
//   Q = 11:  31/9 44.09   41/7 42.54   51/5 43.05   51/7 42.65   51/9 42.23   51/11 42.44
//   Q = 15:  51/7 41.95   51/9 41.54        Q = 21:  41/9 42.16 (273 s, 4.7 GB on 2 cores)
// At height sd 5 mm (Monte Carlo 9.47 [9.33, 9.61], 8000 walks) neither chain is inside: the 2-D one
// gives 9.15 (51 nodes, Q = 21), the 3-D one 8.04 / 8.64 / 8.93 at 21 / 31 / 41 dominant nodes (7, 7,
// 9 minor; Q = 11, 11, 15), not yet converged in the mesh; the projected Monte Carlos give 9.31 and
// 9.32 (2-D, 3-D; 8000 walks, -1.7%: at this roughness the 3-D reduction is not exact either).
// At 2.5 mm, at Q >= 15 it lies inside the 32000-walk interval, from 41 nodes on the dominant axes and 7 on
// the third; the minor axis converges unevenly (5 to 11 nodes: 43.05, 42.65, 42.23, 42.44), 31
// dominant nodes are too few. Its Q error is about the walker's own: a Monte Carlo on the chain's
// 11 terrain heights (each draw replaced by its bin's node, a local experiment) lives 0.77 steps
// longer on the same 16000 streams (42.84 against 42.07), the 3-D chain at Q = 11 0.5-0.9 above
// the 3-D projected Monte Carlo. Tried for the terrain nodes and not kept: nodes with the normal's
// fourth moment too (h = c1 e + c3 e^3 of the conditional means e): the walker's own figure on
// them moves the other way (40.68 at Q = 11), the chain by the same -1.7 steps at Q = 11 and 21;
// sub-bins (each bin's end states interpolated in the landing height between the nodes): erratic
// in the number of sub-bins (Q = 11: 45.11, 42.66, 42.19, 42.46, 43.20, 43.68, 43.97 at 1, 2, 3, 5,
// 7, 11, 21 sub-bins), the outer sub-bins beyond the outer nodes taking their survival.
// The 2-D mesh leaves the paper's controlled gait (step map: pair 0.69, then 0.167, 3.3e-4) as
// unusable as before; a 3-D mesh raises its chain from 7.8 to 98.8 steps at 15 / 5 nodes, Q = 5
// (Monte Carlo 586 at 1 cm), its stand-ins still falling (end probability above 1 with cubic weights).
// Measured with the image reduction (the defaults: cubic, 51 nodes per axis, Q = 21, nodes; 2-D):
//   compass gait, height sd 2.5 mm: Monte Carlo 42.09 [41.27, 42.92] (8000 walks), 41.90
//   [41.50, 42.30] (32000); projected Monte Carlo (below) 43.11 (8000). Chain:
//     mesh nodes (Q = 21)   31 41.57   51 43.76   71 44.10
//     terrain nodes (51)    11 45.11   21 43.76   31 43.26   (1/Q fit: 42.27 + 31.2 / Q, 0.02 off at 31)
//   simplest walker, height sd 3e-4: Monte Carlo 26.93 [26.25, 27.61] (4000), [26.59, 27.27]
//   (16000); projected 26.77 (4000 walks), 26.79 (16000: inside the interval). Chain:
//     mesh nodes (Q = 21)   31 27.58   51 27.45   71 27.48
//     terrain nodes (51)    11 28.75   21 27.45   31 27.08   (1/Q fit: 26.02 + 30.0 / Q, 0.1 off at 31)
//   So the chain converges in the mesh by 51 nodes (simplest walker by 31) and its terrain-node
//   error falls as about 30/Q steps on both walkers. At the defaults the chain is inside the
//   4000-walk interval on the simplest walker (+1.9%) and 4% above the Monte Carlo on the compass
//   gait (outside its 8000-walk interval). Its limits in Q: 42.3 and 26.0 by the 1/Q fits, 42.2
//   and 26.5 with a 1/Q^2 term through the three points, i.e. within about +1% and -2 to -3% of
//   the Monte Carlo. On the compass gait the projected Monte Carlo (+2.4% at 8000 walks, 1.2
//   standard errors) puts what is left in the reduction (the dropped third multiplier, 0.13,
//   presumably). Splitting the outer bins (Q = 25: the 21 bins with each outer one cut in three)
//   leaves the chain where Q = 21 has it (43.74, 27.50): the 1/Q error is the inner bins', not the
//   tails'. Nor is it the mesh's edge: clamping destinations outside the mesh to its edge instead
//   of ending the walk there (exit probability 0.01 instead of 0.2-0.5) gives 45.91 / 44.44 and
//   27.51 / 26.14 at Q = 11 / 21, the same 1.4 steps between them; nor the switch to the spectral
//   destination (none at all, unconverged inversions kept as they end, clamped: 46.04 / 44.54, a
//   destination continuous in the landing height). A local experiment (not kept) drew the Monte
//   Carlo's heights from the chain's 11 terrain nodes instead (each draw replaced by its bin's
//   node): the exact walks move by +0.9 +- 0.7 steps at Q = 11 (42.84 [42.26, 43.42], 16000 walks,
//   against 41.90 [41.50, 42.30]) and -0.4 +- 0.7 at 21 (41.54), the image-projected ones by
//   +1.5 +- 1.2 at Q = 11 (43.11 -> 44.62, 8000 walks; the chain there: 45.11). So part of the
//   chain's terrain-node error is the walker's own (it lives longer on an 11-valued terrain); how
//   much more the reduction adds is not resolved at these sample sizes (+-2%). The spectral
//   reduction barely moves with Q (38.60 / 38.64). The spectral reduction on the same compass
//   gait: chain 38.6, projected 38.2 (below).
//   Tried and not kept for the terrain nodes (measured before the spectral fallback and the
//   counting of steps that leave the mesh): Gauss-Hermite nodes and weights (51 nodes: 40.1, 44.5,
//   42.0 at Q = 11, 15, 21 with the mesh moving it by 6 steps between 31 and 51: the outer nodes at
//   5-6 sd make states the mesh does not resolve) and bins of equal width in the height (42.4, 43.2
//   at Q = 11, 21). A chain indexed by its states' own mesh coordinates (stand-ins solved with the
//   exact map at every node) failed: the solves from the linear guess do not converge for most
//   nodes off h = 0 (the map is strongly nonlinear 3-4 sd out), and the chain gave 24-30 steps.
//
// The figures below up to "Where the error is" were measured with the spectral reduction and the
// former defaults (linear weights, 31 nodes, Q = 11), and a step leaving the mesh not counted.
// Terrain nodes (robustness.mfpt.node_placement): Q equal-probability bins, each represented by a
// height: its conditional mean (conditional_mean), or those means scaled so that their variance is
// sd^2 (variance_matched, the default). The conditional means lose the within-bin variance (3.6% of
// sd^2 at Q = 11, 1.6% at 21, 0.7% at 41), so the chain is driven by too little noise and falls too
// rarely; that was most of the chain's dependence on Q.
// Fall probability (robustness.mfpt.fall_probability): nodes (the default) counts a state's falling
// nodes, 1/Q each; thresholds (stage 3, an extra sweep) locates where each step's outcome changes in
// the landing height (bisection between adjacent nodes of different outcome to 1e-3 sd, outward from
// surviving outer nodes by doubling up to 8 sd) and takes the exact terrain probability of each bin
// outside the survived set, the survived set being any union of intervals (a bin's surviving part
// walks to its node's destination, or the nearest surviving node's if its own node falls). Measured:
// it changes the chain by 0.01-0.03 steps (0.1%) on both walkers below, 1.4% on the compass gait at
// height sd 1 cm (4.32 against 4.26 steps, Monte Carlo 4.95 [4.83, 5.07]): the falls come from
// states that fall at every height (the simplest walker at 27 nodes, Q = 11: 2585 of 8020 states; compass
// gait at 51 nodes: 8142 of 28612), not from the tails of the height of one step. From the cycle
// itself neither walker falls within 8 sd. Survived sets that are not one interval: simplest walker
// 519 of 8020 states, 516 of them falling at h = 0 exactly and nowhere in +- 5e-4 sd (a fall of
// probability 0 at exactly flat ground, which `nodes` counts as 1/Q); compass gait 97 of 28612
// (51 nodes), 166 of 55452 (71), an inner node failing with invalid_impact over 0.1-0.3 sd.
// The remaining discretisation: a coarse mesh spreads probability (interpolation adds variance);
// the reduction drops the state's deviation off the mesh plane before each step (first order in
// the non-mesh multipliers, 0 for the structural ones).
// Interpolation (robustness.mfpt.interpolation): the end state of a step is spread over the mesh by
// (bi)linear weights (a probability: the chain stays stochastic, but each step adds a spread of order
// h^2, slow mesh convergence), or by Keys' cubic convolution (a = -1/2, exact for quadratics, linear
// next to the mesh edge): the chain's m then interpolates the smooth expected steps to O(h^3) but
// rows may hold negative weights (the linear system is solved all the same).
// Measured, simplest walker, height sd 3e-4, mesh_dims 2, Monte Carlo 26.93 [26.59, 27.27] (16000
// walks; the 400 of the test give 24.54 [22.75, 26.32]), chain at 27 nodes per axis (both tables:
// fall_probability = thresholds; nodes gives 0.01-0.04 steps less, e.g. 28.88 and 23.91 at Q = 11):
//   Q                         11     21     31     41
//   variance_matched, cubic   28.90  26.93  26.71  26.48   (41 nodes, Q = 11: 28.56)
//   variance_matched, linear  23.93  22.57  22.39  22.25
//   conditional_mean, cubic   30.33  27.53
//   conditional_mean, linear  24.76  22.97
// The cubic chain is inside the interval at Q = 21 and 31 but still falls with Q (to about 26.3),
// and 41 mesh nodes lower it by another 0.3 (Q = 11): converged, about 26.0, 2-3% under the interval.
// The linear chain's mesh error (4-5 steps lower) is what the test's agreement rests on.
// Compass gait, height sd 2.5 mm, Monte Carlo 42.09 [41.27, 42.92] (8000 walks), mesh nodes per axis:
//   Q = 11                    31     41     51     71     (Q = 21 at 51 nodes)
//   variance_matched, cubic   40.67         38.60  38.89  38.64
//   variance_matched, linear  31.27         35.47  37.10  35.27
//   conditional_mean, cubic   43.6   41.0   41.2   41.5   39.6
//   conditional_mean, linear  32.8          37.6   39.4   36.1
// With variance-matched nodes the chain no longer moves with Q there (38.60 at Q = 11, 38.64 at 21;
// the conditional means: 41.2, 39.6), so their agreement was a cancellation: their Q error (+2.6
// steps at Q = 11) offset an error of the other sign. Converged in mesh and Q the chain lies about
// 8% under the Monte Carlo interval on the compass gait and 2-3% on the simplest walker: it falls
// too often. Part of it is the reduction (the compass gait's third multiplier, 0.13, is dropped each
// step), measured by a Monte Carlo that applies it: the same 3000 random streams walked with the
// post-impact state projected onto the mesh plane before each step (the fall test from the true
// state, as the chain does) give 40.53 mean steps against 42.79 unprojected, i.e. ~5% of the ~9%; the
// rest is the chain's discretisation of the dynamics (mesh and terrain nodes). Neither the node
// placement nor the thresholds touch the reduction; a mesh over the third mode would. (Linear was
// then kept as the default interpolation; with the image reduction cubic is.)
// Mesh exits (markov_exit_probability, printed): the probability that a walk of the chain from the
// cycle ends by walking to a state outside the mesh, which it counts as a fall (a second solve with
// the same factorisation). Measured: simplest walker as above (cubic, 27 nodes, Q = 11) 0.345 at
// mesh_sigmas 8 (chain 28.88), 0.317 at 12 (28.59); compass gait, sd 2.5 mm, cubic, Q = 11: 0.230
// at 8 sd and 51 nodes (38.57), 0.206 at 12 sd and 75 nodes (38.63), 0.198 at 16 sd and 101 nodes
// (38.63). A fifth to a third of the chain's walks end at the mesh's edge, yet a box twice as wide
// leaves the chain's figure where it was: they leave by a large jump from states next to a fall, and
// would fall next. The box is not the chain's error.
// Where the error is (robustness.mfpt.projected_samples, a Monte Carlo that applies the chain's
// reduction with the exact map and terrain; compass gait as above, 8000 walks, the same streams):
// projected 38.23 against Monte Carlo 42.09 and the chain's 38.57, so on the compass gait the chain's
// error is its reduction (discretisation +0.9%); 24% of the projected walks end because the stand-in
// x* + V R (x - x*) falls where the true state walked (the chain's absorbing "no such state"). On
// the simplest walker (27 nodes, 2-D, cubic, Q = 11, 4000 walks) projected 26.90 against Monte Carlo
// 26.93 [26.25, 27.61] and the chain's 28.88 (20% stand-in falls, cancelled by other effects): there
// the error is the terrain nodes' (the Q table above). Tried for the reduction, not the fix:
//   reduction = regression (V = Sigma R^T (R Sigma R^T)^-1: the dropped modes at their linearised
//     conditional mean; stand-in falls 9%): chain 45.12, projected 43.63, the error changes sign;
//   plus their conditional spread (three-point Gauss-Hermite along the direction that moves the next
//     state most): chain 45.02, no change, not kept;
//   a chain that remembers two terrain nodes (its states stand for P(P(x* + V s, h_a), h_b): the
//     dropped deviation reaches the fall tests through two steps, second order in the dropped
//     multiplier 0.13): 38.98 at 51 nodes (memory 1: 38.57), 41.27 at 31 (40.64), not kept.
// Nor are the stand-ins' falls the error: a projected Monte Carlo that goes on from the true state
// where a stand-in falls gives 38.45 (8000 walks; a local experiment, not kept): those walks would
// have fallen soon. The part of the reduction that costs the compass gait's 9% is the step's
// second-order dependence on the dropped part of the state it starts from: the image reduction
// (top), which keeps it, moves the projected Monte Carlo from 38.2 to 43.1.
// Tried and not kept (branch mfpt-section-experiment): a chain on the legs-pass section (a section
// the landing height does not move, 3-D for both walkers, no terrain memory, no mode dropped). Its
// mesh has one axis two orders thinner than the others at 8 sd (simplest walker 3.4e-4 against
// 0.127 and 0.059; compass gait 0.006 against 1.06 and 0.35: the flat-ground images lie on a curved
// surface, the landing height and the small third multiplier give its thickness), and the surface's
// own curvature over the box (0.03) is 100 times that thickness (a least-squares cubic surface
// leaves 2e-4), so walks left the box by curvature (exit probability 0.84-1.10 at 11-31 nodes, 8-24
// sd; cubic weights, which can be negative, let it pass 1); with the thin axis clamped they still
// left it (0.55-0.75) and the chain did not converge (38.7, 26.4, 28.5 at 11, 21, 31 nodes per
// axis). That chain needs coordinates that follow the curved surface, not the linearised spread.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <map>

#include "measure_common.hpp"
#include "mfpt_sampled.hpp"
#include "stridemap/returnmap/return_map.hpp"

namespace stridemap::robustness_detail {

namespace {

// Inverse of the standard normal CDF (Acklam's rational approximation, relative error < 1.2e-9).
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

}  // namespace

// Stationary covariance of the stable linear recursion e' = L e + w, Cov(w) = B: the fixed point of
// S = L S L^T + B, by iteration from 0 to a relative change of 1e-15.
Eigen::MatrixXd stationary_covariance(const Eigen::MatrixXd& L, const Eigen::MatrixXd& B, int max_iterations) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(L.rows(), L.rows());
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::MatrixXd next = L * S * L.transpose() + B;
    if ((next - S).norm() <= 1e-15 * next.norm()) break;
    S = next;
  }
  return S;
}

// BiCGSTAB (Jacobi-preconditioned) first: with many terrain nodes a row of the mesh chain holds Q x 16
// entries and a sparse LU's fill-in takes minutes and gigabytes (51^2 x 31 states: 40 M entries); the
// LU only if it does not reach its tolerance for every right-hand side.
std::vector<Eigen::VectorXd> solve_chain(const Eigen::SparseMatrix<double, Eigen::RowMajor>& M,
                                         const std::vector<Eigen::VectorXd>& rhs) {
  std::vector<Eigen::VectorXd> sol(rhs.size());
  Eigen::BiCGSTAB<Eigen::SparseMatrix<double, Eigen::RowMajor>> it(M);
  it.setTolerance(1e-13);
  it.setMaxIterations(20000);
  bool ok = true;
  for (size_t k = 0; k < rhs.size() && ok; ++k) {
    sol[k] = it.solve(rhs[k]);
    ok = it.info() == Eigen::Success;
  }
  if (!ok) {
    const Eigen::SparseMatrix<double> Mc = M;  // the LU wants columns
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(Mc);
    for (size_t k = 0; k < rhs.size(); ++k) sol[k] = lu.solve(rhs[k]);
  }
  return sol;
}

namespace {

// Terrain nodes of the Markov chain: Q equal-probability bins, each with its probability, its edges
// (standard units; normal: -inf and +inf outside) and the height h that represents it:
//   conditional_mean: the bin's conditional mean (keeps the mean and puts the outer nodes further out
//     than bin midpoints, but loses the within-bin variance: 3.6% of sd^2 at Q = 11, 1.6% at 21);
//   variance_matched: the conditional means scaled so that their variance is sd^2.
struct TerrainNodes {
  std::vector<double> h, p, edges;
};

// robustness.mfpt.terrain_bins = split_tails (normal heights): each outer bin cut into split_tails
// bins, of equal width from its inner edge out to +- tail sd and the rest of the tail beyond, each
// with its own probability: the tails that equal-probability bins cut off at about 2 sd (21 bins)
// represented. Measured by the Monte Carlo on the nodes against the one on the true terrain (same
// streams): the paper's controlled gait (1 cm) walks 970 steps on 21 equal-probability nodes, 627 on
// those split (4 per tail, 27 nodes), 601 on 41 split, 586 [530, 642] on the true terrain.
TerrainNodes terrain_nodes(double sd, bool uniform, int Q, const std::string& placement, int split_tails = 1,
                           double tail = 4.0) {
  TerrainNodes t;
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
  const bool split = split_tails > 1 && !uniform && Q >= 3;
  if (split) {
    // each outer equal-probability bin cut into split_tails: equal widths from its inner edge out to
    // +- tail sd, and the rest of the tail beyond
    const double inner = t.edges[Q - 1];
    std::vector<double> e;
    e.push_back(-INFINITY);
    for (int k = split_tails - 1; k >= 1; --k) e.push_back(-(inner + (tail - inner) * double(k) / double(split_tails - 1)));
    for (int q = 1; q < Q; ++q) e.push_back(t.edges[q]);
    for (int k = 1; k <= split_tails - 1; ++k) e.push_back(inner + (tail - inner) * double(k) / double(split_tails - 1));
    e.push_back(INFINITY);
    t.edges = e;
    Q = int(e.size()) - 1;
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
  if (placement == "variance_matched") {
    double m2 = 0.0;
    for (int q = 0; q < Q; ++q) m2 += t.h[q] * t.h[q] * t.p[q];
    for (double& v : t.h) v *= sd / std::sqrt(m2);
  }
  return t;
}

// Probability below z (standard units) of the terrain height distribution: normal or uniform.
double height_cdf(double z, bool uniform) {
  if (uniform) return std::clamp((z + std::sqrt(3.0)) / (2.0 * std::sqrt(3.0)), 0.0, 1.0);
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

// Fall thresholds of one step in the landing height z (standard units). `survives(z)` simulates
// the step; `nz`, `node_survives`: the terrain nodes and their (already simulated) outcomes. Between
// two adjacent nodes with different outcomes the change is located by bisection to `resolution`;
// beyond an outer surviving node the search goes outward (doubling) up to `limit` (normal: 8 sd,
// uniform: the support's edge), past which the step counts as surviving. Returns the survived set as
// intervals [a0, b0, a1, b1, ...] (an endpoint at +-limit: survives to the end of the support). One
// change between adjacent nodes is assumed; the set need not be one interval.
std::vector<double> survived_intervals(const std::function<bool(double)>& survives, const std::vector<double>& nz,
                                       const std::vector<char>& node_survives, double limit, double resolution) {
  std::vector<std::pair<double, bool>> pts;  // (z, survives), increasing z
  const size_t Q = nz.size();
  auto outward = [&](double z0, double dir) {  // from a surviving outer node: first fall, or the limit
    std::vector<std::pair<double, bool>> out;
    double z = z0;
    while (true) {
      const double zn = dir * std::min(limit, std::max(2.0 * std::abs(z), std::abs(z) + 0.5));
      const bool ok = survives(zn);
      out.emplace_back(zn, ok);
      if (!ok || std::abs(zn) >= limit) break;
      z = zn;
    }
    return out;
  };
  if (node_survives[0]) {
    auto lo = outward(nz[0], -1.0);
    for (auto it = lo.rbegin(); it != lo.rend(); ++it) pts.push_back(*it);
  }
  for (size_t q = 0; q < Q; ++q) pts.emplace_back(nz[q], node_survives[q] != 0);
  if (node_survives[Q - 1]) {
    auto hi = outward(nz[Q - 1], 1.0);
    pts.insert(pts.end(), hi.begin(), hi.end());
  }
  std::vector<double> iv;
  bool open = false;
  if (pts.front().second) {  // survives down to the limit
    iv.push_back(-limit);
    open = true;
  }
  for (size_t k = 0; k + 1 < pts.size(); ++k) {
    if (pts[k].second == pts[k + 1].second) continue;
    double a = pts[k].first, b = pts[k + 1].first;  // outcome of a: pts[k].second
    while (b - a > resolution) {
      const double m = 0.5 * (a + b);
      (survives(m) == pts[k].second ? a : b) = m;
    }
    iv.push_back(0.5 * (a + b));
    open = !open;
  }
  if (open) iv.push_back(limit);
  return iv;
}

// Wilson-Hilferty quantile of a chi-square with k degrees of freedom.
double chi2_quantile(double p, double k) {
  const double z = normal_quantile(p), a = 2.0 / (9.0 * k);
  const double t = 1.0 - a + z * std::sqrt(a);
  return k * t * t * t;
}

constexpr double kThresholdSigmas = 8.0;       // outward search for a fall threshold (standard deviations)
constexpr double kMeshModeFraction = 0.01;     // a mode off the mesh above this fraction of the dominant multiplier: reported
constexpr double kThresholdResolution = 1e-3;  // bisection stops at this width (standard deviations)

struct MeshGeometry {
  int d = 1;
  int n[3] = {1, 1, 1};        // nodes per axis (1 beyond d); set_axes, after d
  long stride[3] = {1, 1, 1};  // node index = sum of axis index x stride
  Eigen::MatrixXd V;           // N x d: the mesh directions
  Eigen::MatrixXd R;           // d x N: mesh coordinates of a state offset (spectral projection)
  std::vector<double> half;    // mesh half-widths per dimension
  std::vector<double> multiplier_abs;
  void set_axes(int n0, int n1, int n2) {
    n[0] = n0;
    n[1] = d > 1 ? n1 : 1;
    n[2] = d > 2 ? n2 : 1;
    stride[0] = 1;
    stride[1] = n[0];
    stride[2] = long(n[0]) * n[1];
  }
  long nodes() const { return long(n[0]) * n[1] * n[2]; }
  double max_half() const { return *std::max_element(half.begin(), half.begin() + d); }
  long axis_index(int dim, long node) const { return (node / stride[dim]) % n[dim]; }
  double coordinate(int dim, long node) const {
    return -half[dim] + 2.0 * half[dim] * double(axis_index(dim, node)) / double(n[dim] - 1);
  }
};

using AxisWeights = std::vector<std::pair<long, double>>;  // (node index along one axis, weight)

// Interpolation weights of the mesh at coordinates sv, per dimension: Keys' cubic convolution (a =
// -1/2) or linear, linear in the edge cells. A coordinate outside the mesh sets outside; the weights
// are then the edge cell's (clamped), or with extrapolate its linear weights continued beyond it.
void mesh_weights(const MeshGeometry& geo, const Eigen::VectorXd& sv, bool cubic, bool extrapolate,
                  AxisWeights (&wts)[3], bool& outside) {
  outside = false;
  for (int k = 0; k < geo.d; ++k) {
    const int n = geo.n[k];
    const double u = (sv[k] + geo.half[k]) / (2.0 * geo.half[k]) * (n - 1);
    if (u < 0.0 || u > n - 1) outside = true;
    const double uc = std::clamp(u, 0.0, double(n - 1) - 1e-12);
    const long i0 = static_cast<long>(std::floor(uc));
    const double t = (extrapolate ? u : uc) - double(i0);
    if (cubic && i0 >= 1 && i0 + 2 <= n - 1) {
      // Keys (1981) cubic convolution, a = -1/2 (Catmull-Rom): exact for quadratics
      const double t2 = t * t, t3 = t2 * t;
      wts[k] = {{i0 - 1, -0.5 * t3 + t2 - 0.5 * t},
                {i0, 1.5 * t3 - 2.5 * t2 + 1.0},
                {i0 + 1, -1.5 * t3 + 2.0 * t2 + 0.5 * t},
                {i0 + 2, 0.5 * t3 - 0.5 * t2}};
    } else {
      wts[k] = {{i0, 1.0 - t}, {i0 + 1, t}};
    }
  }
  for (int k = geo.d; k < 3; ++k) wts[k] = {{0, 1.0}};
}

// Calls f(node, weight) for every mesh node in the tensor product of the axes' weights.
template <class F>
void for_each_weight(const MeshGeometry& geo, const AxisWeights (&wts)[3], const F& f) {
  for (const auto& [i0, w0] : wts[0])
    for (const auto& [i1, w1] : wts[1])
      for (const auto& [i2, w2] : wts[2]) f(i0 + i1 * geo.stride[1] + i2 * geo.stride[2], (w0 * w1) * w2);
}

// Newton with a forward-difference Jacobian for r(s) = 0 (d unknowns, steps del): residual(s, r)
// evaluates it and may fail (a stand-in's step falls); r holds its value at the start s. Converged
// when converged(r), tested before each of max_iterations iterations. False if an evaluation fails,
// an iterate is not finite or the iterations run out; s is the last iterate.
template <class Residual, class Converged>
bool newton_fd(const Residual& residual, Eigen::VectorXd& s, Eigen::VectorXd r, const Eigen::VectorXd& del,
               int max_iterations, const Converged& converged) {
  const long d = s.size();
  for (int it = 0; it < max_iterations; ++it) {
    if (converged(r)) return true;
    Eigen::MatrixXd J(d, d);
    for (long k = 0; k < d; ++k) {
      Eigen::VectorXd sp = s, rk;
      sp[k] += del[k];
      if (!residual(sp, rk)) return false;
      J.col(k) = (rk - r) / del[k];
    }
    s -= J.partialPivLu().solve(r);
    if (!s.allFinite() || !residual(s, r)) return false;
  }
  return false;
}

// The image reduction's table: for each terrain node q, the mesh coordinates F_q(s) = R (x(s, q) - x*)
// of the chain's states after landing at h_q, interpolated between the mesh nodes (the stage-1
// states). A chain state (s, q) stands for x(s, q); a true post-impact state x' after landing at h_q
// is represented by the s' that solves F_q(s') = R (x' - x*): the stand-in whose image has x''s mesh
// coordinates, so only the non-mesh modes' part of x' is dropped, not the mesh modes' dependence on
// them. Nodes whose stand-in fell hold the linear model plus their neighbours' nonlinear part.
struct ImageTable {
  const MeshGeometry* geo = nullptr;
  bool cubic = false;
  std::vector<std::vector<Eigen::VectorXd>> F;  // [q][node]

  Eigen::VectorXd eval(int q, const Eigen::VectorXd& s) const {
    AxisWeights wts[3];
    bool outside = false;
    mesh_weights(*geo, s, cubic, true, wts, outside);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(geo->d);
    const std::vector<Eigen::VectorXd>& Fq = F[static_cast<size_t>(q)];
    for_each_weight(*geo, wts, [&](long node, double w) { v += w * Fq[static_cast<size_t>(node)]; });
    return v;
  }

  // Newton on the interpolant from s; false if it did not converge (to 1e-9 of the mesh's half-width
  // after 40 iterations aiming at 1e-12)
  bool invert(int q, const Eigen::VectorXd& t, Eigen::VectorXd& s) const {
    const double scale = geo->max_half();
    auto residual = [&](const Eigen::VectorXd& sv, Eigen::VectorXd& r) {
      r = eval(q, sv) - t;
      return true;
    };
    Eigen::VectorXd del(geo->d);
    for (int k = 0; k < geo->d; ++k) del[k] = 1e-7 * 2.0 * geo->half[k] / double(geo->n[k] - 1);
    const bool converged = newton_fd(residual, s, eval(q, s) - t, del, 40, [&](const Eigen::VectorXd& r) {
      return r.lpNorm<Eigen::Infinity>() <= 1e-12 * scale;
    });
    if (converged) return true;
    return s.allFinite() && (eval(q, s) - t).lpNorm<Eigen::Infinity>() <= 1e-9 * scale;
  }
};

}  // namespace

MeasureResult run_mfpt(const Config& config, const SweepOptions& base, const GaitReference* given) {
  const Context c = make_context(config, true, given);
  if (!c.ref.on_cycle) throw ConfigError("robustness.start: the first-passage time is taken from the limit cycle (cycle)");
  if (c.spec.terrain_slope_sd > 0.0)
    throw ConfigError("disturbance.terrain.slope_sd: mfpt uses landing heights only (the slope offset of a step "
                      "depends on the previous one's, so post-impact states alone are not a Markov chain)");
  if (c.spec.push.active() || c.spec.height_change != 0.0 || c.spec.slope_change != 0.0 || c.spec.controller_noise())
    throw ConfigError("disturbance.push.magnitude: mfpt takes random terrain only (set the other disturbances to 0)");
  if (c.spec.terrain_first_step != 0) throw ConfigError("disturbance.terrain.first_step: mfpt needs terrain from step 0");
  std::vector<double> roughness =
      config.has("robustness.mfpt.roughness") ? config.vector("robustness.mfpt.roughness") : std::vector<double>{};
  if (roughness.empty()) roughness = {c.spec.terrain_height_sd};
  for (double r : roughness)
    if (r <= 0.0)
      throw ConfigError("robustness.mfpt.roughness: every roughness must be positive (or set disturbance.terrain.height_sd)");
  const long samples = config.integer("robustness.mfpt.samples"), max_steps = config.integer("robustness.mfpt.max_steps");
  const double confidence = config.number("robustness.mfpt.confidence");
  const int Q = static_cast<int>(config.integer("robustness.mfpt.terrain_nodes"));
  const double sigmas = config.number("robustness.mfpt.mesh_sigmas");
  const double sigmas_minor = config.number("robustness.mfpt.mesh_sigmas_minor");
  const bool cubic = config.string("robustness.mfpt.interpolation") == "cubic";
  const bool thresholds = config.string("robustness.mfpt.fall_probability") == "thresholds";
  const std::string placement = config.string("robustness.mfpt.node_placement");
  const bool image = config.string("robustness.mfpt.reduction") == "image";
  const bool sampled = config.string("robustness.mfpt.chain") == "sampled";
  const std::string bins_key = config.string("robustness.mfpt.terrain_bins");
  const bool split_tails = bins_key == "split_tails" || (bins_key == "auto" && sampled);
  if (sampled && config.integer("robustness.mfpt.projected_samples") > 0)
    throw ConfigError("robustness.mfpt.projected_samples: the projected Monte Carlo walks the mesh chain's reduction; "
                      "use it with robustness.mfpt.chain = mesh");
  if (!sampled && split_tails)
    throw ConfigError("robustness.mfpt.terrain_bins: split_tails adds bins, which the mesh chain's states do not "
                      "index; use it with robustness.mfpt.chain = sampled");
  // the sweeps do not depend on the interpolation (only the chain built from them does): a journal of
  // the other interpolation's run is reused
  Config sweeps_config = config;
  sweeps_config.erase("robustness.mfpt.interpolation");
  sweeps_config.erase("robustness.mfpt.fall_probability");
  sweeps_config.erase("robustness.mfpt.projected_samples");
  // nor do the sampled chain's keys touch the other stages (its own stages name them in their
  // descriptions), nor the Monte Carlo's terrain the chain's (the Monte Carlo's description names it)
  for (const char* key : {"robustness.mfpt.chain", "robustness.mfpt.spacing", "robustness.mfpt.spacing_own_weight",
                          "robustness.mfpt.radius", "robustness.mfpt.max_nodes", "robustness.mfpt.mc_terrain",
                          "robustness.mfpt.refine_rounds", "robustness.mfpt.refine_fraction",
                          "robustness.mfpt.min_nodes"})
    sweeps_config.erase(key);

  // one-step map at the cycle, in the starting side's coordinates
  auto map = make_return_map(config);
  auto walker = make_walker(config);
  const int N = map->dim();
  const bool biped = map->model_type() == "biped3d";
  auto one_step = [&](DisturbedWalker& w, const Eigen::VectorXd& x, const StepDisturbance* d, bool& fell) {
    const StepSummary s = w.step(x, c.ref.side, d);
    fell = s.outcome != Outcome::kWalking;
    if (fell) return Eigen::VectorXd();
    return biped ? w.mirror(s.x_plus) : s.x_plus;
  };
  bool fell = false;
  const Eigen::VectorXd x1 = one_step(*walker, c.ref.x, nullptr, fell);
  if (fell || (x1 - c.ref.x).lpNorm<Eigen::Infinity>() > 1e-6)
    throw ConfigError("robustness.start: the Markov chain needs a gait whose single step maps the cycle onto itself "
                      "(biped3d: a symmetric gait); |P(x*) - x*| = " +
                      std::to_string(fell ? INFINITY : (x1 - c.ref.x).lpNorm<Eigen::Infinity>()));
  const MapEvaluation seg = map->evaluate_segment(0, c.ref.x, true);
  Eigen::MatrixXd A = seg.jacobian;
  if (map->kind() == "stride") A = map->mirror_matrix() * A;
  // input vector of a landing height
  const double hb = 1e-6;
  StepDisturbance dp, dm;
  dp.ground_height = hb;
  dm.ground_height = -hb;
  const Eigen::VectorXd bh = (one_step(*walker, c.ref.x, &dp, fell) - one_step(*walker, c.ref.x, &dm, fell)) / (2 * hb);

  // Mesh coordinates: the spectral projection onto the dominant mode (a real multiplier: one
  // coordinate; a complex pair: two, along the real and imaginary parts of its eigenvector), and with
  // robustness.mfpt.mesh_dims beyond it the next modes by modulus, from the left eigenvectors. Not
  // from the inverse of the whole eigenvector matrix: the structural zero multipliers can be
  // defective (simplest walker: a double zero), making that inverse meaningless.
  Eigen::EigenSolver<Eigen::MatrixXd> es(A), esl(A.transpose());
  std::vector<int> order(static_cast<size_t>(N));
  for (int i = 0; i < N; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const std::complex<double> la = es.eigenvalues()[a], lb = es.eigenvalues()[b];
    if (std::abs(std::abs(la) - std::abs(lb)) > 1e-12) return std::abs(la) > std::abs(lb);
    return la.imag() > lb.imag();  // of a complex pair, the one with positive imaginary part first
  });
  auto is_complex = [&](int i) {
    const std::complex<double> l = es.eigenvalues()[i];
    return std::abs(l.imag()) > 1e-9 * std::max(1.0, std::abs(l));
  };
  // the modes in that order, each taken once (a complex pair by its positive-imaginary member)
  std::vector<int> modes;
  for (int i : order)
    if (!is_complex(i) || es.eigenvalues()[i].imag() > 0.0) modes.push_back(i);
  const bool complex_dominant = is_complex(modes[0]);
  MeshGeometry geo;
  const int dominant_dims = complex_dominant ? 2 : 1;
  geo.d = static_cast<int>(config.integer("robustness.mfpt.mesh_dims"));
  if (geo.d == 0) geo.d = dominant_dims;
  std::vector<int> mesh_modes;
  {
    int dims = 0;
    std::string fill;
    for (int i : modes) {
      if (dims >= geo.d) break;
      dims += is_complex(i) ? 2 : 1;
      mesh_modes.push_back(i);
      fill += (fill.empty() ? "" : ", ") + std::to_string(dims);
    }
    if (dims != geo.d)
      throw ConfigError("robustness.mfpt.mesh_dims: the modes by modulus (a complex pair: two coordinates) fill " +
                        fill + " coordinates, not " + std::to_string(geo.d));
  }
  int n_major = static_cast<int>(config.integer("robustness.mfpt.mesh"));
  if (n_major % 2 == 0) ++n_major;  // a node on the cycle
  int n_minor = static_cast<int>(config.integer("robustness.mfpt.mesh_minor"));
  if (n_minor == 0) n_minor = n_major;
  if (n_minor % 2 == 0) ++n_minor;
  geo.set_axes(n_major, dominant_dims >= 2 ? n_major : n_minor, n_minor);
  geo.V.resize(N, geo.d);
  geo.R.resize(geo.d, N);
  {
    int k = 0;
    for (int i : mesh_modes) {
      const std::complex<double> lam = es.eigenvalues()[i];
      int left = 0;  // the left eigenvector: A^T w = conj(lambda) w
      for (int j = 1; j < N; ++j)
        if (std::abs(esl.eigenvalues()[j] - std::conj(lam)) < std::abs(esl.eigenvalues()[left] - std::conj(lam))) left = j;
      const Eigen::VectorXcd v = es.eigenvectors().col(i);
      Eigen::VectorXcd w = esl.eigenvectors().col(left);
      w /= std::conj(w.dot(v));  // w^H v = 1 (Eigen's dot conjugates its first argument)
      if (is_complex(i)) {  // x - x* = 2 Re(c v), c = w^H (x - x*): coordinates a = 2 Re c, b = -2 Im c
        geo.V.col(k) = v.real();
        geo.V.col(k + 1) = v.imag();
        geo.R.row(k) = 2.0 * w.real().transpose();
        geo.R.row(k + 1) = 2.0 * w.imag().transpose();
        k += 2;
      } else {
        geo.V.col(k) = v.real();
        geo.R.row(k) = w.real().transpose() / w.real().dot(v.real());
        k += 1;
      }
    }
  }
  // the largest multiplier of the modes the mesh leaves out: a step remembers them, and the image
  // reduction is exact only when it does not (compass gait on a 2-D mesh: its 0.13 costs +3.3%)
  double dropped_multiplier = 0.0;
  for (size_t m = mesh_modes.size(); m < modes.size(); ++m)
    dropped_multiplier = std::max(dropped_multiplier, std::abs(es.eigenvalues()[modes[m]]));
  for (int i = 0; i < N; ++i) geo.multiplier_abs.push_back(std::abs(es.eigenvalues()[i]));
  std::sort(geo.multiplier_abs.rbegin(), geo.multiplier_abs.rend());
  // linearised stationary covariance of the mesh coordinates: S = L S L^T + beta beta^T sd^2
  const Eigen::MatrixXd Ld = geo.R * A * geo.V;
  if (config.string("robustness.mfpt.reduction") == "regression") {
    // the chain's state x* + V s stands for every state with mesh coordinates s: take V as the
    // regression of the whole state offset on s under the linearised stationary spread,
    // V = Sigma R^T (R Sigma R^T)^-1 (Sigma = A Sigma A^T + b b^T, per unit sd^2; R V = I still), so
    // the dropped modes are at their (linearised) conditional mean given s, not at zero
    const Eigen::MatrixXd Sigma = stationary_covariance(A, bh * bh.transpose(), 100000);
    geo.V = Sigma * geo.R.transpose() * (geo.R * Sigma * geo.R.transpose()).inverse();
  }
  const Eigen::VectorXd bd = geo.R * bh;
  MeasureResult r;
  r.measure = "mfpt";
  json per = json::array();
  std::vector<json> all_records;
  for (size_t ir = 0; ir < roughness.size(); ++ir) {
    const double sd = roughness[ir];
    // stationary spread (Lyapunov, by iteration: the leading block is stable)
    const Eigen::MatrixXd Sg = stationary_covariance(Ld, bd * bd.transpose() * sd * sd, 10000);
    geo.half.assign(static_cast<size_t>(geo.d), 0.0);
    for (int k = 0; k < geo.d; ++k)
      geo.half[k] = (k < dominant_dims || sigmas_minor <= 0.0 ? sigmas : sigmas_minor) * std::sqrt(std::max(Sg(k, k), 1e-300));
    const TerrainNodes tn = terrain_nodes(sd, c.spec.terrain_uniform, Q, placement,
                                          split_tails
                                              ? static_cast<int>(config.integer("robustness.mfpt.terrain_tail_bins"))
                                              : 1,
                                          config.number("robustness.mfpt.terrain_tail_sd"));
    const std::vector<double>& hq = tn.h;
    const long nodes = geo.nodes();
    DisturbanceSpec spec = c.spec;
    spec.terrain_height_sd = sd;
    char tag[32];
    std::snprintf(tag, sizeof tag, "r%zu", ir);
    // Markov chain, stage 1: the state of each chain state (node s, previous terrain node qp) is
    // x(s, qp) = P(x* + V s, h_qp), a true post-impact state after landing at h_qp.
    const MeshGeometry g = geo;
    const Eigen::VectorXd xs = c.ref.x;
    const int side = c.ref.side;
    const long states = nodes * Q;
    json extra = {{"roughness", sd}, {"mesh", geo.n[0]}, {"dims", geo.d}, {"nodes", Q}, {"sigmas", sigmas}};
    if (geo.d > dominant_dims) {
      extra["mesh_minor"] = n_minor;
      extra["sigmas_minor"] = sigmas_minor;
    }
    auto step_task = [config, side, biped]() {
      std::shared_ptr<DisturbedWalker> w(make_walker(config).release());
      return [w, side, biped](const Eigen::VectorXd& x, double h, json& rec) {
        StepDisturbance d;
        d.ground_height = h;
        const StepSummary s = w->step(x, side, &d);
        if (s.outcome != Outcome::kWalking) {
          rec["fall"] = outcome_name(s.outcome);
          return false;
        }
        const Eigen::VectorXd xn = biped ? w->mirror(s.x_plus) : s.x_plus;
        rec["x"] = std::vector<double>(xn.data(), xn.data() + xn.size());
        return true;
      };
    };
    SweepResult built;
    if (!sampled) built = run_sweep(
        states,
        [step_task, g, xs, hq, Q]() -> SampleTask {
          auto step = step_task();
          return [step, g, xs, hq, Q](long i) {
            Eigen::VectorXd x = xs;
            for (int k = 0; k < g.d; ++k) x += g.V.col(k) * g.coordinate(k, i / Q);
            json rec;
            step(x, hq[static_cast<size_t>(i % Q)], rec);
            return rec;
          };
        },
        stage_options(base, "mfpt", std::string("markov_states_") + tag, sweeps_config, extra));
    // stage 2: from each built state (and from the cycle itself, the start), one step per terrain
    // node: does it fall?
    SweepResult steps;
    if (built.complete) {
      std::vector<Eigen::VectorXd> from(static_cast<size_t>(states + 1));
      for (long i = 0; i < states; ++i)
        if (built.records[i].contains("x")) {
          const std::vector<double> v = built.records[i]["x"].get<std::vector<double>>();
          from[i] = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<long>(v.size()));
        }
      from[states] = xs;
      steps = run_sweep(
          (states + 1) * Q,
          [step_task, from, hq, Q, g, xs]() -> SampleTask {
            auto step = step_task();
            return [step, from, hq, Q, g, xs](long i) {
              const Eigen::VectorXd& x = from[static_cast<size_t>(i / Q)];
              json rec;
              if (x.size() == 0) return json{{"fall", "no_state"}};
              if (!step(x, hq[static_cast<size_t>(i % Q)], rec)) return json{{"fall", rec["fall"]}};
              // the end state's mesh coordinates (the image reduction's target)
              const std::vector<double> v = rec["x"].get<std::vector<double>>();
              const Eigen::VectorXd t = g.R * (Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size())) - xs);
              return json{{"fall", json()}, {"t", std::vector<double>(t.data(), t.data() + t.size())}};
            };
          },
          stage_options(base, "mfpt", std::string("markov_steps_") + tag, sweeps_config, extra));
    }
    // stage 3 (fall_probability = thresholds): from each state, where in the landing height the
    // step's outcome changes (survived_intervals), searched from the stage-2 outcomes
    const bool uniform = c.spec.terrain_uniform;
    const double z_limit = uniform ? std::sqrt(3.0) : kThresholdSigmas;
    SweepResult cuts;
    if (thresholds && steps.complete) {
      std::vector<double> nz(hq.size());
      for (size_t q = 0; q < hq.size(); ++q) nz[q] = hq[q] / sd;
      std::vector<Eigen::VectorXd> from(static_cast<size_t>(states + 1));
      std::vector<std::vector<char>> node_ok(static_cast<size_t>(states + 1), std::vector<char>(size_t(Q), 0));
      for (long i = 0; i <= states; ++i) {
        if (i < states && !built.records[i].contains("x")) continue;
        from[i] = xs;
        if (i < states) {
          const std::vector<double> v = built.records[i]["x"].get<std::vector<double>>();
          from[i] = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<long>(v.size()));
        }
        for (int q = 0; q < Q; ++q) node_ok[i][q] = steps.records[i * Q + q]["fall"].is_null();
      }
      json cut_extra = extra;
      cut_extra["limit"] = z_limit;
      cut_extra["resolution"] = kThresholdResolution;
      cuts = run_sweep(
          states + 1,
          [step_task, from, node_ok, nz, sd, z_limit]() -> SampleTask {
            auto step = step_task();
            return [step, from, node_ok, nz, sd, z_limit](long i) {
              const Eigen::VectorXd& x = from[static_cast<size_t>(i)];
              if (x.size() == 0) return json{{"survived", json::array()}};
              long probes = 0;
              auto survives = [&](double z) {
                json rec;
                ++probes;
                return step(x, z * sd, rec);
              };
              const std::vector<double> iv =
                  survived_intervals(survives, nz, node_ok[static_cast<size_t>(i)], z_limit, kThresholdResolution);
              return json{{"survived", iv}, {"probes", probes}};
            };
          },
          stage_options(base, "mfpt", std::string("markov_thresholds_") + tag, sweeps_config, cut_extra));
    }
    SampledChainResult sc;
    if (sampled) {
      SampledChainSetup su;
      su.xs = xs;
      su.side = side;
      su.biped = biped;
      su.A = A;
      su.bh = bh;
      su.sd = sd;
      su.h = hq;
      su.p = tn.p;
      su.spacing = config.number("robustness.mfpt.spacing");
      su.off_weight = config.number("robustness.mfpt.spacing_own_weight");
      su.radius = config.number("robustness.mfpt.radius");
      su.max_nodes = config.integer("robustness.mfpt.max_nodes");
      su.min_nodes = config.integer("robustness.mfpt.min_nodes");
      su.refine_rounds = static_cast<int>(config.integer("robustness.mfpt.refine_rounds"));
      su.refine_fraction = config.number("robustness.mfpt.refine_fraction");
      su.tag = tag;
      sc = sampled_chain(config, sweeps_config, base, su);
    }
    const bool markov_complete =
        sampled ? sc.complete : built.complete && steps.complete && (!thresholds || cuts.complete);
    // Monte Carlo
    const long steps_cap = max_steps;
    const Context cc = c;
    // robustness.mfpt.mc_terrain = nodes: each drawn height replaced by its bin's terrain node (the
    // chain's terrain; the same streams), so that chain and Monte Carlo differ by the chain's own
    // discretisation only, and the two Monte Carlos by the terrain's
    const bool mc_on_nodes = config.string("robustness.mfpt.mc_terrain") == "nodes";
    const SweepResult mc = run_sweep(
        samples,
        [config, cc, spec, steps_cap, mc_on_nodes, hq, sd, edges = tn.edges]() -> SampleTask {
          std::shared_ptr<DisturbedWalker> w(make_walker(config).release());
          return [w, cc, spec, steps_cap, mc_on_nodes, hq, sd, edges](long i) {
            SampleDisturbances sdist(spec, static_cast<std::uint64_t>(i));
            StepDisturbance on_node;
            auto disturbance = [&](long k) {
              const StepDisturbance& d = sdist.step(k);
              if (!mc_on_nodes) return &d;
              on_node = d;
              // the bin whose edges (standard units) hold the drawn height
              const long bin = std::clamp(
                  long(std::upper_bound(edges.begin(), edges.end(), d.ground_height / sd) - edges.begin()) - 1, 0L,
                  long(hq.size()) - 1);
              on_node.ground_height = hq[static_cast<size_t>(bin)];
              return static_cast<const StepDisturbance*>(&on_node);
            };
            const WalkOutcome o = w->walk(cc.ref.x, cc.ref.side, steps_cap, disturbance);
            return json{{"sample", i}, {"steps", o.steps_completed}, {"outcome", outcome_name(o.outcome)},
                        {"fell", o.outcome != Outcome::kWalking}};
          };
        },
        stage_options(base, "mfpt", std::string("mc_") + tag, sweeps_config,
                      mc_on_nodes ? json{{"roughness", sd}, {"max_steps", steps_cap}, {"terrain_nodes", hq}}
                                  : json{{"roughness", sd}, {"max_steps", steps_cap}}));
    // Projected Monte Carlo (robustness.mfpt.projected_samples walks, the same random streams as the
    // first ones of the Monte Carlo): the chain without its discretisation. As in the chain, the
    // walk's state x_k = P(y_{k-1}, h_{k-1}) is a true post-impact state from a stand-in y_{k-1} on
    // the mesh plane; step k falls or not from x_k. Spectral: y_k = x* + V R (x_k - x*). Image: the
    // stand-in whose image with h_k has the mesh coordinates of P(x_k, h_k) (Newton with the exact
    // map from the spectral one; not found: the spectral one, counted in image_fallbacks). Chain -
    // projected is the chain's discretisation (mesh, terrain nodes), projected - Monte Carlo its
    // reduction; a walk whose stand-in falls where its true state walked ends as stand_in_<fall>
    // (the chain's absorbing "no such state").
    const long projected_samples = config.integer("robustness.mfpt.projected_samples");
    SweepResult pmc;
    if (projected_samples > 0) {
      const MeshGeometry gp = geo;
      pmc = run_sweep(
          projected_samples,
          [config, cc, spec, steps_cap, gp, biped, image]() -> SampleTask {
            std::shared_ptr<DisturbedWalker> w(make_walker(config).release());
            return [w, cc, spec, steps_cap, gp, biped, image](long i) {
              SampleDisturbances sdist(spec, static_cast<std::uint64_t>(i));
              Eigen::VectorXd x = cc.ref.x, y = cc.ref.x;  // the state and its stand-in
              long k = 0, fallbacks = 0;
              std::string outcome = "walking";
              for (; k < steps_cap; ++k) {
                const StepDisturbance& dk = sdist.step(k);
                const StepSummary st = w->step(x, cc.ref.side, &dk);
                if (st.outcome != Outcome::kWalking) {
                  outcome = outcome_name(st.outcome);
                  break;
                }
                const StepSummary sy = k > 0 ? w->step(y, cc.ref.side, &dk) : st;  // from the cycle: y = x
                const bool sy_walked = sy.outcome == Outcome::kWalking;
                bool matched = false;
                if (image && k > 0 && sy_walked) {
                  // the stand-in whose image has the true image's mesh coordinates (Newton from y)
                  const Eigen::VectorXd xt = biped ? w->mirror(st.x_plus) : st.x_plus;
                  const Eigen::VectorXd t = gp.R * (xt - cc.ref.x);
                  Eigen::VectorXd s = gp.R * (y - cc.ref.x);
                  // each evaluation leaves its image in img: after a converged solve the last one was at
                  // the final s (or none: y's own image, from sy)
                  Eigen::VectorXd img = biped ? w->mirror(sy.x_plus) : sy.x_plus;
                  auto residual = [&](const Eigen::VectorXd& sv, Eigen::VectorXd& r) {
                    const StepSummary q = w->step(cc.ref.x + gp.V * sv, cc.ref.side, &dk);
                    if (q.outcome != Outcome::kWalking) return false;
                    img = biped ? w->mirror(q.x_plus) : q.x_plus;
                    r = gp.R * (img - cc.ref.x) - t;
                    return true;
                  };
                  Eigen::VectorXd del(gp.d);
                  for (int d = 0; d < gp.d; ++d) del[d] = 1e-5 * gp.half[d];
                  const double scale = gp.max_half();
                  matched = newton_fd(residual, s, gp.R * (img - cc.ref.x) - t, del, 20,
                                      [&](const Eigen::VectorXd& r) { return r.norm() < 1e-8 * scale; });
                  if (matched) x = img;
                  else ++fallbacks;  // no such stand-in: the spectral one, as the chain does
                }
                if (!matched) {
                  if (!sy_walked) {  // step k walked into a chain state that does not exist
                    outcome = std::string("stand_in_") + outcome_name(sy.outcome);
                    ++k;
                    break;
                  }
                  x = biped ? w->mirror(sy.x_plus) : sy.x_plus;
                }
                y = cc.ref.x + gp.V * (gp.R * (x - cc.ref.x));
              }
              return json{{"sample", i}, {"steps", k}, {"fell", outcome != "walking"}, {"outcome", outcome},
                          {"image_fallbacks", fallbacks}};
            };
          },
          stage_options(base, "mfpt", std::string("projected_mc_") + tag, config,
                        {{"roughness", sd}, {"max_steps", steps_cap}}));
    }
    r.complete = r.complete && markov_complete && mc.complete && (projected_samples == 0 || pmc.complete);
    r.computed += built.computed + steps.computed + cuts.computed + mc.computed + pmc.computed + sc.computed;
    r.resumed += built.resumed + steps.resumed + cuts.resumed + mc.resumed + pmc.resumed + sc.resumed;
    json entry = {{"roughness", sd}, {"terrain_heights", hq}, {"terrain_probabilities", tn.p}};
    if (sampled && markov_complete) entry.update(sc.entry);
    if (projected_samples > 0 && pmc.complete) {
      long F = 0, C = 0, fb = 0;
      std::map<std::string, long> how;
      for (const json& rec : pmc.records) {
        F += rec["fell"].get<bool>();
        C += rec["steps"].get<long>();
        fb += rec["image_fallbacks"].get<long>();
        ++how[rec["outcome"].get<std::string>()];
      }
      entry["projected_mc"] = F > 0 ? json(double(C) / double(F)) : json();
      entry["projected_mc_samples"] = projected_samples;
      entry["projected_mc_outcomes"] = how;
      if (image) entry["projected_mc_image_fallback_steps"] = fb;  // steps whose image stand-in was not found
    }
    if (markov_complete && !sampled) {
      // State (node, qp) stands for x(node, qp); a step from it with terrain node q walks (stage 2)
      // or falls, and its result goes to the chain state (s', q) of the reduction (image or spectral,
      // top of the file), spread over the neighbouring nodes by the interpolation's weights (outside
      // the mesh: the walk ends there).
      // M = I - T assembled row by row (the rows come in order), each row's entries merged by column
      // in the order they were added: no triplet list (a 3-D mesh's chain holds 10^8 of them)
      Eigen::VectorXd no_state = Eigen::VectorXd::Zero(states);  // nodes whose stand-in fell
      for (long i = 0; i < states; ++i) no_state[i] = built.records[i].contains("x") ? 0.0 : 1.0;
      Eigen::VectorXd into_no_state = Eigen::VectorXd::Zero(states);  // one step's probability of walking into one
      Eigen::SparseMatrix<double, Eigen::RowMajor> M(states, states);
      // a hint: Q end states a row, each spread over (cubic ? 4 : 2)^d nodes before merging
      M.reserve(Eigen::Index(std::min(double(states) * Q * std::pow(cubic ? 4.0 : 2.0, geo.d), 2e8)));
      std::vector<std::pair<long, double>> row;  // (column, T entry) of the row being assembled
      long rows_done = 0;
      auto close_rows = [&](long upto) {  // rows [rows_done, upto) are complete; the buffer is the last one's
        for (; rows_done < upto; ++rows_done) {
          const long i = rows_done;
          std::stable_sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
          M.startVec(i);
          bool diagonal = false;
          for (size_t k = 0; k < row.size();) {
            const long col = row[k].first;
            double t = 0.0;
            for (; k < row.size() && row[k].first == col; ++k) t += row[k].second;
            into_no_state[i] += t * no_state[col];
            if (!diagonal && col > i) {
              M.insertBack(i, i) = 1.0;
              diagonal = true;
            }
            if (col == i) {
              M.insertBack(i, i) = 1.0 - t;
              diagonal = true;
            } else {
              M.insertBack(i, col) = -t;
            }
          }
          if (!diagonal) M.insertBack(i, i) = 1.0;
          row.clear();
        }
      };
      Eigen::VectorXd walk_on = Eigen::VectorXd::Zero(states);  // T 1: probability of walking on
      // probability of a step that walks to a state outside the mesh (counted as a fall)
      Eigen::VectorXd exit_on = Eigen::VectorXd::Zero(states);
      double start_exit = 0.0;
      long falls = 0, outside_count = 0, not_interval_nodes = 0, not_interval = 0, unmatched = 0, image_outside = 0, image_fallback = 0;
      ImageTable table;
      if (image) {
        table.geo = &geo;
        table.cubic = cubic;
        table.F.assign(static_cast<size_t>(Q), std::vector<Eigen::VectorXd>(static_cast<size_t>(nodes)));
        for (int q = 0; q < Q; ++q) {
          // nonlinear part of F_q over the linear model Ld s + bd h_q; a node whose stand-in fell takes
          // the mean of its known neighbours' (repeated until every node has one)
          std::vector<Eigen::VectorXd> nl(static_cast<size_t>(nodes));
          std::vector<char> known(static_cast<size_t>(nodes), 0);
          auto linear = [&](long node) {
            Eigen::VectorXd sn(geo.d);
            for (int k = 0; k < geo.d; ++k) sn[k] = geo.coordinate(k, node);
            return Eigen::VectorXd(Ld * sn + bd * hq[static_cast<size_t>(q)]);
          };
          long missing = 0;
          for (long node = 0; node < nodes; ++node) {
            const json& rec = built.records[node * Q + q];
            if (!rec.contains("x")) {
              ++missing;
              continue;
            }
            const std::vector<double> v = rec["x"].get<std::vector<double>>();
            nl[node] = geo.R * (Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size())) - xs) - linear(node);
            known[node] = 1;
          }
          while (missing > 0 && missing < nodes) {
            std::vector<char> next = known;
            for (long node = 0; node < nodes; ++node) {
              if (known[node]) continue;
              Eigen::VectorXd sum = Eigen::VectorXd::Zero(geo.d);
              int cnt = 0;
              for (int k = 0; k < geo.d; ++k)
                for (int dir : {-1, 1}) {
                  const long ik = geo.axis_index(k, node) + dir;
                  if (ik < 0 || ik >= geo.n[k]) continue;
                  const long m = node + dir * geo.stride[k];
                  if (known[m]) {
                    sum += nl[m];
                    ++cnt;
                  }
                }
              if (cnt > 0) {
                nl[node] = sum / cnt;
                next[node] = 1;
                --missing;
              }
            }
            known.swap(next);
          }
          for (long node = 0; node < nodes; ++node)
            table.F[q][node] = linear(node) + (known[node] ? nl[node] : Eigen::VectorXd::Zero(geo.d));
        }
      }
      const std::vector<double>& edges = tn.edges;
      std::vector<double> nz(hq.size());
      for (size_t q = 0; q < hq.size(); ++q) nz[q] = hq[q] / sd;
      double start_walk = 0.0;
      std::vector<std::pair<long, double>> start_to;
      for (long st = 0; st <= states; ++st) {
        close_rows(st);
        Eigen::VectorXd x = xs;
        if (st < states) {
          if (!built.records[st].contains("x")) continue;  // no such state: absorbing
          const std::vector<double> v = built.records[st]["x"].get<std::vector<double>>();
          x = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<long>(v.size()));
        }
        const Eigen::VectorXd sv = geo.R * (x - xs);
        // per mesh dimension: the nodes and weights that interpolate at the state's coordinate
        AxisWeights wts[3];
        bool outside = false;
        mesh_weights(geo, sv, cubic, false, wts, outside);
        const bool spectral_outside = outside;
        if (image) outside = false;  // the destinations are the image's (per terrain node, below)
        if (outside) ++outside_count;
        // per terrain bin: the probability of walking on and the node whose destination it takes
        std::vector<double> walk_p(static_cast<size_t>(Q), 0.0);
        std::vector<long> dest(static_cast<size_t>(Q), -1);
        std::vector<char> node_ok(static_cast<size_t>(Q), 0);
        for (long q = 0; q < Q; ++q) node_ok[q] = steps.records[st * Q + q]["fall"].is_null();
        if (thresholds) {
          const std::vector<double> iv = cuts.records[st]["survived"].get<std::vector<double>>();
          long runs = 0;
          for (long q = 0; q < Q; ++q) runs += node_ok[q] && (q == 0 || !node_ok[q - 1]);
          not_interval_nodes += runs > 1;
          not_interval += iv.size() > 2;
          for (long q = 0; q < Q; ++q) {
            double mass = 0.0, best = 0.0, centre = nz[q];
            for (size_t k = 0; k + 1 < iv.size(); k += 2) {
              // an endpoint at the search limit: survives to the end of the support
              const double a = std::max(iv[k] <= -z_limit ? -INFINITY : iv[k], edges[q]);
              const double b = std::min(iv[k + 1] >= z_limit ? INFINITY : iv[k + 1], edges[q + 1]);
              if (b <= a) continue;
              const double piece = height_cdf(b, uniform) - height_cdf(a, uniform);
              mass += piece;
              if (piece > best) {
                best = piece;
                centre = 0.5 * (std::max(a, -z_limit) + std::min(b, z_limit));
              }
            }
            walk_p[q] = std::min(mass, tn.p[q]);
            // the surviving part of a bin whose node falls: the nearest surviving node's destination
            for (long k = 0; k < Q; ++k)
              if (node_ok[k] && (dest[q] < 0 || std::abs(nz[k] - centre) < std::abs(nz[dest[q]] - centre))) dest[q] = k;
            if (node_ok[q]) dest[q] = q;
          }
        } else {
          for (long q = 0; q < Q; ++q)
            if (node_ok[q]) {
              walk_p[q] = tn.p[q];
              dest[q] = q;
            }
        }
        for (long q = 0; q < Q; ++q) {
          if (!node_ok[q] || outside) ++falls;
          if (outside && walk_p[q] > 0.0 && dest[q] >= 0) (st == states ? start_exit : exit_on[st]) += walk_p[q];
          if (walk_p[q] <= 0.0 || dest[q] < 0 || outside) continue;
          const double p = walk_p[q];
          const long qd = dest[q];
          auto add = [&](long node, double wgt) {
            if (wgt == 0.0) return;
            if (st == states) {
              start_to.emplace_back(node * Q + qd, p * wgt);
            } else {
              row.emplace_back(node * Q + qd, p * wgt);
            }
          };
          if (st == states) {
            start_walk += p;
          } else {
            walk_on[st] += p;
          }
          AxisWeights wq[3];
          const AxisWeights(*dest)[3] = &wts;  // the destination's weights per axis: spectral, or the image's
          if (image) {
            // the stand-in whose image after landing at h_qd has the true end state's mesh coordinates
            const std::vector<double> tv = steps.records[st * Q + qd]["t"].get<std::vector<double>>();
            Eigen::VectorXd s_dest = sv;
            const bool matched = table.invert(static_cast<int>(qd), Eigen::Map<const Eigen::VectorXd>(tv.data(), long(tv.size())), s_dest);
            if (!matched) ++unmatched;
            bool out_q = false;
            mesh_weights(geo, s_dest, cubic, false, wq, out_q);
            if (out_q || !matched) {
              // no stand-in in the mesh has this image: the spectral one (the projection of the state
              // the step started from), as the projected Monte Carlo does
              ++image_fallback;
              out_q = spectral_outside;
            } else {
              dest = &wq;
            }
            if (out_q) {
              // the step walked, to a state the chain cannot hold: it ends there (counted as a fall)
              (st == states ? start_exit : exit_on[st]) += p;
              ++image_outside;
              continue;
            }
          }
          for_each_weight(geo, *dest, add);
        }
      }
      close_rows(states);
      M.finalize();
      const std::vector<Eigen::VectorXd> sol = solve_chain(M, {walk_on, exit_on, into_no_state});
      // expected steps walked from each state; probability of ending by leaving the mesh; of ending
      // at a node whose stand-in state fell (the reduction's falls, not the walker's)
      const Eigen::VectorXd &m = sol[0], &m_exit = sol[1], &m_no_state = sol[2];
      double m_start = start_walk, exit_start = start_exit, no_state_start = 0.0;
      for (const auto& [col, wgt] : start_to) {
        m_start += wgt * m[col];
        exit_start += wgt * m_exit[col];
        no_state_start += wgt * (no_state[col] + m_no_state[col]);
      }
      // A chain whose walks mostly end where its stand-ins fall measures its mesh plane, not the
      // walker: the paper's controlled gait at 1 cm roughness (0.74 at the defaults, chain 11.5
      // against Monte Carlo 586 [530, 642] steps; its stand-ins fall from 1-2 sd out, 3% of them
      // there, 16% at 2-3 sd). The compass gait and the simplest walker above: 0.10, 0.018.
      entry["markov_stand_in_end_probability"] = no_state_start;
      // A walk from the cycle ends by leaving the mesh (not by a fall) with this probability; the
      // chain counts it as a fall (measured above: widening the box does not move the figure).
      entry["markov_exit_probability"] = exit_start;
      entry["markov"] = m_start;
      entry["markov_states"] = states;
      entry["markov_fall_transitions"] = falls;
      entry["markov_states_outside_mesh"] = outside_count;
      if (image) {
        entry["markov_image_outside_mesh"] = image_outside;
        entry["markov_image_fallback"] = image_fallback;
        entry["markov_image_unmatched"] = unmatched;  // inversions that did not converge (these take the spectral destination)
      }
      entry["fall_probability"] = thresholds ? "thresholds" : "nodes";
      if (thresholds) {
        // how far the survived set is from one interval of landing heights
        entry["markov_states_nodes_not_interval"] = not_interval_nodes;
        entry["markov_states_not_interval"] = not_interval;
        std::vector<double> iv = cuts.records[states]["survived"].get<std::vector<double>>();
        for (double& z : iv) z *= sd;
        entry["start_survived_heights"] = iv;  // from the cycle: survives for h in [a0, b0] u ...
      }
      entry["start_walk_probability"] = start_walk;
      entry["mesh_half_widths"] = geo.half;
    }
    if (mc.complete) {
      long F = 0, C = 0;
      double sum = 0.0, sum2 = 0.0;
      for (const json& rec : mc.records) {
        const long s = rec["steps"].get<long>();
        F += rec["fell"].get<bool>();
        C += s;
        sum += double(s);
        sum2 += double(s) * double(s);
      }
      const double n = double(samples), mean = sum / n;
      const double z = normal_quantile(0.5 + 0.5 * confidence);
      entry["mc_samples"] = samples;
      entry["mc_falls"] = F;
      entry["mc_censored"] = samples - F;
      if (F == samples) {
        const double sdev = std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1)));
        entry["monte_carlo"] = mean;
        entry["ci"] = {mean - z * sdev / std::sqrt(n), mean + z * sdev / std::sqrt(n)};
        entry["ci_method"] = "normal approximation of the mean";
      } else if (F > 0) {
        const double a = 1.0 - confidence;
        const double Flo = 0.5 * chi2_quantile(a / 2, 2.0 * F), Fhi = 0.5 * chi2_quantile(1 - a / 2, 2.0 * F + 2);
        entry["monte_carlo"] = double(C) / double(F);
        entry["ci"] = {double(C) / Fhi, double(C) / Flo};
        entry["ci_method"] = "geometric MLE with censoring, Poisson bounds on the number of falls";
      } else {
        entry["monte_carlo"] = json();
        entry["ci"] = {double(C), json()};
        entry["ci_method"] = "no falls: only a lower bound";
      }
      if (entry.contains("markov") && !entry["monte_carlo"].is_null())
        entry["markov_within_ci"] = entry["markov"].get<double>() >= entry["ci"][0].get<double>() &&
                                    (entry["ci"][1].is_null() || entry["markov"].get<double>() <= entry["ci"][1].get<double>());
      for (const json& rec : mc.records) {
        json x = rec;
        x["roughness"] = sd;
        all_records.push_back(x);
      }
    }
    per.push_back(entry);
  }
  r.records = all_records;
  r.csv_columns = {"roughness", "sample", "steps", "outcome", "fell"};
  r.summary["reference"] = reference_json(c);
  r.summary["results"] = per;
  r.summary["mesh_dims"] = geo.d;
  r.summary["mesh"] = geo.n[0];
  if (geo.d > dominant_dims) r.summary["mesh_minor"] = n_minor;
  r.summary["terrain_nodes"] = Q;
  r.summary["chain"] = sampled ? "sampled" : "mesh";
  r.summary["terrain_bins"] = split_tails ? "split_tails" : "equal_probability";
  r.summary["dropped_multiplier"] = dropped_multiplier;
  r.summary["dropped_multiplier_significant"] =
      dropped_multiplier >= kMeshModeFraction * std::abs(es.eigenvalues()[modes[0]]);
  r.summary["confidence"] = confidence;
  r.summary["eigen_moduli"] = geo.multiplier_abs;
  r.summary["input_vector"] = std::vector<double>(bh.data(), bh.data() + bh.size());
  return r;
}

}  // namespace stridemap::robustness_detail

namespace stridemap {

KeyGroup mfpt_keys() {
  return {
        vector_key("robustness.mfpt.roughness", "m", "[disturbance.terrain.height_sd]", 0.0, 0.5,
            "mfpt: terrain height standard deviations to evaluate (first-passage time against roughness)"),
        integer_key("robustness.mfpt.samples", 400, 2, 1e8, "mfpt: Monte Carlo walks per roughness"),
        integer_key("robustness.mfpt.max_steps", 20000, 1, 1e9, "mfpt: a Monte Carlo walk still walking is censored here"),
        number_key("robustness.mfpt.confidence", "-", 0.95, 0.5, 0.9999, "mfpt: confidence level of the Monte Carlo interval"),
        string_key("robustness.mfpt.chain", "sampled", {"mesh", "sampled"},
            "mfpt: the Markov chain's states: a mesh over the cycle's slowest modes (stand-ins on its plane), or "
            "sampled true post-impact states, each step exact and its end state snapped to the nearest one "
            "(robustness.mfpt.spacing)"),
        number_key("robustness.mfpt.radius", "-", 100.0, 0.5, 1e6,
            "mfpt, chain sampled: end states further from the cycle than this (in standard deviations of the "
            "linearised stationary spread, each direction's variance floored at 1% of the largest) do not become nodes"),
        number_key("robustness.mfpt.spacing", "-", 0.5, 1e-3, 10,
            "mfpt, chain sampled: node spacing, in standard deviations of the next state's linearised spread "
            "(a snap to a node moves the next state by at most this much)"),
        number_key("robustness.mfpt.spacing_own_weight", "-", 0.1, 0.0, 10,
            "mfpt, chain sampled: weight of the state's own deviation in the snapping metric, beside the next "
            "state's (the directions a step forgets at first order still act at second order)"),
        string_key("robustness.mfpt.mc_terrain", "continuous", {"continuous", "nodes"},
            "mfpt: the Monte Carlo's landing heights: drawn from the terrain distribution, or each draw replaced by "
            "its bin's terrain node (the chain's own terrain, same streams: separates the chain's discretisation "
            "from the terrain's)"),
        integer_key("robustness.mfpt.max_nodes", 200000, 1, 1e8,
                "mfpt, chain sampled: most nodes; end states left further than the spacing from every node end "
                "the chain's walk (markov_exit_probability)"),
        integer_key("robustness.mfpt.min_nodes", 20000, 0, 1e8,
                "mfpt, chain sampled: fewest nodes before refinement: while the exploration gives fewer, the spacing "
                "shrinks by a factor 0.8 and the end states already stepped are covered at it"),
        integer_key("robustness.mfpt.refine_rounds", 8, 0, 1000,
                "mfpt, chain sampled: rounds of refinement after the exploration: each adds, as nodes, the end "
                "states of the snaps that carry the largest first-order share of the chain's error"),
        number_key("robustness.mfpt.refine_fraction", "-", 0.1, 1e-6, 10,
            "mfpt, chain sampled: nodes each refinement round adds, as a fraction of the nodes it starts with"),
        integer_key("robustness.mfpt.mesh_dims", 0, 0, 3,
                "mfpt: Markov mesh dimension: the coordinates of the modes it spans, by modulus (a real multiplier: "
                "one, a complex pair: two); 0: the dominant mode's. Spanning every mode a step remembers makes "
                "the reduction exact (compass gait: 3)"),
        integer_key("robustness.mfpt.mesh", 51, 3, 2001,
                "mfpt: Markov mesh points per axis of the dominant mode (odd: one on the cycle)"),
        number_key("robustness.mfpt.mesh_sigmas_minor", "-", 0.0, 0.0, 100,
            "mfpt: mesh half-width along the modes after the dominant one, in standard deviations of their linearised stationary spread (0: robustness.mfpt.mesh_sigmas)"),
        integer_key("robustness.mfpt.mesh_minor", 0, 0, 2001,
                "mfpt: Markov mesh points per axis of the modes after the dominant one (mesh_dims beyond it; 0: as robustness.mfpt.mesh)"),
        number_key("robustness.mfpt.mesh_sigmas", "-", 8.0, 0.5, 100,
            "mfpt: mesh half-width in standard deviations of the linearised stationary spread (outside: a fall)"),
        integer_key("robustness.mfpt.terrain_nodes", 41, 2, 1001,
            "mfpt: equal-probability bins (represented as robustness.mfpt.node_placement says) that discretise "
            "the terrain in the Markov chain (its error falls as 1/Q: about 30/Q steps on both walkers measured)"),
        integer_key("robustness.mfpt.terrain_tail_bins", 4, 2, 100,
                "mfpt, terrain_bins split_tails: bins each outer equal-probability bin is cut into (equal widths out to "
                "robustness.mfpt.terrain_tail_sd, then the rest of the tail)"),
        string_key("robustness.mfpt.terrain_bins", "auto", {"auto", "equal_probability", "split_tails"},
            "mfpt: the chain's terrain bins: Q of equal probability, or (normal heights, chain sampled) those with each "
            "outer bin cut into robustness.mfpt.terrain_tail_bins, each with its probability (represents the tails that "
            "equal-probability bins cut off at about 2 sd: the paper's controlled gait falls from them); auto: "
            "split_tails with the sampled chain, equal_probability with the mesh chain"),
        number_key("robustness.mfpt.terrain_tail_sd", "-", 4.0, 0.5, 20,
            "mfpt, terrain_bins split_tails: the split outer bins reach out to this many standard deviations, the last one beyond"),
        string_key("robustness.mfpt.interpolation", "cubic", {"linear", "cubic"},
            "mfpt: how the Markov chain spreads a step's end state over the mesh: (bi)linear weights (a "
            "probability, but adds spread), or cubic convolution (Keys, exact for quadratics; weights may be negative)"),
        integer_key("robustness.mfpt.projected_samples", 0, 0, 1e8,
            "mfpt: walks of a Monte Carlo that applies the chain's reduction before every step (0: none); separates the chain's reduction error from its discretisation"),
        string_key("robustness.mfpt.reduction", "image", {"image", "spectral", "regression"},
            "mfpt: which chain state a step's end state goes to: the one whose stand-in's image has the end state's mesh coordinates (image; the spectral one where no stand-in in the mesh has), the projection of the state the step started from (spectral: compass gait 8% low), or that with the dropped modes at their linearised conditional mean (regression: the error changes sign)"),
        string_key("robustness.mfpt.node_placement", "variance_matched", {"variance_matched", "conditional_mean"},
            "mfpt: heights of the Markov chain's terrain nodes: the equal-probability bins' conditional means scaled "
            "so their variance is the terrain's, or the conditional means themselves (they lose the within-bin "
            "variance, 3.6% at 11 nodes: the chain falls too rarely)"),
        string_key("robustness.mfpt.fall_probability", "nodes", {"nodes", "thresholds"},
            "mfpt: a Markov state's fall probability: the fraction of its terrain nodes that fall, or the exact "
            "terrain probability outside the step's fall thresholds in the landing height (an extra sweep, "
            "bisection to 1e-3 sd; measured to change the first-passage time by 0.1-1.4%)"),
  };
}

}  // namespace stridemap
