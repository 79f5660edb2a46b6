//! The inspector's recorder: an observer that keeps every camera path the eye pass reports —
//! its parts, their weights, the surfaces met, the terms added, the estimates made and the
//! stretches of medium marched — and what a recorded path adds to each component.

use crate::estimate::GatherQuery;
use crate::math::Rgb;
use crate::observe::{EyeEvent, EyeStep, EyeTerm, Observer, Rejection};
use crate::photon::MapKind;
use glam::{DVec3, Vec3};
use std::sync::Mutex;

/// A gather the eye pass made, as the observer saw it.
#[derive(Clone, Debug)]
pub(super) struct Gathered {
    pub(super) map: MapKind,
    /// Photons visited, taken as candidates and rejected by the query.
    pub(super) counts: [u64; 3],
    pub(super) query: GatherQuery,
    pub(super) hint: f32,
    pub(super) found: usize,
    pub(super) r2: f32,
    pub(super) value: Rgb,
}

/// A stretch of medium the eye pass marched.
#[derive(Clone, Debug)]
pub(super) struct Marched {
    /// How many surfaces the part had met before this stretch (a medium boundary crossed
    /// first is one).
    pub(super) after_hits: usize,
    pub(super) medium: u32,
    pub(super) origin: Vec3,
    pub(super) dir: Vec3,
    pub(super) t_end: f32,
    pub(super) steps: u32,
    pub(super) transmittance: Rgb,
}

/// One part of a recorded camera path (see [`crate::observe::EyeStep`]).
#[derive(Clone, Debug, Default)]
pub(super) struct Part {
    pub(super) step: Option<EyeStep>,
    pub(super) weight: Rgb,
    pub(super) children: Vec<usize>,
    pub(super) hits: Vec<(u32, Vec3, glam::Vec2, Vec3, EyeEvent)>,
    pub(super) terms: Vec<(EyeTerm, Rgb)>,
    pub(super) gathers: Vec<Gathered>,
    pub(super) media: Vec<Marched>,
}

/// A recorded camera path: its parts, the first one the root.
pub(super) type Path = Vec<Part>;

/// What the recorder keeps while a sample is traced.
#[derive(Default)]
pub(super) struct Recording {
    pub(super) parts: Path,
    pub(super) stack: Vec<usize>,
    /// The gather under way: its map, query and hint, and photons visited, taken as
    /// candidates and rejected so far.
    pub(super) pending: Option<(MapKind, GatherQuery, f32, [u64; 3])>,
}

impl Recording {
    /// The part being traced now (the root between parts).
    fn top(&mut self) -> &mut Part {
        let i = *self.stack.last().unwrap_or(&0);
        &mut self.parts[i]
    }

    /// Counts one photon of the gather under way as visited (0), a candidate (1) or
    /// rejected (2).
    fn count(&mut self, which: usize) {
        if let Some(p) = &mut self.pending {
            p.3[which] += 1;
        }
    }
}

/// The observer the inspector traces with: it records every camera path's parts and terms.
#[derive(Default)]
pub(super) struct EyeRecorder(Mutex<Recording>);

impl EyeRecorder {
    fn with(&self, f: impl FnOnce(&mut Recording)) {
        // A poisoned lock only means an earlier sample panicked; the recording goes on.
        let mut r = self.0.lock().unwrap_or_else(|e| e.into_inner());
        f(&mut r);
    }

    /// Starts recording a new camera sample.
    pub(super) fn begin(&self) {
        self.with(|r| {
            *r = Recording {
                parts: vec![Part {
                    weight: Rgb::ONE,
                    ..Default::default()
                }],
                stack: vec![0],
                pending: None,
            }
        });
    }

    /// The sample just traced.
    pub(super) fn take(&self) -> Path {
        let mut out = Vec::new();
        self.with(|r| out = std::mem::take(&mut r.parts));
        out
    }
}

impl Observer for EyeRecorder {
    fn visit(&self, _: usize, _: f32) {
        self.with(|r| r.count(0));
    }
    fn accept(&self, _: usize, _: f32, _: f32) {
        self.with(|r| r.count(1));
    }
    fn reject(&self, _: usize, _: Rejection) {
        self.with(|r| r.count(2));
    }
    fn gather_query(&self, map: MapKind, q: &GatherQuery, hint: f32) {
        self.with(|r| r.pending = Some((map, *q, hint, [0; 3])));
    }
    fn estimate(&self, map: MapKind, _: Vec3, r2: f32, count: usize, value: Rgb) {
        self.with(|r| match r.pending.take() {
            Some((m, query, hint, counts)) if m == map => r.top().gathers.push(Gathered {
                map,
                counts,
                query,
                hint,
                found: count,
                r2,
                value,
            }),
            _ => {}
        });
    }
    fn eye_enter(&self, step: EyeStep, weight: Rgb) {
        self.with(|r| {
            let id = r.parts.len();
            r.top().children.push(id);
            r.parts.push(Part {
                step: Some(step),
                weight,
                ..Default::default()
            });
            r.stack.push(id);
        });
    }
    fn eye_leave(&self) {
        self.with(|r| {
            if r.stack.len() > 1 {
                r.stack.pop();
            }
        });
    }
    fn eye_hit(&self, shape: u32, point: Vec3, uv: glam::Vec2, wo: Vec3, event: EyeEvent) {
        self.with(|r| r.top().hits.push((shape, point, uv, wo, event)));
    }
    fn eye_medium(&self, medium: u32, o: Vec3, dir: Vec3, t_end: f32, steps: u32, tr: Rgb) {
        self.with(|r| {
            let top = r.top();
            top.media.push(Marched {
                after_hits: top.hits.len(),
                medium,
                origin: o,
                dir,
                t_end,
                steps,
                transmittance: tr,
            });
        });
    }
    fn eye_term(&self, term: EyeTerm, value: Rgb) {
        self.with(|r| r.top().terms.push((term, value)));
    }
}

/// The components a term counts toward: anything seen through a mirror or glass is specular,
/// anything brought back along a glossy lobe indirect, else the term's own kind.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Context {
    Primary,
    Specular,
    Indirect,
}

/// Index in `[direct, specular, caustic, indirect]`.
pub(super) fn component_of(term: EyeTerm, ctx: Context) -> usize {
    match ctx {
        Context::Specular => 1,
        Context::Indirect => 3,
        Context::Primary => match term {
            EyeTerm::Emitted | EyeTerm::Direct | EyeTerm::Single { .. } => 0,
            EyeTerm::Caustic | EyeTerm::VolumeCaustic { .. } => 2,
            EyeTerm::Indirect | EyeTerm::Gathered | EyeTerm::Multiple { .. } => 3,
        },
    }
}

pub(super) fn dvec(c: Rgb) -> DVec3 {
    DVec3::new(c.x as f64, c.y as f64, c.z as f64)
}

/// A recorded sample's radiance by component, each term times the weights of the parts it
/// lies in (in f64, so the sum differs from the render's own only by the render's rounding).
pub(super) fn components(path: &Path) -> [DVec3; 4] {
    fn walk(path: &Path, i: usize, w: DVec3, ctx: Context, out: &mut [DVec3; 4]) {
        let part = &path[i];
        for (term, v) in &part.terms {
            out[component_of(*term, ctx)] += w * dvec(*v);
        }
        for &c in &part.children {
            let child = &path[c];
            let ctx = match (child.step, ctx) {
                (Some(EyeStep::Reflect | EyeStep::Refract), _) => Context::Specular,
                (Some(EyeStep::Glossy), Context::Primary) => Context::Indirect,
                (_, ctx) => ctx,
            };
            walk(path, c, w * dvec(child.weight), ctx, out);
        }
    }
    let mut out = [DVec3::ZERO; 4];
    if !path.is_empty() {
        walk(path, 0, DVec3::ONE, Context::Primary, &mut out);
    }
    out
}

/// The sum of a part's terms of the kinds `want` accepts, with the weights of its subtree.
pub(super) fn weighted_sum(path: &Path, i: usize, want: &dyn Fn(EyeTerm) -> bool) -> Rgb {
    let part = &path[i];
    let mut l: Rgb = part
        .terms
        .iter()
        .filter(|(t, _)| want(*t))
        .map(|(_, v)| *v)
        .sum();
    for &c in &part.children {
        l += path[c].weight * weighted_sum(path, c, want);
    }
    l
}
