//! The photon mapper's settings, declared once: each one's name in scene files, its flag on the
//! command line (also its name in demos, the app's saved settings and sweep axes), type, range,
//! default, unit, one line of documentation, and which pass a change to it runs again.
//!
//! Everything that reads or writes a setting goes through [`SETTINGS`]: the loader's
//! `<integrator type="photon_mapper">` properties, `photon render`'s flags, the app's controls
//! and their ranges, the app's saved settings, a demo's `set`, `photon sweep`'s axes, the book's
//! property table, and [`PhotonSettings::same_photon_pass`]. A value outside a setting's range
//! is refused with the range, never clamped.

mod table;

use super::PhotonSettings;
pub use table::{
    MAX_DEPTH, MAX_FINAL_GATHER, MAX_LENGTH, MAX_LOOKUP, MAX_PHOTONS, MAX_SPPM_PASSES, SETTINGS,
    SPP,
};

/// Which pass a change to a setting runs again.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    /// The photon pass (and so everything after it): new photons are traced.
    Photons,
    /// Only the estimate: the same photon maps are read differently.
    Estimate,
}

/// Where a scene file sets it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// A property of `<integrator type="photon_mapper">`.
    Integrator,
    /// The sensor's `<sampler type="…">`.
    Sampler,
}

/// A setting's type and the values it allows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A whole number in `min..=max`.
    Int {
        /// The least allowed.
        min: i64,
        /// The largest allowed.
        max: i64,
    },
    /// A finite number between `min` and `max`, each end included unless marked open.
    Float {
        /// The lower end.
        min: f64,
        /// Whether `min` itself is excluded.
        min_open: bool,
        /// The upper end.
        max: f64,
        /// Whether `max` itself is excluded.
        max_open: bool,
    },
    /// On or off: `true`/`false` in files, `on`/`off` (or `true`/`false`) elsewhere.
    Bool,
    /// One of these names.
    Choice(&'static [&'static str]),
}

impl Kind {
    /// The closed range a control offers for a numeric kind: an open end moved inward by a
    /// thousandth of the range (at most 0.001), so a control never reaches a value the schema
    /// refuses; `None` for booleans and choices.
    pub fn closed_range(self) -> Option<(f64, f64)> {
        match self {
            Kind::Int { min, max } => Some((min as f64, max as f64)),
            Kind::Float {
                min,
                min_open,
                max,
                max_open,
            } => {
                let margin = 1e-3 * (max - min).min(1.0);
                Some((
                    if min_open { min + margin } else { min },
                    if max_open { max - margin } else { max },
                ))
            }
            _ => None,
        }
    }
}

/// A setting's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A whole number.
    Int(i64),
    /// A number.
    Float(f64),
    /// On or off.
    Bool(bool),
    /// One of a [`Kind::Choice`]'s names.
    Choice(&'static str),
    /// Left to the renderer (the word [`AUTO`]), where [`Setting::auto`] allows it.
    Auto,
}

/// The word that leaves a setting to the renderer.
pub const AUTO: &str = "auto";

/// How a setting may be left to the renderer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Auto {
    /// It may not: a value is always given.
    No,
    /// The word `auto` is a value of its own ([`Value::Auto`]).
    Word,
    /// On the command line, `auto` switches on the boolean setting named here and a number
    /// switches it off (`--radius auto|R` sets `auto_radius`).
    Switch(&'static str),
}

/// One setting.
#[derive(Clone, Copy, Debug)]
pub struct Setting {
    /// Its name in scene files and the book.
    pub name: &'static str,
    /// Its flag on the command line without the dashes (`--k`), and its name in demos, saved
    /// settings and sweep axes with `-` written `_`; `None`: set in scene files only (or
    /// through another setting's flag, see [`Auto::Switch`] and [`Setting::number_sets`]).
    pub flag: Option<&'static str>,
    /// Its type and range.
    pub kind: Kind,
    /// Whether it can be left to the renderer.
    pub auto: Auto,
    /// On the command line, a number given to this boolean setting's flag turns it on and sets
    /// the named setting to that number (`--normal-exclusion 0.8`).
    pub number_sets: Option<&'static str>,
    /// On the command line, this word given to the setting's flag switches on the named
    /// boolean setting (and the [`Auto::Switch`] one): `--radius adaptive` sets
    /// `adaptive_radius` and `auto_radius`; `auto` or a number switches it off again.
    pub word_sets: Option<(&'static str, &'static str)>,
    /// Its unit ("" for none).
    pub unit: &'static str,
    /// One line of documentation.
    pub doc: &'static str,
    /// Which pass a change to it runs again.
    pub pass: Pass,
    /// Where a scene file sets it.
    pub source: Source,
    pub(super) get: fn(&PhotonSettings) -> Value,
    pub(super) put: fn(&mut PhotonSettings, Value),
}

/// The setting named `name` in scene files.
pub fn setting(name: &str) -> Option<&'static Setting> {
    SETTINGS.iter().find(|s| s.name == name)
}

/// The setting whose flag is `flag` (dashes or underscores alike: `final-gather`, `final_gather`).
pub fn by_flag(flag: &str) -> Option<&'static Setting> {
    let flag = flag.replace('_', "-");
    SETTINGS.iter().find(|s| s.flag == Some(flag.as_str()))
}

/// The settings that have a flag, in schema order.
pub fn flagged() -> impl Iterator<Item = &'static Setting> {
    SETTINGS.iter().filter(|s| s.flag.is_some())
}

/// Formats a bound of a float range: whole numbers without a fraction.
fn bound(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

impl Setting {
    /// A setting of the integrator's with no flag, no unit and no `auto`, reading and writing
    /// `s` through `get` and `put`; the builders below add the rest, so each entry of
    /// [`SETTINGS`] states only what sets it apart.
    pub(super) const fn new(
        name: &'static str,
        kind: Kind,
        pass: Pass,
        get: fn(&PhotonSettings) -> Value,
        put: fn(&mut PhotonSettings, Value),
    ) -> Setting {
        Setting {
            name,
            flag: None,
            kind,
            auto: Auto::No,
            number_sets: None,
            word_sets: None,
            unit: "",
            doc: "",
            pass,
            source: Source::Integrator,
            get,
            put,
        }
    }

    /// With the command-line flag `flag`.
    pub(super) const fn with_flag(self, flag: &'static str) -> Setting {
        Setting {
            flag: Some(flag),
            ..self
        }
    }

    /// With `auto` allowed as `auto` says.
    pub(super) const fn with_auto(self, auto: Auto) -> Setting {
        Setting { auto, ..self }
    }

    /// With its flag's number setting `other` (see [`Setting::number_sets`]).
    pub(super) const fn with_number_sets(self, other: &'static str) -> Setting {
        Setting {
            number_sets: Some(other),
            ..self
        }
    }

    /// With its flag's word `word` switching on the boolean setting `other` (see
    /// [`Setting::word_sets`]).
    pub(super) const fn with_word_sets(self, word: &'static str, other: &'static str) -> Setting {
        Setting {
            word_sets: Some((word, other)),
            ..self
        }
    }

    /// With the unit `unit`.
    pub(super) const fn with_unit(self, unit: &'static str) -> Setting {
        Setting { unit, ..self }
    }

    /// Set in a scene file where `source` says.
    pub(super) const fn with_source(self, source: Source) -> Setting {
        Setting { source, ..self }
    }

    /// With its one line of documentation.
    pub(super) const fn with_doc(self, doc: &'static str) -> Setting {
        Setting { doc, ..self }
    }

    /// The setting's value in `s`.
    pub fn get(&self, s: &PhotonSettings) -> Value {
        (self.get)(s)
    }

    /// Sets the setting in `s` to `v` after checking it; the reason if `v` is not allowed.
    pub fn set(&self, s: &mut PhotonSettings, v: Value) -> Result<(), String> {
        self.check(v)?;
        (self.put)(s, v);
        Ok(())
    }

    /// The default value (that of [`PhotonSettings::default`]).
    pub fn default_value(&self) -> Value {
        self.get(&PhotonSettings::default())
    }

    /// What the setting allows, for messages and the book: `1 to 10000`, `none, cone, gaussian`.
    pub fn allowed(&self) -> String {
        let range = match self.kind {
            Kind::Int { min, max } => format!("{min} to {max}"),
            Kind::Float {
                min,
                min_open,
                max,
                max_open,
            } => match (min_open, max_open) {
                (false, false) => format!("{} to {}", bound(min), bound(max)),
                (true, false) => format!("more than {}, up to {}", bound(min), bound(max)),
                (false, true) => format!("{} up to less than {}", bound(min), bound(max)),
                (true, true) => format!("between {} and {}, both excluded", bound(min), bound(max)),
            },
            Kind::Bool => "true, false".to_string(),
            Kind::Choice(names) => names.join(", "),
        };
        match self.auto {
            Auto::Word => format!("{AUTO}, or {range}"),
            _ => range,
        }
    }

    /// What the setting's flag allows: [`Setting::allowed`], and `auto` for [`Auto::Switch`]
    /// or a number for [`Setting::number_sets`].
    pub fn flag_allowed(&self) -> String {
        let base = match self.kind {
            Kind::Bool => "on, off".to_string(),
            _ => self.allowed(),
        };
        match (self.auto, self.number_sets) {
            (Auto::Switch(_), _) => match self.word_sets {
                Some((word, _)) => format!("{AUTO}, {word}, or {base}"),
                None => format!("{AUTO}, or {base}"),
            },
            (_, Some(other)) => match setting(other) {
                Some(o) => format!("{base}, or a {other} of {}", o.allowed()),
                None => base,
            },
            _ => base,
        }
    }

    /// `Ok` if `v` is of this setting's type and in its range, else why not (with the range).
    pub fn check(&self, v: Value) -> Result<(), String> {
        let ok = match (self.kind, v) {
            (_, Value::Auto) => self.auto == Auto::Word,
            (Kind::Int { min, max }, Value::Int(i)) => (min..=max).contains(&i),
            (
                Kind::Float {
                    min,
                    min_open,
                    max,
                    max_open,
                },
                Value::Float(x),
            ) => {
                x.is_finite()
                    && if min_open { x > min } else { x >= min }
                    && if max_open { x < max } else { x <= max }
            }
            (Kind::Float { .. }, Value::Int(i)) => return self.check(Value::Float(i as f64)),
            (Kind::Bool, Value::Bool(_)) => true,
            (Kind::Choice(names), Value::Choice(c)) => names.contains(&c),
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(format!(
                "{} is not allowed (allowed: {})",
                show(v),
                self.allowed()
            ))
        }
    }

    /// Reads `text` as a value of this setting (`on`/`off` and `true`/`false` for a boolean,
    /// the word `auto` where allowed) and checks it; the reason if it is not allowed.
    pub fn parse(&self, text: &str) -> Result<Value, String> {
        self.parse_allowing(text, &self.allowed())
    }

    /// [`Setting::parse`], saying `allowed` is what is allowed when `text` is refused.
    fn parse_allowing(&self, text: &str, allowed: &str) -> Result<Value, String> {
        let t = text.trim();
        let v = if t == AUTO && self.auto == Auto::Word {
            Value::Auto
        } else {
            match self.kind {
                Kind::Int { .. } => Value::Int(
                    t.parse::<i64>()
                        .map_err(|_| format!("'{t}' is not a whole number (allowed: {allowed})"))?,
                ),
                Kind::Float { .. } => match t.parse::<f64>() {
                    Ok(x) if x.is_finite() => Value::Float(x),
                    _ => {
                        return Err(format!("'{t}' is not a finite number (allowed: {allowed})"));
                    }
                },
                Kind::Bool => match t {
                    "true" | "on" => Value::Bool(true),
                    "false" | "off" => Value::Bool(false),
                    _ => {
                        return Err(format!("'{t}' is not on or off (allowed: {allowed})"));
                    }
                },
                Kind::Choice(names) => match names.iter().find(|n| **n == t) {
                    Some(n) => Value::Choice(n),
                    None => {
                        return Err(format!("'{t}' is unknown (allowed: {allowed})"));
                    }
                },
            }
        };
        self.check(v)
            .map_err(|_| format!("{} is not allowed (allowed: {allowed})", show(v)))?;
        Ok(v)
    }

    /// The setting's value in `s` as text that [`Setting::parse`] reads back.
    pub fn text(&self, s: &PhotonSettings) -> String {
        show(self.get(s))
    }

    /// What the flag takes, for help texts: `N`, `X`, `on|off`, `none|cone|gaussian`, and
    /// `auto|X` or `on|off|X` where the flag also takes those.
    pub fn value_name(&self) -> String {
        let base = match self.kind {
            Kind::Int { .. } => "N".to_string(),
            Kind::Float { .. } => "X".to_string(),
            Kind::Bool => "on|off".to_string(),
            Kind::Choice(names) => names.join("|"),
        };
        let base = match self.number_sets {
            Some(_) => format!("{base}|X"),
            None => base,
        };
        let base = match self.word_sets {
            Some((word, _)) => format!("{word}|{base}"),
            None => base,
        };
        match self.auto {
            Auto::No => base,
            _ => format!("{AUTO}|{base}"),
        }
    }
}

/// `v` as text that [`Setting::parse`] reads back.
pub fn show(v: Value) -> String {
    match v {
        Value::Int(i) => i.to_string(),
        // Through f32, as stored: 0.9, not 0.8999999761581421.
        Value::Float(x) => (x as f32).to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Choice(c) => c.to_string(),
        Value::Auto => AUTO.to_string(),
    }
}

/// Sets `s` from a flag's text as the command line, a demo's `set`, saved settings and sweep
/// axes write it: `flag` names a setting by its flag (dashes or underscores), and besides the
/// setting's own values takes `auto` for [`Auto::Switch`] and a number for
/// [`Setting::number_sets`]. The error says what was wrong and what is allowed.
pub fn apply_flag(s: &mut PhotonSettings, flag: &str, text: &str) -> Result<(), String> {
    let setting = by_flag(flag).ok_or_else(|| {
        let names: Vec<&str> = flagged().filter_map(|s| s.flag).collect();
        format!("unknown setting '{flag}'; allowed: {}", names.join(", "))
    })?;
    let t = text.trim();
    let allowed = setting.flag_allowed();
    if let Some((word, other)) = setting.word_sets {
        let target = self::setting(other).ok_or_else(|| format!("no setting {other}"))?;
        if t == word {
            if let Auto::Switch(auto) = setting.auto {
                let switch = self::setting(auto).ok_or_else(|| format!("no setting {auto}"))?;
                switch.set(s, Value::Bool(true))?;
            }
            return target.set(s, Value::Bool(true));
        }
        // Checked before anything changes, so a refused value leaves `s` as it was.
        if t != AUTO || setting.auto == Auto::No {
            setting.parse_allowing(t, &allowed)?;
        }
        target.set(s, Value::Bool(false))?;
    }
    if let Auto::Switch(other) = setting.auto {
        let switch = self::setting(other).ok_or_else(|| format!("no setting {other}"))?;
        if t == AUTO {
            return switch.set(s, Value::Bool(true));
        }
        setting.set(s, setting.parse_allowing(t, &allowed)?)?;
        return switch.set(s, Value::Bool(false));
    }
    if let Some(other) = setting.number_sets
        && t.parse::<f64>().is_ok()
    {
        let target = self::setting(other).ok_or_else(|| format!("no setting {other}"))?;
        target.set(s, target.parse_allowing(t, &allowed)?)?;
        return setting.set(s, Value::Bool(true));
    }
    setting.set(s, setting.parse_allowing(t, &allowed)?)
}

/// A flag's current value in `s`, as [`apply_flag`] reads it back.
pub fn flag_text(s: &PhotonSettings, setting: &Setting) -> String {
    if let Some((word, other)) = setting.word_sets
        && self::setting(other).is_some_and(|o| o.get(s) == Value::Bool(true))
    {
        return word.to_string();
    }
    match setting.auto {
        Auto::Switch(other)
            if self::setting(other).is_some_and(|o| o.get(s) == Value::Bool(true)) =>
        {
            AUTO.to_string()
        }
        _ => match (setting.number_sets, setting.get(s)) {
            (Some(other), Value::Bool(true)) => {
                self::setting(other).map_or("on".into(), |o| o.text(s))
            }
            (_, Value::Bool(b)) => if b { "on" } else { "off" }.to_string(),
            _ => setting.text(s),
        },
    }
}

/// True if `a` and `b` trace the same photon maps: they differ at most in settings whose
/// [`Setting::pass`] is [`Pass::Estimate`].
pub fn same_photon_pass(a: &PhotonSettings, b: &PhotonSettings) -> bool {
    SETTINGS
        .iter()
        .filter(|s| s.pass == Pass::Photons)
        .all(|s| s.get(a) == s.get(b))
}

/// The book's table of the settings: name, type, default, allowed values, unit, flag, pass and
/// meaning, as Markdown.
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| property | type | default | allowed | unit | flag | a change re-runs | meaning |\n|---|---|---|---|---|---|---|---|\n",
    );
    for s in SETTINGS {
        let ty = match (s.kind, s.source) {
            (_, Source::Sampler) => "`<sampler type>`",
            (Kind::Int { .. }, _) => "integer",
            (Kind::Float { .. }, _) => "float",
            (Kind::Bool, _) => "boolean",
            (Kind::Choice(_), _) => "string",
        };
        let flag = match s.flag {
            // A `|` inside a table cell must be escaped, even in code.
            Some(f) => format!("`--{f} {}`", s.value_name().replace('|', "\\|")),
            None => "—".to_string(),
        };
        out += &format!(
            "| `{}` | {ty} | `{}` | {} | {} | {flag} | {} | {} |\n",
            s.name,
            show(s.default_value()),
            s.allowed(),
            if s.unit.is_empty() { "—" } else { s.unit },
            match s.pass {
                Pass::Photons => "photon pass",
                Pass::Estimate => "estimate only",
            },
            s.doc
        );
    }
    out
}
