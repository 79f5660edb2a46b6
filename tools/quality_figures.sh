#!/usr/bin/env bash
# Regenerates the book's image-quality figures (book/src/figures/quality-*) in one go: the corner
# fix measured on a mask of the corner pixels, final gathering, the caustic map, progressive
# photon mapping and the automatic radius, each a `photon sweep` against a Mitsuba reference,
# and the corner fix's before/after images. Needs only a release build.
set -euo pipefail
cd "$(dirname "$0")/.."
fig=book/src/figures
photon() { cargo run --release --quiet -- "$@"; }

# The corner fix: every filter, corner-fix and boundary-correction combination, and the disc.
photon sweep scenes/corner.xml --reference tests/data/refs/corner.exr \
    -o "$fig/quality-corner.csv" --table "$fig/quality-corner.md" --corner-mask 0.3 \
    --photons 200000 --k 200 --spp 16 --filter none,cone,gaussian \
    --normal-exclusion off,0.9 --gather sphere,disc --boundary-correction off,on > /dev/null
for v in "none off off" "none 0.9 off" "none 0.9 on"; do
    set -- $v
    photon render scenes/corner.xml --component indirect --filter "$1" --normal-exclusion "$2" \
        --boundary-correction "$3" -o "$fig/quality-corner-$1-$2-$3.png" 2> /dev/null
done

# Final gathering on the Cornell box: the global map's blotches against the gather's cost.
photon sweep scenes/cornell-box.xml --reference tests/data/refs/cornell-box.exr \
    -o "$fig/quality-final-gather.csv" --table "$fig/quality-final-gather.md" \
    --plot "$fig/quality-final-gather.svg" --photons 100000,400000 --spp 4,16 \
    --final-gather 0,16,64 > /dev/null
photon render scenes/cornell-box.xml --component indirect -o "$fig/quality-fg-off.png" 2> /dev/null
photon render scenes/cornell-box.xml --component indirect --final-gather 64 \
    -o "$fig/quality-fg-64.png" 2> /dev/null

# The caustic map on cornell-glass: none, not aimed, aimed.
photon sweep scenes/cornell-glass.xml --reference tests/data/refs/cornell-glass.exr \
    -o "$fig/quality-caustic.csv" --table "$fig/quality-caustic.md" \
    --plot "$fig/quality-caustic.svg" --photons 100000,400000 --spp 4,16 \
    --caustic-photons 0,100000 --aim-caustics on,off --caustic-mask 0.05 > /dev/null

# Progressive photon mapping on cornell-glass, beside ordinary photon mapping.
photon sweep scenes/cornell-glass.xml --reference tests/data/refs/cornell-glass.exr \
    -o "$fig/quality-sppm.csv" --table "$fig/quality-sppm.md" --plot "$fig/quality-sppm.svg" \
    --photons 100000,400000 --spp 1,4,16 --sppm 128 | grep '^SPPM convergence' \
    > "$fig/quality-sppm.txt"

# The automatic radius against fixed ones on the Cornell box.
photon sweep scenes/cornell-box.xml --reference tests/data/refs/cornell-box.exr \
    -o "$fig/quality-radius.csv" --table "$fig/quality-radius.md" --photons 400000 --spp 16 \
    --radius 0.05,0.1,0.15,0.25,0.4,auto > /dev/null
