#!/usr/bin/env bash
# Regenerates the book's speed-against-error figures (book/src/figures/sweep-*) in one go:
# Mitsuba 3's path tracer timed on the same scene, then `photon sweep` with its own path tracer,
# the CSV, the Markdown table and the log-log plot. Needs a release build and `pip install
# mitsuba` (Debian's libllvm19 for llvm_ad_rgb; DRJIT_LIBLLVM_PATH is set if it is found).
set -euo pipefail
cd "$(dirname "$0")/.."
scene=scenes/cornell-glass.xml
ref=tests/data/refs/cornell-glass.exr
fig=book/src/figures
[ -f /usr/lib/x86_64-linux-gnu/libLLVM-19.so ] && export DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so
python3 tools/mitsuba_sweep.py "$scene" "$ref" "$fig/sweep-mitsuba-cornell-glass.csv" 16,32,64,128,256,512
cargo run --release --quiet -- sweep "$scene" --reference "$ref" \
    -o "$fig/sweep-cornell-glass.csv" --table "$fig/sweep-cornell-glass.md" \
    --plot "$fig/sweep-cornell-glass.svg" --path-tracer-spp 16,64,256 \
    --compare-csv "$fig/sweep-mitsuba-cornell-glass.csv" \
    --compare-label "Mitsuba 3 path tracer (llvm_ad_rgb)"
# Convergence: the error of the photon-mapped Cornell box against its Mitsuba reference as the
# photon count grows (64 spp, so the eye pass's own noise stays small), with the fitted slope.
cargo run --release --quiet -- sweep scenes/cornell-box.xml --reference tests/data/refs/cornell-box.exr \
    -o "$fig/convergence-cornell-box.csv" --table "$fig/convergence-cornell-box.md" \
    --photons 25000,50000,100000,200000,400000,800000,1600000 --spp 64 \
    | grep '^convergence:' > "$fig/convergence-cornell-box.txt"
