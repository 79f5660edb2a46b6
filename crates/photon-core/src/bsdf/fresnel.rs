//! Fresnel reflectance of a smooth dielectric interface.

/// Unpolarised Fresnel reflectance for light arriving with `cos_i` (signed: positive on the
/// outside) at an interface of relative index `eta = n_inside / n_outside`.
///
/// Returns `(R, cos_t, eta_it)`: the reflectance, the (signed, opposite to `cos_i`) cosine of the
/// refracted direction, and the ratio of indices transmitted/incident side. Total internal
/// reflection gives `R = 1, cos_t = 0`.
// ANCHOR: fresnel
pub fn fresnel_dielectric(cos_i: f32, eta: f32) -> (f32, f32, f32) {
    let eta_it = if cos_i >= 0.0 { eta } else { 1.0 / eta };
    let eta_ti = 1.0 / eta_it;
    let ci = cos_i.abs().min(1.0);
    let sin2_t = eta_ti * eta_ti * (1.0 - ci * ci).max(0.0);
    if sin2_t >= 1.0 {
        return (1.0, 0.0, eta_it);
    }
    let ct = (1.0 - sin2_t).max(0.0).sqrt();
    let rs = (ci - eta_it * ct) / (ci + eta_it * ct);
    let rp = (eta_it * ci - ct) / (eta_it * ci + ct);
    let r = 0.5 * (rs * rs + rp * rp);
    (r, if cos_i >= 0.0 { -ct } else { ct }, eta_it)
}
// ANCHOR_END: fresnel

/// Fresnel transmittance from the amplitude transmission coefficients, independent of
/// [`fresnel_dielectric`]'s `1 − R`: the test of `R + T = 1` compares the two.
pub fn fresnel_transmittance(cos_i: f32, eta: f32) -> f32 {
    let eta_it = if cos_i >= 0.0 { eta } else { 1.0 / eta };
    let ci = cos_i.abs().min(1.0);
    let sin2_t = (1.0 - ci * ci) / (eta_it * eta_it);
    if sin2_t >= 1.0 {
        return 0.0;
    }
    let ct = (1.0 - sin2_t).sqrt();
    let ts = 2.0 * ci / (ci + eta_it * ct);
    let tp = 2.0 * ci / (eta_it * ci + ct);
    eta_it * ct / ci * 0.5 * (ts * ts + tp * tp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflectance_plus_transmittance_is_one() {
        for &eta in &[1.0001f32, 1.33, 1.5, 1.5046, 2.4, 1.0 / 1.5] {
            for i in 0..=200 {
                let c = -1.0 + 2.0 * i as f32 / 200.0;
                if c == 0.0 {
                    continue;
                }
                let (r, _, _) = fresnel_dielectric(c, eta);
                let t = fresnel_transmittance(c, eta);
                assert!((0.0..=1.0).contains(&r));
                assert!((r + t - 1.0).abs() < 2e-4, "eta {eta} cos {c}: R {r} T {t}");
            }
        }
    }

    /// Reciprocity of the delta lobes: light refracted one way sees the same reflectance as
    /// light coming back along the refracted direction.
    #[test]
    fn fresnel_is_symmetric_along_a_refracted_pair() {
        for &eta in &[1.33f32, 1.5, 2.4] {
            for i in 1..100 {
                let c = i as f32 / 100.0;
                let (r, ct, _) = fresnel_dielectric(c, eta);
                let (r_back, c_back, _) = fresnel_dielectric(ct, eta);
                assert!(
                    (r - r_back).abs() < 1e-4,
                    "eta {eta} cos {c}: {r} vs {r_back}"
                );
                assert!((c_back - c).abs() < 1e-4);
            }
        }
    }

    #[test]
    fn normal_incidence_and_tir() {
        let (r, ct, _) = fresnel_dielectric(1.0, 1.5);
        assert!((r - 0.04).abs() < 1e-6);
        assert!((ct + 1.0).abs() < 1e-6);
        // From inside glass at 60° from the normal: past the critical angle (41.8°).
        let (r, ct, _) = fresnel_dielectric(-0.5, 1.5);
        assert_eq!((r, ct), (1.0, 0.0));
    }
}
