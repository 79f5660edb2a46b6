//! The photon maps: photons traced in deterministic batches, then balanced into kd-trees.

use super::chain::{ChainStats, trace_adaptive};
use super::record::{PathKind, Photon};
use super::trace::{trace, trace_with};
use super::visible::{Visible, VisibleRegions};
use crate::kdtree::KdTree;
use crate::math::Rng;
use crate::observe::Observer;
use crate::sampler::{PassSampler, Sampler};
use crate::scene::{PhotonSettings, PhotonTracing};
use crate::world::World;
use rayon::prelude::*;
use std::time::Instant;

/// Which photon map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapKind {
    /// Every diffuse hit: direct, caustic and indirect photons, flagged.
    Global,
    /// L S+ D paths only, for sharp caustics.
    Caustic,
    /// Collisions in participating media on the global map's paths: single (direct), caustic
    /// and multiple scattering, flagged.
    Volume,
    /// L S+ V paths only: volume caustics, from the caustic map's paths.
    VolumeCaustic,
}

impl MapKind {
    /// The random-stream domain of this map's photon paths.
    pub(crate) fn domain(self) -> u64 {
        match self {
            MapKind::Global | MapKind::Volume => 1,
            MapKind::Caustic | MapKind::VolumeCaustic => 2,
        }
    }

    /// The name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            MapKind::Global => "global",
            MapKind::Caustic => "caustic",
            MapKind::Volume => "volume",
            MapKind::VolumeCaustic => "volume caustic",
        }
    }

    /// The map of medium collisions on this map's paths.
    fn volume(self) -> MapKind {
        match self {
            MapKind::Caustic | MapKind::VolumeCaustic => MapKind::VolumeCaustic,
            MapKind::Global | MapKind::Volume => MapKind::Volume,
        }
    }
}

/// The photons of one path kind within a map, in their own balanced kd-tree.
pub struct MapPart {
    /// The path kind of every photon in this part.
    pub kind: PathKind,
    /// Jensen's balanced kd-tree over them.
    pub tree: KdTree,
    /// Index of this part's first photon in the map's photon numbering.
    pub offset: u32,
}

/// A photon map and what it took to build it.
///
/// Its photons are kept as one balanced kd-tree per [`PathKind`] (a caustic map has only
/// caustic photons; the global map has all three): an estimate that wants only indirect photons
/// then never walks past the direct ones, which are most of the map. Nothing is stored twice.
pub struct PhotonMap {
    /// Which map.
    pub kind: MapKind,
    /// The photons by path kind, each part a kd-tree.
    pub parts: Vec<MapPart>,
    /// Photon paths traced to fill it: uniform emission divides every photon's power by this.
    pub emitted: u64,
    /// The factor applied to stored power in estimates: `1 / emitted`, or with adaptive
    /// tracing the chain's normalisation ([`ChainStats::power_scale`]).
    pub power_scale: f32,
    /// Seconds spent tracing.
    pub trace_s: f64,
    /// Seconds spent balancing.
    pub build_s: f64,
    /// True if the emission cap stopped tracing before the target was stored.
    pub hit_emission_cap: bool,
    /// What adaptive tracing's chains did (`None`: uniform emission).
    pub chain: Option<ChainStats>,
    /// The share of its photons (direct ones left out) where an estimate of the camera's can
    /// read them, when the pass knew what the camera sees.
    pub visible_share: Option<f64>,
}

impl PhotonMap {
    /// A map of kind `kind` without photons.
    pub fn empty(kind: MapKind) -> Self {
        balanced(kind, Vec::new(), 0, &crate::observe::NoObserver)
    }

    /// A map of kind `kind` holding `photons` (one balanced tree per path kind) with power
    /// scale `1 / emitted`: for tests and tools that make their photons themselves.
    pub fn of_photons(kind: MapKind, photons: Vec<Photon>, emitted: u64) -> Self {
        balanced(kind, photons, emitted, &crate::observe::NoObserver)
    }

    /// Photons stored, all parts.
    pub fn len(&self) -> usize {
        self.parts.iter().map(|p| p.tree.len()).sum()
    }

    /// True if no photon was stored.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The photon with map-wide index `index` (part offset + index in its tree).
    #[inline]
    pub fn photon(&self, index: u32) -> Photon {
        for p in self.parts.iter().rev() {
            if index >= p.offset {
                return p.tree.photon((index - p.offset) as usize);
            }
        }
        unreachable!("photon index {index} outside the map")
    }

    /// The largest RGBE exponent byte of any of its photons (see
    /// [`crate::estimate::sum::PowerSum`]).
    pub fn max_exponent(&self) -> u8 {
        self.parts
            .iter()
            .map(|p| p.tree.max_exponent)
            .max()
            .unwrap_or(0)
    }

    /// The part holding photons of path kind `kind`, if any.
    pub fn part(&self, kind: PathKind) -> Option<&MapPart> {
        self.parts.iter().find(|p| p.kind == kind)
    }

    /// Photons dropped at insertion for non-finite position or power.
    pub fn rejected_nonfinite(&self) -> usize {
        self.parts.iter().map(|p| p.tree.rejected_nonfinite).sum()
    }

    /// Memory of the photon records (the kd-trees add nothing).
    pub fn bytes(&self) -> usize {
        self.parts.iter().map(|p| p.tree.bytes()).sum()
    }
}

/// The maps a render built; `None` for a map the scene does not need.
#[derive(Default)]
pub struct PhotonMaps {
    /// The global map (indirect illumination).
    pub global: Option<PhotonMap>,
    /// The caustic map.
    pub caustic: Option<PhotonMap>,
    /// The volume map: collisions in media on the global map's paths (built only when the
    /// scene has a medium).
    pub volume: Option<PhotonMap>,
    /// The volume caustic map: L S+ V collisions on the caustic map's paths.
    pub volume_caustic: Option<PhotonMap>,
    /// What the camera sees, when the pass found it (adaptive tracing's guide; the debugger
    /// replays the chains with it).
    pub visible: Option<std::sync::Arc<VisibleRegions>>,
}

impl PhotonMaps {
    /// The map of kind `kind`, if built.
    pub fn get(&self, kind: MapKind) -> Option<&PhotonMap> {
        match kind {
            MapKind::Global => self.global.as_ref(),
            MapKind::Caustic => self.caustic.as_ref(),
            MapKind::Volume => self.volume.as_ref(),
            MapKind::VolumeCaustic => self.volume_caustic.as_ref(),
        }
    }

    /// Every map built: global, caustic, volume, volume caustic.
    pub fn all(&self) -> impl Iterator<Item = &PhotonMap> {
        [
            &self.global,
            &self.caustic,
            &self.volume,
            &self.volume_caustic,
        ]
        .into_iter()
        .flatten()
    }
}

/// Paths per batch: a batch is the unit of parallel work and of the deterministic order.
const BATCH: u64 = 4096;
/// Batches per round; a round is traced in parallel, then the stop rule is checked.
const ROUND: u64 = 16;

struct Batch {
    photons: Vec<Photon>,
    volume: Vec<Photon>,
    /// Surface and volume photons stored by the end of each path of the batch (cumulative).
    cumulative: Vec<(u32, u32)>,
}

/// Traces photon paths for `kind` until `target` photons are stored, and balances them.
///
/// Paths are numbered; path `i` always uses random stream `(seed, map, i)` and point `i` of the
/// settings' sampler ([`crate::sampler`]), and batches are concatenated in path order, so the map is the same for any number of threads. Tracing stops at
/// the path whose photons reach the target; the emitted count is that path's number + 1.
pub fn build_map<O: Observer>(
    world: &World,
    kind: MapKind,
    target: usize,
    settings: &PhotonSettings,
    obs: &O,
    progress: &(dyn Fn(usize) + Sync),
) -> PhotonMap {
    build_maps_of_pass(world, kind, target, settings, obs, progress).0
}

/// [`build_map`] with the photons the same paths stored in media: the surface map and, when
/// the scene has a medium, the volume map, both over the same emitted paths. The target counts
/// surface and volume photons together.
pub fn build_maps_of_pass<O: Observer>(
    world: &World,
    kind: MapKind,
    target: usize,
    settings: &PhotonSettings,
    obs: &O,
    progress: &(dyn Fn(usize) + Sync),
) -> (PhotonMap, Option<PhotonMap>) {
    build_maps_of_pass_with::<O, true>(world, kind, target, settings, 0, None, obs, progress)
}

/// [`build_maps_of_pass`] with the media code compiled in or out (see
/// [`super::trace::trace_with`]), its paths numbered from `first_path` (SPPM's later passes
/// continue the sampler's sequence where the earlier ones stopped). Given what the camera sees
/// (`visible`), the paths are adaptive tracing's chains ([`super::chain`]) instead, and the
/// maps report the share of their photons the camera's estimates can read.
#[allow(clippy::too_many_arguments)]
fn build_maps_of_pass_with<O: Observer, const MEDIA: bool>(
    world: &World,
    kind: MapKind,
    target: usize,
    settings: &PhotonSettings,
    first_path: u64,
    visible: Option<(&Visible, bool)>,
    obs: &O,
    progress: &(dyn Fn(usize) + Sync),
) -> (PhotonMap, Option<PhotonMap>) {
    let t0 = Instant::now();
    let (photons, volume, emitted, chain, capped) = match visible {
        Some((v, true)) => {
            let out = trace_adaptive::<O, MEDIA>(world, kind, target, settings, v, obs, progress);
            let traced = out.stats.traced();
            (out.photons, out.volume, traced, Some(out.stats), out.capped)
        }
        _ => {
            let (photons, volume, emitted, capped) =
                trace_uniform::<O, MEDIA>(world, kind, target, settings, first_path, obs, progress);
            (photons, volume, emitted, None, capped)
        }
    };
    let trace_s = t0.elapsed().as_secs_f64();
    let finish = |mut m: PhotonMap, t1: Instant, is_volume: bool| {
        m.trace_s = trace_s;
        m.build_s = t1.elapsed().as_secs_f64();
        m.hit_emission_cap = capped;
        if let Some(c) = &chain {
            m.power_scale = c.power_scale();
            m.chain = Some(c.clone());
        }
        if let Some((v, _)) = visible {
            let all = m
                .parts
                .iter()
                .flat_map(|p| (0..p.tree.len()).map(|i| p.tree.photon(i)));
            m.visible_share = Some(v.share(&world.geometry, all, is_volume));
        }
        m
    };
    let volume_map = (MEDIA && world.has_media).then(|| {
        let t1 = Instant::now();
        finish(balanced(kind.volume(), volume, emitted, obs), t1, true)
    });
    let t1 = Instant::now();
    let map = finish(balanced(kind, photons, emitted, obs), t1, false);
    (map, volume_map)
}

/// Uniform emission: paths numbered from `first_path`, traced in batches until `target`
/// photons are stored; the surface and volume photons, the paths emitted and whether the
/// emission cap stopped it.
#[allow(clippy::too_many_arguments)]
fn trace_uniform<O: Observer, const MEDIA: bool>(
    world: &World,
    kind: MapKind,
    target: usize,
    settings: &PhotonSettings,
    first_path: u64,
    obs: &O,
    progress: &(dyn Fn(usize) + Sync),
) -> (Vec<Photon>, Vec<Photon>, u64, bool) {
    // Scenes where few paths store anything (a caustic map behind a small glass object) need many
    // paths per stored photon; the cap keeps a hopeless target from running forever.
    let max_paths = settings.max_paths(target);
    let mut batches: Vec<Batch> = Vec::new();
    let mut stored = 0usize;
    let mut next_batch = 0u64;
    let mut capped = false;
    let sampler = MapSampler::new(settings, kind);
    while stored < target {
        if next_batch * BATCH >= max_paths {
            capped = true;
            break;
        }
        let round: Vec<Batch> = (next_batch..next_batch + ROUND)
            .into_par_iter()
            .map(|b| {
                let (mut photons, mut volume) = (Vec::new(), Vec::new());
                let mut cumulative = Vec::with_capacity(BATCH as usize);
                for path in b * BATCH..(b + 1) * BATCH {
                    let path = first_path + path;
                    let mut numbers = sampler.path(path);
                    trace_with::<O, MEDIA>(
                        world,
                        kind,
                        settings,
                        path,
                        &mut numbers,
                        obs,
                        &mut photons,
                        &mut volume,
                    );
                    cumulative.push((photons.len() as u32, volume.len() as u32));
                }
                Batch {
                    photons,
                    volume,
                    cumulative,
                }
            })
            .collect();
        next_batch += ROUND;
        for b in round {
            if stored >= target {
                break;
            }
            stored += b.photons.len() + b.volume.len();
            batches.push(b);
        }
        progress(stored.min(target));
    }
    // Truncate after the path that reached the target, keeping whole paths.
    let mut emitted = batches.len() as u64 * BATCH;
    if stored > target
        && let Some(last) = batches.last_mut()
    {
        let before = stored - last.photons.len() - last.volume.len();
        let need = (target - before) as u32;
        let j = last.cumulative.partition_point(|&(a, b)| a + b < need);
        let (keep, keep_volume) = last.cumulative[j.min(last.cumulative.len() - 1)];
        last.photons.truncate(keep as usize);
        last.volume.truncate(keep_volume as usize);
        emitted = emitted - BATCH + j as u64 + 1;
    }
    let mut photons = Vec::with_capacity(target.min(stored));
    let mut volume = Vec::new();
    for b in batches {
        photons.extend_from_slice(&b.photons);
        volume.extend_from_slice(&b.volume);
    }
    (photons, volume, emitted, capped)
}

/// The photons of one map, one balanced kd-tree per path kind.
fn balanced<O: Observer>(kind: MapKind, photons: Vec<Photon>, emitted: u64, obs: &O) -> PhotonMap {
    let kinds = [PathKind::Direct, PathKind::Caustic, PathKind::Indirect];
    let of_kind = |pk: PathKind| -> Vec<Photon> {
        photons.iter().filter(|p| p.kind() == pk).copied().collect()
    };
    // Each part's tree depends only on its own photons, so the parts are balanced side by side
    // (the top of each tree is one thread's work: one part at a time left a core idle, and the
    // balance scaled 1.39× on two threads). Observed, they go one after the other, so the
    // debugger sees one tree's splits at a time.
    let trees: Vec<Option<KdTree>> = if O::ENABLED {
        kinds
            .iter()
            .map(|&pk| Some(of_kind(pk)).filter(|v| !v.is_empty()))
            .map(|v| v.map(|v| KdTree::balance(v, obs)))
            .collect()
    } else {
        kinds
            .par_iter()
            .map(|&pk| Some(of_kind(pk)).filter(|v| !v.is_empty()))
            .map(|v| v.map(|v| KdTree::balance(v, obs)))
            .collect()
    };
    drop(photons);
    let mut parts = Vec::new();
    let mut offset = 0u32;
    for (kind, tree) in kinds.into_iter().zip(trees) {
        let Some(tree) = tree else { continue };
        let len = tree.len() as u32;
        parts.push(MapPart { kind, tree, offset });
        offset += len;
    }
    PhotonMap {
        kind,
        parts,
        emitted,
        power_scale: if emitted > 0 {
            1.0 / emitted as f32
        } else {
            0.0
        },
        trace_s: 0.0,
        build_s: 0.0,
        hit_emission_cap: false,
        chain: None,
        visible_share: None,
    }
}

/// The random numbers of one map's photon paths: the settings' sampler set up for the map
/// (path `i` reads point `i` of it, its independent stream is `(seed, map, i)`). The photon
/// pass, the debugger's re-traced paths and its emission patterns all draw through it, so they
/// see the same photons.
pub struct MapSampler {
    pass: PassSampler,
    seed: u64,
    domain: u64,
}

impl MapSampler {
    /// The sampler of `kind`'s paths under `settings`' sampler and seed.
    pub fn new(settings: &PhotonSettings, kind: MapKind) -> Self {
        Self::of(settings.sampler, settings.seed, kind)
    }

    /// The sampler of `kind`'s paths for sampler `sampler` and seed `seed`.
    pub fn of(sampler: crate::sampler::SamplerKind, seed: u64, kind: MapKind) -> Self {
        let domain = kind.domain();
        Self {
            pass: PassSampler::new(sampler, seed, domain),
            seed,
            domain,
        }
    }

    /// Path `path`'s numbers.
    pub fn path(&self, path: u64) -> Sampler<'_> {
        self.pass
            .path(path, Rng::stream(self.seed, self.domain, path))
    }
}

/// Traces path number `path` of map `kind` again, exactly as [`build_map`] traced it (same random
/// numbers), returning the photons it stored: the debugger draws the first paths this way
/// without observing the whole photon pass. Re-tracing many paths, set the sampler up once and
/// use [`retrace_path_with`].
pub fn retrace_path<O: Observer>(
    world: &World,
    kind: MapKind,
    settings: &PhotonSettings,
    path: u64,
    obs: &O,
) -> Vec<Photon> {
    retrace_path_with(
        world,
        kind,
        settings,
        &MapSampler::new(settings, kind),
        path,
        obs,
    )
}

/// [`retrace_path`] with the map's sampler already set up.
pub fn retrace_path_with<O: Observer>(
    world: &World,
    kind: MapKind,
    settings: &PhotonSettings,
    sampler: &MapSampler,
    path: u64,
    obs: &O,
) -> Vec<Photon> {
    let mut numbers = sampler.path(path);
    let (mut out, mut volume) = (Vec::new(), Vec::new());
    trace(
        world,
        kind,
        settings,
        path,
        &mut numbers,
        obs,
        &mut out,
        &mut volume,
    );
    out.extend(volume);
    out
}

/// Builds the maps the scene needs: the global map if any surface is diffuse, the caustic map if
/// also any surface is specular. A target of zero photons skips a map.
pub fn build_photon_maps<O: Observer>(
    world: &World,
    settings: &PhotonSettings,
    obs: &O,
    progress: &(dyn Fn(MapKind, usize) + Sync),
) -> PhotonMaps {
    build_photon_maps_with::<O, true>(world, settings, 0, None, obs, progress)
}

/// [`build_photon_maps`] with the paths numbered from `first_path` (SPPM's passes continue one
/// low-discrepancy sequence instead of restarting it) and, if known, what the camera sees:
/// adaptive tracing needs it ([`PhotonSettings::photon_tracing`]), and uniform emission then
/// reports the share of each map's photons the camera's estimates can read.
pub fn build_photon_maps_from<O: Observer>(
    world: &World,
    settings: &PhotonSettings,
    first_path: u64,
    visible: Option<&VisibleRegions>,
    obs: &O,
    progress: &(dyn Fn(MapKind, usize) + Sync),
) -> PhotonMaps {
    build_photon_maps_with::<O, true>(world, settings, first_path, visible, obs, progress)
}

/// [`build_photon_maps`] with the media code compiled in or out (see
/// [`super::trace::trace_with`]); `false` is for measuring what media support costs.
pub(crate) fn build_photon_maps_with<O: Observer, const MEDIA: bool>(
    world: &World,
    settings: &PhotonSettings,
    first_path: u64,
    visible: Option<&VisibleRegions>,
    obs: &O,
    progress: &(dyn Fn(MapKind, usize) + Sync),
) -> PhotonMaps {
    let adaptive = settings.photon_tracing == PhotonTracing::Adaptive;
    // With final gathering the global map is read where the gather rays land, which the
    // camera's visible points do not tell: its paths stay uniform, and no share is reported.
    let global_sight = visible
        .filter(|_| settings.final_gather == 0)
        .map(|v| (&v.global, adaptive));
    let caustic_sight = visible.map(|v| (&v.caustic, adaptive));
    let mut maps = PhotonMaps {
        visible: visible.map(|v| std::sync::Arc::new(v.clone())),
        ..PhotonMaps::default()
    };
    if world.lights.total_luminance() <= 0.0 || !(world.has_diffuse() || MEDIA && world.has_media) {
        return maps;
    }
    if settings.global_photons > 0 {
        let (global, volume) = build_maps_of_pass_with::<O, MEDIA>(
            world,
            MapKind::Global,
            settings.global_photons,
            settings,
            first_path,
            global_sight,
            obs,
            &|n| progress(MapKind::Global, n),
        );
        maps.global = Some(global);
        maps.volume = volume;
    }
    if settings.caustic_photons > 0 && world.has_specular() {
        let (caustic, volume) = build_maps_of_pass_with::<O, MEDIA>(
            world,
            MapKind::Caustic,
            settings.caustic_photons,
            settings,
            first_path,
            caustic_sight,
            obs,
            &|n| progress(MapKind::Caustic, n),
        );
        maps.caustic = Some(caustic);
        maps.volume_caustic = volume;
    }
    maps
}
