//! What the inspector makes of a recorded camera path: its heaviest branch's surfaces and media,
//! and what the eye pass did at the shaded point.

use super::record::{Gathered, Marched, Path, weighted_sum};
use super::{EstimateReport, HitReport, MarchStep, MediumReport, PixelInspection};
use crate::estimate::sight::Sight;
use crate::estimate::{GatherQuery, classify_gather_in_sight, estimate_radiance};
use crate::kdtree::NearestPhotons;
use crate::math::Rgb;
use crate::observe::{EyeEvent, EyeStep, EyeTerm, NoObserver};
use crate::photon::{PhotonMap, PhotonMaps};
use crate::scene::FilterKind;
use crate::world::World;

/// Fills `report`'s path fields from a recorded camera path: its heaviest branch through
/// mirrors, glass and media, and what the eye pass did where it was shaded.
pub(super) fn describe_path(
    world: &World,
    maps: &PhotonMaps,
    path: &Path,
    report: &mut PixelInspection,
) {
    let mut i = 0;
    let mut eye_tr = Rgb::ONE;
    loop {
        let part = &path[i];
        let next = part
            .children
            .iter()
            .copied()
            .filter(|&c| {
                matches!(
                    path[c].step,
                    Some(EyeStep::Reflect | EyeStep::Refract | EyeStep::Transmit)
                )
            })
            .max_by(|&a, &b| {
                let (wa, wb) = (path[a].weight.element_sum(), path[b].weight.element_sum());
                wa.total_cmp(&wb)
            });
        let marched = |k: usize, report: &mut PixelInspection| {
            for m in part.media.iter().filter(|m| m.after_hits == k) {
                let seg = medium_report(world, m, &part.terms, report.hits.len(), eye_tr);
                report.media.push(seg);
            }
        };
        for (k, &(shape, point, uv, wo, event)) in part.hits.iter().enumerate() {
            marched(k, report);
            let event = match event {
                EyeEvent::Specular => match next.and_then(|c| path[c].step) {
                    Some(EyeStep::Refract) => "refract",
                    _ => "reflect",
                },
                EyeEvent::Shade => "shade",
                EyeEvent::Cross => "cross",
                EyeEvent::BackFace => "back face",
            };
            report.hits.push(HitReport {
                point,
                shape: world.scene.shapes[shape as usize].name.clone(),
                shape_index: shape,
                wo,
                material: world.bsdf(shape).kind.name(),
                uv,
                albedo: world
                    .bsdf(shape)
                    .at(uv, &world.scene.textures)
                    .diffuse_reflectance(),
                textured: world.bsdf(shape).textures != Default::default(),
                event,
            });
        }
        marched(part.hits.len(), report);
        if part.hits.iter().any(|h| h.4 == EyeEvent::Shade) {
            report.surface_transmittance = eye_tr;
            shade_report(world, maps, path, i, report);
            return;
        }
        match next {
            Some(c) => {
                if path[c].step == Some(EyeStep::Transmit) {
                    eye_tr *= path[c].weight;
                }
                i = c;
            }
            None => return,
        }
    }
}

/// The shaded point's direct light, estimates, final gathering and glossy lobe.
fn shade_report(
    world: &World,
    maps: &PhotonMaps,
    path: &Path,
    i: usize,
    report: &mut PixelInspection,
) {
    let part = &path[i];
    report.direct = part
        .terms
        .iter()
        .filter(|(t, _)| *t == EyeTerm::Direct)
        .map(|(_, v)| *v)
        .sum();
    let (shape, uv) = part
        .hits
        .iter()
        .find(|h| h.4 == EyeEvent::Shade)
        .map_or((0, glam::Vec2::ZERO), |h| (h.0, h.2));
    for g in &part.gathers {
        if let Some(map) = maps.get(g.map) {
            report
                .estimates
                .push(estimate_report(world, map, (shape, uv), g));
        }
    }
    let rays: Vec<usize> = part
        .children
        .iter()
        .copied()
        .filter(|&c| path[c].step == Some(EyeStep::GatherRay))
        .collect();
    if !rays.is_empty() {
        let l = rays
            .iter()
            .map(|&c| path[c].weight * weighted_sum(path, c, &|_| true))
            .sum();
        report.final_gather = Some((rays.len() as u32, l));
    }
    report.glossy = part
        .children
        .iter()
        .filter(|&&c| path[c].step == Some(EyeStep::Glossy))
        .map(|&c| path[c].weight * weighted_sum(path, c, &|_| true))
        .sum();
}

/// One recorded estimate with what the inspector adds to it: the same estimate without and
/// with weighting and normal exclusion, and the gather sphere's photons with their verdicts.
fn estimate_report(
    world: &World,
    map: &PhotonMap,
    (shape, uv): (u32, glam::Vec2),
    g: &Gathered,
) -> EstimateReport {
    let q = g.query;
    let bsdf = world.bsdf(shape).at(uv, &world.scene.textures);
    let bsdf = &*bsdf;
    let s = &world.scene.settings;
    let weighted = if s.filter == FilterKind::None {
        FilterKind::Cone { k: 1.1 }
    } else {
        s.filter
    };
    let threshold = s.normal_threshold;
    let mut scratch = NearestPhotons::new(q.k);
    let mut variants = [Rgb::ZERO; 4];
    for (i, (f, ne)) in [
        (FilterKind::None, None),
        (weighted, None),
        (FilterKind::None, Some(threshold)),
        (weighted, Some(threshold)),
    ]
    .into_iter()
    .enumerate()
    {
        let qv = GatherQuery {
            filter: f,
            normal_cos: ne,
            ..q
        };
        variants[i] = estimate_radiance(map, bsdf, &qv, &NoObserver, &mut scratch, &mut 0.0);
    }
    let extent_d2 = if g.found == q.k {
        (g.r2 * 2.25).min(q.max_d2)
    } else {
        q.max_d2
    };
    let sight = s
        .visibility_test
        .then(|| Sight::at(&world.geometry, q.p, q.n));
    EstimateReport {
        sphere: classify_gather_in_sight(map, &q, extent_d2, sight),
        map: g.map,
        query: q,
        hint: g.hint,
        found: g.found,
        radius: g.r2.sqrt(),
        candidates: g.counts[1],
        rejected_normal: g.counts[2],
        visited: g.counts[0],
        value: g.value,
        variants,
        adaptive: crate::estimate::adaptive_choice(map, &q),
    }
}

/// A marched stretch of medium, its recorded terms binned into its steps.
fn medium_report(
    world: &World,
    m: &Marched,
    terms: &[(EyeTerm, Rgb)],
    before_hit: usize,
    eye_transmittance: Rgb,
) -> MediumReport {
    let n = m.steps.max(1);
    let dt = m.t_end / n as f32;
    let medium = world.scene.media.get(m.medium as usize);
    let mut steps: Vec<MarchStep> = (0..n)
        .map(|i| {
            let t = (i as f32 + 0.5) * dt;
            MarchStep {
                t,
                point: m.origin + m.dir * t,
                transmittance: medium.map_or(Rgb::ONE, |md| md.transmittance(t)),
                single: Rgb::ZERO,
                multiple: Rgb::ZERO,
                caustic: Rgb::ZERO,
            }
        })
        .collect();
    let bin = |t: f32| ((t / dt).max(0.0) as usize).min(n as usize - 1);
    for (term, v) in terms {
        match *term {
            EyeTerm::Single { t } => steps[bin(t)].single += *v,
            EyeTerm::Multiple { t } => steps[bin(t)].multiple += *v,
            EyeTerm::VolumeCaustic { t } => steps[bin(t)].caustic += *v,
            _ => {}
        }
    }
    MediumReport {
        medium: medium.map_or_else(|| format!("medium {}", m.medium), |md| md.name.clone()),
        before_hit,
        start: m.origin,
        length: m.t_end,
        step: dt,
        eye_transmittance,
        transmittance: m.transmittance,
        steps,
    }
}
