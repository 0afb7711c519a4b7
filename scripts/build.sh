#!/usr/bin/env bash
# Configures and builds one preset (default: release). Usage: scripts/build.sh [preset]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
"$(dirname "$0")/setup.sh"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
