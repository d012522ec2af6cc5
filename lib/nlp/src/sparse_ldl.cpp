#include "wolf/nlp/sparse_ldl.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wolf::ldl {
namespace {

void check_indices(const Pattern& p) {
  if (p.rows.size() != p.cols.size())
    throw std::invalid_argument("ldl: row and column counts differ");
  for (int e = 0; e < p.nonzeros(); ++e) {
    const int r = p.rows[e] - p.base, c = p.cols[e] - p.base;
    if (r < 0 || r >= p.n || c < 0 || c >= p.n)
      throw std::invalid_argument("ldl: entry " + std::to_string(e) + " at (" +
                                  std::to_string(p.rows[e]) + ", " + std::to_string(p.cols[e]) +
                                  ") outside a matrix of order " + std::to_string(p.n));
  }
}

// Symmetric adjacency (both triangles, no diagonal) in compressed rows.
struct Adjacency {
  std::vector<int> start, nodes;
  std::span<const int> of(int i) const {
    return {nodes.data() + start[i], static_cast<std::size_t>(start[i + 1] - start[i])};
  }
};

Adjacency adjacency(const Pattern& p) {
  Adjacency a;
  a.start.assign(p.n + 1, 0);
  for (int e = 0; e < p.nonzeros(); ++e) {
    const int r = p.rows[e] - p.base, c = p.cols[e] - p.base;
    if (r != c) ++a.start[r + 1], ++a.start[c + 1];
  }
  for (int i = 0; i < p.n; ++i) a.start[i + 1] += a.start[i];
  a.nodes.resize(a.start[p.n]);
  std::vector<int> next(a.start.begin(), a.start.end() - 1);
  for (int e = 0; e < p.nonzeros(); ++e) {
    const int r = p.rows[e] - p.base, c = p.cols[e] - p.base;
    if (r != c) a.nodes[next[r]++] = c, a.nodes[next[c]++] = r;
  }
  return a;
}

// First index of the trailing range with no entry between two of its
// members: the dual (constraint) rows of an augmented system.
int first_dual(const Pattern& p) {
  int first = -1;
  for (int e = 0; e < p.nonzeros(); ++e) {
    const int r = p.rows[e] - p.base, c = p.cols[e] - p.base;
    if (r != c) first = std::max(first, std::min(r, c));
  }
  return first < 0 ? p.n : first + 1;
}

// Maximum matching of dual rows to primal variables; mate[dual] = primal
// or -1. A first greedy pass gives each dual its free neighbour that is
// eliminated first (so holding duals back costs little fill), from the last
// row down (should variables be taken for rows, the true rows come first);
// augmenting paths (Kuhn's algorithm without recursion) match the rest.
std::vector<int> match_duals(const Adjacency& a, std::span<const int> order, int dual0) {
  const int n = static_cast<int>(order.size());
  std::vector<int> mate(n, -1), position(n);  // mate: dual -> primal and primal -> dual
  for (int k = 0; k < n; ++k) position[order[k]] = k;
  for (int d = n - 1; d >= dual0; --d) {
    int best = -1;
    for (int v : a.of(d))
      if (v < dual0 && mate[v] < 0 && (best < 0 || position[v] < position[best])) best = v;
    if (best >= 0) mate[d] = best, mate[best] = d;
  }
  std::vector<int> visited(n, -1), stack, next, via;
  for (int d = dual0; d < n; ++d) {
    if (mate[d] >= 0) continue;
    stack.assign(1, d);
    next.assign(1, 0);
    via.clear();
    while (!stack.empty()) {
      const int u = stack.back();
      const auto nbrs = a.of(u);
      if (next.back() == static_cast<int>(nbrs.size())) {
        stack.pop_back(), next.pop_back();
        if (!via.empty()) via.pop_back();
        continue;
      }
      const int v = nbrs[next.back()++];
      if (v >= dual0 || visited[v] == d) continue;
      visited[v] = d;
      via.push_back(v);
      if (mate[v] < 0) {  // augment: each dual on the path takes the primal it came through
        for (std::size_t l = 0; l < stack.size(); ++l)
          mate[stack[l]] = via[l], mate[via[l]] = stack[l];
        break;
      }
      stack.push_back(mate[v]);
      next.push_back(0);
    }
  }
  return mate;
}

// Approximate minimum degree order of the adjacency (Eigen's AMD, which
// counts the diagonal in the degrees: without it the order fills 2.8 times
// more on a FALCON subproblem's KKT matrix).
std::vector<int> minimum_degree(const Adjacency& a, int n) {
  std::vector<Eigen::Triplet<int>> t;
  t.reserve(a.nodes.size() + n);
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 1);
    for (int j : a.of(i)) t.emplace_back(j, i, 1);
  }
  Eigen::SparseMatrix<int, Eigen::ColMajor, int> m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  Eigen::AMDOrdering<int>::PermutationType order;
  Eigen::AMDOrdering<int>()(m, order);
  return {order.indices().data(), order.indices().data() + n};
}

// The upper triangle of P A P' by columns.
void permuted_upper(const Pattern& p, std::span<const int> perm, const PermutedPattern& out) {
  const int n = p.n;
  std::vector<int> inverse(n);
  for (int i = 0; i < n; ++i) inverse[perm[i]] = i;
  std::fill(out.start.begin(), out.start.end(), 0);
  for (int e = 0; e < p.nonzeros(); ++e)
    ++out.start[std::max(inverse[p.rows[e] - p.base], inverse[p.cols[e] - p.base]) + 1];
  for (int i = 0; i < n; ++i) out.start[i + 1] += out.start[i];
  std::vector<int> next(out.start.begin(), out.start.end() - 1);  // insertion points
  for (int e = 0; e < p.nonzeros(); ++e) {
    const int r = inverse[p.rows[e] - p.base], c = inverse[p.cols[e] - p.base];
    const int slot = next[std::max(r, c)]++;
    out.rows[slot] = std::min(r, c);
    out.slot[e] = slot;
  }
}

}  // namespace

std::int64_t analyze(const Pattern& p, const Symbolic& s, const PermutedPattern& permuted) {
  check_indices(p);
  const int n = p.n;
  const Adjacency adj = adjacency(p);
  const int dual0 = first_dual(p);
  const std::vector<int> order = minimum_degree(adj, n);
  const std::vector<int> mate = match_duals(adj, order, dual0);

  // AMD order, with each matched dual held back until its primal is placed.
  std::vector<int> waiting(n, -1);
  std::vector<char> placed(n, 0);
  int k = 0;
  auto place = [&](int v) {
    s.perm[k++] = v;
    placed[v] = 1;
    if (v < dual0 && waiting[v] >= 0) s.perm[k++] = waiting[v], placed[waiting[v]] = 1;
  };
  for (int v : order) {
    if (v >= dual0 && mate[v] >= 0 && !placed[mate[v]])
      waiting[mate[v]] = v;
    else
      place(v);
  }

  // Elimination tree and column counts of the permuted matrix (up-looking;
  // the diagonal entries are skipped by the flags).
  std::vector<int> flag(n);
  permuted_upper(p, s.perm, permuted);
  const std::span<const int> start = permuted.start, rows = permuted.rows;
  std::int64_t total = 0;
  for (int col = 0; col < n; ++col) {
    s.parent[col] = -1;
    s.counts[col] = 0;
    flag[col] = col;
    for (int q = start[col]; q < start[col + 1]; ++q)
      for (int i = rows[q]; flag[i] != col; i = s.parent[i]) {
        if (s.parent[i] == -1) s.parent[i] = col;
        ++s.counts[i];
        ++total;
        flag[i] = col;
      }
  }
  return total;
}

FactorInfo factorize(std::span<const double> values, const Symbolic& s,
                     const PermutedPattern& permuted, const Factor& f) {
  const int n = static_cast<int>(s.perm.size());
  // The permuted upper triangle by columns (repeated entries kept: summed below).
  for (std::size_t e = 0; e < values.size(); ++e) f.Kx[permuted.slot[e]] = values[e];
  const std::span<const int> Kp = permuted.start, Ki = permuted.rows;
  f.Lp[0] = 0;
  for (int i = 0; i < n; ++i) f.Lp[i + 1] = f.Lp[i] + s.counts[i];

  // Row k of L by a sparse triangular solve along the elimination tree.
  FactorInfo info;
  for (int k = 0; k < n; ++k) {
    f.y[k] = 0.0;
    int top = n;
    f.flag[k] = k;
    f.row_counts[k] = 0;
    for (int q = Kp[k]; q < Kp[k + 1]; ++q) {
      int i = Ki[q];
      f.y[i] += f.Kx[q];
      int len = 0;
      for (; f.flag[i] != k; i = s.parent[i]) f.pattern[len++] = i, f.flag[i] = k;
      while (len > 0) f.pattern[--top] = f.pattern[--len];
    }
    double d = f.y[k], magnitude = std::abs(d);
    f.y[k] = 0.0;
    for (; top < n; ++top) {
      const int i = f.pattern[top];
      const double yi = f.y[i];
      f.y[i] = 0.0;
      const int end = f.Lp[i] + f.row_counts[i];
      for (int q = f.Lp[i]; q < end; ++q) f.y[f.Li[q]] -= f.Lx[q] * yi;
      const double l_ki = yi / f.D[i];
      d -= l_ki * yi;
      magnitude += std::abs(l_ki * yi);
      f.Li[end] = k;
      f.Lx[end] = l_ki;
      ++f.row_counts[i];
    }
    f.D[k] = d;
    if (!std::isfinite(d)) return {FactorStatus::kNotFinite, info.negative_pivots, k};
    if (d == 0.0 || std::abs(d) <= kSingularPivotRatio * magnitude)
      return {FactorStatus::kSingular, info.negative_pivots, k};
    if (d < 0.0) ++info.negative_pivots;
  }
  return info;
}

namespace {

// x <- (L D L')^-1 x, in the permuted order.
void apply_inverse(const Factor& f, std::span<double> x) {
  const int n = static_cast<int>(f.D.size());
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    for (int q = f.Lp[j]; q < f.Lp[j + 1]; ++q) x[f.Li[q]] -= f.Lx[q] * xj;
  }
  for (int j = 0; j < n; ++j) x[j] /= f.D[j];
  for (int j = n - 1; j >= 0; --j) {
    double xj = x[j];
    for (int q = f.Lp[j]; q < f.Lp[j + 1]; ++q) xj -= f.Lx[q] * x[f.Li[q]];
    x[j] = xj;
  }
}

// r <- b - K x for the permuted matrix kept by factorize (upper triangle by
// columns); returns max |r_i| and, in scale, max(|b_i| + sum_j |K_ij x_j|).
double residual(const PermutedPattern& K, const Factor& f, std::span<const double> b,
                std::span<const double> x, std::span<double> r, std::span<double> scale) {
  const int n = static_cast<int>(b.size());
  for (int i = 0; i < n; ++i) r[i] = b[i], scale[i] = std::abs(b[i]);
  for (int j = 0; j < n; ++j)
    for (int q = K.start[j]; q < K.start[j + 1]; ++q) {
      const int i = K.rows[q];
      r[i] -= f.Kx[q] * x[j];
      scale[i] += std::abs(f.Kx[q] * x[j]);
      if (i != j) r[j] -= f.Kx[q] * x[i], scale[j] += std::abs(f.Kx[q] * x[i]);
    }
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(r[i]) / std::max(scale[i], 1e-300));
  return worst;
}

}  // namespace

void solve(std::span<const int> perm, const Factor& f, std::span<double> b,
           std::span<double> work) {
  const std::size_t n = perm.size();
  for (std::size_t k = 0; k < n; ++k) work[k] = b[perm[k]];
  apply_inverse(f, work.subspan(0, n));
  for (std::size_t k = 0; k < n; ++k) b[perm[k]] = work[k];
}

void solve_refined(std::span<const int> perm, const PermutedPattern& K, const Factor& f,
                   std::span<double> b, std::span<double> work, int max_refinement_steps) {
  const std::size_t n = perm.size();
  std::span<double> x = work.subspan(0, n), rhs = work.subspan(n, n), r = work.subspan(2 * n, n),
                    next = work.subspan(3 * n, n), scale = work.subspan(4 * n, n);
  for (std::size_t k = 0; k < n; ++k) rhs[k] = x[k] = b[perm[k]];
  apply_inverse(f, x);
  double error = residual(K, f, rhs, x, r, scale);
  for (int step = 0; step < max_refinement_steps && error > kRefinedBackwardError; ++step) {
    apply_inverse(f, r);
    for (std::size_t k = 0; k < n; ++k) r[k] += x[k];  // the refined candidate
    const double refined = residual(K, f, rhs, r, next, scale);
    if (!(refined < 0.5 * error)) break;
    std::swap(x, r);
    std::swap(r, next);
    error = refined;
  }
  for (std::size_t k = 0; k < n; ++k) b[perm[k]] = x[k];
}

SparseLdl::SparseLdl(int n, std::vector<int> rows, std::vector<int> cols)
    : n_(n),
      rows_(std::move(rows)),
      cols_(std::move(cols)),
      perm_(n),
      parent_(n),
      counts_(n),
      start_(n + 1),
      permuted_rows_(rows_.size()),
      slot_(rows_.size()) {
  const std::int64_t lnz = analyze(pattern(), symbolic(), permuted());
  const std::size_t nz = rows_.size();
  lp_.resize(n + 1);
  li_.resize(lnz);
  lx_.resize(lnz);
  d_.resize(n);
  kx_.resize(nz);
  flag_.resize(n);
  pattern_.resize(n);
  row_counts_.resize(n);
  y_.resize(n);
  work_.resize(kRefinedSolveWorkspace * static_cast<std::size_t>(n));
}

Factor SparseLdl::factor() {
  return {lp_, li_, lx_, d_, flag_, pattern_, row_counts_, kx_, y_};
}

FactorInfo SparseLdl::factorize(std::span<const double> values) {
  if (values.size() != rows_.size()) throw std::invalid_argument("ldl: one value per entry");
  return ldl::factorize(values, symbolic(), permuted(), factor());
}

void SparseLdl::solve(std::span<double> b) {
  if (static_cast<int>(b.size()) != n_) throw std::invalid_argument("ldl: right-hand side size");
  ldl::solve_refined(perm_, permuted(), factor(), b, work_, kMaxRefinementSteps);
}

}  // namespace wolf::ldl
