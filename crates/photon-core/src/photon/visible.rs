//! What the camera sees, as the photon pass needs to know it: the balls the eye pass gathers
//! photons from (each visible point with the largest radius its search may reach), and the
//! stretch of media its rays march through. A photon path is **visible** when one of its
//! photons lies in them ([`Visible::sees_path`]); adaptive photon tracing
//! ([`super::chain`]) favours such paths, and the photon pass reports the share of each map's
//! photons that lie there ([`Visible::share`]).

use super::record::{PathKind, Photon};
use crate::estimate::sight::Blockers;
use crate::geometry::Geometry;
use glam::{Vec3, Vec4};

/// The most cells a [`VisibleSet`]'s grid may have (4 M: 16 MiB of cell starts); beyond it
/// the cells grow, which only lengthens each cell's list.
const MAX_CELLS: u64 = 1 << 22;

/// One ball of a [`VisibleSet`]: an estimate's point, the farthest its search reaches, and,
/// where a surface near it could hide photons, the point's normal and those surfaces (the
/// visibility test's, [`crate::estimate::sight`]).
#[derive(Clone, Debug)]
pub struct Ball {
    /// The estimate's point.
    pub centre: Vec3,
    /// The largest radius its search may reach.
    pub radius: f32,
    /// The shading normal and the surfaces that could hide a photon from the point within
    /// the radius they were looked for in (at least `radius`).
    pub walls: Option<(Vec3, Blockers, f32)>,
}

/// Balls (centre, radius), found by position: is a point inside any of them?
///
/// A uniform grid whose cells are at least the largest radius wide, each listing the balls
/// whose centre lies in it (compressed rows: one start index per cell), so a point's balls are
/// among the 27 cells around its own.
#[derive(Clone, Debug, Default)]
pub struct VisibleSet {
    lo: Vec3,
    inv_cell: f32,
    dims: [u32; 3],
    /// Per cell, the index of its first ball in `balls` (one more entry closes the last).
    start: Vec<u32>,
    /// Centre and squared radius.
    balls: Vec<Vec4>,
    /// Per ball, its index in `walls` (`u32::MAX`: nothing near it hides anything).
    wall_of: Vec<u32>,
    /// The normals and blockers of the balls that have some.
    walls: Vec<(Vec3, Blockers)>,
}

impl VisibleSet {
    /// The set of `balls` (centre, radius), nothing hiding anything; non-finite ones and
    /// radius 0 are left out.
    pub fn new(balls: &[(Vec3, f32)]) -> Self {
        let balls: Vec<Ball> = balls
            .iter()
            .map(|&(centre, radius)| Ball {
                centre,
                radius,
                walls: None,
            })
            .collect();
        Self::with_walls(balls)
    }

    /// The set of `balls`, each with the surfaces that could hide photons from it.
    ///
    /// Balls near walls are merged where they lie in one cell half as wide as the largest
    /// radius, on the same plane: one per pixel would make a photon behind a wall pay one
    /// sight line per ball that reaches it (hundreds). The merged ball is the first one's
    /// centre, grown to hold every ball it replaces, as far as its walls were looked for (a
    /// ball it cannot hold so stays apart). Growing them makes the set a little larger than
    /// the estimates' reach, never smaller: photons are only ever kept that need not be.
    pub fn with_walls(balls: Vec<Ball>) -> Self {
        let mut balls: Vec<Ball> = balls
            .into_iter()
            .filter(|b| b.centre.is_finite() && b.radius.is_finite() && b.radius > 0.0)
            .collect();
        if balls.is_empty() {
            return Self::default();
        }
        // The eye pass records its gathers in whatever order its threads run: sorted, the
        // merged balls (the first of a cell stands for it) are the same for any thread count.
        balls.sort_by_key(|b| {
            let c = b.centre.to_array().map(f32::to_bits);
            (c, b.radius.to_bits())
        });
        let balls = merge_walled(balls);
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        let mut r_max = 0.0f32;
        for b in &balls {
            lo = lo.min(b.centre);
            hi = hi.max(b.centre);
            r_max = r_max.max(b.radius);
        }
        let extent = (hi - lo).max(Vec3::splat(r_max * 1e-3));
        let mut cell = r_max.max(extent.max_element() * 1e-6);
        let count = |cell: f32| -> [u32; 3] {
            let d = (extent / cell).floor() + 1.0;
            [d.x as u32, d.y as u32, d.z as u32]
        };
        let mut dims = count(cell);
        while dims.iter().map(|&d| d as u64).product::<u64>() > MAX_CELLS {
            cell *= 1.25;
            dims = count(cell);
        }
        let mut set = Self {
            lo,
            inv_cell: 1.0 / cell,
            dims,
            start: Vec::new(),
            balls: Vec::new(),
            wall_of: Vec::new(),
            walls: Vec::new(),
        };
        let cells = dims.iter().map(|&d| d as usize).product::<usize>();
        let index: Vec<usize> = balls.iter().map(|b| set.cell_index(b.centre)).collect();
        let mut start = vec![0u32; cells + 1];
        for &i in &index {
            start[i + 1] += 1;
        }
        for i in 0..cells {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut out = vec![Vec4::ZERO; balls.len()];
        let mut wall_of = vec![u32::MAX; balls.len()];
        for (b, &i) in balls.into_iter().zip(&index) {
            let at = fill[i] as usize;
            out[at] = b.centre.extend(b.radius * b.radius);
            if let Some((n, w, _)) = b.walls.filter(|(_, w, _)| !w.is_empty()) {
                wall_of[at] = set.walls.len() as u32;
                set.walls.push((n, w));
            }
            fill[i] += 1;
        }
        set.start = start;
        set.balls = out;
        set.wall_of = wall_of;
        set
    }

    /// The cell coordinates of `p` (may lie outside the grid).
    #[inline]
    fn coords(&self, p: Vec3) -> [i64; 3] {
        let c = ((p - self.lo) * self.inv_cell).floor();
        [c.x as i64, c.y as i64, c.z as i64]
    }

    /// The index of the cell holding centre `c` (inside the grid by construction).
    fn cell_index(&self, c: Vec3) -> usize {
        let [x, y, z] = self.coords(c);
        let clamp = |v: i64, d: u32| v.clamp(0, d as i64 - 1) as usize;
        let (x, y, z) = (
            clamp(x, self.dims[0]),
            clamp(y, self.dims[1]),
            clamp(z, self.dims[2]),
        );
        (z * self.dims[1] as usize + y) * self.dims[0] as usize + x
    }

    /// Balls in the set.
    pub fn len(&self) -> usize {
        self.balls.len()
    }

    /// True if the set holds no ball.
    pub fn is_empty(&self) -> bool {
        self.balls.is_empty()
    }

    /// True if `p` lies inside one of the balls (on its sphere counts), whatever hides it.
    #[inline]
    pub fn contains(&self, p: Vec3) -> bool {
        self.any_ball(p, |_| true)
    }

    /// True if photon `ph` lies inside a ball whose point sees it: no surface near the point
    /// crosses the sight line (the visibility test's own, so a photon the test would hide
    /// behind a wall from every estimate that reaches it does not count). Balls with no wall
    /// near them answer first; the photon's normal is decoded once, if a sight line needs it.
    // ANCHOR: sees
    pub fn sees(&self, geometry: &Geometry, ph: &Photon) -> bool {
        let at = ph.pos();
        let mut walled: Vec<usize> = Vec::new();
        if self.any_ball(at, |i| {
            if self.wall_of[i] == u32::MAX {
                return true;
            }
            walled.push(i);
            false
        }) {
            return true;
        }
        let mut normal = None;
        walled.into_iter().any(|i| {
            let (n, blockers) = &self.walls[self.wall_of[i] as usize];
            let c = self.balls[i].truncate();
            blockers.sees_from(geometry, (c, *n), at, || {
                *normal.get_or_insert_with(|| ph.normal())
            })
        })
    }
    // ANCHOR_END: sees

    /// True if `p` lies inside a ball `accept(index)` takes.
    #[inline]
    fn any_ball(&self, p: Vec3, mut accept: impl FnMut(usize) -> bool) -> bool {
        if self.balls.is_empty() || !p.is_finite() {
            return false;
        }
        let [x, y, z] = self.coords(p);
        let [dx, dy, dz] = self.dims.map(|d| d as i64);
        if x < -1 || y < -1 || z < -1 || x > dx || y > dy || z > dz {
            return false;
        }
        for cz in (z - 1).max(0)..=(z + 1).min(dz - 1) {
            for cy in (y - 1).max(0)..=(y + 1).min(dy - 1) {
                let row = ((cz * dy + cy) * dx) as usize;
                let (x0, x1) = ((x - 1).max(0) as usize, (x + 1).min(dx - 1) as usize);
                if x0 > x1 {
                    continue;
                }
                let (a, b) = (self.start[row + x0], self.start[row + x1 + 1]);
                for i in a as usize..b as usize {
                    let ball = self.balls[i];
                    if (ball.truncate() - p).length_squared() <= ball.w && accept(i) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// [`VisibleSet::with_walls`]'s merging of nearby balls that have walls (those without are
/// kept as they are: their test is one distance).
fn merge_walled(balls: Vec<Ball>) -> Vec<Ball> {
    use std::collections::HashMap;
    let r_max = balls.iter().map(|b| b.radius).fold(0.0f32, f32::max);
    let inv = 2.0 / r_max;
    let mut out: Vec<Ball> = Vec::with_capacity(balls.len());
    // The merged ball's sight lines all start at its own centre, and its walls were looked
    // for as far as any line it draws: the balls it replaces need share only its plane.
    let mut group: HashMap<([i32; 3], [u8; 2]), usize> = HashMap::new();
    for b in balls {
        let Some((n, _, _)) = &b.walls else {
            out.push(b);
            continue;
        };
        let c = (b.centre * inv).floor();
        let key = (
            [c.x as i32, c.y as i32, c.z as i32],
            super::record::encode_normal_code(*n),
        );
        if let Some(&i) = group.get(&key) {
            let keep = &mut out[i];
            let need = b.radius + (b.centre - keep.centre).length();
            let found_for = keep.walls.as_ref().map_or(0.0, |w| w.2);
            if need <= found_for {
                keep.radius = keep.radius.max(need);
                continue;
            }
            out.push(b);
        } else {
            group.insert(key, out.len());
            out.push(b);
        }
    }
    out
}

/// What the camera sees of one photon map's paths: the balls of the map's own estimates, and
/// the box around the media the eye rays march through (grown by the volume radius; a photon
/// in a medium counts as seen inside it).
#[derive(Clone, Debug, Default)]
pub struct Visible {
    /// The balls of the estimates that read the surface map.
    pub surface: VisibleSet,
    /// The box (lo, hi) around the marched stretches of media, if any ray marched.
    pub volume: Option<(Vec3, Vec3)>,
    /// Whether estimates read direct photons (the eye pass does not: shadow rays take direct
    /// light; a test of the map's power alone does).
    pub reads_direct: bool,
}

impl Visible {
    /// True if an estimate could read one of `photons` (surface) or `volume` (media): the
    /// path is visible. Direct photons count only where estimates read them
    /// ([`Visible::reads_direct`]; the eye pass takes direct light from shadow rays).
    // ANCHOR: sees_path
    pub fn sees_path(&self, geometry: &Geometry, photons: &[Photon], volume: &[Photon]) -> bool {
        photons.iter().any(|p| self.keeps(geometry, p, false))
            || volume.iter().any(|p| self.keeps(geometry, p, true))
    }
    // ANCHOR_END: sees_path

    /// True if `p` lies in the box of marched media.
    #[inline]
    fn in_media(&self, p: Vec3) -> bool {
        self.volume
            .is_some_and(|(lo, hi)| p.cmpge(lo).all() && p.cmple(hi).all())
    }

    /// True if an estimate could read the photon `p` of a surface map (`volume` false) or a
    /// volume map, hidden from it by no wall.
    pub fn sees(&self, geometry: &Geometry, p: &Photon, volume: bool) -> bool {
        if volume {
            self.in_media(p.pos())
        } else {
            self.surface.sees(geometry, p)
        }
    }

    /// True if an estimate could read photon `p` of a surface (`volume` false) or volume map:
    /// not a direct photon (shadow rays take direct light), and where the camera looks.
    /// Adaptive tracing stores only these: no estimate would read the others.
    #[inline]
    pub fn keeps(&self, geometry: &Geometry, p: &Photon, volume: bool) -> bool {
        (self.reads_direct || p.kind() != PathKind::Direct) && self.sees(geometry, p, volume)
    }

    /// The share of `photons` an estimate could read (0 for none), direct photons left out
    /// unless estimates read them.
    pub fn share(
        &self,
        geometry: &Geometry,
        photons: impl Iterator<Item = Photon>,
        volume: bool,
    ) -> f64 {
        let (mut seen, mut all) = (0u64, 0u64);
        for p in photons.filter(|p| self.reads_direct || p.kind() != PathKind::Direct) {
            all += 1;
            seen += self.sees(geometry, &p, volume) as u64;
        }
        if all == 0 {
            0.0
        } else {
            seen as f64 / all as f64
        }
    }
}

/// What the camera sees of each photon pass's paths: the global map's (and its volume
/// map's) estimates, and the caustic map's.
#[derive(Clone, Debug, Default)]
pub struct VisibleRegions {
    /// Where the eye pass reads the global and volume maps.
    pub global: Visible,
    /// Where it reads the caustic and volume caustic maps.
    pub caustic: Visible,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rng;

    /// The grid answers exactly what testing every ball would, near and far from them, with
    /// radii of many sizes (the cells are sized by the largest).
    #[test]
    fn the_grid_agrees_with_every_ball() {
        let mut rng = Rng::stream(4, 2, 0);
        let mut v3 = || Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
        let balls: Vec<(Vec3, f32)> = (0..300)
            .map(|i| (v3() * 4.0, if i % 7 == 0 { 0.3 } else { 0.05 }))
            .collect();
        let set = VisibleSet::new(&balls);
        assert_eq!(set.len(), 300);
        let mut inside = 0;
        for _ in 0..20_000 {
            let p = v3() * 5.0 - 0.5;
            let brute = balls
                .iter()
                .any(|(c, r)| (*c - p).length_squared() <= r * r);
            assert_eq!(set.contains(p), brute, "at {p}");
            inside += brute as u32;
        }
        assert!(inside > 200, "the test must meet the balls: {inside}");
        assert!(!VisibleSet::new(&[]).contains(Vec3::ZERO));
        assert!(!set.contains(Vec3::NAN));
    }
}
