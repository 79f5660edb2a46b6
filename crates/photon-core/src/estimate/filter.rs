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
}
