#!/usr/bin/env bash
# Regenerates the book's participating-media figures (book/src/figures/media-*): the photon
# mapper's convergence toward Mitsuba 3's volpath reference in the hazy Cornell box as photons
# grow, and the two media scenes rendered. Needs only a release build.
set -euo pipefail
cd "$(dirname "$0")/.."
fig=book/src/figures
photon() { cargo run --release --quiet -- "$@"; }

# Convergence: 128², 16 spp, 100 000 to 1 600 000 photons, against volpath at 16384 spp.
photon sweep scenes/smoke-cornell.xml -D res=128 --reference tests/data/refs/smoke-cornell.exr \
    -o "$fig/media-convergence.csv" --table "$fig/media-convergence.md" \
    --photons 100000,400000,1600000 --spp 16 | grep '^convergence' > "$fig/media-convergence.txt" || true

# The scenes, and the haze's own light apart (single scattering is in `direct`).
photon render scenes/smoke-cornell.xml -o "$fig/media-smoke.png" 2> /dev/null
photon render scenes/smoke-cornell.xml --component indirect -o "$fig/media-smoke-indirect.png" 2> /dev/null
photon render scenes/volume-caustic.xml -o "$fig/media-volume-caustic.png" 2> /dev/null
photon render scenes/volume-caustic.xml --component caustic -o "$fig/media-volume-caustic-caustic.png" 2> /dev/null
