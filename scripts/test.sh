#!/usr/bin/env bash
# The README's second command: set up, build and run the whole test suite: the optimized build,
# then the same tests under AddressSanitizer + UndefinedBehaviorSanitizer.
# Usage: scripts/test.sh [--no-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=1
for arg in "$@"; do
  case "$arg" in
    --no-sanitize) sanitize=0 ;;
    *) echo "usage: scripts/test.sh [--no-sanitize]" >&2; exit 2 ;;
  esac
done
jobs=$(nproc)
scripts/build.sh release
ctest --preset release -j "$jobs"
if [ "$sanitize" -eq 1 ]; then
  scripts/build.sh sanitize
  ctest --preset sanitize -j "$jobs"
fi
