#!/usr/bin/env bash
# Regenerates the book's image-quality figures (book/src/figures/quality-*) in one go: the corner
# fix measured on a mask of the corner pixels, final gathering, the caustic map, progressive
# photon mapping and the automatic radius, each a `photon sweep` against a Mitsuba reference,
# and the corner fix's before/after images. Needs only a release build.
set -euo pipefail
cd "$(dirname "$0")/.."
fig=book/src/figures
photon() { cargo run --release --quiet -- "$@"; }

# The corner fix on scenes/corner.xml at k = 200 (the scene's own: the map's noise dominates) and
# k = 800 (the corner bias dominates): every filter, corner-fix and boundary-correction
# combination; then the disc gather, the normal threshold, and the Cornell box.
corner() { photon sweep "$1" --reference "$2" -o "$fig/$3.csv" --table "$fig/$3.md" \
    --corner-mask 0.3 --spp 16 "${@:4}" > /dev/null; }
corner scenes/corner.xml tests/data/refs/corner.exr quality-corner --photons 200000 --k 200,800 \
    --filter none,cone,gaussian --normal-exclusion off,0.9 --boundary-correction off,on
corner scenes/corner.xml tests/data/refs/corner.exr quality-corner-disc --photons 200000 --k 800 \
    --filter none --normal-exclusion off,0.9 --gather sphere,disc --boundary-correction off,on
corner scenes/corner.xml tests/data/refs/corner.exr quality-corner-threshold --photons 200000 \
    --k 800 --filter cone --normal-exclusion off,0.1,0.5,0.9,0.99 --boundary-correction on
corner scenes/cornell-box.xml tests/data/refs/cornell-box.exr quality-corner-cornell \
    --photons 200000 --k 800 --filter none,cone --normal-exclusion off,0.9 \
    --boundary-correction off,on
rm -f "$fig"/quality-corner-{disc,threshold}.corners.png  # the same mask again
# Before and after: indirect light only, k = 800.
for v in "naive none off off" "fix-only none 0.9 off" "full-fix cone 0.9 on"; do
    set -- $v
    photon render scenes/corner.xml --component indirect --k 800 --filter "$2" \
        --normal-exclusion "$3" --boundary-correction "$4" -o "$fig/quality-corner-$1.png" 2> /dev/null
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

# Light through walls: the door-ajar scene at its defaults with the visibility test off and on.
for v in off on; do
    photon render tests/data/scenes/door-ajar.xml --visibility-test "$v" \
        -o "$fig/quality-walls-$v.png" 2> /dev/null
done
