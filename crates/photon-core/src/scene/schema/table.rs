//! The settings themselves: [`SETTINGS`], one entry per setting, in the order the book lists
//! them, and the ranges they share.

use super::{Auto, Kind, Pass, Setting, Source, Value};
use crate::sampler::SamplerKind;
use crate::scene::{FilterKind, GatherShape};

/// The most photons a map may be asked to store (the memory budget usually refuses earlier).
pub const MAX_PHOTONS: i64 = 1 << 40;
/// The largest k of a radiance estimate.
pub const MAX_LOOKUP: i64 = 10_000;
/// The most final-gather rays per first diffuse hit.
pub const MAX_FINAL_GATHER: i64 = 4096;
/// The most SPPM passes.
pub const MAX_SPPM_PASSES: i64 = 100_000;
/// The largest radius or step, in scene units: far beyond any scene's size, but finite.
pub const MAX_LENGTH: f64 = 1e6;
/// The longest path `max_depth` and `rr_depth` may ask for.
pub const MAX_DEPTH: i64 = 100_000;
/// The range of samples per pixel (a sensor property, not a photon setting, but as strict).
pub const SPP: (u32, u32) = (1, 1 << 16);

const POSITIVE_LENGTH: Kind = Kind::Float {
    min: 0.0,
    min_open: true,
    max: MAX_LENGTH,
    max_open: false,
};

/// Reads a whole number out of a value the schema has checked.
fn int(v: Value) -> i64 {
    match v {
        Value::Int(i) => i,
        Value::Float(f) => f as i64,
        _ => 0,
    }
}

/// Reads a number out of a value the schema has checked.
fn float(v: Value) -> f32 {
    match v {
        Value::Float(f) => f as f32,
        Value::Int(i) => i as f32,
        _ => 0.0,
    }
}

/// Reads on/off out of a value the schema has checked.
fn boolean(v: Value) -> bool {
    matches!(v, Value::Bool(true))
}

/// Reads a name out of a value the schema has checked.
fn choice(v: Value) -> &'static str {
    match v {
        Value::Choice(c) => c,
        _ => "",
    }
}

// ANCHOR: schema
/// Every photon setting, in the order the book lists them.
pub static SETTINGS: &[Setting] = &[
    Setting {
        name: "global_photons",
        flag: Some("photons"),
        kind: Kind::Int {
            min: 0,
            max: MAX_PHOTONS,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "photons",
        doc: "photons to store in the global map (with a medium: the global and volume maps together)",
        pass: Pass::Photons,
        source: Source::Integrator,
        get: |s| Value::Int(s.global_photons as i64),
        put: |s, v| s.global_photons = int(v) as usize,
    },
    Setting {
        name: "caustic_photons",
        flag: Some("caustic-photons"),
        kind: Kind::Int {
            min: 0,
            max: MAX_PHOTONS,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "photons",
        doc: "photons to store in the caustic map, built only if a mirror or glass surface exists (with a medium: the caustic and volume caustic maps together)",
        pass: Pass::Photons,
        source: Source::Integrator,
        get: |s| Value::Int(s.caustic_photons as i64),
        put: |s, v| s.caustic_photons = int(v) as usize,
    },
    Setting {
        name: "lookup_size",
        flag: Some("k"),
        kind: Kind::Int {
            min: 1,
            max: MAX_LOOKUP,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "photons",
        doc: "k, the photons gathered per radiance estimate",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Int(s.lookup_size as i64),
        put: |s, v| s.lookup_size = int(v) as usize,
    },
    Setting {
        name: "global_lookup_radius",
        flag: Some("radius"),
        kind: POSITIVE_LENGTH,
        auto: Auto::Switch("auto_radius"),
        number_sets: None,
        unit: "scene units",
        doc: "the largest gather radius in the global map",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Float(s.global_lookup_radius as f64),
        put: |s, v| s.global_lookup_radius = float(v),
    },
    Setting {
        name: "caustic_lookup_radius",
        flag: None,
        kind: POSITIVE_LENGTH,
        auto: Auto::No,
        number_sets: None,
        unit: "scene units",
        doc: "the largest gather radius in the caustic map",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Float(s.caustic_lookup_radius as f64),
        put: |s, v| s.caustic_lookup_radius = float(v),
    },
    Setting {
        name: "filter",
        flag: Some("filter"),
        kind: Kind::Choice(&["none", "cone", "gaussian"]),
        auto: Auto::No,
        number_sets: None,
        unit: "",
        doc: "the density filter: none, cone (Jensen's, k = 1.1) or gaussian (α = 0.918, β = 1.953), each normalised",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Choice(s.filter.name()),
        put: |s, v| s.filter = FilterKind::parse(choice(v)).unwrap_or(s.filter),
    },
    Setting {
        name: "normal_exclusion",
        flag: Some("normal-exclusion"),
        kind: Kind::Bool,
        auto: Auto::No,
        number_sets: Some("normal_threshold"),
        unit: "",
        doc: "the corner fix: skip photons whose stored normal disagrees with the surface's",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Bool(s.normal_exclusion),
        put: |s, v| s.normal_exclusion = boolean(v),
    },
    Setting {
        name: "normal_threshold",
        flag: None,
        kind: Kind::Float {
            min: -1.0,
            min_open: false,
            max: 1.0,
            max_open: false,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "cosine",
        doc: "the corner fix's least cosine between a photon's stored normal and the surface's",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Float(s.normal_threshold as f64),
        put: |s, v| s.normal_threshold = float(v),
    },
    Setting {
        name: "gather",
        flag: Some("gather"),
        kind: Kind::Choice(&["sphere", "disc"]),
        auto: Auto::No,
        number_sets: None,
        unit: "",
        doc: "the gather region: sphere, or disc (the sphere flattened along the normal to r/5)",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Choice(s.gather.name()),
        put: |s, v| s.gather = GatherShape::parse(choice(v)).unwrap_or(s.gather),
    },
    Setting {
        name: "boundary_correction",
        flag: Some("boundary-correction"),
        kind: Kind::Bool,
        auto: Auto::No,
        number_sets: None,
        unit: "",
        doc: "divide by the part of the gather disc the photons found cover (free edges, and corners with the corner fix)",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Bool(s.boundary_correction),
        put: |s, v| s.boundary_correction = boolean(v),
    },
    Setting {
        name: "final_gather",
        flag: Some("final-gather"),
        kind: Kind::Int {
            min: 0,
            max: MAX_FINAL_GATHER,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "rays",
        doc: "final-gather rays per first diffuse hit (0: read the global map where the eye ray lands)",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Int(s.final_gather as i64),
        put: |s, v| s.final_gather = int(v) as u32,
    },
    Setting {
        name: "auto_radius",
        flag: None,
        kind: Kind::Bool,
        auto: Auto::No,
        number_sets: None,
        unit: "",
        doc: "derive global_lookup_radius as 2 √(k A / (π N)) from the diffuse area A (on the command line: --radius auto)",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Bool(s.auto_radius),
        put: |s, v| s.auto_radius = boolean(v),
    },
    Setting {
        name: "aim_caustics",
        flag: Some("aim-caustics"),
        kind: Kind::Bool,
        auto: Auto::No,
        number_sets: None,
        unit: "",
        doc: "emit caustic photons only toward the mirrors' and glass's bounding spheres",
        pass: Pass::Photons,
        source: Source::Integrator,
        get: |s| Value::Bool(s.aim_caustics),
        put: |s, v| s.aim_caustics = boolean(v),
    },
    Setting {
        name: "sppm_passes",
        flag: Some("sppm"),
        kind: Kind::Int {
            min: 0,
            max: MAX_SPPM_PASSES,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "passes",
        doc: "stochastic progressive photon mapping: passes of global_photons photons each (0: off)",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Int(s.sppm_passes as i64),
        put: |s, v| s.sppm_passes = int(v) as u32,
    },
    Setting {
        name: "sppm_alpha",
        flag: Some("alpha"),
        kind: Kind::Float {
            min: 0.0,
            min_open: true,
            max: 1.0,
            max_open: true,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "",
        doc: "SPPM's α: the share of each pass's photons a pixel keeps (radius reduction)",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Float(s.sppm_alpha as f64),
        put: |s, v| s.sppm_alpha = float(v),
    },
    Setting {
        name: "volume_lookup_size",
        flag: None,
        kind: Kind::Int {
            min: 1,
            max: MAX_LOOKUP,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "photons",
        doc: "k of the volume radiance estimate (scenes with a medium)",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Int(s.volume_lookup_size as i64),
        put: |s, v| s.volume_lookup_size = int(v) as usize,
    },
    Setting {
        name: "volume_lookup_radius",
        flag: None,
        kind: POSITIVE_LENGTH,
        auto: Auto::No,
        number_sets: None,
        unit: "scene units",
        doc: "the largest gather radius in the volume maps",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| Value::Float(s.volume_lookup_radius as f64),
        put: |s, v| s.volume_lookup_radius = float(v),
    },
    Setting {
        name: "volume_step",
        flag: None,
        kind: POSITIVE_LENGTH,
        auto: Auto::Word,
        number_sets: None,
        unit: "scene units",
        doc: "the ray-marching step along eye rays in media (auto: 1/12 of the scene's largest coordinate, about 1/24 of its size; at most 256 steps a ray)",
        pass: Pass::Estimate,
        source: Source::Integrator,
        get: |s| {
            s.volume_step
                .map_or(Value::Auto, |v| Value::Float(v as f64))
        },
        put: |s, v| s.volume_step = (v != Value::Auto).then(|| float(v)),
    },
    Setting {
        name: "max_depth",
        flag: None,
        kind: Kind::Int {
            min: -1,
            max: MAX_DEPTH,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "bounces",
        doc: "the longest path in bounces; -1 unbounded (a safety cap of 256 applies)",
        pass: Pass::Photons,
        source: Source::Integrator,
        get: |s| Value::Int(s.max_depth.map_or(-1, |d| d as i64)),
        put: |s, v| s.max_depth = u32::try_from(int(v)).ok(),
    },
    Setting {
        name: "rr_depth",
        flag: None,
        kind: Kind::Int {
            min: 0,
            max: MAX_DEPTH,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "bounces",
        doc: "bounces before Russian roulette starts (0: at every diffuse bounce, Jensen's)",
        pass: Pass::Photons,
        source: Source::Integrator,
        get: |s| Value::Int(s.rr_depth as i64),
        put: |s, v| s.rr_depth = int(v) as u32,
    },
    Setting {
        name: "seed",
        flag: Some("seed"),
        kind: Kind::Int {
            min: 0,
            max: i64::MAX,
        },
        auto: Auto::No,
        number_sets: None,
        unit: "",
        doc: "the seed of every random stream",
        pass: Pass::Photons,
        source: Source::Integrator,
        get: |s| Value::Int(s.seed as i64),
        put: |s, v| s.seed = int(v) as u64,
    },
    Setting {
        name: "sampler",
        flag: Some("sampler"),
        kind: Kind::Choice(&["independent", "halton", "sobol"]),
        auto: Auto::No,
        number_sets: None,
        unit: "",
        doc: "where the random numbers of photon paths and pixel samples come from: independent, or the low-discrepancy halton and sobol",
        pass: Pass::Photons,
        source: Source::Sampler,
        get: |s| Value::Choice(s.sampler.name()),
        put: |s, v| s.sampler = SamplerKind::parse(choice(v)).unwrap_or(s.sampler),
    },
];
// ANCHOR_END: schema
