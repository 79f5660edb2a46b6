"""Mitsuba 3's ray casting speed beside photon's `rays` bench (benches/rays.rs): the same scenes
(scenes/cornell-box.xml, and the same with the bench's bumpy UV sphere of 2 · 224² = 100 352
triangles added), the same kind of rays (2^18, origins uniform in [-0.8, 0.8]^3 inside the box,
directions uniform on the sphere: incoherent, like photon paths), on 2 threads.

usage: python3 tools/mitsuba_rays.py [--rounds N] [--threads T]
Prints Mrays/s for closest-hit (ray_intersect) and shadow rays (ray_test, t_max 1) per scene,
the median of N timed rounds after one untimed round (which compiles Mitsuba's kernels: kernel
compilation is excluded, as the bench's build of the BVH is).
Needs: pip install mitsuba (3.9.x); Debian libllvm19 for the llvm_ad_rgb variant."""
import os, sys, time
import numpy as np
import mitsuba as mi
import drjit as dr
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mitsuba_scene import set_variant, load_without_integrator

RAYS = 1 << 18
rounds = int(sys.argv[sys.argv.index('--rounds') + 1]) if '--rounds' in sys.argv else 7
threads = int(sys.argv[sys.argv.index('--threads') + 1]) if '--threads' in sys.argv else 2
variant = set_variant()
dr.set_thread_count(threads)


def bumpy_sphere(n=224):
    """The bench's mesh: a UV sphere of radius 0.5 with bumps, 2 · n · n triangles."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing='ij')
    th = np.pi * i / n
    ph = 2 * np.pi * j / n
    r = 0.5 + 0.03 * np.sin(7 * th) * np.cos(5 * ph)
    pos = np.stack([np.sin(th) * np.cos(ph), np.cos(th), np.sin(th) * np.sin(ph)], -1) * r[..., None]
    a = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    b = a + n + 1
    faces = np.concatenate([np.stack([a, b, a + 1], -1), np.stack([a + 1, b, b + 1], -1)])
    mesh = mi.Mesh('bumpy', vertex_count=pos.size // 3, face_count=len(faces))
    params = mi.traverse(mesh)
    params['vertex_positions'] = mi.Float(pos.astype(np.float32).ravel())
    params['faces'] = mi.UInt32(faces.astype(np.uint32).ravel())
    params.update()
    return mesh


def rays(seed=1):
    rng = np.random.default_rng(seed)
    o = rng.random((RAYS, 3), dtype=np.float32) * 1.6 - 0.8
    u = rng.random((RAYS, 2), dtype=np.float32)
    z = 1 - 2 * u[:, 0]
    s = np.sqrt(np.maximum(0, 1 - z * z))
    d = np.stack([s * np.cos(2 * np.pi * u[:, 1]), s * np.sin(2 * np.pi * u[:, 1]), z], -1)
    return mi.Point3f(*[mi.Float(o[:, k]) for k in range(3)]), mi.Vector3f(*[mi.Float(d[:, k]) for k in range(3)])


def timed(f):
    f()  # compiles the kernel
    ts = []
    for _ in range(rounds):
        t0 = time.perf_counter(); f(); ts.append(time.perf_counter() - t0)
    return RAYS / np.median(ts) / 1e6


root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
cornell = load_without_integrator(os.path.join(root, 'scenes/cornell-box.xml'))
shapes = list(cornell.shapes())
big = mi.load_dict({'type': 'scene', **{f's{k}': s for k, s in enumerate(shapes)}, 'bumpy': bumpy_sphere()})
o, d = rays()
print(f'Mitsuba {mi.__version__} {variant}, {threads} threads, {RAYS} rays, median of {rounds}')
for name, scene in [('cornell-box', cornell), ('mesh-100k', big)]:
    def closest():
        si = scene.ray_intersect(mi.Ray3f(o, d))
        n = dr.count(si.is_valid()); dr.eval(n); dr.sync_thread()
    def shadow():
        hit = scene.ray_test(mi.Ray3f(o, d, 1.0))
        n = dr.count(hit); dr.eval(n); dr.sync_thread()
    print(f'{name}: closest-hit {timed(closest):.2f} Mrays/s, shadow (t_max 1) {timed(shadow):.2f} Mrays/s')
