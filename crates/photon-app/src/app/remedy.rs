//! The before/after comparisons: the corner fix, and the other remedies the menu offers, each
//! switched the other way on a copy of the settings.

use photon_core::sampler::SamplerKind;
use photon_core::scene::{FilterKind, GatherShape, PhotonSettings};

/// What the image panel compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compare {
    /// Just the image.
    Off,
    /// The same view with the corner fix flipped: before/after.
    CornerFix,
    /// The same view with another remedy flipped: before/after.
    Remedy(Remedy),
    /// Settings pinned earlier (A) against the current ones (B).
    Pinned,
}

/// The image-quality remedies a before/after comparison can flip with one click.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Remedy {
    /// Nothing ↔ the full corner fix: the cone filter, the corner fix (cos ≥ 0.9) and the
    /// boundary correction together, the book's corner table's headline comparison.
    FullCornerFix,
    /// No filter ↔ the cone filter.
    Filter,
    /// Sphere ↔ disc gather.
    Disc,
    /// Boundary correction off ↔ on.
    Boundary,
    /// Final gathering off ↔ 16 rays.
    FinalGather,
    /// Ordinary photon mapping ↔ 16 SPPM passes.
    Sppm,
    /// The scene's radius ↔ the automatic one.
    AutoRadius,
    /// A fixed k ↔ the adaptive radius (each estimate choosing k/4 to 4k where its estimated
    /// bias and noise balance).
    Adaptive,
    /// Independent random numbers ↔ the Sobol sequence (the seed paper's "better generators
    /// of random numbers"); from Halton it goes to independent.
    LowDiscrepancy,
}

impl Remedy {
    /// Every remedy, in the menu's order.
    pub const ALL: [Remedy; 9] = [
        Remedy::FullCornerFix,
        Remedy::Filter,
        Remedy::Disc,
        Remedy::Boundary,
        Remedy::FinalGather,
        Remedy::Sppm,
        Remedy::AutoRadius,
        Remedy::Adaptive,
        Remedy::LowDiscrepancy,
    ];

    /// The remedy a demo's `compare KEY` names (see `demo::REMEDIES`).
    pub fn from_key(key: &str) -> Option<Remedy> {
        Some(match key {
            "full-corner-fix" => Remedy::FullCornerFix,
            "cone-filter" => Remedy::Filter,
            "disc" => Remedy::Disc,
            "boundary-correction" => Remedy::Boundary,
            "final-gather" => Remedy::FinalGather,
            "sppm" => Remedy::Sppm,
            "auto-radius" => Remedy::AutoRadius,
            "adaptive" => Remedy::Adaptive,
            "sobol" => Remedy::LowDiscrepancy,
            _ => return None,
        })
    }

    /// The menu entry.
    pub fn name(self) -> &'static str {
        match self {
            Remedy::FullCornerFix => "full corner fix (filter, exclusion, boundary)",
            Remedy::Filter => "cone filter",
            Remedy::Disc => "disc gather",
            Remedy::Boundary => "boundary correction",
            Remedy::FinalGather => "final gathering",
            Remedy::Sppm => "progressive (SPPM)",
            Remedy::AutoRadius => "automatic radius",
            Remedy::Adaptive => "adaptive radius",
            Remedy::LowDiscrepancy => "low-discrepancy sampler (Sobol)",
        }
    }

    /// Whether `s` has this remedy on.
    pub fn is_on(self, s: &PhotonSettings) -> bool {
        match self {
            Remedy::FullCornerFix => {
                s.filter != FilterKind::None && s.normal_exclusion && s.boundary_correction
            }
            Remedy::Filter => s.filter != FilterKind::None,
            Remedy::Disc => s.gather == GatherShape::Disc,
            Remedy::Boundary => s.boundary_correction,
            Remedy::FinalGather => s.final_gather > 0,
            Remedy::Sppm => s.sppm_passes > 0,
            Remedy::AutoRadius => s.auto_radius,
            Remedy::Adaptive => s.adaptive_radius,
            Remedy::LowDiscrepancy => s.sampler != SamplerKind::Independent,
        }
    }

    /// `s` with this remedy switched the other way.
    pub fn flipped(self, s: &PhotonSettings) -> PhotonSettings {
        let mut f = s.clone();
        let on = self.is_on(s);
        match self {
            Remedy::FullCornerFix => {
                (f.filter, f.normal_exclusion, f.boundary_correction) = if on {
                    (FilterKind::None, false, false)
                } else {
                    (FilterKind::Cone { k: 1.1 }, true, true)
                }
            }
            Remedy::Filter => {
                f.filter = if on {
                    FilterKind::None
                } else {
                    FilterKind::Cone { k: 1.1 }
                }
            }
            Remedy::Disc => {
                f.gather = if on {
                    GatherShape::Sphere
                } else {
                    GatherShape::Disc
                }
            }
            Remedy::Boundary => f.boundary_correction = !on,
            Remedy::FinalGather => f.final_gather = if on { 0 } else { 16 },
            Remedy::Sppm => f.sppm_passes = if on { 0 } else { 16 },
            Remedy::AutoRadius => f.auto_radius = !on,
            // As `--radius adaptive`: the search's limit becomes the automatic radius too.
            Remedy::Adaptive => {
                f.adaptive_radius = !on;
                f.auto_radius |= !on;
            }
            Remedy::LowDiscrepancy => {
                f.sampler = if on {
                    SamplerKind::Independent
                } else {
                    SamplerKind::Sobol
                }
            }
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every remedy flips its own setting and back, and its demo key names it.
    #[test]
    fn remedies_flip_and_flip_back() {
        let plain = PhotonSettings {
            filter: FilterKind::None,
            normal_exclusion: false,
            boundary_correction: false,
            auto_radius: false,
            ..PhotonSettings::default()
        };
        for r in Remedy::ALL {
            let on = r.flipped(&plain);
            assert!(!r.is_on(&plain) && r.is_on(&on), "{}", r.name());
            assert!(!r.is_on(&r.flipped(&on)), "{}", r.name());
        }
        let full = Remedy::FullCornerFix.flipped(&plain);
        assert_eq!(full.filter, FilterKind::Cone { k: 1.1 });
        assert!(full.normal_exclusion);
        assert!(full.boundary_correction);
        for key in crate::demo::REMEDIES.split(", ") {
            assert!(Remedy::from_key(key).is_some(), "{key}");
        }
    }
}
