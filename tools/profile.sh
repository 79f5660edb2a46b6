#!/usr/bin/env bash
# Where a render's time goes, by instruction counts that repeat exactly on a noisy shared
# machine: callgrind over one fixed small render on one thread, then the functions with the
# most instructions (inclusive of nothing: each function's own).
#
# usage: tools/profile.sh [PHOTON_BINARY] [OUT_DIR]
#   PHOTON_BINARY  default target/profiling/photon (cargo build --profile profiling), whose
#                  line tables name inlined code; target/release/photon works too
#   OUT_DIR        default /tmp/photon-profile: callgrind.out and profile.txt
# Needs valgrind (apt-get install valgrind). One render takes about 40 s under callgrind.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/profiling/photon}
out=${2:-/tmp/photon-profile}
mkdir -p "$out"
# The render bench's scene and settings, scaled down: cornell-glass, 128², 4 spp,
# 50 000 + 12 500 photons (the bench's 200 000 + 50 000 at a quarter of its pixels).
valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.out" \
    "$bin" render scenes/cornell-glass.xml --size 128x128 --spp 4 \
    --photons 50000 --caustic-photons 12500 --threads 1 -o "$out/render.png" 2>&1 |
    grep -E 'refs|cornell-glass:' || true
callgrind_annotate "$out/callgrind.out" 2>/dev/null |
    sed -n '/file:function/,$p' | head -40 | tee "$out/profile.txt"
