//! Emitting and tracing photons against answers worked out by hand: each light sends out its
//! power, in the distribution its kind prescribes; a point light's photons land by the inverse
//! square law; glass passes 1 − R of the light at normal incidence and reflects all of it past
//! the critical angle. (The book's chapters "Emitting photons" and "Tracing photons".)

use photon_core::World;
use photon_core::integrator::photon_mapper::photon_pass;
use photon_core::math::Rng;
use photon_core::observe::NoObserver;
use photon_core::photon::emit::emit;
use photon_core::photon::{PathKind, PhotonMap};
use photon_core::render::{NoProgress, RenderStats};
use photon_core::sampler::{PassSampler, SamplerKind};
use std::f32::consts::PI;
use std::path::Path;

/// A scene from its body (after a small sensor), with `photons` global photons and no caustic map.
fn world(body: &str, photons: usize) -> World {
    let text = format!(
        r#"<scene version="3.0.0">
    <integrator type="photon_mapper">
        <integer name="global_photons" value="{photons}"/>
        <integer name="caustic_photons" value="0"/>
    </integrator>
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
{body}
</scene>"#
    );
    World::new(photon_scene::load_str(&text, "test.xml", Path::new("."), &[]).unwrap())
}

/// A nearly black floor at y = 0, 100 × 100: it stores every photon that reaches it and sends
/// almost none back (a surface of reflectance 0 would store nothing: it is not diffuse at all).
const FLOOR: &str = r#"<shape type="rectangle">
        <transform name="to_world"><scale value="50"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.001"/></bsdf>
    </shape>"#;

/// Σ Φ / emitted of the map's photons of `kind` that satisfy `keep`.
fn stored(map: &PhotonMap, kind: PathKind, keep: impl Fn(glam::Vec3) -> bool) -> f64 {
    let part = map.part(kind).expect("photons of that kind");
    part.tree
        .iter()
        .filter(|p| keep(glam::Vec3::from(p.position)))
        .map(|p| p.power().x as f64)
        .sum::<f64>()
        * map.power_scale as f64
}

#[test]
fn every_light_sends_out_its_power_in_its_own_distribution() {
    let w = world(
        &format!(
            r#"{FLOOR}
    <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="10"/></emitter>
    <emitter type="spot">
        <transform name="to_world"><lookat origin="2, 3, 0" target="2, 0, 0" up="0, 0, 1"/></transform>
        <rgb name="intensity" value="20"/><float name="cutoff_angle" value="20"/><float name="beam_width" value="10"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="4"/></transform>
        <emitter type="area"><rgb name="radiance" value="3"/></emitter>
    </shape>"#
        ),
        1000,
    );
    let powers: Vec<f64> = w
        .lights
        .sources
        .iter()
        .map(|l| l.power().x as f64)
        .collect();
    // Point: 4π I; spot: 2π I ∫ falloff sin θ dθ; area: π L A (A = 4, one-sided).
    let (point, area) = (
        4.0 * std::f64::consts::PI * 10.0,
        std::f64::consts::PI * 3.0 * 4.0,
    );
    // Every sampler: independent numbers (2 000 000 photons) and the sequences (400 000: they
    // converge faster, the same bounds hold).
    for kind in SamplerKind::ALL {
        let n: usize = if kind == SamplerKind::Independent {
            2_000_000
        } else {
            400_000
        };
        let pass = PassSampler::new(kind, 5, 0);
        let mut sum = vec![0.0f64; powers.len()];
        let mut count = vec![0usize; powers.len()];
        let mut spot_in_beam = 0usize;
        let mut spot_count = 0usize;
        let mut area_cos = 0.0f64;
        let mut area_count = 0usize;
        for i in 0..n as u64 {
            let mut sampler = pass.path(i, Rng::stream(5, 0, i));
            let e = emit(&w, &mut sampler).expect("every light emits");
            sum[e.light] += e.power.x as f64;
            count[e.light] += 1;
            match w.lights.sources[e.light].kind_name() {
                "spot" => {
                    let theta = e
                        .dir
                        .dot(-glam::Vec3::Y)
                        .clamp(-1.0, 1.0)
                        .acos()
                        .to_degrees();
                    assert!(
                        theta <= 20.0 + 1e-3,
                        "a spot photon outside the cutoff: {theta}°"
                    );
                    spot_count += 1;
                    spot_in_beam += (theta <= 10.0) as usize;
                }
                "area" => {
                    // The rectangle faces down (−y): cosine-distributed about its normal.
                    let c = e.dir.dot(-glam::Vec3::Y);
                    assert!(c > 0.0, "an area photon leaving backwards");
                    area_cos += c as f64;
                    area_count += 1;
                }
                _ => {}
            }
        }
        let names: Vec<&str> = w.lights.sources.iter().map(|l| l.kind_name()).collect();
        for (i, name) in names.iter().enumerate() {
            // Lights are picked in proportion to their power…
            let share = count[i] as f64 / n as f64;
            let p = w.lights.pick_probability(i) as f64;
            assert!(
                (share - p).abs() < 4.0 * (p * (1.0 - p) / n as f64).sqrt(),
                "{kind:?} {name}: picked {share}, P {p}"
            );
            // …and each photon carries its light's emission over the density it was drawn with:
            // on average, times the pick probability, the light's power.
            let sent = sum[i] / count[i] as f64 * p;
            assert!(
                (sent / powers[i] - 1.0).abs() < 0.005,
                "{kind:?} {name}: sends {sent}, its power is {}",
                powers[i]
            );
        }
        let by = |k: &str| powers[names.iter().position(|n| *n == k).unwrap()];
        assert!((by("point") / point - 1.0).abs() < 1e-4);
        assert!((by("area") / area - 1.0).abs() < 1e-4);
        // Directions inside the cutoff are uniform over its cone: the share inside the beam width
        // is the solid-angle ratio (1 − cos 10°) / (1 − cos 20°).
        let share = spot_in_beam as f64 / spot_count as f64;
        let expected = (1.0 - 10f64.to_radians().cos()) / (1.0 - 20f64.to_radians().cos());
        assert!(
            (share - expected).abs() < 0.01,
            "{kind:?}: beam share {share} vs {expected}"
        );
        // Cosine-weighted: the mean cosine is 2/3.
        let mean_cos = area_cos / area_count as f64;
        assert!(
            (mean_cos - 2.0 / 3.0).abs() < 0.005,
            "{kind:?}: mean cos {mean_cos}"
        );
    }
}

#[test]
fn a_point_lights_photons_land_by_the_inverse_square_law() {
    let h = 1.0f32;
    let w = world(
        &format!(
            r#"{FLOOR}
    <emitter type="point"><point name="position" x="0" y="{h}" z="0"/><rgb name="intensity" value="1"/></emitter>"#
        ),
        200_000,
    );
    let maps = photon_pass(&w, &NoObserver, &NoProgress, &mut RenderStats::default());
    let g = maps.global.as_ref().unwrap();
    // The power through a disc of radius r under the light: I times its solid angle.
    for r in [0.5f32, 1.0, 3.0] {
        let got = stored(g, PathKind::Direct, |p| p.x * p.x + p.z * p.z <= r * r);
        let want = 2.0 * PI * (1.0 - h / (h * h + r * r).sqrt());
        assert!(
            (got / want as f64 - 1.0).abs() < 0.02,
            "r {r}: {got} stored, {want} expected"
        );
    }
}

/// A narrow spot straight down through one glass interface at y = 1 onto the black floor, or
/// from inside the glass up at an angle: what the floor receives is what the interface passes.
fn through_glass(light: &str) -> f64 {
    let w = world(
        &format!(
            r#"{FLOOR}
    <shape type="rectangle">
        <transform name="to_world"><scale value="50"/><rotate x="1" angle="-90"/><translate y="1"/></transform>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>
    </shape>
    {light}"#
        ),
        100_000,
    );
    let maps = photon_pass(&w, &NoObserver, &NoProgress, &mut RenderStats::default());
    let g = maps.global.as_ref().unwrap();
    let on_floor = |p: glam::Vec3| p.y.abs() < 0.01;
    let total: f64 = [PathKind::Direct, PathKind::Caustic]
        .into_iter()
        .filter(|k| g.part(*k).is_some())
        .map(|k| stored(g, k, on_floor))
        .sum();
    total / w.lights.sources[0].power().x as f64
}

/// A spot light of intensity 1 and a 1° cone from `origin` toward `target`.
fn narrow_spot(origin: &str, target: &str) -> String {
    format!(
        r#"<emitter type="spot">
        <transform name="to_world"><lookat origin="{origin}" target="{target}" up="0, 0, 1"/></transform>
        <rgb name="intensity" value="1"/><float name="cutoff_angle" value="1"/><float name="beam_width" value="1"/>
    </emitter>"#
    )
}

#[test]
fn glass_passes_what_fresnel_says_and_reflects_everything_past_the_critical_angle() {
    // From above at normal incidence: 1 − ((η − 1)/(η + 1))² = 0.96 passes into the glass.
    let down = narrow_spot("0, 2, 0", "0, 0, 0");
    let passed = through_glass(&down);
    assert!((passed - 0.96).abs() < 0.004, "passed {passed}");
    // From inside the glass at 60° from the normal (critical angle asin(1/1.5) = 41.8°): total
    // internal reflection sends everything back down to the floor.
    let steep = narrow_spot("0, 0.5, 0", "0.866, 1, 0");
    let back = through_glass(&steep);
    assert!((back - 1.0).abs() < 0.004, "reflected back {back}");
    // At 20° inside, below the critical angle, only the Fresnel reflectance comes back (4.9 %
    // for unpolarised light at η = 1.5 from the dense side at 20°).
    let shallow = narrow_spot("0, 0.5, 0", "0.182, 1, 0");
    let r = through_glass(&shallow);
    let (ci, eta) = (20f64.to_radians().cos(), 1.5f64);
    let st = eta * 20f64.to_radians().sin();
    let ct = (1.0 - st * st).sqrt();
    let rs = ((eta * ci - ct) / (eta * ci + ct)).powi(2);
    let rp = ((eta * ct - ci) / (eta * ct + ci)).powi(2);
    let fresnel = 0.5 * (rs + rp);
    assert!(
        (r - fresnel).abs() < 0.004,
        "reflected {r} vs Fresnel {fresnel}"
    );
}
