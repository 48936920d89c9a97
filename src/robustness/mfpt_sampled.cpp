// The mean first-passage time's Markov chain on sampled true states (robustness.mfpt.chain =
// sampled): cell mapping on the states the walker reaches, in the spirit of the meshes that Saglam and
// Byl build by exploring the reachable post-impact states ("Robust policies via meshing for
// metastable rough terrain walking", RSS 2014) for Byl and Tedrake's metastability (IJRR 28(8), 2009).
//
// The chain's states are nodes y_j, each a true post-impact state (biped3d: mirrored to the starting
// side), y_0 the cycle's x*. From a node, a step with each of the Q terrain nodes h_q (probability
// p_q; robustness.mfpt.terrain_bins) falls or walks to x_jq = P(y_j, h_q) exactly (one simulated
// step), and the chain goes on from the node nearest x_jq: the walker's own step, with the state it
// ends in snapped to the nearest node. Nothing is projected and no mesh plane is assumed, so the nodes
// follow the curved set the walker's states lie on (the paper's controlled gait, whose stand-ins on a
// flat mesh fall where the true states walk), in as many coordinates as that set has. The chain is
// non-negative (no interpolation weights). As the spacing shrinks it tends to the walker on the
// Q-valued terrain, which robustness.mfpt.mc_terrain = nodes walks by Monte Carlo on the same streams:
// the chain's own error and the terrain's are told apart. The snaps do not pile up: nearby nodes
// stepped with the same h_q land near each other (the step contracts), so an end state lies close to
// earlier ones. Tried and not kept: heights drawn per node within each bin (the true distribution,
// tails included): the chain did not converge in the spacing (simplest walker 26.01, 26.28, 25.87 at
// spacing 0.15, 0.11, 0.075 against the Monte Carlo's 26.93 [26.59, 27.27]; compass gait 40.12 at
// 0.15 against 42.07 [41.49, 42.65]): a node's heights are reused each time a walk returns to it, so
// the terrain along the chain's walks is not independent, and the snaps are no longer contracted.
//
// "Nearest" is in the metric of what the snap changes: a node y instead of x changes the next state by
// A (y - x) to first order, so the distance is
//   d(x, y)^2 = |A (y - x)|^2_{S^-1} + w^2 |y - x|^2_{S^-1},
// S the linearised stationary covariance of the post-impact state (S = A S A^T + b b^T sd^2) with
// each eigenvalue floored at kSpreadFloor of the largest, w = robustness.mfpt.spacing_own_weight: the
// deviation of the next state in its own standard deviations, plus a weight on the state's own (a step
// depends on the directions A kills at second order: the reduction that dropped them cost the compass
// gait 9%, mfpt.cpp). In these units a snap moves the next state by at most robustness.mfpt.spacing.
//
// Nodes by exploration (breadth first, generation by generation, each generation's steps one sweep):
// from each new node, its Q end states; in the order (node, bin) each walking end state further than
// the spacing from every node becomes a node, if within robustness.mfpt.radius of the cycle
// (|x - x*|_{S^-1}) and while the nodes number fewer than robustness.mfpt.max_nodes. An end state
// left further than the spacing from every node (outside that radius, or past the budget) ends the
// chain's walk after the step it walked (counted as a fall, as the mesh chain counts leaving its
// mesh; markov_exit_probability says how often).
// Expected steps from node j: g_j = sum_q p_q walks_jq (1 + covered_jq g_{nn(jq)}), solved as
// (I - T) g = b; the chain's figure is g_0.
//
// The snap is the chain's error; measured figures (spacing, terrain nodes, the Monte Carlos) are in
// the README (robustness, the mean first-passage time).
#include "mfpt_sampled.hpp"

#include <Eigen/Sparse>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nanoflann.hpp>

#include "stridemap/returnmap/return_map.hpp"

namespace stridemap::robustness_detail {

namespace {

constexpr double kSpreadFloor = 1e-2;  // variance floor, relative to the largest (sd: 0.1 of the largest)

// The nodes' metric coordinates (z = W (x - x*), |z - z'| = d(x, x')), as nanoflann's dataset.
struct NodeCloud {
  int dim = 0;
  std::vector<double> z;  // node-major
  size_t kdtree_get_point_count() const { return dim == 0 ? 0 : z.size() / size_t(dim); }
  double kdtree_get_pt(size_t i, size_t k) const { return z[i * size_t(dim) + k]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using NodeTree = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, NodeCloud>, NodeCloud>;

// The nearest node to z (index, distance); (-1, inf) with no nodes.
std::pair<long, double> nearest(const NodeTree& tree, const NodeCloud& cloud, const Eigen::VectorXd& z) {
  if (cloud.kdtree_get_point_count() == 0) return {-1, INFINITY};
  size_t index = 0;
  double d2 = 0.0;
  nanoflann::KNNResultSet<double, size_t> result(1);
  result.init(&index, &d2);
  tree.findNeighbors(result, z.data(), nanoflann::SearchParams());
  return {long(index), std::sqrt(d2)};
}

// Symmetric square root and pseudo-inverse of a symmetric positive semi-definite matrix (eigenvalues
// below 1e-12 of the largest count as zero).
Eigen::MatrixXd psd_function(const Eigen::MatrixXd& S, bool inverse, bool root) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (S + S.transpose()));
  Eigen::VectorXd d = es.eigenvalues();
  const double cut = 1e-12 * std::max(d.cwiseAbs().maxCoeff(), 1e-300);
  for (int i = 0; i < d.size(); ++i) {
    double v = d[i] > cut ? d[i] : 0.0;
    if (inverse) v = v > 0.0 ? 1.0 / v : 0.0;
    if (root) v = std::sqrt(v);
    d[i] = v;
  }
  return es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

SampledChainResult sampled_chain(const Config& config, const Config& sweeps_config, const SweepOptions& base,
                                 const SampledChainSetup& su) {
  SampledChainResult out;
  const int N = static_cast<int>(su.xs.size());
  const int Q = static_cast<int>(su.h.size());
  Eigen::MatrixXd S = stationary_covariance(su.A, su.bh * su.bh.transpose() * su.sd * su.sd, 100000);
  {
    // the linearised spread is thin where the true one is not: compass gait, 2.5 mm, a direction of sd
    // 1.3e-4 (the others 0.01-0.075) in which the walker's states lie 10-50 of those sd out
    // (second order in the landing height); floor the variances at kSpreadFloor of the largest
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (S + S.transpose()));
    Eigen::VectorXd d = es.eigenvalues();
    const double floor = kSpreadFloor * d.maxCoeff();
    for (int i = 0; i < d.size(); ++i) d[i] = std::max(d[i], floor);
    S = es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
  }
  const Eigen::MatrixXd Sp = psd_function(S, true, false);
  const Eigen::MatrixXd Wm =
      psd_function(su.A.transpose() * Sp * su.A + su.off_weight * su.off_weight * Sp, false, true);
  const Eigen::MatrixXd Sp_root = psd_function(S, true, true);  // |x - x*|_{S^-1} = |Sp_root (x - x*)|

  NodeCloud cloud;
  cloud.dim = N;
  NodeTree tree(N, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  std::vector<Eigen::VectorXd> nodes;
  auto add_node = [&](const Eigen::VectorXd& x) {
    nodes.push_back(x);
    const Eigen::VectorXd z = Wm * (x - su.xs);
    cloud.z.insert(cloud.z.end(), z.data(), z.data() + N);
    tree.addPoints(static_cast<uint32_t>(nodes.size() - 1), static_cast<uint32_t>(nodes.size() - 1));
  };
  add_node(su.xs);

  // end states of every node's Q steps (empty: the step fell), by node
  std::vector<std::vector<Eigen::VectorXd>> ends;
  std::vector<std::vector<std::string>> fall_label;
  const int side = su.side;
  const bool biped = su.biped;
  const std::vector<double> hq = su.h;
  long generation = 0, budget_left_out = 0;
  bool budget_reached = false;
  for (long first = 0; first < long(nodes.size()); ++generation) {
    const long last = long(nodes.size());  // this generation: nodes [first, last)
    const std::vector<Eigen::VectorXd> batch(nodes.begin() + first, nodes.end());
    char stage[64];
    std::snprintf(stage, sizeof stage, "sampled_g%ld_%s", generation, su.tag.c_str());
    const json extra = {{"roughness", su.sd},         {"spacing", su.spacing},   {"own_weight", su.off_weight},
                        {"radius", su.radius},        {"max_nodes", su.max_nodes}, {"nodes", Q},
                        {"generation", generation}, {"first", first},          {"last", last}};
    const SweepResult sw = run_sweep(
        (last - first) * Q,
        [config, side, biped, batch, hq, Q]() -> SampleTask {
          std::shared_ptr<DisturbedWalker> w(make_walker(config).release());
          return [w, side, biped, batch, hq, Q](long i) {
            StepDisturbance d;
            d.ground_height = hq[static_cast<size_t>(i % Q)];
            const StepSummary s = w->step(batch[static_cast<size_t>(i / Q)], side, &d);
            if (s.outcome != Outcome::kWalking) return json{{"fall", outcome_name(s.outcome)}};
            const Eigen::VectorXd xn = biped ? w->mirror(s.x_plus) : s.x_plus;
            return json{{"x", std::vector<double>(xn.data(), xn.data() + xn.size())}};
          };
        },
        stage_options(base, "mfpt", stage, sweeps_config, extra));
    out.computed += sw.computed;
    out.resumed += sw.resumed;
    if (!sw.complete) return out;
    // new nodes, in the order (node, q): deterministic whatever the threads
    for (long j = first; j < last; ++j) {
      ends.emplace_back(static_cast<size_t>(Q));
      fall_label.emplace_back(static_cast<size_t>(Q));
      for (int q = 0; q < Q; ++q) {
        const json& rec = sw.records[static_cast<size_t>((j - first) * Q + q)];
        if (!rec.contains("x")) {
          fall_label.back()[q] = rec["fall"].get<std::string>();
          continue;
        }
        const std::vector<double> v = rec["x"].get<std::vector<double>>();
        const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size()));
        ends.back()[q] = x;
        if ((Sp_root * (x - su.xs)).norm() > su.radius) continue;
        if (nearest(tree, cloud, Wm * (x - su.xs)).second <= su.spacing) continue;
        if (long(nodes.size()) >= su.max_nodes) {
          budget_reached = true;
          ++budget_left_out;
          continue;
        }
        add_node(x);
      }
    }
    first = last;
  }

  // the chain: T (node -> nearest node of each walking end state), b (probability of walking on),
  // e (probability of walking to an uncovered state: the walk ends there)
  const long K = long(nodes.size());
  Eigen::SparseMatrix<double, Eigen::RowMajor> M(K, K);
  M.reserve(Eigen::VectorXi::Constant(K, Q + 1));
  Eigen::VectorXd b = Eigen::VectorXd::Zero(K), e = Eigen::VectorXd::Zero(K);
  long fall_steps = 0, exits = 0;
  double snap_max = 0.0, snap_sum = 0.0;
  long snaps = 0;
  std::map<std::string, long> falls_by_label;
  for (long j = 0; j < K; ++j) {
    std::map<long, double> row;
    for (int q = 0; q < Q; ++q) {
      const Eigen::VectorXd& x = ends[j][q];
      if (x.size() == 0) {
        ++fall_steps;
        ++falls_by_label[fall_label[j][q]];
        continue;
      }
      b[j] += su.p[q];
      const auto [k, dist] = nearest(tree, cloud, Wm * (x - su.xs));
      if (dist > su.spacing) {
        e[j] += su.p[q];
        ++exits;
        continue;
      }
      snap_max = std::max(snap_max, dist);
      snap_sum += dist;
      ++snaps;
      row[k] += su.p[q];
    }
    bool diagonal = false;
    for (const auto& [col, t] : row) {
      if (col == j) diagonal = true;
      M.insert(j, col) = (col == j ? 1.0 : 0.0) - t;
    }
    if (!diagonal) M.insert(j, j) = 1.0;
  }
  M.makeCompressed();
  const std::vector<Eigen::VectorXd> sol = solve_chain(M, {b, e});
  out.entry["markov"] = sol[0][0];
  out.entry["markov_exit_probability"] = sol[1][0];
  out.entry["markov_states"] = K;
  out.entry["markov_fall_transitions"] = fall_steps;
  out.entry["markov_fall_labels"] = falls_by_label;
  out.entry["markov_exit_transitions"] = exits;
  out.entry["sampled_generations"] = generation;
  out.entry["sampled_budget_reached"] = budget_reached;
  out.entry["sampled_budget_left_out"] = budget_left_out;
  out.entry["sampled_snap_mean"] = snaps > 0 ? snap_sum / double(snaps) : 0.0;
  out.entry["sampled_snap_max"] = snap_max;
  out.entry["start_walk_probability"] = b[0];
  out.complete = true;
  return out;
}

}  // namespace stridemap::robustness_detail
