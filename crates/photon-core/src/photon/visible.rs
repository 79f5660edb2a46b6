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
/// A uniform grid whose cells are about as wide as the median radius, each listing every ball
/// that overlaps it (compressed rows: one start index per cell), those with no wall near
/// them first: a point's balls are all in its own cell, and the cheap ones answer first.
/// This runs for every photon of every path adaptive tracing proposes.
#[derive(Clone, Debug, Default)]
pub struct VisibleSet {
    lo: Vec3,
    inv_cell: f32,
    dims: [u32; 3],
    /// Per cell, the index of its first entry in `entries` (one more closes the last).
    start: Vec<u32>,
    /// The balls overlapping each cell, cell after cell, indices into `balls`.
    entries: Vec<u32>,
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
        for b in &balls {
            lo = lo.min(b.centre - b.radius);
            hi = hi.max(b.centre + b.radius);
        }
        let mut radii: Vec<f32> = balls.iter().map(|b| b.radius).collect();
        let mid = radii.len() / 2;
        let median = *radii.select_nth_unstable_by(mid, f32::total_cmp).1;
        let extent = hi - lo;
        // Cells of the median radius, wider while the grid has too many cells or the balls
        // too many entries (a few balls far larger than the rest, the radius of pixels that
        // found nothing, would otherwise each cover thousands of cells).
        let mut cell = median.max(extent.max_element() * 1e-6);
        let (mut dims, mut inv);
        loop {
            inv = 1.0 / cell;
            let d = (extent * inv).floor() + 1.0;
            dims = [d.x as u32, d.y as u32, d.z as u32];
            let cells: u64 = dims.iter().map(|&d| d as u64).product();
            let entries: u64 = balls
                .iter()
                .map(|b| {
                    let [x, y, z] = span(lo, inv, dims, b);
                    x.len() as u64 * y.len() as u64 * z.len() as u64
                })
                .sum();
            if cells <= MAX_CELLS && entries <= MAX_ENTRIES_PER_BALL * balls.len() as u64 {
                break;
            }
            cell *= 1.25;
        }
        let cells = dims.iter().map(|&d| d as usize).product::<usize>();
        let mut set = Self {
            lo,
            inv_cell: inv,
            dims,
            ..Self::default()
        };
        // Wall-free balls enter their cells first, so they come first in every cell.
        let order: Vec<usize> = (0..balls.len())
            .filter(|&i| !has_walls(&balls[i]))
            .chain((0..balls.len()).filter(|&i| has_walls(&balls[i])))
            .collect();
        let cells_of = |b: &Ball, visit: &mut dyn FnMut(usize)| {
            let [xs, ys, zs] = span(lo, inv, dims, b);
            for z in zs {
                for y in ys.clone() {
                    let row = (z as usize * dims[1] as usize + y as usize) * dims[0] as usize;
                    for x in xs.clone() {
                        visit(row + x as usize);
                    }
                }
            }
        };
        let mut start = vec![0u32; cells + 1];
        for &i in &order {
            cells_of(&balls[i], &mut |c| start[c + 1] += 1);
        }
        for i in 0..cells {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut entries = vec![0u32; start[cells] as usize];
        for &i in &order {
            cells_of(&balls[i], &mut |c| {
                entries[fill[c] as usize] = i as u32;
                fill[c] += 1;
            });
        }
        set.wall_of = vec![u32::MAX; balls.len()];
        for (i, b) in balls.into_iter().enumerate() {
            set.balls.push(b.centre.extend(b.radius * b.radius));
            if has_walls(&b)
                && let Some((n, w, _)) = b.walls
            {
                set.wall_of[i] = set.walls.len() as u32;
                set.walls.push((n, w));
            }
        }
        set.start = start;
        set.entries = entries;
        set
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
        let mut normal = None;
        self.any_ball(at, |i| {
            let Some((n, blockers)) = self.walls.get(self.wall_of[i] as usize) else {
                return true;
            };
            let c = self.balls[i].truncate();
            blockers.sees_from(geometry, (c, *n), at, || {
                *normal.get_or_insert_with(|| ph.normal())
            })
        })
    }
    // ANCHOR_END: sees

    /// True if `p` lies inside a ball `accept(index)` takes, trying the balls of its cell in
    /// order (those without walls first).
    #[inline]
    fn any_ball(&self, p: Vec3, mut accept: impl FnMut(usize) -> bool) -> bool {
        if self.balls.is_empty() || !p.is_finite() {
            return false;
        }
        // Truncation less one below zero: `floor` is a libm call on the baseline x86-64
        // target. Outside the grid no ball reaches.
        let c = (p - self.lo) * self.inv_cell;
        let floor = |v: f32| {
            let t = v as i64;
            t - (v < t as f32) as i64
        };
        let [x, y, z] = [floor(c.x), floor(c.y), floor(c.z)];
        let [dx, dy, dz] = self.dims.map(|d| d as i64);
        if x < 0 || y < 0 || z < 0 || x >= dx || y >= dy || z >= dz {
            return false;
        }
        let cell = ((z * dy + y) * dx + x) as usize;
        let (a, b) = (self.start[cell] as usize, self.start[cell + 1] as usize);
        self.entries[a..b].iter().any(|&i| {
            let ball = self.balls[i as usize];
            (ball.truncate() - p).length_squared() <= ball.w && accept(i as usize)
        })
    }
}

/// The most grid entries per ball on average: cells widen until the balls fit within it.
const MAX_ENTRIES_PER_BALL: u64 = 27;

/// True if something near ball `b` could hide a photon from it.
fn has_walls(b: &Ball) -> bool {
    b.walls.as_ref().is_some_and(|(_, w, _)| !w.is_empty())
}

/// The cells (per axis, a range) that ball `b` overlaps in the grid at `lo` of `dims` cells
/// `1 / inv` wide, clamped to the grid.
fn span(lo: Vec3, inv: f32, dims: [u32; 3], b: &Ball) -> [std::ops::Range<u32>; 3] {
    // A little wider than the ball: a point on its sphere must not round into the next cell.
    let r = b.radius * (1.0 + 1e-5);
    let a = ((b.centre - r - lo) * inv).floor().max(Vec3::ZERO);
    let z = ((b.centre + r - lo) * inv).floor();
    let r = |a: f32, z: f32, d: u32| (a as u32).min(d - 1)..(z as u32).min(d - 1) + 1;
    [
        r(a.x, z.x, dims[0]),
        r(a.y, z.y, dims[1]),
        r(a.z, z.z, dims[2]),
    ]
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
    /// The mutation size adaptive tracing's chains start from: an earlier pass's last over
    /// nearly the same view (SPPM), or none: 1, anywhere in the cube.
    pub chain_size: Option<f32>,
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
