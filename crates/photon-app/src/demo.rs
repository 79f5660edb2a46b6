//! Teaching demos: a small text file beside a scene that a presenter steps through full-screen,
//! slide by slide, each slide setting up the app (settings, pixel, views) and showing a caption.
//!
//! ```text
//! # comments start with '#'
//! scene corner.xml                 # relative to the demo file; once, before the slides
//! slide The corner problem         # a new slide and its title
//! text A gather sphere near a corner also holds the other wall's photons.
//! set normal_exclusion off         # a photon setting: see `Action::Set`
//! compare corner-fix side-by-side  # off | corner-fix [split | side-by-side]
//! pixel 124 75                     # inspect this pixel (its gather sphere shows in 3D)
//! view sphere                      # sphere (focus the gather sphere) | home
//! camera 0 0 0 0.5 0.3 4           # a saved orbit camera: target x y z, yaw, pitch, distance
//! step locate                      # open the stepper at a phase (or `step off`)
//! overlay kd_depth 3               # kd_depth N | paths N | photons N | colour power|map|bounce
//! ```

use crate::stepper::Phase;
use crate::view3d::PhotonColor;
use photon_core::scene::{PhotonSettings, schema};
use std::path::{Path, PathBuf};

/// What a slide does to the app.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// A photon setting by its flag name (`normal_exclusion on|off|COS`, `k N`,
    /// `radius R|auto`, …: every flag of the settings schema), or `spp N`; checked by the
    /// schema when the demo is read.
    Set(String, String),
    /// The comparison: false off, true before/after the corner fix.
    CompareCornerFix(bool),
    /// Before/after another remedy, by its key (see [`REMEDIES`]).
    CompareRemedy(String),
    /// How the comparison is shown: true side by side with the difference, false split.
    SideBySide(bool),
    /// Inspect this pixel.
    Pixel(u32, u32),
    /// Orbit around the gather sphere (true) or return home (false).
    FocusSphere(bool),
    /// A saved 3D camera: target, yaw, pitch, distance (the app's *copy camera* writes it).
    Camera([f32; 6]),
    /// Open the stepper at this phase, or close it.
    Step(Option<Phase>),
    /// kd-tree depth in the 3D view.
    KdDepth(u32),
    /// Photon paths drawn.
    Paths(usize),
    /// Photons drawn.
    Photons(usize),
    /// Photon colours.
    Colour(PhotonColor),
    /// What shares the screen with the image while this slide is shown.
    Room(Room),
}

/// What a slide gives the room beside the image (`room image|3d|inspector`); the panels not
/// named stay folded (the presenter can unfold them).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Room {
    /// The 3D view beside the image (a slide's default, but for a side-by-side comparison).
    #[default]
    View3d,
    /// The image alone: a side-by-side comparison's three images across the screen.
    Image,
    /// The pixel inspector beside the image, the 3D view folded.
    Inspector,
}

/// One slide.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Slide {
    /// Its title.
    pub title: String,
    /// Its caption.
    pub text: String,
    /// What it sets up, in order.
    pub actions: Vec<Action>,
}

/// A parsed demo.
#[derive(Clone, Debug, PartialEq)]
pub struct Demo {
    /// The scene file.
    pub scene: PathBuf,
    /// The slides.
    pub slides: Vec<Slide>,
}

/// The remedies `compare` accepts besides `corner-fix` (the app's before/after menu).
pub const REMEDIES: &str = "full-corner-fix, cone-filter, disc, boundary-correction, final-gather, sppm, auto-radius, adaptive, sobol";

/// The names `set` accepts: every flag of the settings schema (with `_` for `-`), and `spp`.
fn settings() -> String {
    let mut names: Vec<String> = schema::flagged()
        .filter_map(|s| s.flag)
        .map(|f| f.replace('-', "_"))
        .collect();
    names.push("spp".into());
    names.join(", ")
}

/// Checks `set name value` against the schema (and `spp` against its range).
fn check_set(name: &str, value: &str) -> Result<(), String> {
    if name == "spp" {
        return match value.parse::<u32>() {
            Ok(n) if (schema::SPP.0..=schema::SPP.1).contains(&n) => Ok(()),
            _ => Err(format!(
                "spp '{value}' is not allowed (allowed: {} to {})",
                schema::SPP.0,
                schema::SPP.1
            )),
        };
    }
    if schema::by_flag(name).is_none() || name.contains('-') {
        return Err(format!("unknown setting '{name}'; allowed: {}", settings()));
    }
    schema::apply_flag(&mut PhotonSettings::default(), name, value)
        .map_err(|why| format!("{name} {why}"))
}

impl Demo {
    /// Reads a demo file.
    pub fn load(path: &Path) -> Result<Demo, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read demo file: {e}", path.display()))?;
        Demo::parse(
            &text,
            &path.display().to_string(),
            path.parent().unwrap_or(Path::new(".")),
        )
    }

    /// Parses demo text; `file` names it in errors (`file:line:col: …`), `dir` resolves the
    /// scene path.
    pub fn parse(text: &str, file: &str, dir: &Path) -> Result<Demo, String> {
        let mut scene = None;
        let mut slides: Vec<Slide> = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line_no = i + 1;
            let line = raw.split('#').next().unwrap_or("");
            let indent = line.len() - line.trim_start().len();
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            let (key, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
            let rest = rest.trim();
            let at = |col: usize, msg: String| format!("{file}:{line_no}:{}: {msg}", col + 1);
            let arg_col = indent + key.len() + 1;
            let words: Vec<&str> = rest.split_whitespace().collect();
            let num = |w: Option<&&str>, what: &str| -> Result<u64, String> {
                w.and_then(|w| w.parse::<u64>().ok())
                    .ok_or_else(|| at(arg_col, format!("{key} needs {what}, got '{rest}'")))
            };
            if key == "scene" {
                if !slides.is_empty() {
                    return Err(at(indent, "`scene` comes before the first slide".into()));
                }
                if rest.is_empty() {
                    return Err(at(arg_col, "scene needs a file name".into()));
                }
                scene = Some(dir.join(rest));
                continue;
            }
            if key == "slide" {
                slides.push(Slide {
                    title: rest.to_string(),
                    ..Default::default()
                });
                continue;
            }
            let Some(slide) = slides.last_mut() else {
                return Err(at(indent, format!("`{key}` before the first `slide`")));
            };
            let action = match key {
                "text" => {
                    if !slide.text.is_empty() {
                        slide.text.push(' ');
                    }
                    slide.text.push_str(rest);
                    continue;
                }
                "set" => {
                    let [name, value] = words[..] else {
                        return Err(at(
                            arg_col,
                            format!("set needs a name and a value ({})", settings()),
                        ));
                    };
                    check_set(name, value).map_err(|why| at(arg_col, why))?;
                    Action::Set(name.into(), value.into())
                }
                "compare" => {
                    let (comparison, view) = compare(&words, rest).map_err(|e| at(arg_col, e))?;
                    match view {
                        Some(v) => {
                            slide.actions.push(comparison);
                            v
                        }
                        None => comparison,
                    }
                }
                "pixel" => {
                    let (x, y) = (num(words.first(), "x y")?, num(words.get(1), "x y")?);
                    Action::Pixel(x as u32, y as u32)
                }
                "view" => match rest {
                    "sphere" => Action::FocusSphere(true),
                    "home" => Action::FocusSphere(false),
                    _ => return Err(at(arg_col, format!("view is sphere or home, got '{rest}'"))),
                },
                "camera" => {
                    let v: Vec<f32> = words.iter().filter_map(|w| w.parse().ok()).collect();
                    if v.len() != 6 || words.len() != 6 || v.iter().any(|x| !x.is_finite()) {
                        return Err(at(
                            arg_col,
                            "camera needs six numbers: target x y z, yaw, pitch, distance".into(),
                        ));
                    }
                    Action::Camera([v[0], v[1], v[2], v[3], v[4], v[5]])
                }
                "step" => step(rest).map_err(|e| at(arg_col, e))?,
                "overlay" => overlay(&words, rest).map_err(|e| at(arg_col, e))?,
                "room" => match rest {
                    "image" => Action::Room(Room::Image),
                    "3d" => Action::Room(Room::View3d),
                    "inspector" => Action::Room(Room::Inspector),
                    _ => {
                        return Err(at(
                            arg_col,
                            format!("room is image, 3d or inspector, got '{rest}'"),
                        ));
                    }
                },
                _ => {
                    return Err(at(
                        indent,
                        format!(
                            "unknown line '{key}'; allowed: scene, slide, text, set, compare, pixel, view, camera, step, overlay, room"
                        ),
                    ));
                }
            };
            slide.actions.push(action);
        }
        let scene = scene.ok_or_else(|| {
            format!("{file}:1:1: no `scene` line: which scene does the demo show?")
        })?;
        if slides.is_empty() {
            return Err(format!("{file}:1:1: no slides"));
        }
        Ok(Demo { scene, slides })
    }
}

/// `compare off|corner-fix|REMEDY [split|side-by-side]`: the comparison, and how it is shown
/// if the line says.
fn compare(words: &[&str], rest: &str) -> Result<(Action, Option<Action>), String> {
    let what = |w: &str| -> Option<Action> {
        match w {
            "corner-fix" => Some(Action::CompareCornerFix(true)),
            r if REMEDIES.split(", ").any(|k| k == r) => Some(Action::CompareRemedy(r.into())),
            _ => None,
        }
    };
    match words {
        ["off"] => Ok((Action::CompareCornerFix(false), None)),
        [w] if let Some(a) = what(w) => Ok((a, None)),
        [w, how @ ("split" | "side-by-side")] if let Some(a) = what(w) => {
            Ok((a, Some(Action::SideBySide(*how == "side-by-side"))))
        }
        _ => Err(format!(
            "compare is off, corner-fix or one of {REMEDIES}, then optionally split or side-by-side; got '{rest}'"
        )),
    }
}

/// `step off|PHASE`: the stepper closed, or open at a phase.
fn step(rest: &str) -> Result<Action, String> {
    if rest == "off" {
        return Ok(Action::Step(None));
    }
    let p = Phase::ALL
        .into_iter()
        .find(|p| p.name() == rest)
        .ok_or_else(|| {
            let names: Vec<&str> = Phase::ALL.iter().map(|p| p.name()).collect();
            format!("unknown phase '{rest}'; allowed: off, {}", names.join(", "))
        })?;
    Ok(Action::Step(Some(p)))
}

/// `overlay kd_depth N | paths N | photons N | colour power|map|bounce`: what the 3D view draws.
fn overlay(words: &[&str], rest: &str) -> Result<Action, String> {
    let num = |what: &str| -> Result<u64, String> {
        words
            .get(1)
            .and_then(|w| w.parse::<u64>().ok())
            .ok_or_else(|| format!("overlay needs {what}, got '{rest}'"))
    };
    Ok(match words.first().copied() {
        Some("kd_depth") => Action::KdDepth(num("a depth")?.min(12) as u32),
        Some("paths") => Action::Paths(num("a count")? as usize),
        Some("photons") => Action::Photons(num("a count")? as usize),
        Some("colour") => match words.get(1).copied() {
            Some("power") => Action::Colour(PhotonColor::Power),
            Some("map") => Action::Colour(PhotonColor::Map),
            Some("bounce") => Action::Colour(PhotonColor::Bounce),
            _ => return Err("overlay colour is power, map or bounce".into()),
        },
        _ => {
            return Err(format!(
                "overlay is kd_depth N, paths N, photons N or colour C, got '{rest}'"
            ));
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_takes_every_schema_setting_and_refuses_values_out_of_range() {
        let d = PhotonSettings::default();
        for s in schema::flagged() {
            let name = s.flag.unwrap().replace('-', "_");
            let text = format!(
                "scene a.xml\nslide s\nset {name} {}\n",
                schema::flag_text(&d, s)
            );
            let demo = Demo::parse(&text, "d.demo", Path::new(".")).unwrap();
            assert!(matches!(&demo.slides[0].actions[0], Action::Set(n, _) if *n == name));
        }
        for (set, says) in [
            ("k 0", "allowed: 1 to 10000"),
            ("final_gather 5000", "allowed: 0 to 4096"),
            ("normal_exclusion 2", "a normal_threshold of -1 to 1"),
            ("spp 0", "allowed: 1 to 65536"),
            ("filter box", "allowed: none, cone, gaussian"),
        ] {
            let text = format!("scene a.xml\nslide s\nset {set}\n");
            let e = Demo::parse(&text, "d.demo", Path::new(".")).unwrap_err();
            assert!(
                e.starts_with("d.demo:3:5:") && e.contains(says),
                "{set}: {e}"
            );
        }
    }

    #[test]
    fn demos_parse_and_errors_are_located() {
        let d = Demo::parse(
            "scene corner.xml\nslide One\ntext a\ntext b\nset normal_exclusion off\npixel 3 4\n",
            "d.demo",
            Path::new("/x"),
        )
        .unwrap();
        assert_eq!(d.scene, Path::new("/x/corner.xml"));
        assert_eq!(d.slides[0].text, "a b");
        assert_eq!(
            d.slides[0].actions,
            vec![
                Action::Set("normal_exclusion".into(), "off".into()),
                Action::Pixel(3, 4)
            ]
        );
        let e = Demo::parse(
            "scene a.xml\nslide s\nset colour red\n",
            "d.demo",
            Path::new("."),
        )
        .unwrap_err();
        assert!(e.starts_with("d.demo:3:5: unknown setting 'colour'"), "{e}");
        let e = Demo::parse(
            "scene a.xml\nslide s\n  pixel 3 x\n",
            "d.demo",
            Path::new("."),
        )
        .unwrap_err();
        assert!(e.starts_with("d.demo:3:9: pixel needs x y"), "{e}");
        let d = Demo::parse(
            "scene a.xml\nslide s\ncamera 0 1 2 0.5 0.25 3\n",
            "d.demo",
            Path::new("."),
        )
        .unwrap();
        assert_eq!(
            d.slides[0].actions,
            vec![Action::Camera([0.0, 1.0, 2.0, 0.5, 0.25, 3.0])]
        );
        let e = Demo::parse(
            "scene a.xml\nslide s\ncamera 0 1 2\n",
            "d.demo",
            Path::new("."),
        )
        .unwrap_err();
        assert!(e.starts_with("d.demo:3:8: camera needs six numbers"), "{e}");
        let d = Demo::parse(
            "scene a.xml\nslide s\nroom image\nslide t\nroom inspector\n",
            "d.demo",
            Path::new("."),
        )
        .unwrap();
        assert_eq!(d.slides[0].actions, vec![Action::Room(Room::Image)]);
        assert_eq!(d.slides[1].actions, vec![Action::Room(Room::Inspector)]);
        let e = Demo::parse(
            "scene a.xml\nslide s\nroom stage\n",
            "d.demo",
            Path::new("."),
        )
        .unwrap_err();
        assert!(
            e.starts_with("d.demo:3:6: room is image, 3d or inspector"),
            "{e}"
        );
        let e = Demo::parse("slide s\n", "d.demo", Path::new(".")).unwrap_err();
        assert!(e.contains("no `scene` line"), "{e}");
        let e = Demo::parse("scene a.xml\nfoo\n", "d.demo", Path::new(".")).unwrap_err();
        assert!(
            e.starts_with("d.demo:2:1: `foo` before the first `slide`"),
            "{e}"
        );
    }

    #[test]
    fn compare_takes_every_remedy() {
        let d = Demo::parse(
            "scene a.xml\nslide s\ncompare final-gather side-by-side\ncompare disc\n",
            "d.demo",
            Path::new("."),
        )
        .unwrap();
        assert_eq!(
            d.slides[0].actions,
            vec![
                Action::CompareRemedy("final-gather".into()),
                Action::SideBySide(true),
                Action::CompareRemedy("disc".into()),
            ]
        );
        for key in REMEDIES.split(", ") {
            assert!(
                crate::app::Remedy::from_key(key).is_some(),
                "{key} has no remedy"
            );
        }
        let e = Demo::parse(
            "scene a.xml\nslide s\ncompare teapot\n",
            "d.demo",
            Path::new("."),
        )
        .unwrap_err();
        assert!(
            e.starts_with("d.demo:3:9: compare is off, corner-fix or one of"),
            "{e}"
        );
    }

    #[test]
    fn the_corner_demo_parses() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let d = Demo::load(&dir.join("corner.demo")).unwrap();
        assert!(d.scene.ends_with("corner.xml") && d.scene.exists());
        assert!(d.slides.len() >= 4);
    }
}
