#!/usr/bin/env bash
# Builds the engine's WebAssembly module (crates/rill-wasm) and copies it to
# web/public/rill.wasm, where Vite serves and bundles it from. Never
# committed: every build and test command runs this first.
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! command -v cargo >/dev/null 2>&1; then
  echo "cargo not found: install Rust (https://rustup.rs) and run again" >&2
  exit 1
fi
if command -v rustup >/dev/null 2>&1 \
  && ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi
# SIMD128 for this build only (every browser the app supports has it; the
# native builds keep their own flags). No debug info: the release profile
# keeps it for native profiling, but it would triple the download.
RUSTFLAGS="-C target-feature=+simd128" \
CARGO_PROFILE_RELEASE_DEBUG=false \
  cargo build --release --target wasm32-unknown-unknown -p rill-wasm
mkdir -p web/public
cp target/wasm32-unknown-unknown/release/rill_wasm.wasm web/public/rill.wasm
echo "web/public/rill.wasm: $(wc -c < web/public/rill.wasm) bytes"
