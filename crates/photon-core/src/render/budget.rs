//! Budget: how much memory a render will need, estimated from its settings before any work
//! starts, and the limit it must fit in — so a scene asking for 10¹⁰ photons or a 10⁶ × 10⁶
//! film gets a clear refusal instead of an out-of-memory kill halfway through.
//!
//! The estimate counts what grows with the settings: the photons (stored once in the batches
//! they are traced in, once gathered and once per kd-tree while balancing: three copies at the
//! peak), the final-gathering irradiance cache, SPPM's per-pixel state and the image buffers
//! (the film's weighted sums, the resolved image and the written file's bytes). The scene's own
//! geometry is already in memory once it is loaded; mesh files are limited by size when read.

use crate::photon::Photon;
use crate::scene::PhotonSettings;
use std::fmt;

/// Bytes per stored photon at the photon pass's peak: the batch it was traced in, the gathered
/// list, and the kd-tree it is balanced into.
const PHOTON_PEAK_BYTES: u64 = 3 * std::mem::size_of::<Photon>() as u64;

/// Bytes per pixel of the image buffers: film sums (RGB + weight), the resolved image (RGB)
/// and the encoded output (at most RGB f32).
const PIXEL_BYTES: u64 = 16 + 12 + 12;

/// Bytes per pixel of SPPM's state: the per-pixel statistics and visible point.
const SPPM_PIXEL_BYTES: u64 = 64 + 64;

/// Bytes per final-gathering cache record (one per 4 global photons: position, normal,
/// irradiance, kd-tree node).
const IRRADIANCE_RECORD_BYTES: u64 = 48;

/// The most photons one map can index (kd-tree indices are 32-bit).
pub const MAX_PHOTONS: u64 = u32::MAX as u64 - 1;

/// The most pixels an image can hold (pixel indices are 32-bit).
pub const MAX_PIXELS: u64 = u32::MAX as u64;

/// What a render of a scene is expected to need, by part, in bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// Photons of all maps at the photon pass's peak.
    pub photons: u64,
    /// Photons stored: the maps' targets together (an upper bound: a scene without mirrors or
    /// glass builds no caustic map).
    pub photon_count: u64,
    /// Image buffers.
    pub image: u64,
    /// Pixels.
    pub pixels: u64,
    /// Final gathering's irradiance cache and SPPM's per-pixel state.
    pub other: u64,
}

impl MemoryEstimate {
    /// The estimate for rendering with settings `s` at `width × height`.
    pub fn of(s: &PhotonSettings, width: u32, height: u32) -> Self {
        let sppm = s.sppm_passes > 0;
        // SPPM keeps one pass's photons alive at a time; the others keep their maps.
        let photon_count = if sppm {
            s.global_photons as u64
        } else {
            s.global_photons as u64 + s.caustic_photons as u64
        };
        let pixels = width as u64 * height as u64;
        let mut other = 0u64;
        if s.final_gather > 0 && !sppm {
            other = other.saturating_add(s.global_photons as u64 / 4 * IRRADIANCE_RECORD_BYTES);
        }
        if sppm {
            other = other.saturating_add(pixels.saturating_mul(SPPM_PIXEL_BYTES));
        }
        Self {
            photons: photon_count.saturating_mul(PHOTON_PEAK_BYTES),
            photon_count,
            image: pixels.saturating_mul(PIXEL_BYTES),
            pixels,
            other,
        }
    }

    /// All parts together.
    pub fn total(&self) -> u64 {
        self.photons
            .saturating_add(self.image)
            .saturating_add(self.other)
    }

    /// Checks the estimate against `limit`, and the photon and pixel counts against what a
    /// map and an image can index.
    pub fn check(&self, limit: &MemoryLimit) -> Result<(), BudgetError> {
        let refuse = |reason| {
            Err(BudgetError {
                estimate: *self,
                limit: *limit,
                reason,
            })
        };
        if self.photon_count > MAX_PHOTONS {
            return refuse(Overrun::Photons);
        }
        if self.pixels > MAX_PIXELS {
            return refuse(Overrun::Pixels);
        }
        if self.total() > limit.bytes {
            return refuse(Overrun::Memory);
        }
        Ok(())
    }
}

impl fmt::Display for MemoryEstimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "≈ {} ({} photons: {}; {} pixels: {}",
            bytes(self.total()),
            count(self.photon_count),
            bytes(self.photons),
            count(self.pixels),
            bytes(self.image)
        )?;
        if self.other > 0 {
            write!(f, "; cache and SPPM state: {}", bytes(self.other))?;
        }
        write!(f, ")")
    }
}

/// Where the memory limit came from, for messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitSource {
    /// Half of the machine's physical memory.
    HalfOfPhysical,
    /// A fixed default, where physical memory could not be read.
    Fallback,
    /// Given by the user (`--memory-limit` or `PHOTON_MEMORY_LIMIT`).
    User,
}

/// The most memory a render may plan to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryLimit {
    /// Bytes.
    pub bytes: u64,
    /// Where the figure came from.
    pub source: LimitSource,
}

impl MemoryLimit {
    /// The default: `PHOTON_MEMORY_LIMIT` if set (see [`parse_size`]), else half of the
    /// machine's physical memory, else 8 GiB.
    pub fn from_env() -> Result<Self, String> {
        match std::env::var("PHOTON_MEMORY_LIMIT") {
            Ok(v) => Self::user(&v).map_err(|e| format!("PHOTON_MEMORY_LIMIT: {e}")),
            Err(_) => Ok(Self::machine()),
        }
    }

    /// Half of physical memory (Linux `/proc/meminfo`), else 8 GiB.
    pub fn machine() -> Self {
        match physical_memory() {
            Some(b) => Self {
                bytes: b / 2,
                source: LimitSource::HalfOfPhysical,
            },
            None => Self {
                bytes: 8 << 30,
                source: LimitSource::Fallback,
            },
        }
    }

    /// A limit the user gave, as text like `8G`, `512M` or `1.5GiB`.
    pub fn user(text: &str) -> Result<Self, String> {
        Ok(Self {
            bytes: parse_size(text)?,
            source: LimitSource::User,
        })
    }
}

impl fmt::Display for MemoryLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let how = match self.source {
            LimitSource::HalfOfPhysical => "half of this machine's memory",
            LimitSource::Fallback => "the default where physical memory is unknown",
            LimitSource::User => "as given",
        };
        write!(f, "{} ({how})", bytes(self.bytes))
    }
}

/// A render that would not fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BudgetError {
    /// What it would need.
    pub estimate: MemoryEstimate,
    /// What it may use.
    pub limit: MemoryLimit,
    /// What is too much.
    pub reason: Overrun,
}

/// What a refused render asked too much of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Overrun {
    /// More memory than the limit.
    Memory,
    /// More photons than a photon map can index.
    Photons,
    /// More pixels than an image can index.
    Pixels,
}

impl fmt::Display for BudgetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.reason {
            Overrun::Photons => write!(
                f,
                "{} photons are more than a photon map can index (at most {}); the render would need {}",
                count(self.estimate.photon_count),
                count(MAX_PHOTONS),
                self.estimate
            ),
            Overrun::Pixels => write!(
                f,
                "{} pixels are more than an image can hold (at most {}); the render would need {}",
                count(self.estimate.pixels),
                count(MAX_PIXELS),
                self.estimate
            ),
            Overrun::Memory => write!(
                f,
                "the render would need {}, more than the memory limit of {}; use fewer photons or pixels, or raise the limit with --memory-limit (or PHOTON_MEMORY_LIMIT)",
                self.estimate, self.limit
            ),
        }
    }
}

impl std::error::Error for BudgetError {}

/// Physical memory in bytes, where the system says (Linux).
fn physical_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Parses a size: a number with an optional unit K, M, G or T (powers of 1024; `KiB`, `KB`,
/// `k` and the like all mean the same), plain bytes without one.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let value: f64 = num
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite() && *v > 0.0)
        .ok_or_else(|| {
            format!(
                "'{text}' is not a size (allowed: a positive number with K, M, G or T, e.g. 8G)"
            )
        })?;
    let scale: u64 = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1,
        "k" | "kb" | "kib" => 1 << 10,
        "m" | "mb" | "mib" => 1 << 20,
        "g" | "gb" | "gib" => 1 << 30,
        "t" | "tb" | "tib" => 1 << 40,
        other => {
            return Err(format!(
                "unknown size unit '{other}' in '{text}' (allowed: K, M, G, T)"
            ));
        }
    };
    Ok((value * scale as f64).min(u64::MAX as f64) as u64)
}

/// Bytes in the largest binary unit that keeps a number ≥ 1.
pub fn bytes(b: u64) -> String {
    const UNITS: [&str; 6] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut v = b as f64;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{b} B")
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

/// A count with thin groups of three digits (10 000 000 000).
fn count(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_binary_units() {
        assert_eq!(parse_size("512").unwrap(), 512);
        assert_eq!(parse_size("8G").unwrap(), 8 << 30);
        assert_eq!(parse_size("1.5 GiB").unwrap(), 3 << 29);
        assert_eq!(parse_size("64mb").unwrap(), 64 << 20);
        assert!(parse_size("lots").is_err());
        assert!(parse_size("-1G").is_err());
        assert!(
            parse_size("3X")
                .unwrap_err()
                .contains("unknown size unit 'x'")
        );
    }

    #[test]
    fn estimates_grow_with_photons_and_pixels_and_are_checked() {
        let mut s = PhotonSettings {
            global_photons: 1_000_000,
            caustic_photons: 0,
            ..Default::default()
        };
        let e = MemoryEstimate::of(&s, 100, 100);
        assert_eq!(e.photon_count, 1_000_000);
        assert_eq!(e.photons, 1_000_000 * 72);
        assert_eq!(e.image, 10_000 * PIXEL_BYTES);
        let limit = MemoryLimit {
            bytes: 1 << 30,
            source: LimitSource::User,
        };
        assert!(e.check(&limit).is_ok());
        // 10¹⁰ photons: beyond what a map indexes, refused whatever the limit.
        s.global_photons = 10_000_000_000;
        let err = MemoryEstimate::of(&s, 100, 100)
            .check(&MemoryLimit {
                bytes: u64::MAX,
                source: LimitSource::User,
            })
            .unwrap_err();
        assert!(
            err.to_string()
                .starts_with("10 000 000 000 photons are more than a photon map can index"),
            "{err}"
        );
        // A 10⁶ × 10⁶ film: 36 TiB of buffers, and more pixels than an image indexes.
        s.global_photons = 1000;
        let err = MemoryEstimate::of(&s, 1_000_000, 1_000_000)
            .check(&limit)
            .unwrap_err();
        assert_eq!(err.reason, Overrun::Pixels);
        let msg = err.to_string();
        assert!(msg.contains("1 000 000 000 000 pixels: 36.4 TiB"), "{msg}");
        // 40 000² fits an image but not a 1 GiB limit.
        let err = MemoryEstimate::of(&s, 40_000, 40_000)
            .check(&limit)
            .unwrap_err();
        assert_eq!(err.reason, Overrun::Memory);
        assert!(
            err.to_string().contains("limit of 1.0 GiB (as given)"),
            "{err}"
        );
    }
}
