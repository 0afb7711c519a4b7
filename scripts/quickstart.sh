#!/usr/bin/env bash
# The README's first command: set up, build, and run ambra's main job on the bundled examples:
# the nominal analysis of the compressor of paper 000 (poles and Nyquist at standstill and top
# speed, Campbell sweep, generalized Nyquist diagram with certified margins, characteristic
# loci, sensitivity and ISO zone, the bearings' magnetic circuit and the hammer test in the time
# domain), a compressor rotor given by its geometry (finite elements, reduced), the
# achievable-robustness limits of the MBC500 bearing (paper
# 003) and the LTI analyses of the example loops; then the HTML design-review reports of both
# machines (`ambra report`, with the comparison of robustness methods). Prints the summaries and
# verdicts and writes everything (HTML, JSON, SVG figures, CSV) to out/quickstart/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release >&2
out=out/quickstart
mkdir -p "$out"
ambra=build/release/bin/ambra

compressor=examples/lantto-compressor.toml
for rpm in 0 50000; do
  echo "=== ambra poles $compressor --speed $rpm ==="
  "$ambra" poles "$compressor" --speed "$rpm" --out "$out/compressor-poles-${rpm}rpm"
  echo
done
echo "=== ambra campbell $compressor ==="
"$ambra" campbell "$compressor" --out "$out/compressor-campbell" | head -n 6
echo
echo "=== ambra nyquist $compressor --speed 0 --speed 50000 --structured ==="
"$ambra" nyquist "$compressor" --speed 0 --speed 50000 --structured --out "$out/compressor-nyquist"
echo
for command in loci sensitivity; do
  echo "=== ambra $command $compressor ==="
  "$ambra" "$command" "$compressor" --out "$out/compressor-$command"
  echo
done

echo "=== ambra magnetics $compressor ==="
"$ambra" magnetics "$compressor" --out "$out/compressor-magnetics"
echo
echo "=== ambra simulate $compressor (hammer test, gains 0.5-2.4) ==="
"$ambra" simulate "$compressor" --out "$out/compressor-hammer"
echo

# A rotor described by its geometry (issue 20): the finite-element rotor reduced to its modes,
# then the same machine analyses.
beam=examples/beam-compressor.toml
echo "=== ambra rotor $beam --campbell ==="
"$ambra" rotor "$beam" --campbell --out "$out/beam-compressor-rotor"
echo
echo "=== ambra poles $beam --speed 50000 ==="
"$ambra" poles "$beam" --speed 50000 --out "$out/beam-compressor-poles-50000rpm"
echo
echo "=== ambra campbell $beam ==="
"$ambra" campbell "$beam" --out "$out/beam-compressor-campbell" | head -n 6
echo

echo "=== ambra limits examples/mbc500.toml --wc 1000 --rho 0.5 --k 2 ==="
"$ambra" limits examples/mbc500.toml --wc 1000 --rho 0.5 --k 2 --out "$out/mbc500-limits"
echo
for example in examples/lti/*.toml; do
  name=$(basename "$example" .toml)
  echo "=== ambra lti $example ==="
  "$ambra" lti "$example" --out "$out/$name"
  echo
done

# The main job: the design-review reports of both papers' machines (the compressor's includes
# the comparison of robustness methods at standstill and top speed, about half a minute).
echo "=== ambra report $compressor ==="
"$ambra" report "$compressor" --out "$out/compressor-report"
echo
# The rotor by geometry's report: the machine pages and the rotor page (mode shapes, the Campbell
# diagram on the touchdown bearings, the truncation and non-collocation verdicts).
echo "=== ambra report $beam ==="
"$ambra" report "$beam" --out "$out/beam-compressor-report"
echo
echo "=== ambra report examples/mbc500.toml --wc 1000 --rho 0.5 --k 2 ==="
"$ambra" report examples/mbc500.toml --wc 1000 --rho 0.5 --k 2 --out "$out/mbc500-report"
echo
echo "Summaries, JSON, SVG figures and CSV data of every analysis: $out/"
echo "Open the reports: $out/compressor-report/report.html, $out/beam-compressor-report/report.html and $out/mbc500-report/report.html"
