//! Lights at infinity: Mitsuba's `constant` and `envmap` emitters.
//!
//! An environment map is a latitude–longitude image in Mitsuba 3's convention: the local
//! direction of `(u, v)` is `(sin φ sin θ, cos θ, −cos φ sin θ)` with `φ = 2πu`, `θ = πv` (local
//! +y is up), texel columns centred on `(i + ½)/w` and wrapping, rows on `v = j/(h − 1)` (the
//! first and last rows at the poles), bilinear in between; `to_world` turns it.
//!
//! Directions are importance-sampled by a piecewise-constant density over a grid twice as fine
//! as the image, each cell weighted by the largest luminance of the (at most 2 × 2) texels
//! that reach it times the largest sin θ over it: never zero where the map is not, so the
//! estimate stays unbiased, and close to the map's own density.
//!
//! Photons come from a disc of the scene's bounding radius facing the sampled direction, just
//! outside the bounding sphere; each carries `L π r² / pdf(ω)`, so the power that crosses the
//! scene is exact: `π r² ∫ L dω` in total.

use crate::math::{Frame, Rgb, luminance, sample_concentric_disk, sample_uniform_sphere};
use crate::texture::Bitmap;
use glam::{Mat3, Vec2, Vec3};
use std::f32::consts::PI;
use std::sync::Arc;

/// An image over the sphere of directions, with its sampling density.
#[derive(Clone, Debug)]
pub struct EnvMap {
    /// The radiance image (linear RGB, already scaled).
    pub image: Arc<Bitmap>,
    /// Grid columns and rows of the density (twice the image's).
    grid: (u32, u32),
    /// Cumulative cell weight within each row, row by row (each row ends at its total).
    row_cdf: Vec<f32>,
    /// Cumulative row total.
    cdf: Vec<f32>,
}

/// A light infinitely far away: uniform (`constant`) or an image (`envmap`).
#[derive(Clone, Debug)]
pub struct EnvLight {
    /// Local-to-world rotation.
    pub to_world: Mat3,
    /// Its inverse.
    to_local: Mat3,
    /// Uniform radiance (`constant`), or the scale of a map (applied already; kept for reports).
    pub radiance: Rgb,
    /// The image, for an `envmap`.
    pub map: Option<EnvMap>,
    /// The scene's bounding sphere: photons start on a disc of its radius.
    pub center: Vec3,
    /// Its radius.
    pub radius: f32,
}

impl EnvMap {
    /// The map of `image` and its sampling density.
    pub fn new(image: Arc<Bitmap>) -> Self {
        let (w, h) = (image.width, image.height);
        let grid = (2 * w, 2 * h);
        let lum: Vec<f32> = image
            .texels
            .iter()
            .map(|t| luminance(*t).max(0.0))
            .collect();
        let mut row_cdf = Vec::with_capacity((grid.0 * grid.1) as usize);
        let mut cdf = Vec::with_capacity(grid.1 as usize);
        let mut total = 0.0f64;
        for j in 0..grid.1 {
            let (v0, v1) = (j as f32 / grid.1 as f32, (j + 1) as f32 / grid.1 as f32);
            let rows = texel_span(v0 * (h - 1) as f32, v1 * (h - 1) as f32);
            let (t0, t1) = (v0 * PI, v1 * PI);
            let sin_max = if t0 <= PI / 2.0 && t1 >= PI / 2.0 {
                1.0
            } else {
                t0.sin().max(t1.sin())
            };
            let mut acc = 0.0f64;
            for i in 0..grid.0 {
                let (u0, u1) = (i as f32 / grid.0 as f32, (i + 1) as f32 / grid.0 as f32);
                let cols = texel_span(u0 * w as f32 - 0.5, u1 * w as f32 - 0.5);
                let mut m = 0.0f32;
                for y in rows.0..=rows.1 {
                    let y = y.clamp(0, h as i64 - 1) as u32;
                    for x in cols.0..=cols.1 {
                        let x = x.rem_euclid(w as i64) as u32;
                        m = m.max(lum[(y * w + x) as usize]);
                    }
                }
                acc += (m * sin_max) as f64;
                row_cdf.push(acc as f32);
            }
            total += acc;
            cdf.push(total as f32);
        }
        Self {
            image,
            grid,
            row_cdf,
            cdf,
        }
    }

    /// The radiance at `uv` (bilinear, wrapping in u, clamped in v).
    pub fn eval(&self, uv: Vec2) -> Rgb {
        let img = &self.image;
        let (w, h) = (img.width, img.height);
        let x = (uv.x - uv.x.floor()) * w as f32 - 0.5;
        let y = uv.y.clamp(0.0, 1.0) * (h - 1) as f32;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let [i0, i1] = [x0 as i64, x0 as i64 + 1].map(|i| i.rem_euclid(w as i64) as u32);
        let [j0, j1] = [y0 as i64, y0 as i64 + 1].map(|j| j.clamp(0, h as i64 - 1) as u32);
        let top = img.texel(i0, j0) * (1.0 - fx) + img.texel(i1, j0) * fx;
        let bottom = img.texel(i0, j1) * (1.0 - fx) + img.texel(i1, j1) * fx;
        top * (1.0 - fy) + bottom * fy
    }

    /// A point of the uv square by the density, and its density in uv (`None` if the map is black).
    fn sample(&self, u: Vec2) -> Option<(Vec2, f32)> {
        let total = *self.cdf.last()?;
        if total <= 0.0 {
            return None;
        }
        let (gw, gh) = self.grid;
        let (j, fy) = pick(&self.cdf, u.y * total);
        let row = &self.row_cdf[(j * gw) as usize..((j + 1) * gw) as usize];
        let (i, fx) = pick(row, u.x * row[gw as usize - 1]);
        let w = self.cell_weight(i, j);
        let uv = Vec2::new((i as f32 + fx) / gw as f32, (j as f32 + fy) / gh as f32);
        Some((uv, w / total * (gw * gh) as f32))
    }

    /// The weight of grid cell `(i, j)`.
    fn cell_weight(&self, i: u32, j: u32) -> f32 {
        let k = (j * self.grid.0 + i) as usize;
        let before = if i == 0 { 0.0 } else { self.row_cdf[k - 1] };
        self.row_cdf[k] - before
    }

    /// The density in uv with which [`EnvMap::sample`] picks `uv`.
    fn pdf(&self, uv: Vec2) -> f32 {
        let total = *self.cdf.last().unwrap_or(&0.0);
        if total <= 0.0 {
            return 0.0;
        }
        let (gw, gh) = self.grid;
        let i = (((uv.x - uv.x.floor()) * gw as f32) as u32).min(gw - 1);
        let j = ((uv.y.clamp(0.0, 1.0) * gh as f32) as u32).min(gh - 1);
        self.cell_weight(i, j) / total * (gw * gh) as f32
    }

    /// `∫ L dω` over the sphere (trapezoid rule in θ on the texel rows, exact in φ).
    fn integral(&self) -> Rgb {
        let img = &self.image;
        let (w, h) = (img.width, img.height);
        if h < 2 {
            return Rgb::ZERO;
        }
        let dtheta = PI / (h - 1) as f32;
        let mut s = glam::DVec3::ZERO;
        for j in 0..h {
            let edge = if j == 0 || j == h - 1 { 0.5 } else { 1.0 };
            let sin = (j as f32 * dtheta).sin() * edge;
            for i in 0..w {
                s += (img.texel(i, j) * sin).as_dvec3();
            }
        }
        (s * (2.0 * PI as f64 / w as f64 * dtheta as f64)).as_vec3()
    }
}

/// The texel indices `floor(lo) ..= floor(hi)` a cell spanning texel coordinates `lo..hi` reaches.
fn texel_span(lo: f32, hi: f32) -> (i64, i64) {
    let a = lo.floor() as i64;
    let b = (hi.floor() as i64).max(a);
    (a, b)
}

/// The entry of cumulative `cdf` that `x` falls in and where in it (0..1).
fn pick(cdf: &[f32], x: f32) -> (u32, f32) {
    let i = cdf.partition_point(|&c| c <= x).min(cdf.len() - 1);
    let lo = if i == 0 { 0.0 } else { cdf[i - 1] };
    let f = if cdf[i] > lo {
        ((x - lo) / (cdf[i] - lo)).clamp(0.0, 0.999_999)
    } else {
        0.5
    };
    (i as u32, f)
}

/// Mitsuba's local direction of `uv`.
fn uv_to_dir(uv: Vec2) -> Vec3 {
    let (theta, phi) = (uv.y * PI, uv.x * 2.0 * PI);
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    Vec3::new(sp * st, ct, -cp * st)
}

/// The uv of a local direction.
fn dir_to_uv(d: Vec3) -> Vec2 {
    let u = d.x.atan2(-d.z) / (2.0 * PI);
    Vec2::new(u - u.floor(), d.y.clamp(-1.0, 1.0).acos() / PI)
}

impl EnvLight {
    /// A light at infinity turned by `to_world`, around a scene bounded by the sphere
    /// `(center, radius)`: uniform `radiance`, or `map` (already scaled) when given.
    pub fn new(to_world: Mat3, radiance: Rgb, map: Option<EnvMap>, sphere: (Vec3, f32)) -> Self {
        Self {
            to_world,
            to_local: to_world.inverse(),
            radiance,
            map,
            center: sphere.0,
            radius: sphere.1.max(1e-6),
        }
    }

    /// The radiance arriving from world direction `dir` (pointing away from the scene).
    pub fn eval(&self, dir: Vec3) -> Rgb {
        match &self.map {
            None => self.radiance,
            Some(m) => m.eval(dir_to_uv((self.to_local * dir).normalize_or(Vec3::Y))),
        }
    }

    /// A direction toward the light from a uniform pair: `(world direction, solid-angle pdf)`.
    pub fn sample_dir(&self, u: Vec2) -> Option<(Vec3, f32)> {
        let Some(m) = &self.map else {
            return Some((sample_uniform_sphere(u), 1.0 / (4.0 * PI)));
        };
        let (uv, pdf_uv) = m.sample(u)?;
        let sin = (uv.y * PI).sin();
        if sin <= 0.0 || pdf_uv <= 0.0 {
            return None;
        }
        let d = (self.to_world * uv_to_dir(uv)).normalize();
        Some((d, pdf_uv / (2.0 * PI * PI * sin)))
    }

    /// The solid-angle density with which [`EnvLight::sample_dir`] picks world direction `dir`.
    pub fn pdf(&self, dir: Vec3) -> f32 {
        let Some(m) = &self.map else {
            return 1.0 / (4.0 * PI);
        };
        let local = (self.to_local * dir).normalize_or(Vec3::Y);
        let sin = (local.x * local.x + local.z * local.z).sqrt();
        if sin <= 0.0 {
            return 0.0;
        }
        m.pdf(dir_to_uv(local)) / (2.0 * PI * PI * sin)
    }

    /// The power that crosses the scene's bounding disc: `π r² ∫ L dω`.
    pub fn power(&self) -> Rgb {
        let integral = match &self.map {
            None => self.radiance * (4.0 * PI),
            Some(m) => m.integral(),
        };
        integral * (PI * self.radius * self.radius)
    }

    /// A photon arriving from the environment: `(origin, direction of flight, power)`.
    pub fn emit(&self, u1: Vec2, u2: Vec2) -> Option<(Vec3, Vec3, Rgb)> {
        let (toward, pdf) = self.sample_dir(u2)?;
        let l = self.eval(toward);
        if pdf <= 0.0 || l == Rgb::ZERO {
            return None;
        }
        let d = sample_concentric_disk(u1);
        let frame = Frame::from_normal(toward);
        let origin =
            self.center + (frame.to_world(Vec3::new(d.x, d.y, 0.0)) + toward) * self.radius;
        Some((origin, -toward, l * (PI * self.radius * self.radius / pdf)))
    }

    /// How far beyond a point at `p` a shadow ray toward the environment must reach to leave
    /// the scene: twice the larger of the bounding radius and `p`'s distance from its centre.
    pub fn far(&self, p: Vec3) -> f32 {
        2.0 * self.radius.max((p - self.center).length())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rng;

    fn map(w: u32, h: u32, f: impl Fn(u32, u32) -> Rgb) -> EnvMap {
        let texels = (0..h)
            .flat_map(|j| (0..w).map(move |i| (i, j)))
            .map(|(i, j)| f(i, j));
        EnvMap::new(Arc::new(Bitmap {
            width: w,
            height: h,
            texels: texels.collect(),
        }))
    }

    #[test]
    fn directions_and_uvs_round_trip_in_mitsubas_convention() {
        assert!((uv_to_dir(Vec2::new(0.0, 0.0)) - Vec3::Y).length() < 1e-6);
        assert!((uv_to_dir(Vec2::new(0.0, 0.5)) - Vec3::NEG_Z).length() < 1e-6);
        assert!((uv_to_dir(Vec2::new(0.25, 0.5)) - Vec3::X).length() < 1e-6);
        for uv in [Vec2::new(0.3, 0.7), Vec2::new(0.9, 0.1)] {
            assert!((dir_to_uv(uv_to_dir(uv)) - uv).length() < 1e-5);
        }
    }

    #[test]
    fn sampling_density_matches_pdf_and_integrates_to_one() {
        // A bright spot on a dim sky: the density must follow it and agree with `pdf`.
        let m = map(16, 8, |i, j| {
            if (i, j) == (5, 3) {
                Rgb::splat(50.0)
            } else {
                Rgb::splat(0.1)
            }
        });
        let light = EnvLight::new(
            Mat3::from_rotation_x(0.3),
            Rgb::ONE,
            Some(m),
            (Vec3::ZERO, 1.0),
        );
        let mut rng = Rng::stream(3, 1, 4);
        let n = 200_000;
        let (mut est, mut pdf_int) = (Rgb::ZERO, 0.0f64);
        for _ in 0..n {
            let (d, pdf) = light.sample_dir(rng.next_2d()).unwrap();
            assert!(
                (light.pdf(d) - pdf).abs() <= 1e-3 * pdf,
                "{} vs {pdf}",
                light.pdf(d)
            );
            est += light.eval(d) / pdf;
            let w = sample_uniform_sphere(rng.next_2d());
            pdf_int += (light.pdf(w) * 4.0 * PI) as f64;
        }
        let exact = light.power() / (PI * light.radius * light.radius);
        let est = est / n as f32;
        assert!(
            ((est - exact) / exact).abs().max_element() < 0.01,
            "{est} vs {exact}"
        );
        assert!(
            (pdf_int / n as f64 - 1.0).abs() < 0.02,
            "∫ pdf = {}",
            pdf_int / n as f64
        );
    }

    #[test]
    fn constant_environment_emits_pi_r2_4pi_l_and_photons_cross_the_scene() {
        let light = EnvLight::new(Mat3::IDENTITY, Rgb::splat(2.0), None, (Vec3::ONE, 3.0));
        let exact = 2.0 * 4.0 * PI * PI * 9.0;
        assert!((light.power().x - exact).abs() < 1e-3 * exact);
        let mut rng = Rng::stream(2, 2, 2);
        let n = 100_000;
        let mut sum = Rgb::ZERO;
        for _ in 0..n {
            let (o, d, p) = light.emit(rng.next_2d(), rng.next_2d()).unwrap();
            // Every photon starts outside the bounding sphere, heading at it.
            assert!((o - light.center).length() >= light.radius * 0.999);
            let to_c = light.center - o;
            assert!((to_c - d * to_c.dot(d)).length() <= light.radius * 1.001);
            sum += p;
        }
        assert!((sum.x / n as f32 - exact).abs() < 1e-3 * exact);
    }
}
