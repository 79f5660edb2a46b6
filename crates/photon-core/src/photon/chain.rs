//! Adaptive photon tracing: Hachisuka and Jensen's robust adaptive photon tracing (2011), a
//! Markov chain over photon paths that spends its work on the paths the camera can see.
//!
//! A photon path is a point `u` of the unit cube of all its random numbers ([`PathNumbers`]:
//! the light's point, the direction, every bounce's choices). Uniform emission draws `u`
//! independently; most such paths may never come near what the camera sees (light in the next
//! room). Let `V(u)` be 1 when one of the path's photons lies where an estimate could read it
//! ([`Visible::sees_path`]) and 0 else. Two chains run side by side:
//!
//! * the **uniform chain** draws a fresh `u` every step and counts how many are visible:
//!   `N_v / N_u` estimates the volume of the visible paths, `∫ V(u) du`;
//! * the **visible chain** walks among visible paths only (its stationary density is
//!   `V(u) / ∫ V`). Each step it first offers to swap with the uniform chain (replica
//!   exchange: accepted exactly when the uniform sample is visible), and otherwise proposes a
//!   mutation `u' = u + d (2ξ − 1)` per coordinate (wrapped into [0, 1)), symmetric, so it
//!   is accepted with probability `min(1, V(u') / V(u)) = V(u')`.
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
use super::record::Photon;
use super::trace::trace_with;
use super::visible::Visible;
use crate::geometry::Geometry;
use crate::math::Rng;
use crate::observe::Observer;
use crate::sampler::PathNumbers;
use crate::scene::PhotonSettings;
use crate::world::World;
use glam::Vec2;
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

/// The next round's mutation size after a round at `size` accepted `rate` of its mutations:
/// `ln d` moves by `4 (rate − 0.234)`, so from `d = 1`, where only about the visible share of
/// mutations is accepted, a few rounds reach the target. Acceptance falls by about 0.2 for
/// each factor e of `d` here, so the gain 4 settles without overshooting.
fn next_size(size: f32, rate: f32) -> f32 {
    (size * (4.0 * (rate - TARGET_ACCEPTANCE)).exp()).clamp(MIN_SIZE, 1.0)
}

/// One photon path's numbers as a point of the unit cube, coordinate `d` for dimension `d`;
/// coordinates no decision has read yet are drawn when first read (from `rng`), so a path
/// only ever holds the numbers it used.
#[derive(Clone, Debug)]
pub struct PrimarySample {
    /// The coordinates read so far.
    pub u: Vec<f32>,
    rng: Rng,
}

impl PrimarySample {
    /// A point with no coordinate drawn yet: a uniform sample of the cube.
    pub fn fresh(rng: Rng) -> Self {
        Self { u: Vec::new(), rng }
    }

    /// `u` moved by up to `size` along every coordinate (uniformly, wrapped into [0, 1)),
    /// with `draws` giving the moves and `rng` any coordinate not yet read.
    pub fn mutated(u: &[f32], size: f32, draws: &mut Rng, rng: Rng) -> Self {
        let u = u
            .iter()
            .map(|&x| {
                let y = x + size * (2.0 * draws.next_f32() - 1.0);
                let y = y - y.floor();
                // `y - floor(y)` can round to 1.0 for a tiny negative y.
                if y >= 1.0 { 0.0 } else { y }
            })
            .collect();
        Self { u, rng }
    }

    #[inline]
    fn at(&mut self, d: u32) -> f32 {
        let d = d as usize;
        while self.u.len() <= d {
            self.u.push(self.rng.next_f32());
        }
        self.u[d]
    }
}

impl PathNumbers for PrimarySample {
    #[inline]
    fn get_1d(&mut self, d: u32) -> f32 {
        self.at(d)
    }
    #[inline]
    fn get_2d(&mut self, d: u32) -> Vec2 {
        Vec2::new(self.at(d), self.at(d + 1))
    }
}

/// How a step's proposal came about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Proposal {
    /// The uniform chain's fresh path, offered for exchange.
    Uniform,
    /// A mutation of the visible chain's current path.
    Mutation,
}

/// One proposal of a chain, as the debugger's stepper shows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainStep {
    /// The chain (0 .. [`CHAINS`]).
    pub chain: u32,
    /// The photon path number the proposal was traced as (its observer events carry it).
    pub path: u64,
    /// Uniform sample or mutation.
    pub proposal: Proposal,
    /// The mutation size it was made with (1 for a uniform sample: anywhere in the cube).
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

    /// Paths traced: every uniform sample and every mutation.
    pub fn traced(&self) -> u64 {
        self.uniform + self.mutations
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
    /// Steps recorded on it since its photons were last stored.
    held: u32,
}

/// One pair of chains: the uniform one (only its random stream) and the visible one.
struct Chain {
    index: u32,
    /// The mutations' and acceptance draws' numbers.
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
    /// with the power of the steps it was held for.
    fn flush(&mut self, (visible, geometry): (&Visible, &Geometry), out: &mut RoundOut) {
        if let Some(s) = &mut self.state
            && s.held > 0
        {
            let m = s.held as f32;
            let kept = |v: bool| move |p: &&Photon| visible.keeps(geometry, p, v);
            out.photons
                .extend(s.photons.iter().filter(kept(false)).map(|p| p.scaled(m)));
            out.volume
                .extend(s.volume.iter().filter(kept(true)).map(|p| p.scaled(m)));
            s.held = 0;
        }
    }

    /// The visible chain moves to the path `(u, photons, volume)`: the one it leaves is
    /// stored first, with the steps it was held for.
    fn move_to<O: Observer>(
        &mut self,
        ctx: &Ctx<'_, O>,
        out: &mut RoundOut,
        (u, photons, volume): (Vec<f32>, Vec<Photon>, Vec<Photon>),
    ) {
        self.flush((ctx.visible, &ctx.world.geometry), out);
        let left = self.state.replace(State {
            u,
            photons,
            volume,
            held: 0,
        });
        if let Some(left) = left {
            self.spare = (left.photons, left.volume);
        }
    }

    /// One step of both chains (see the module).
    // ANCHOR: chain_step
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
            // A mutation of the current path, kept if it is visible too.
            let lazy = self.lazy_stream(seed, ctx.kind);
            let mut moved = PrimarySample::mutated(&current.u, self.size, &mut self.draws, lazy);
            let (path, photons, volume) = self.trace::<O, MEDIA>(ctx, &mut moved);
            let seen = ctx
                .visible
                .sees_path(&ctx.world.geometry, &photons, &volume);
            let acceptance = if seen { 1.0 } else { 0.0 };
            let draw = self.draws.next_f32();
            let accepted = draw < acceptance;
            out.stats.mutations += 1;
            observe!(ctx.obs.chain_step(
                ctx.kind,
                &ChainStep {
                    chain: self.index,
                    path,
                    proposal: Proposal::Mutation,
                    size: self.size,
                    visible: seen,
                    acceptance,
                    draw,
                    accepted,
                }
            ));
            if accepted {
                out.stats.accepted += 1;
                self.move_to(ctx, out, (moved.u, photons, volume));
            } else {
                self.spare = (photons, volume);
            }
        }
        if let Some(s) = &mut self.state {
            s.held += 1;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A mutation stays in the cube, moves every coordinate by at most the size (wrapped), and
    /// a fresh sample draws its coordinates when they are read, the same ones when read again.
    #[test]
    fn mutations_stay_in_the_cube_and_within_the_size() {
        let mut fresh = PrimarySample::fresh(Rng::stream(1, 2, 3));
        let a = fresh.get_2d(4);
        assert_eq!(fresh.u.len(), 6);
        assert_eq!(fresh.get_2d(4), a);
        let mut draws = Rng::stream(5, 6, 7);
        for size in [1e-4, 0.01, 0.3, 1.0] {
            let m = PrimarySample::mutated(&fresh.u, size, &mut draws, Rng::stream(0, 0, 0));
            for (x, y) in fresh.u.iter().zip(&m.u) {
                assert!((0.0..1.0).contains(y), "{y}");
                let d = (x - y).abs();
                assert!(d.min(1.0 - d) <= size + 1e-6, "{x} -> {y} at size {size}");
            }
        }
    }
}
