//! The sweep's grid: one axis per swept setting (the scene's own value where a flag was not
//! given), and every combination of them as a [`RunSpec`], photons outermost — the order of the
//! CSV's rows. Each value is read with the settings schema's checks.

use super::SweepArgs;
use anyhow::Result;
use photon_core::scene::{FilterKind, GatherShape, PhotonSettings, PhotonTracing, Scene};

/// A gather-radius choice of the sweep.
#[derive(Clone, Copy, Debug)]
pub(super) enum RadiusChoice {
    /// The scene's own setting.
    Scene,
    /// `--radius auto`.
    Auto,
    /// `--radius adaptive`: each estimate chooses its own, within the automatic radius.
    Adaptive,
    /// A given radius.
    Fixed(f32),
}

impl RadiusChoice {
    /// Sets `st`'s radius settings to this choice.
    pub fn apply(self, st: &mut PhotonSettings) {
        match self {
            RadiusChoice::Scene => {}
            RadiusChoice::Auto => {
                st.auto_radius = true;
                st.adaptive_radius = false;
            }
            RadiusChoice::Adaptive => {
                st.auto_radius = true;
                st.adaptive_radius = true;
            }
            RadiusChoice::Fixed(r) => {
                st.auto_radius = false;
                st.adaptive_radius = false;
                st.global_lookup_radius = r;
            }
        }
    }
}

/// The caustic map of one run: its photon count (`None`: a quarter of the global count),
/// whether its photons are aimed, and how the run's label names the choice ("" when the sweep
/// does not vary it).
#[derive(Clone, Debug)]
pub(super) struct Caustic {
    pub count: Option<usize>,
    pub aim: bool,
    pub label: String,
}

/// One run of the grid: a value for every axis.
#[derive(Clone, Debug)]
pub(super) struct RunSpec {
    pub photons: usize,
    pub caustic: Caustic,
    pub k: usize,
    pub filter: FilterKind,
    pub fix: Option<f32>,
    pub gather: GatherShape,
    pub boundary: bool,
    pub final_gather: u32,
    pub radius: RadiusChoice,
    pub tracing: PhotonTracing,
    pub spp: u32,
}

impl RunSpec {
    /// The caustic photon count it renders with.
    pub fn caustic_photons(&self) -> usize {
        self.caustic.count.unwrap_or(self.photons / 4)
    }

    /// `base` with this run's settings (SPPM off: the grid's rows are the photon mapper's).
    pub fn scene(&self, base: &Scene) -> Scene {
        let mut scene = base.clone();
        let st = &mut scene.settings;
        st.global_photons = self.photons;
        st.caustic_photons = self.caustic_photons();
        st.aim_caustics = self.caustic.aim;
        st.lookup_size = self.k;
        st.filter = self.filter;
        st.normal_exclusion = self.fix.is_some();
        if let Some(c) = self.fix {
            st.normal_threshold = c;
        }
        st.gather = self.gather;
        st.boundary_correction = self.boundary;
        st.final_gather = self.final_gather;
        st.photon_tracing = self.tracing;
        self.radius.apply(st);
        scene
    }
}

/// Every axis of a sweep.
pub(super) struct Grid {
    photons: Vec<usize>,
    caustics: Vec<Caustic>,
    k: Vec<usize>,
    filters: Vec<FilterKind>,
    fixes: Vec<Option<f32>>,
    gathers: Vec<GatherShape>,
    boundaries: Vec<bool>,
    final_gathers: Vec<u32>,
    radii: Vec<RadiusChoice>,
    tracings: Vec<PhotonTracing>,
    spp: Vec<u32>,
}

impl Grid {
    /// The axes `a` asks for over scene `base`.
    pub fn new(a: &SweepArgs, base: &Scene) -> Result<Self> {
        let (s, axes) = (&base.settings, &a.axes);
        let aims = axes.axis("aim-caustics", s, s.aim_caustics, |v| v.aim_caustics)?;
        let counts = axes.axis("caustic-photons", s, None, |v| Some(v.caustic_photons))?;
        let aims_vary = !axes.values("aim-caustics").is_empty();
        let mut caustics = Vec::new();
        for c in &counts {
            for &aim in &aims {
                let mut label = String::new();
                if let Some(c) = c {
                    label += &format!("caustic {c}, ");
                }
                if aims_vary {
                    label += if aim { "aimed, " } else { "not aimed, " };
                }
                caustics.push(Caustic {
                    count: *c,
                    aim,
                    label,
                });
            }
        }
        let radius = |v: &PhotonSettings| match (v.adaptive_radius, v.auto_radius) {
            (true, _) => RadiusChoice::Adaptive,
            (false, true) => RadiusChoice::Auto,
            (false, false) => RadiusChoice::Fixed(v.global_lookup_radius),
        };
        Ok(Self {
            photons: axes.axis("photons", s, s.global_photons, |v| v.global_photons)?,
            caustics,
            k: axes.axis("k", s, s.lookup_size, |v| v.lookup_size)?,
            filters: axes.axis("filter", s, s.filter, |v| v.filter)?,
            fixes: axes.axis("normal-exclusion", s, s.normal_cos(), |v| v.normal_cos())?,
            gathers: axes.axis("gather", s, s.gather, |v| v.gather)?,
            boundaries: axes.axis("boundary-correction", s, s.boundary_correction, |v| {
                v.boundary_correction
            })?,
            final_gathers: axes.axis("final-gather", s, s.final_gather, |v| v.final_gather)?,
            radii: axes.axis("radius", s, RadiusChoice::Scene, radius)?,
            tracings: axes.axis("photon-tracing", s, s.photon_tracing, |v| v.photon_tracing)?,
            spp: a.spp.clone(),
        })
    }

    /// The first photon count of the series (the one SPPM traces per pass).
    pub fn first_photons(&self) -> usize {
        self.photons[0]
    }

    /// The first value of the radius axis: the SPPM series' (`--radius adaptive` gives it the
    /// adaptive schedule).
    pub fn first_radius(&self) -> RadiusChoice {
        self.radii[0]
    }

    /// The first value of the photon-tracing axis: the SPPM series'.
    pub fn first_tracing(&self) -> PhotonTracing {
        self.tracings[0]
    }

    /// How many runs the grid holds.
    pub fn len(&self) -> usize {
        self.photons.len()
            * self.caustics.len()
            * self.k.len()
            * self.filters.len()
            * self.fixes.len()
            * self.gathers.len()
            * self.boundaries.len()
            * self.final_gathers.len()
            * self.radii.len()
            * self.tracings.len()
            * self.spp.len()
    }

    /// Every combination, photons outermost and samples per pixel innermost.
    pub fn specs(&self) -> impl Iterator<Item = RunSpec> + '_ {
        (0..self.len()).map(|i| self.spec(i))
    }

    /// Run `i`: its index read digit by digit, innermost axis first, as a number whose digits
    /// count through each axis in turn.
    fn spec(&self, mut i: usize) -> RunSpec {
        let mut digit = |n: usize| {
            let d = i % n;
            i /= n;
            d
        };
        let spp = self.spp[digit(self.spp.len())];
        let tracing = self.tracings[digit(self.tracings.len())];
        let radius = self.radii[digit(self.radii.len())];
        let final_gather = self.final_gathers[digit(self.final_gathers.len())];
        let boundary = self.boundaries[digit(self.boundaries.len())];
        let gather = self.gathers[digit(self.gathers.len())];
        let fix = self.fixes[digit(self.fixes.len())];
        let filter = self.filters[digit(self.filters.len())];
        let k = self.k[digit(self.k.len())];
        let caustic = self.caustics[digit(self.caustics.len())].clone();
        let photons = self.photons[digit(self.photons.len())];
        RunSpec {
            photons,
            caustic,
            k,
            filter,
            fix,
            gather,
            boundary,
            final_gather,
            radius,
            tracing,
            spp,
        }
    }
}
