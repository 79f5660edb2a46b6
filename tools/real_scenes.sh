#!/bin/bash
# Measures photon on real Mitsuba 3 scenes, unchanged, against Mitsuba 3 references.
# usage: tools/real_scenes.sh REAL_SCENES_DIR OUT_DIR [WIDTH] [MITSUBA_SPP]
# For every REAL_SCENES_DIR/NAME/scene.xml: renders a Mitsuba 3 reference (path tracer,
# unlimited depth, whatever integrator the file names; `res`/`spp` defaults set where the file
# has them) with tools/real_scene_ref.py, then photon with default settings (only --size,
# --spp 16 and --photons 400000, and -D max_depth=-1 where the file declares that default, as
# the reference does), and prints one Markdown row per scene: what `photon info`
# says, relMSE, mean ratio and time. A scene that does not load gets its first error.
# Needs: pip install mitsuba (3.9.x); a release build of photon (cargo build --release).
set -u
real=$1; out=$2; width=${3:-128}; mspp=${4:-1024}
photon=${PHOTON:-target/release/photon}
here=$(dirname "$0")
mkdir -p "$out"
echo "| scene | relMSE | mean ratio | photon s | read, not modelled |"
echo "|---|---|---|---|---|"
for dir in "$real"/*/; do
    name=$(basename "$dir"); scene="$dir/scene.xml"
    [ -f "$scene" ] || continue
    if ! err=$("$photon" info "$scene" 2>&1 >/dev/null); then
        echo "| $name | — | — | — | does not load: $(echo "$err" | head -1 | sed 's/|/\\|/g') |"
        continue
    fi
    notes=$("$photon" info --json "$scene" 2>/dev/null | python3 -c 'import json,sys; print(len(json.load(sys.stdin)["unmodelled"]))')
    # REUSE_REFS=1 keeps references already in OUT_DIR (they take minutes each to make).
    if [ -z "${REUSE_REFS:-}" ] || [ ! -f "$out/$name.ref.exr" ]; then
        python3 "$here/real_scene_ref.py" "$scene" "$out/$name.ref.exr" "$mspp" "$width" >/dev/null 2>&1 || { echo "| $name | no reference | | | |"; continue; }
    fi
    size=$(python3 -c "import mitsuba as mi; mi.set_variant('scalar_rgb'); b=mi.Bitmap('$out/$name.ref.exr'); print(f'{b.width()}x{b.height()}')")
    # The reference is unlimited in depth (its script sets a declared max_depth default to -1):
    # so is photon, where the file declares one.
    depth=()
    grep -q '<default name="max_depth"' "$scene" && depth=(-D max_depth=-1)
    t0=$(date +%s.%N)
    "$photon" render "$scene" -o "$out/$name.exr" --size "$size" --spp 16 --photons 400000 "${depth[@]}" >/dev/null 2>&1
    t=$(echo "$(date +%s.%N) - $t0" | bc)
    line=$("$photon" compare "$out/$name.exr" "$out/$name.ref.exr" 2>&1 | tail -1)
    rel=$(echo "$line" | sed -n 's/.*relMSE \([0-9.e-]*\).*/\1/p')
    ratio=$(echo "$line" | sed -n 's/.*(ratio \([0-9.]*\)).*/\1/p')
    printf '| %s (%s) | %s | %s | %.1f | %s |\n' "$name" "$size" "$rel" "$ratio" "$t" "$notes"
done
