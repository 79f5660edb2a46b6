//! The photon settings' command-line flags, made from the settings schema
//! ([`photon_core::scene::schema`]): one `--flag VALUE` per setting that has a flag, its help the
//! schema's doc line, its values checked by the schema (the range in the error, never clamped).

use clap::builder::{PossibleValue, TypedValueParser};
use clap::{Arg, ArgMatches, Command};
use photon_core::scene::PhotonSettings;
use photon_core::scene::schema::{self, Auto, Kind, Setting};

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

/// A setting's flag as a command-line argument under `heading`, its value name from the
/// schema and its help `help`. Its values are checked while the command line is parsed, so a
/// refused one is a usage error (exit status 2) that says what is allowed.
pub(crate) fn setting_arg(
    s: &'static Setting,
    flag: &'static str,
    help: String,
    heading: &'static str,
) -> Arg {
    Arg::new(flag)
        .long(flag)
        // clap keeps names as `&'static str`; a few bytes per flag, once.
        .value_name(&*Box::leak(s.value_name().into_boxed_str()))
        .help(help)
        .value_parser(SchemaValue(s))
        // The help line already lists every allowed value, numbers and ranges included.
        .hide_possible_values(true)
        // `--max-depth -1` and the like are values, not flags.
        .allow_negative_numbers(true)
        .help_heading(heading)
}

/// Parses a setting flag's text with the schema's own check ([`schema::apply_flag`]) and
/// offers its words (choices, `on`/`off`, `auto`) to shell completion.
#[derive(Clone, Copy)]
struct SchemaValue(&'static Setting);

impl SchemaValue {
    /// The words the flag takes (a number or range besides them is not listed).
    fn words(&self) -> Vec<&'static str> {
        let s = self.0;
        let mut words = Vec::new();
        if s.auto != Auto::No {
            words.push(schema::AUTO);
        }
        if let Some((word, _)) = s.word_sets {
            words.push(word);
        }
        match s.kind {
            Kind::Choice(names) => words.extend_from_slice(names),
            Kind::Bool => words.extend(["on", "off"]),
            _ => {}
        }
        words
    }
}

impl TypedValueParser for SchemaValue {
    type Value = String;

    fn parse_ref(
        &self,
        cmd: &Command,
        arg: Option<&Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<String, clap::Error> {
        let flag = self.0.flag.unwrap_or(self.0.name);
        // The schema's reason, in clap's own `invalid value` error (usage, exit status 2).
        let check = move |t: &str| -> Result<String, String> {
            schema::apply_flag(&mut PhotonSettings::default(), flag, t)?;
            Ok(t.to_string())
        };
        check.parse_ref(cmd, arg, value)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        let words = self.words();
        (!words.is_empty()).then(|| {
            Box::new(words.into_iter().map(PossibleValue::new))
                as Box<dyn Iterator<Item = PossibleValue>>
        })
    }
}

/// Implements clap's [`clap::Args`] and [`clap::FromArgMatches`] for a group of flags made at run time
/// from the schema, through the type's own `augment(Command) -> Command` and
/// `read(&ArgMatches) -> Self`.
macro_rules! schema_flags {
    ($t:ty) => {
        impl clap::Args for $t {
            fn augment_args(cmd: clap::Command) -> clap::Command {
                <$t>::augment(cmd)
            }
            fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
                <$t>::augment(cmd)
            }
        }

        impl clap::FromArgMatches for $t {
            fn from_arg_matches(m: &clap::ArgMatches) -> Result<Self, clap::Error> {
                Ok(<$t>::read(m))
            }
            fn update_from_arg_matches(&mut self, m: &clap::ArgMatches) -> Result<(), clap::Error> {
                *self = <$t>::read(m);
                Ok(())
            }
        }
    };
}
pub(crate) use schema_flags;

impl SettingFlags {
    /// Adds one flag per flagged setting to `cmd`.
    fn augment(cmd: Command) -> Command {
        schema::flagged().fold(cmd, |cmd, s| {
            let flag = s.flag.unwrap_or_default();
            let help = help(s, &schema::flag_text(&PhotonSettings::default(), s));
            cmd.arg(setting_arg(s, flag, help, "Photon settings"))
        })
    }

    /// The flags given in `m`.
    fn read(m: &ArgMatches) -> Self {
        Self(
            schema::flagged()
                .filter_map(|s| {
                    let flag = s.flag?;
                    m.get_one::<String>(flag).map(|v| (flag, v.clone()))
                })
                .collect(),
        )
    }
}

schema_flags!(SettingFlags);

/// The long flags of subcommand `sub` listed under `heading` in its help (for tests).
#[cfg(test)]
pub(crate) fn flags_under(sub: &str, heading: &str) -> Vec<String> {
    use clap::CommandFactory;
    let cmd = crate::cli::Cli::command();
    let sub = cmd.find_subcommand(sub).unwrap();
    sub.get_arguments()
        .filter(|a| a.get_help_heading() == Some(heading))
        .filter_map(|a| a.get_long().map(str::to_string))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_takes_exactly_the_schemas_flags() {
        let flags = flags_under("render", "Photon settings");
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
            assert!(flags.iter().any(|g| g == f), "--{f} is missing");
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
