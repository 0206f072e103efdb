// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SPARSE_SOLVER_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SPARSE_SOLVER_H

// A sparse symmetric positive definite solver that keeps its symbolic analysis: the Newton
// iterations of the Ginzburg-Landau solve factor matrices with one fixed sparsity pattern, so the
// ordering and the elimination tree are computed once and only the numeric factorisation is redone.
//
// Backend: CHOLMOD's supernodal Cholesky when CGAL_CFQM_USE_CHOLMOD is defined (the CMake target
// defines it when SuiteSparse is found), Eigen's SimplicialLDLT otherwise.

#include <CGAL/assertions.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/OrderingMethods>

#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <vector>
#ifdef CGAL_CFQM_USE_CHOLMOD
#include <Eigen/CholmodSupport>
#ifdef CGAL_CFQM_SERIAL_CHOLMOD
#include <omp.h>
#endif
#endif

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

#ifdef CGAL_CFQM_USE_CHOLMOD
// CHOLMOD's LL^T; analysed() tells whether the last symbolic analysis succeeded.
class Cholmod_llt : public Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>
{
public:
  bool analysed() const { return m_cholmodFactor != nullptr; }
};

// While alive, OpenMP parallel regions run on one thread (no region is active when the maximal number of active
// levels is 0), so CHOLMOD's do: CHOLMOD 3's supernodal factorisation opens a region of CHOLMOD_OMP_NUM_THREADS
// threads, a constant compiled into the library (4), whatever OMP_NUM_THREADS says, around the clearing and copying
// loops of every large supernode. Those loops are short: on a busy 2-core machine the wake-ups and waits of the
// 4 threads cost more CPU time than the dense kernels (the corner-angle smoother's factorisations of a 51k-quad mesh:
// 0.88 s of CPU each, 0.52 s on one thread), and the loops only clear and copy entries, so the factor is the same
// to the bit. The setting is the process's (libgomp keeps it global), hence restored on exit; CGAL_CFQM_SERIAL_CHOLMOD
// is defined by our CMake when it links the OpenMP runtime that CHOLMOD uses (without it, nothing changes).
class Serial_openmp_regions
{
public:
#ifdef CGAL_CFQM_SERIAL_CHOLMOD
  Serial_openmp_regions() : m_levels(omp_get_max_active_levels()) { omp_set_max_active_levels(0); }
  ~Serial_openmp_regions() { omp_set_max_active_levels(m_levels); }
private:
  int m_levels;
#else
  Serial_openmp_regions() {} // nothing to do (user-provided: no unused-variable warning where it is declared)
#endif
};
#endif

class Sparse_spd_solver
{
public:
  typedef Eigen::SparseMatrix<double> Matrix;
  typedef Eigen::VectorXd Vector;

  Sparse_spd_solver()
  {
#ifdef CGAL_CFQM_USE_CHOLMOD
    // A matrix that is not positive definite is an expected event (the Newton safeguard reacts to
    // it): keep CHOLMOD quiet about it.
    m_solver.cholmod().print = 0;
#endif
  }

  static const char* backend_name()
  {
#ifdef CGAL_CFQM_USE_CHOLMOD
    return "CHOLMOD supernodal LLT";
#else
    return "Eigen SimplicialLDLT";
#endif
  }

  // The symbolic analysis only depends on the pattern (both triangles or the lower one are fine:
  // both backends read the lower triangle).
  void analyze(const Matrix& A)
  {
#ifdef CGAL_CFQM_USE_CHOLMOD
    if(m_natural_ordering)
    { // the caller numbered the unknowns in a fill-reducing order
      m_solver.cholmod().nmethods = 1;
      m_solver.cholmod().method[0].ordering = CHOLMOD_NATURAL;
    }
    else if(m_nested_dissection)
    { // METIS's nested dissection (trying AMD as well would cost a second analysis: 0.4 s at 100k unknowns)
      m_solver.cholmod().nmethods = 1;
      m_solver.cholmod().method[0].ordering = CHOLMOD_METIS;
    }
#endif
#ifdef CGAL_CFQM_USE_CHOLMOD
    const Serial_openmp_regions serial;
    if(m_coarse_supernodes)
    { // relaxed amalgamation: supernodes of up to 8 / 32 / 96 columns may hold 80 / 20 / 10 % explicit zeros
      // (CHOLMOD's defaults: 4 / 16 / 48 columns, 80 / 10 / 5 %)
      const std::size_t nrelax[3] = {8, 32, 96};
      const double zrelax[3] = {0.8, 0.2, 0.1};
      for(int i = 0; i < 3; ++i)
      {
        m_solver.cholmod().nrelax[i] = nrelax[i];
        m_solver.cholmod().zrelax[i] = zrelax[i];
      }
    }
#endif
    m_solver.analyzePattern(A);
#ifdef CGAL_CFQM_USE_CHOLMOD
    if(m_nested_dissection && (m_solver.cholmod().status < CHOLMOD_OK || !m_solver.analysed()))
    { // a CHOLMOD built without METIS: its default ordering
      m_solver.cholmod().nmethods = 0;
      m_solver.cholmod().method[0].ordering = CHOLMOD_GIVEN;
      m_solver.analyzePattern(A);
    }
#endif
    m_analyzed = true;
  }

  bool is_analyzed() const { return m_analyzed; }

  // Orderings: CHOLMOD's default is AMD (METIS only when AMD's fill is extreme). For matrices of wide stencils
  // on large 2D meshes (the corner-angle normal equations: 13 vertices x 2 unknowns per row) nested dissection
  // gives a smaller factor: on a 51k-quad mesh 14.0M instead of 16.9M entries, 4.4 instead of 6.7 GFlop per
  // factorisation. Call before analyze(); no effect with the Eigen backend.
  void set_nested_dissection(bool b) { m_nested_dissection = b; }

  // Keeps the order of the unknowns (CHOLMOD: CHOLMOD_NATURAL, still postordered), for callers that number them in a
  // fill-reducing order of their own (the corner-angle smoother: a nested dissection of the mesh by coordinates, far
  // cheaper than METIS's). Call before analyze(); no effect with the Eigen backend (AMD).
  void set_natural_ordering(bool b) { m_natural_ordering = b; }

  // Coarser supernodes (CHOLMOD's relaxed amalgamation merges more columns, at the price of explicit zeros): fewer
  // and larger dense blocks. CHOLMOD 3 opens OpenMP regions per supernode and per update between two supernodes, and
  // a region costs about 1.2 us of CPU even on one thread (libgomp's futex call at its end): a factorisation of the
  // corner-angle normal equations of a 35 x 35 grid (2.4k unknowns, 186 supernodes) opened 1.6k of them. With these
  // settings (127 supernodes) it took 3.1 ms instead of 4.1; 42 instead of 54 ms at 9.8k unknowns, 132 instead of 150
  // at 51k. Call before analyze(); no effect with the Eigen backend. The factor is the same up to round-off (its sums
  // are grouped otherwise).
  void set_coarse_supernodes(bool b) { m_coarse_supernodes = b; }

  // Numeric factorisation with the pattern of the last analyze(); returns false when the matrix is
  // not (numerically) positive definite.
  bool factorize(const Matrix& A)
  {
    if(!m_analyzed)
      analyze(A);
#ifdef CGAL_CFQM_USE_CHOLMOD
    const Serial_openmp_regions serial;
#endif
    m_solver.factorize(A);
    if(m_solver.info() != Eigen::Success)
      return false;
#ifndef CGAL_CFQM_USE_CHOLMOD
    // LDLT succeeds on indefinite matrices: positive definiteness is the sign of D.
    const Vector& d = m_solver.vectorD();
    if(d.size() > 0 && !(d.minCoeff() > 0.))
      return false;
#endif
    return true;
  }

  Vector solve(const Vector& b) const { return m_solver.solve(b); }

  // convenience: analyse + factorise
  bool solve_once_factor(const Matrix& A)
  {
    analyze(A);
    return factorize(A);
  }

  // convenience: analyse + factorise + one solve
  bool solve_once(const Matrix& A, const Vector& b, Vector& x)
  {
    analyze(A);
    if(!factorize(A))
      return false;
    x = solve(b);
    return true;
  }

private:
#ifdef CGAL_CFQM_USE_CHOLMOD
  Cholmod_llt m_solver;
#else
  Eigen::SimplicialLDLT<Matrix, Eigen::Lower> m_solver;
#endif
  bool m_analyzed = false;
  bool m_nested_dissection = false;
  bool m_natural_ordering = false;
  bool m_coarse_supernodes = false;
};

// A Hermitian positive definite n x n complex matrix given by its interleaved real form Q (2n x 2n, 2x2 blocks
// [[Re, -Im], [Im, Re]]: a complex-linear operator, e.g. the connection Laplacian of a curved surface plus real
// diagonal shifts), factorised as the complex matrix itself. The real form's factor holds 4 real entries per
// complex entry of the complex one's and costs twice its flops (a 2x2 real block product is 8 multiplications and
// 8 additions, a complex one 4 and 4); the solution is the same up to rounding. CHOLMOD's supernodal Cholesky
// (complex xtype) with CGAL_CFQM_USE_CHOLMOD, Eigen's SimplicialLDLT otherwise.
class Complex_spd_solver
{
public:
  typedef Eigen::SparseMatrix<double> Matrix;
  typedef Eigen::SparseMatrix<std::complex<double> > Complex_matrix;
  typedef Eigen::VectorXd Vector;

  Complex_spd_solver()
  {
#ifdef CGAL_CFQM_USE_CHOLMOD
    m_solver.cholmod().print = 0;
#endif
  }

  // the complex matrix of the real form Q (its even rows and columns: C_ij = Q_2i,2j + i Q_2i+1,2j)
  static Complex_matrix complex_of_real_form(const Matrix& Q)
  {
    std::vector<Eigen::Triplet<std::complex<double> > > t;
    t.reserve(std::size_t(Q.nonZeros() / 4 + 1));
    for(int c = 0; c < Q.outerSize(); c += 2)
      for(Matrix::InnerIterator it(Q, c); it; ++it)
      {
        const int r = int(it.row() / 2);
        if(it.row() % 2 == 0) t.emplace_back(r, c / 2, std::complex<double>(it.value(), 0.));
        else if(r != c / 2) t.emplace_back(r, c / 2, std::complex<double>(0., it.value())); // a real diagonal (Hermitian)
      }
    Complex_matrix C(Q.rows() / 2, Q.cols() / 2);
    C.setFromTriplets(t.begin(), t.end()); // sums the Re and Im parts of each entry
    return C;
  }

  // analyse + factorise the complex matrix of Q; false when it is not (numerically) positive definite
  bool factor(const Matrix& Q)
  {
    const Complex_matrix C = complex_of_real_form(Q);
#ifdef CGAL_CFQM_USE_CHOLMOD
    const Serial_openmp_regions serial;
#endif
    m_solver.compute(C);
    if(m_solver.info() != Eigen::Success) return false;
#ifndef CGAL_CFQM_USE_CHOLMOD
    const auto& d = m_solver.vectorD();
    for(Eigen::Index k = 0; k < d.size(); ++k)
      if(!(std::real(d[k]) > 0.)) return false;
#endif
    return true;
  }

  // x = Q^-1 b, both interleaved
  Vector solve(const Vector& b) const
  {
    const Eigen::Index m = b.size() / 2;
    Eigen::VectorXcd bc(m);
    for(Eigen::Index k = 0; k < m; ++k) bc[k] = std::complex<double>(b[2 * k], b[2 * k + 1]);
    const Eigen::VectorXcd xc = m_solver.solve(bc);
    Vector x(b.size());
    for(Eigen::Index k = 0; k < m; ++k) { x[2 * k] = xc[k].real(); x[2 * k + 1] = xc[k].imag(); }
    return x;
  }

private:
#ifdef CGAL_CFQM_USE_CHOLMOD
  Eigen::CholmodSupernodalLLT<Complex_matrix, Eigen::Lower> m_solver;
#else
  Eigen::SimplicialLDLT<Complex_matrix, Eigen::Lower> m_solver;
#endif
};

// Symbolic analysis shared by Compact_cholesky factors of one sparsity pattern: a fill-reducing
// ordering (approximate minimum degree), the elimination tree of the reordered matrix and the row
// indices of its Cholesky factor L, column by column (diagonal first, then increasing rows).
// The planar Ginzburg-Landau solve keeps two factors of the CR Laplacian's pattern at once (the
// preconditioner's amplitude and phase blocks): sharing their pattern (4 bytes per entry of L) and
// storing their values in single precision (4 bytes per entry) takes half the 24 bytes per entry
// of two double-precision factors with their own indices.
class Cholesky_pattern
{
public:
  typedef Eigen::SparseMatrix<double> Matrix;

  // S: symmetric, both triangles stored, compressed column-major, diagonal present
  void analyze(const Matrix& S)
  {
    m_n = int(S.cols());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P;
    Eigen::AMDOrdering<int> amd;
    amd(S, P);
    // Eigen's ordering functors return the permutation that maps positions of the reordered
    // matrix to the original indices
    m_new_to_old.assign(P.indices().data(), P.indices().data() + m_n);
    m_old_to_new.assign(m_n, 0);
    for(int k = 0; k < m_n; ++k) m_old_to_new[m_new_to_old[k]] = k;
    const std::vector<int> parent = elimination_tree(S);
    // each row k of L is the union of the etree paths from the entries of row k of the reordered
    // matrix (left of the diagonal) up to k: one pass counts them per column, a second fills them in
    std::vector<int> count(m_n, 0), flag(m_n, -1);
    for_each_row_entry(S, parent, flag, [&](int /*k*/, int j) { ++count[j]; });
    m_col_start.assign(std::size_t(m_n) + 1, 0);
    for(int j = 0; j < m_n; ++j) m_col_start[j + 1] = m_col_start[j] + 1 + count[j];
    m_row.resize(std::size_t(m_col_start[m_n]));
    std::vector<std::int64_t> next(m_col_start.begin(), m_col_start.end() - 1);
    for(int j = 0; j < m_n; ++j) m_row[std::size_t(next[j]++)] = j;
    flag.assign(m_n, -1);
    for_each_row_entry(S, parent, flag, [&](int k, int j) { m_row[std::size_t(next[j]++)] = k; });
  }

  bool is_analyzed() const { return m_n >= 0; }
  int size() const { return m_n; }
  std::int64_t nonzeros() const { return m_n < 0 ? 0 : m_col_start[m_n]; }

private:
  friend class Compact_cholesky;

  // parent of each column in the elimination tree of the reordered matrix (-1: a root); Liu's
  // algorithm with path compression through `ancestor`
  std::vector<int> elimination_tree(const Matrix& S) const
  {
    std::vector<int> parent(m_n, -1), ancestor(m_n, -1);
    for(int k = 0; k < m_n; ++k)
      for(Matrix::InnerIterator it(S, m_new_to_old[k]); it; ++it)
        for(int i = m_old_to_new[it.row()]; i != -1 && i < k;)
        {
          const int up = ancestor[i];
          ancestor[i] = k;
          if(up == -1) parent[i] = k;
          i = up;
        }
    return parent;
  }

  // calls f(k, j) for every off-diagonal entry L_kj, row by row (increasing k)
  template <class F>
  void for_each_row_entry(const Matrix& S, const std::vector<int>& parent, std::vector<int>& flag, F f) const
  {
    for(int k = 0; k < m_n; ++k)
    {
      flag[k] = k;
      for(Matrix::InnerIterator it(S, m_new_to_old[k]); it; ++it)
        for(int i = m_old_to_new[it.row()]; i < k && flag[i] != k; i = parent[i])
        {
          flag[i] = k;
          f(k, i);
        }
    }
  }

  int m_n = -1;
  std::vector<int> m_new_to_old, m_old_to_new;
  std::vector<std::int64_t> m_col_start; // column j of L: m_row[m_col_start[j] .. m_col_start[j + 1])
  std::vector<int> m_row;
};

// L L^T = P S P^T with the pattern of a Cholesky_pattern, values in single precision: a
// preconditioner (or a smoother's solver) that is applied many times. Computed in double
// precision (left-looking, column by column), each entry rounded once when stored: L L^T is then
// exactly the Cholesky factorisation of a matrix within about 1e-7 relative of S, still symmetric
// positive definite, so the solves are a fixed SPD operator as conjugate gradients require. The
// diagonal is stored as 1 / L_jj (rounded once too: the same holds with L_jj = 1 / that value).
class Compact_cholesky
{
public:
  typedef Eigen::SparseMatrix<double> Matrix;
  typedef Eigen::VectorXd Vector;

  explicit Compact_cholesky(const Cholesky_pattern& pattern) : m_p(pattern) {}

  // S must have the pattern analysed (or a sub-pattern); false when it is not positive definite
  bool factorize(const Matrix& S)
  {
    const int n = m_p.m_n;
    const std::int64_t* cs = m_p.m_col_start.data();
    const int* row = m_p.m_row.data();
    m_values.resize(std::size_t(cs[n]));
    float* L = m_values.data();
    std::vector<double> x(n, 0.);
    // head[j]: the columns k < j whose next entry to use is in row j (linked through next_col);
    // pos[k]: the position of that entry in column k
    std::vector<int> head(n, -1), next_col(n, -1);
    std::vector<std::int64_t> pos(n, 0);
    auto link = [&](int k) {
      if(pos[k] < cs[k + 1]) { const int r = row[pos[k]]; next_col[k] = head[r]; head[r] = k; }
    };
    for(int j = 0; j < n; ++j)
    {
      // column j of P S P^T, on and below the diagonal
      for(Matrix::InnerIterator it(S, m_p.m_new_to_old[j]); it; ++it)
      {
        const int i = m_p.m_old_to_new[it.row()];
        if(i >= j) x[i] += it.value();
      }
      // L(j:n, j) = that column - sum over k with L_jk != 0 of L(j:n, k) L_jk
      for(int k = head[j]; k != -1;)
      {
        const int next = next_col[k];
        const std::int64_t p0 = pos[k];
        const double ljk = L[p0];
        for(std::int64_t q = p0; q < cs[k + 1]; ++q) x[row[q]] -= double(L[q]) * ljk;
        ++pos[k];
        link(k);
        k = next;
      }
      const double d = x[j];
      x[j] = 0.;
      if(!(d > 0.) || !std::isfinite(d)) return false;
      const double ljj = std::sqrt(d);
      L[cs[j]] = float(1. / ljj); // only the solves read the diagonal: they multiply by it
      for(std::int64_t q = cs[j] + 1; q < cs[j + 1]; ++q) { L[q] = float(x[row[q]] / ljj); x[row[q]] = 0.; }
      pos[j] = cs[j] + 1;
      link(j);
    }
    return true;
  }

  // x = (P^T L L^T P)^-1 b
  Vector solve(const Vector& b) const
  {
    Vector x;
    solve_pair_impl<false>(*this, b, x, *this, b, x);
    return x;
  }

  // xa = solve of a with ba and xb = solve of b with bb, a and b factors of one pattern (b may be a): the two
  // substitutions are interleaved in one pass over the pattern, the same arithmetic as two solve() calls (bit for
  // bit), in about the time of one. The triangular solves are latency-bound on a small factor (each column waits
  // for the previous one: a product, a difference and a store per column in the forward pass, a dot product in
  // the backward one), so two independent chains cost little more than one.
  static void solve_pair(const Compact_cholesky& a, const Vector& ba, Vector& xa, const Compact_cholesky& b,
                         const Vector& bb, Vector& xb)
  {
    solve_pair_impl<true>(a, ba, xa, b, bb, xb);
  }

  // frees the values (a later factorize() allocates them again)
  void release() { std::vector<float>().swap(m_values); }

private:
  // The substitutions: the forward one by columns (y_j = y_j / L_jj, then y_r -= L_rj y_j below), multiplying by
  // the stored 1 / L_jj instead of dividing (a division's latency per column is most of the pass on a small
  // factor); the backward one by dot products, each split into four partial sums so that the additions do not
  // wait for each other. with_b = false: only a. Measured on the 3.4k-triangle disk's field: the substitutions
  // took 42 % of its CPU time before (one division and one serial sum per column), 24 % now, pairs included.
  template <bool with_b>
  static void solve_pair_impl(const Compact_cholesky& a, const Vector& ba, Vector& xa, const Compact_cholesky& b,
                              const Vector& bb, Vector& xb)
  {
    CGAL_precondition(&a.m_p == &b.m_p);
    const Cholesky_pattern& P = a.m_p;
    const int n = P.m_n;
    const std::int64_t* cs = P.m_col_start.data();
    const int* row = P.m_row.data();
    const int* perm = P.m_new_to_old.data();
    const float* La = a.m_values.data();
    const float* Lb = with_b ? b.m_values.data() : La;
    // with b, both right-hand sides interleaved (y[2k], y[2k + 1]): each update of a row touches one cache line
    constexpr int w = with_b ? 2 : 1;
    Vector y(w * n);
    for(int k = 0; k < n; ++k) y[w * k] = ba[perm[k]];
    if(with_b) for(int k = 0; k < n; ++k) y[w * k + 1] = bb[perm[k]];
    for(int j = 0; j < n; ++j) // L y' = y
    {
      const double yaj = y[w * j] * double(La[cs[j]]);
      y[w * j] = yaj;
      if(with_b)
      {
        const double ybj = y[w * j + 1] * double(Lb[cs[j]]);
        y[w * j + 1] = ybj;
        for(std::int64_t q = cs[j] + 1; q < cs[j + 1]; ++q)
        {
          const int r = w * row[q];
          y[r] -= double(La[q]) * yaj;
          y[r + 1] -= double(Lb[q]) * ybj;
        }
      }
      else
        for(std::int64_t q = cs[j] + 1; q < cs[j + 1]; ++q) y[row[q]] -= double(La[q]) * yaj;
    }
    for(int j = n - 1; j >= 0; --j) // L^T y'' = y'
    {
      const std::int64_t e = cs[j + 1];
      std::int64_t q = cs[j] + 1;
      double a0 = y[w * j], a1 = 0., a2 = 0., a3 = 0.;
      if(with_b)
      {
        double b0 = y[w * j + 1], b1 = 0., b2 = 0., b3 = 0.;
        for(; q + 3 < e; q += 4)
        {
          const int r0 = w * row[q], r1 = w * row[q + 1], r2 = w * row[q + 2], r3 = w * row[q + 3];
          a0 -= double(La[q]) * y[r0]; a1 -= double(La[q + 1]) * y[r1];
          a2 -= double(La[q + 2]) * y[r2]; a3 -= double(La[q + 3]) * y[r3];
          b0 -= double(Lb[q]) * y[r0 + 1]; b1 -= double(Lb[q + 1]) * y[r1 + 1];
          b2 -= double(Lb[q + 2]) * y[r2 + 1]; b3 -= double(Lb[q + 3]) * y[r3 + 1];
        }
        for(; q < e; ++q) { a0 -= double(La[q]) * y[w * row[q]]; b0 -= double(Lb[q]) * y[w * row[q] + 1]; }
        y[w * j] = ((a0 + a1) + (a2 + a3)) * double(La[cs[j]]);
        y[w * j + 1] = ((b0 + b1) + (b2 + b3)) * double(Lb[cs[j]]);
      }
      else
      {
        for(; q + 3 < e; q += 4)
        {
          a0 -= double(La[q]) * y[row[q]]; a1 -= double(La[q + 1]) * y[row[q + 1]];
          a2 -= double(La[q + 2]) * y[row[q + 2]]; a3 -= double(La[q + 3]) * y[row[q + 3]];
        }
        for(; q < e; ++q) a0 -= double(La[q]) * y[row[q]];
        y[j] = ((a0 + a1) + (a2 + a3)) * double(La[cs[j]]);
      }
    }
    xa.resize(n);
    for(int k = 0; k < n; ++k) xa[perm[k]] = y[w * k];
    if(with_b)
    {
      xb.resize(n);
      for(int k = 0; k < n; ++k) xb[perm[k]] = y[w * k + 1];
    }
  }


  const Cholesky_pattern& m_p;
  std::vector<float> m_values; // L by columns, except that the diagonal entry of each column holds 1 / L_jj
};

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SPARSE_SOLVER_H
