// MA27's contract over AMD + LDL (see kkt_solver.hpp). Array layouts, all owned by the caller:
//   IKEEP (3n ints, kept from analysis to factorization): perm | elimination-tree parents |
//     column pointers of L without the leading 0
//   IW (ints, written by the factorizations, read by the solves): header | perm | Lp | Li |
//     Cp | Ci | map | irn | icn | Rp | Rj | dest | three n-workspaces. The first factorization
//     after an analysis builds C's pattern, the map from each entry to its place in C, L's
//     pattern (Li) and the schedule of the numeric factorization (schedule() below), and copies of
//     perm, irn and icn; later ones reuse them while those copies match (MA27 requires the same
//     pattern between analysis and factorization; Ipopt keeps IW between factorizations).
//   A (doubles): the caller's nz values | C's values | Lx | D | workspace | pivot thresholds
// where C is the permuted matrix P A Pᵀ, upper triangle, duplicates kept (LDL sums them).
// Outside them, per thread: the last analyses (Analysis below).
#include "ctap/optim/kkt_solver.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

extern "C" {
#include <suitesparse/amd.h>
#include <suitesparse/ldl.h>
}
#include <HSLLoader.h>

namespace ctap::optim::kkt {

namespace {

constexpr int kMagic = 0x6c646c31;  // "ldl1": IW holds C's pattern
constexpr int kHeader = 5;          // magic, n, nz, nnz(L), factorized
// A pivot below this fraction of the largest matrix entry is treated as zero: without pivoting
// it would be divided by and amplify rounding errors.
constexpr double kTinyPivot = 1e-14;
constexpr double kRegularization = 1e-9;

struct Sizes {
  int64_t iw = 0, a = 0;
};

Sizes sizes(int64_t n, int64_t nz, int64_t nnz_l) {
  return {kHeader + n + (n + 1) + nnz_l + (n + 1) + (nz + n) + 3 * nz + (n + 1) + 2 * nnz_l + 3 * n,
          nz + (nz + n) + nnz_l + 4 * n};
}

bool valid_entry(int i, int j, int n) {
  return i >= 1 && i <= n && j >= 1 && j <= n;
}

// The pattern of P A Pᵀ's upper triangle in compressed columns, a diagonal entry first in each
// column, then the entries; `map` (may be null) receives each entry's place in it (-1: out of
// range). `pinv` is the inverse permutation, `next` an n-workspace.
void permuted_upper(int n, int nz, const int* irn, const int* icn, const int* pinv, int* cp,
                    int* ci, int* map, int* next) {
  std::fill(cp, cp + n + 1, 1);
  cp[0] = 0;
  for (int k = 0; k < nz; ++k)
    if (valid_entry(irn[k], icn[k], n)) ++cp[std::max(pinv[irn[k] - 1], pinv[icn[k] - 1]) + 1];
  for (int j = 0; j < n; ++j) cp[j + 1] += cp[j];
  for (int j = 0; j < n; ++j) {
    ci[cp[j]] = j;
    next[j] = cp[j] + 1;
  }
  for (int k = 0; k < nz; ++k) {
    int slot = -1;
    if (valid_entry(irn[k], icn[k], n)) {
      const int r = pinv[irn[k] - 1], c = pinv[icn[k] - 1];
      slot = next[std::max(r, c)]++;
      ci[slot] = std::min(r, c);
    }
    if (map) map[k] = slot;
  }
}

// What LDL's up-looking factorization (ldl_numeric) works out anew in every call, worked out
// once per pattern: row k of L's pattern, in the order ldl_numeric visits it (its elimination-tree
// walk: rj[rp[k], rp[k + 1])), each entry's place in L's columns (dest) and so L's row indices
// (li). numeric() then does ldl_numeric's arithmetic in its order without the walk: the same
// factors to the bit, in about two thirds of the time.
void schedule(int n, const int* cp, const int* ci, const int* parent, const int* lp, int* rp,
              int* rj, int* dest, int* li, int* count, int* pattern, int* flag) {
  std::fill(count, count + n, 0);
  rp[0] = 0;
  for (int k = 0; k < n; ++k) {
    int top = n;
    flag[k] = k;  // row k marks itself before any later row looks: stale marks never match
    for (int p = cp[k]; p < cp[k + 1]; ++p) {
      int i = ci[p];
      if (i > k) continue;
      int len = 0;
      for (; flag[i] != k; i = parent[i]) {
        pattern[len++] = i;
        flag[i] = k;
      }
      while (len > 0) pattern[--top] = pattern[--len];
    }
    int t = rp[k];
    for (; top < n; ++top, ++t) {
      const int i = pattern[top];
      rj[t] = i;
      dest[t] = lp[i] + count[i]++;
      li[dest[t]] = k;
    }
    rp[k + 1] = t;
  }
}

// ldl_numeric over a schedule; returns the number of pivots computed (n: all, none zero)
int numeric(int n, const int* cp, const int* ci, const double* cx, const int* lp, const int* li,
            double* lx, double* d, double* y, const int* rp, const int* rj, const int* dest) {
  for (int k = 0; k < n; ++k) {
    y[k] = 0.0;
    for (int p = cp[k]; p < cp[k + 1]; ++p)
      if (ci[p] <= k) y[ci[p]] += cx[p];
    double dk = y[k];
    y[k] = 0.0;
    for (int t = rp[k]; t < rp[k + 1]; ++t) {
      const int i = rj[t];
      const double yi = y[i];
      y[i] = 0.0;
      const int end = dest[t];
      for (int p = lp[i]; p < end; ++p) y[li[p]] -= lx[p] * yi;
      const double l_ki = yi / d[i];
      dk -= l_ki * yi;
      lx[end] = l_ki;
    }
    d[k] = dk;
    if (dk == 0.0) return k;
  }
  return n;
}

thread_local const Deadline* t_deadline = nullptr;

// An analysis made before: the pattern, the ordering and symbolic factorization AMD and LDL made
// of it (IKEEP as ma27ad leaves it, the sizes it reports) and what the first factorization builds
// from them (C's pattern, each entry's place in it). A solve whose KKT pattern this thread has
// analysed before (the next case of a suite, a replanning step) skips both. The same pattern gives
// the same ordering either way, so results do not depend on what was cached, and nothing is shared
// between threads.
struct Analysis {
  int n = 0;
  std::vector<int> irn, icn;  // the pattern as given
  std::vector<int> ikeep;     // 3n
  int64_t nnz_l = 0;
  double ops = 0.0;
  int ignored = 0;
  std::vector<int> cp, ci, map;
  std::vector<int> rp, rj, dest, li;  // schedule()'s
  bool same_pattern(int n_, int nz, const int* irn_, const int* icn_) const {
    return n == n_ && static_cast<int>(irn.size()) == nz &&
           std::equal(irn_, irn_ + nz, irn.data()) && std::equal(icn_, icn_ + nz, icn.data());
  }
};
constexpr size_t kKeptAnalyses = 4;
thread_local std::vector<std::shared_ptr<const Analysis>> t_analyses;  // the most recent first

// the kept analysis of this pattern (and, unless null, this ordering), moved to the front; or null
const Analysis* kept_analysis(int n, int nz, const int* irn, const int* icn, const int* perm) {
  for (size_t k = 0; k < t_analyses.size(); ++k) {
    const Analysis& e = *t_analyses[k];
    if (!e.same_pattern(n, nz, irn, icn) || (perm && !std::equal(perm, perm + n, e.ikeep.data())))
      continue;
    std::rotate(t_analyses.begin(), t_analyses.begin() + k, t_analyses.begin() + k + 1);
    return t_analyses.front().get();
  }
  return nullptr;
}

void keep_analysis(std::shared_ptr<const Analysis> analysis) {
  t_analyses.insert(t_analyses.begin(), std::move(analysis));
  if (t_analyses.size() > kKeptAnalyses) t_analyses.pop_back();
}

void report_analysis(int nnz_l, int n, int64_t need_a, int64_t need_iw, int ignored, int* info) {
  if (ignored > 0) {
    info[0] = 1;  // MA27's warning: out-of-range entries ignored
    info[1] = ignored;
  }
  info[2] = info[4] = static_cast<int>(need_a);   // NRLTOT, NRLNEC
  info[3] = info[5] = static_cast<int>(need_iw);  // NIRTOT, NIRNEC
  info[6] = nnz_l + n;                            // NRLADU: reals in the factors
  info[7] = nnz_l + 2 * n + 1;                    // NIRADU: integers in the factors
}

bool deadline_passed(int* info) {
  if (!t_deadline || !t_deadline->passed()) return false;
  info[0] = kDeadlinePassed;
  return true;
}

}  // namespace

ScopedDeadline::ScopedDeadline(const Deadline& deadline) : previous_(t_deadline) {
  t_deadline = &deadline;
}
ScopedDeadline::~ScopedDeadline() {
  t_deadline = previous_;
}

void ma27id(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  icntl[0] = 6;  // MA27's message streams; nothing is printed here
  icntl[1] = 6;
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = 0.1;  // MA27's pivot threshold: read, not used (no pivoting)
  cntl[1] = 1.0;
}

void ma27ad(int* n_, int* nz_, const int* irn, const int* icn, int* /*iw*/, int* /*liw*/,
            int* ikeep, int* /*iw1*/, int* nsteps, int* iflag, int* /*icntl*/, double* /*cntl*/,
            int* info, double* ops) {
  std::fill(info, info + 20, 0);
  const int n = *n_, nz = *nz_;
  if (n < 1 || nz < 0) {
    info[0] = n < 1 ? -1 : -2;
    info[1] = n < 1 ? n : nz;
    return;
  }
  if (deadline_passed(info)) return;
  if (*iflag != 1)
    if (const Analysis* kept = kept_analysis(n, nz, irn, icn, nullptr)) {
      std::copy(kept->ikeep.begin(), kept->ikeep.end(), ikeep);
      const Sizes need = sizes(n, nz, kept->nnz_l);
      report_analysis(static_cast<int>(kept->nnz_l), n, need.a, need.iw, kept->ignored, info);
      *nsteps = 1;
      *ops = kept->ops;
      return;
    }
  int ignored = 0;
  for (int k = 0; k < nz; ++k) ignored += !valid_entry(irn[k], icn[k], n);

  int* perm = ikeep;
  int* parent = ikeep + n;
  std::vector<int> pinv(n), work(n);
  if (*iflag == 1) {  // the caller's pivot order, 1-based, in IKEEP
    std::vector<int> seen(n, 0);
    for (int k = 0; k < n; ++k) {
      const int p = perm[k] - 1;
      if (p < 0 || p >= n || seen[p]++) {
        info[0] = -9;  // not a permutation
        info[1] = k + 1;
        return;
      }
      perm[k] = p;
    }
  } else {
    // AMD orders the pattern of A + Aᵀ; one triangle, jumbled, is valid input
    std::vector<int> ap(n + 1, 0), ai;
    ai.reserve(nz);
    for (int k = 0; k < nz; ++k)
      if (valid_entry(irn[k], icn[k], n) && irn[k] != icn[k]) ++ap[icn[k]];
    for (int j = 0; j < n; ++j) ap[j + 1] += ap[j];
    ai.resize(ap[n]);
    std::copy(ap.begin(), ap.end() - 1, work.begin());
    for (int k = 0; k < nz; ++k)
      if (valid_entry(irn[k], icn[k], n) && irn[k] != icn[k]) ai[work[icn[k] - 1]++] = irn[k] - 1;
    double control[AMD_CONTROL], amd_info[AMD_INFO];
    amd_defaults(control);
    const int st = amd_order(n, ap.data(), ai.data(), perm, control, amd_info);
    if (st != AMD_OK && st != AMD_OK_BUT_JUMBLED) {
      info[0] = -10;  // AMD failed (out of memory)
      info[1] = st;
      return;
    }
  }
  for (int k = 0; k < n; ++k) pinv[perm[k]] = k;

  // the elimination tree and the column counts of L
  auto kept = std::make_shared<Analysis>();
  std::vector<int>&cp = kept->cp, &ci = kept->ci;
  cp.resize(n + 1);
  ci.resize(nz + n);
  kept->map.resize(nz);
  std::vector<int> lp(n + 1), lnz(n), flag(n);
  permuted_upper(n, nz, irn, icn, pinv.data(), cp.data(), ci.data(), kept->map.data(), work.data());
  // LDL counts in int; their sum is checked in 64 bits below (every later index is an int)
  std::fill(lnz.begin(), lnz.end(), 0);
  ldl_symbolic(n, cp.data(), ci.data(), lp.data(), parent, lnz.data(), flag.data(), nullptr,
               nullptr);
  int64_t nnz_l = 0, flops = 0;
  for (int k = 0; k < n; ++k) {
    nnz_l += lnz[k];
    flops += int64_t{lnz[k]} * (lnz[k] + 3);
  }
  const Sizes need = sizes(n, nz, nnz_l);
  if (need.iw > INT_MAX || need.a > INT_MAX) {
    info[0] = -7;  // the factor does not fit 32-bit indices
    info[1] = static_cast<int>(std::min<int64_t>(nnz_l, INT_MAX));
    return;
  }
  std::copy(lp.begin() + 1, lp.end(), ikeep + 2 * n);
  kept->rp.resize(n + 1);
  kept->rj.resize(nnz_l);
  kept->dest.resize(nnz_l);
  kept->li.resize(nnz_l);
  std::vector<int> pattern(n);
  schedule(n, cp.data(), ci.data(), parent, lp.data(), kept->rp.data(), kept->rj.data(),
           kept->dest.data(), kept->li.data(), lnz.data(), pattern.data(), flag.data());
  report_analysis(static_cast<int>(nnz_l), n, need.a, need.iw, ignored, info);
  *nsteps = 1;  // no assembly tree: the solves need no per-step workspace
  *ops = static_cast<double>(flops);
  kept->n = n;
  kept->irn.assign(irn, irn + nz);
  kept->icn.assign(icn, icn + nz);
  kept->ikeep.assign(ikeep, ikeep + 3 * n);
  kept->nnz_l = nnz_l;
  kept->ops = *ops;
  kept->ignored = ignored;
  keep_analysis(std::move(kept));
}

void ma27bd(int* n_, int* nz_, const int* irn, const int* icn, double* a, int* la, int* iw,
            int* liw, int* ikeep, int* /*nsteps*/, int* maxfrt, int* /*iw1*/, int* /*icntl*/,
            double* /*cntl*/, int* info) {
  std::fill(info, info + 20, 0);
  const int n = *n_, nz = *nz_;
  if (deadline_passed(info)) return;
  const int* perm = ikeep;
  int* parent = ikeep + n;
  const int nnz_l = ikeep[3 * n - 1];
  const Sizes need = sizes(n, nz, nnz_l);
  if (*liw < need.iw) {
    info[0] = -3;
    info[1] = static_cast<int>(need.iw);
    return;
  }
  if (*la < need.a) {
    info[0] = -4;
    info[1] = static_cast<int>(need.a);
    return;
  }
  int* head = iw;
  int* iperm = head + kHeader;
  int* lp = iperm + n;
  int* li = lp + n + 1;
  int* cp = li + nnz_l;
  int* ci = cp + n + 1;
  int* map = ci + nz + n;
  int* irn_copy = map + nz;
  int* icn_copy = irn_copy + nz;
  int* rp = icn_copy + nz;
  int* rj = rp + n + 1;
  int* dest = rj + nnz_l;
  int* lnz = dest + nnz_l;
  int* pattern = lnz + n;
  int* flag = pattern + n;
  double* cx = a + nz;
  double* lx = cx + nz + n;
  double* d = lx + nnz_l;
  double* y = d + n;
  double* threshold = y + n;

  const bool built = head[0] == kMagic && head[1] == n && head[2] == nz && head[3] == nnz_l &&
                     std::equal(perm, perm + n, iperm) && std::equal(irn, irn + nz, irn_copy) &&
                     std::equal(icn, icn + nz, icn_copy);
  if (!built) {
    head[0] = kMagic;
    head[1] = n;
    head[2] = nz;
    head[3] = nnz_l;
    std::copy(perm, perm + n, iperm);
    std::copy(irn, irn + nz, irn_copy);
    std::copy(icn, icn + nz, icn_copy);
    lp[0] = 0;
    std::copy(ikeep + 2 * n, ikeep + 3 * n, lp + 1);
    if (const Analysis* kept = kept_analysis(n, nz, irn, icn, perm)) {
      std::copy(kept->cp.begin(), kept->cp.end(), cp);
      std::copy(kept->ci.begin(), kept->ci.end(), ci);
      std::copy(kept->map.begin(), kept->map.end(), map);
      std::copy(kept->rp.begin(), kept->rp.end(), rp);
      std::copy(kept->rj.begin(), kept->rj.end(), rj);
      std::copy(kept->dest.begin(), kept->dest.end(), dest);
      std::copy(kept->li.begin(), kept->li.end(), li);
    } else {
      for (int k = 0; k < n; ++k) flag[perm[k]] = k;  // pinv
      permuted_upper(n, nz, irn, icn, flag, cp, ci, map, lnz);
      schedule(n, cp, ci, parent, lp, rp, rj, dest, li, lnz, pattern, flag);
    }
  }
  head[4] = 0;

  // C's values, each index's scale (its largest entry) and whether its diagonal is nonzero.
  // An index with a zero diagonal is taken for a constraint row of a saddle-point system (as in
  // Ipopt's least-squares multiplier system [I Jᵀ; J 0]): it gets -kRegularization × its
  // scale, so that an ordering which eliminates it before its variables meets no zero pivot.
  std::fill(y, y + n, 0.0);
  std::fill(flag, flag + n, 0);
  for (int k = 0; k < nz; ++k) {
    if (map[k] < 0) continue;
    const int i = irn[k] - 1, j = icn[k] - 1;
    const double v = a[k];
    cx[map[k]] = v;
    y[i] = std::max(y[i], std::abs(v));
    y[j] = std::max(y[j], std::abs(v));
    if (i == j && v != 0.0) flag[i] = 1;
  }
  for (int k = 0; k < n; ++k) {
    const int i = perm[k];
    threshold[k] = kTinyPivot * y[i];
    cx[cp[k]] = flag[i] ? 0.0 : -kRegularization * y[i];
  }
  const int done = numeric(n, cp, ci, cx, lp, li, lx, d, y, rp, rj, dest);
  int negative = 0;
  bool singular = done < n;
  for (int k = 0; k < n && !singular; ++k) {
    // an empty index has threshold 0 and pivot 0: singular
    if (!std::isfinite(d[k]) || std::abs(d[k]) <= threshold[k]) singular = true;
    negative += d[k] < 0.0;
  }
  if (singular) {
    info[0] = -5;
    info[1] = done;
    return;
  }
  head[4] = 1;
  *maxfrt = n;  // the solve's W holds the permuted right-hand side
  info[14] = negative;
}

void ma27cd(int* n_, double* a, int* /*la*/, int* iw, int* /*liw*/, double* w, int* /*maxfrt*/,
            double* rhs, int* /*iw1*/, int* /*nsteps*/, int* /*icntl*/, double* /*cntl*/) {
  const int n = *n_;
  if (iw[0] != kMagic || iw[1] != n || iw[4] != 1) return;  // no factorization to solve with
  const int nz = iw[2], nnz_l = iw[3];
  int* perm = iw + kHeader;
  int* lp = perm + n;
  int* li = lp + n + 1;
  double* lx = a + nz + nz + n;
  double* d = lx + nnz_l;
  for (int k = 0; k < n; ++k) w[k] = rhs[perm[k]];
  ldl_lsolve(n, w, lp, li, lx);
  ldl_dsolve(n, w, d);
  ldl_ltsolve(n, w, lp, li, lx);
  for (int k = 0; k < n; ++k) rhs[perm[k]] = w[k];
}

void register_ldl_with_ipopt() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&ma27ad, &ma27bd, &ma27cd, &ma27id); });
}

}  // namespace ctap::optim::kkt
