#pragma once
// Sparse LDL' factorisation of the symmetric indefinite systems an interior
// point method solves (KKT matrices [H J'; J -C] with H + Sigma positive
// semidefinite), without numerical pivoting: the elimination order is fixed
// by the pattern alone, so the symbolic analysis is done once per pattern and
// every factorisation after it is a fixed sequence of sparse updates.
//
// Order: approximate minimum degree on the whole pattern, then each dual
// (constraint) row is held back until its matched primal variable has been
// eliminated (a maximum matching of constraint rows to variables). A
// constraint row eliminated before any of its variables would meet a zero
// pivot (its diagonal is -C, zero without regularisation); with the
// matching, every leading block is structurally nonsingular. Dual rows are
// recognised from the pattern: the trailing index range with no entry
// between two of its members (the layout of Ipopt's augmented system: x, s,
// then the multipliers of the equality and inequality rows). Variables at
// the end of x that enter no constraint are taken for rows too; that only
// holds them back.
//
// Inertia: by Sylvester's law the signs of D are those of the eigenvalues.
// A pivot that cancels to rounding (|d_k| <= kSingularPivotRatio times the
// magnitude of the terms it was computed from) makes the factorisation
// singular, as a zero pivot does, and the caller regularises.
//
// Storage is borrowed (spans), so the same code serves the owning SparseLdl
// below and Ipopt's MA27 interface, which keeps the factor in Ipopt's
// workspaces and each pattern's analysis beside them (ma27_ldl.cpp).
#include <cstdint>
#include <span>
#include <vector>

namespace wolf::ldl {

inline constexpr double kSingularPivotRatio = 1e-12;
// Iterative refinement of a solve: steps until the componentwise backward
// error max_i |b - K x|_i / (|b| + |K| |x|)_i is at most
// kRefinedBackwardError, while each step halves it.
inline constexpr double kRefinedBackwardError = 1e-15;
inline constexpr int kMaxRefinementSteps = 3;  // SparseLdl::solve's
// Doubles of workspace a refined solve needs per row (a plain one: 1).
inline constexpr int kRefinedSolveWorkspace = 5;

// A symmetric pattern as nz entries (rows[e], cols[e]) of either triangle,
// indices from `base` (0 or 1); repeated entries are summed.
struct Pattern {
  int n = 0;
  std::span<const int> rows, cols;
  int base = 0;
  int nonzeros() const { return static_cast<int>(rows.size()); }
};

// Ordering and elimination tree of a pattern.
struct Symbolic {
  std::span<int> perm;    // perm[k]: the original index eliminated k-th
  std::span<int> parent;  // elimination tree of the permuted matrix (-1: root)
  std::span<int> counts;  // entries below the diagonal in each column of L
};

// The upper triangle of P A P' by columns, as every factorisation of the
// pattern reads it: built once per pattern, so a factorisation only
// scatters the values into their slots.
struct PermutedPattern {
  std::span<int> start;  // n + 1 column pointers
  std::span<int> rows;   // one row per entry of the pattern (repeated entries kept)
  std::span<int> slot;   // slot[e]: the position of the pattern's entry e in rows
};

// Orders the pattern, computes its elimination tree and its permuted upper
// triangle; returns nnz(L) below the diagonal (int64: the caller checks its
// own index range). Throws std::invalid_argument on an index outside
// [base, base + n).
std::int64_t analyze(const Pattern& pattern, const Symbolic& symbolic,
                     const PermutedPattern& permuted);

// Numeric factor and the workspaces of one factorisation.
struct Factor {
  std::span<int> Lp, Li;  // L by columns (n + 1 pointers, nnz(L) rows)
  std::span<double> Lx, D;
  // Workspaces (contents are not kept between calls).
  std::span<int> flag, pattern, row_counts;  // n each
  // The values of the permuted upper triangle (nz, in PermutedPattern's
  // slots; refinement reads them after the factorisation) and n doubles.
  std::span<double> Kx, y;
};

enum class FactorStatus { kOk, kSingular, kNotFinite };

struct FactorInfo {
  FactorStatus status = FactorStatus::kOk;
  int negative_pivots = 0;
  int failed_pivot = -1;  // position of the first singular or non-finite pivot
};

// Factorises P A P' = L D L' for the values of the pattern's entries.
FactorInfo factorize(std::span<const double> values, const Symbolic& symbolic,
                     const PermutedPattern& permuted, const Factor& factor);

// Overwrites b with A^-1 b; work holds n doubles. (Ipopt refines the
// solutions of its whole system itself, so its MA27 interface needs no more.)
void solve(std::span<const int> perm, const Factor& factor, std::span<double> b,
           std::span<double> work);

// As solve, then refines b on the matrix factorize kept by at most
// max_refinement_steps steps; work holds kRefinedSolveWorkspace * n doubles.
void solve_refined(std::span<const int> perm, const PermutedPattern& permuted, const Factor& factor,
                   std::span<double> b, std::span<double> work, int max_refinement_steps);

// Owning storage for tests and direct use.
class SparseLdl {
 public:
  // Pattern indices are 0-based.
  SparseLdl(int n, std::vector<int> rows, std::vector<int> cols);
  FactorInfo factorize(std::span<const double> values);
  void solve(std::span<double> b);  // with up to kMaxRefinementSteps refinement steps
  std::int64_t factor_nonzeros() const { return static_cast<std::int64_t>(li_.size()); }
  const std::vector<int>& permutation() const { return perm_; }

 private:
  Pattern pattern() const { return {n_, rows_, cols_, 0}; }
  Symbolic symbolic() { return {perm_, parent_, counts_}; }
  PermutedPattern permuted() { return {start_, permuted_rows_, slot_}; }
  Factor factor();

  int n_;
  std::vector<int> rows_, cols_;
  std::vector<int> perm_, parent_, counts_, start_, permuted_rows_, slot_;
  std::vector<int> lp_, li_, flag_, pattern_, row_counts_;
  std::vector<double> lx_, d_, kx_, y_, work_;
};

}  // namespace wolf::ldl
