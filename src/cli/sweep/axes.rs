//! The settings a sweep varies: one `--flag V1,V2,…` per swept setting, its name, help and
//! values those of the settings schema ([`photon_core::scene::schema`]), so a sweep accepts
//! exactly what `photon render` accepts for the same flag.

use crate::cli::settings::{help, schema_flags, setting_arg};
use anyhow::Result;
use clap::{ArgAction, ArgMatches, Command};
use photon_core::scene::PhotonSettings;
use photon_core::scene::schema::{self, by_flag};

/// The swept settings' flags, in the order of the CSV's columns.
pub(super) const AXES: [&str; 11] = [
    "photons",
    "caustic-photons",
    "k",
    "filter",
    "normal-exclusion",
    "aim-caustics",
    "gather",
    "boundary-correction",
    "final-gather",
    "radius",
    "photon-tracing",
];

/// The values an axis takes when its flag is not given: a photon series over a factor of 16
/// and the default k (a sweep is about convergence in photons); the scene's own value for the
/// others (an empty list).
fn default_values(flag: &str) -> &'static [&'static str] {
    match flag {
        "photons" => &["25000", "50000", "100000", "200000", "400000"],
        "k" => &["120"],
        _ => &[],
    }
}

/// The values given (or defaulted) for each axis, as text, in [`AXES`] order.
#[derive(Clone, Debug, Default)]
pub struct Axes(Vec<(&'static str, Vec<String>)>);

impl Axes {
    /// The values of the axis `flag` (empty: the scene's own value).
    pub(super) fn values(&self, flag: &str) -> &[String] {
        self.0
            .iter()
            .find(|(f, _)| *f == flag)
            .map_or(&[], |(_, v)| v.as_slice())
    }

    /// Every value of axis `flag` applied to `base` and read back with `read`; `default` when
    /// the flag was not given. A value the schema refuses is an error naming the flag and
    /// what is allowed.
    pub(super) fn axis<T>(
        &self,
        flag: &str,
        base: &PhotonSettings,
        default: T,
        read: impl Fn(&PhotonSettings) -> T,
    ) -> Result<Vec<T>> {
        let given = self.values(flag);
        if given.is_empty() {
            return Ok(vec![default]);
        }
        given
            .iter()
            .map(|v| {
                let mut s = base.clone();
                schema::apply_flag(&mut s, flag, v).map_err(|e| anyhow::anyhow!("--{flag} {e}"))?;
                Ok(read(&s))
            })
            .collect()
    }

    /// Refuses any value the schema does not allow, before the scene is even read.
    pub(super) fn check(&self) -> Result<()> {
        for (flag, _) in &self.0 {
            self.axis(flag, &PhotonSettings::default(), (), |_| ())?;
        }
        Ok(())
    }
}

impl Axes {
    /// Adds one comma-separated flag per axis to `cmd`.
    fn augment(cmd: Command) -> Command {
        AXES.iter().fold(cmd, |cmd, &flag| {
            let s = by_flag(flag).expect("every sweep axis is a setting of the schema");
            let default = match (flag, default_values(flag)) {
                ("caustic-photons", _) => "a quarter of each photon count".to_string(),
                (_, []) => "the scene's".to_string(),
                (_, d) => d.join(","),
            };
            let help = format!("comma-separated: {}", help(s, &default));
            let arg = setting_arg(s, flag, help, "Sweep axes");
            cmd.arg(arg.value_delimiter(',').action(ArgAction::Append))
        })
    }

    /// The values given in `m`, or each axis's defaults.
    fn read(m: &ArgMatches) -> Self {
        let values = |flag: &'static str| -> Vec<String> {
            match m.get_many::<String>(flag) {
                Some(given) => given.cloned().collect(),
                None => default_values(flag).iter().map(|v| v.to_string()).collect(),
            }
        };
        Self(AXES.iter().map(|&flag| (flag, values(flag))).collect())
    }
}

schema_flags!(Axes);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_axis_is_a_schema_flag_and_the_sweep_offers_them_all() {
        let offered = crate::cli::settings::flags_under("sweep", "Sweep axes");
        assert_eq!(offered, AXES);
        for flag in AXES {
            assert!(by_flag(flag).is_some(), "--{flag} is not a setting's flag");
        }
    }

    #[test]
    fn an_axis_accepts_and_refuses_what_the_schemas_flag_does() {
        let base = PhotonSettings::default();
        // A value the schema allows, then one it refuses: the refusal is the flag's own.
        for (flag, good, bad) in [
            ("k", "1", "0"),
            ("k", "10000", "10001"),
            ("final-gather", "0", "5000"),
            ("radius", "auto", "-1"),
            ("normal-exclusion", "0.5", "1.5"),
            ("filter", "cone", "box"),
            ("aim-caustics", "on", "maybe"),
            ("photon-tracing", "adaptive", "guided"),
        ] {
            let axes = Axes(vec![(flag, vec![good.into(), bad.into()])]);
            let mut s = base.clone();
            schema::apply_flag(&mut s, flag, good).unwrap();
            let want = schema::apply_flag(&mut s, flag, bad).unwrap_err();
            let got = axes.check().unwrap_err().to_string();
            assert_eq!(got, format!("--{flag} {want}"));
        }
        let axes = Axes(vec![("radius", vec!["auto".into(), "0.5".into()])]);
        let radii = axes.axis("radius", &base, None, |s| {
            Some((s.auto_radius, s.global_lookup_radius))
        });
        assert_eq!(
            radii.unwrap(),
            [Some((true, base.global_lookup_radius)), Some((false, 0.5))]
        );
    }
}
