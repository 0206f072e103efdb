#!/usr/bin/env bash
# Runs `cfqm blocks` on the team's public and bench surfaces and prints one line per input: singularities,
# separatrices (traced, kept, limit cycles), blocks, validity, invalid blocks (not four-sided disks) and time. Not a
# test (some inputs are slow or invalid).
#   bash scripts/blocks_public_surfaces.sh [CFQM] [SHARED_DIR]
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
cfqm=${1:-$here/build/bin/cfqm}
shared=${2:-$here/../shared}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
inputs=()
for f in "$shared"/data/bench/surfaces/*/small.off; do inputs+=("$f"); done
for f in "$shared"/data/public/surfaces/*/*; do case "$f" in *.off|*.obj|*.ply|*.stl) inputs+=("$f");; esac; done
printf '%-60s %6s %5s %5s %4s %6s %6s %-7s %7s %8s  %s\n' input faces sing trace kept lc blocks valid invalid seconds message
for f in "${inputs[@]}"; do
  name=${f#"$shared"/data/}
  start=$(date +%s.%N)
  timeout "${CFQM_TIMEOUT:-600}" "$cfqm" blocks "$f" -o "$out/x.vtk" --report "$out/r.json" --allow-invalid-blocks --quiet \
    >"$out/log" 2>&1
  status=$?
  secs=$(echo "$(date +%s.%N) - $start" | bc)
  python3 - "$out/r.json" "$name" "$status" "$secs" "$out/log" <<'PY'
import json, sys
f, name, status, secs, log = sys.argv[1:6]
try:
    r = json.load(open(f))
except Exception:
    r = {}
if 'blocks' not in r:
    msg = (r.get('error', {}).get('message') or open(log).read().strip().splitlines()[-1:] or ['exit ' + status])
    msg = msg if isinstance(msg, str) else msg[0]
    print('%-60s %6s %5s %5s %4s %6s %6s %-7s %7s %8.1f  %s' % (name, r.get('input', {}).get('triangles', '-'), '-', '-', '-', '-', '-', 'error', '-', float(secs), msg[:120]))
    sys.exit(0)
s, b = r['separatrices'], r['blocks']
print('%-60s %6d %5d %5d %4d %6d %6d %-7s %7d %8.1f' % (name, r['input']['triangles'], len(r['singularities']), s['traced'], s['kept'],
      s['limit_cycles'], b['count'], b['valid'], b['count'] - b['four_sided'], float(secs)))
PY
  rm -f "$out/r.json"
done
