//! Adaptive photon tracing: Hachisuka and Jensen's robust adaptive photon tracing (2011), a
//! Markov chain over photon paths that spends its work on the paths the camera can see.
//!
//! A photon path is a point `u` of the unit cube of all its random numbers
//! ([`PrimarySample`], read as [`crate::sampler::PathNumbers`]: the light's point, the
//! direction, every bounce's choices). Uniform emission draws `u` independently; most such
//! paths may never come near what the camera sees (light in the next room). Let `V(u)` be 1
//! when one of the path's photons lies where an estimate could read it
//! ([`Visible::sees_path`]) and 0 else. Two chains run side by side:
//!
//! * the **uniform chain** draws a fresh `u` every step and counts how many are visible:
//!   `N_v / N_u` estimates the volume of the visible paths, `∫ V(u) du`;
//! * the **visible chain** walks among visible paths only (its stationary density is
//!   `V(u) / ∫ V`). Each step it first offers to swap with the uniform chain (replica
//!   exchange: accepted exactly when the uniform sample is visible), and otherwise proposes,
//!   half the time each, a mutation `u' = u + d (2ξ − 1)` per coordinate (wrapped into
//!   [0, 1)) or a fresh **tail**: the numbers of segment `b` on drawn anew, those before kept
//!   (`b` uniform in 0 .. [`TAIL_BOUNCES`], whatever the path; a segment is a bounce, or in a
//!   medium a stretch of flight). A tail from past the path's last segment is the path itself:
//!   the chain stays, untraced. Both are symmetric, so either is accepted with probability
//!   `min(1, V(u') / V(u)) = V(u')`.
//!
//! The tail is not in the paper; it is what the door-ajar scenes asked for. Where the light
//! reaches what the camera sees through a gap, the mutation size settles where a mutation of
//! every number still threads the gap about a quarter of the time, a few thousandths of the
//! cube: the chain then creeps. A path that has come through the gap stays visible whatever
//! it does after, so a fresh tail from a later segment is accepted whenever the path came
//! through before it, and moves the camera's photons anywhere in its room. Its photons
//! before `b` are the old path's own, bit for bit: they keep their counts and are not stored
//! again, so a run of tails holds one copy of the shared photons a round (a k-nearest estimate
//! would otherwise find one photon k times).
//!
//! Every step the visible chain's current path is recorded; the photons of a path held for
//! `m` steps are stored once with `m` times their power, and only those an estimate can read
//! ([`Visible::keeps`]): a visible path's photons in the room the camera cannot see would only
//! take up the map. The map's power scale is then
//! `(N_v / N_u) / N_steps` where uniform emission's is `1 / N_paths`: the estimate of
//! `∫ V Φ du` splits into the visible volume times the mean power of visible paths, so the
//! light's power stays exact.
//!
//! The chains are [`CHAINS`] independent pairs with fixed seeds, run in rounds of equal steps
//! and concatenated in chain order: the map is the same for any number of threads. The
//! mutation size `d` adapts toward the acceptance rate 0.234, as in the paper, but once a
//! round and for all chains together, from the round's acceptance over all of them
//! (`ln d ← ln d + 4 (a − 0.234)`); within a round every chain keeps it. The paper adapts
//! each chain after each mutation with vanishing steps `1 / i`; that is exact only in the
//! limit, and in chains a few hundred mutations long (an SPPM pass's) the size followed where
//! each chain stood: a door-ajar view came out 5 % dark with it, within 1 % with a size fixed
//! per round. SPPM starts each pass's chains at the size the last pass ended with.

use super::map::MapKind;
pub use super::primary::PrimarySample;
use super::record::Photon;
use super::trace::trace_with;
use super::visible::Visible;
use crate::geometry::Geometry;
use crate::math::Rng;
use crate::observe::Observer;
use crate::scene::PhotonSettings;
use crate::world::World;
use rayon::prelude::*;

/// Independent chain pairs per map. Fixed (not the thread count), so the map is too; 64 keep
/// 16 cores busy and make each chain's start (its first visible uniform path) a small part of
/// the work.
pub const CHAINS: u32 = 64;

/// The acceptance rate the mutation size adapts toward (the optimum for random-walk
/// proposals, Roberts, Gelman and Gilks 1997, which the paper takes).
pub const TARGET_ACCEPTANCE: f32 = 0.234;

/// The smallest mutation size: below it a chain would barely move.
const MIN_SIZE: f32 = 1e-4;

/// A fresh tail starts at a segment drawn uniformly below this: visible paths seldom bounce
/// more often before they reach what the camera sees, and one past the path's end is the
/// path itself (the chain stays).
pub const TAIL_BOUNCES: u32 = 8;

/// The share of a chain's own proposals that are fresh tails rather than mutations.
const TAIL_SHARE: f32 = 0.5;

/// The next round's mutation size after a round at `size` accepted `rate` of its mutations:
/// `ln d` moves by `4 (rate − 0.234)`, so from `d = 1`, where only about the visible share of
/// mutations is accepted, a few rounds reach the target. Acceptance falls by about 0.2 for
/// each factor e of `d` here, so the gain 4 settles without overshooting.
fn next_size(size: f32, rate: f32) -> f32 {
    (size * (4.0 * (rate - TARGET_ACCEPTANCE)).exp()).clamp(MIN_SIZE, 1.0)
}

/// How a step's proposal came about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Proposal {
    /// The uniform chain's fresh path, offered for exchange.
    Uniform,
    /// A mutation of the visible chain's current path.
    Mutation,
    /// The visible chain's path with its numbers from this segment on drawn anew.
    Tail {
        /// The first segment (a bounce, or in a medium a stretch of flight) whose numbers are
        /// fresh (0: all of them, only the emission kept).
        bounce: u32,
    },
}

/// One proposal of a chain, as the debugger's stepper shows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainStep {
    /// The chain (0 .. [`CHAINS`]).
    pub chain: u32,
    /// The photon path number the proposal was traced as (its observer events carry it).
    pub path: u64,
    /// Uniform sample, mutation or fresh tail.
    pub proposal: Proposal,
    /// The mutation size it was made with (1 for a uniform sample, anywhere in the cube, and
    /// for a fresh tail, whose new numbers may be anywhere).
    pub size: f32,
    /// Whether one of its photons lies where an estimate reads (`V(u') = 1`).
    pub visible: bool,
    /// The acceptance probability `min(1, V(u') / V(u))`.
    pub acceptance: f32,
    /// The uniform number drawn against it.
    pub draw: f32,
    /// Whether the chain moved to it.
    pub accepted: bool,
}

/// What a map's chains did, for reports and the debugger's chart.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChainStats {
    /// Uniform samples drawn (`N_u`).
    pub uniform: u64,
    /// Of them visible (`N_v`).
    pub uniform_visible: u64,
    /// Steps that recorded the visible chain's path (`N_steps`).
    pub steps: u64,
    /// Mutations proposed.
    pub mutations: u64,
    /// Mutations accepted.
    pub accepted: u64,
    /// Fresh tails proposed.
    pub tails: u64,
    /// Fresh tails accepted.
    pub tails_accepted: u64,
    /// Per round: the acceptance rate of its mutations and the mutation size it made them with.
    pub rounds: Vec<(f32, f32)>,
    /// Per round, the steps each chain took.
    pub round_steps: Vec<u32>,
    /// The mutation size the chains ended with: the next round's, had there been one.
    pub end_size: Option<f32>,
}

impl ChainStats {
    /// The estimated share of all paths that are visible, `N_v / N_u`.
    pub fn visible_fraction(&self) -> f64 {
        if self.uniform == 0 {
            0.0
        } else {
            self.uniform_visible as f64 / self.uniform as f64
        }
    }

    /// The map's power scale: `(N_v / N_u) / N_steps` (0 while nothing visible was found).
    pub fn power_scale(&self) -> f32 {
        if self.steps == 0 {
            0.0
        } else {
            (self.visible_fraction() / self.steps as f64) as f32
        }
    }

    /// Paths traced: every uniform sample, mutation and fresh tail.
    pub fn traced(&self) -> u64 {
        self.uniform + self.mutations + self.tails
    }

    /// The fresh tails' acceptance rate over the whole pass.
    pub fn tail_acceptance(&self) -> f64 {
        if self.tails == 0 {
            0.0
        } else {
            self.tails_accepted as f64 / self.tails as f64
        }
    }

    /// The mutations' acceptance rate over the whole pass.
    pub fn acceptance(&self) -> f64 {
        if self.mutations == 0 {
            0.0
        } else {
            self.accepted as f64 / self.mutations as f64
        }
    }
}

/// The visible chain's current path.
struct State {
    u: Vec<f32>,
    photons: Vec<Photon>,
    volume: Vec<Photon>,
    /// Per photon (surface, then volume), the steps recorded on it since it was last stored:
    /// photons a fresh tail shares with the path before it have held longer than the rest.
    held: Vec<u32>,
}

/// One pair of chains: the uniform one (only its random stream) and the visible one.
struct Chain {
    index: u32,
    /// The numbers of the choice between mutation and tail, the mutations and the acceptance
    /// draws.
    draws: Rng,
    state: Option<State>,
    /// This round's mutation size (all chains share it).
    size: f32,
    /// Proposals traced so far (their path numbers).
    proposals: u64,
    /// Photon buffers of paths left behind, refilled by the next proposal: a chain traces
    /// every step and most proposals are dropped, so their allocations are reused.
    spare: (Vec<Photon>, Vec<Photon>),
}

/// What one chain produced in a round.
#[derive(Default)]
struct RoundOut {
    photons: Vec<Photon>,
    volume: Vec<Photon>,
    stats: ChainStats,
}

/// The map's seed-dependent stream domain for chain `chain`'s numbers.
fn domain(map: MapKind) -> u64 {
    0xc4a1_0000 + map.domain()
}

/// What a round's chains all read.
struct Ctx<'a, O: Observer> {
    world: &'a World,
    kind: MapKind,
    settings: &'a PhotonSettings,
    visible: &'a Visible,
    obs: &'a O,
}

impl Chain {
    fn new(index: u32, seed: u64, map: MapKind) -> Self {
        Self {
            index,
            draws: Rng::stream(seed, domain(map), (index as u64) << 40),
            state: None,
            size: 1.0,
            proposals: 0,
            spare: Default::default(),
        }
    }

    /// Traces `numbers` as this chain's next proposal: its surface and volume photons.
    fn trace<O: Observer, const MEDIA: bool>(
        &mut self,
        ctx: &Ctx<'_, O>,
        numbers: &mut PrimarySample,
    ) -> (u64, Vec<Photon>, Vec<Photon>) {
        let path = ((self.index as u64 + 1) << 40) + self.proposals;
        self.proposals += 1;
        let (mut photons, mut volume) = std::mem::take(&mut self.spare);
        photons.clear();
        volume.clear();
        trace_with::<O, MEDIA>(
            ctx.world,
            ctx.kind,
            ctx.settings,
            path,
            numbers,
            ctx.obs,
            &mut photons,
            &mut volume,
        );
        (path, photons, volume)
    }

    /// A fresh random stream for the coordinates proposal number `proposals` draws lazily.
    fn lazy_stream(&self, seed: u64, map: MapKind) -> Rng {
        Rng::stream(
            seed,
            domain(map) + 1,
            ((self.index as u64) << 40) + self.proposals,
        )
    }

    /// Stores the current path's photons where an estimate reads them ([`Visible::keeps`]),
    /// each with the power of the steps it was held for, except the first `shared` surface
    /// and volume photons, which the path moved to has too (they keep their counts).
    fn flush_from(
        &mut self,
        (visible, geometry): (&Visible, &Geometry),
        out: &mut RoundOut,
        shared: (usize, usize),
    ) {
        let Some(s) = &mut self.state else { return };
        let surface = s.photons.len();
        let (held_surface, held_volume) = s.held.split_at_mut(surface);
        for (photons, held, skip, dest, vol) in [
            (&s.photons, held_surface, shared.0, &mut out.photons, false),
            (&s.volume, held_volume, shared.1, &mut out.volume, true),
        ] {
            for (p, h) in photons.iter().zip(held.iter_mut()).skip(skip) {
                if *h > 0 && visible.keeps(geometry, p, vol) {
                    dest.push(p.scaled(*h as f32));
                }
                *h = 0;
            }
        }
    }

    /// Stores every photon of the current path (see [`Chain::flush_from`]).
    fn flush(&mut self, ctx: (&Visible, &Geometry), out: &mut RoundOut) {
        self.flush_from(ctx, out, (0, 0));
    }

    /// The visible chain moves to the path `(u, photons, volume)`: the photons of the one it
    /// leaves are stored, with the steps each was held for, except those the new path begins
    /// with too (a fresh tail's shared first bounces), which carry their counts over.
    fn move_to<O: Observer>(
        &mut self,
        ctx: &Ctx<'_, O>,
        out: &mut RoundOut,
        (u, photons, volume): (Vec<f32>, Vec<Photon>, Vec<Photon>),
    ) {
        let same = |a: &[Photon], b: &[Photon]| a.iter().zip(b).take_while(|(x, y)| x == y).count();
        let shared = self.state.as_ref().map_or((0, 0), |s| {
            (same(&s.photons, &photons), same(&s.volume, &volume))
        });
        self.flush_from((ctx.visible, &ctx.world.geometry), out, shared);
        let mut held = vec![0; photons.len() + volume.len()];
        if let Some(s) = &self.state {
            let n = s.photons.len();
            held[..shared.0].copy_from_slice(&s.held[..shared.0]);
            let v = photons.len();
            held[v..v + shared.1].copy_from_slice(&s.held[n..n + shared.1]);
        }
        let left = self.state.replace(State {
            u,
            photons,
            volume,
            held,
        });
        if let Some(left) = left {
            self.spare = (left.photons, left.volume);
        }
    }

    // ANCHOR: chain_step
    /// Traces the visible chain's own proposal `moved` and moves to it if it is visible
    /// (acceptance `min(1, V(u') / V(u)) = V(u')`).
    fn try_move<O: Observer, const MEDIA: bool>(
        &mut self,
        ctx: &Ctx<'_, O>,
        out: &mut RoundOut,
        (proposal, mut moved): (Proposal, PrimarySample),
    ) {
        let tail = proposal != Proposal::Mutation;
        let (path, photons, volume) = self.trace::<O, MEDIA>(ctx, &mut moved);
        let seen = ctx
            .visible
            .sees_path(&ctx.world.geometry, &photons, &volume);
        let acceptance = if seen { 1.0 } else { 0.0 };
        let draw = self.draws.next_f32();
        let accepted = draw < acceptance;
        if tail {
            out.stats.tails += 1;
        } else {
            out.stats.mutations += 1;
        }
        observe!(ctx.obs.chain_step(
            ctx.kind,
            &ChainStep {
                chain: self.index,
                path,
                proposal,
                size: if tail { 1.0 } else { self.size },
                visible: seen,
                acceptance,
                draw,
                accepted,
            }
        ));
        if accepted {
            if tail {
                out.stats.tails_accepted += 1;
            } else {
                out.stats.accepted += 1;
            }
            self.move_to(ctx, out, (moved.u, photons, volume));
        } else {
            self.spare = (photons, volume);
        }
    }

    /// One step of both chains (see the module).
    fn step<O: Observer, const MEDIA: bool>(&mut self, ctx: &Ctx<'_, O>, out: &mut RoundOut) {
        let seed = ctx.settings.seed;
        // The uniform chain's fresh path, offered to the visible chain in exchange.
        let mut fresh = PrimarySample::fresh(self.lazy_stream(seed, ctx.kind));
        let (path, photons, volume) = self.trace::<O, MEDIA>(ctx, &mut fresh);
        out.stats.uniform += 1;
        let seen = ctx
            .visible
            .sees_path(&ctx.world.geometry, &photons, &volume);
        // The exchange's acceptance, min(1, V(fresh) / V(current)), is 1 exactly when the fresh
        // path is visible (the current one always is): no number is drawn for it.
        observe!(ctx.obs.chain_step(
            ctx.kind,
            &ChainStep {
                chain: self.index,
                path,
                proposal: Proposal::Uniform,
                size: 1.0,
                visible: seen,
                acceptance: if seen { 1.0 } else { 0.0 },
                draw: 0.0,
                accepted: seen,
            }
        ));
        if seen {
            out.stats.uniform_visible += 1;
            self.move_to(ctx, out, (fresh.u, photons, volume));
        } else if let Some(current) = &self.state {
            self.spare = (photons, volume);
            // A mutation or a fresh tail of the current path, kept if it is visible too.
            let lazy = self.lazy_stream(seed, ctx.kind);
            let whole = current.u.len();
            let pick = self.draws.next_f32();
            let (proposal, moved) = if pick < TAIL_SHARE {
                let bounce =
                    ((pick / TAIL_SHARE * TAIL_BOUNCES as f32) as u32).min(TAIL_BOUNCES - 1);
                (
                    Proposal::Tail { bounce },
                    PrimarySample::with_fresh_tail(&current.u, bounce, lazy),
                )
            } else {
                (
                    Proposal::Mutation,
                    PrimarySample::mutated(&current.u, self.size, &mut self.draws, lazy),
                )
            };
            // A tail from past the path's last segment is the path itself: the chain stays.
            if proposal == Proposal::Mutation || moved.u.len() < whole {
                self.try_move::<O, MEDIA>(ctx, out, (proposal, moved));
            }
        }
        if let Some(s) = &mut self.state {
            s.held.iter_mut().for_each(|h| *h += 1);
            out.stats.steps += 1;
        }
    }
    // ANCHOR_END: chain_step
}

/// What the chains of one map's pass stored: surface and volume photons, and their tallies.
pub struct ChainOutput {
    /// Surface photons (powers already times the steps they were held).
    pub photons: Vec<Photon>,
    /// Volume photons, likewise.
    pub volume: Vec<Photon>,
    /// What the chains did; [`ChainStats::power_scale`] is the map's scale.
    pub stats: ChainStats,
    /// True if the emission cap stopped the chains before the target was stored.
    pub capped: bool,
}

/// Runs [`CHAINS`] chain pairs for map `kind` until `target` photons (surface and volume
/// together) are stored or the emission cap's paths are traced; the observer sees every
/// proposal ([`Observer::chain_step`]).
pub fn trace_adaptive<O: Observer, const MEDIA: bool>(
    world: &World,
    kind: MapKind,
    target: usize,
    settings: &PhotonSettings,
    visible: &Visible,
    obs: &O,
    progress: &(dyn Fn(usize) + Sync),
) -> ChainOutput {
    let ctx = Ctx {
        world,
        kind,
        settings,
        visible,
        obs,
    };
    let max_paths = settings.max_paths(target);
    let mut chains: Vec<Chain> = (0..CHAINS)
        .map(|c| Chain::new(c, settings.seed, kind))
        .collect();
    let mut out = ChainOutput {
        photons: Vec::new(),
        volume: Vec::new(),
        stats: ChainStats::default(),
        capped: false,
    };
    let mut stored = 0usize;
    let mut size = visible.chain_size.unwrap_or(1.0).clamp(MIN_SIZE, 1.0);
    while stored < target {
        let traced = out.stats.traced();
        if traced >= max_paths {
            out.capped = true;
            break;
        }
        // Steps per chain this round: what the photons stored per step so far say is left,
        // at least 16 and at most 1024 (the first rounds fewer: 16, 32, 64, ..., so the size
        // adapts early), so the last round overshoots the target by little and the rounds
        // stay a whole function of the seed.
        let most = 16u32 << out.stats.rounds.len().min(6);
        let per_step = if out.stats.steps > 0 {
            stored as f64 / out.stats.steps as f64
        } else {
            0.0
        };
        let left = (target - stored) as f64;
        let steps = if per_step > 0.0 {
            (left / (per_step * CHAINS as f64))
                .ceil()
                .clamp(16.0, most as f64) as u32
        } else {
            most
        };
        let round: Vec<RoundOut> = chains
            .par_iter_mut()
            .map(|c| {
                c.size = size;
                let mut r = RoundOut::default();
                for _ in 0..steps {
                    c.step::<O, MEDIA>(&ctx, &mut r);
                }
                c.flush((visible, &world.geometry), &mut r);
                r
            })
            .collect();
        let (mut accepted, mut mutations) = (0u64, 0u64);
        for r in round {
            stored += r.photons.len() + r.volume.len();
            out.photons.extend_from_slice(&r.photons);
            out.volume.extend_from_slice(&r.volume);
            let s = &mut out.stats;
            s.uniform += r.stats.uniform;
            s.uniform_visible += r.stats.uniform_visible;
            s.steps += r.stats.steps;
            s.mutations += r.stats.mutations;
            s.accepted += r.stats.accepted;
            s.tails += r.stats.tails;
            s.tails_accepted += r.stats.tails_accepted;
            accepted += r.stats.accepted;
            mutations += r.stats.mutations;
        }
        let rate = (mutations > 0).then(|| accepted as f32 / mutations as f32);
        out.stats.rounds.push((rate.unwrap_or(0.0), size));
        out.stats.round_steps.push(steps);
        // While no chain has a visible path to mutate, the size stays.
        if let Some(rate) = rate {
            size = next_size(size, rate);
        }
        out.stats.end_size = Some(size);
        progress(stored.min(target));
    }
    out
}

/// Chain 0 of map `kind`'s pass replayed on its own, exactly as the pass ran it (a chain's
/// steps depend only on its own seed and history, and on the rounds' sizes, which `pass`,
/// the pass's tallies, holds), until `proposals` proposals are traced: the observer sees each
/// proposal's path events, then its [`Observer::chain_step`]. The debugger draws and steps
/// through the chain with it.
pub fn replay_chain<O: Observer>(
    world: &World,
    (kind, pass): (MapKind, &ChainStats),
    settings: &PhotonSettings,
    visible: &Visible,
    proposals: u64,
    obs: &O,
) {
    let ctx = Ctx {
        world,
        kind,
        settings,
        visible,
        obs,
    };
    let mut chain = Chain::new(0, settings.seed, kind);
    let mut out = RoundOut::default();
    for (&(_, size), &steps) in pass.rounds.iter().zip(&pass.round_steps) {
        chain.size = size;
        for _ in 0..steps {
            if chain.proposals >= proposals {
                return;
            }
            chain.step::<O, true>(&ctx, &mut out);
            // Nothing replayed is stored: only the decisions are wanted.
            out.photons.clear();
            out.volume.clear();
        }
    }
}
