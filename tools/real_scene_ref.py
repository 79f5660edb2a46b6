"""A Mitsuba 3 reference of a real scene file, unchanged: Mitsuba's path tracer with unlimited
depth, whatever integrator the file names.

usage: python3 real_scene_ref.py SCENE.xml OUT.exr SPP [WIDTH]
The file's own `<default>`s `res` (or `resx`/`resy`), `spp`, `max_depth` and `integrator` are
set where it has them (Mitsuba refuses parameters a file does not declare); WIDTH (default 128)
is the resolution given to `res`. Needs: pip install mitsuba (3.9.x)."""
import glob, os, re, sys, time
import mitsuba as mi

mi.set_variant('scalar_rgb')
scene_fn, out, spp = sys.argv[1], sys.argv[2], int(sys.argv[3])
width = int(sys.argv[4]) if len(sys.argv) > 4 else 128
folder = os.path.dirname(scene_fn)
# The defaults of the file and of the fragments it includes.
text = open(scene_fn).read() + ''.join(open(f).read() for f in glob.glob(folder + '/*/*.xml'))
declared = set(re.findall(r'<default\s+name="([^"]+)"', text))
wanted = {'res': width, 'resx': width, 'resy': width, 'spp': spp, 'max_depth': -1, 'integrator': 'path'}
params = {k: v for k, v in wanted.items() if k in declared}
t0 = time.time()
scene = mi.load_file(scene_fn, **params)
image = mi.render(scene, integrator=mi.load_dict({'type': 'path', 'max_depth': -1}), spp=spp)
mi.Bitmap(image).write(out)
print(out, scene.sensors()[0].film().size(), params, round(time.time() - t0, 1), 's')
