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
// Too few nodes (robustness.mfpt.min_nodes; a walker of few dimensions at a spacing meant for six):
// the spacing shrinks by kSpacingShrink, the end states already stepped are covered at it, and the
// exploration goes on from the nodes that adds, until there are enough.
//
// Refinement (robustness.mfpt.refine_rounds): the snap's error is not spread evenly. To first order
// the chain's figure is off by sum_jq v_j p_q (m(x_jq) - m(y_nn(jq))), v_j the expected visits to
// node j from the cycle ((I - T)^T v = e_0), m the expected steps; with m's gradient at the node
// snapped to (least squares over its 2N + 2 nearest nodes, metric units) each snap's share is
//   eta_jq = v_j p_q grad m(y_k) . (z_jq - z_k).
// On the paper's controlled gait (1 cm, spacing 0.5) half of sum |eta| sits in 0.1% of the snaps,
// from 132 nodes within 4 sd of the cycle, where the walks spend their steps and m falls from 478 to
// 1 over a few sd (states that fall next step lie that close in the floored metric); the figure was
// 219 steps (46%) low by that estimate. Each round makes nodes of the end states of the snaps of
// largest |eta| (robustness.mfpt.refine_fraction of the nodes; one a node of the same round already
// halved is skipped), explores from them as above, and solves again. Measured on 21 split-tail
// terrain nodes: 477.7, 570.7, 618.6, 622.9, 624.6, 626.4, 627.5, 627.9, 628.9 over rounds 0-8 (31k to
// 68k nodes, 140 s), the Monte Carlo on the same nodes 627; without refinement the spacing must come
// down to 0.3 (170k nodes) for 578. Each round's figure and first-order estimate (error_estimate,
// which overstates what is left: its gradients are rough) are in the summary (sampled_rounds).
//
// The snap is the chain's error; measured figures (spacing, terrain nodes, the Monte Carlos) are in
// the README (robustness, the mean first-passage time).
#include "mfpt_sampled.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nanoflann.hpp>

#include "stridemap/returnmap/return_map.hpp"

namespace stridemap::robustness_detail {

namespace {

constexpr double kSpacingShrink = 0.8;  // per pass while the nodes number fewer than robustness.mfpt.min_nodes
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
  double spacing = su.spacing;  // shrunk while the nodes number fewer than su.min_nodes
  // an end state further than the spacing from every node becomes one (within the radius, while the
  // budget lasts)
  auto cover = [&](const Eigen::VectorXd& x) {
    if ((Sp_root * (x - su.xs)).norm() > su.radius) return;
    if (nearest(tree, cloud, Wm * (x - su.xs)).second <= spacing) return;
    if (long(nodes.size()) >= su.max_nodes) {
      budget_reached = true;
      ++budget_left_out;
      return;
    }
    add_node(x);
  };
  // breadth-first exploration from the nodes [first, end): generations until every walking end state
  // within the radius is covered (or the budget is spent); false if a sweep stopped before its end
  auto explore = [&](long first, int round) -> bool {
    for (; first < long(nodes.size()); ++generation) {
      const long last = long(nodes.size());  // this generation: nodes [first, last)
      const std::vector<Eigen::VectorXd> batch(nodes.begin() + first, nodes.end());
      char stage[64];
      std::snprintf(stage, sizeof stage, "sampled_g%ld_%s", generation, su.tag.c_str());
      const json extra = {{"roughness", su.sd},      {"spacing", su.spacing}, {"spacing_now", spacing},
                          {"min_nodes", su.min_nodes},
                          {"own_weight", su.off_weight}, {"radius", su.radius},
                          {"max_nodes", su.max_nodes},   {"nodes", Q},
                          {"generation", generation},    {"first", first},
                          {"last", last},                {"round", round},
                          {"refine_rounds", su.refine_rounds}, {"refine_fraction", su.refine_fraction}};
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
      if (!sw.complete) return false;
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
          cover(x);
        }
      }
      first = last;
    }
    return true;
  };

  // the chain: T (node -> nearest node of each walking end state), b (probability of walking on),
  // e (probability of walking to an uncovered state: the walk ends there); snap[j * Q + q]: the
  // node a walking end state is snapped to (-1: fell or uncovered)
  struct Chain {
    Eigen::SparseMatrix<double, Eigen::RowMajor> M;
    Eigen::VectorXd b, e;
    std::vector<long> snap;
    long fall_steps = 0, exits = 0, snaps = 0;
    double snap_max = 0.0, snap_sum = 0.0;
    std::map<std::string, long> falls_by_label;
  };
  auto build = [&]() {
    Chain c;
    const long K = long(nodes.size());
    c.M.resize(K, K);
    c.M.reserve(Eigen::VectorXi::Constant(K, Q + 1));
    c.b = Eigen::VectorXd::Zero(K);
    c.e = Eigen::VectorXd::Zero(K);
    c.snap.assign(static_cast<size_t>(K * Q), -1);
    for (long j = 0; j < K; ++j) {
      std::map<long, double> row;
      for (int q = 0; q < Q; ++q) {
        const Eigen::VectorXd& x = ends[j][q];
        if (x.size() == 0) {
          ++c.fall_steps;
          ++c.falls_by_label[fall_label[j][q]];
          continue;
        }
        c.b[j] += su.p[q];
        const auto [k, dist] = nearest(tree, cloud, Wm * (x - su.xs));
        if (dist > spacing) {
          c.e[j] += su.p[q];
          ++c.exits;
          continue;
        }
        c.snap[static_cast<size_t>(j * Q + q)] = k;
        c.snap_max = std::max(c.snap_max, dist);
        c.snap_sum += dist;
        ++c.snaps;
        row[k] += su.p[q];
      }
      bool diagonal = false;
      for (const auto& [col, t] : row) {
        if (col == j) diagonal = true;
        c.M.insert(j, col) = (col == j ? 1.0 : 0.0) - t;
      }
      if (!diagonal) c.M.insert(j, j) = 1.0;
    }
    c.M.makeCompressed();
    return c;
  };

  if (!explore(0, 0)) return out;
  // too few nodes (a walker of few dimensions, or a coarse spacing): shrink the spacing, cover the end
  // states already stepped at the new one, explore what that adds
  while (long(nodes.size()) < su.min_nodes && !budget_reached && spacing > 1e-2 * su.spacing) {
    spacing *= kSpacingShrink;
    const long first = long(nodes.size());
    for (long j = 0; j < first; ++j)
      for (int q = 0; q < Q; ++q)
        if (ends[j][q].size() > 0) cover(ends[j][q]);
    if (!explore(first, 0)) return out;
  }
  Chain chain;
  std::vector<Eigen::VectorXd> sol;
  json rounds = json::array();
  for (int round = 0;; ++round) {
    chain = build();
    sol = solve_chain(chain.M, {chain.b, chain.e});
    const long K = long(nodes.size());
    json r = {{"round", round}, {"markov", sol[0][0]}, {"nodes", K}, {"exit_probability", sol[1][0]}};
    if (round == su.refine_rounds || budget_reached) {
      rounds.push_back(r);
      break;
    }
    // refinement (robustness.mfpt.refine_rounds): each snap's first-order share of the chain's error,
    //   eta_jq = v_j p_q grad m(y_k) . (z_jq - z_k),
    // v the expected visits to each node from the cycle ((I - T)^T v = e_0), grad m the expected
    // steps' gradient at the node snapped to (least squares over its nearest nodes, metric units);
    // the end states of the snaps of largest |eta| become nodes
    Eigen::SparseMatrix<double, Eigen::RowMajor> Mt = chain.M.transpose();
    Eigen::VectorXd e0 = Eigen::VectorXd::Zero(K);
    e0[0] = 1.0;
    const Eigen::VectorXd v = solve_chain(Mt, {e0})[0];
    const Eigen::VectorXd& m = sol[0];
    const int neighbours = static_cast<int>(std::min<long>(2 * N + 2, K - 1));
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(N, K);
    if (neighbours >= N) {
      std::vector<size_t> idx(static_cast<size_t>(neighbours + 1));
      std::vector<double> d2(static_cast<size_t>(neighbours + 1));
      for (long k = 0; k < K; ++k) {
        const double* zk = &cloud.z[static_cast<size_t>(k * N)];
        nanoflann::KNNResultSet<double, size_t> res(static_cast<size_t>(neighbours + 1));
        res.init(idx.data(), d2.data());
        tree.findNeighbors(res, zk, nanoflann::SearchParams());
        Eigen::MatrixXd X(neighbours, N);
        Eigen::VectorXd y(neighbours);
        int rows = 0;
        for (size_t t = 0; t < res.size() && rows < neighbours; ++t) {
          if (long(idx[t]) == k) continue;
          for (int i = 0; i < N; ++i) X(rows, i) = cloud.z[idx[t] * size_t(N) + size_t(i)] - zk[i];
          y[rows] = m[long(idx[t])] - m[k];
          ++rows;
        }
        X.conservativeResize(rows, N);
        y.conservativeResize(rows);
        Eigen::MatrixXd XtX = X.transpose() * X;
        XtX.diagonal().array() += 1e-9 * std::max(XtX.trace(), 1e-300);
        G.col(k) = XtX.ldlt().solve(X.transpose() * y);
      }
    }
    struct Candidate {
      double eta;
      long jq;
      double dist;
    };
    std::vector<Candidate> cand;
    double eta_signed = 0.0, eta_abs = 0.0;
    for (long j = 0; j < K; ++j)
      for (int q = 0; q < Q; ++q) {
        const long k = chain.snap[static_cast<size_t>(j * Q + q)];
        if (k < 0) continue;
        const Eigen::VectorXd z = Wm * (ends[j][q] - su.xs);
        const Eigen::Map<const Eigen::VectorXd> zk(&cloud.z[static_cast<size_t>(k * N)], N);
        const double eta = std::abs(v[j]) * su.p[q] * G.col(k).dot(z - zk);
        eta_signed += eta;
        eta_abs += std::abs(eta);
        const double dist = (z - zk).norm();
        if (dist > 0.0) cand.push_back({std::abs(eta), j * Q + q, dist});
      }
    r["error_estimate"] = eta_signed;
    r["error_indicator_sum"] = eta_abs;
    rounds.push_back(r);
    std::sort(cand.begin(), cand.end(), [](const Candidate& x, const Candidate& y) {
      return x.eta != y.eta ? x.eta > y.eta : x.jq < y.jq;
    });
    const long add = std::max<long>(1, long(std::ceil(su.refine_fraction * double(K))));
    long added = 0;
    for (const Candidate& c : cand) {
      if (added >= add) break;
      if (long(nodes.size()) >= su.max_nodes) {
        budget_reached = true;
        break;
      }
      const Eigen::VectorXd& x = ends[c.jq / Q][c.jq % Q];
      // a node added this round already halved this snap: skip it
      if (nearest(tree, cloud, Wm * (x - su.xs)).second < 0.5 * c.dist) continue;
      add_node(x);
      ++added;
    }
    if (added == 0) break;
    if (!explore(K, round + 1)) return out;
  }
  out.entry["markov"] = sol[0][0];
  out.entry["markov_exit_probability"] = sol[1][0];
  out.entry["markov_states"] = long(nodes.size());
  out.entry["markov_fall_transitions"] = chain.fall_steps;
  out.entry["markov_fall_labels"] = chain.falls_by_label;
  out.entry["markov_exit_transitions"] = chain.exits;
  out.entry["sampled_generations"] = generation;
  out.entry["sampled_rounds"] = rounds;
  out.entry["sampled_budget_reached"] = budget_reached;
  out.entry["sampled_budget_left_out"] = budget_left_out;
  out.entry["sampled_snap_mean"] = chain.snaps > 0 ? chain.snap_sum / double(chain.snaps) : 0.0;
  out.entry["sampled_snap_max"] = chain.snap_max;
  out.entry["sampled_spacing"] = spacing;
  out.entry["start_walk_probability"] = chain.b[0];
  out.complete = true;
  return out;
}

}  // namespace stridemap::robustness_detail
