#include "ma27_ldl.hpp"

#include <HSLLoader.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <mutex>
#include <stdexcept>

#include "wolf/nlp/sparse_ldl.hpp"

// MA27's calling sequence (Ipopt's Ma27TSolverInterface): MA27AD analyses
// the pattern and reports the workspace sizes it needs (INFO(5) reals,
// INFO(6) integers) and keeps its analysis in IKEEP (3N integers); Ipopt
// then allocates A and IW of those sizes, writes the values into A(1..NZ)
// and calls MA27BD to factorise (INFO(1): 0, 3 singular, -3/-4 workspace too
// small with the size needed in INFO(2); INFO(15): negative eigenvalues),
// and MA27CD to solve with A and IW only (W holds MAXFRT reals). So every
// array lives in Ipopt's workspaces:
//   IKEEP: perm | parent | counts                          (3N)
//   IW:    nnz(L) | NZ | perm | inverse | Lp | Li | Kp | Ki | flag | pattern | row counts
//   A:     values (NZ, Ipopt's) | Kx | D | Lx | y
namespace wolf::detail {
namespace {

using ldl::Factor;
using ldl::FactorStatus;
using ldl::Pattern;
using ldl::Symbolic;

struct Sizes {
  std::int64_t integers, reals;
};

Sizes workspace(std::int64_t n, std::int64_t nz, std::int64_t lnz) {
  return {2 + 2 * n + (n + 1) + lnz + (n + 1) + nz + 3 * n, 2 * nz + 2 * n + lnz};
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
  v.factor.inverse = take(i, n);
  v.factor.Lp = take(i, n + 1);
  v.factor.Li = take(i, lnz);
  v.factor.Kp = take(i, n + 1);
  v.factor.Ki = take(i, nz);
  v.factor.flag = take(i, n);
  v.factor.pattern = take(i, n);
  v.factor.row_counts = take(i, n);
  v.factor.Kx = take(r, nz);
  v.factor.D = take(r, n);
  v.factor.Lx = take(r, lnz);
  v.factor.y = take(r, n);
  return v;
}

Symbolic symbolic(int n, int* ikeep) {
  return {{ikeep, static_cast<std::size_t>(n)},
          {ikeep + n, static_cast<std::size_t>(n)},
          {ikeep + 2 * n, static_cast<std::size_t>(n)}};
}

Pattern pattern(int n, int nz, const int* irn, const int* icn) {
  return {n, {irn, static_cast<std::size_t>(nz)}, {icn, static_cast<std::size_t>(nz)}, 1};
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
    const std::int64_t lnz = ldl::analyze(pattern(n, nz, IRN, ICN), symbolic(n, IKEEP));
    const Sizes need = workspace(n, nz, lnz);
    if (need.integers > INT_MAX || need.reals > INT_MAX) {
      INFO[0] = -1;  // beyond the interface's 32-bit sizes
      return;
    }
    INFO[4] = static_cast<int>(need.reals);
    INFO[5] = static_cast<int>(need.integers);
    for (int k = 0; k < n; ++k) *OPS += static_cast<double>(IKEEP[2 * n + k]) * IKEEP[2 * n + k];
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
  const Symbolic s = symbolic(n, IKEEP);
  std::int64_t lnz = 0;
  for (int k = 0; k < n; ++k) lnz += s.counts[k];
  const Sizes need = workspace(n, nz, lnz);
  if (*LIW < need.integers) {
    INFO[0] = -3, INFO[1] = static_cast<int>(need.integers);
    return;
  }
  if (*LA < need.reals) {
    INFO[0] = -4, INFO[1] = static_cast<int>(need.reals);
    return;
  }
  // MA27BD's IW may be fresh memory at any call, so the permuted pattern is
  // rebuilt with every factorisation (O(NZ), beside its fill-sized cost).
  IW[0] = static_cast<int>(lnz);
  IW[1] = nz;
  const Views v = views(n, IW, A);
  std::copy(s.perm.begin(), s.perm.end(), v.perm.begin());
  const ldl::FactorInfo info =
      ldl::factorize(pattern(n, nz, IRN, ICN), {A, static_cast<std::size_t>(nz)}, s, v.factor);
  *MAXFRT = std::max(n, 1);  // MA27CD's W: the solve's workspace
  INFO[14] = info.negative_pivots;
  if (info.status == FactorStatus::kSingular) INFO[0] = 3, INFO[1] = info.failed_pivot;
  if (info.status == FactorStatus::kNotFinite) INFO[0] = -6, INFO[1] = info.failed_pivot + 1;
}

void ma27cd(int* N, double* A, int* /*LA*/, int* IW, int* /*LIW*/, double* W, int* /*MAXFRT*/,
            double* RHS, int* /*IW1*/, int* /*NSTEPS*/, int* /*ICNTL*/, double* /*CNTL*/) {
  const int n = *N;
  const Views v = views(n, IW, A);
  ldl::solve(v.perm, v.factor, {RHS, static_cast<std::size_t>(n)}, {W, static_cast<std::size_t>(n)},
             /*max_refinement_steps=*/0);
}

}  // namespace

void register_ldl_as_ma27() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(ma27ad, ma27bd, ma27cd, ma27id); });
}

}  // namespace wolf::detail
