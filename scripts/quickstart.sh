#!/usr/bin/env bash
# The README's first command: set up, build, and run ambra's main job on the bundled examples:
# the achievable-robustness limits of the MBC500 bearing (paper 003) and the LTI analyses of the
# example loops. Prints the summaries and writes reports (JSON, SVG figures, CSV) to out/quickstart/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release >&2
out=out/quickstart
mkdir -p "$out"
ambra=build/release/bin/ambra

echo "=== ambra limits examples/mbc500.toml --wc 1000 --rho 0.5 --k 2 ==="
"$ambra" limits examples/mbc500.toml --wc 1000 --rho 0.5 --k 2 --out "$out/mbc500-limits"
echo
for example in examples/lti/*.toml; do
  name=$(basename "$example" .toml)
  echo "=== ambra lti $example ==="
  "$ambra" lti "$example" --out "$out/$name"
  echo
done
echo "Reports written to $out/ (summary.txt, *.json, figures as SVG, data as CSV)" >&2
