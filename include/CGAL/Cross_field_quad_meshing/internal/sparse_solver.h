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

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#ifdef CGAL_CFQM_USE_CHOLMOD
#include <Eigen/CholmodSupport>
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
    if(m_nested_dissection)
    { // METIS's nested dissection (trying AMD as well would cost a second analysis: 0.4 s at 100k unknowns)
      m_solver.cholmod().nmethods = 1;
      m_solver.cholmod().method[0].ordering = CHOLMOD_METIS;
    }
#endif
#ifdef CGAL_CFQM_USE_CHOLMOD
    if(m_many_solves)
    { // a simplicial LL^T (see set_many_solves())
      m_solver.cholmod().supernodal = CHOLMOD_SIMPLICIAL;
      m_solver.cholmod().final_asis = 0;
      m_solver.cholmod().final_ll = 1;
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

  // For a factor that serves many solves (the preconditioners of the Ginzburg-Landau CG): CHOLMOD
  // factorises simplicially (no supernodes). Its triangular solves with one right-hand side are about
  // twice as fast as the supernodal ones (which go through dense kernels sized for many right-hand
  // sides). The factor used to be computed supernodally and converted, which kept both forms in
  // memory for a while and left the freed supernodal one in the heap: the 10k-triangle disk's field
  // peaked at 1.39 KiB per triangle and took 0.69 s CPU, now 1.05 KiB and 0.57 s (2026-12-17).
  // Call before analyze(); no effect with the Eigen backend (always simplicial).
  void set_many_solves(bool b) { m_many_solves = b; }

  // Numeric factorisation with the pattern of the last analyze(); returns false when the matrix is
  // not (numerically) positive definite.
  bool factorize(const Matrix& A)
  {
    if(!m_analyzed)
      analyze(A);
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
  bool m_many_solves = false;
  bool m_nested_dissection = false;
};

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SPARSE_SOLVER_H
