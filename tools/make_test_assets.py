"""Writes the small images and mesh the test scenes `tests/data/scenes/env-plastic.xml` and
`textured-box.xml` use (our own, generated, so they can live in the repository):

- `assets/sky.exr`: a 64 × 32 latitude–longitude sky in Mitsuba's convention (row 0 is up):
  blue at the zenith, bright at the horizon, a dark ground, and a small sun of radiance 40.
- `assets/tiles.png`: a 16 × 16 sRGB image, four coloured quadrants with a white border, so a
  flipped or turned texture shows.
- `assets/blob.ply`: an icosphere of radius 1 (two subdivisions: 162 vertices, 320
  triangles), binary little-endian, with normals and spherical texture coordinates.

usage: python3 tools/make_test_assets.py OUT_DIR   (needs numpy and mitsuba)"""
import math, os, struct, sys
import numpy as np
import mitsuba as mi

mi.set_variant('scalar_rgb')
out = sys.argv[1]
os.makedirs(out, exist_ok=True)

# Sky: theta from the zenith (row j at v = j / (h - 1)), phi around.
w, h = 64, 32
sky = np.zeros((h, w, 3), np.float32)
for j in range(h):
    theta = math.pi * j / (h - 1)
    for i in range(w):
        if theta < math.pi / 2:
            t = theta / (math.pi / 2)
            sky[j, i] = (0.25 + 0.75 * t, 0.45 + 0.5 * t, 1.0)
        else:
            sky[j, i] = (0.12, 0.1, 0.08)
sun = (40, 10)  # column, row
for dj in (-1, 0, 1):
    for di in (-1, 0, 1):
        sky[sun[1] + dj, sun[0] + di] = (40.0, 36.0, 30.0) if di == dj == 0 else (8.0, 7.0, 6.0)
mi.Bitmap(sky).write(os.path.join(out, 'sky.exr'))

# Tiles: quadrants red, green, blue, yellow (top-left, top-right, bottom-left, bottom-right).
t = np.zeros((16, 16, 3), np.uint8)
colours = [[(220, 40, 40), (40, 200, 60)], [(40, 70, 220), (230, 210, 40)]]
for y in range(16):
    for x in range(16):
        t[y, x] = (245, 245, 245) if x in (0, 15) or y in (0, 15) else colours[y // 8][x // 8]
mi.Bitmap(t, mi.Bitmap.PixelFormat.RGB).write(os.path.join(out, 'tiles.png'))

# Icosphere.
p = (1 + 5 ** 0.5) / 2
verts = [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p), (0, -1, -p),
         (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]
verts = [np.array(v, float) / np.linalg.norm(v) for v in verts]
faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
for _ in range(2):
    mid = {}
    def m(a, b):
        k = (min(a, b), max(a, b))
        if k not in mid:
            v = verts[a] + verts[b]
            verts.append(v / np.linalg.norm(v))
            mid[k] = len(verts) - 1
        return mid[k]
    faces = [f for (a, b, c) in faces for f in
             ((a, m(a, b), m(c, a)), (b, m(b, c), m(a, b)), (c, m(c, a), m(b, c)),
              (m(a, b), m(b, c), m(c, a)))]
with open(os.path.join(out, 'blob.ply'), 'wb') as f:
    f.write(b'ply\nformat binary_little_endian 1.0\ncomment photon test mesh: an icosphere\n')
    f.write(b'element vertex %d\n' % len(verts))
    for n in ('x', 'y', 'z', 'nx', 'ny', 'nz', 'u', 'v'):
        f.write(b'property float %s\n' % n.encode())
    f.write(b'element face %d\nproperty list uchar int vertex_indices\nend_header\n' % len(faces))
    for v in verts:
        u = (math.atan2(v[1], v[0]) / (2 * math.pi)) % 1.0
        f.write(struct.pack('<8f', *v, *v, u, math.acos(max(-1, min(1, v[2]))) / math.pi))
    for a, b, c in faces:
        f.write(struct.pack('<B3i', 3, a, b, c))
print('wrote', out, len(verts), 'vertices', len(faces), 'faces')
