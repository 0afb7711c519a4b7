#!/usr/bin/env bash
# The README's first command: set up, build, and run ambra's main job on the bundled examples,
# printing the summary and writing the report files to out/quickstart/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release >&2
out=out/quickstart
mkdir -p "$out"
ambra=build/release/bin/ambra
for example in examples/lti/*.toml; do
  name=$(basename "$example" .toml)
  echo "=== ambra lti $example ==="
  "$ambra" lti "$example" --out "$out/$name"
  echo
done
echo "Report files written to $out/" >&2
