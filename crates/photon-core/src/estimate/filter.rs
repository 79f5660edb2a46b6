//! Filter: weights that count near photons more, sharpening caustics and edges.
//!
//! Each weight is paired with its normalisation `N_w = (1/πr²) ∫_disc w dA`, so that dividing
//! by it keeps a uniform density exact (the test below integrates every filter numerically).

use crate::scene::FilterKind;

/// Pavicic's Gaussian constants as Jensen gives them.
const ALPHA: f32 = 0.918;
const BETA: f32 = 1.953;

/// Weight of a photon at squared distance `d2` in a gather disc of squared radius `r2`.
#[inline]
pub fn weight(filter: FilterKind, d2: f32, r2: f32) -> f32 {
    match filter {
        FilterKind::None => 1.0,
        FilterKind::Cone { k } => (1.0 - (d2 / r2).sqrt() / k).max(0.0),
        FilterKind::Gaussian => {
            ALPHA * (1.0 - (1.0 - (-BETA * d2 / (2.0 * r2)).exp()) / (1.0 - (-BETA).exp()))
        }
    }
}

/// The filter's integral over the unit disc divided by π.
pub fn normalization(filter: FilterKind) -> f32 {
    match filter {
        FilterKind::None => 1.0,
        // Jensen's cone normalisation.
        FilterKind::Cone { k } => 1.0 - 2.0 / (3.0 * k),
        // ∫₀¹ α (1 − (1 − e^{−βs/2}) / (1 − e^{−β})) ds with s = d²/r²: α's 0.918 alone does not
        // make the Gaussian integrate to one, this does.
        FilterKind::Gaussian => {
            let e = 1.0 - (-BETA).exp();
            let inner = 1.0 - (2.0 / BETA) * (1.0 - (-BETA / 2.0).exp());
            ALPHA * (1.0 - inner / e)
        }
    }
}

/// The share of the filter's integral over the disc that lies within `s` r² of the centre
/// (`s` = ρ²/r², so 1 for the whole disc): `∫₀ˢ w du / N_w` with u = d²/r². The boundary
/// correction weighs a wedge its photons only partly reach by it, since a filter that counts
/// near photons more loses less of its estimate to a missing rim than to a missing centre.
/// Defined past 1 by the same formulas, for the wedge estimates that overshoot.
pub fn weight_within(filter: FilterKind, s: f32) -> f32 {
    let s = s.max(0.0);
    let integral = match filter {
        FilterKind::None => s,
        FilterKind::Cone { k } => s - (2.0 / 3.0) * s * s.sqrt() / k,
        FilterKind::Gaussian => {
            let e = 1.0 - (-BETA).exp();
            ALPHA * (s - (s - (2.0 / BETA) * (1.0 - (-BETA * s / 2.0).exp())) / e)
        }
    };
    integral / normalization(filter)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filters_integrate_to_one() {
        for f in [
            FilterKind::None,
            FilterKind::Cone { k: 1.1 },
            FilterKind::Cone { k: 2.0 },
            FilterKind::Gaussian,
        ] {
            // ∫ w dA / (π r² N_w) over the disc of radius 1 by the midpoint rule in d.
            let n = 100_000;
            let mut s = 0.0f64;
            for i in 0..n {
                let d = (i as f64 + 0.5) / n as f64;
                s += weight(f, (d * d) as f32, 1.0) as f64 * 2.0 * d / n as f64;
            }
            let total = s / normalization(f) as f64;
            assert!((total - 1.0).abs() < 1e-4, "{f:?}: {total}");
            assert!(weight(f, 0.0, 1.0) >= weight(f, 0.5, 1.0));
        }
    }

    /// `weight_within` is the integral of the weight, checked by the midpoint rule at several
    /// radii; 1 on the whole disc.
    #[test]
    fn weight_within_integrates_the_weight() {
        for f in [
            FilterKind::None,
            FilterKind::Cone { k: 1.1 },
            FilterKind::Gaussian,
        ] {
            for s in [0.1f32, 0.25, 0.5, 0.9, 1.0] {
                let n = 100_000;
                let mut sum = 0.0f64;
                for i in 0..n {
                    let u = (i as f64 + 0.5) / n as f64 * s as f64;
                    sum += weight(f, u as f32, 1.0) as f64 * s as f64 / n as f64;
                }
                let want = sum / normalization(f) as f64;
                let got = weight_within(f, s) as f64;
                assert!((got - want).abs() < 1e-4, "{f:?} at {s}: {got} vs {want}");
            }
            assert!((weight_within(f, 1.0) - 1.0).abs() < 1e-6);
        }
    }
}
