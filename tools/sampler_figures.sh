#!/usr/bin/env bash
# Measures what the samplers change (book/src/sampling.md): the Cornell box and the glass
# Cornell box rendered with each sampler at equal photon counts and samples per pixel, several
# seeds, against the Mitsuba 3 references, each error split into noise and bias over the seeds. Writes book/src/figures/sampling-table.md (the
# table the chapter includes) and sampling-runs.csv (every run). Needs only a release build;
# about 5 minutes on 2 cores. PHOTON=path/to/photon uses that binary instead of cargo run.
set -euo pipefail
cd "$(dirname "$0")/.."
fig=book/src/figures
photon() { if [ -n "${PHOTON:-}" ]; then "$PHOTON" "$@"; else cargo run --release --quiet -- "$@"; fi; }
seeds="0 1 2 3"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
csv="$fig/sampling-runs.csv"
echo "scene,photons,spp,sampler,seed,rel_mse,total_s" > "$csv.tmp"
noise="$work/noise.csv"
: > "$noise"
for scene in cornell-box cornell-glass; do
    ref="tests/data/refs/$scene.exr"
    for config in "400000 16" "100000 4"; do
        set -- $config
        photons=$1 spp=$2
        for sampler in independent halton sobol; do
            for seed in $seeds; do
                out="$work/$scene-$photons-$spp-$sampler-$seed.exr"
                t=$(photon render "scenes/$scene.xml" --photons "$photons" --spp "$spp" \
                    --sampler "$sampler" --seed "$seed" -o "$out" --json 2> /dev/null |
                    python3 -c 'import json,sys; print(json.load(sys.stdin)["total_s"])')
                e=$(photon compare "$out" "$ref" --json |
                    python3 -c 'import json,sys; print(json.load(sys.stdin)["relmse"])')
                echo "$scene,$photons,$spp,$sampler,$seed,$e,$t" >> "$csv.tmp"
            done
            # The error split into noise and bias over the seeds (`photon compare --repeats`).
            first="$work/$scene-$photons-$spp-$sampler-0.exr"
            rest=$(for seed in $seeds; do [ "$seed" = 0 ] || printf '%s,' "$work/$scene-$photons-$spp-$sampler-$seed.exr"; done)
            photon compare "$first" "$ref" --repeats "${rest%,}" --json |
                python3 -c 'import json,sys; s=json.load(sys.stdin)["split"]; print("'"$scene,$photons,$spp,$sampler"',%r,%r" % (s["noise_relmse"], s["bias_relmse"]))' >> "$noise"
        done
    done
done
mv "$csv.tmp" "$csv"
python3 - "$csv" "$noise" > "$fig/sampling-table.md.tmp" <<'PY'
import csv, statistics as st, sys
runs = list(csv.DictReader(open(sys.argv[1])))
split = {}
for row in csv.reader(open(sys.argv[2])):
    split[tuple(row[:4])] = (float(row[4]), float(row[5]))
groups = {}
for r in runs:
    groups.setdefault((r["scene"], r["photons"], r["spp"], r["sampler"]), []).append(r)
print("| scene | photons | spp | sampler | relMSE (mean ± sd, 4 seeds) | vs independent | noise | vs independent | bias |")
print("|---|---:|---:|---|---:|---:|---:|---:|---:|")
for key, rs in groups.items():
    e = [float(r["rel_mse"]) for r in rs]
    base = [float(r["rel_mse"]) for r in groups[key[:3] + ("independent",)]]
    n, bias = split[key]
    nb = split[key[:3] + ("independent",)][0]
    scene, photons, spp, sampler = key
    print(f"| {scene} | {int(photons):,} | {spp} | {sampler} | {st.mean(e):.5f} ± {st.stdev(e):.5f} "
          f"| {st.mean(e) / st.mean(base):.3f} | {n:.5f} | {n / nb:.3f} | {bias:.5f} |".replace(",", " "))
PY
mv "$fig/sampling-table.md.tmp" "$fig/sampling-table.md"
cat "$fig/sampling-table.md"
