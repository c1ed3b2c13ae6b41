#!/usr/bin/env bash
# Builds the engine's two WebAssembly modules (crates/rill-wasm) into
# web/public, where Vite serves and bundles them from. Never committed: every
# build and test command runs this first.
#   rill.wasm     single-threaded (stable Rust)
#   rill-mt.wasm  threaded: shared memory and atomics, the engine's loops on
#                 a pool of Web Workers (feature `threads`; a pinned nightly,
#                 since std must be rebuilt with atomics: -Z build-std)
# RILL_WASM_THREADS=0 skips the threaded module (the app then runs on one
# thread and says so).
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
mkdir -p web/public
# SIMD128 for these builds only (every browser the app supports has it; the
# native builds keep their own flags). No debug info: the release profile
# keeps it for native profiling, but it would triple the download.
RUSTFLAGS="-C target-feature=+simd128" \
CARGO_PROFILE_RELEASE_DEBUG=false \
  cargo build --release --target wasm32-unknown-unknown -p rill-wasm
cp target/wasm32-unknown-unknown/release/rill_wasm.wasm web/public/rill.wasm
echo "web/public/rill.wasm: $(wc -c < web/public/rill.wasm) bytes"

if [ "${RILL_WASM_THREADS:-1}" = "0" ]; then
  rm -f web/public/rill-mt.wasm
  echo "web/public/rill-mt.wasm: skipped (RILL_WASM_THREADS=0)"
  exit 0
fi
# The nightly is pinned: -Z build-std and the flags below are unstable.
nightly=nightly-2026-11-11
if ! command -v rustup >/dev/null 2>&1; then
  echo "rustup not found: the threaded module needs $nightly with rust-src (or RILL_WASM_THREADS=0)" >&2
  exit 1
fi
if ! rustup run "$nightly" rustc --version >/dev/null 2>&1 \
  || ! rustup component list --toolchain "$nightly" --installed | grep -q '^rust-src' \
  || ! rustup target list --toolchain "$nightly" --installed | grep -qx wasm32-unknown-unknown; then
  echo "== installing $nightly with rust-src for the threaded module (about 20 s)"
  rustup toolchain install "$nightly" --profile minimal --component rust-src --target wasm32-unknown-unknown
fi
# Shared, imported memory of 32 MiB to 4 GiB (packages/rill/src/threads.ts
# MEMORY_PAGES), and the globals each pool thread sets for itself: its stack
# pointer and its thread-local block. Its own target directory: std rebuilt
# with atomics must not mix with the stable build's.
link="--shared-memory --import-memory --initial-memory=33554432 --max-memory=4294967296"
link+=" --export=__stack_pointer --export=__wasm_init_tls --export=__tls_size --export=__tls_align --export=__tls_base"
flags="-C target-feature=+simd128,+atomics,+bulk-memory,+mutable-globals"
for a in $link; do flags+=" -C link-arg=$a"; done
RUSTFLAGS="$flags" \
CARGO_PROFILE_RELEASE_DEBUG=false \
CARGO_TARGET_DIR=target/wasm-threads \
  cargo "+$nightly" build --release --target wasm32-unknown-unknown -p rill-wasm \
    --features threads -Z build-std=std,panic_abort
cp target/wasm-threads/wasm32-unknown-unknown/release/rill_wasm.wasm web/public/rill-mt.wasm
echo "web/public/rill-mt.wasm: $(wc -c < web/public/rill-mt.wasm) bytes"
