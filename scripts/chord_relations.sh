#!/usr/bin/env bash
# Diagnoses "subdivision: no positive integer solution" on a surface: builds scripts/chord_relations.cpp (once,
# into build/chord_relations; a few minutes) and prints the chords, the T-junction relations between them and the
# chords forced to 0. Exit status 1 when some chord is forced to 0 (the decomposition, not the subdivision, fails).
#   bash scripts/chord_relations.sh SURFACE.off
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
bin=$here/build/chord_relations
if [ ! -x "$bin" ] || [ "$here/scripts/chord_relations.cpp" -nt "$bin" ]; then
  mkdir -p "$here/build"
  cholmod=()
  if [ -f /usr/include/suitesparse/cholmod.h ]; then cholmod=(-DCGAL_CFQM_USE_CHOLMOD -I/usr/include/suitesparse -lcholmod); fi
  nice g++ -std=c++17 -O2 -DNDEBUG -I"$here/include" -I/usr/include/eigen3 "$here/scripts/chord_relations.cpp" \
    -o "$bin" "${cholmod[@]}" -lgmp -lmpfr
fi
"$bin" "$1"
