#!/usr/bin/env bash
# Remakes the README's screenshots (docs/images/) from the quick start's reports in headless
# Chromium. Usage: scripts/quickstart.sh && scripts/screenshots.sh
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/quickstart
shoot() {  # report.html page png
  chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --virtual-time-budget=10000 --window-size=1280,1400 --screenshot="$3" \
    "file://$PWD/$1#$2" 2>/dev/null
}
mkdir -p docs/images
shoot "$out/compressor-report/report.html" nyquist docs/images/compressor-nyquist.png
shoot "$out/compressor-report/report.html" verdict docs/images/compressor-verdict.png
shoot "$out/mbc500-report/report.html" verdict docs/images/mbc500-limits.png
shoot "$out/mbc500-report/report.html" rolloff docs/images/mbc500-rolloff.png
ls -l docs/images
