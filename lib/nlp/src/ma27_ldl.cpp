#include "ma27_ldl.hpp"

#include <HSLLoader.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "wolf/nlp/sparse_ldl.hpp"

// MA27's calling sequence (Ipopt's Ma27TSolverInterface): MA27AD analyses
// the pattern and reports the workspace sizes it needs (INFO(5) reals,
// INFO(6) integers) and, in HSL's MA27, keeps its analysis in IKEEP (3N
// integers, which Ipopt holds on to for MA27BD); Ipopt
// then allocates A and IW of those sizes, writes the values into A(1..NZ)
// and calls MA27BD to factorise (INFO(1): 0, 3 singular, -3/-4 workspace too
// small with the size needed in INFO(2); INFO(15): negative eigenvalues),
// and MA27CD to solve with A and IW only (W holds MAXFRT reals). The factor
// lives in Ipopt's workspaces:
//   IW:    nnz(L) | NZ | perm | Lp | Li | flag | pattern | row counts
//   A:     values (NZ, Ipopt's) | Kx | D | Lx | y
// The analysis (ordering, elimination tree, permuted pattern) is kept here
// instead, by pattern, and IKEEP's address names it: FALCON solves many
// subproblems of one pattern, each with its own Ipopt problem, and MA27BD's
// workspaces may be fresh memory.
namespace wolf::detail {
namespace {

using ldl::Factor;
using ldl::FactorStatus;
using ldl::Pattern;
using ldl::PermutedPattern;
using ldl::Symbolic;

// One pattern's analysis; read-only once built (threads share it).
struct Analysis {
  int n = 0;
  std::vector<int> irn, icn;  // the pattern as Ipopt passes it (1-based)
  std::vector<int> perm, parent, counts, start, rows, slot;
  std::int64_t lnz = 0;

  Analysis(int order, const int* IRN, const int* ICN, int nz)
      : n(order),
        irn(IRN, IRN + nz),
        icn(ICN, ICN + nz),
        perm(order),
        parent(order),
        counts(order),
        start(order + 1),
        rows(nz),
        slot(nz) {
    lnz = ldl::analyze({n, irn, icn, 1}, {perm, parent, counts}, {start, rows, slot});
  }
  bool has_pattern(int order, const int* IRN, const int* ICN, int nz) const {
    return order == n && static_cast<std::size_t>(nz) == irn.size() &&
           std::equal(irn.begin(), irn.end(), IRN) && std::equal(icn.begin(), icn.end(), ICN);
  }
  Symbolic symbolic() { return {perm, parent, counts}; }
  PermutedPattern permuted() { return {start, rows, slot}; }
};

// The analyses of the most recent patterns, and which one each IKEEP array
// Ipopt holds stands for. An IKEEP is bound by the MA27AD call given it (and
// rebound by MA27BD when its binding was evicted); a live array belongs to
// one Ipopt solver, whose pattern is fixed from MA27AD on, so a binding
// found is that array's own, and one evicted is found again by the pattern.
class AnalysisCache {
 public:
  std::shared_ptr<Analysis> analyse(int n, const int* irn, const int* icn, int nz) {
    {
      std::lock_guard lock(mutex_);
      for (auto it = patterns_.begin(); it != patterns_.end(); ++it)
        if ((*it)->has_pattern(n, irn, icn, nz)) {
          auto found = *it;
          patterns_.erase(it);
          patterns_.push_front(found);
          return found;
        }
    }
    auto made = std::make_shared<Analysis>(n, irn, icn, nz);  // outside the lock
    std::lock_guard lock(mutex_);
    patterns_.push_front(made);
    if (patterns_.size() > kPatterns) patterns_.pop_back();
    return made;
  }
  void bind(const int* ikeep, std::shared_ptr<Analysis> analysis) {
    std::lock_guard lock(mutex_);
    std::erase_if(bindings_, [ikeep](const auto& b) { return b.first == ikeep; });
    bindings_.emplace_front(ikeep, std::move(analysis));
    if (bindings_.size() > kBindings) bindings_.pop_back();
  }
  std::shared_ptr<Analysis> bound(const int* ikeep) {
    std::lock_guard lock(mutex_);
    for (const auto& [key, analysis] : bindings_)
      if (key == ikeep) return analysis;
    return nullptr;
  }

 private:
  static constexpr std::size_t kPatterns = 8, kBindings = 64;
  std::mutex mutex_;
  std::deque<std::shared_ptr<Analysis>> patterns_;
  std::deque<std::pair<const int*, std::shared_ptr<Analysis>>> bindings_;
};

AnalysisCache& cache() {
  static AnalysisCache c;
  return c;
}

// The analysis IKEEP stands for, found again by the pattern if its binding
// was evicted (the ordering is deterministic, so it is the same one).
std::shared_ptr<Analysis> analysis_of(int n, int nz, const int* irn, const int* icn,
                                      const int* ikeep) {
  if (auto a = cache().bound(ikeep);
      a && a->n == n && a->irn.size() == static_cast<std::size_t>(nz))
    return a;
  auto a = cache().analyse(n, irn, icn, nz);
  cache().bind(ikeep, a);
  return a;
}

struct Sizes {
  std::int64_t integers, reals;
};

Sizes workspace(std::int64_t n, std::int64_t nz, std::int64_t lnz) {
  return {2 + n + (n + 1) + lnz + 3 * n, 2 * nz + 2 * n + lnz};
}

template <class T>
std::span<T> take(T*& cursor, std::int64_t count) {
  std::span<T> s(cursor, static_cast<std::size_t>(count));
  cursor += count;
  return s;
}

// The factor's arrays inside IW and A (sizes from nnz(L) and NZ in IW(1..2)).
struct Views {
  std::span<int> perm;
  Factor factor;
};

Views views(int n, int* iw, double* a) {
  const std::int64_t lnz = iw[0], nz = iw[1];
  int* i = iw + 2;
  double* r = a + nz;
  Views v;
  v.perm = take(i, n);
  v.factor.Lp = take(i, n + 1);
  v.factor.Li = take(i, lnz);
  v.factor.flag = take(i, n);
  v.factor.pattern = take(i, n);
  v.factor.row_counts = take(i, n);
  v.factor.Kx = take(r, nz);
  v.factor.D = take(r, n);
  v.factor.Lx = take(r, lnz);
  v.factor.y = take(r, n);
  return v;
}

void ma27id(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
}

void ma27ad(int* N, int* NZ, const int* IRN, const int* ICN, int* /*IW*/, int* /*LIW*/, int* IKEEP,
            int* /*IW1*/, int* NSTEPS, int* /*IFLAG*/, int* /*ICNTL*/, double* /*CNTL*/, int* INFO,
            double* OPS) {
  std::fill(INFO, INFO + 20, 0);
  *NSTEPS = 1;
  *OPS = 0.0;
  try {
    const int n = *N, nz = *NZ;
    const auto a = cache().analyse(n, IRN, ICN, nz);
    const Sizes need = workspace(n, nz, a->lnz);
    if (need.integers > INT_MAX || need.reals > INT_MAX) {
      INFO[0] = -1;  // beyond the interface's 32-bit sizes
      return;
    }
    cache().bind(IKEEP, a);
    INFO[4] = static_cast<int>(need.reals);
    INFO[5] = static_cast<int>(need.integers);
    for (int c : a->counts) *OPS += static_cast<double>(c) * c;
  } catch (const std::invalid_argument&) {
    INFO[0] = 1;  // an index out of range
  } catch (...) {
    INFO[0] = -1;  // out of memory: nothing may propagate into Ipopt's Fortran-style call
  }
}

void ma27bd(int* N, int* NZ, const int* IRN, const int* ICN, double* A, int* LA, int* IW, int* LIW,
            int* IKEEP, int* /*NSTEPS*/, int* MAXFRT, int* /*IW1*/, int* /*ICNTL*/,
            double* /*CNTL*/, int* INFO) {
  std::fill(INFO, INFO + 20, 0);
  const int n = *N, nz = *NZ;
  std::shared_ptr<Analysis> a;
  try {
    a = analysis_of(n, nz, IRN, ICN, IKEEP);
  } catch (...) {
    INFO[0] = -1;  // out of memory (the pattern was checked by MA27AD)
    return;
  }
  const Sizes need = workspace(n, nz, a->lnz);
  if (*LIW < need.integers) {
    INFO[0] = -3, INFO[1] = static_cast<int>(need.integers);
    return;
  }
  if (*LA < need.reals) {
    INFO[0] = -4, INFO[1] = static_cast<int>(need.reals);
    return;
  }
  IW[0] = static_cast<int>(a->lnz);
  IW[1] = nz;
  const Views v = views(n, IW, A);
  std::copy(a->perm.begin(), a->perm.end(), v.perm.begin());  // for MA27CD
  const ldl::FactorInfo info =
      ldl::factorize({A, static_cast<std::size_t>(nz)}, a->symbolic(), a->permuted(), v.factor);
  *MAXFRT = std::max(n, 1);  // MA27CD's W: the solve's workspace
  INFO[14] = info.negative_pivots;
  if (info.status == FactorStatus::kSingular) INFO[0] = 3, INFO[1] = info.failed_pivot;
  if (info.status == FactorStatus::kNotFinite) INFO[0] = -6, INFO[1] = info.failed_pivot + 1;
}

void ma27cd(int* N, double* A, int* /*LA*/, int* IW, int* /*LIW*/, double* W, int* /*MAXFRT*/,
            double* RHS, int* /*IW1*/, int* /*NSTEPS*/, int* /*ICNTL*/, double* /*CNTL*/) {
  const int n = *N;
  const Views v = views(n, IW, A);
  ldl::solve(v.perm, v.factor, {RHS, static_cast<std::size_t>(n)},
             {W, static_cast<std::size_t>(n)});
}

}  // namespace

void register_ldl_as_ma27() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(ma27ad, ma27bd, ma27cd, ma27id); });
}

}  // namespace wolf::detail
