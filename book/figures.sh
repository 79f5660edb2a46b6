#!/usr/bin/env bash
# Regenerates the book's chapter figures from scenes/ with the `photon` command (a release
# build), each a small PNG beside the chapter that shows it. `book/figures.sh --all` also runs
# the longer measurement scripts behind the accuracy, image-quality and media chapters
# (tools/*_figures.sh: sweeps against the Mitsuba 3 references, minutes each).
set -euo pipefail
cd "$(dirname "$0")/.."
fig=book/src/figures
photon() { cargo run --release --quiet -- "$@"; }

# Chapter 1, the two passes: the default scene whole and as the sum of its components.
for c in all direct specular caustic indirect; do
    photon render scenes/cornell-glass.xml --size 192x192 --component "$c" -o "$fig/intro-$c.png" 2> /dev/null
done

# Chapter 2, the scene format: the Cornell box as its file describes it.
photon render scenes/cornell-box.xml --size 192x192 -o "$fig/scene-cornell-box.png" 2> /dev/null

# Chapter 3, emitting photons: what each kind of light sends straight to the surfaces (the
# direct component): an area light (the Cornell box), a point and a spot light (phong).
photon render scenes/cornell-box.xml --size 192x192 --component direct -o "$fig/emit-area.png" 2> /dev/null
photon render scenes/phong.xml --size 192x192 --component direct -o "$fig/emit-point-spot.png" 2> /dev/null

# Chapter 10, the eye pass: the Phong scene whole (direct light, glossy highlights traced, the
# maps' estimates) and its glossy and indirect part alone.
photon render scenes/phong.xml --size 192x192 -o "$fig/eye-phong.png" 2> /dev/null
photon render scenes/phong.xml --size 192x192 --component indirect -o "$fig/eye-phong-indirect.png" 2> /dev/null

# Chapter 7, the radiance estimate: the Cornell box's indirect light from k = 20, 120 and 800
# photons per estimate (the radius cap lifted, so k alone sets the disc): noise against blur.
for k in 20 120 800; do
    photon render scenes/cornell-box.xml --size 192x192 --component indirect --k "$k" --radius 1 \
        -o "$fig/estimate-k$k.png" 2> /dev/null
done

# Chapter 15, hard cases: four of the suite's scenes as the photon mapper renders them.
for h in cornell-transformed glass-tir thin-slab tiny-spot; do
    photon render "scenes/hard/$h.xml" --size 160x160 -o "$fig/hard-$h.png" 2> /dev/null
done

# Better random numbers: the Cornell box's direct light at 4 samples per pixel with each
# sampler (shadow rays and pixel positions; no photon map is read for it).
for s in independent halton sobol; do
    photon render scenes/cornell-box.xml --size 192x192 --component direct --spp 4 --sampler "$s" \
        -o "$fig/sampling-direct-$s.png" 2> /dev/null
done

if [ "${1:-}" = "--all" ]; then
    tools/accuracy_figures.sh
    tools/quality_figures.sh
    tools/media_figures.sh
    tools/sampler_figures.sh
fi
ls -la "$fig" | awk '$5 > 200000 { print "warning: " $9 " is over 200 KB"; bad = 1 } END { exit bad }'
