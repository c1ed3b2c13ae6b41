#!/usr/bin/env bash
# Builds everything (engine, its WebAssembly module, the web app) and serves
# the Liquid Pour Simulator on localhost, printing the URL. Ctrl-C stops it.
#   ./run.sh                    the browser app (PORT=8080 ./run.sh for another port)
#   ./run.sh --headless [ARGS]  the Martin & Moyce dam break headless instead,
#                               with the default solver (DFSPH), writing
#                               results.csv (ARGS go to `rill run`, e.g.
#                               --solver wcsph)
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v cargo >/dev/null 2>&1; then
  echo "cargo not found: install Rust (https://rustup.rs) and run again" >&2
  exit 1
fi

if [ "${1:-}" = "--headless" ]; then
  shift
  echo "== run.sh: building the runner (Rust, optimised; a few minutes the first time)"
  cargo build --release -p rill-cli
  # The scene file names WCSPH (its validation test's method); the default
  # solver of scene files and of the README is DFSPH.
  solver=(--solver dfsph)
  for a in "$@"; do [ "$a" = "--solver" ] && solver=(); done
  echo "== run.sh: the dam break (scenes/dam-break.json${solver[*]:+, ${solver[*]}})"
  ./target/release/rill run scenes/dam-break.json --out results.csv "${solver[@]}" "$@"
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
  echo "== run.sh: installing the web app's packages (npm ci, about a minute)"
  npm ci
fi
echo "== run.sh: building the engine to WebAssembly and the app (about a minute)"
npm run build
port="${PORT:-4173}"
echo
echo "Liquid Pour Simulator: http://127.0.0.1:${port}/   (Ctrl-C to stop)"
echo
exec npx vite preview --host 127.0.0.1 --port "$port" --strictPort
