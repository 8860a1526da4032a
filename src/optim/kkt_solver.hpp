// The KKT solver that Ipopt calls as "ma27": HSL MA27's calling contract implemented over
// SuiteSparse (AMD ordering, LDL factorization without pivoting). Ipopt's linear-solver loader
// calls these through the function pointers `register_ldl_with_ipopt` hands it, so the Debian
// Ipopt uses them without being rebuilt.
//
// Everything a factorization needs lives in the arrays Ipopt owns and passes to each call
// (IKEEP, IW, A). Besides them each thread keeps its last few analyses (pattern, ordering,
// symbolic factorization), so that a solve of a pattern it has analysed before skips AMD: the
// same pattern gives the same ordering either way, and threads share nothing.
// Without pivoting the factorization is only as stable as the matrix is quasi-definite; the
// solver is used with Ipopt's permanent constraint regularization (perturb_always_cd), and a
// pivot that is zero, tiny or not finite is reported as a singular matrix, which makes Ipopt
// regularize further. The inertia is exact whenever the factorization completes (Sylvester).
#pragma once

#include "ctap/model/stopwatch.hpp"

namespace ctap::optim::kkt {

// INFO[0] of an analysis or factorization refused because the calling thread's deadline passed
// (Ipopt takes it for a fatal error and ends the solve).
constexpr int kDeadlinePassed = -90;

// While one lives, the analyses and factorizations of this thread are refused once `deadline`
// has passed (a solve's time limit: a factorization cannot be stopped midway, but none starts
// late). Scopes nest; the innermost one holds.
class ScopedDeadline {
 public:
  explicit ScopedDeadline(const Deadline& deadline);
  ~ScopedDeadline();
  ScopedDeadline(const ScopedDeadline&) = delete;
  ScopedDeadline& operator=(const ScopedDeadline&) = delete;

 private:
  const Deadline* previous_;
};

// MA27's arguments, 1-based (Fortran) indices, the meaning of each INFO entry as in MA27 where
// Ipopt reads it: INFO[0] status (0 ok, -3 IW too small, -4 A too small, -5 singular),
// INFO[1] the size needed after -3/-4, kDeadlinePassed (ScopedDeadline), INFO[4]/INFO[5] the A and
// IW sizes the factorization needs (after analysis), INFO[14] the number of negative pivots.
void ma27id(int* icntl, double* cntl);
void ma27ad(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep,
            int* iw1, int* nsteps, int* iflag, int* icntl, double* cntl, int* info, double* ops);
void ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw,
            int* ikeep, int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info);
// Ipopt 3.11 passes CNTL as the twelfth argument (MA27 documents INFO there); it is not written.
void ma27cd(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs,
            int* iw1, int* nsteps, int* icntl, double* cntl);

// Registers the functions above with Ipopt's loader (once per process, thread-safe). After it,
// Ipopt's linear_solver "ma27" is this solver.
void register_ldl_with_ipopt();

}  // namespace ctap::optim::kkt
