"""The door-ajar scene's junction mask: the pixels whose first hit lies on the camera's side of
the dividing wall (x > 0.04) within R (default 0.64, three of its default gather radii) of the
wall's junctions with the floor (y = 0, but not across the doorway, z in [0.4, 1.2]) and with
the ceiling (y = 2.5). White where a pixel counts, for `photon compare --mask`.

usage: python3 tools/junction_mask.py [SCENE.xml] OUT.png [R]
   SCENE.xml  default tests/data/scenes/door-ajar.xml (door-ajar-hidden.xml has the same walls)
The first hits are Mitsuba 3's (its position AOV, averaged over 64 samples a pixel).
Needs: pip install mitsuba (3.9.x), pillow."""
import os, sys
import numpy as np
import mitsuba as mi
from PIL import Image
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mitsuba_scene import set_variant, load_without_integrator

args = sys.argv[1:]
scene_fn = args.pop(0) if args and args[0].endswith('.xml') else 'tests/data/scenes/door-ajar.xml'
out, radius = args[0], float(args[1]) if len(args) > 1 else 0.64
set_variant()
scene = load_without_integrator(scene_fn, spp=1)
aov = mi.load_dict({'type': 'aov', 'aovs': 'p:position'})
p = np.array(mi.render(scene, integrator=aov, spp=64))[..., -3:]
x, y, z = p[..., 0], p[..., 1], p[..., 2]
# Distance along z to the floor junction's two pieces either side of the doorway.
dz = np.minimum(np.abs(np.clip(z, -2.0, 0.4) - z), np.abs(np.clip(z, 1.2, 2.0) - z))
d = np.minimum(np.sqrt((x - 0.05) ** 2 + y ** 2 + dz ** 2), np.hypot(x - 0.05, y - 2.5))
mask = (x > 0.04) & (d < radius)
print(f'{mask.sum()} of {mask.size} pixels within {radius} of the junctions -> {out}')
Image.fromarray((mask * 255).astype(np.uint8)).save(out)
