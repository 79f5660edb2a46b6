//! What the camera sees, as the photon pass needs to know it: the balls the eye pass gathers
//! photons from (each visible point with the largest radius its search may reach), and the
//! stretch of media its rays march through. A photon path is **visible** when one of its
//! photons lies in them ([`Visible::sees_path`]); adaptive photon tracing
//! ([`super::chain`]) favours such paths, and the photon pass reports the share of each map's
//! photons that lie there ([`Visible::share`]).

use super::record::{PathKind, Photon};
use glam::{Vec3, Vec4};

/// The most cells a [`VisibleSet`]'s grid may have (4 M: 16 MiB of cell starts); beyond it
/// the cells grow, which only lengthens each cell's list.
const MAX_CELLS: u64 = 1 << 22;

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
}

impl VisibleSet {
    /// The set of `balls` (centre, radius); non-finite ones and radius 0 are left out.
    pub fn new(balls: &[(Vec3, f32)]) -> Self {
        let balls: Vec<(Vec3, f32)> = balls
            .iter()
            .copied()
            .filter(|(c, r)| c.is_finite() && r.is_finite() && *r > 0.0)
            .collect();
        if balls.is_empty() {
            return Self::default();
        }
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        let mut r_max = 0.0f32;
        for &(c, r) in &balls {
            lo = lo.min(c);
            hi = hi.max(c);
            r_max = r_max.max(r);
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
        };
        let cells = dims.iter().map(|&d| d as usize).product::<usize>();
        let index: Vec<usize> = balls.iter().map(|(c, _)| set.cell_index(*c)).collect();
        let mut start = vec![0u32; cells + 1];
        for &i in &index {
            start[i + 1] += 1;
        }
        for i in 0..cells {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut out = vec![Vec4::ZERO; balls.len()];
        for (&(c, r), &i) in balls.iter().zip(&index) {
            out[fill[i] as usize] = c.extend(r * r);
            fill[i] += 1;
        }
        set.start = start;
        set.balls = out;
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

    /// True if `p` lies inside one of the balls (on its sphere counts).
    // ANCHOR: sees
    #[inline]
    pub fn contains(&self, p: Vec3) -> bool {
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
                for ball in &self.balls[a as usize..b as usize] {
                    if (ball.truncate() - p).length_squared() <= ball.w {
                        return true;
                    }
                }
            }
        }
        false
    }
    // ANCHOR_END: sees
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
    pub fn sees_path(&self, photons: &[Photon], volume: &[Photon]) -> bool {
        photons.iter().any(|p| self.keeps(p, false)) || volume.iter().any(|p| self.keeps(p, true))
    }
    // ANCHOR_END: sees_path

    /// True if `p` lies in the box of marched media.
    #[inline]
    fn in_media(&self, p: Vec3) -> bool {
        self.volume
            .is_some_and(|(lo, hi)| p.cmpge(lo).all() && p.cmple(hi).all())
    }

    /// True if an estimate could read the photon `p` of a surface map (`volume` false) or a
    /// volume map.
    pub fn sees(&self, p: &Photon, volume: bool) -> bool {
        if volume {
            self.in_media(p.pos())
        } else {
            self.surface.contains(p.pos())
        }
    }

    /// True if an estimate could read photon `p` of a surface (`volume` false) or volume map:
    /// not a direct photon (shadow rays take direct light), and where the camera looks.
    /// Adaptive tracing stores only these: no estimate would read the others.
    #[inline]
    pub fn keeps(&self, p: &Photon, volume: bool) -> bool {
        (self.reads_direct || p.kind() != PathKind::Direct) && self.sees(p, volume)
    }

    /// The share of `photons` an estimate could read (0 for none), direct photons left out
    /// unless estimates read them.
    pub fn share(&self, photons: impl Iterator<Item = Photon>, volume: bool) -> f64 {
        let (mut seen, mut all) = (0u64, 0u64);
        for p in photons.filter(|p| self.reads_direct || p.kind() != PathKind::Direct) {
            all += 1;
            seen += self.sees(&p, volume) as u64;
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
