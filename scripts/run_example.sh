#!/usr/bin/env bash
# The README's first command: installs what is missing, builds cfqm, and runs the main job (an all-quad
# mesh) on the plate with four holes shipped in examples/Cross_field_quad_meshing/data, writing a mesh
# file, an SVG picture and the JSON report into ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_dependencies.sh
bash scripts/build.sh --target cfqm
mkdir -p out
input=examples/Cross_field_quad_meshing/data/plate4holes.poly
./build/bin/cfqm mesh "$input" -o out/plate4holes.msh --svg out/plate4holes.svg --report out/plate4holes.json
echo
echo "Wrote $(pwd)/out/plate4holes.msh (the quad mesh, one Gmsh entity per block: gmsh out/plate4holes.msh),"
echo "      $(pwd)/out/plate4holes.svg (a picture: open it in a web browser),"
echo "      $(pwd)/out/plate4holes.json (the run's report). For ParaView, write .vtk: -o out/plate4holes.vtk"
