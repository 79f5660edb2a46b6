/// The density-estimation filter of the radiance estimate (Jensen's "weight near photons more").
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FilterKind {
    /// Every photon in the gather disc counts the same.
    None,
    /// Cone filter, weight `1 − d / (k r)` (Jensen uses k = 1.1).
    Cone {
        /// The cone's slope constant `k ≥ 1`.
        k: f32,
    },
    /// Gaussian filter after Pavicic, α = 0.918, β = 1.953.
    Gaussian,
}

impl FilterKind {
    /// The names accepted in scene files and on the command line.
    pub const NAMES: &'static str = "none, cone, gaussian";

    /// Parses `none`, `cone` or `gaussian`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "none" => Some(Self::None),
            "cone" => Some(Self::Cone { k: 1.1 }),
            "gaussian" => Some(Self::Gaussian),
            _ => None,
        }
    }

    /// The name used in files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Cone { .. } => "cone",
            Self::Gaussian => "gaussian",
        }
    }
}

/// The shape of the region a radiance estimate gathers photons from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GatherShape {
    /// A sphere of radius r around the point: near a concave edge it reaches photons on the
    /// other surface.
    Sphere,
    /// The sphere flattened along the surface normal to an ellipsoid 1/5 as thick (Jensen's
    /// disc): photons more than r/5 off the tangent plane are not gathered, so the next wall
    /// of a corner stays out while the disc's area on the surface is still πr².
    Disc,
}

impl GatherShape {
    /// The names accepted in scene files and on the command line.
    pub const NAMES: &'static str = "sphere, disc";

    /// How much farther, squared, a photon counts per unit of offset along the normal: with
    /// d² = |Δ|² + S·(Δ·n)² the disc of radius r is (1 + S)^(−1/2) r = r/5 thick.
    pub const DISC_STRETCH: f32 = 24.0;

    /// Parses `sphere` or `disc`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "sphere" => Some(Self::Sphere),
            "disc" => Some(Self::Disc),
            _ => None,
        }
    }

    /// The name used in files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Sphere => "sphere",
            Self::Disc => "disc",
        }
    }
}

/// How the photon pass chooses its paths.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PhotonTracing {
    /// Every path independent, emitted from the lights by power (Jensen's).
    #[default]
    Uniform,
    /// Hachisuka and Jensen's adaptive photon tracing: a Markov chain that keeps to paths
    /// whose photons land where the camera's estimates read them
    /// ([`crate::photon::chain`]).
    Adaptive,
}

impl PhotonTracing {
    /// Parses `uniform` or `adaptive`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "uniform" => Some(Self::Uniform),
            "adaptive" => Some(Self::Adaptive),
            _ => None,
        }
    }

    /// The name used in files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::Adaptive => "adaptive",
        }
    }
}

/// The pixel reconstruction filter of the film (`rfilter`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PixelFilter {
    /// Each sample counts for the pixel it falls in only.
    Box,
    /// Mitsuba's truncated Gaussian (radius 4σ).
    Gaussian {
        /// Standard deviation in pixels (Mitsuba's default 0.5).
        stddev: f32,
    },
    /// Mitsuba's tent: weight falling linearly from the pixel centre to 0 at `radius`.
    Tent {
        /// Where the weight reaches 0, in pixels (Mitsuba's default 1).
        radius: f32,
    },
    /// Mitchell–Netravali's cubic (Mitsuba's `mitchell`, radius 2), negative lobes included.
    Mitchell {
        /// The B parameter (Mitsuba's default ⅓).
        b: f32,
        /// The C parameter (Mitsuba's default ⅓).
        c: f32,
    },
    /// A windowed sinc (Mitsuba's `lanczos`): `sinc(x) sinc(x / lobes)` out to `lobes` pixels.
    Lanczos {
        /// Side lobes, and so the radius in pixels (Mitsuba's default 3).
        lobes: u32,
    },
}

impl PixelFilter {
    /// Filter radius in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            Self::Box => 0.5,
            Self::Gaussian { stddev } => 4.0 * stddev,
            Self::Tent { radius } => radius,
            Self::Mitchell { .. } => 2.0,
            Self::Lanczos { lobes } => lobes as f32,
        }
    }

    /// The separable 1D weight at offset `x` pixels from the pixel centre.
    pub fn eval_1d(&self, x: f32) -> f32 {
        match *self {
            Self::Box => {
                if x.abs() <= 0.5 {
                    1.0
                } else {
                    0.0
                }
            }
            Self::Gaussian { stddev } => {
                let alpha = -1.0 / (2.0 * stddev * stddev);
                let r = 4.0 * stddev;
                ((alpha * x * x).exp() - (alpha * r * r).exp()).max(0.0)
            }
            Self::Tent { radius } => (1.0 - x.abs() / radius).max(0.0),
            Self::Mitchell { b, c } => {
                let x = x.abs();
                let v = if x < 1.0 {
                    (12.0 - 9.0 * b - 6.0 * c) * x * x * x
                        + (-18.0 + 12.0 * b + 6.0 * c) * x * x
                        + (6.0 - 2.0 * b)
                } else if x < 2.0 {
                    (-b - 6.0 * c) * x * x * x
                        + (6.0 * b + 30.0 * c) * x * x
                        + (-12.0 * b - 48.0 * c) * x
                        + (8.0 * b + 24.0 * c)
                } else {
                    0.0
                };
                v / 6.0
            }
            Self::Lanczos { lobes } => {
                let a = lobes as f32;
                let x = x.abs();
                if x >= a {
                    0.0
                } else if x < 1e-5 {
                    1.0
                } else {
                    let (p, q) = (std::f32::consts::PI * x, std::f32::consts::PI * x / a);
                    p.sin() * q.sin() / (p * q)
                }
            }
        }
    }
}

/// Which part of the light transport the eye pass renders (`--component`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    /// Everything: the sum of the four parts below.
    All,
    /// Light sources seen directly plus direct light (shadow rays) at the first diffuse hit.
    Direct,
    /// The caustic-map estimate at the first diffuse hit.
    Caustic,
    /// The global-map estimate (indirect diffuse) at the first diffuse hit.
    Indirect,
    /// Everything seen through at least one mirror or glass bounce.
    Specular,
}

impl Component {
    /// Every component (their [`Component::name`]s are what `--component` accepts).
    pub const EVERY: [Self; 5] = [
        Self::All,
        Self::Direct,
        Self::Caustic,
        Self::Indirect,
        Self::Specular,
    ];

    /// Parses a component name.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "all" => Some(Self::All),
            "direct" => Some(Self::Direct),
            "caustic" => Some(Self::Caustic),
            "indirect" => Some(Self::Indirect),
            "specular" => Some(Self::Specular),
            _ => None,
        }
    }

    /// The name used in reports.
    pub fn name(&self) -> &'static str {
        match self {
            Self::All => "all",
            Self::Direct => "direct",
            Self::Caustic => "caustic",
            Self::Indirect => "indirect",
            Self::Specular => "specular",
        }
    }
}

/// The photon mapper's settings: the properties of `<integrator type="photon_mapper">` and the
/// sensor's sampler. Their names, ranges, defaults and documentation are declared once, in
/// [`super::schema::SETTINGS`]; read and write them through it.
#[derive(Clone, Debug, PartialEq)]
pub struct PhotonSettings {
    /// Photons to store in the global map.
    pub global_photons: usize,
    /// Photons to store in the caustic map.
    pub caustic_photons: usize,
    /// k: photons gathered per radiance estimate.
    pub lookup_size: usize,
    /// Largest gather radius in the global map.
    pub global_lookup_radius: f32,
    /// Largest gather radius in the caustic map; `None` (the default): a fifth of the global
    /// radius ([`PhotonSettings::caustic_radius_for`]).
    pub caustic_lookup_radius: Option<f32>,
    /// The density-estimation filter.
    pub filter: FilterKind,
    /// The corner fix: exclude photons whose stored normal has a cosine below
    /// `normal_threshold` with the query normal.
    pub normal_exclusion: bool,
    /// The corner fix's least cosine between a photon's stored normal and the query normal.
    pub normal_threshold: f32,
    /// The gather region's shape.
    pub gather: GatherShape,
    /// Boundary correction: divide by the part of the gather disc the photons found cover
    /// (free edges, and concave edges with the corner fix on).
    pub boundary_correction: bool,
    /// The visibility test: a gathered photon counts only if the line from the shaded point
    /// to it crosses no surface ([`crate::estimate::sight`]).
    pub visibility_test: bool,
    /// Final gathering: rays over the hemisphere at the first diffuse hit, each reading the
    /// global map where it lands (0: the global map is read at the hit itself).
    pub final_gather: u32,
    /// Whether `global_lookup_radius` is derived from the scene (see
    /// [`PhotonSettings::auto_radius_for`]) instead of taken as given.
    pub auto_radius: bool,
    /// The adaptive radius: each radiance estimate gathers 4k photons and keeps the nearest
    /// k/4 to 4k of them with the least estimated error ([`crate::estimate::adaptive`]).
    pub adaptive_radius: bool,
    /// Aim caustic photons at the mirrors and glass (their bounding spheres) instead of
    /// emitting them everywhere and keeping the few that hit one.
    pub aim_caustics: bool,
    /// Uniform emission, or adaptive tracing guided by what the camera sees.
    pub photon_tracing: PhotonTracing,
    /// Stochastic progressive photon mapping: passes (0: ordinary photon mapping).
    pub sppm_passes: u32,
    /// SPPM's α in (0, 1): the fraction of new photons kept each pass (radius reduction).
    pub sppm_alpha: f32,
    /// k of the volume radiance estimate.
    pub volume_lookup_size: usize,
    /// Largest gather radius (of the gather sphere) in the volume maps; `None` (the default):
    /// the global radius ([`PhotonSettings::volume_radius_for`]).
    pub volume_lookup_radius: Option<f32>,
    /// The eye pass's ray-marching step through media; `None`: 1/24 of the scene's size.
    pub volume_step: Option<f32>,
    /// Longest path in bounces; `None` is unbounded (a hard safety cap still applies).
    pub max_depth: Option<u32>,
    /// Bounces before Russian roulette starts (0: Jensen's roulette from the first bounce).
    pub rr_depth: u32,
    /// The most photon paths a map may emit per photon it is asked to store: a map that
    /// reaches `emission_cap × target` paths stops there, with fewer photons and a warning.
    pub emission_cap: u32,
    /// Seed of every random stream.
    pub seed: u64,
    /// Where the random numbers come from: the sensor's `<sampler type="…">` (not an
    /// integrator property), for the photon paths as well as the pixels.
    pub sampler: crate::sampler::SamplerKind,
}

impl Default for PhotonSettings {
    fn default() -> Self {
        Self {
            global_photons: 400_000,
            caustic_photons: 100_000,
            lookup_size: 120,
            global_lookup_radius: 0.25,
            caustic_lookup_radius: None,
            filter: FilterKind::None,
            // The naive estimate by default: the corner fix without a coverage correction
            // darkens the very corners it is for, and measured on every scene the project has
            // it was never better than no fix at k = 120 ("Choosing the radius" in the book).
            normal_exclusion: false,
            normal_threshold: 0.9,
            gather: GatherShape::Sphere,
            boundary_correction: false,
            // On: without it a floor that runs under a wall lights the wall's foot from the
            // room beside; where no surface comes near a gather sphere it costs one box walk.
            visibility_test: true,
            final_gather: 0,
            // Scale-free: no absolute length is a default (a scene 555 units across gets the
            // radius its own size and photon count call for).
            auto_radius: true,
            adaptive_radius: false,
            aim_caustics: true,
            // Uniform: where light is everywhere the chain's second path per step costs time
            // and buys nothing (the book's "Light that has to find its way" measures it).
            photon_tracing: PhotonTracing::Uniform,
            sppm_passes: 0,
            sppm_alpha: 2.0 / 3.0,
            volume_lookup_size: 60,
            volume_lookup_radius: None,
            volume_step: None,
            max_depth: None,
            rr_depth: 0,
            emission_cap: Self::DEFAULT_EMISSION_CAP,
            seed: 0,
            sampler: crate::sampler::SamplerKind::Independent,
        }
    }
}

impl PhotonSettings {
    /// The hard cap on bounces when `max_depth` is unbounded: paths between two mirrors would
    /// otherwise never end.
    pub const SAFETY_DEPTH: u32 = 256;

    /// The default [`PhotonSettings::emission_cap`]: paths per stored photon run from 0.2 to
    /// about 130 over the scenes measured (the book's "Bringing your own scene" lists them),
    /// so 500 stops only a map whose lights barely reach what stores photons.
    pub const DEFAULT_EMISSION_CAP: u32 = 500;

    /// However small the target, a map may emit this many paths before the cap applies.
    pub const EMISSION_FLOOR: u64 = 1 << 16;

    /// The most paths a map asked for `target` photons emits.
    pub fn max_paths(&self, target: usize) -> u64 {
        (target as u64)
            .saturating_mul(self.emission_cap as u64)
            .clamp(Self::EMISSION_FLOOR, 1 << 40)
    }

    /// The longest path actually traced.
    pub fn depth_limit(&self) -> u32 {
        self.max_depth
            .unwrap_or(Self::SAFETY_DEPTH)
            .min(Self::SAFETY_DEPTH)
    }

    /// The automatic global gather radius for a scene whose diffuse surfaces have total area
    /// `area`: twice the radius that holds k photons on average if the map's photons were
    /// spread evenly, `2 √(k A / (π N))`. The radius is only the search's limit (the k-th
    /// nearest photon sets the estimate's own), so a margin of 2 costs little where photons are
    /// dense and keeps k photons in reach where they are sparser than average.
    ///
    /// With the adaptive radius, k is the widest candidate's photon count (4k): the radius must
    /// leave room for every candidate, or where photons are sparse the wide ones never form.
    /// SPPM's is its starting radius, which its adaptive schedule only ever shrinks faster: k.
    pub fn auto_radius_for(&self, area: f32) -> f32 {
        let n = self.global_photons.max(1) as f32;
        let k = if self.sppm_passes > 0 {
            self.lookup_size
        } else {
            self.gathered()
        };
        2.0 * (k as f32 * area / (std::f32::consts::PI * n)).sqrt()
    }

    /// Photons a radiance estimate gathers: k, or with the adaptive radius its widest
    /// candidate ([`crate::estimate::adaptive::gathered`]).
    pub fn gathered(&self) -> usize {
        if self.adaptive_radius {
            crate::estimate::adaptive::gathered(self.lookup_size)
        } else {
            self.lookup_size
        }
    }

    /// The caustic map's largest gather radius for a scene whose global radius is `global`:
    /// the setting, or a fifth of `global`. The fifth is the ratio of the absolute defaults
    /// this replaces (0.05 against 0.25, chosen together for scenes a few units across):
    /// caustics stay as sharp beside the indirect estimate at every scale, and a scene that
    /// fixes its global radius gets the caustic radius it had.
    pub fn caustic_radius_for(&self, global: f32) -> f32 {
        self.caustic_lookup_radius.unwrap_or(global / 5.0)
    }

    /// The volume maps' largest gather radius for a scene whose global radius is `global`: the
    /// setting, or `global` itself (the ratio of the defaults it replaces, 0.25 and 0.25).
    pub fn volume_radius_for(&self, global: f32) -> f32 {
        self.volume_lookup_radius.unwrap_or(global)
    }

    /// True if `other` traces the same photon maps: they differ at most in estimate-only
    /// settings (k, radii, filter, corner fix), so a changed estimate needs no new photon pass
    /// ([`super::schema::same_photon_pass`]).
    pub fn same_photon_pass(&self, other: &PhotonSettings) -> bool {
        super::schema::same_photon_pass(self, other)
    }

    /// The corner fix as the estimate applies it: the least cosine between a photon's stored
    /// normal and the query normal, or `None` with the fix off.
    pub fn normal_cos(&self) -> Option<f32> {
        self.normal_exclusion.then_some(self.normal_threshold)
    }
}
