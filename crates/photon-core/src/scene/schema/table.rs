//! The settings themselves: [`SETTINGS`], one entry per setting, in the order the book lists
//! them, and the ranges they share.

use super::{Auto, Kind, Pass, Setting, Source, Value};
use crate::sampler::SamplerKind;
use crate::scene::{FilterKind, GatherShape, PhotonTracing};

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
#[rustfmt::skip]
pub static SETTINGS: &[Setting] = &[
    Setting::new("global_photons", Kind::Int { min: 0, max: MAX_PHOTONS }, Pass::Photons, |s| Value::Int(s.global_photons as i64), |s, v| s.global_photons = int(v) as usize).with_flag("photons").with_unit("photons").with_doc("photons to store in the global map (with a medium: the global and volume maps together)"),
    Setting::new("caustic_photons", Kind::Int { min: 0, max: MAX_PHOTONS }, Pass::Photons, |s| Value::Int(s.caustic_photons as i64), |s, v| s.caustic_photons = int(v) as usize).with_flag("caustic-photons").with_unit("photons").with_doc("photons to store in the caustic map, built only if a mirror or glass surface exists (with a medium: the caustic and volume caustic maps together)"),
    Setting::new("lookup_size", Kind::Int { min: 1, max: MAX_LOOKUP }, Pass::Estimate, |s| Value::Int(s.lookup_size as i64), |s, v| s.lookup_size = int(v) as usize).with_flag("k").with_unit("photons").with_doc("k, the photons gathered per radiance estimate"),
    Setting::new("global_lookup_radius", POSITIVE_LENGTH, Pass::Estimate, |s| Value::Float(s.global_lookup_radius as f64), |s, v| s.global_lookup_radius = float(v)).with_flag("radius").with_auto(Auto::Switch("auto_radius")).with_word_sets("adaptive", "adaptive_radius").with_unit("scene units").with_doc("the largest gather radius in the global map, when auto_radius is off (giving a radius switches it off; adaptive: each estimate chooses its own radius within the automatic one)"),
    Setting::new("caustic_lookup_radius", POSITIVE_LENGTH, Pass::Estimate, |s| s.caustic_lookup_radius.map_or(Value::Auto, |v| Value::Float(v as f64)), |s, v| s.caustic_lookup_radius = (v != Value::Auto).then(|| float(v))).with_auto(Auto::Word).with_unit("scene units").with_doc("the largest gather radius in the caustic map (auto: a fifth of the global radius, so it scales with the scene)"),
    Setting::new("filter", Kind::Choice(&["none", "cone", "gaussian"]), Pass::Estimate, |s| Value::Choice(s.filter.name()), |s, v| s.filter = FilterKind::parse(choice(v)).unwrap_or(s.filter)).with_flag("filter").with_doc("the density filter: none, cone (Jensen's, k = 1.1) or gaussian (α = 0.918, β = 1.953), each normalised"),
    Setting::new("normal_exclusion", Kind::Bool, Pass::Estimate, |s| Value::Bool(s.normal_exclusion), |s, v| s.normal_exclusion = boolean(v)).with_flag("normal-exclusion").with_number_sets("normal_threshold").with_doc("the corner fix: skip photons whose stored normal disagrees with the surface's"),
    Setting::new("normal_threshold", Kind::Float { min: -1.0, min_open: false, max: 1.0, max_open: false }, Pass::Estimate, |s| Value::Float(s.normal_threshold as f64), |s, v| s.normal_threshold = float(v)).with_unit("cosine").with_doc("the corner fix's least cosine between a photon's stored normal and the surface's"),
    Setting::new("gather", Kind::Choice(&["sphere", "disc"]), Pass::Estimate, |s| Value::Choice(s.gather.name()), |s, v| s.gather = GatherShape::parse(choice(v)).unwrap_or(s.gather)).with_flag("gather").with_doc("the gather region: sphere, or disc (the sphere flattened along the normal to r/5)"),
    Setting::new("boundary_correction", Kind::Bool, Pass::Estimate, |s| Value::Bool(s.boundary_correction), |s, v| s.boundary_correction = boolean(v)).with_flag("boundary-correction").with_doc("divide by the part of the gather disc the photons found cover (free edges, and corners with the corner fix)"),
    Setting::new("visibility_test", Kind::Bool, Pass::Estimate, |s| Value::Bool(s.visibility_test), |s, v| s.visibility_test = boolean(v)).with_flag("visibility-test").with_doc("count a gathered photon only if the shaded point sees it: no light through a thin wall from the room beside (a floor running under the wall)"),
    Setting::new("final_gather", Kind::Int { min: 0, max: MAX_FINAL_GATHER }, Pass::Estimate, |s| Value::Int(s.final_gather as i64), |s, v| s.final_gather = int(v) as u32).with_flag("final-gather").with_unit("rays").with_doc("final-gather rays per first diffuse hit (0: read the global map where the eye ray lands)"),
    Setting::new("auto_radius", Kind::Bool, Pass::Estimate, |s| Value::Bool(s.auto_radius), |s, v| s.auto_radius = boolean(v)).with_doc("derive global_lookup_radius as 2 √(k A / (π N)) from the diffuse area A, so the radius scales with the scene (on the command line: --radius auto)"),
    Setting::new("adaptive_radius", Kind::Bool, Pass::Estimate, |s| Value::Bool(s.adaptive_radius), |s, v| s.adaptive_radius = boolean(v)).with_doc("choose each estimate's radius, from k/4 to 4k photons, where its estimated bias and noise balance (on the command line: --radius adaptive)"),
    Setting::new("aim_caustics", Kind::Bool, Pass::Photons, |s| Value::Bool(s.aim_caustics), |s, v| s.aim_caustics = boolean(v)).with_flag("aim-caustics").with_doc("emit caustic photons only toward the mirrors' and glass's bounding spheres"),
    Setting::new("photon_tracing", Kind::Choice(&["uniform", "adaptive"]), Pass::Photons, |s| Value::Choice(s.photon_tracing.name()), |s, v| s.photon_tracing = PhotonTracing::parse(choice(v)).unwrap_or(s.photon_tracing)).with_flag("photon-tracing").with_doc("how photon paths are chosen: uniform (independent paths from the lights), or adaptive (a Markov chain that keeps to paths whose photons land where the camera looks; for light that reaches the view through a narrow opening)"),
    Setting::new("sppm_passes", Kind::Int { min: 0, max: MAX_SPPM_PASSES }, Pass::Estimate, |s| Value::Int(s.sppm_passes as i64), |s, v| s.sppm_passes = int(v) as u32).with_flag("sppm").with_unit("passes").with_doc("stochastic progressive photon mapping: passes of global_photons photons each (0: off)"),
    Setting::new("sppm_alpha", Kind::Float { min: 0.0, min_open: true, max: 1.0, max_open: true }, Pass::Estimate, |s| Value::Float(s.sppm_alpha as f64), |s, v| s.sppm_alpha = float(v)).with_flag("alpha").with_doc("SPPM's α: the share of each pass's photons a pixel keeps (radius reduction)"),
    Setting::new("volume_lookup_size", Kind::Int { min: 1, max: MAX_LOOKUP }, Pass::Estimate, |s| Value::Int(s.volume_lookup_size as i64), |s, v| s.volume_lookup_size = int(v) as usize).with_unit("photons").with_doc("k of the volume radiance estimate (scenes with a medium)"),
    Setting::new("volume_lookup_radius", POSITIVE_LENGTH, Pass::Estimate, |s| s.volume_lookup_radius.map_or(Value::Auto, |v| Value::Float(v as f64)), |s, v| s.volume_lookup_radius = (v != Value::Auto).then(|| float(v))).with_auto(Auto::Word).with_unit("scene units").with_doc("the largest gather radius in the volume maps (auto: the global radius, so it scales with the scene)"),
    Setting::new("volume_step", POSITIVE_LENGTH, Pass::Estimate, |s| s.volume_step.map_or(Value::Auto, |v| Value::Float(v as f64)), |s, v| s.volume_step = (v != Value::Auto).then(|| float(v))).with_auto(Auto::Word).with_unit("scene units").with_doc("the ray-marching step along eye rays in media (auto: 1/12 of the scene's largest coordinate, about 1/24 of its size; at most 256 steps a ray)"),
    Setting::new("max_depth", Kind::Int { min: -1, max: MAX_DEPTH }, Pass::Photons, |s| Value::Int(s.max_depth.map_or(-1, |d| d as i64)), |s, v| s.max_depth = u32::try_from(int(v)).ok()).with_unit("bounces").with_doc("the longest path in bounces; -1 unbounded (a safety cap of 256 applies)"),
    Setting::new("rr_depth", Kind::Int { min: 0, max: MAX_DEPTH }, Pass::Photons, |s| Value::Int(s.rr_depth as i64), |s, v| s.rr_depth = int(v) as u32).with_unit("bounces").with_doc("bounces before Russian roulette starts (0: at every diffuse bounce, Jensen's)"),
    Setting::new("emission_cap", Kind::Int { min: 1, max: 1_000_000 }, Pass::Photons, |s| Value::Int(s.emission_cap as i64), |s, v| s.emission_cap = int(v) as u32).with_flag("emission-cap").with_unit("paths per photon").with_doc("the most photon paths a map emits per photon it is asked to store; a map that reaches it stops with fewer photons and a warning (its lights barely reach what stores photons)"),
    Setting::new("seed", Kind::Int { min: 0, max: i64::MAX }, Pass::Photons, |s| Value::Int(s.seed as i64), |s, v| s.seed = int(v) as u64).with_flag("seed").with_doc("the seed of every random stream"),
    Setting::new("sampler", Kind::Choice(&["independent", "halton", "sobol"]), Pass::Photons, |s| Value::Choice(s.sampler.name()), |s, v| s.sampler = SamplerKind::parse(choice(v)).unwrap_or(s.sampler)).with_flag("sampler").with_source(Source::Sampler).with_doc("where the random numbers of photon paths and pixel samples come from: independent, or the low-discrepancy halton and sobol"),
];
// ANCHOR_END: schema
