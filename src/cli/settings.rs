//! The photon settings' command-line flags, made from the settings schema
//! ([`photon_core::scene::schema`]): one `--flag VALUE` per setting that has a flag, its help the
//! schema's doc line, its values checked by the schema (the range in the error, never clamped).

use clap::{Arg, ArgMatches, Args, Command, FromArgMatches};
use photon_core::scene::PhotonSettings;
use photon_core::scene::schema::{self, Setting};

/// The setting flags given on a command line, in schema order: (flag, text).
#[derive(Clone, Debug, Default)]
pub struct SettingFlags(pub Vec<(&'static str, String)>);

impl SettingFlags {
    /// Applies every given flag to `s`; the first refused one's error, naming the flag.
    pub fn apply(&self, s: &mut PhotonSettings) -> anyhow::Result<()> {
        for (flag, text) in &self.0 {
            schema::apply_flag(s, flag, text).map_err(|e| anyhow::anyhow!("--{flag} {e}"))?;
        }
        Ok(())
    }
}

/// The help line of a setting's flag: its doc line, what it allows, its unit and `default`
/// (also the sweep axes' help, with their own defaults).
pub(crate) fn help(s: &Setting, default: &str) -> String {
    let unit = if s.unit.is_empty() {
        String::new()
    } else {
        format!(", {}", s.unit)
    };
    format!("{} [{}{unit}; default {default}]", s.doc, s.flag_allowed())
}

impl Args for SettingFlags {
    fn augment_args(cmd: Command) -> Command {
        schema::flagged().fold(cmd, |cmd, s| {
            let flag = s.flag.unwrap_or_default();
            cmd.arg(
                Arg::new(flag)
                    .long(flag)
                    // clap keeps names as `&'static str`; a few bytes per flag, once.
                    .value_name(&*Box::leak(s.value_name().into_boxed_str()))
                    .help(help(s, &schema::flag_text(&PhotonSettings::default(), s)))
                    // `--max-depth -1` and the like are values, not flags.
                    .allow_negative_numbers(true)
                    .help_heading("Photon settings"),
            )
        })
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

impl FromArgMatches for SettingFlags {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        Ok(Self(
            schema::flagged()
                .filter_map(|s| {
                    let flag = s.flag?;
                    m.get_one::<String>(flag).map(|v| (flag, v.clone()))
                })
                .collect(),
        ))
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn render_takes_exactly_the_schemas_flags() {
        let cmd = crate::cli::Cli::command();
        let render = cmd.find_subcommand("render").unwrap();
        let flags: Vec<&str> = render
            .get_arguments()
            .filter(|a| a.get_help_heading() == Some("Photon settings"))
            .filter_map(|a| a.get_long())
            .collect();
        let schema: Vec<&str> = schema::flagged().filter_map(|s| s.flag).collect();
        assert_eq!(flags, schema);
        // The flags the command line had before the schema are all still there.
        for f in [
            "photons",
            "caustic-photons",
            "k",
            "radius",
            "filter",
            "normal-exclusion",
            "gather",
            "boundary-correction",
            "final-gather",
            "sppm",
            "alpha",
            "seed",
            "sampler",
        ] {
            assert!(flags.contains(&f), "--{f} is missing");
        }
    }

    #[test]
    fn flags_refuse_values_outside_the_schemas_range_with_the_range() {
        let mut s = PhotonSettings::default();
        let flags = SettingFlags(vec![("k", "0".into())]);
        let e = flags.apply(&mut s).unwrap_err().to_string();
        assert!(e.contains("--k") && e.contains("1 to 10000"), "{e}");
        let flags = SettingFlags(vec![("final-gather", "5000".into())]);
        let e = flags.apply(&mut s).unwrap_err().to_string();
        assert!(e.contains("0 to 4096"), "{e}");
        let flags = SettingFlags(vec![
            ("radius", "auto".into()),
            ("normal-exclusion", "0.5".into()),
        ]);
        flags.apply(&mut s).unwrap();
        assert!(s.auto_radius && s.normal_exclusion && s.normal_threshold == 0.5);
    }
}
