//! Recordings of the algorithm at full detail, bounded: the first few photon paths, the top
//! levels of one kd-tree build, one pixel's k-nearest search and estimate, and its components.
//!
//! Everything is recorded through photon-core's observer hooks or computed by photon-core's own
//! functions (`retrace_path_with`, `KdTree::balance`, `gather`, `explain_radiance_in_sight`,
//! `classify_gather_in_sight`, the pixel inspector's recording of the render); nothing here
//! re-implements a step.

use glam::Vec3;
use photon_core::World;
use photon_core::estimate::sight::Sight;
use photon_core::estimate::{
    EstimateBreakdown, GatherQuery, GatherSphere, classify_gather_in_sight,
    explain_radiance_in_sight, gather_with_hint,
};
use photon_core::kdtree::{KdCell, KdTree, NearestPhotons};
use photon_core::math::Rgb;
use photon_core::observe::{BounceEvent, Decision, Observer, Rejection};
use photon_core::photon::chain::{ChainStats, ChainStep, replay_chain};
use photon_core::photon::map::{MapSampler, retrace_path_with};
use photon_core::photon::visible::Visible;
use photon_core::photon::{MapKind, PathKind, Photon, PhotonMaps};
use photon_core::render::inspect::PixelInspection;
use photon_core::scene::{Component, PhotonTracing};
use std::collections::HashMap;
use std::sync::Mutex;

/// Paths recorded at most (each is a few events).
pub const MAX_PATHS: usize = 200;
/// kd-tree levels recorded at most: 2¹⁰ − 1 splits.
pub const MAX_BUILD_DEPTH: u32 = 10;

/// One event on a photon path, as the observer reported it.
#[derive(Clone, Debug, PartialEq)]
pub enum PathEvent {
    /// Left a light.
    Emit {
        /// Which light.
        light: usize,
        /// Where.
        origin: Vec3,
        /// Direction.
        dir: Vec3,
        /// Power.
        power: Rgb,
    },
    /// A random choice at a surface.
    Decide {
        /// Where.
        point: Vec3,
        /// What was drawn against what.
        decision: Decision,
    },
    /// What happened at a surface.
    Bounce {
        /// Where.
        point: Vec3,
        /// What.
        event: BounceEvent,
    },
    /// Stored.
    Store {
        /// Which map.
        map: MapKind,
        /// The record.
        photon: Photon,
    },
}

#[derive(Default)]
struct PathRecorder(Mutex<Vec<PathEvent>>);

impl Observer for PathRecorder {
    fn emit(&self, _: u64, light: usize, origin: Vec3, dir: Vec3, power: Rgb) {
        self.0.lock().unwrap().push(PathEvent::Emit {
            light,
            origin,
            dir,
            power,
        });
    }
    fn decide(&self, _: u64, point: Vec3, decision: Decision) {
        self.0
            .lock()
            .unwrap()
            .push(PathEvent::Decide { point, decision });
    }
    fn bounce(&self, _: u64, point: Vec3, event: BounceEvent) {
        self.0
            .lock()
            .unwrap()
            .push(PathEvent::Bounce { point, event });
    }
    fn store(&self, _: u64, map: MapKind, photon: &Photon) {
        self.0.lock().unwrap().push(PathEvent::Store {
            map,
            photon: *photon,
        });
    }
}

/// Re-traces path `path` of map `map` with the core's tracer and returns what it reported.
pub fn record_path(world: &World, map: MapKind, path: u64) -> Vec<PathEvent> {
    record_path_with(
        world,
        map,
        &MapSampler::new(&world.scene.settings, map),
        path,
    )
}

/// [`record_path`] with the map's sampler set up once for many paths.
pub fn record_path_with(
    world: &World,
    map: MapKind,
    sampler: &MapSampler,
    path: u64,
) -> Vec<PathEvent> {
    let rec = PathRecorder::default();
    retrace_path_with(world, map, &world.scene.settings, sampler, path, &rec);
    rec.0.into_inner().unwrap()
}

/// One proposal of adaptive tracing's chain: its path's events and the decision on it.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainProposal {
    /// The proposed path, event by event.
    pub events: Vec<PathEvent>,
    /// The proposal, its visibility and the acceptance draw, as the core decided.
    pub step: ChainStep,
}

#[derive(Default)]
struct ChainRecorder {
    path: PathRecorder,
    proposals: Mutex<Vec<ChainProposal>>,
}

impl Observer for ChainRecorder {
    fn emit(&self, p: u64, light: usize, origin: Vec3, dir: Vec3, power: Rgb) {
        self.path.emit(p, light, origin, dir, power);
    }
    fn decide(&self, p: u64, point: Vec3, decision: Decision) {
        self.path.decide(p, point, decision);
    }
    fn bounce(&self, p: u64, point: Vec3, event: BounceEvent) {
        self.path.bounce(p, point, event);
    }
    fn store(&self, p: u64, map: MapKind, photon: &Photon) {
        self.path.store(p, map, photon);
    }
    fn chain_step(&self, _: MapKind, step: &ChainStep) {
        let events = std::mem::take(&mut *self.path.0.lock().unwrap());
        self.proposals.lock().unwrap().push(ChainProposal {
            events,
            step: *step,
        });
    }
}

/// The first `n` proposals of map `map`'s chain 0, replayed by the core exactly as the photon
/// pass made them ([`replay_chain`]), with what the camera sees as the pass found it.
pub fn record_chain(
    world: &World,
    (map, pass): (MapKind, &ChainStats),
    visible: &Visible,
    n: usize,
) -> Vec<ChainProposal> {
    let rec = ChainRecorder::default();
    replay_chain(
        world,
        (map, pass),
        &world.scene.settings,
        visible,
        n as u64,
        &rec,
    );
    let mut out = rec.proposals.into_inner().unwrap();
    out.truncate(n);
    out
}

/// What the camera sees of map `map`'s paths and what its chains did, if adaptive tracing
/// traced `maps`.
pub fn chain_guide(
    world: &World,
    maps: &PhotonMaps,
    map: MapKind,
) -> Option<(Visible, ChainStats)> {
    let adaptive = world.scene.settings.photon_tracing == PhotonTracing::Adaptive;
    let pass = maps.get(map).and_then(|m| m.chain.clone())?;
    let v = maps.visible.as_ref().filter(|_| adaptive)?;
    let guide = match map {
        MapKind::Caustic | MapKind::VolumeCaustic => v.caustic.clone(),
        MapKind::Global | MapKind::Volume => v.global.clone(),
    };
    Some((guide, pass))
}

/// One split of the kd-tree build, as the observer reported it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Split {
    /// The median's index in the tree.
    pub node: usize,
    /// Its depth (from the in-order layout).
    pub depth: u32,
    /// The split axis.
    pub axis: usize,
    /// The median photon's position.
    pub median: Vec3,
    /// The bounds of the photons being split (what the longest axis is measured on).
    pub bounds: (Vec3, Vec3),
}

#[derive(Default)]
struct SplitRecorder {
    /// Median index → depth, for the levels recorded (bounds the recording).
    depth_of: HashMap<usize, u32>,
    splits: Mutex<Vec<Split>>,
}

impl Observer for SplitRecorder {
    fn split(&self, node: usize, axis: usize, median: Vec3, bounds: (Vec3, Vec3)) {
        if let Some(&depth) = self.depth_of.get(&node) {
            self.splits.lock().unwrap().push(Split {
                node,
                depth,
                axis,
                median,
                bounds,
            });
        }
    }
}

/// The recorded top of one kd-tree build.
#[derive(Clone, Debug)]
pub struct BuildRecording {
    /// Which tree.
    pub label: String,
    /// Photons in the tree.
    pub len: usize,
    /// Bounds of all its photons (the root cell).
    pub bounds: (Vec3, Vec3),
    /// Splits, level by level (breadth first, left to right).
    pub splits: Vec<Split>,
}

impl BuildRecording {
    /// Balances a copy of `tree`'s photons again with a recording observer (the result is the
    /// same tree: balancing depends only on the set of photons), keeping the splits of the top
    /// `depth` levels.
    pub fn record(label: String, tree: &KdTree, depth: u32) -> Self {
        let depth = depth.min(MAX_BUILD_DEPTH);
        let mut rec = SplitRecorder::default();
        if depth > 0 {
            for c in tree.cells(depth - 1) {
                if let Some((_, _, m)) = c.split {
                    rec.depth_of.insert(m, c.depth);
                }
            }
        }
        let copy: Vec<Photon> = tree.iter().collect();
        let rebuilt = KdTree::balance(copy, &rec);
        debug_assert_eq!(rebuilt.len(), tree.len());
        let mut splits = rec.splits.into_inner().unwrap();
        // The build runs in parallel: order the splits as a student reads them, level by level.
        splits.sort_by_key(|s| (s.depth, s.node));
        Self {
            label,
            len: tree.len(),
            bounds: rebuilt.bounds,
            splits,
        }
    }

    /// The cells the first `count` recorded splits define: the root's bounds cut by every
    /// recorded plane above, each with its index range and split — derived from the recording
    /// alone (tests compare them with `KdTree::cells`).
    pub fn cells(&self, count: usize) -> Vec<KdCell> {
        let mut out: Vec<KdCell> = Vec::new();
        if self.len == 0 {
            return out;
        }
        // The subtree over [lo, hi) has its median at lo + left_subtree_size(hi − lo).
        let mut open = vec![(0usize, self.len, self.bounds, 0u32)];
        let by_node: HashMap<usize, &Split> = self.splits[..count.min(self.splits.len())]
            .iter()
            .map(|s| (s.node, s))
            .collect();
        while let Some((lo, hi, bounds, depth)) = open.pop() {
            let m = lo + photon_core::kdtree::left_subtree_size(hi - lo);
            let Some(s) = by_node.get(&m) else { continue };
            let value = s.median[s.axis];
            out.push(KdCell {
                depth,
                range: (lo, hi),
                bounds,
                split: Some((s.axis, value, m)),
            });
            let (mut left_hi, mut right_lo) = (bounds.1, bounds.0);
            left_hi[s.axis] = value;
            right_lo[s.axis] = value;
            open.push((lo, m, (bounds.0, left_hi), depth + 1));
            open.push((m + 1, hi, (right_lo, bounds.1), depth + 1));
        }
        out.sort_by_key(|c| (c.depth, c.range.0));
        out
    }
}

/// One event of a k-nearest search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum QueryEvent {
    /// The distance to photon `node` was tested.
    Visit {
        /// Map-wide index.
        node: usize,
        /// Squared distance.
        d2: f32,
    },
    /// A subtree was skipped.
    Prune {
        /// First index of its run.
        node: usize,
        /// Photons in it.
        len: usize,
        /// Squared distance to its splitting plane.
        plane_d2: f32,
        /// The squared search radius then.
        r2: f32,
    },
    /// A photon became a candidate.
    Accept {
        /// Map-wide index.
        node: usize,
        /// Squared distance.
        d2: f32,
        /// The squared radius after it.
        r2: f32,
    },
    /// A photon inside the radius was rejected.
    Reject {
        /// Map-wide index.
        node: usize,
        /// Why.
        reason: Rejection,
    },
}

#[derive(Default)]
struct QueryRecorder(Mutex<Vec<QueryEvent>>);

impl Observer for QueryRecorder {
    fn visit(&self, node: usize, d2: f32) {
        self.0.lock().unwrap().push(QueryEvent::Visit { node, d2 });
    }
    fn prune(&self, node: usize, len: usize, plane_d2: f32, r2: f32) {
        self.0.lock().unwrap().push(QueryEvent::Prune {
            node,
            len,
            plane_d2,
            r2,
        });
    }
    fn accept(&self, node: usize, d2: f32, r2: f32) {
        self.0
            .lock()
            .unwrap()
            .push(QueryEvent::Accept { node, d2, r2 });
    }
    fn reject(&self, node: usize, reason: Rejection) {
        self.0
            .lock()
            .unwrap()
            .push(QueryEvent::Reject { node, reason });
    }
}

/// One pixel's search, estimate and components.
#[derive(Clone, Debug)]
pub struct PixelRecording {
    /// The pixel.
    pub pixel: (u32, u32),
    /// The query (the global map's indirect estimate at the pixel's shaded point).
    pub query: GatherQuery,
    /// The search, event by event.
    pub events: Vec<QueryEvent>,
    /// The k nearest the search returned (map-wide indices, nearest first).
    pub found: Vec<(u32, f32)>,
    /// The estimate, term by term.
    pub estimate: EstimateBreakdown,
    /// Every photon near the point with its verdict.
    pub sphere: GatherSphere,
    /// The pixel's value per component.
    pub components: Vec<(Component, Rgb)>,
    /// Positions of the photons the search touched, by map-wide index.
    pub positions: HashMap<usize, Vec3>,
}

/// Everything the stepper steps through.
#[derive(Clone, Debug, Default)]
pub struct Recording {
    /// The first paths of the global map, event by event (with adaptive tracing: the first
    /// proposals of its chain 0).
    pub paths: Vec<Vec<PathEvent>>,
    /// With adaptive tracing, the decision on each of `paths`.
    pub chain: Vec<ChainStep>,
    /// The top of the build of the global map's indirect tree.
    pub build: Option<BuildRecording>,
    /// The selected pixel, if one is selected and shaded.
    pub pixel: Option<PixelRecording>,
}

impl Recording {
    /// Records `paths` photon paths, `depth` kd-tree levels and, for `inspection`'s pixel,
    /// the render's own global-map search at its shaded point (replayed node by node), its
    /// estimate and the pixel's components as the inspector recorded them from the render.
    pub fn new(
        world: &World,
        maps: &PhotonMaps,
        paths: usize,
        depth: u32,
        inspection: Option<&PixelInspection>,
    ) -> Self {
        let mut rec = Recording::default();
        if let Some((guide, pass)) = chain_guide(world, maps, MapKind::Global) {
            let n = paths.min(MAX_PATHS);
            let proposals = record_chain(world, (MapKind::Global, &pass), &guide, n);
            (rec.paths, rec.chain) = proposals.into_iter().map(|p| (p.events, p.step)).unzip();
        } else if maps.global.is_some() {
            let sampler = MapSampler::new(&world.scene.settings, MapKind::Global);
            rec.paths = (0..paths.min(MAX_PATHS) as u64)
                .map(|p| record_path_with(world, MapKind::Global, &sampler, p))
                .collect();
        }
        let global = maps.global.as_ref();
        if let Some(part) = global.and_then(|m| m.part(PathKind::Indirect)) {
            rec.build = Some(BuildRecording::record(
                "global map, indirect photons".into(),
                &part.tree,
                depth,
            ));
        }
        if let (Some(ins), Some(map)) = (inspection, global)
            && let Some(hit) = ins.hits.last().filter(|h| h.event == "shade")
            && let Some(est) = ins
                .estimates
                .iter()
                .find(|e| e.map == MapKind::Global && e.query.kind == Some(PathKind::Indirect))
        {
            // The query the render itself gathered for.
            let q = est.query;
            let recorder = QueryRecorder::default();
            let mut scratch = NearestPhotons::new(q.k);
            // From the radius the render's search started from, as the render searched.
            gather_with_hint(map, &q, &recorder, &mut scratch, &mut est.hint.clone());
            let events = recorder.0.into_inner().unwrap();
            let found = scratch.sorted().iter().map(|n| (n.index, n.d2)).collect();
            let mut positions = HashMap::new();
            for e in &events {
                if let QueryEvent::Visit { node, .. } = e {
                    positions.insert(*node, map.photon(*node as u32).pos());
                }
            }
            // The visibility test as the render made it (its sight lines from the point).
            let sight = world
                .scene
                .settings
                .visibility_test
                .then(|| Sight::at(&world.geometry, q.p, q.n));
            let estimate = explain_radiance_in_sight(map, world.bsdf(hit.shape_index), &q, sight);
            let r2 = estimate.r2;
            let sphere = classify_gather_in_sight(map, &q, (r2 * 2.25).min(q.max_d2), sight);
            let components = ins.components.clone();
            rec.pixel = Some(PixelRecording {
                pixel: ins.pixel,
                query: q,
                events,
                found,
                estimate,
                sphere,
                components,
                positions,
            });
        }
        rec
    }

    /// Bytes held (the bound the stepper states).
    pub fn bytes(&self) -> usize {
        let paths: usize = self
            .paths
            .iter()
            .map(|p| p.len() * std::mem::size_of::<PathEvent>())
            .sum();
        let build = self
            .build
            .as_ref()
            .map_or(0, |b| b.splits.len() * std::mem::size_of::<Split>());
        let pixel = self.pixel.as_ref().map_or(0, |p| {
            p.events.len() * std::mem::size_of::<QueryEvent>()
                + p.estimate.terms.len() * std::mem::size_of::<photon_core::estimate::Term>()
                + p.sphere.photons.len()
                    * std::mem::size_of::<photon_core::estimate::SpherePhoton>()
                + p.positions.len() * 24
        });
        paths + build + pixel
    }
}
