// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_GINZBURG_LANDAU_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_GINZBURG_LANDAU_H

// The discrete Ginzburg-Landau energy of a cross field and its safeguarded Newton minimisation
// (Beaufort et al. 2017; eq. 6 of the multiblock paper), independent of the mesh data structure.
//
// Unknowns: one complex w_e per edge (CR element), in real form x = (Re w_0, Im w_0, Re w_1, ...).
//   E(w) = 1/2 w^H A w + sum_e m_e (|w_e|^2 - 1)^2 / (4 eps^2) + sum_e p_e/2 |w_e - t_e|^2
// A is Hermitian, A_ab = sum_f conj(R_a^f) K^f_ab R_b^f (K^f the CR stiffness of f, R the
// connection). Its real form is the 2x2-block matrix [[Re A, -Im A], [Im A, Re A]].
// The potential's Hessian per edge is (m/eps^2) [(|w|^2 - 1) I + 2 w w^T]: indefinite where
// |w| < 1. The last term (weak boundary alignment) is only present when p_e > 0.
// Strongly aligned edges (STRONG) are eliminated: w_e = t_e.

#include <CGAL/Cross_field_quad_meshing/internal/edge_frames.h>
#include <CGAL/Cross_field_quad_meshing/internal/sparse_solver.h>

#include <CGAL/assertions.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>

#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <complex>
#include <cstddef>
#include <iostream>
#include <limits>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

typedef Eigen::SparseMatrix<double> Sp_matrix;
typedef Eigen::Triplet<double> Sp_triplet;

// The real CR Laplacian K (n_edges x n_edges): the operator of each component on planar meshes,
// and the "one factorisation" reference of the benchmark.
inline Sp_matrix cr_laplacian(const Cr_mesh_data& d)
{
  std::vector<Sp_triplet> t;
  t.reserve(9 * d.n_faces);
  for(std::size_t f = 0; f < d.n_faces; ++f)
  {
    const Eigen::Matrix3d K = cr_face_stiffness(d.face_cot[f]);
    for(int a = 0; a < 3; ++a)
      for(int b = 0; b < 3; ++b)
        t.emplace_back(int(d.face_edges[f][a]), int(d.face_edges[f][b]), K(a, b));
  }
  Sp_matrix K(int(d.n_edges), int(d.n_edges));
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

// Real form of the connection Laplacian A, interleaved (2e = Re, 2e+1 = Im).
inline Sp_matrix real_connection_laplacian(const Cr_mesh_data& d)
{
  std::vector<Sp_triplet> t;
  t.reserve((d.planar ? 18 : 36) * d.n_faces);
  for(std::size_t f = 0; f < d.n_faces; ++f)
  {
    const Eigen::Matrix3d K = cr_face_stiffness(d.face_cot[f]);
    for(int a = 0; a < 3; ++a)
      for(int b = 0; b < 3; ++b)
      {
        const int i = int(d.face_edges[f][a]), j = int(d.face_edges[f][b]);
        const std::complex<double> z = d.planar ? std::complex<double>(K(a, b))
                                                : std::conj(d.face_connection[f][a]) * K(a, b) * d.face_connection[f][b];
        t.emplace_back(2 * i, 2 * j, z.real());
        t.emplace_back(2 * i + 1, 2 * j + 1, z.real());
        if(!d.planar) // on planar meshes the connection is trivial: Im A = 0 exactly
        {
          t.emplace_back(2 * i, 2 * j + 1, -z.imag());
          t.emplace_back(2 * i + 1, 2 * j, z.imag());
        }
      }
  }
  Sp_matrix A(int(2 * d.n_edges), int(2 * d.n_edges));
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// Solves with a matrix of the interleaved real form (Re, Im per edge). When the operator is real
// (planar meshes: no coupling between the components, the same block for both), only the scalar
// n x n matrix of one component is factorised and both components are solved with it: that is the
// planar fast path, half the size and about a quarter of the factorisation work.
class Interleaved_spd_solver
{
public:
  typedef Eigen::VectorXd Vector;

  // scalar: the factor that factor_scalar() fills (planar meshes: its symbolic analysis, that of
  // the scalar pattern, is shared), or null
  explicit Interleaved_spd_solver(Compact_cholesky* scalar = nullptr) : m_scalar(scalar) {}

  // the scalar n x n matrix of both components (planar meshes), with the shared pattern
  bool factor_scalar(const Sp_matrix& S)
  {
    CGAL_precondition(m_scalar != nullptr);
    m_split = true;
    m_use_scalar = true;
    return m_scalar->factorize(S);
  }

  // Q complex-linear (the real form of a Hermitian matrix, e.g. the connection Laplacian plus real diagonal shifts):
  // factorised as the complex n x n matrix (Complex_spd_solver: half the factor and its flops)
  bool factor_complex(const Sp_matrix& Q)
  {
    m_split = false;
    m_use_scalar = false;
    m_complex = true;
    return m_complex_solver.factor(Q);
  }

  bool factor(const Sp_matrix& Q, bool split_components)
  {
    m_split = split_components;
    m_use_scalar = false;
    m_complex = false;
    if(!m_split)
      return m_solver.solve_once_factor(Q);
    std::vector<Sp_triplet> t;
    t.reserve(Q.nonZeros() / 2);
    for(int c = 0; c < Q.outerSize(); c += 2)
      for(Sp_matrix::InnerIterator it(Q, c); it; ++it)
        if(it.row() % 2 == 0)
          t.emplace_back(int(it.row() / 2), c / 2, it.value());
    Sp_matrix S(Q.rows() / 2, Q.cols() / 2);
    S.setFromTriplets(t.begin(), t.end());
    return m_solver.solve_once_factor(S);
  }

  Vector solve(const Vector& b) const
  {
    if(m_complex)
      return m_complex_solver.solve(b);
    if(!m_split)
      return m_solver.solve(b);
    const Eigen::Index m = b.size() / 2;
    Eigen::Map<const Vector, 0, Eigen::InnerStride<2> > re(b.data(), m), im(b.data() + 1, m);
    Vector xr, xi;
    if(m_use_scalar) // both components in one pass over the factor
      Compact_cholesky::solve_pair(*m_scalar, Vector(re), xr, *m_scalar, Vector(im), xi);
    else
    {
      xr = m_solver.solve(Vector(re));
      xi = m_solver.solve(Vector(im));
    }
    Vector x(b.size());
    for(Eigen::Index k = 0; k < m; ++k) { x[2 * k] = xr[k]; x[2 * k + 1] = xi[k]; }
    return x;
  }

private:
  Sparse_spd_solver m_solver;
  Complex_spd_solver m_complex_solver;
  Compact_cholesky* m_scalar;
  bool m_split = false, m_use_scalar = false, m_complex = false;
};

struct Gl_report
{
  bool converged = false;
  int iterations = 0;
  double energy = 0.;
  double residual = 0.;
  int modified_hessian_steps = 0;
  int factorizations = 0;
  int inexact_steps = 0;
  int cg_iterations = 0;
  bool planar_path = false;
  double factor_seconds = 0., cg_seconds = 0., line_search_seconds = 0.;
  std::vector<double> history;
};

// Tuning of the planar truncated-Newton path (see Ginzburg_landau_solver::newton_planar()).
struct Gl_planar_options
{
  bool enabled = true;
  int max_cg_iterations = 100;
  double max_forcing = 0.3;       // eta_k = min(max_forcing, sqrt(|g_k| / g_0)), see forcing_term()
  double radial_shift = 2.;       // amplitude block of the preconditioner: K + radial_shift m/eps^2
  double tangential_shift = 0.02; // phase block: K + tangential_shift m/eps^2
  // The amplitude block K + radial_shift m/eps^2 is approximated by radial_sweeps symmetric
  // Gauss-Seidel sweeps instead of a factorisation when radial_shift sum m/eps^2 is at least
  // radial_sweep_min_shift_ratio times its trace (at eps = mean edge length the ratio is about 0.1,
  // at 2 eps about 0.025): one factorisation less and a cheaper preconditioner, for about the same
  // number of CG iterations. radial_sweeps = 0 always factorises. Only from radial_sweep_min_unknowns
  // free edges on: below, the factorisation is cheap and its solve runs in the same pass as the phase
  // block's (Compact_cholesky::solve_pair()), so the better preconditioner wins. CPU time of the field
  // with sweeps / with the factorisation: disk 4.2 / 2.9 s and plate 1.7 / 1.4 s at 30k triangles (45k
  // edges), 7.2 / 8.1 and 3.8 / 3.6 s at 60k (90k edges), 18.9 / 24.5 and 9.5 / 11.4 s at 100k.
  int radial_sweeps = 2;
  double radial_sweep_min_shift_ratio = 0.05;
  std::size_t radial_sweep_min_unknowns = 60000;
  // Coarse correction of the preconditioner (needs set_planar_geometry()): the translation modes of the
  // singularities found in the iterate, see Ginzburg_landau_solver::build_coarse_space().
  bool coarse_correction = true;
  int coarse_max_singularities = 64;
  // window radius / distance to the nearest other singularity: at 30k triangles (disk, plate) 0.25 took 382 and 171
  // CG iterations, 0.5 417 and 181, 0.15 417 and 182 (core threshold 0.7 instead of 0.5: the same counts)
  double coarse_window = 0.25;
  double coarse_core_amplitude = 0.5; // edges with |w| below this make the singularities' cores
  // a third column per singularity, i w times the window (a rotation of the core): 30k disk and plate 353 and 154
  // CG iterations instead of 382 and 171
  bool coarse_phase_mode = true;
};

// Tuning of the general (surface) Newton path, see Ginzburg_landau_solver::newton_general(). Measured on the bench
// surfaces (3.5k triangles) and the 47k-triangle sphere: mu_down 10 (the old rule's factor) or 2 and mu_up 2 take
// as many steps or more; a looser CG (max_forcing 0.1) takes more steps (sphere at 47k: 175 instead of 159).
struct Gl_general_options
{
  double rho_good = 0.75;    // actual / predicted decrease above which the shift is lowered (after a full step)
  double rho_bad = 0.25;     // ... below which it is raised
  double mu_down = 3.;
  double mu_up = 4.;
  double mu_zero = 1e-6;     // a shift below this goes to 0 on its next decrease
  double max_forcing = 1e-2; // CG steps with the last factor: cap of the forcing term (see forcing_term())
  int max_cg_iterations = 30;
  bool two_step_subspace = true; // the step minimises the model over span{Newton direction, previous step}
  // the naive start and the MBO smoothing factorise their complex-linear matrices (connection Laplacian + shifts) as
  // complex n x n matrices instead of their 2n x 2n real forms (Complex_spd_solver); false: the real forms (tests)
  bool complex_start = true;
};

class Ginzburg_landau_solver
{
public:
  typedef Eigen::VectorXd Vector;

  // A: real form of the connection Laplacian (2n x 2n), or, with real_operator, possibly the real
  // CR Laplacian K itself (n x n: the operator of each component, half the memory); the solver
  // takes it over (A is left empty). mass: m_e; fixed: eliminated edges (strong alignment);
  // penalty: p_e (weak alignment, 0 = none); target: t_e.
  Ginzburg_landau_solver(Sp_matrix& A, const std::vector<double>& mass,
                         const std::vector<char>& fixed, const std::vector<double>& penalty,
                         const std::vector<std::complex<double> >& target, double epsilon,
                         bool real_operator = false)
    : m_mass(mass), m_fixed(fixed), m_penalty(penalty), m_target(target),
      m_inv_eps2(1. / (epsilon * epsilon)), m_n(mass.size()), m_real(real_operator),
      m_scalar_A(real_operator && std::size_t(A.rows()) == mass.size())
  {
    m_A.swap(A);
    m_free_of_edge.assign(m_n, -1);
    for(std::size_t e = 0; e < m_n; ++e)
      if(!m_fixed[e])
      {
        m_free_of_edge[e] = int(m_free_edges.size());
        m_free_edges.push_back(e);
      }
    // planar meshes: the scalar operator of both components, whose pattern every n x n
    // factorisation shares (one symbolic analysis per solver object for the whole solve)
    if(m_real)
    {
      m_K = scalar_free_block();
      m_pattern.analyze(m_K);
      keep_only_free_block();
    }
  }

  std::size_t number_of_free_edges() const { return m_free_edges.size(); }

  void set_planar_options(const Gl_planar_options& o) { m_planar_options = o; }
  const Gl_planar_options& planar_options() const { return m_planar_options; }

  // Planar meshes: the edges of each face (indices of all edges) and the edge midpoints in the plane
  // (2 per edge, in the frame of the field): the singularities' translation modes of the coarse
  // correction are built from them. Both are referenced, not copied.
  void set_planar_geometry(const std::vector<std::array<std::size_t, 3> >& face_edges, const std::vector<double>& midpoints)
  {
    m_face_edges = &face_edges;
    m_midpoints = &midpoints;
  }

  // the coherence length of the potential (continuation in eps changes it between solves)
  void set_epsilon(double epsilon) { m_inv_eps2 = 1. / (epsilon * epsilon); }

  // frees the planar factors kept from the last solve (they are refactorised when needed): the coarse continuation
  // stages run while the solver of the input mesh waits
  void release_factors() const
  {
    m_scalar_a.release();
    m_scalar_b.release();
  }

  // E(x)
  double energy(const Vector& x) const
  {
    double E = quadratic_energy(x);
    for(std::size_t e = 0; e < m_n; ++e)
    {
      const double a = x[2 * e], b = x[2 * e + 1];
      const double s = a * a + b * b - 1.;
      E += 0.25 * m_mass[e] * m_inv_eps2 * s * s;
      if(m_penalty[e] > 0.)
      {
        const double da = a - m_target[e].real(), db = b - m_target[e].imag();
        E += 0.5 * m_penalty[e] * (da * da + db * db);
      }
    }
    return E;
  }

  // E(y) - E(x) without subtracting two large sums: with w = x_e, v = y_e - x_e and
  // s = |w|^2 - 1, the quadratic part changes by v^T A x + v^T A v / 2, the potential of an edge by
  // m/(4 eps^2) (s_y - s)(s_y + s) with s_y - s = 2 w.v + |v|^2, the penalty by
  // p (v.(w - t) + |v|^2 / 2): every term is small when v is, so the difference keeps its accuracy
  // where E(y) - E(x) would be rounding noise.
  double energy_change(const Vector& x, const Vector& y) const
  {
    const Vector v = y - x;
    // v vanishes on the fixed edges: only the free rows of A x and A v count
    const Vector vf = free_part(v);
    Vector Av = free_rows_of_A_times(v);
    // with only the free block kept, free_rows_of_A_times() adds the constant A_fc x_c of the
    // fixed values; v is zero there, so A v has no such term
    if(m_free_block_only) Av -= m_coupling;
    const Vector Ax = free_rows_of_A_times(x);
    double dE = vf.dot(Ax) + 0.5 * vf.dot(Av);
    for(std::size_t e = 0; e < m_n; ++e)
    {
      const double a = x[2 * e], b = x[2 * e + 1], va = v[2 * e], vb = v[2 * e + 1];
      if(va == 0. && vb == 0.) continue;
      const double s = a * a + b * b - 1.;
      const double ds = 2. * (a * va + b * vb) + va * va + vb * vb;
      dE += 0.25 * m_mass[e] * m_inv_eps2 * ds * (2. * s + ds);
      if(m_penalty[e] > 0.)
        dE += m_penalty[e] * (va * (a - m_target[e].real()) + vb * (b - m_target[e].imag()) + 0.5 * (va * va + vb * vb));
    }
    return dE;
  }

  // gradient with respect to the free variables (size 2 * number_of_free_edges())
  Vector gradient(const Vector& x) const
  {
    const Vector Ax = free_rows_of_A_times(x);
    Vector g(2 * m_free_edges.size());
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
    {
      const std::size_t e = m_free_edges[k];
      const double a = x[2 * e], b = x[2 * e + 1];
      const double c = m_mass[e] * m_inv_eps2 * (a * a + b * b - 1.);
      g[2 * k] = Ax[2 * k] + c * a;
      g[2 * k + 1] = Ax[2 * k + 1] + c * b;
      if(m_penalty[e] > 0.)
      {
        g[2 * k] += m_penalty[e] * (a - m_target[e].real());
        g[2 * k + 1] += m_penalty[e] * (b - m_target[e].imag());
      }
    }
    return g;
  }

  // The "naive" start: minimiser of the quadratic part 1/2 w^H A w (+ weak penalty) under the
  // alignment constraints, normalised to |w| = 1 where it does not vanish. Without any aligned
  // edge (closed smooth surface), the quadratic part's minimiser under |w|_M = 1 is the smallest
  // eigenvector of A w = lambda M w (inverse iteration).
  Vector initial_guess(bool verbose) const
  {
    Vector x = Vector::Zero(2 * m_n);
    bool any_constraint = false;
    for(std::size_t e = 0; e < m_n; ++e)
      if(m_fixed[e] || m_penalty[e] > 0.)
      {
        any_constraint = true;
        if(m_fixed[e]) { x[2 * e] = m_target[e].real(); x[2 * e + 1] = m_target[e].imag(); }
      }
    if(m_free_edges.empty())
      return x;

    Sp_matrix Q = (m_real && any_constraint) ? Sp_matrix() : free_block_of_A();
    Interleaved_spd_solver solver(m_real ? &m_scalar_a : nullptr);
    if(any_constraint)
    {
      // Q x_f = -(A x_c)_f + P t
      if(!m_real) add_penalty_to_diagonal(Q, 1.);
      const Vector Axc = fixed_columns_of_A_times(x);
      Vector rhs(2 * m_free_edges.size());
      for(std::size_t k = 0; k < m_free_edges.size(); ++k)
      {
        const std::size_t e = m_free_edges[k];
        rhs[2 * k] = -Axc[2 * k] + m_penalty[e] * m_target[e].real();
        rhs[2 * k + 1] = -Axc[2 * k + 1] + m_penalty[e] * m_target[e].imag();
      }
      if(m_real ? solver.factor_scalar(m_K) : factor_complex_linear(solver, Q))
      {
        Vector xf = solver.solve(rhs);
        // the planar factor is stored in single precision: two steps of iterative refinement
        // bring the start back to the double-precision solution of m_K x_f = rhs
        for(int step = 0; m_real && step < 2; ++step)
          xf += solver.solve(rhs - free_block_times(xf));
        scatter(xf, x);
      }
      else if(verbose)
        std::cerr << "[cross field] the constrained quadratic problem is singular\n";
    }
    else
    {
      // inverse iteration with a small shift (A may be singular, e.g. on a flat torus)
      double trA = 0., trM = 0.;
      for(int k = 0; k < Q.rows(); ++k) trA += Q.coeff(k, k);
      for(std::size_t e : m_free_edges) trM += 2. * m_mass[e];
      const double sigma = 1e-6 * trA / trM;
      Sp_matrix S = Q;
      std::vector<Sp_triplet> t;
      for(std::size_t k = 0; k < m_free_edges.size(); ++k)
      {
        t.emplace_back(int(2 * k), int(2 * k), sigma * m_mass[m_free_edges[k]]);
        t.emplace_back(int(2 * k + 1), int(2 * k + 1), sigma * m_mass[m_free_edges[k]]);
      }
      Sp_matrix Sh(S.rows(), S.cols());
      Sh.setFromTriplets(t.begin(), t.end());
      S += Sh;
      if(m_real ? solver.factor(S, true) : factor_complex_linear(solver, S))
      {
        // deterministic start: a smooth-ish non-zero vector
        Vector y(S.rows());
        for(int k = 0; k < y.size(); ++k) y[k] = (k % 2 == 0) ? 1. : 0.5;
        for(int it = 0; it < 40; ++it)
        {
          Vector My(y.size());
          for(std::size_t k = 0; k < m_free_edges.size(); ++k)
          {
            My[2 * k] = m_mass[m_free_edges[k]] * y[2 * k];
            My[2 * k + 1] = m_mass[m_free_edges[k]] * y[2 * k + 1];
          }
          y = solver.solve(My);
          y /= y.norm();
        }
        scatter(y, x);
      }
      else if(verbose)
        std::cerr << "[cross field] the shifted eigenproblem could not be factorised\n";
    }
    normalize(x);
    return x;
  }

  // MBO-style smoothing of a start field (diffusion over a time tau, then normalisation), with
  // one factorisation of M + tau A for all steps: it lets the singularities of the naive start
  // split and travel cheaply before the Newton iterations. Strongly aligned values stay fixed.
  void mbo_smoothing(Vector& x, int steps, double tau) const
  {
    if(steps <= 0 || m_free_edges.empty()) return;
    Interleaved_spd_solver solver(m_real ? &m_scalar_a : nullptr);
    if(m_real)
    {
      // tau (K + P) + M, scalar
      Sp_matrix S = m_K;
      S *= tau;
      for(std::size_t k = 0; k < m_free_edges.size(); ++k) S.coeffRef(int(k), int(k)) += m_mass[m_free_edges[k]];
      if(!solver.factor_scalar(S)) return;
    }
    else
    {
      Sp_matrix S = free_block_of_A();
      S *= tau;
      add_penalty_to_diagonal(S, tau);
      std::vector<Sp_triplet> t;
      for(std::size_t k = 0; k < m_free_edges.size(); ++k)
      {
        t.emplace_back(int(2 * k), int(2 * k), m_mass[m_free_edges[k]]);
        t.emplace_back(int(2 * k + 1), int(2 * k + 1), m_mass[m_free_edges[k]]);
      }
      Sp_matrix Mf(S.rows(), S.cols());
      Mf.setFromTriplets(t.begin(), t.end());
      S += Mf;
      if(!factor_complex_linear(solver, S)) return;
    }
    // constant part of the right-hand side: -tau (A x_c)_f + tau P t
    const Vector Axc = fixed_columns_of_A_times(x);
    Vector c(2 * m_free_edges.size());
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
    {
      const std::size_t e = m_free_edges[k];
      c[2 * k] = tau * (-Axc[2 * k] + m_penalty[e] * m_target[e].real());
      c[2 * k + 1] = tau * (-Axc[2 * k + 1] + m_penalty[e] * m_target[e].imag());
    }
    for(int it = 0; it < steps; ++it)
    {
      Vector rhs = c;
      for(std::size_t k = 0; k < m_free_edges.size(); ++k)
      {
        const std::size_t e = m_free_edges[k];
        rhs[2 * k] += m_mass[e] * x[2 * e];
        rhs[2 * k + 1] += m_mass[e] * x[2 * e + 1];
      }
      scatter(solver.solve(rhs), x);
      normalize(x);
    }
  }

  // Relative tolerance of the inner (CG) solve of a Newton step at gradient norm gn: the usual
  // superlinear forcing min(cap, sqrt(gn / g0)), but never tighter than needed to meet the outer
  // stop: a step whose linear model leaves |H d + g| <= tolerance g0 / 2 already lands within the
  // tolerance up to the quadratic term, so solving more accurately only buys CG iterations. Near
  // convergence (gn a few times tolerance g0) this cuts the last steps' CG to a fraction.
  static double forcing_term(double cap, double gn, double g0, double tolerance)
  {
    const double superlinear = (std::min)(cap, std::sqrt(gn / g0));
    return (std::max)(superlinear, 0.5 * tolerance * g0 / gn);
  }

  // Safeguarded Newton: the exact Hessian when it is positive definite, otherwise a shifted one
  // (see below), so that the step is a descent direction; Armijo backtracking on E keeps the
  // energy monotonically non-increasing. Stops when |g| <= tolerance * g_0 (Euclidean norms over
  // the free variables; g_0 = max(|gradient at the start|, sqrt(sum_e (m_e/eps^2)^2))).
  Gl_report newton(Vector& x, int max_iterations, double tolerance, bool verbose) const
  {
    Gl_report rep;
    double E = energy(x);
    rep.history.push_back(E);
    Vector g = gradient(x);
    // Reference gradient norm: that of the start field, but at least the norm of the potential's
    // gradient for |w|^2 - 1 = 1 on every free edge, sqrt(sum (m_e/eps^2)^2): a start that is
    // already the solution (e.g. a constant field on a square) has a gradient made of rounding
    // errors, which no relative decrease can be asked of.
    double g_scale = 0.;
    for(std::size_t e : m_free_edges) g_scale += (m_mass[e] * m_inv_eps2) * (m_mass[e] * m_inv_eps2);
    const double g0 = (std::max)(g.norm(), std::sqrt(g_scale));
    rep.residual = g.norm() / g0;
    if(g0 == 0. || m_free_edges.empty())
    {
      rep.converged = true;
      rep.energy = E;
      rep.residual = 0.;
      return rep;
    }

    if(m_real && m_planar_options.enabled)
    {
      rep.planar_path = true;
      if(newton_planar(x, E, g, g0, max_iterations, tolerance, verbose, rep))
      {
        rep.energy = E;
        rep.residual = g.norm() / g0;
        rep.converged = rep.residual <= tolerance;
        return rep;
      }
      if(verbose) std::cerr << "[cross field] planar path gave up, general Newton from here\n";
    }

    newton_general(x, E, g, g0, max_iterations, tolerance, verbose, rep);
    rep.energy = E;
    rep.residual = g.norm() / g0;
    rep.converged = rep.residual <= tolerance;
    return rep;
  }

  void set_general_options(const Gl_general_options& o) { m_general_options = o; }
  const Gl_general_options& general_options() const { return m_general_options; }

private:
  // General (surface) Newton: Levenberg-Marquardt on the exact Hessian. A step solves
  // H(mu) d = -g with H(mu) = H + mu (m_e/eps^2) I (mu dimensionless, relative to the potential's
  // scale; mu = 1 makes every potential block positive semi-definite, so H(1) can be factorised).
  // The shift follows the ratio rho of the actual decrease of E to the decrease predicted by the
  // quadratic model with the exact Hessian, -(g.d + d.H d / 2): a step that the model predicted
  // well (rho > rho_good) lowers mu by mu_down, a poor one (rho < rho_bad) raises it by mu_up, and
  // mu stays as it is in between. A poor step is backtracked (Armijo) before it is taken, so E never
  // increases. The rule this replaces (mu down by 10 after every full step, up by 10 after a damped
  // one) alternated between a shift that worked and one ten times smaller whose step had to be halved,
  // the gradient growing tenfold each time: bench sphere 73 steps and 36 factorisations, torus 80 and
  // 37 (now 69 and 22, 65 and 19). While the steps are full, the last factorisation preconditions
  // conjugate gradients on the current H(mu) (a few solves instead of a factorisation). The symbolic
  // analysis of the Hessian's pattern is done once per solver object: the continuation stages share it.
  bool newton_general(Vector& x, double& E, Vector& g, double g0, int max_iterations, double tolerance,
                      bool verbose, Gl_report& rep) const
  {
    typedef std::chrono::steady_clock Clock;
    const Gl_general_options& o = m_general_options;
    if(m_hessian_slots.empty())
    {
      m_hessian = free_block_of_A();
      add_penalty_to_diagonal(m_hessian, 1.);
      ensure_diagonal_blocks(m_hessian);
      m_hessian_base.assign(m_hessian.valuePtr(), m_hessian.valuePtr() + m_hessian.nonZeros());
      m_hessian_slots = block_slots(m_hessian);
      m_hessian_solver.analyze(m_hessian);
    }
    Sp_matrix& H = m_hessian;
    Sparse_spd_solver& solver = m_hessian_solver;
    const std::size_t nf = m_free_edges.size();
    Vector c(2 * nf); // the shift's diagonal, m_e/eps^2 on both components
    for(std::size_t k = 0; k < nf; ++k) c[2 * k] = c[2 * k + 1] = m_mass[m_free_edges[k]] * m_inv_eps2;
    double mu = 0.;
    bool stale_factor_usable = false;
    Vector d, xt, Hd, s_prev;
    while(rep.iterations < max_iterations)
    {
      const double gn = g.norm();
      if(gn <= tolerance * g0) break;
      set_hessian(H, m_hessian_base, m_hessian_slots, x, mu);
      double slope = 0.;
      bool ok = false, inexact = false;
      if(stale_factor_usable)
      {
        const double eta = forcing_term(o.max_forcing, gn, g0, tolerance);
        const auto tc = Clock::now();
        int k = 0;
        ok = preconditioned_cg(H, solver, g, d, eta, o.max_cg_iterations, k);
        rep.cg_iterations += k;
        rep.cg_seconds += std::chrono::duration<double>(Clock::now() - tc).count();
        if(ok)
        {
          slope = g.dot(d);
          ok = std::isfinite(slope) && slope < 0.;
        }
        inexact = ok;
      }
      while(!ok)
      {
        const auto tf = Clock::now();
        ok = solver.factorize(H);
        rep.factor_seconds += std::chrono::duration<double>(Clock::now() - tf).count();
        ++rep.factorizations;
        if(ok)
        {
          d = -solver.solve(g);
          slope = g.dot(d);
          ok = std::isfinite(slope) && slope < 0.;
        }
        if(!ok)
        {
          if(mu >= 1.) break;
          mu = (std::min)(1., mu == 0. ? mu_first() : o.mu_up * mu);
          set_hessian(H, m_hessian_base, m_hessian_slots, x, mu);
        }
      }
      if(!ok)
      {
        if(verbose) std::cerr << "[cross field] no descent direction at iteration " << rep.iterations << "\n";
        return false;
      }
      if(inexact) ++rep.inexact_steps;
      if(mu > 0.) ++rep.modified_hessian_steps;
      // predicted decrease with the exact Hessian: d.H(0) d = d.H(mu) d - mu sum c |d|^2
      Hd = H * d;
      double dHd = d.dot(Hd) - mu * d.cwiseAbs2().dot(c);
      double predicted = -(slope + 0.5 * dHd);
      // The singularities drift along nearly flat modes for many steps in a row, each step limited by the shift: the
      // step taken is the minimiser of the exact quadratic model over span{d, previous step} (two more products with
      // H), when that model is convex there and predicts more decrease than d alone. Bench sphere at 47k triangles:
      // 195 -> 159 Newton steps, CPU 60 -> 47 s (3 previous steps instead of 1: 160 steps, 50 s).
      if(o.two_step_subspace && s_prev.size() == d.size())
      {
        const Vector Hs = H * s_prev - mu * c.cwiseProduct(s_prev);
        const double a11 = dHd, a12 = s_prev.dot(Hd) - mu * s_prev.dot(c.cwiseProduct(d)), a22 = s_prev.dot(Hs);
        const double b1 = slope, b2 = g.dot(s_prev);
        const double det = a11 * a22 - a12 * a12;
        if(a11 > 0. && a22 > 0. && det > 1e-12 * a11 * a22)
        {
          const double al = -(a22 * b1 - a12 * b2) / det, be = -(a11 * b2 - a12 * b1) / det;
          const double predicted2 = -0.5 * (al * b1 + be * b2);
          if(predicted2 > predicted && al > 0.)
          {
            Vector dn = al * d + be * s_prev;
            const double sl = g.dot(dn);
            if(std::isfinite(sl) && sl < 0.)
            {
              d.swap(dn);
              slope = sl;
              predicted = predicted2;
            }
          }
        }
      }
      const auto tl = Clock::now();
      double t = 1., Et = E, rho = 0.;
      bool accepted = false;
      for(int ls = 0; ls < 40; ++ls)
      {
        xt = x;
        add_free(xt, d, t);
        // E(x + t d) - E(x) term by term: it keeps its accuracy near the rounding floor of E
        const double dE = energy_change(x, xt);
        if(ls == 0) rho = predicted > 0. ? -dE / predicted : 0.;
        if(dE <= 1e-4 * t * slope)
        {
          Et = energy(xt);
          if(!(Et <= E)) Et = E + dE; // rounding of the sums: the change itself is the better value
          accepted = true;
          break;
        }
        t *= 0.5;
      }
      rep.line_search_seconds += std::chrono::duration<double>(Clock::now() - tl).count();
      if(!accepted)
      {
        if(verbose) std::cerr << "[cross field] line search failed at iteration " << rep.iterations << "\n";
        return false;
      }
      const double used_mu = mu;
      if(t == 1. && rho > o.rho_good) mu = (mu < o.mu_zero) ? 0. : mu / o.mu_down;
      else if(t < 1. || rho < o.rho_bad) mu = (std::min)(1., (std::max)(mu_first(), o.mu_up * mu));
      stale_factor_usable = (t == 1.);
      s_prev = t * d;
      x.swap(xt);
      E = Et;
      g = gradient(x);
      ++rep.iterations;
      rep.history.push_back(E);
      if(verbose)
        std::cerr << "[cross field] Newton " << rep.iterations << ": E = " << E << ", |g|/|g0| = " << g.norm() / g0
                  << ", step " << t << ", rho " << rho << ", shift " << used_mu << ", factorisations "
                  << rep.factorizations << ", inexact steps " << rep.inexact_steps << ", CG " << rep.cg_iterations << "\n";
    }
    return true;
  }

  // Coarse space of the planar preconditioner: per singularity j, its window's free edges and its columns (x and y
  // translation modes, the local phase mode; Re and Im per edge: 2 modes values per edge, in single precision), the
  // rows of H that meet them and H times the columns there (also single precision: with any such approximation of
  // H Z the two-level preconditioner stays symmetric, see newton_planar()); the pseudo-inverse of E = Z^T H Z
  // (columns ordered by singularity, then mode) on its positive eigenspace.
  struct Coarse_space
  {
    std::vector<std::vector<int> > ze, he;     // free edge indices
    std::vector<std::vector<float> > zv, hv;   // 4 per edge: x mode (Re, Im), y mode (Re, Im)
    Eigen::MatrixXd Einv;
    int modes = 2; // columns per singularity: x, y (, local phase)
    int size() const { return int(modes * ze.size()); }
    void clear()
    {
      std::vector<std::vector<int> >().swap(ze);
      std::vector<std::vector<int> >().swap(he);
      std::vector<std::vector<float> >().swap(zv);
      std::vector<std::vector<float> >().swap(hv);
      Einv.resize(0, 0);
    }
  };

  // The singularities' translation modes at x: the edges where |w| < coarse_core_amplitude, joined
  // through the faces they share, make the cores (one singularity per cluster, centred at its edge of
  // smallest |w|); for each, the x- and y-derivatives of the field (the CR gradient of each face, summed
  // over the faces of each edge) and (coarse_phase_mode) i w, times the window (1 - (rho / r)^2)^2 around
  // the centre, r = coarse_window times the distance to the nearest other singularity (unbounded for a
  // single one), so the windows do not overlap. Each column is normalised; H z_j is computed on the rows
  // that meet z_j's support. No coarse space when a window degenerates, more than coarse_max_singularities
  // cores are found or E has a non-positive eigenvalue. work: a vector of 2 n_free values, left zero.
  void build_coarse_space(const Vector& x, const Vector& c, Coarse_space& cs, Vector& work) const
  {
    cs.clear();
    const Gl_planar_options& o = m_planar_options;
    if(!o.coarse_correction || m_face_edges == nullptr) return;
    const std::vector<std::array<std::size_t, 3> >& fe = *m_face_edges;
    const std::vector<double>& mid = *m_midpoints;
    const Eigen::Index nf = Eigen::Index(m_free_edges.size());
    std::vector<double> cx, cy; // centres
    {
      std::vector<int> parent(m_n, -1); // -1: not in a core; else union-find parent
      const double t2 = o.coarse_core_amplitude * o.coarse_core_amplitude;
      for(std::size_t e = 0; e < m_n; ++e)
        if(!m_fixed[e] && x[2 * e] * x[2 * e] + x[2 * e + 1] * x[2 * e + 1] < t2) parent[e] = int(e);
      auto find = [&parent](int a) { while(parent[a] != a) { parent[a] = parent[parent[a]]; a = parent[a]; } return a; };
      for(std::size_t f = 0; f < fe.size(); ++f)
      {
        int first = -1;
        for(std::size_t e : fe[f])
          if(parent[e] >= 0)
          {
            if(first < 0) first = find(int(e));
            else
            {
              const int r = find(int(e));
              if(r != first) { if(r < first) { parent[first] = r; first = r; } else parent[r] = first; }
            }
          }
      }
      // the cluster of each root, then the edge of smallest |w| of each cluster (parent reused for the cluster index)
      std::vector<int> best_edge;
      std::vector<double> best_amp;
      std::vector<int> cluster(m_n, -1);
      for(std::size_t e = 0; e < m_n; ++e)
      {
        if(parent[e] < 0) continue;
        const int rt = find(int(e));
        const double amp = x[2 * e] * x[2 * e] + x[2 * e + 1] * x[2 * e + 1];
        if(cluster[rt] < 0)
        {
          cluster[rt] = int(best_edge.size());
          best_edge.push_back(int(e));
          best_amp.push_back(amp);
          if(int(best_edge.size()) > o.coarse_max_singularities) return;
        }
        else if(amp < best_amp[cluster[rt]])
        {
          best_amp[cluster[rt]] = amp;
          best_edge[cluster[rt]] = int(e);
        }
      }
      for(int e : best_edge) { cx.push_back(mid[2 * e]); cy.push_back(mid[2 * e + 1]); }
    }
    const std::size_t ns = cx.size();
    if(ns == 0) return;
    std::vector<double> r2(ns, std::numeric_limits<double>::infinity());
    for(std::size_t i = 0; i < ns; ++i)
      for(std::size_t j = 0; j < ns; ++j)
        if(i != j)
        {
          const double dd = (cx[i] - cx[j]) * (cx[i] - cx[j]) + (cy[i] - cy[j]) * (cy[i] - cy[j]);
          r2[i] = (std::min)(r2[i], o.coarse_window * o.coarse_window * dd);
        }
    // the window of each free edge: owner singularity and position in its list
    std::vector<int> owner(nf, -1), pos(nf, -1);
    cs.ze.assign(ns, std::vector<int>());
    for(Eigen::Index k = 0; k < nf; ++k)
    {
      const std::size_t e = m_free_edges[std::size_t(k)];
      const double px = mid[2 * e], py = mid[2 * e + 1];
      std::size_t best = 0;
      double bd = std::numeric_limits<double>::infinity();
      for(std::size_t i = 0; i < ns; ++i)
      {
        const double dd = (cx[i] - px) * (cx[i] - px) + (cy[i] - py) * (cy[i] - py);
        if(dd < bd) { bd = dd; best = i; }
      }
      if(!(bd < r2[best])) continue;
      owner[k] = int(best);
      pos[k] = int(cs.ze[best].size());
      cs.ze[best].push_back(int(k));
    }
    cs.zv.resize(ns);
    cs.modes = o.coarse_phase_mode ? 3 : 2;
    const int nm = cs.modes, stride = 2 * nm;
    for(std::size_t i = 0; i < ns; ++i) cs.zv[i].assign(stride * cs.ze[i].size(), 0.f);
    // the field's CR gradient per face, added to its free edges in a window
    for(std::size_t f = 0; f < fe.size(); ++f)
    {
      const std::size_t e0 = fe[f][0], e1 = fe[f][1], e2 = fe[f][2];
      if(!((m_free_of_edge[e0] >= 0 && owner[m_free_of_edge[e0]] >= 0) || (m_free_of_edge[e1] >= 0 && owner[m_free_of_edge[e1]] >= 0) ||
           (m_free_of_edge[e2] >= 0 && owner[m_free_of_edge[e2]] >= 0)))
        continue;
      const double ax = mid[2 * e1] - mid[2 * e0], ay = mid[2 * e1 + 1] - mid[2 * e0 + 1];
      const double bx = mid[2 * e2] - mid[2 * e0], by = mid[2 * e2 + 1] - mid[2 * e0 + 1];
      const double det = ax * by - ay * bx;
      if(det == 0.) continue;
      double g[4]; // d/dx Re, d/dx Im, d/dy Re, d/dy Im
      for(int comp = 0; comp < 2; ++comp)
      {
        const double da = x[2 * e1 + comp] - x[2 * e0 + comp], db = x[2 * e2 + comp] - x[2 * e0 + comp];
        // [ax ay; bx by] grad = [da; db]
        g[comp] = (by * da - ay * db) / det;
        g[2 + comp] = (ax * db - bx * da) / det;
      }
      for(std::size_t e : fe[f])
      {
        const int k = m_free_of_edge[e];
        if(k < 0 || owner[k] < 0) continue;
        float* z = &cs.zv[owner[k]][stride * pos[k]];
        for(int q = 0; q < 4; ++q) z[q] += float(g[q]);
      }
    }
    // windows (and the local phase mode), normalisation
    for(std::size_t i = 0; i < ns; ++i)
    {
      double nrm[3] = { 0., 0., 0. };
      for(std::size_t p = 0; p < cs.ze[i].size(); ++p)
      {
        const std::size_t e = m_free_edges[std::size_t(cs.ze[i][p])];
        const double dx = mid[2 * e] - cx[i], dy = mid[2 * e + 1] - cy[i];
        const double q = std::isinf(r2[i]) ? 0. : (dx * dx + dy * dy) / r2[i];
        const float phi = float((1. - q) * (1. - q));
        float* z = &cs.zv[i][stride * p];
        for(int t = 0; t < 4; ++t) z[t] *= phi;
        if(nm == 3) { z[4] = -phi * float(x[2 * e + 1]); z[5] = phi * float(x[2 * e]); }
        for(int md = 0; md < nm; ++md) nrm[md] += double(z[2 * md]) * z[2 * md] + double(z[2 * md + 1]) * z[2 * md + 1];
      }
      float sc[3];
      for(int md = 0; md < nm; ++md)
      {
        if(!(nrm[md] > 0.)) { cs.clear(); return; } // a degenerate window (no gradient): no coarse space this step
        sc[md] = float(1. / std::sqrt(nrm[md]));
      }
      for(std::size_t p = 0; p < cs.ze[i].size(); ++p)
        for(int t = 0; t < stride; ++t) cs.zv[i][stride * p + t] *= sc[t / 2];
    }
    std::vector<int>().swap(pos);
    // H z on the rows that meet the window (owner reused as a stamp)
    const Sp_matrix& K = m_K;
    const int* outer = K.outerIndexPtr();
    const int* inner = K.innerIndexPtr();
    const double* val = K.valuePtr();
    std::fill(owner.begin(), owner.end(), -1);
    work.setZero(2 * nf);
    cs.he.assign(ns, std::vector<int>());
    cs.hv.assign(ns, std::vector<float>());
    for(std::size_t i = 0; i < ns; ++i)
    {
      std::vector<int>& rows = cs.he[i];
      for(int k : cs.ze[i])
        for(int t = outer[k]; t < outer[k + 1]; ++t)
          if(owner[inner[t]] != int(i)) { owner[inner[t]] = int(i); rows.push_back(inner[t]); }
      std::sort(rows.begin(), rows.end());
      cs.hv[i].assign(stride * rows.size(), 0.f);
      for(int mode = 0; mode < nm; ++mode)
      {
        for(std::size_t p = 0; p < cs.ze[i].size(); ++p)
        {
          work[2 * cs.ze[i][p]] = cs.zv[i][stride * p + 2 * mode];
          work[2 * cs.ze[i][p] + 1] = cs.zv[i][stride * p + 2 * mode + 1];
        }
        for(std::size_t p = 0; p < rows.size(); ++p)
        {
          const int l = rows[p];
          double re = 0., im = 0.;
          for(int t = outer[l]; t < outer[l + 1]; ++t) { re += val[t] * work[2 * inner[t]]; im += val[t] * work[2 * inner[t] + 1]; }
          const std::size_t e = m_free_edges[std::size_t(l)];
          const double a = x[2 * e], b = x[2 * e + 1];
          const double s = a * a + b * b - 1., ab = 2. * a * b;
          re += c[l] * ((s + 2. * a * a) * work[2 * l] + ab * work[2 * l + 1]);
          im += c[l] * (ab * work[2 * l] + (s + 2. * b * b) * work[2 * l + 1]);
          cs.hv[i][stride * p + 2 * mode] = float(re);
          cs.hv[i][stride * p + 2 * mode + 1] = float(im);
        }
        for(int k : cs.ze[i]) { work[2 * k] = 0.; work[2 * k + 1] = 0.; }
      }
    }
    // E = Z^T (H Z), symmetrised; pseudo-inverse on the positive eigenspace
    const int m = cs.size();
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(m, m);
    for(std::size_t i = 0; i < ns; ++i)
      for(int mode = 0; mode < nm; ++mode)
      {
        for(std::size_t p = 0; p < cs.ze[i].size(); ++p)
        {
          work[2 * cs.ze[i][p]] = cs.zv[i][stride * p + 2 * mode];
          work[2 * cs.ze[i][p] + 1] = cs.zv[i][stride * p + 2 * mode + 1];
        }
        for(std::size_t j = 0; j < ns; ++j)
        {
          double sum[3] = { 0., 0., 0. };
          for(std::size_t p = 0; p < cs.he[j].size(); ++p)
          {
            const double vr = work[2 * cs.he[j][p]], vi = work[2 * cs.he[j][p] + 1];
            for(int md = 0; md < nm; ++md) sum[md] += vr * cs.hv[j][stride * p + 2 * md] + vi * cs.hv[j][stride * p + 2 * md + 1];
          }
          for(int md = 0; md < nm; ++md) E(int(nm * i) + mode, int(nm * j) + md) = sum[md];
        }
        for(int k : cs.ze[i]) { work[2 * k] = 0.; work[2 * k + 1] = 0.; }
      }
    E = 0.5 * (E + E.transpose()).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(E);
    const Eigen::VectorXd& lam = es.eigenvalues();
    const double top = lam.cwiseAbs().maxCoeff();
    m_last_coarse_min_eig = top > 0. ? lam[0] / top : 0.;
    // a direction of negative curvature in the coarse space: the cores are still forming (e.g. just after eps
    // was lowered), not drifting; the one-level preconditioner (and Steihaug's test) handles that step
    if(!(lam[0] > 0.)) { cs.clear(); return; }
    Eigen::VectorXd inv(m);
    for(int i = 0; i < m; ++i) inv[i] = lam[i] > 1e-10 * top ? 1. / lam[i] : 0.;
    cs.Einv = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
  }

  // y = Z^T v (or (H Z)^T v with the he/hv lists): nm values per singularity (x mode, y mode (, phase))
  static void coarse_restrict(const std::vector<std::vector<int> >& idx, const std::vector<std::vector<float> >& vals, int nm,
                              const Vector& v, Eigen::VectorXd& y)
  {
    y.setZero(Eigen::Index(nm * idx.size()));
    for(std::size_t j = 0; j < idx.size(); ++j)
    {
      double sum[3] = { 0., 0., 0. };
      const float* z = vals[j].data();
      for(std::size_t p = 0; p < idx[j].size(); ++p, z += 2 * nm)
      {
        const double vr = v[2 * idx[j][p]], vi = v[2 * idx[j][p] + 1];
        for(int md = 0; md < nm; ++md) sum[md] += vr * z[2 * md] + vi * z[2 * md + 1];
      }
      for(int md = 0; md < nm; ++md) y[Eigen::Index(nm * j + md)] = sum[md];
    }
  }

  // v += sign * Z y
  static void coarse_prolong_add(const std::vector<std::vector<int> >& idx, const std::vector<std::vector<float> >& vals, int nm,
                                 const Eigen::VectorXd& y, double sign, Vector& v)
  {
    for(std::size_t j = 0; j < idx.size(); ++j)
    {
      double a[3] = { 0., 0., 0. };
      for(int md = 0; md < nm; ++md) a[md] = sign * y[Eigen::Index(nm * j + md)];
      const float* z = vals[j].data();
      for(std::size_t p = 0; p < idx[j].size(); ++p, z += 2 * nm)
      {
        double re = 0., im = 0.;
        for(int md = 0; md < nm; ++md) { re += a[md] * z[2 * md]; im += a[md] * z[2 * md + 1]; }
        v[2 * idx[j][p]] += re;
        v[2 * idx[j][p] + 1] += im;
      }
    }
  }

  // Planar truncated Newton. On a planar mesh the Hessian is H = K (x) I_2 + D, K the real CR
  // Laplacian of the free edges (+ the weak penalty) shared by both components and D the potential's
  // 2x2 blocks, (m/eps^2) [(|w|^2 - 1) I + 2 w w^T]: in the frame of w_e (radial, tangential) D_e is
  // diag(3|w|^2 - 1, |w|^2 - 1) m/eps^2, i.e. about (2, 0) m/eps^2 away from the cores. Conjugate
  // gradients on H d = -g are preconditioned by rotating each edge's residual into that frame and
  // solving its radial part with K + 2 m/eps^2 and its tangential part with K: two real n x n
  // factorisations per value of eps, none per Newton step (the 2n x 2n Hessian is never formed).
  // When eps is about the mesh size, 2 m/eps^2 is a sizeable part of the diagonal of K + 2 m/eps^2
  // and symmetric Gauss-Seidel sweeps replace its factorisation on large meshes (Gl_planar_options::radial_sweeps):
  // measured on the 100k-triangle disk and plate, about as many CG iterations, each cheaper.
  // Steihaug truncation: CG stops at the forcing tolerance, on negative curvature (returning the
  // last iterate, or the preconditioned gradient at the first iteration) or after
  // max_cg_iterations; every such d is a descent direction, and Armijo backtracking on E follows.
  // Returns false when the preconditioner cannot be factorised or a step fails (the general path
  // then continues from x); true when converged or out of iterations.
  // Coarse correction (Gl_planar_options::coarse_correction, with set_planar_geometry()): the late steps'
  // CG crawled on the singularities' nearly free translations (and on the disk a rotation of all four),
  // which the one-level preconditioner M overestimates in the cores (there the potential's Hessian is about
  // -m/eps^2, M's shifts are positive). Each step builds Z from the singularities found in the iterate
  // (build_coarse_space()) and CG uses the balancing preconditioner P = Q + (I - Q H) M^-1 (I - H Q),
  // Q = Z E^-1 Z^T: CG iterations of the final solve, e071 ellipse 210 -> 103, 100k disk 1284 -> ~750,
  // 100k plate 408 -> ~200, the same minimisers.
  bool newton_planar(Vector& x, double& E, Vector& g, double g0, int max_iterations, double tolerance,
                     bool verbose, Gl_report& rep) const
  {
    typedef std::chrono::steady_clock Clock;
    const Gl_planar_options& o = m_planar_options;
    const Eigen::Index nf = Eigen::Index(m_free_edges.size());
    const Sp_matrix& K = m_K;
    Vector c(nf);
    for(Eigen::Index k = 0; k < nf; ++k) c[k] = m_mass[m_free_edges[std::size_t(k)]] * m_inv_eps2;
    // when the amplitude block K + radial_shift m/eps^2 is swept instead of factorised: its
    // diagonal shift and the inverse of its diagonal (the sweeps read K itself: no copy)
    Vector rad_shift, rad_inv_diag, zr; // zr: the amplitude part of a preconditioned residual
    bool sweep_radial = false;
    Compact_cholesky& radial = m_scalar_a;
    Compact_cholesky& tangential = m_scalar_b;
    {
      const auto tf = Clock::now();
      Sp_matrix S = K;
      for(Eigen::Index k = 0; k < nf; ++k) S.coeffRef(int(k), int(k)) += o.radial_shift * c[k];
      // the amplitude block is diagonally dominant enough when its shift is a sizeable part of its
      // diagonal (eps about the mesh size): then a few Gauss-Seidel sweeps replace its factorisation
      double shift_sum = 0., diag_sum = 0.;
      for(Eigen::Index k = 0; k < nf; ++k) { shift_sum += o.radial_shift * c[k]; diag_sum += S.coeff(int(k), int(k)); }
      sweep_radial = o.radial_sweeps > 0 && std::size_t(nf) >= o.radial_sweep_min_unknowns &&
                     shift_sum >= o.radial_sweep_min_shift_ratio * diag_sum;
      bool ok = true;
      if(sweep_radial)
      {
        rad_shift = o.radial_shift * c;
        rad_inv_diag.resize(nf);
        for(Eigen::Index k = 0; k < nf; ++k) rad_inv_diag[k] = 1. / S.coeff(int(k), int(k));
        radial.release(); // it held the smoothing's factor, not needed any more
      }
      else
      {
        ok = radial.factorize(S);
        rep.factorizations += 1;
      }
      if(verbose)
        std::cerr << "[cross field] amplitude preconditioner: shift / diagonal = " << shift_sum / diag_sum << ", "
                  << (sweep_radial ? "Gauss-Seidel sweeps" : "factorisation") << "\n";
      if(ok)
      {
        for(Eigen::Index k = 0; k < nf; ++k) S.coeffRef(int(k), int(k)) += (o.tangential_shift - o.radial_shift) * c[k];
        ok = tangential.factorize(S);
      }
      rep.factorizations += 1;
      rep.factor_seconds += std::chrono::duration<double>(Clock::now() - tf).count();
      if(!ok) return false;
    }
    Vector ua(nf), ub(nf), vr(nf), vi(nf);
    // out = H v (H at the current x)
    auto hessian_times = [&](const Vector& v, Vector& out) {
      symmetric_times_interleaved(K, v, out);
      for(Eigen::Index k = 0; k < nf; ++k)
      {
        const std::size_t e = m_free_edges[std::size_t(k)];
        const double a = x[2 * e], b = x[2 * e + 1];
        const double s = a * a + b * b - 1., ab = 2. * a * b;
        out[2 * k] += c[k] * ((s + 2. * a * a) * v[2 * k] + ab * v[2 * k + 1]);
        out[2 * k + 1] += c[k] * (ab * v[2 * k] + (s + 2. * b * b) * v[2 * k + 1]);
      }
    };
    auto precondition_base = [&](const Vector& r, Vector& z) {
      for(Eigen::Index k = 0; k < nf; ++k)
      {
        vr[k] = ua[k] * r[2 * k] + ub[k] * r[2 * k + 1];
        vi[k] = -ub[k] * r[2 * k] + ua[k] * r[2 * k + 1];
      }
      Vector yt;
      if(sweep_radial)
      {
        symmetric_gauss_seidel(K, rad_shift, rad_inv_diag, vr, o.radial_sweeps, zr);
        yt = tangential.solve(vi);
      }
      else // both blocks in one pass over their common pattern
        Compact_cholesky::solve_pair(radial, vr, zr, tangential, vi, yt);
      z.resize(2 * nf);
      for(Eigen::Index k = 0; k < nf; ++k)
      {
        z[2 * k] = ua[k] * zr[k] - ub[k] * yt[k];
        z[2 * k + 1] = ub[k] * zr[k] + ua[k] * yt[k];
      }
    };
    // two-level (balancing) preconditioner with the coarse space Q = Z E^-1 Z^T:
    // P = Q + (I - Q H) M^-1 (I - H Q), symmetric positive (semi-)definite like M^-1
    Coarse_space cs;
    Eigen::VectorXd cy, cu, ct;
    Vector cr;
    auto precondition = [&](const Vector& r, Vector& z) {
      if(cs.size() == 0) { precondition_base(r, z); return; }
      coarse_restrict(cs.ze, cs.zv, cs.modes, r, ct);
      cy = cs.Einv * ct;
      cr = r;
      coarse_prolong_add(cs.he, cs.hv, cs.modes, cy, -1., cr);
      precondition_base(cr, z);
      coarse_restrict(cs.he, cs.hv, cs.modes, z, ct);
      cu = cs.Einv * ct;
      coarse_prolong_add(cs.ze, cs.zv, cs.modes, cy - cu, 1., z);
    };
    Vector d, r, z, p, Hp, xt;
    bool convex_regime = false;
    while(rep.iterations < max_iterations)
    {
      const double gn = g.norm();
      if(gn <= tolerance * g0) return true;
      for(Eigen::Index k = 0; k < nf; ++k)
      {
        const std::size_t e = m_free_edges[std::size_t(k)];
        // |w| = O(1): no overflow for std::hypot to guard against, and sqrt is several times cheaper
        const double a = x[2 * e], b = x[2 * e + 1], n = std::sqrt(a * a + b * b);
        if(n > 1e-8) { ua[k] = a / n; ub[k] = b / n; }
        else { ua[k] = 1.; ub[k] = 0.; }
      }
      const auto tc = Clock::now();
      // the coarse space only once the iteration has reached the convex regime (from the first step whose CG did not
      // stop on negative curvature on): while the cores are still forming, the translation modes are not the slow
      // ones and the two-level steps were poor (10k disk: a step of 1/16 right after negative curvature). It stays
      // on through damped steps (the drift's crawl): switched off after each, the 100k disk took 1061 CG iterations
      // instead of 744
      if(convex_regime) build_coarse_space(x, c, cs, Hp);
      else cs.clear();
      const double eta = forcing_term(o.max_forcing, gn, g0, tolerance);
      d = Vector::Zero(2 * nf);
      r = -g;
      precondition(r, z);
      p = z;
      double rz = r.dot(z);
      int k = 0;
      const char* cg_stop = "iteration limit"; // why CG stopped, for the log
      bool negative_curvature = false;
      while(k < o.max_cg_iterations)
      {
        hessian_times(p, Hp);
        const double pHp = p.dot(Hp);
        if(!(pHp > 0.))
        {
          if(k == 0) d = z;
          cg_stop = "negative curvature";
          negative_curvature = true;
          break;
        }
        const double al = rz / pHp;
        d += al * p;
        r -= al * Hp;
        ++k;
        if(r.norm() <= eta * gn) { cg_stop = "forcing tolerance"; break; }
        precondition(r, z);
        const double rz_new = r.dot(z);
        p = z + (rz_new / rz) * p;
        rz = rz_new;
      }
      rep.cg_iterations += k;
      rep.cg_seconds += std::chrono::duration<double>(Clock::now() - tc).count();
      const double slope = g.dot(d);
      if(!(std::isfinite(slope) && slope < 0.)) return false;
      const auto tl = Clock::now();
      double t = 1., Et = E;
      bool accepted = false;
      for(int ls = 0; ls < 40; ++ls)
      {
        xt = x;
        add_free(xt, d, t);
        Et = energy(xt);
        if(Et <= E + 1e-4 * t * slope) { accepted = true; break; }
        // Near the rounding floor of E (the predicted decrease -slope below ~1e-10 |E|; at relative
        // residuals about 1e-8 it is ~1e-13 |E|, below the rounding error of the sum over all
        // edges) E(x + t d) - E(x) is computed term by term from the step itself instead, which
        // keeps its relative accuracy: the Armijo test then still means something.
        if(-slope <= 1e-10 * std::abs(E))
        {
          const double dE = energy_change(x, xt);
          if(dE <= 1e-4 * t * slope) { Et = E + dE; accepted = true; break; }
        }
        t *= 0.5;
      }
      rep.line_search_seconds += std::chrono::duration<double>(Clock::now() - tl).count();
      if(!accepted || !(Et <= E)) return false;
      convex_regime = convex_regime || !negative_curvature;
      x.swap(xt);
      E = Et;
      g = gradient(x);
      ++rep.iterations;
      ++rep.inexact_steps;
      rep.history.push_back(E);
      if(verbose)
        std::cerr << "[cross field] planar Newton " << rep.iterations << ": E = " << E << ", |g|/|g0| = "
                  << g.norm() / g0 << ", step " << t << ", CG " << k << " (" << cg_stop << ", eta " << eta << ")"
                  << ", coarse " << cs.size() << " (min eig " << (cs.size() ? m_last_coarse_min_eig : 0.) << ")\n";
    }
    return true;
  }

  // z = M^-1 r: `sweeps` steps of symmetric Gauss-Seidel (a forward then a backward sweep) on
  // (S + diag(shift)) z = r from z = 0, S symmetric with both triangles stored (compressed) and
  // inv_diag = 1/(S_ii + shift_i). For a fixed number of sweeps this is a fixed symmetric positive
  // definite linear operator, so it can serve as (part of) a CG preconditioner. Each update is
  // z_i += (r_i - ((S + diag(shift)) z)_i) / (S_ii + shift_i).
  static void symmetric_gauss_seidel(const Sp_matrix& S, const Vector& shift, const Vector& inv_diag, const Vector& r,
                                     int sweeps, Vector& z)
  {
    const Eigen::Index n = S.cols();
    const int* outer = S.outerIndexPtr();
    const int* inner = S.innerIndexPtr();
    const double* val = S.valuePtr();
    z.setZero(n);
    auto relax = [&](Eigen::Index i) {
      double acc = r[i] - shift[i] * z[i];
      for(int p = outer[i]; p < outer[i + 1]; ++p) acc -= val[p] * z[inner[p]];
      z[i] += acc * inv_diag[i];
    };
    for(int s = 0; s < sweeps; ++s)
    {
      for(Eigen::Index i = 0; i < n; ++i) relax(i);
      for(Eigen::Index i = n - 1; i >= 0; --i) relax(i);
    }
  }

  // the scalar block of A_ff (+ weak penalty): the operator of each component on planar meshes
  Sp_matrix scalar_free_block() const
  {
    std::vector<Sp_triplet> t;
    const int w = m_scalar_A ? 1 : 2; // the scalar block: every entry of K, or the even ones of A
    t.reserve(m_A.nonZeros() / w + m_free_edges.size());
    for(int col = 0; col < m_A.outerSize(); col += w)
    {
      const int fc = m_free_of_edge[col / w];
      if(fc < 0) continue;
      for(Sp_matrix::InnerIterator itr(m_A, col); itr; ++itr)
      {
        if(itr.row() % w != 0) continue;
        const int fr = m_free_of_edge[itr.row() / w];
        if(fr >= 0) t.emplace_back(fr, fc, itr.value());
      }
    }
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
      t.emplace_back(int(k), int(k), m_penalty[m_free_edges[k]]);
    Sp_matrix S(int(m_free_edges.size()), int(m_free_edges.size()));
    S.setFromTriplets(t.begin(), t.end());
    return S;
  }

  // conjugate gradients on H d = -g, preconditioned by a factorisation of a nearby Hessian;
  // false on negative curvature or when |H d + g| <= eta |g| is not reached in maxit iterations
  static bool preconditioned_cg(const Sp_matrix& H, const Sparse_spd_solver& P, const Vector& g, Vector& d,
                                double eta, int maxit, int& iterations)
  {
    iterations = 0;
    d = Vector::Zero(g.size());
    Vector r = -g;
    const double stop = eta * r.norm();
    Vector z = P.solve(r);
    Vector p = z;
    double rz = r.dot(z);
    for(int k = 0; k < maxit; ++k)
    {
      const Vector Hp = H * p;
      const double pHp = p.dot(Hp);
      if(!(pHp > 0.)) return false;
      const double a = rz / pHp;
      d += a * p;
      r -= a * Hp;
      ++iterations;
      if(r.norm() <= stop) return true;
      z = P.solve(r);
      const double rz_new = r.dot(z);
      p = z + (rz_new / rz) * p;
      rz = rz_new;
    }
    return false;
  }

  // A x in the interleaved real form (all edges); only before keep_only_free_block()
  Vector apply_A(const Vector& x) const
  {
    if(!m_scalar_A) return m_A * x;
    const Eigen::Index n = Eigen::Index(m_n);
    Eigen::Map<const Vector, 0, Eigen::InnerStride<2> > re(x.data(), n), im(x.data() + 1, n);
    const Vector yr = m_A * Vector(re), yi = m_A * Vector(im);
    Vector y(2 * n);
    for(Eigen::Index k = 0; k < n; ++k) { y[2 * k] = yr[k]; y[2 * k + 1] = yi[k]; }
    return y;
  }

  // the free values of x (interleaved, 2 per free edge)
  Vector free_part(const Vector& x) const
  {
    Vector xf(2 * m_free_edges.size());
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
    {
      xf[2 * k] = x[2 * m_free_edges[k]];
      xf[2 * k + 1] = x[2 * m_free_edges[k] + 1];
    }
    return xf;
  }

  // Planar meshes: the fixed values x_c never change (they are the targets), so A enters the
  // energy only through A_ff (= m_K - P), the constant vector A_fc x_c and the constant
  // x_c^T A_cc x_c / 2: these replace A, which is freed (the field's peak memory held A and m_K,
  // 9 MB each at 100k triangles).
  void keep_only_free_block()
  {
    Vector xc = Vector::Zero(2 * m_n);
    for(std::size_t e = 0; e < m_n; ++e)
      if(m_fixed[e]) { xc[2 * e] = m_target[e].real(); xc[2 * e + 1] = m_target[e].imag(); }
    const Vector Axc = apply_A(xc);
    m_fixed_energy = 0.5 * xc.dot(Axc);
    m_coupling = free_part(Axc);
    Sp_matrix().swap(m_A);
    m_free_block_only = true;
  }

  // rows of the free edges of A x (interleaved, 2 per free edge)
  Vector free_rows_of_A_times(const Vector& x) const
  {
    if(!m_free_block_only) return free_part(apply_A(x));
    Vector y = free_block_times(free_part(x));
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
    {
      const double p = m_penalty[m_free_edges[k]];
      y[2 * k] += m_coupling[2 * k] - p * x[2 * m_free_edges[k]];
      y[2 * k + 1] += m_coupling[2 * k + 1] - p * x[2 * m_free_edges[k] + 1];
    }
    return y;
  }

  // (A x_c)_f for the fixed values of x (interleaved, 2 per free edge)
  Vector fixed_columns_of_A_times(const Vector& x) const
  {
    if(m_free_block_only) return m_coupling;
    Vector xc = x;
    for(std::size_t e : m_free_edges) { xc[2 * e] = 0.; xc[2 * e + 1] = 0.; }
    return free_part(apply_A(xc));
  }

  // x^T A x / 2
  double quadratic_energy(const Vector& x) const
  {
    if(!m_free_block_only) return 0.5 * x.dot(apply_A(x));
    // x_f^T A_ff x_f / 2 + x_f^T A_fc x_c + x_c^T A_cc x_c / 2
    const Vector xf = free_part(x);
    const Vector Ax = free_rows_of_A_times(x); // A_ff x_f + A_fc x_c
    return 0.5 * xf.dot(Ax) + 0.5 * xf.dot(m_coupling) + m_fixed_energy;
  }

  // m_K applied to both components of an interleaved free vector
  Vector free_block_times(const Vector& xf) const
  {
    Vector y;
    symmetric_times_interleaved(m_K, xf, y);
    return y;
  }

  // y = S v on both components of an interleaved v (2 values per row of S), S symmetric with both triangles
  // stored (compressed column-major): row k of S is its column k, so each value of y is a sum over one column,
  // both components in the same pass, instead of the column-major product's scattered updates. Each sum adds the
  // products in the same (increasing) order as S * v does, so the result is the same to the bit.
  static void symmetric_times_interleaved(const Sp_matrix& S, const Vector& v, Vector& y)
  {
    const Eigen::Index n = S.cols();
    const int* outer = S.outerIndexPtr();
    const int* inner = S.innerIndexPtr();
    const double* val = S.valuePtr();
    y.resize(2 * n);
    for(Eigen::Index k = 0; k < n; ++k)
    {
      double re = 0., im = 0.;
      for(int p = outer[k]; p < outer[k + 1]; ++p)
      {
        const int j = inner[p];
        re += val[p] * v[2 * j];
        im += val[p] * v[2 * j + 1];
      }
      y[2 * k] = re;
      y[2 * k + 1] = im;
    }
  }

  // a complex-linear matrix of the general path (the connection Laplacian's free block plus real shifts): factorised
  // as the complex matrix (factor_complex()) unless Gl_general_options::complex_start is off (tests compare both)
  bool factor_complex_linear(Interleaved_spd_solver& solver, const Sp_matrix& Q) const
  {
    if(m_general_options.complex_start) return solver.factor_complex(Q);
    return solver.factor(Q, false);
  }

  // the first non-zero shift (general path)
  static double mu_first() { return 1e-3; }
  // A restricted to the free variables
  Sp_matrix free_block_of_A() const
  {
    std::vector<Sp_triplet> t;
    if(m_free_block_only)
    { // m_K - P on both components
      t.reserve(2 * m_K.nonZeros());
      for(int c = 0; c < m_K.outerSize(); ++c)
        for(Sp_matrix::InnerIterator itr(m_K, c); itr; ++itr)
        {
          const double v = itr.value() - (itr.row() == c ? m_penalty[m_free_edges[std::size_t(c)]] : 0.);
          t.emplace_back(2 * int(itr.row()), 2 * c, v);
          t.emplace_back(2 * int(itr.row()) + 1, 2 * c + 1, v);
        }
    }
    else if(m_scalar_A)
    {
      t.reserve(2 * m_A.nonZeros());
      for(int c = 0; c < m_A.outerSize(); ++c)
      {
        const int fc = m_free_of_edge[c];
        if(fc < 0) continue;
        for(Sp_matrix::InnerIterator itr(m_A, c); itr; ++itr)
        {
          const int fr = m_free_of_edge[itr.row()];
          if(fr < 0) continue;
          t.emplace_back(2 * fr, 2 * fc, itr.value());
          t.emplace_back(2 * fr + 1, 2 * fc + 1, itr.value());
        }
      }
    }
    else
    for(int c = 0; c < m_A.outerSize(); ++c)
    {
      const int fc = m_free_of_edge[c / 2];
      if(fc < 0) continue;
      for(Sp_matrix::InnerIterator itr(m_A, c); itr; ++itr)
      {
        const int fr = m_free_of_edge[itr.row() / 2];
        if(fr < 0) continue;
        t.emplace_back(2 * fr + itr.row() % 2, 2 * fc + c % 2, itr.value());
      }
    }
    Sp_matrix Q(int(2 * m_free_edges.size()), int(2 * m_free_edges.size()));
    Q.setFromTriplets(t.begin(), t.end());
    return Q;
  }

  void add_penalty_to_diagonal(Sp_matrix& Q, double scale) const
  {
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
    {
      const double p = m_penalty[m_free_edges[k]];
      if(p > 0.)
      {
        Q.coeffRef(int(2 * k), int(2 * k)) += scale * p;
        Q.coeffRef(int(2 * k + 1), int(2 * k + 1)) += scale * p;
      }
    }
  }

  // make sure the 2x2 diagonal blocks exist in the pattern (the potential's Hessian lives there)
  void ensure_diagonal_blocks(Sp_matrix& H) const
  {
    std::vector<Sp_triplet> t;
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
      for(int i = 0; i < 2; ++i)
        for(int j = 0; j < 2; ++j)
          t.emplace_back(int(2 * k + i), int(2 * k + j), 0.);
    Sp_matrix Z(H.rows(), H.cols());
    Z.setFromTriplets(t.begin(), t.end());
    H += Z; // the sum keeps the union of both patterns, explicit zeros included
    H.makeCompressed();
  }

  static int find_slot(const Sp_matrix& H, int r, int c)
  {
    const int* inner = H.innerIndexPtr();
    const int b = H.outerIndexPtr()[c], e = H.outerIndexPtr()[c + 1];
    const int* p = std::lower_bound(inner + b, inner + e, r);
    CGAL_assertion(p != inner + e && *p == r);
    return int(p - inner);
  }

  std::vector<std::array<int, 4> > block_slots(const Sp_matrix& H) const
  {
    std::vector<std::array<int, 4> > s(m_free_edges.size());
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
    {
      const int i = int(2 * k);
      s[k] = { find_slot(H, i, i), find_slot(H, i + 1, i), find_slot(H, i, i + 1), find_slot(H, i + 1, i + 1) };
    }
    return s;
  }

  // H = A_ff + P + (m/eps^2) [(|w|^2 - 1 + mu) I + 2 w w^T]; mu >= 1 makes the potential block
  // positive semi-definite (|w|^2 - 1 >= -1).
  void set_hessian(Sp_matrix& H, const std::vector<double>& base, const std::vector<std::array<int, 4> >& slots,
                   const Vector& x, double mu) const
  {
    double* v = H.valuePtr();
    std::copy(base.begin(), base.end(), v);
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
    {
      const std::size_t e = m_free_edges[k];
      const double a = x[2 * e], b = x[2 * e + 1];
      const double c = m_mass[e] * m_inv_eps2;
      const double s = a * a + b * b - 1. + mu;
      v[slots[k][0]] += c * (s + 2. * a * a);
      v[slots[k][1]] += c * (2. * a * b);
      v[slots[k][2]] += c * (2. * a * b);
      v[slots[k][3]] += c * (s + 2. * b * b);
    }
  }

  void scatter(const Vector& xf, Vector& x) const
  {
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
    {
      x[2 * m_free_edges[k]] = xf[2 * k];
      x[2 * m_free_edges[k] + 1] = xf[2 * k + 1];
    }
  }

  void add_free(Vector& x, const Vector& d, double t) const
  {
    for(std::size_t k = 0; k < m_free_edges.size(); ++k)
    {
      x[2 * m_free_edges[k]] += t * d[2 * k];
      x[2 * m_free_edges[k] + 1] += t * d[2 * k + 1];
    }
  }

  void normalize(Vector& x) const
  {
    double mx = 0.;
    for(std::size_t e = 0; e < m_n; ++e)
      mx = (std::max)(mx, std::sqrt(x[2 * e] * x[2 * e] + x[2 * e + 1] * x[2 * e + 1]));
    for(std::size_t e = 0; e < m_n; ++e)
    {
      if(m_fixed[e]) continue;
      const double r = std::sqrt(x[2 * e] * x[2 * e] + x[2 * e + 1] * x[2 * e + 1]);
      if(r > 1e-12 * mx)
      {
        x[2 * e] /= r;
        x[2 * e + 1] /= r;
      }
    }
  }

  Sp_matrix m_A; // empty once m_free_block_only
  const std::vector<double>& m_mass;
  const std::vector<char>& m_fixed;
  const std::vector<double>& m_penalty;
  const std::vector<std::complex<double> >& m_target;
  double m_inv_eps2;
  std::size_t m_n;
  bool m_real; // A has no coupling between Re and Im (planar meshes)
  bool m_scalar_A; // m_A is the n x n operator of each component
  Gl_planar_options m_planar_options;
  Gl_general_options m_general_options;
  // general path: the Hessian's pattern (A_ff + P + the 2x2 diagonal blocks), its values without
  // the potential, the positions of the diagonal blocks and the analysed solver, built on first use
  mutable Sp_matrix m_hessian;
  mutable std::vector<double> m_hessian_base;
  mutable std::vector<std::array<int, 4> > m_hessian_slots;
  mutable Sparse_spd_solver m_hessian_solver;
  Sp_matrix m_K; // planar: scalar block of A_ff + P (n_free x n_free)
  // planar: m_A is freed, the energy uses m_K, (A x_c)_f and x_c^T A_cc x_c / 2 (see keep_only_free_block())
  bool m_free_block_only = false;
  Vector m_coupling;
  double m_fixed_energy = 0.;
  // planar: n x n factors sharing one symbolic analysis (pattern of m_K), refactorised for the
  // start, the MBO smoothing and the two preconditioner blocks
  Cholesky_pattern m_pattern;
  mutable Compact_cholesky m_scalar_a{m_pattern}, m_scalar_b{m_pattern};
  std::vector<int> m_free_of_edge;
  std::vector<std::size_t> m_free_edges;
  // planar geometry of the coarse correction (set_planar_geometry())
  const std::vector<std::array<std::size_t, 3> >* m_face_edges = nullptr;
  const std::vector<double>* m_midpoints = nullptr;
  mutable double m_last_coarse_min_eig = 0.;
};

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_GINZBURG_LANDAU_H
