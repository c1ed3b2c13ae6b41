#!/usr/bin/env bash
# Builds everything (engine, its WebAssembly module, the web app) and serves
# the Liquid Pour Simulator on localhost, printing the URL. Ctrl-C stops it.
#   ./run.sh                    the browser app (PORT=8080 ./run.sh for another port)
#   ./run.sh --headless [ARGS]  the Martin & Moyce dam break headless instead,
#                               writing results.csv (ARGS go to `rill run`)
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v cargo >/dev/null 2>&1; then
  echo "cargo not found: install Rust (https://rustup.rs) and run again" >&2
  exit 1
fi

if [ "${1:-}" = "--headless" ]; then
  shift
  cargo build --release -p rill-cli
  ./target/release/rill run scenes/dam-break.json --out results.csv "$@"
  echo "time series in results.csv (columns: $(head -1 results.csv))"
  exit 0
fi

if ! command -v npm >/dev/null 2>&1; then
  echo "npm not found: install Node.js 20.19 or newer (with npm) and run again" >&2
  exit 1
fi
cd web
# Install the pinned packages when they are missing or the lock file changed.
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci
fi
npm run build
port="${PORT:-4173}"
echo
echo "Liquid Pour Simulator: http://127.0.0.1:${port}/   (Ctrl-C to stop)"
echo
exec npx vite preview --host 127.0.0.1 --port "$port" --strictPort
