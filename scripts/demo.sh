#!/usr/bin/env bash
# Runs the demo: installs what is missing, builds the browser app, and serves the page on
# http://127.0.0.1:8080 (WebGPU needs localhost or HTTPS), gzip-compressed (web/serve.py).
# A second start with nothing changed serves within seconds (web/build.sh keeps web/pkg).
# Ctrl-C stops it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
web/build.sh
port="${PORT:-8080}"
echo
echo "gabor-lab is served on http://127.0.0.1:$port/index.html"
echo "  (try http://127.0.0.1:$port/index.html?kernel=isotropic&a=0.03)"
exec python3 web/serve.py "$port"
