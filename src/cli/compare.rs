//! `photon compare`: error metrics of an image against a reference.

use anyhow::Result;
use clap::Args;
use photon_core::image::{Image, rel_mse};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `photon compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The image to judge (EXR for radiance; PNG is decoded from sRGB).
    pub image: PathBuf,
    /// The reference image.
    pub reference: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `photon compare`.
pub fn run(a: CompareArgs) -> Result<()> {
    let x = Image::read(&a.image)?;
    let r = Image::read(&a.reference)?;
    let rel = rel_mse(&x, &r)?;
    let n = (3 * x.data.len()).max(1) as f64;
    let mut se = 0.0f64;
    let mut max_err = 0.0f64;
    for (p, q) in x.data.iter().zip(&r.data) {
        for c in 0..3 {
            let d = (p[c] - q[c]) as f64;
            se += d * d;
            max_err = max_err.max(d.abs());
        }
    }
    let rmse = (se / n).sqrt();
    let ratio = x.mean() / r.mean().max(1e-30);
    if a.json {
        println!(
            "{}",
            json!({ "relmse": rel, "rmse": rmse, "max_error": max_err, "mean": x.mean(), "reference_mean": r.mean(), "mean_ratio": ratio })
        );
    } else {
        println!(
            "relMSE {rel:.5}  RMSE {rmse:.5}  max error {max_err:.4}  mean {:.5} vs {:.5} (ratio {ratio:.4})",
            x.mean(),
            r.mean()
        );
    }
    Ok(())
}
