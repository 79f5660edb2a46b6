"""Time Mitsuba 3's path tracer against a reference: one row per sample count, for `photon sweep
--compare-csv`.

usage: python3 tools/mitsuba_sweep.py SCENE.xml REFERENCE.exr OUT.csv [SPP,SPP,...]
Writes OUT.csv with columns spp,total_s,rel_mse (relMSE as photon defines it: the mean over
pixels and channels of (x - r)^2 / (r^2 + 0.01)). The scene's own <integrator> is replaced by
Mitsuba's `path` (max_depth -1). One warm-up render (1 spp) first compiles the kernels and is not
timed: llvm_ad_rgb JIT-compiles once per scene. Needs: pip install mitsuba (3.9.x); Debian's
libllvm19 for llvm_ad_rgb, else scalar_rgb is used (slower)."""
import os, sys, time
import numpy as np
import mitsuba as mi
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mitsuba_scene import set_variant, load_without_integrator
variant = set_variant()

scene_fn, ref_fn, out = sys.argv[1], sys.argv[2], sys.argv[3]
spps = [int(s) for s in (sys.argv[4] if len(sys.argv) > 4 else '4,8,16,32,64,128').split(',')]
scene = load_without_integrator(scene_fn)
integrator = mi.load_dict({'type': 'path', 'max_depth': -1})
ref = np.array(mi.Bitmap(ref_fn), dtype=np.float64)[..., :3]
mi.render(scene, integrator=integrator, spp=1, seed=1)  # warm-up: kernel compilation
rows = ['spp,total_s,rel_mse']
for i, spp in enumerate(spps):
    t = time.time()
    img = np.array(mi.render(scene, integrator=integrator, spp=spp, seed=101 + i), dtype=np.float64)[..., :3]
    dt = time.time() - t
    e = float(((img - ref) ** 2 / (ref * ref + 1e-2)).mean())
    rows.append(f'{spp},{dt:.4f},{e:.6f}')
    print(f'{variant} {spp} spp: {dt:.2f} s, relMSE {e:.5f}', flush=True)
open(out, 'w').write('\n'.join(rows) + '\n')
