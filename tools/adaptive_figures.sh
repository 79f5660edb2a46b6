#!/usr/bin/env bash
# The book's "Light that has to find its way" figures: uniform emission against adaptive photon
# tracing on the door-ajar scene (plain photon mapping and SPPM, several budgets each), and the
# Cornell scenes' cost. Writes book/src/figures/adaptive-*.csv, adaptive-door-*.png.
# usage: tools/adaptive_figures.sh [photon binary]   (run from the repository root)
set -euo pipefail
photon="${1:-target/release/photon}"
out=book/src/figures
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
door=tests/data/scenes/door-ajar.xml
ref=tests/data/refs/door-ajar.exr

# One render: mode, photons, extra flags, scene, reference -> a CSV row. Uniform plain photon
# mapping measures the share of its photons the camera reads in a second, untimed run
# (`--measure-visible` costs time the timed render should not carry).
run() {
    local mode=$1 photons=$2 extra=$3 scene=$4 reference=$5 label=$6
    # shellcheck disable=SC2086
    "$photon" render "$scene" -o "$tmp/x.exr" --photon-tracing "$mode" --photons "$photons" \
        $extra --json > "$tmp/x.json"
    "$photon" compare "$tmp/x.exr" "$reference" --json > "$tmp/c.json"
    echo '{}' > "$tmp/m.json"
    if [ "$mode" = uniform ] && [[ "$extra" != *--sppm* ]]; then
        # shellcheck disable=SC2086
        "$photon" render "$scene" -o "$tmp/m.exr" --photons "$photons" $extra \
            --measure-visible --json > "$tmp/m.json"
    fi
    python3 - "$tmp/x.json" "$tmp/c.json" "$mode" "$photons" "$label" "$tmp/m.json" <<'EOF'
import json, sys
r, c = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
g = r["photons"]["global"]
measured = json.load(open(sys.argv[6])).get("photons", {}).get("global", {})
if "visible_share" in measured:
    g = dict(g, visible_share=measured["visible_share"])
if "sppm" in r:
    share = sum(r["sppm"]["visible_share"]) / max(len(r["sppm"]["visible_share"]), 1)
    chain = r["sppm"]["chain"]
    frac = sum(x["visible_fraction"] for x in chain) / len(chain) if chain else ""
else:
    share = g.get("visible_share")
    frac = g.get("chain", {}).get("visible_fraction", "")
print(",".join(str(x) for x in [sys.argv[5], sys.argv[3], sys.argv[4], f'{r["total_s"]:.2f}',
      f'{c["relmse"]:.5f}', f'{c["mean_ratio"]:.4f}', "" if share is None else f"{share:.3f}",
      "" if frac == "" else f"{frac:.3f}"]))
EOF
}

header="run,tracing,photons,total_s,rel_mse,mean_ratio,visible_share,visible_fraction"

# Plain photon mapping at the scene's defaults (16 spp), photon counts spanning the budgets.
{
    echo "$header"
    for p in 400000 1600000 6400000 12800000 25600000; do run uniform $p "" $door $ref pm; done
    for p in 200000 400000 800000 1600000; do run adaptive $p "" $door $ref pm; done
} > "$out/adaptive-door-pm.csv"

# SPPM: 100 000 photons a pass, the passes spanning the budgets.
{
    echo "$header"
    for n in 32 128; do run uniform 100000 "--sppm $n" $door $ref "sppm $n"; done
    for n in 8 32; do run adaptive 100000 "--sppm $n" $door $ref "sppm $n"; done
    # Each at a first radius chosen by hand (the best of a few tried for each): what is left
    # when the automatic radius, set for the mean photon density, is taken out of the match.
    run uniform 400000 "--sppm 40 --radius 0.15" $door $ref "sppm 40 r0.15"
    run adaptive 20000 "--sppm 32 --radius 0.1" $door $ref "sppm 32 r0.1"
} > "$out/adaptive-door-sppm.csv"

# The same rooms with the door open 6 degrees and the camera turned away from the slit: about
# one uniform path in a hundred reaches what the camera sees.
hidden=tests/data/scenes/door-ajar-hidden.xml
href=tests/data/refs/door-ajar-hidden.exr
{
    echo "$header"
    for p in 1600000 6400000 25600000 51200000; do run uniform $p "" $hidden $href pm; done
    for p in 200000 400000 800000; do run adaptive $p "" $hidden $href pm; done
} > "$out/adaptive-hidden-pm.csv"
{
    echo "$header"
    run uniform 100000 "--sppm 32" $hidden $href "sppm 32"
    run adaptive 100000 "--sppm 8" $hidden $href "sppm 8"
    for r in 0.05 0.07 0.1; do
        run uniform 400000 "--sppm 48 --radius $r" $hidden $href "sppm 48 r$r"
    done
    run uniform 400000 "--sppm 80 --radius 0.07" $hidden $href "sppm 80 r0.07"
    for r in 0.04 0.05; do
        run adaptive 20000 "--sppm 40 --radius $r" $hidden $href "sppm 40 r$r"
    done
} > "$out/adaptive-hidden-sppm.csv"

# Where light is everywhere: the Cornell scenes at their defaults, both ways.
{
    echo "scene,$header"
    for s in cornell-box cornell-glass; do
        for m in uniform adaptive; do
            echo "$s,$(run $m 400000 "" scenes/$s.xml tests/data/refs/$s.exr pm)"
        done
    done
} > "$out/adaptive-cornell.csv"

# The images side by side: uniform at its plateau, adaptive at twice the time.
"$photon" render $door -o "$tmp/u.png" --photons 12800000
"$photon" render $door -o "$tmp/a.png" --photons 800000 --photon-tracing adaptive
cp "$tmp/u.png" "$out/adaptive-door-uniform.png"
cp "$tmp/a.png" "$out/adaptive-door-adaptive.png"
"$photon" render $hidden -o "$tmp/hu.png" --photons 25600000
"$photon" render $hidden -o "$tmp/ha.png" --photons 800000 --photon-tracing adaptive
cp "$tmp/hu.png" "$out/adaptive-hidden-uniform.png"
cp "$tmp/ha.png" "$out/adaptive-hidden-adaptive.png"
