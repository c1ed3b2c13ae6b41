#!/usr/bin/env bash
# Sets up what the tests need and runs all of them: formatting, lints, unit,
# validation and determinism tests of the engine; then the web app's type
# check, lint, unit tests and end-to-end tests in headless Chromium.
set -euo pipefail
cd "$(dirname "$0")"
# What each step is doing, as it starts (the whole run takes about half an
# hour on a 2-core machine: README).
step() { echo; echo "== test.sh: $* ($(date +%H:%M:%S))"; }
if ! command -v cargo >/dev/null 2>&1; then
  echo "cargo not found: install Rust (https://rustup.rs) and run again" >&2
  exit 1
fi
if command -v rustup >/dev/null 2>&1; then
  rustup component add rustfmt clippy >/dev/null 2>&1 || true
fi
step "formatting (cargo fmt)"
cargo fmt --all --check
# The engine's modules import only those below them (docs/architecture.md).
step "the engine's layers"
python3 .ci/layers.py crates/rill/src
step "lints (clippy, optimised build: the longest compile)"
cargo clippy --workspace --all-targets --release -- -D warnings
# The threaded WebAssembly module's pool code (feature `threads`), natively.
cargo clippy -p rill-wasm --features threads --all-targets --release -- -D warnings
# The library crates' API documentation builds without a warning (broken or
# private links). The CLI is left out: its binary is also called `rill`, and
# cargo writes both into target/doc/rill (cargo issue 6313).
step "API docs"
RUSTDOCFLAGS="-D warnings" cargo doc -p rill -p rill-scene -p rill-wasm --no-deps
# The validation tests run whole simulations: optimised build.
step "Rust tests: unit, validation (whole simulations), determinism"
cargo test --workspace --release

# Web app (web/): needs Node.js 20.19+, the wasm32-unknown-unknown target
# (web/scripts/build-wasm.sh adds it through rustup) and Debian's chromium.
if ! command -v npm >/dev/null 2>&1; then
  echo "npm not found: install Node.js 20.19 or newer (with npm) and run again" >&2
  exit 1
fi
if [ ! -x "${CHROMIUM_PATH:-/usr/bin/chromium}" ]; then
  echo "chromium not found at ${CHROMIUM_PATH:-/usr/bin/chromium}: apt-get install -y chromium (or set CHROMIUM_PATH)" >&2
  exit 1
fi
cd web
step "web app: npm ci"
npm ci
step "web app: tsc, eslint, build, unit tests, browser tests"
npm test
step "all tests passed"
