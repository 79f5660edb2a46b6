//! The running-sum estimates of a list ([`super::List`]): the plain estimate of a query near
//! the list's centre from whole rings counted by their sums and a thin shell measured.

use super::{Key, List, RINGS, SLACK, plain_estimate, ring_of, ring_scale};
use crate::bsdf::Bsdf;
use crate::estimate::sum::UnitSum;
use crate::estimate::{GatherQuery, radiance_of_sum};
use crate::kdtree::Nearest;
use crate::math::Rgb;
use crate::photon::PhotonMap;

impl List {
    /// [`List::estimate`] where fewer than k photons lie within the maximum radius `R` (a
    /// caustic map away from its caustics): the estimate uses all of them, and for a query at
    /// `e` from the centre those are every candidate nearer the centre than `R − e`, none
    /// farther than `R + e`, and the shell between, measured. `None` if k or more are found.
    fn estimate_sparse(
        &mut self,
        map: &PhotonMap,
        bsdf: &Bsdf,
        q: &GatherQuery,
        hint: &mut f32,
    ) -> Option<Rgb> {
        let max_r = q.max_d2.sqrt();
        let e = self.center.distance(q.p);
        if !e.is_finite() {
            return None;
        }
        let slack = 3.0 * SLACK * self.reach;
        let (inner, outer) = (max_r - e - slack, max_r + e + slack);
        if outer >= self.reach * (1.0 - SLACK) {
            return None;
        }
        let (first, lo, hi) = self.rings_between(inner, outer);
        if lo >= q.k {
            return None;
        }
        let mut sum = self.ring_power[first];
        let mut count = lo;
        let mut shell = UnitSum::new(map.max_exponent());
        let inside = |i: usize| {
            let (dx, dy, dz) = (self.xs[i] - q.p.x, self.ys[i] - q.p.y, self.zs[i] - q.p.z);
            dx * dx + dy * dy + dz * dz < q.max_d2
        };
        for i in lo..hi {
            if inside(i) {
                count += 1;
                shell.add_rgbe(self.power[i]);
            }
        }
        if count >= q.k {
            return None;
        }
        match shell.exact() {
            Some(shell) => sum.add_sum(&shell),
            None => (lo..hi)
                .filter(|&i| inside(i))
                .for_each(|i| sum.add_rgbe(self.power[i], 1.0)),
        }
        self.estimated += 1;
        *hint = q.max_d2;
        Some(if count == 0 {
            Rgb::ZERO
        } else {
            radiance_of_sum(map, bsdf, q, &sum, q.max_d2, 1.0)
        })
    }

    /// The rings wholly nearer the centre than `inner` (those below `first`) and the
    /// candidates of the rings from `first` to the last that reaches inside `outer`: `(first,
    /// lo, hi)` with the shell's candidates at `lo..hi` and every candidate before `lo` inside.
    fn rings_between(&self, inner: f32, outer: f32) -> (usize, usize, usize) {
        let per_area = ring_scale(self.reach);
        // Ring j < first holds only d2 with d2 · per_area < j + 1 ≤ inner² · per_area (as
        // floats; the product is monotone), so d2 < inner²; likewise past `last`.
        let first = if inner > 0.0 {
            (((inner * inner) * per_area) as usize).min(RINGS)
        } else {
            0
        };
        let last = ring_of(outer * outer, per_area);
        let (lo, hi) = (self.ring_start[first], self.ring_start[last + 1]);
        (first, lo as usize, hi as usize)
    }

    // ANCHOR: running_sums
    /// The plain estimate (no filter, sphere, no corner fix, no boundary correction) of a query
    /// on the surface the list was made on (the same normal), worked out from the running sums
    /// without selecting all k. The centre's gather radius `r_c` lies in a known ring
    /// `[ρ₀, ρ₁)`; the query's own radius, at `e` from the centre, then lies within
    /// `[ρ₀ − e, ρ₁ + e]`, so every candidate nearer the centre than `ρ₀ − 2e` is among the
    /// query's k nearest and none farther than `ρ₁ + 2e` is: whole rings inside count by their
    /// running sum, only the rings of the shell between are measured and selected. The same
    /// photons and the same exact sum as the search, so the same value, bit for bit; `None`
    /// where this does not apply (the caller then gathers).
    pub(super) fn estimate(
        &mut self,
        map: &PhotonMap,
        bsdf: &Bsdf,
        q: &GatherQuery,
        key: Key,
        hint: &mut f32,
    ) -> Option<Rgb> {
        if self.key != Some(key) || q.n != self.normal || !plain_estimate(q) {
            return None;
        }
        let Some(ring) = self.kth_ring else {
            return if self.sparse {
                self.estimate_sparse(map, bsdf, q, hint)
            } else {
                None
            };
        };
        // The ring's edges: equal areas, so at the square roots of j / RINGS of the reach.
        let edge = |j: usize| self.reach * (j as f32 / RINGS as f32).sqrt();
        let (r0, r1) = (edge(ring), edge(ring + 1));
        let e = self.center.distance(q.p);
        // Every test below fails safe only for a finite distance.
        if !e.is_finite() {
            return None;
        }
        let slack = 3.0 * SLACK * self.reach;
        let (inner, outer) = (r0 - 2.0 * e - slack, r1 + 2.0 * e + slack);
        // The query's radius (at most ρ₁ + e) must lie inside the maximum.
        let max_r = q.max_d2.sqrt();
        if r1 + e + slack >= max_r * (1.0 - SLACK) {
            return None;
        }
        // Where the shell would reach past the list, the shell is the rest of the list, and
        // the answer holds if the query's own k-th nearest candidate lies nearer than every
        // photon not listed (at least `reach − e` away): checked once it is known, below.
        // Farther queries are served so (a list serves about twice as far from its centre).
        let past = outer >= self.reach * (1.0 - SLACK);
        // Only where the check is likely to pass: the centre's own radius, 2e from the reach.
        if past && self.radius + 2.0 * e >= self.reach {
            return None;
        }
        let outer = if past { self.reach } else { outer };
        let (first, lo, hi) = self.rings_between(inner, outer);
        let want = q.k.checked_sub(lo).filter(|&w| w >= 1 && hi - lo >= w)?;
        // Sort keys of distance and place in the list: a 64-bit selection moves half the bytes
        // a key with the photon's index and power would. The search orders equal distances by
        // photon index, which the place does not follow; so where a candidate left out is
        // exactly as far as the want-th, the selection is made again with the index.
        self.shell.clear();
        for i in lo..hi {
            let (dx, dy, dz) = (self.xs[i] - q.p.x, self.ys[i] - q.p.y, self.zs[i] - q.p.z);
            let d2 = dx * dx + dy * dy + dz * dz;
            self.shell
                .push(((d2.to_bits() as u64) << 32) | (i - lo) as u64);
        }
        let (_, nearest, rest) = self.shell.select_nth_unstable(want - 1);
        let kth = *nearest >> 32;
        if rest.iter().any(|&key| key >> 32 == kth) {
            let list = &*self;
            let by_index = |&key: &u64| {
                let i = lo + key as u32 as usize;
                Nearest {
                    d2: f32::from_bits((key >> 32) as u32),
                    index: list.index[i],
                }
                .order_key()
            };
            let mut keyed: Vec<(u64, u64)> = self.shell.iter().map(|k| (by_index(k), *k)).collect();
            keyed.select_nth_unstable(want - 1);
            for (s, (_, k)) in self.shell.iter_mut().zip(keyed) {
                *s = k;
            }
        }
        let r2 = f32::from_bits(kth as u32);
        if past {
            let room = self.reach - e - slack;
            if !(room > 0.0 && r2 < room * room * (1.0 - SLACK)) {
                return None;
            }
        }
        let mut sum = self.ring_power[first];
        let power = |key: &u64| self.power[lo + *key as u32 as usize];
        let mut shell = UnitSum::new(map.max_exponent());
        for key in &self.shell[..want] {
            shell.add_rgbe(power(key));
        }
        match shell.exact() {
            Some(shell) => sum.add_sum(&shell),
            None => self.shell[..want]
                .iter()
                .for_each(|key| sum.add_rgbe(power(key), 1.0)),
        }
        self.estimated += 1;
        *hint = (r2 * crate::estimate::HINT_GROWTH).min(q.max_d2);
        Some(radiance_of_sum(map, bsdf, q, &sum, r2, 1.0))
    }

    // ANCHOR_END: running_sums
}
