#!/usr/bin/env bash
# Workload W1 (../shared/bench/workload.md): ambra beside the numpy and GNU Octave baselines, in
# one run, each on one core (taskset -c 0, single-threaded BLAS), then a cross-check that ambra's
# real-axis cuts equal numpy's. Needs a release build (scripts/test.sh or cmake --preset release)
# and Debian's python3-numpy, python3-scipy and octave:
#   apt-get install python3-numpy python3-scipy octave
# Usage: bench/w1_compare.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$repo/build/release}"
shared="${AMBRA_SHARED_DIR:-$repo/../shared}/bench"
bench="$build/bench/generalized_nyquist_bench"
for need in "$bench" "$shared/bench_numpy.py" "$shared/bench_octave.m"; do
  [[ -e "$need" ]] || { echo "w1_compare: missing $need" >&2; exit 2; }
done
/usr/bin/python3 -c "import numpy, scipy" 2>/dev/null ||
  { echo "w1_compare: needs Debian's python3-numpy and python3-scipy" >&2; exit 2; }
command -v octave-cli >/dev/null || { echo "w1_compare: needs Debian's octave" >&2; exit 2; }
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
one_core=(taskset -c 0)

echo "== machine: $(getconf _NPROCESSORS_ONLN) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== ambra (Google Benchmark, median of 5)"
"${one_core[@]}" "$bench" --benchmark_repetitions=5 --benchmark_min_time=1 \
  --benchmark_report_aggregates_only=true 2>&1 | grep -E "median|^Benchmark|^---"
echo "== numpy baseline"
(cd "$shared" && "${one_core[@]}" /usr/bin/python3 bench_numpy.py 5)
echo "== GNU Octave baseline"
(cd "$shared" && "${one_core[@]}" octave-cli -q bench_octave.m 2>&1 | grep "octave W1")

echo "== cross-check: ambra's real-axis cuts against numpy's"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$bench" --w1-json="$tmp/ambra.json"
AMBRA_W1="$tmp/ambra.json" W1_DIR="$shared" /usr/bin/python3 - <<'PY'
import json, math, os, sys
sys.path.insert(0, os.environ["W1_DIR"])
import bench_numpy
ambra = json.load(open(os.environ["AMBRA_W1"]))
worst, both, only = 0.0, 0, 0
for (lo, hi), sweep in zip(bench_numpy.work(), ambra):
    for f, cut in enumerate(sweep["real_axis"]):
        # numpy keeps the negative crossings: lo = the leftmost, hi = the rightmost negative one.
        mine = None
        if cut is not None and cut["lower"] < 0:
            mine = (cut["lower"], cut["upper"] if cut["upper"] < 0 else cut["lower"])
        theirs = None if math.isnan(lo[f]) else (lo[f], hi[f])
        if (mine is None) != (theirs is None):
            only += 1
            continue
        if mine is not None:
            both += 1
            scale = max(abs(mine[0]), 1e-300)
            worst = max(worst, abs(mine[0] - theirs[0]) / scale, abs(mine[1] - theirs[1]) / scale)
print(f"{both} frequencies with a negative-axis cut in both, {only} in only one; "
      f"largest difference {worst:.2e} relative to the cut")
PY
