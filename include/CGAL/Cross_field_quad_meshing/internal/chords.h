// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_CHORDS_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_CHORDS_H

// The chords of a block decomposition and the T-junction relations between them: why the opposite-side equations
// of compute_subdivision() may have no positive solution whatever the edge length.
//
// A chord is a class of curves that every solution gives the same count: a block whose two opposite sides are
// single curves makes them equal (union-find). A block side made of several curves (a T-junction on it) gives a
// relation instead: the sum of the chords on one side equals the sum on the other. If following the relations
// brings a chord back to itself plus more chords (K1 = K17 + K5, K17 = K18 + K11, K10 = K18 + K11, K10 = K1 + K2:
// K1 = K1 + K2 + K5), those extra chords are 0 in every solution of { relations, counts >= 0 }: the decomposition
// itself forces it (a strip of blocks that comes back around a handle narrower than it left), and no edge length
// or rounding can help. Which chords can be positive is decided exactly: linear programs over the rationals
// (CGAL's solver with Gmpzf), each maximising the chords not yet known to be positive.

#include <CGAL/QP_models.h>
#include <CGAL/QP_functions.h>
#include <CGAL/Gmpzf.h>

#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

struct Chord_relation
{
  std::size_t block = 0;             // the block whose side pair (pair, pair + 2) gives it
  int pair = 0;
  std::vector<int> a, b;             // chords of the curves of side `pair` and of side `pair + 2`
  std::vector<std::size_t> t_junctions; // the block's T-junction nodes
};

struct Chord_analysis
{
  std::vector<int> chord_of_curve;         // curve -> chord
  std::vector<std::size_t> chord_curves;   // chord -> number of curves
  std::vector<Chord_relation> relations;
  std::vector<char> forced_zero;           // chord -> 0 in every non-negative solution
  std::size_t forced_zero_curves = 0;      // curves of the forced-zero chords
  bool consistent() const { return forced_zero_curves == 0; }
  // a relation involves a forced-zero chord
  bool forcing(const Chord_relation& r) const
  {
    for(int k : r.a) if(forced_zero[std::size_t(k)]) return true;
    for(int k : r.b) if(forced_zero[std::size_t(k)]) return true;
    return false;
  }
};

// `BD` is a Block_decomposition whose blocks are all valid (four sides).
template <class BD>
Chord_analysis analyze_chords(const BD& bd)
{
  Chord_analysis A;
  const std::size_t nc = bd.curves.size();
  std::vector<std::size_t> parent(nc);
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  auto find = [&](std::size_t x) { while(parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  struct Raw { std::size_t block; int pair; std::vector<std::size_t> a, b; };
  std::vector<Raw> raw;
  for(std::size_t i = 0; i < bd.blocks.size(); ++i)
  {
    const auto& s = bd.blocks[i].sides;
    for(int p = 0; p < 2; ++p)
    {
      if(s[p].empty() || s[p + 2].empty()) continue;
      if(s[p].size() == 1 && s[p + 2].size() == 1) { parent[find(s[p][0].curve)] = find(s[p + 2][0].curve); continue; }
      Raw r{ i, p, {}, {} };
      for(const auto& sc : s[p]) r.a.push_back(sc.curve);
      for(const auto& sc : s[p + 2]) r.b.push_back(sc.curve);
      raw.push_back(r);
    }
  }
  std::map<std::size_t, int> number; // union-find root -> chord
  A.chord_of_curve.assign(nc, -1);
  for(std::size_t c = 0; c < nc; ++c)
  {
    const auto it = number.emplace(find(c), int(number.size())).first;
    A.chord_of_curve[c] = it->second;
    if(std::size_t(it->second) >= A.chord_curves.size()) A.chord_curves.push_back(0);
    ++A.chord_curves[std::size_t(it->second)];
  }
  const std::size_t nk = A.chord_curves.size();
  for(const Raw& r : raw)
  {
    Chord_relation cr;
    cr.block = r.block; cr.pair = r.pair; cr.t_junctions = bd.blocks[r.block].t_junctions;
    for(std::size_t c : r.a) cr.a.push_back(A.chord_of_curve[c]);
    for(std::size_t c : r.b) cr.b.push_back(A.chord_of_curve[c]);
    A.relations.push_back(cr);
  }
  A.forced_zero.assign(nk, 0);
  if(A.relations.empty()) return A;

  // chords that can be positive: maximise the sum of the others over { relations, 0 <= x <= 1 } until no LP finds
  // a new one (a vertex of the polytope need not have the largest support, hence the repetition)
  typedef CGAL::Quadratic_program<long> Program;
  std::set<std::size_t> positive;
  for(bool grew = true; grew;)
  {
    grew = false;
    Program lp(CGAL::EQUAL, true, 0, true, 1);
    for(std::size_t i = 0; i < A.relations.size(); ++i)
    {
      std::map<int, long> row;
      for(int k : A.relations[i].a) row[k] += 1;
      for(int k : A.relations[i].b) row[k] -= 1;
      for(const auto& t : row) lp.set_a(t.first, int(i), t.second);
      lp.set_b(int(i), 0);
    }
    for(std::size_t k = 0; k < nk; ++k) lp.set_c(int(k), positive.count(k) ? 0 : -1);
    const auto sol = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
    std::size_t k = 0;
    for(auto it = sol.variable_values_begin(); it != sol.variable_values_end() && k < nk; ++it, ++k)
      if(CGAL::to_double(*it) > 0. && positive.insert(k).second) grew = true;
  }
  for(std::size_t k = 0; k < nk; ++k)
    if(!positive.count(k)) { A.forced_zero[k] = 1; A.forced_zero_curves += A.chord_curves[k]; }
  return A;
}

// "K1 + K2 = K5" for a relation
inline std::string relation_text(const Chord_relation& r)
{
  std::string s;
  for(std::size_t k = 0; k < r.a.size(); ++k) s += (k ? " + K" : "K") + std::to_string(r.a[k]);
  s += " =";
  for(std::size_t k = 0; k < r.b.size(); ++k) s += (k ? " + K" : " K") + std::to_string(r.b[k]);
  return s;
}

// Why curve c gets no segment, in words: its chord, the chords forced to 0, and the T-junction relations that force
// them, each with its block and the separatrices ending at its T-junctions (the stems). Empty if c's chord is not
// forced to 0 (then the failure is the integer search's, not the decomposition's).
template <class BD>
std::string forced_zero_explanation(const BD& bd, const Chord_analysis& A, std::size_t c)
{
  if(c >= A.chord_of_curve.size() || !A.forced_zero[std::size_t(A.chord_of_curve[c])]) return std::string();
  std::string s = "curve " + std::to_string(c) + " is in chord K" + std::to_string(A.chord_of_curve[c]) +
                  " (curves that opposite single-curve block sides make equal), and the decomposition forces it to 0 segments"
                  " in every solution: chords";
  for(std::size_t k = 0; k < A.forced_zero.size(); ++k) if(A.forced_zero[k]) s += " K" + std::to_string(k);
  s += " (" + std::to_string(A.forced_zero_curves) + " of " + std::to_string(bd.curves.size()) +
       " curves) are 0 in every solution of the T-junction relations";
  std::vector<std::vector<std::size_t> > at(bd.nodes.size());
  for(std::size_t d = 0; d < bd.curves.size(); ++d) { at[bd.curves[d].source].push_back(d); at[bd.curves[d].target].push_back(d); }
  const char* sep = ": ";
  for(const Chord_relation& r : A.relations)
  {
    if(!A.forcing(r)) continue;
    s += sep; sep = "; ";
    s += relation_text(r) + " (block " + std::to_string(r.block);
    std::set<std::size_t> side;
    for(const auto& sd : bd.blocks[r.block].sides) for(const auto& sc : sd) side.insert(sc.curve);
    for(std::size_t t : r.t_junctions)
      for(std::size_t d : at[t])
        if(!side.count(d) && bd.curves[d].separatrix >= 0)
          s += ", T-junction at node " + std::to_string(t) + ": end of separatrix " + std::to_string(bd.curves[d].separatrix);
    s += ")";
  }
  return s + "; following them brings a chord back to itself plus these chords (a strip of blocks closing onto itself"
             " narrower), so no edge length can help: the T-junctions (cut limit cycles, non-disk cuts) must change";
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_CHORDS_H
