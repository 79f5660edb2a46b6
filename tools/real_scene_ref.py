"""A Mitsuba 3 reference of a real scene file, unchanged: Mitsuba's path tracer with unlimited
depth, whatever integrator the file names.

usage: python3 real_scene_ref.py SCENE.xml OUT.exr SPP [WIDTH]
The file's own `<default>`s `res` (or `resx`/`resy`), `spp`, `max_depth` and `integrator` are
set where it has them (Mitsuba refuses parameters a file does not declare); WIDTH (default 128)
is the resolution given to `res`. Needs: pip install mitsuba (3.9.x)."""
import glob, os, re, shutil, sys, tempfile, time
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
# A film of a fixed size wider than WIDTH (docs' bunny: 960 × 720) is rendered at WIDTH wide, its
# aspect kept, from a copy of its folder in a temporary one (so its relative paths still
# resolve; the original may be read-only); photon gets the same size with --size.
size_re = r'<integer\s+name="width"\s+value="(\d+)"\s*/>\s*<integer\s+name="height"\s+value="(\d+)"\s*/>'
def shrink(m):
    w0, h0 = int(m.group(1)), int(m.group(2))
    if w0 <= width:
        return m.group(0)
    return m.group(0).replace(f'value="{w0}"', f'value="{width}"').replace(f'value="{h0}"', f'value="{max(1, round(width * h0 / w0))}"')
files = [scene_fn] + glob.glob(folder + '/*/*.xml')
load_fn = scene_fn
if any(shrink(m) != m.group(0) for f in files for m in re.finditer(size_re, open(f).read())):
    tmp = tempfile.mkdtemp()
    shutil.copytree(folder, tmp, dirs_exist_ok=True)
    for f in files:
        g = os.path.join(tmp, os.path.relpath(f, folder))
        os.chmod(g, 0o644)
        open(g, 'w').write(re.sub(size_re, shrink, open(f).read()))
    load_fn = os.path.join(tmp, os.path.basename(scene_fn))
try:
    scene = mi.load_file(load_fn, **params)
finally:
    if load_fn != scene_fn:
        shutil.rmtree(os.path.dirname(load_fn), ignore_errors=True)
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
