// The mean first-passage time's Markov chain on sampled true states (Byl & Tedrake, "Metastable
// walking machines", IJRR 28(8), 2009; cell mapping on the states the walker reaches, in the spirit
// of Saglam & Byl, "Robust policies via meshing for metastable rough terrain walking", RSS 2014).
//
// The chain's states are nodes y_j, true post-impact states (biped3d: mirrored to the starting side),
// y_0 the cycle's x*. From a node, a step with each terrain node h_q (probability p_q) falls or walks
// to x_jq = P(y_j, h_q) exactly (one simulated step), and the chain goes on from the node nearest
// x_jq. Nothing is projected, so the nodes follow the curved set the walker's states lie on; the
// chain is non-negative. As the spacing shrinks it tends to the walker on the Q-valued terrain, which
// the Monte Carlo on the terrain nodes walks on the same streams.
//
// "Nearest" is in the metric of what the snap changes: a node y instead of x changes the next state
// by A (y - x) to first order, so d(x, y)^2 = |A (y - x)|^2_{S^-1} + w^2 |y - x|^2_{S^-1}, S the
// linearised stationary covariance (S = A S A^T + b b^T sd^2, each eigenvalue floored at kSpreadFloor
// of the largest), w = spacing_own_weight (a step depends on the directions A kills at second order).
// A snap moves the next state by at most the spacing.
//
// Nodes by breadth-first exploration, one sweep per generation: each walking end state further than
// the spacing from every node becomes one (within the radius of the cycle, while the budget lasts);
// one left further ends the chain's walk (counted as a fall; markov_exit_probability). Too few nodes
// (min_nodes): the spacing shrinks by kSpacingShrink and the stepped end states are covered again.
// Expected steps from node j: g_j = sum_q p_q walks_jq (1 + covered_jq g_{nn(jq)}), solved as
// (I - T) g = b; the figure is g_0.
//
// Refinement: to first order the figure is off by sum_jq v_j p_q (m(x_jq) - m(y_nn(jq))), v the
// expected visits ((I - T)^T v = e_0); with m's gradient at the node snapped to (least squares over
// its 2N + 2 nearest nodes) each snap's share is eta_jq = v_j p_q grad m(y_k) . (z_jq - z_k). Each
// round makes nodes of the end states of the snaps of largest |eta| and explores from them. The error
// is concentrated (docs/mfpt.md: the measured figures), so a few rounds do what a fine spacing did.
#include "sampled_chain.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nanoflann.hpp>

#include "chain_solve.hpp"

namespace stridemap::robustness_detail {

namespace {

constexpr double kSpacingShrink = 0.8;  // per pass while the nodes number fewer than min_nodes
constexpr double kSpreadFloor = 1e-2;   // variance floor, relative to the largest (sd: 0.1 of the largest)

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

// The linearised stationary covariance with its variances floored at kSpreadFloor of the largest:
// the linearised spread is thin where the true one is not (compass gait, 2.5 mm: a direction of sd
// 1.3e-4, the others 0.01-0.075, in which the walker's states lie 10-50 of those sd out, second order
// in the landing height).
Eigen::MatrixXd floored_spread(const SampledChainSetup& su) {
  const Eigen::MatrixXd S = stationary_covariance(su.A, su.bh * su.bh.transpose() * su.sd * su.sd, 100000);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (S + S.transpose()));
  Eigen::VectorXd d = es.eigenvalues();
  const double floor = kSpreadFloor * d.maxCoeff();
  for (int i = 0; i < d.size(); ++i) d[i] = std::max(d[i], floor);
  return es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
}

// The chain on the current nodes: M = I - T (node -> nearest node of each walking end state), b (the
// probability of walking on), e (of walking to an uncovered state: the walk ends there); snap[j * Q +
// q]: the node a walking end state is snapped to (-1: fell or uncovered).
struct Chain {
  Eigen::SparseMatrix<double, Eigen::RowMajor> M;
  Eigen::VectorXd b, e;
  std::vector<long> snap;
  long fall_steps = 0, exits = 0, snaps = 0;
  double snap_max = 0.0, snap_sum = 0.0;
  std::map<std::string, long> falls_by_label;
};

class SampledChain {
 public:
  SampledChain(const Config& config, const std::string& fingerprint, const SweepOptions& base,
               const SampledChainOptions& options, const SampledChainSetup& setup)
      : config_(config), fingerprint_(fingerprint), base_(base), o_(options), su_(setup),
        N_(static_cast<int>(setup.xs.size())), Q_(static_cast<int>(setup.terrain.h.size())),
        cloud_{N_, {}}, tree_(N_, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(10)), spacing_(options.spacing) {
    const Eigen::MatrixXd S = floored_spread(su_);
    const Eigen::MatrixXd Sp = psd_function(S, true, false);
    Wm_ = psd_function(su_.A.transpose() * Sp * su_.A + o_.own_weight * o_.own_weight * Sp, false, true);
    Sp_root_ = psd_function(S, true, true);  // |x - x*|_{S^-1} = |Sp_root (x - x*)|
    add_node(su_.xs);
  }
  SampledChain(const SampledChain&) = delete;
  SampledChain& operator=(const SampledChain&) = delete;

  SampledChainResult run();

 private:
  // The nearest node to x (index, metric distance); (-1, inf) with no nodes.
  std::pair<long, double> nearest(const Eigen::VectorXd& x) const;
  void add_node(const Eigen::VectorXd& x);
  void cover(const Eigen::VectorXd& x);
  bool explore(long first, int round);
  Chain build() const;
  Eigen::MatrixXd value_gradients(const Eigen::VectorXd& m) const;
  long refine(const Chain& chain, const Eigen::VectorXd& m, SampledChainRound& r);
  SampledChainFigures figures(const Chain& chain, const std::vector<Eigen::VectorXd>& sol) const;

  const Config& config_;
  const std::string& fingerprint_;
  const SweepOptions& base_;
  const SampledChainOptions& o_;
  const SampledChainSetup& su_;
  const int N_, Q_;
  NodeCloud cloud_;
  NodeTree tree_;
  Eigen::MatrixXd Wm_, Sp_root_;
  std::vector<Eigen::VectorXd> nodes_;
  std::vector<std::vector<Eigen::VectorXd>> ends_;  // every node's Q end states (empty: the step fell)
  std::vector<std::vector<std::string>> fall_label_;
  long generation_ = 0, budget_left_out_ = 0;
  bool budget_reached_ = false;
  double spacing_;  // shrunk while the nodes number fewer than min_nodes
  std::vector<SampledChainRound> rounds_;
  SampledChainResult out_;
};

std::pair<long, double> SampledChain::nearest(const Eigen::VectorXd& x) const {
  if (cloud_.kdtree_get_point_count() == 0) return {-1, INFINITY};
  const Eigen::VectorXd z = Wm_ * (x - su_.xs);
  size_t index = 0;
  double d2 = 0.0;
  nanoflann::KNNResultSet<double, size_t> result(1);
  result.init(&index, &d2);
  tree_.findNeighbors(result, z.data(), nanoflann::SearchParams());
  return {long(index), std::sqrt(d2)};
}

void SampledChain::add_node(const Eigen::VectorXd& x) {
  nodes_.push_back(x);
  const Eigen::VectorXd z = Wm_ * (x - su_.xs);
  cloud_.z.insert(cloud_.z.end(), z.data(), z.data() + N_);
  tree_.addPoints(static_cast<uint32_t>(nodes_.size() - 1), static_cast<uint32_t>(nodes_.size() - 1));
}

// An end state further than the spacing from every node becomes one (within the radius, while the
// budget lasts).
void SampledChain::cover(const Eigen::VectorXd& x) {
  if ((Sp_root_ * (x - su_.xs)).norm() > o_.radius) return;
  if (nearest(x).second <= spacing_) return;
  if (long(nodes_.size()) >= o_.max_nodes) {
    budget_reached_ = true;
    ++budget_left_out_;
    return;
  }
  add_node(x);
}

// Breadth-first exploration from the nodes [first, end): generations until every walking end state
// within the radius is covered (or the budget is spent); false if a sweep stopped before its end.
bool SampledChain::explore(long first, int round) {
  const int Q = Q_, side = su_.side;
  const bool biped = su_.biped;
  const std::vector<double> hq = su_.terrain.h;
  for (; first < long(nodes_.size()); ++generation_) {
    const long last = long(nodes_.size());  // this generation: nodes [first, last)
    const std::vector<Eigen::VectorXd> batch(nodes_.begin() + first, nodes_.end());
    char stage[64];
    std::snprintf(stage, sizeof stage, "sampled_g%ld_%s", generation_, su_.tag.c_str());
    const json extra = {{"roughness", su_.sd}, {"spacing_now", spacing_}, {"generation", generation_},
                        {"first", first},      {"last", last},            {"round", round}};
    const SweepResult sw = run_sweep(
        (last - first) * Q,
        [config = config_, side, biped, batch, hq, Q]() -> SampleTask {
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
        stage_options(base_, "mfpt", stage, fingerprint_, extra));
    out_.computed += sw.computed;
    out_.resumed += sw.resumed;
    if (!sw.complete) return false;
    // new nodes, in the order (node, q): deterministic whatever the threads
    for (long j = first; j < last; ++j) {
      ends_.emplace_back(static_cast<size_t>(Q));
      fall_label_.emplace_back(static_cast<size_t>(Q));
      for (int q = 0; q < Q; ++q) {
        const json& rec = sw.records[static_cast<size_t>((j - first) * Q + q)];
        if (!rec.contains("x")) {
          fall_label_.back()[q] = rec["fall"].get<std::string>();
          continue;
        }
        const std::vector<double> v = rec["x"].get<std::vector<double>>();
        const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size()));
        ends_.back()[q] = x;
        cover(x);
      }
    }
    first = last;
  }
  return true;
}

Chain SampledChain::build() const {
  Chain c;
  const long K = long(nodes_.size());
  const std::vector<double>& p = su_.terrain.p;
  c.M.resize(K, K);
  c.M.reserve(Eigen::VectorXi::Constant(K, Q_ + 1));
  c.b = Eigen::VectorXd::Zero(K);
  c.e = Eigen::VectorXd::Zero(K);
  c.snap.assign(static_cast<size_t>(K * Q_), -1);
  for (long j = 0; j < K; ++j) {
    std::map<long, double> row;
    for (int q = 0; q < Q_; ++q) {
      const Eigen::VectorXd& x = ends_[j][q];
      if (x.size() == 0) {
        ++c.fall_steps;
        ++c.falls_by_label[fall_label_[j][q]];
        continue;
      }
      c.b[j] += p[q];
      const auto [k, dist] = nearest(x);
      if (dist > spacing_) {
        c.e[j] += p[q];
        ++c.exits;
        continue;
      }
      c.snap[static_cast<size_t>(j * Q_ + q)] = k;
      c.snap_max = std::max(c.snap_max, dist);
      c.snap_sum += dist;
      ++c.snaps;
      row[k] += p[q];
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
}

// The expected steps' gradient at every node (columns; metric units): least squares over its
// 2N + 2 nearest nodes, lightly regularised. Zero with too few nodes.
Eigen::MatrixXd SampledChain::value_gradients(const Eigen::VectorXd& m) const {
  const int N = N_;
  const long K = long(nodes_.size());
  const int neighbours = static_cast<int>(std::min<long>(2 * N + 2, K - 1));
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(N, K);
  if (neighbours < N) return G;
  std::vector<size_t> idx(static_cast<size_t>(neighbours + 1));
  std::vector<double> d2(static_cast<size_t>(neighbours + 1));
  for (long k = 0; k < K; ++k) {
    const double* zk = &cloud_.z[static_cast<size_t>(k * N)];
    nanoflann::KNNResultSet<double, size_t> res(static_cast<size_t>(neighbours + 1));
    res.init(idx.data(), d2.data());
    tree_.findNeighbors(res, zk, nanoflann::SearchParams());
    Eigen::MatrixXd X(neighbours, N);
    Eigen::VectorXd y(neighbours);
    int rows = 0;
    for (size_t t = 0; t < res.size() && rows < neighbours; ++t) {
      if (long(idx[t]) == k) continue;
      for (int i = 0; i < N; ++i) X(rows, i) = cloud_.z[idx[t] * size_t(N) + size_t(i)] - zk[i];
      y[rows] = m[long(idx[t])] - m[k];
      ++rows;
    }
    X.conservativeResize(rows, N);
    y.conservativeResize(rows);
    Eigen::MatrixXd XtX = X.transpose() * X;
    XtX.diagonal().array() += 1e-9 * std::max(XtX.trace(), 1e-300);
    G.col(k) = XtX.ldlt().solve(X.transpose() * y);
  }
  return G;
}

// One refinement round: each snap's first-order share of the chain's error,
//   eta_jq = v_j p_q grad m(y_k) . (z_jq - z_k),
// v the expected visits to each node from the cycle ((I - T)^T v = e_0); the end states of the snaps
// of largest |eta| become nodes (refine_fraction of the nodes; one a node of this round already
// halved is skipped). Fills r's error estimate; returns the nodes added.
long SampledChain::refine(const Chain& chain, const Eigen::VectorXd& m, SampledChainRound& r) {
  const int N = N_, Q = Q_;
  const long K = long(nodes_.size());
  Eigen::SparseMatrix<double, Eigen::RowMajor> Mt = chain.M.transpose();
  Eigen::VectorXd e0 = Eigen::VectorXd::Zero(K);
  e0[0] = 1.0;
  const Eigen::VectorXd v = solve_chain(Mt, {e0})[0];
  const Eigen::MatrixXd G = value_gradients(m);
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
      const Eigen::VectorXd z = Wm_ * (ends_[j][q] - su_.xs);
      const Eigen::Map<const Eigen::VectorXd> zk(&cloud_.z[static_cast<size_t>(k * N)], N);
      const double eta = std::abs(v[j]) * su_.terrain.p[q] * G.col(k).dot(z - zk);
      eta_signed += eta;
      eta_abs += std::abs(eta);
      const double dist = (z - zk).norm();
      if (dist > 0.0) cand.push_back({std::abs(eta), j * Q + q, dist});
    }
  r.estimated = true;
  r.error_estimate = eta_signed;
  r.error_indicator_sum = eta_abs;
  std::sort(cand.begin(), cand.end(), [](const Candidate& x, const Candidate& y) {
    return x.eta != y.eta ? x.eta > y.eta : x.jq < y.jq;
  });
  const long add = std::max<long>(1, long(std::ceil(o_.refine_fraction * double(K))));
  long added = 0;
  for (const Candidate& c : cand) {
    if (added >= add) break;
    if (long(nodes_.size()) >= o_.max_nodes) {
      budget_reached_ = true;
      break;
    }
    const Eigen::VectorXd& x = ends_[c.jq / Q][c.jq % Q];
    if (nearest(x).second < 0.5 * c.dist) continue;
    add_node(x);
    ++added;
  }
  return added;
}

SampledChainFigures SampledChain::figures(const Chain& chain, const std::vector<Eigen::VectorXd>& sol) const {
  SampledChainFigures f;
  f.markov = sol[0][0];
  f.exit_probability = sol[1][0];
  f.states = long(nodes_.size());
  f.fall_transitions = chain.fall_steps;
  f.fall_labels = chain.falls_by_label;
  f.exit_transitions = chain.exits;
  f.generations = generation_;
  f.rounds = rounds_;
  f.budget_reached = budget_reached_;
  f.budget_left_out = budget_left_out_;
  f.snap_mean = chain.snaps > 0 ? chain.snap_sum / double(chain.snaps) : 0.0;
  f.snap_max = chain.snap_max;
  f.spacing = spacing_;
  f.start_walk_probability = chain.b[0];
  return f;
}

SampledChainResult SampledChain::run() {
  if (!explore(0, 0)) return out_;
  // too few nodes (a walker of few dimensions, or a coarse spacing): shrink the spacing, cover the end
  // states already stepped at the new one, explore what that adds
  while (long(nodes_.size()) < o_.min_nodes && !budget_reached_ && spacing_ > 1e-2 * o_.spacing) {
    spacing_ *= kSpacingShrink;
    const long first = long(nodes_.size());
    for (long j = 0; j < first; ++j)
      for (int q = 0; q < Q_; ++q)
        if (ends_[j][q].size() > 0) cover(ends_[j][q]);
    if (!explore(first, 0)) return out_;
  }
  for (int round = 0;; ++round) {
    const Chain chain = build();
    const std::vector<Eigen::VectorXd> sol = solve_chain(chain.M, {chain.b, chain.e});
    const long K = long(nodes_.size());
    SampledChainRound r;
    r.round = round;
    r.markov = sol[0][0];
    r.nodes = K;
    r.exit_probability = sol[1][0];
    const bool last = round == o_.refine_rounds || budget_reached_;
    const long added = last ? 0 : refine(chain, sol[0], r);
    rounds_.push_back(r);
    if (last || added == 0) {
      out_.figures = figures(chain, sol);
      out_.complete = true;
      return out_;
    }
    if (!explore(K, round + 1)) return out_;
  }
}

}  // namespace

SampledChainResult sampled_chain(const Config& config, const std::string& fingerprint, const SweepOptions& base,
                                 const SampledChainOptions& options, const SampledChainSetup& setup) {
  SampledChain chain(config, fingerprint, base, options, setup);
  return chain.run();
}

}  // namespace stridemap::robustness_detail
