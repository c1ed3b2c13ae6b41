#!/usr/bin/env bash
# Sets up what the tests need and runs all of them: formatting, lints, unit,
# validation and determinism tests.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v cargo >/dev/null 2>&1; then
  echo "cargo not found: install Rust (https://rustup.rs) and run again" >&2
  exit 1
fi
if command -v rustup >/dev/null 2>&1; then
  rustup component add rustfmt clippy >/dev/null 2>&1 || true
fi
cargo fmt --all --check
cargo clippy --workspace --all-targets --release -- -D warnings
# The validation tests run whole simulations: optimised build.
cargo test --workspace --release
