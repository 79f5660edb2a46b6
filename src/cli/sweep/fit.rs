//! What a sweep's measurements say: the time to reach a target error along the Pareto
//! frontier, the log-log slope of error against photons, and another renderer's curve read
//! from its CSV.

use super::runs::Run;
use anyhow::{Context, Result};
use std::path::Path;

/// The time at which the best error reached so far first drops to `target`: along the Pareto
/// frontier (runs sorted by time, each better than every faster one), interpolated in log-log
/// between the two runs around the target. `None` if no run reaches it.
pub fn time_to_reach(points: &[(f64, f64)], target: f64) -> Option<f64> {
    let mut p: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(t, e)| *t > 0.0 && *e > 0.0)
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut frontier: Vec<(f64, f64)> = Vec::new();
    for q in p {
        if frontier.last().is_none_or(|l| q.1 < l.1) {
            frontier.push(q);
        }
    }
    let first = frontier.first()?;
    if first.1 <= target {
        return Some(first.0);
    }
    for w in frontier.windows(2) {
        let ((t0, e0), (t1, e1)) = (w[0], w[1]);
        if e1 <= target {
            let f = (target.ln() - e0.ln()) / (e1.ln() - e0.ln());
            return Some((t0.ln() + f * (t1.ln() - t0.ln())).exp());
        }
    }
    None
}

/// The least-squares slope of `ln y` against `ln x` (the exponent `a` of `y ∝ xᵃ`), over the
/// points with both positive; `None` with fewer than three distinct `x`.
pub fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    let p: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let mut xs: Vec<f64> = p.iter().map(|q| q.0).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    if xs.len() < 3 {
        return None;
    }
    let n = p.len() as f64;
    let (mx, my) = (
        p.iter().map(|q| q.0).sum::<f64>() / n,
        p.iter().map(|q| q.1).sum::<f64>() / n,
    );
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let sxx: f64 = p.iter().map(|q| (q.0 - mx) * (q.0 - mx)).sum();
    Some(sxy / sxx)
}

/// The convergence of the photon runs with the most samples per pixel (the least eye noise) and
/// the first run's other settings: the fitted exponent of relMSE against the global
/// photon count, and what it was fitted on.
pub(super) fn photon_convergence(runs: &[Run]) -> Option<(f64, u32, usize)> {
    let first = runs.iter().find(|r| r.integrator == "photon")?;
    let photon: Vec<&Run> = runs
        .iter()
        .filter(|r| r.integrator == "photon" && r.series() == first.series())
        .collect();
    let spp = photon.iter().map(|r| r.spp).max()?;
    let pts: Vec<(f64, f64)> = photon
        .iter()
        .filter(|r| r.spp == spp)
        .map(|r| (r.photons as f64, r.rel_mse))
        .collect();
    loglog_slope(&pts).map(|s| (s, spp, pts.len()))
}

/// Reads (seconds, relMSE) pairs from a sweep CSV, as the app's charts window reads it: one
/// reader, so a file the one accepts the other does too, with the same `file:line:col` errors.
pub(super) fn read_curve(path: &Path) -> Result<Vec<(f64, f64)>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let sweep = photon_scene::table::read_sweep(&text, &path.display().to_string())
        .map_err(anyhow::Error::msg)?;
    Ok(sweep.seconds.into_iter().zip(sweep.error).collect())
}

#[cfg(test)]
mod tests {
    use super::{loglog_slope, time_to_reach};

    #[test]
    fn loglog_slope_recovers_a_power_law() {
        let pts: Vec<(f64, f64)> = [1e4, 3e4, 1e5, 3e5]
            .iter()
            .map(|&x: &f64| (x, 2.0 * x.powf(-0.7)))
            .collect();
        assert!((loglog_slope(&pts).unwrap() + 0.7).abs() < 1e-9);
        assert_eq!(loglog_slope(&pts[..2]), None);
    }

    #[test]
    fn time_to_reach_follows_the_frontier() {
        // Errors 0.1 at 1 s, 0.02 at 2 s (and a slower, worse run), 0.005 at 8 s.
        let pts = [(1.0, 0.1), (2.0, 0.02), (3.0, 0.05), (8.0, 0.005)];
        let t = time_to_reach(&pts, 0.01).unwrap();
        // Between (2, 0.02) and (8, 0.005) in log-log: halfway in log error → √(2·8) = 4.
        assert!((t - 4.0).abs() < 1e-9, "{t}");
        assert_eq!(time_to_reach(&pts, 0.2), Some(1.0));
        assert_eq!(time_to_reach(&pts, 0.001), None);
    }
}
