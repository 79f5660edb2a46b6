//! `photon compare`: error metrics of an image against a reference.

use anyhow::{Result, bail};
use clap::Args;
use photon_core::image::{Image, error_heat_map, rel_denominator, rel_se};
use photon_core::math::luminance;
use serde_json::json;
use std::path::{Path, PathBuf};

/// Arguments of `photon compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The image to judge (EXR for radiance; PNG is decoded from sRGB).
    pub image: PathBuf,
    /// The reference image.
    pub reference: PathBuf,
    /// Only pixels where this image is bright (luminance > 0.5) count.
    #[arg(long)]
    pub mask: Option<PathBuf>,
    /// Write the per-pixel error (relMSE term, log scale: black ≤ 10⁻⁴, white ≥ 1) as a PNG.
    #[arg(long, value_name = "OUT.png")]
    pub heatmap: Option<PathBuf>,
    /// Write NVIDIA's FLIP error map (magma colours: black = no visible difference) as a PNG.
    #[arg(long, value_name = "OUT.png")]
    pub flip_map: Option<PathBuf>,
    /// The same render with other seeds: splits the error into noise (the images' variance
    /// about their mean) and bias (the mean's own error), both in relMSE's units.
    #[arg(long, value_delimiter = ',', value_name = "IMAGE,...")]
    pub repeats: Vec<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The error of a render split over several renders that differ only in their seed: relMSE =
/// bias + noise in expectation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorSplit {
    /// Renders.
    pub renders: usize,
    /// Mean over pixels and channels of the renders' sample variance over (r² + 0.01): what a
    /// single render's relMSE owes to noise.
    pub noise: f64,
    /// relMSE of the renders' mean, less the noise the mean keeps (noise / n): an unbiased
    /// estimate of the squared bias (so it can come out slightly negative when the bias is
    /// lost in the noise).
    pub bias: f64,
}

/// [`ErrorSplit`] of `renders` (at least two, all the reference's size) against `r` over the
/// pixels `keep` selects.
pub fn split_error(renders: &[Image], r: &Image, keep: impl Fn(usize) -> bool) -> ErrorSplit {
    let n = renders.len();
    assert!(n >= 2, "a split needs two renders or more");
    let (mut noise, mut mean_err, mut pixels) = (0.0f64, 0.0f64, 0usize);
    for (i, q) in r.data.iter().enumerate() {
        if !keep(i) {
            continue;
        }
        pixels += 1;
        let mean = renders.iter().map(|img| img.data[i]).sum::<glam::Vec3>() / n as f32;
        mean_err += rel_se(mean, *q) as f64;
        for c in 0..3 {
            let var = renders
                .iter()
                .map(|img| (img.data[i][c] as f64 - mean[c] as f64).powi(2))
                .sum::<f64>()
                / (n - 1) as f64;
            // The same weight as `rel_se`'s, per channel.
            noise += var / rel_denominator(q[c] as f64) / 3.0;
        }
    }
    let pixels = pixels.max(1) as f64;
    let noise = noise / pixels;
    ErrorSplit {
        renders: n,
        noise,
        bias: mean_err / pixels - noise / n as f64,
    }
}

/// The metrics of `photon compare`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Metrics {
    /// Pixels compared.
    pub pixels: usize,
    /// Mean over pixels and channels of (x − r)² / (r² + 0.01).
    pub relmse: f64,
    /// Root mean squared error.
    pub rmse: f64,
    /// Mean absolute error.
    pub mae: f64,
    /// Largest absolute error of a channel.
    pub max_error: f64,
    /// Mean luminance of the image and of the reference.
    pub mean_luminance: (f64, f64),
}

impl Metrics {
    /// Mean luminance of the image over the reference's: 1 when both are black, infinite when
    /// only the reference is (JSON writes it as null).
    pub fn mean_ratio(&self) -> f64 {
        match self.mean_luminance {
            (0.0, 0.0) => 1.0,
            (_, 0.0) => f64::INFINITY,
            (x, r) => x / r,
        }
    }
}

/// The metrics of `x` against `r` over the pixels `keep` selects.
pub fn metrics(x: &Image, r: &Image, keep: impl Fn(usize) -> bool) -> Metrics {
    let mut m = Metrics::default();
    let (mut se, mut ae, mut rel, mut lx, mut lr) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (i, (p, q)) in x.data.iter().zip(&r.data).enumerate() {
        if !keep(i) {
            continue;
        }
        m.pixels += 1;
        rel += rel_se(*p, *q) as f64;
        lx += luminance(*p) as f64;
        lr += luminance(*q) as f64;
        for c in 0..3 {
            let d = (p[c] - q[c]) as f64;
            se += d * d;
            ae += d.abs();
            m.max_error = m.max_error.max(d.abs());
        }
    }
    let n = m.pixels.max(1) as f64;
    m.relmse = rel / n;
    m.rmse = (se / (3.0 * n)).sqrt();
    m.mae = ae / (3.0 * n);
    m.mean_luminance = (lx / n, lr / n);
    m
}

/// Refuses a FLIP map when photon was built without FLIP (the `flip` feature), before any work.
fn check_flip_map(map_out: Option<&Path>) -> Result<()> {
    if !cfg!(feature = "flip") && map_out.is_some() {
        bail!(
            "--flip-map: this photon was built without NVIDIA's FLIP (the `flip` feature, on by default)"
        );
    }
    Ok(())
}

/// Mean LDR-FLIP over the pixels `keep` selects, its map written to `map_out` if asked for;
/// `None` when photon was built without FLIP (the `flip` feature).
#[cfg(feature = "flip")]
fn flip_of(
    x: &Image,
    r: &Image,
    keep: impl Fn(usize) -> bool,
    map_out: Option<&Path>,
) -> Result<Option<f64>> {
    let (mean, map) = flip(x, r, keep);
    if let Some(out) = map_out {
        write_flip_map(&map, x, out)?;
    }
    Ok(Some(mean))
}

/// Built without FLIP: no FLIP number (a map was refused by [`check_flip_map`]).
#[cfg(not(feature = "flip"))]
fn flip_of(
    _: &Image,
    _: &Image,
    _: impl Fn(usize) -> bool,
    _: Option<&Path>,
) -> Result<Option<f64>> {
    Ok(None)
}

/// Mean LDR-FLIP (NVIDIA's perceptual difference, 0 = none, 1 = maximal) of `x` against `r`,
/// both shown as their PNGs would be (sRGB, clamped at 1, no exposure), over the pixels `keep`
/// selects, and the per-pixel map. 67 pixels per degree: a 0.7 m view of a 24-inch monitor.
#[cfg(feature = "flip")]
pub fn flip(x: &Image, r: &Image, keep: impl Fn(usize) -> bool) -> (f64, nv_flip::FlipImageFloat) {
    let img = |i: &Image| nv_flip::FlipImageRgb8::with_data(i.width, i.height, &i.to_srgb8());
    let map = nv_flip::flip(img(r), img(x), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let v = map.to_vec();
    let (mut sum, mut n) = (0.0f64, 0usize);
    for (i, e) in v.iter().enumerate() {
        if keep(i) {
            sum += *e as f64;
            n += 1;
        }
    }
    (sum / n.max(1) as f64, map)
}

/// Reads the image at `path` (`what`, in errors), which must be the size of `like`.
fn read_same_size(path: &Path, what: &str, like: &Image) -> Result<Image> {
    let img = Image::read(path)?;
    if (img.width, img.height) != (like.width, like.height) {
        bail!(
            "{what} {} is {}x{}, the image {}x{}: compare images of the same size",
            path.display(),
            img.width,
            img.height,
            like.width,
            like.height
        );
    }
    Ok(img)
}

/// Writes FLIP's error map, coloured with its magma scale, as an image the size of `like`.
#[cfg(feature = "flip")]
fn write_flip_map(map: &nv_flip::FlipImageFloat, like: &Image, out: &Path) -> Result<()> {
    let rgb = map.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    let mut img = Image::new(like.width, like.height);
    for (p, c) in img.data.iter_mut().zip(rgb.chunks_exact(3)) {
        *p = glam::Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32) / 255.0;
        *p = p.map(photon_core::image::srgb_decode);
    }
    img.write(out)?;
    Ok(())
}

/// Runs `photon compare`.
pub fn run(a: CompareArgs) -> Result<()> {
    let x = Image::read(&a.image)?;
    let r = read_same_size(&a.reference, "the reference", &x)?;
    let mask = match &a.mask {
        Some(p) => Some(
            read_same_size(p, "the mask", &x)?
                .data
                .iter()
                .map(|c| luminance(*c) > 0.5)
                .collect::<Vec<bool>>(),
        ),
        None => None,
    };
    let inputs = [
        Some(a.image.as_path()),
        Some(a.reference.as_path()),
        a.mask.as_deref(),
    ];
    check_flip_map(a.flip_map.as_deref())?;
    for out in [&a.heatmap, &a.flip_map].into_iter().flatten() {
        super::refuse_overwriting(out, &inputs)?;
        super::refuse_overwriting(
            out,
            &a.repeats
                .iter()
                .map(|p| Some(p.as_path()))
                .collect::<Vec<_>>(),
        )?;
    }
    let split = if a.repeats.is_empty() {
        None
    } else {
        let mut renders = vec![x.clone()];
        for p in &a.repeats {
            renders.push(read_same_size(p, "a repeat", &x)?);
        }
        Some(split_error(&renders, &r, |i| {
            mask.as_ref().is_none_or(|k| k[i])
        }))
    };
    let m = metrics(&x, &r, |i| mask.as_ref().is_none_or(|k| k[i]));
    if m.pixels == 0 {
        bail!("the mask selects no pixel");
    }
    if let Some(out) = &a.heatmap {
        error_heat_map(&x, &r).write(out)?;
    }
    let flip_mean = flip_of(
        &x,
        &r,
        |i| mask.as_ref().is_none_or(|k| k[i]),
        a.flip_map.as_deref(),
    )?;
    let flip_text = flip_mean.map_or(String::new(), |f| format!("  FLIP {f:.4}"));
    let ratio = m.mean_ratio();
    if a.json {
        println!(
            "{}",
            json!({
                "pixels": m.pixels,
                "relmse": m.relmse,
                "rmse": m.rmse,
                "mae": m.mae,
                "max_error": m.max_error,
                "mean_luminance": m.mean_luminance.0,
                "reference_mean_luminance": m.mean_luminance.1,
                "mean_ratio": ratio,
                "flip": flip_mean,
                "flip_map": a.flip_map.as_ref().map(|p| p.display().to_string()),
                "mean": x.mean(),
                "reference_mean": r.mean(),
                "heatmap": a.heatmap.as_ref().map(|p| p.display().to_string()),
                "split": split.map(|e| json!({
                    "renders": e.renders,
                    "noise_relmse": e.noise,
                    "bias_relmse": e.bias,
                })),
            })
        );
    } else {
        println!(
            "relMSE {:.5}  RMSE {:.5}  MAE {:.5}  max error {:.4}{flip_text}  mean luminance {:.5} vs {:.5} (ratio {ratio:.4}){}",
            m.relmse,
            m.rmse,
            m.mae,
            m.max_error,
            m.mean_luminance.0,
            m.mean_luminance.1,
            if mask.is_some() {
                format!(", {} masked-in pixels", m.pixels)
            } else {
                String::new()
            }
        );
        if let Some(e) = split {
            println!(
                "over {} renders: noise {:.5} + bias {:.5} (relMSE units; one render's relMSE is about their sum)",
                e.renders, e.noise, e.bias
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use photon_core::math::Rng;

    /// Renders that are the reference times (1 + b) plus noise of deviation σ split into
    /// noise ≈ σ² / 1.01 and bias ≈ b² / 1.01 (the reference is 1, relMSE adds 0.01).
    #[test]
    fn the_split_recovers_a_known_noise_and_bias() {
        let (w, h, n) = (100u32, 100u32, 4usize);
        let (b, sigma) = (0.05f64, 0.1f64);
        let mut r = Image::new(w, h);
        r.data.iter_mut().for_each(|p| *p = glam::Vec3::ONE);
        let mut rng = Rng::stream(1, 2, 3);
        let mut gauss = || {
            let (u, v) = (rng.next_f32().max(1e-7) as f64, rng.next_f32() as f64);
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        };
        let renders: Vec<Image> = (0..n)
            .map(|_| {
                let mut img = Image::new(w, h);
                for p in &mut img.data {
                    for c in 0..3 {
                        p[c] = (1.0 + b + sigma * gauss()) as f32;
                    }
                }
                img
            })
            .collect();
        let e = split_error(&renders, &r, |_| true);
        assert_eq!(e.renders, n);
        assert!(
            (e.noise / (sigma * sigma / 1.01) - 1.0).abs() < 0.03,
            "{e:?}"
        );
        assert!((e.bias / (b * b / 1.01) - 1.0).abs() < 0.1, "{e:?}");
    }
}
