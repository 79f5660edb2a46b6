//! The stepper: the algorithm slowed down to one photon, one split, one candidate at a time,
//! each step with a sentence saying what happens and why.
//!
//! [`record`] records (through the core's observer) what the steps show; [`Timeline`] turns the
//! recording into steps; the app draws the current step in the 3D view and the step panel.

mod chain;
mod overlay;
pub mod record;
pub use chain::{chain_text, draw_text};
pub mod ui;

use glam::Vec3;
use photon_core::estimate::Verdict;
use photon_core::math::Rgb;
use photon_core::observe::{BounceEvent, Decision, Rejection};
use photon_core::photon::PathKind;
use record::{PathEvent, QueryEvent, Recording};

/// The phases of the algorithm, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Phase {
    /// A photon leaves a light.
    Emit,
    /// It bounces: Russian roulette, Fresnel.
    Trace,
    /// It is stored at a diffuse surface.
    Store,
    /// The kd-tree is built.
    Balance,
    /// The k-nearest search for the selected pixel.
    Locate,
    /// The radiance estimate from the photons found.
    Estimate,
    /// The pixel's colour from its components.
    Shade,
}

impl Phase {
    /// Every phase, in order.
    pub const ALL: [Phase; 7] = [
        Phase::Emit,
        Phase::Trace,
        Phase::Store,
        Phase::Balance,
        Phase::Locate,
        Phase::Estimate,
        Phase::Shade,
    ];

    /// A label.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Emit => "emit",
            Phase::Trace => "trace",
            Phase::Store => "store",
            Phase::Balance => "balance",
            Phase::Locate => "locate",
            Phase::Estimate => "estimate",
            Phase::Shade => "shade",
        }
    }

    /// The book chapter that explains it (relative to the repository).
    pub fn chapter(self) -> &'static str {
        match self {
            Phase::Emit | Phase::Trace | Phase::Store => {
                "book/src/debugger.md#stepping-through-the-algorithm"
            }
            Phase::Balance | Phase::Locate => "book/src/kdtree.md",
            Phase::Estimate | Phase::Shade => "book/src/debugger.md#the-pixel-inspector",
        }
    }
}

/// What one step shows (indices point into the [`Recording`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shown {
    /// Event `event` of path `path`.
    Path {
        /// Which path.
        path: usize,
        /// Which of its events.
        event: usize,
    },
    /// The first `count` splits of the build are done; the last one is the current one.
    Splits {
        /// Splits done.
        count: usize,
    },
    /// The first `count` events of the search are done.
    Search {
        /// Events done.
        count: usize,
    },
    /// The first `count` estimate terms are summed (`terms + 1`: the division too).
    Terms {
        /// Terms summed.
        count: usize,
    },
    /// Which photons near the point were rejected and why.
    Verdicts,
    /// Component `index` of the pixel (the last: the total).
    Component {
        /// Index into the recorded components.
        index: usize,
    },
}

/// One step: its phase, what it shows and the sentence that says what happens.
#[derive(Clone, Debug)]
pub struct Step {
    /// The phase.
    pub phase: Phase,
    /// What it shows.
    pub shown: Shown,
    /// One or two sentences.
    pub text: String,
}

fn v3(v: Vec3) -> String {
    format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
}

fn rgb(v: Rgb) -> String {
    format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z)
}

/// Search levels stepped one split at a time; deeper levels are one step each.
const SPLIT_BY_SPLIT: u32 = 4;

/// The recording as a list of steps.
#[derive(Clone, Debug, Default)]
pub struct Timeline {
    /// The recording the steps refer to.
    pub recording: Recording,
    /// The steps, in order.
    pub steps: Vec<Step>,
}

impl Timeline {
    /// Builds the steps of `recording`.
    pub fn new(recording: Recording) -> Self {
        let mut steps = Vec::new();
        for (p, events) in recording.paths.iter().enumerate() {
            path_steps(p, events, &mut steps);
            if let Some(c) = recording.chain.get(p) {
                steps.push(Step {
                    phase: Phase::Trace,
                    shown: Shown::Path {
                        path: p,
                        event: events.len().saturating_sub(1),
                    },
                    text: chain_text(c),
                });
            }
        }
        if let Some(b) = &recording.build {
            steps.push(Step {
                phase: Phase::Balance,
                shown: Shown::Splits { count: 0 },
                text: format!(
                    "Balance the {} ({} photons) into a kd-tree: split at the median on the longest \
                     axis of the photons' bounding box, then do the same on each half. The median \
                     becomes the node; the array ends up in order, every subtree one contiguous run.",
                    b.label, b.len
                ),
            });
            let mut i = 0;
            while i < b.splits.len() {
                let s = b.splits[i];
                if s.depth < SPLIT_BY_SPLIT {
                    let cells = b.cells(i + 1);
                    let cell = cells
                        .iter()
                        .find(|c| c.split.is_some_and(|(_, _, m)| m == s.node));
                    let (lo, hi) = cell.map_or((0, 0), |c| c.range);
                    let ext = s.bounds.1 - s.bounds.0;
                    steps.push(Step {
                        phase: Phase::Balance,
                        shown: Shown::Splits { count: i + 1 },
                        text: format!(
                            "Depth {}: the cell of photons {lo}..{hi} ({} photons) is longest along {} \
                             ({:.3} of {:.3} × {:.3} × {:.3}), so it is split there at the median \
                             photon #{}, {} = {:.3}: {} photons go left, {} right.",
                            s.depth,
                            hi - lo,
                            ["x", "y", "z"][s.axis],
                            ext[s.axis],
                            ext.x,
                            ext.y,
                            ext.z,
                            s.node,
                            ["x", "y", "z"][s.axis],
                            s.median[s.axis],
                            s.node - lo,
                            hi - s.node - 1
                        ),
                    });
                    i += 1;
                } else {
                    let d = s.depth;
                    let n = b.splits[i..].iter().take_while(|t| t.depth == d).count();
                    i += n;
                    steps.push(Step {
                        phase: Phase::Balance,
                        shown: Shown::Splits { count: i },
                        text: format!(
                            "Depth {d}: {n} cells split at their medians, the same way, in parallel."
                        ),
                    });
                }
            }
            steps.push(Step {
                phase: Phase::Balance,
                shown: Shown::Splits {
                    count: b.splits.len(),
                },
                text: format!(
                    "Deeper levels go on until runs of at most {} photons are left: those are not \
                     split, the search scans them. (Recorded here to depth {}.)",
                    photon_core::kdtree::BUCKET,
                    b.splits.last().map_or(0, |s| s.depth + 1)
                ),
            });
        }
        if let Some(px) = &recording.pixel {
            search_steps(px, &mut steps);
            estimate_steps(px, &mut steps);
        }
        Self { recording, steps }
    }

    /// The index of the first step of `phase`.
    pub fn first_of(&self, phase: Phase) -> Option<usize> {
        self.steps.iter().position(|s| s.phase == phase)
    }

    /// The index of the last step of `phase`.
    pub fn last_of(&self, phase: Phase) -> Option<usize> {
        self.steps.iter().rposition(|s| s.phase == phase)
    }
}

fn path_steps(p: usize, events: &[PathEvent], steps: &mut Vec<Step>) {
    for (i, e) in events.iter().enumerate() {
        let (phase, text) = match e {
            PathEvent::Emit {
                light,
                origin,
                dir,
                power,
            } => (
                Phase::Emit,
                format!(
                    "Photon path {p} leaves light {light} at {} heading {}, with power {}. The light \
                     is picked in proportion to its power, the point uniformly on it, the direction \
                     by its emission profile.",
                    v3(*origin),
                    v3(*dir),
                    rgb(*power)
                ),
            ),
            PathEvent::Decide { decision, .. } => (Phase::Trace, decision_text(decision)),
            PathEvent::Bounce { point, event } => (Phase::Trace, bounce_text(*point, *event)),
            PathEvent::Store { map, photon } => (
                Phase::Store,
                format!(
                    "It lands on a diffuse surface at {} and is stored in the {} map as {} photon \
                     (bounce {}): position, power (RGBE), incoming direction and the surface \
                     normal (drawn) in 24 bytes.",
                    v3(photon.pos()),
                    map.name(),
                    match photon.kind() {
                        PathKind::Indirect => "an indirect",
                        k => {
                            if k == PathKind::Direct {
                                "a direct"
                            } else {
                                "a caustic"
                            }
                        }
                    },
                    photon.bounce()
                ),
            ),
        };
        steps.push(Step {
            phase,
            shown: Shown::Path { path: p, event: i },
            text,
        });
    }
}

/// What a random choice on a photon path means, in words.
fn decision_text(decision: &Decision) -> String {
    match *decision {
        Decision::Roulette { diffuse, glossy, u } => {
            if u < diffuse {
                format!(
                    "Russian roulette: u = {u:.3} < P(bounce) = {diffuse:.3} (the mean \
                     albedo), so the photon survives; its power is scaled by albedo / P, \
                     which keeps the estimate unbiased."
                )
            } else if u < diffuse + glossy {
                format!(
                    "Russian roulette: {diffuse:.3} ≤ u = {u:.3} < {:.3}: a glossy bounce.",
                    diffuse + glossy
                )
            } else {
                format!(
                    "Russian roulette: u = {u:.3} ≥ P(bounce) = {:.3}: the photon is \
                     absorbed. Survivors carry the power absorbed ones lose.",
                    diffuse + glossy
                )
            }
        }
        Decision::Fresnel {
            reflectance,
            u,
            total_internal,
        } => {
            if total_internal {
                "Glass, from inside at a grazing angle: total internal reflection — no \
                 refracted direction exists, the photon is reflected."
                    .to_string()
            } else if u < reflectance {
                format!(
                    "Glass: Fresnel reflectance F = {reflectance:.3} at this angle; \
                     u = {u:.3} < F, so the photon is reflected."
                )
            } else {
                format!(
                    "Glass: Fresnel reflectance F = {reflectance:.3} at this angle; \
                     u = {u:.3} ≥ F, so the photon is refracted (Snell's law)."
                )
            }
        }
    }
}

/// What happened to a photon at `point`, in words.
fn bounce_text(point: Vec3, event: BounceEvent) -> String {
    match event {
        BounceEvent::Diffuse => {
            format!(
                "At {} it bounces diffusely (cosine-distributed).",
                v3(point)
            )
        }
        BounceEvent::Reflect => format!("At {} it is reflected.", v3(point)),
        BounceEvent::Refract => format!("At {} it is refracted.", v3(point)),
        BounceEvent::Scatter => format!(
            "At {} it collides with the medium and scatters (phase function).",
            v3(point)
        ),
        BounceEvent::Absorb => {
            format!("At {} the path ends: absorbed.", v3(point))
        }
        BounceEvent::Escape => "It leaves the scene.".to_string(),
        BounceEvent::BackFace => {
            format!(
                "At {} it hits the black back of a one-sided surface.",
                v3(point)
            )
        }
        BounceEvent::MaxDepth => "The path reached the depth limit.".to_string(),
    }
}

fn search_steps(px: &record::PixelRecording, steps: &mut Vec<Step>) {
    let q = &px.query;
    steps.push(Step {
        phase: Phase::Locate,
        shown: Shown::Search { count: 0 },
        text: format!(
            "Pixel {:?}: find the k = {} nearest indirect photons to {} within radius {:.3}. The \
             search descends toward the point, testing each median it passes, and keeps the far \
             side of each split for later.",
            px.pixel,
            q.k,
            v3(q.p),
            q.max_d2.sqrt()
        ),
    });
    let mut i = 0;
    while i < px.events.len() {
        let e = px.events[i];
        let mut count = i + 1;
        let text = match e {
            QueryEvent::Visit { node, d2 } => match px.events.get(i + 1) {
                Some(QueryEvent::Accept { node: n2, r2, .. }) if *n2 == node => {
                    count = i + 2;
                    format!(
                        "Photon #{node} is {:.4} away, inside the radius: a candidate. Radius now \
                         {:.4}{}.",
                        d2.sqrt(),
                        r2.sqrt(),
                        if *r2 < q.max_d2 {
                            " (the k-th nearest so far)"
                        } else {
                            ""
                        }
                    )
                }
                Some(QueryEvent::Reject { node: n2, reason }) if *n2 == node => {
                    count = i + 2;
                    match reason {
                        Rejection::Normal => format!(
                            "Photon #{node} is {:.4} away, inside the radius, but its stored normal \
                             disagrees with the surface's: rejected by the corner fix.",
                            d2.sqrt()
                        ),
                        Rejection::Wall => format!(
                            "Photon #{node} is {:.4} away, inside the radius, but a surface \
                             crosses the line from the shaded point to it: behind a wall, \
                             rejected by the visibility test.",
                            d2.sqrt()
                        ),
                    }
                }
                _ => format!(
                    "Photon #{node} is {:.4} away: outside the radius.",
                    d2.sqrt()
                ),
            },
            QueryEvent::Prune {
                len, plane_d2, r2, ..
            } => format!(
                "Skip a subtree of {len} photons: its splitting plane is {:.4} away, farther than \
                 the radius {:.4}, so nothing in it can be closer.",
                plane_d2.sqrt(),
                r2.sqrt()
            ),
            QueryEvent::Accept { node, d2, r2 } => format!(
                "Photon #{node} ({:.4} away) becomes a candidate; radius now {:.4}.",
                d2.sqrt(),
                r2.sqrt()
            ),
            QueryEvent::Reject { node, .. } => {
                format!("Photon #{node}: rejected by the corner fix.")
            }
        };
        steps.push(Step {
            phase: Phase::Locate,
            shown: Shown::Search { count },
            text,
        });
        i = count;
    }
    steps.push(Step {
        phase: Phase::Locate,
        shown: Shown::Search {
            count: px.events.len(),
        },
        text: format!(
            "Done: {} photons found; the gather radius is the distance to the farthest of them, \
             {:.4}. {} distances tested, {} subtrees skipped.",
            px.found.len(),
            px.estimate.r2.sqrt(),
            px.events
                .iter()
                .filter(|e| matches!(e, QueryEvent::Visit { .. }))
                .count(),
            px.events
                .iter()
                .filter(|e| matches!(e, QueryEvent::Prune { .. }))
                .count()
        ),
    });
}

fn estimate_steps(px: &record::PixelRecording, steps: &mut Vec<Step>) {
    let e = &px.estimate;
    let s = &px.sphere;
    steps.push(Step {
        phase: Phase::Estimate,
        shown: Shown::Verdicts,
        text: format!(
            "Around the point: {} photons used, {} from behind the surface and {} behind a wall \
             (both counted in k, adding nothing), {} rejected because their normal disagrees, {} \
             of another path kind, {} outside the radius.",
            s.count(Verdict::Used),
            s.count(Verdict::WrongSide),
            s.count(Verdict::BehindWall),
            s.count(Verdict::NormalDisagrees),
            s.count(Verdict::OtherKind),
            s.count(Verdict::OutsideRadius)
        ),
    });
    let mut sum = Rgb::ZERO;
    for (i, t) in e.terms.iter().enumerate() {
        sum += t.power * t.weight;
        steps.push(Step {
            phase: Phase::Estimate,
            shown: Shown::Terms { count: i + 1 },
            text: format!(
                "Photon #{} at {:.4} ({:.0} % of r): weight {:.3}{}; power {}; running Σ Φ w = {}.",
                t.index,
                t.d2.sqrt(),
                100.0 * (t.d2 / e.r2.max(1e-30)).sqrt(),
                t.weight,
                if t.weight == 0.0 {
                    " (arrives from behind)"
                } else {
                    ""
                },
                rgb(t.power),
                rgb(sum)
            ),
        });
    }
    steps.push(Step {
        phase: Phase::Estimate,
        shown: Shown::Terms {
            count: e.terms.len() + 1,
        },
        text: if e.cover == 1.0 {
            format!(
                "L = f_r · Σ Φ w / (N_emitted · N_w · π r²) = {} · {} · {:.3e} / ({:.3} · π · {:.5}) = {}.",
                rgb(e.brdf),
                rgb(e.weighted_power),
                e.power_scale,
                e.normalization,
                e.r2,
                rgb(e.value)
            )
        } else {
            // The boundary correction, or a wall that hid photons, divides by the part c of the
            // disc the counted photons cover.
            format!(
                "L = f_r · Σ Φ w / (N_emitted · N_w · π r² · c) = {} · {} · {:.3e} / ({:.3} · π · {:.5} · {:.3}) = {} (c: the part of the disc the photons cover).",
                rgb(e.brdf),
                rgb(e.weighted_power),
                e.power_scale,
                e.normalization,
                e.r2,
                e.cover,
                rgb(e.value)
            )
        },
    });
    for (i, (c, v)) in px.components.iter().enumerate().skip(1) {
        let what = match c {
            photon_core::scene::Component::Direct => {
                "direct light, from shadow rays toward the lights"
            }
            photon_core::scene::Component::Specular => {
                "specular: mirror and glass, traced on to the next surface"
            }
            photon_core::scene::Component::Caustic => "caustics, from the caustic map",
            photon_core::scene::Component::Indirect => {
                "indirect light, from the global map (the estimate above, averaged over the samples)"
            }
            photon_core::scene::Component::All => "all",
        };
        steps.push(Step {
            phase: Phase::Shade,
            shown: Shown::Component { index: i },
            text: format!("{} = {}: {what}.", c.name(), rgb(*v)),
        });
    }
    if let Some((_, all)) = px.components.first() {
        let parts: Rgb = px.components.iter().skip(1).map(|(_, v)| *v).sum();
        steps.push(Step {
            phase: Phase::Shade,
            shown: Shown::Component { index: 0 },
            text: format!(
                "The pixel: {} (the components add up to {}).",
                rgb(*all),
                rgb(parts)
            ),
        });
    }
}
