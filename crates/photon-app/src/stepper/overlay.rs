//! What the stepper draws in the 3D view at the current step: the photon paths up to the
//! current event, the kd-tree's splits so far, the search's tested photons and skipped
//! subtrees, the estimate's photons and weights, the pixel's eye path.

use super::Shown;
use super::record::{PathEvent, QueryEvent, Recording};
use super::ui::{BRIGHT, DIM, Stepper};
use crate::view3d::gpu::FlatVertex;
use crate::view3d::{cross, line, palette, sphere_circles, split_plane};
use glam::Vec3;
use photon_core::observe::BounceEvent;
use photon_core::photon::PathKind;

impl Stepper {
    /// What the current step draws in the 3D view.
    pub fn overlay(&self, scene_size: f32) -> Vec<FlatVertex> {
        let mut v = Vec::new();
        let (Some(t), Some(step)) = (&self.timeline, self.current()) else {
            return v;
        };
        let rec = &t.recording;
        let mark = scene_size * 0.006;
        match step.shown {
            Shown::Path { path, event } => paths(&mut v, rec, path, event, scene_size, mark),
            Shown::Splits { count } => splits(&mut v, rec, count, mark),
            Shown::Search { count } => self.search(&mut v, rec, count, mark),
            Shown::Verdicts | Shown::Terms { .. } => self.estimate(&mut v, rec, step.shown),
            Shown::Component { .. } => {
                let mut a = self.camera_eye;
                for p in &self.eye_path {
                    line(&mut v, a, *p, BRIGHT);
                    cross(&mut v, *p, mark, BRIGHT);
                    a = *p;
                }
            }
        }
        v
    }

    /// The search up to event `count`: the query point and radius, each tested photon (the
    /// current one large), those the corner fix rejected, the subtrees skipped.
    fn search(&self, v: &mut Vec<FlatVertex>, rec: &Recording, count: usize, mark: f32) {
        if let Some(px) = &rec.pixel {
            let (cands, r2) = self.candidates();
            let q = &px.query;
            cross(v, q.p, mark * 2.0, BRIGHT);
            sphere_circles(v, q.p, q.n, r2.sqrt(), BRIGHT);
            let offset = self
                .maps
                .as_ref()
                .and_then(|m| m.global.as_ref())
                .and_then(|m| m.part(PathKind::Indirect))
                .map_or(0, |p| p.offset as usize);
            let small = r2.sqrt() * 0.03;
            let mut accepted = std::collections::HashSet::new();
            for (n, _) in &cands {
                accepted.insert(*n);
            }
            for (i, e) in px.events[..count.min(px.events.len())].iter().enumerate() {
                let current = i + 1 == count || i + 2 == count;
                match *e {
                    QueryEvent::Visit { node, .. } => {
                        if let Some(p) = px.positions.get(&node) {
                            let c = if accepted.contains(&node) {
                                palette::verdict(photon_core::estimate::Verdict::Used)
                            } else {
                                DIM
                            };
                            cross(
                                v,
                                *p,
                                if current { small * 3.0 } else { small },
                                if current { BRIGHT } else { c },
                            );
                        }
                    }
                    QueryEvent::Reject { node, .. } => {
                        if let Some(p) = px.positions.get(&node) {
                            cross(
                                v,
                                *p,
                                small,
                                palette::verdict(photon_core::estimate::Verdict::NormalDisagrees),
                            );
                        }
                    }
                    QueryEvent::Prune { node, len, .. } => {
                        if let Some(tree) = self.tree()
                            && node >= offset
                            && let Some(c) = tree.cell_of((node - offset, node - offset + len))
                        {
                            let col = if current { BRIGHT } else { [150, 60, 60, 255] };
                            box_lines(v, c.bounds, col);
                        }
                    }
                    QueryEvent::Accept { .. } => {}
                }
            }
        }
    }

    /// The estimate: every photon's verdict, or the terms summed so far with their weights.
    fn estimate(&self, v: &mut Vec<FlatVertex>, rec: &Recording, shown: Shown) {
        if let Some(px) = &rec.pixel {
            let e = &px.estimate;
            let r = e.r2.sqrt();
            sphere_circles(v, px.query.p, px.query.n, r, BRIGHT);
            let small = r * 0.04;
            if let Shown::Terms { count } = shown {
                let positions = self.maps.as_ref().and_then(|m| m.global.as_ref());
                for (i, t) in e.terms.iter().enumerate().take(count) {
                    if let Some(map) = positions {
                        let p = map.photon(t.index).pos();
                        let g = (60.0 + 195.0 * t.weight.clamp(0.0, 1.0)) as u8;
                        let c = if i + 1 == count {
                            BRIGHT
                        } else {
                            [40, g, 60, 255]
                        };
                        cross(v, p, if i + 1 == count { small * 2.0 } else { small }, c);
                    }
                }
            } else {
                for p in &px.sphere.photons {
                    cross(v, p.position, small, palette::verdict(p.verdict));
                }
            }
        }
    }
}

/// The photon paths up to event `event` of path `path` (earlier paths dimmed, the current event
/// marked).
fn paths(
    v: &mut Vec<FlatVertex>,
    rec: &Recording,
    path: usize,
    event: usize,
    scene_size: f32,
    mark: f32,
) {
    for (p, events) in rec.paths.iter().enumerate().take(path + 1) {
        let upto = if p == path { event + 1 } else { events.len() };
        let color_of = |e: BounceEvent| {
            if p == path { palette::event(e) } else { DIM }
        };
        let mut last: Option<Vec3> = None;
        for (i, e) in events.iter().take(upto).enumerate() {
            let current = p == path && i == event;
            match e {
                PathEvent::Emit { origin, dir, .. } => {
                    if current {
                        cross(v, *origin, mark * 2.0, palette::STORE);
                        line(v, *origin, *origin + *dir * scene_size * 0.08, BRIGHT);
                    }
                    last = Some(*origin);
                }
                PathEvent::Decide { point, .. } => {
                    if let Some(a) = last
                        && a != *point
                    {
                        line(v, a, *point, if p == path { BRIGHT } else { DIM });
                    }
                    if current {
                        cross(v, *point, mark * 2.0, BRIGHT);
                    }
                    last = Some(*point);
                }
                PathEvent::Store { photon, .. } => {
                    let at = photon.pos();
                    if let Some(a) = last
                        && a != at
                    {
                        line(v, a, at, if p == path { BRIGHT } else { DIM });
                    }
                    cross(v, at, mark, palette::STORE);
                    if p == path {
                        line(
                            v,
                            at,
                            at + photon.normal() * scene_size * 0.05,
                            palette::STORE,
                        );
                    }
                    last = Some(at);
                }
                PathEvent::Bounce { point, event: ev } => {
                    let to = if *ev == BounceEvent::Escape {
                        let a = last.unwrap_or(*point);
                        a + (*point - a).normalize_or_zero() * scene_size * 0.3
                    } else {
                        *point
                    };
                    if let Some(a) = last
                        && a != to
                    {
                        line(v, a, to, color_of(*ev));
                    }
                    if current {
                        cross(v, to, mark * 2.0, palette::event(*ev));
                    }
                    last = Some(to);
                }
            }
        }
    }
}

/// The kd-tree's first `count` splits: every cell's split plane, the current cell and median.
fn splits(v: &mut Vec<FlatVertex>, rec: &Recording, count: usize, mark: f32) {
    if let Some(b) = &rec.build {
        box_lines(v, b.bounds, DIM);
        let cells = b.cells(count);
        for c in &cells {
            split_plane(v, c, palette::level(c.depth));
        }
        if let Some(s) = count.checked_sub(1).and_then(|i| b.splits.get(i))
            && let Some(c) = cells
                .iter()
                .find(|c| c.split.is_some_and(|(_, _, m)| m == s.node))
            && s.depth < super::SPLIT_BY_SPLIT
        {
            box_lines(v, c.bounds, BRIGHT);
            cross(v, s.median, mark * 2.0, BRIGHT);
        }
    }
}

fn box_lines(out: &mut Vec<FlatVertex>, (lo, hi): (Vec3, Vec3), color: [u8; 4]) {
    crate::view3d::box_lines(out, lo, hi, color);
}
