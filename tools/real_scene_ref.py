"""A Mitsuba 3 reference of a real scene file, unchanged: Mitsuba's path tracer with unlimited
depth, whatever integrator the file names.

usage: python3 real_scene_ref.py SCENE.xml OUT.exr SPP [WIDTH]
The file's own `<default>`s `res` (or `resx`/`resy`), `spp`, `max_depth` and `integrator` are
set where it has them (Mitsuba refuses parameters a file does not declare); WIDTH (default 128)
is the resolution given to `res`. Needs: pip install mitsuba (3.9.x)."""
import glob, os, re, sys, time
import numpy as np
import mitsuba as mi

# scalar_rgb: the LLVM variant fails to compile some of these scenes' kernels with Debian's
# libllvm19 (an LLVM instruction-selection error), and scalar is fast enough at 128 px.
mi.set_variant(os.environ.get('MI_VARIANT', 'scalar_rgb'))
scene_fn, out, spp = sys.argv[1], sys.argv[2], int(sys.argv[3])
width = int(sys.argv[4]) if len(sys.argv) > 4 else 128
folder = os.path.dirname(scene_fn)
# The defaults of the file and of the fragments it includes.
text = open(scene_fn).read() + ''.join(open(f).read() for f in glob.glob(folder + '/*/*.xml'))
defaults = dict(re.findall(r'<default\s+name="([^"]+)"\s+value="([^"]*)"', text))
declared = set(defaults)
wanted = {'res': width, 'resx': width, 'resy': width, 'spp': spp, 'max_depth': -1, 'integrator': 'path'}
# A film sized by `width`/`height` (or `resx`/`resy`) defaults keeps its aspect at WIDTH wide.
for wk, hk in (('width', 'height'), ('resx', 'resy')):
    if wk in defaults and hk in defaults:
        w0, h0 = int(defaults[wk]), int(defaults[hk])
        wanted[wk], wanted[hk] = width, max(1, round(width * h0 / w0))
params = {k: v for k, v in wanted.items() if k in declared}
t0 = time.time()
scene = mi.load_file(scene_fn, **params)
integrator = mi.load_dict({'type': 'path', 'max_depth': -1})
# In chunks of at most 256 samples (the LLVM variant holds a chunk's paths in memory at once).
chunk = min(spp, 256)
chunks = max(1, spp // chunk)
acc = None
for k in range(chunks):
    a = np.array(mi.render(scene, integrator=integrator, spp=chunk, seed=7919 + k), dtype=np.float64)[..., :3]
    acc = a if acc is None else acc + a
mi.Bitmap((acc / chunks).astype(np.float32)).write(out)
print(out, scene.sensors()[0].film().size(), params, round(time.time() - t0, 1), 's')
