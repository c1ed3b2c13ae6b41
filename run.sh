#!/usr/bin/env bash
# Builds rill and runs the Martin & Moyce dam break headless; writes results.csv.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v cargo >/dev/null 2>&1; then
  echo "cargo not found: install Rust (https://rustup.rs) and run again" >&2
  exit 1
fi
cargo build --release -p rill-cli
./target/release/rill run scenes/dam-break.json --out results.csv "$@"
echo "time series in results.csv (columns: $(head -1 results.csv))"
