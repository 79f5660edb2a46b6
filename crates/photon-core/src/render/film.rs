//! The film: samples splatted through the pixel filter, tile by tile, merged in a fixed order so
//! the sum does not depend on which thread rendered which tile.

use crate::image::Image;
use crate::math::Rgb;
use crate::scene::PixelFilter;

/// A tile's accumulated samples, including a margin of the filter's reach.
pub struct TileFilm {
    /// Left edge in image pixels (may be negative with the margin).
    pub x0: i32,
    /// Top edge in image pixels.
    pub y0: i32,
    /// Width including margins.
    pub w: usize,
    /// Height including margins.
    pub h: usize,
    sum: Vec<Rgb>,
    weight: Vec<f32>,
    filter: PixelFilter,
    reach: i32,
}

impl TileFilm {
    /// A tile covering pixels `[x0, x1) × [y0, y1)` plus the filter's reach.
    pub fn new(x0: u32, y0: u32, x1: u32, y1: u32, filter: PixelFilter) -> Self {
        let reach = (filter.radius() - 0.5).ceil().max(0.0) as i32;
        let w = (x1 - x0) as usize + 2 * reach as usize;
        let h = (y1 - y0) as usize + 2 * reach as usize;
        Self {
            x0: x0 as i32 - reach,
            y0: y0 as i32 - reach,
            w,
            h,
            sum: vec![Rgb::ZERO; w * h],
            weight: vec![0.0; w * h],
            filter,
            reach,
        }
    }

    /// Adds sample `l` taken at film position `(x, y)` (pixel `(px, py)`).
    pub fn splat(&mut self, px: u32, py: u32, x: f32, y: f32, l: Rgb) {
        let r = self.reach;
        for dy in -r..=r {
            let qy = py as i32 + dy;
            let wy = self.filter.eval_1d(y - (qy as f32 + 0.5));
            if wy <= 0.0 {
                continue;
            }
            for dx in -r..=r {
                let qx = px as i32 + dx;
                let w = wy * self.filter.eval_1d(x - (qx as f32 + 0.5));
                if w <= 0.0 {
                    continue;
                }
                let i = (qy - self.y0) as usize * self.w + (qx - self.x0) as usize;
                self.sum[i] += l * w;
                self.weight[i] += w;
            }
        }
    }

    /// The weight the film gives sample `(x, y)` of pixel `(px, py)` in pixel `(qx, qy)`:
    /// exactly what [`TileFilm::splat`] adds to that pixel's weight (0 beyond the filter).
    pub fn splat_weight(&self, px: u32, py: u32, x: f32, y: f32, qx: u32, qy: u32) -> f32 {
        let r = self.reach;
        let (dx, dy) = (qx as i32 - px as i32, qy as i32 - py as i32);
        if dx.abs() > r || dy.abs() > r {
            return 0.0;
        }
        let wy = self.filter.eval_1d(y - (qy as f32 + 0.5));
        if wy <= 0.0 {
            return 0.0;
        }
        let w = wy * self.filter.eval_1d(x - (qx as f32 + 0.5));
        if w <= 0.0 { 0.0 } else { w }
    }

    /// Whether this tile's region, margin included, holds pixel `(x, y)`: only such tiles add
    /// to it when merged.
    pub fn reaches(&self, x: u32, y: u32) -> bool {
        let (x, y) = (x as i32, y as i32);
        x >= self.x0 && y >= self.y0 && x < self.x0 + self.w as i32 && y < self.y0 + self.h as i32
    }

    /// The accumulated sum and weight of pixel `(x, y)`, which [`TileFilm::reaches`].
    pub fn at(&self, x: u32, y: u32) -> (Rgb, f32) {
        let i = (y as i32 - self.y0) as usize * self.w + (x as i32 - self.x0) as usize;
        (self.sum[i], self.weight[i])
    }

    /// Adds this tile into the image-wide accumulators (pixels outside the image are dropped).
    pub fn merge_into(&self, sum: &mut [Rgb], weight: &mut [f32], width: u32, height: u32) {
        for ty in 0..self.h {
            let y = self.y0 + ty as i32;
            if y < 0 || y >= height as i32 {
                continue;
            }
            for tx in 0..self.w {
                let x = self.x0 + tx as i32;
                if x < 0 || x >= width as i32 {
                    continue;
                }
                let i = ty * self.w + tx;
                let o = y as usize * width as usize + x as usize;
                sum[o] += self.sum[i];
                weight[o] += self.weight[i];
            }
        }
    }
}

/// Divides the accumulated sums by their weights.
pub fn resolve(sum: &[Rgb], weight: &[f32], width: u32, height: u32) -> Image {
    let data = sum
        .iter()
        .zip(weight)
        .map(|(s, &w)| resolve_one(*s, w))
        .collect();
    Image {
        width,
        height,
        data,
    }
}

/// One pixel's value from its accumulated sum and weight (black where no sample reached it).
pub fn resolve_one(sum: Rgb, weight: f32) -> Rgb {
    if weight > 0.0 {
        sum / weight
    } else {
        Rgb::ZERO
    }
}
