#!/usr/bin/env bash
# The README's first command: installs what is missing, builds cfqm, and runs the main job on the
# plate with four holes shipped in examples/Cross_field_quad_meshing/data, writing a mesh file and
# an SVG picture into ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_dependencies.sh
mkdir -p build
bash scripts/build.sh --target cfqm
mkdir -p out
input=examples/Cross_field_quad_meshing/data/plate4holes.poly
# The deepest stage that exists today is the block decomposition; switch to `mesh` when it lands.
stage=blocks
./build/bin/cfqm "$stage" "$input" -o out/plate4holes.vtk --svg out/plate4holes.svg --report out/plate4holes.json
echo
echo "Wrote $(pwd)/out/plate4holes.vtk (open in ParaView or Gmsh),"
echo "      $(pwd)/out/plate4holes.svg (open in a web browser),"
echo "      $(pwd)/out/plate4holes.json (the run's report)."
