//! Command-line parsing and the subcommands.

mod check;
mod compare;
mod info;
mod progress;
mod reference;
mod render;
mod settings;
mod sweep;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use photon_core::render::budget::{MemoryEstimate, MemoryLimit};
use photon_core::scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use photon_scene::DEFAULT_SCENE;

// ANCHOR: commands
/// photon: an educational, step-by-step photon-mapping renderer.
#[derive(Parser, Debug)]
#[command(name = "photon", version, about, long_about = None, propagate_version = true,
    after_help = EXIT_STATUS, after_long_help = EXIT_STATUS)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Let a scene read mesh files outside its own folder tree (a handed-out scene may not, by
    /// default).
    #[arg(long, global = true)]
    allow_outside_paths: bool,
    /// The most memory a render may plan to use, e.g. 8G or 512M (default: PHOTON_MEMORY_LIMIT,
    /// else half of physical memory).
    #[arg(long, global = true, value_name = "SIZE", value_parser = MemoryLimit::user)]
    memory_limit: Option<MemoryLimit>,
}

/// The exit statuses, as `--help` lists them (and the book's command-line chapter).
pub const EXIT_STATUS: &str = "Exit status: 0 done; 1 a runtime error (a scene, a file, a limit); \
2 a usage error (an unknown flag, a refused value); 3 `photon check` found a scene outside its \
tolerance.";

/// The exit status of a usage error (clap's own).
pub const EXIT_USAGE: u8 = 2;

/// The error `photon check` returns when a scene fails its tolerance: exit status 3, so a
/// script tells a failed check from a check that could not run (1).
#[derive(Debug)]
pub struct CheckFailed(pub String);

impl std::fmt::Display for CheckFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CheckFailed {}

/// The guards every subcommand loads and renders under, from the global flags.
#[derive(Clone, Copy, Debug)]
struct Guards {
    allow_outside_paths: bool,
    memory_limit: MemoryLimit,
}

static GUARDS: OnceLock<Guards> = OnceLock::new();

/// The guards `run` set (defaults if it has not, as in unit tests).
fn guards() -> Guards {
    *GUARDS.get_or_init(|| Guards {
        allow_outside_paths: false,
        memory_limit: MemoryLimit::machine(),
    })
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene with photon mapping to a PNG (tone-mapped sRGB) or EXR (linear float).
    Render(render::RenderArgs),
    /// Describe a scene: what it contains, what it needs, and the photon memory it will use.
    Info(info::InfoArgs),
    /// Compare an image with a reference: relMSE, RMSE, max error, mean ratio.
    Compare(compare::CompareArgs),
    /// Path trace a scene (unbiased, next-event estimation with MIS): the reference image.
    Reference(reference::ReferenceArgs),
    /// Render-test mode: render scenes, compare with references under each scene's tolerance.
    Check(check::CheckArgs),
    /// Speed against error: render over a grid of settings, CSV and a log-log plot.
    Sweep(Box<sweep::SweepArgs>),
    /// Print a shell completion script: `photon completions bash > /etc/bash_completion.d/photon`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Open the visual debugger on a scene (the default scene if none is given).
    View {
        /// Scene file.
        scene: Option<PathBuf>,
        /// A reference image (EXR) to show the error heat-map and relMSE against.
        #[arg(long)]
        reference: Option<PathBuf>,
        /// A teaching demo (e.g. scenes/corner.demo) to present full-screen.
        #[arg(long)]
        demo: Option<PathBuf>,
    },
}

// ANCHOR_END: commands

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    let memory_limit = match cli.memory_limit {
        Some(m) => m,
        None => MemoryLimit::from_env().map_err(anyhow::Error::msg)?,
    };
    // Set once, before any subcommand runs.
    let _ = GUARDS.set(Guards {
        allow_outside_paths: cli.allow_outside_paths,
        memory_limit,
    });
    match cli.command {
        Some(Command::Render(a)) => render::run(a),
        Some(Command::Info(a)) => info::run(a),
        Some(Command::Compare(a)) => compare::run(a),
        Some(Command::Reference(a)) => reference::run(a),
        Some(Command::Check(a)) => check::run(a),
        Some(Command::Sweep(a)) => sweep::run(*a),
        Some(Command::Completions { shell }) => {
            use clap::CommandFactory;
            let mut cmd = Cli::command();
            clap_complete::generate(shell, &mut cmd, "photon", &mut std::io::stdout());
            Ok(())
        }
        Some(Command::View {
            scene,
            reference,
            demo,
        }) => view(scene, reference, demo),
        // No subcommand: the app on the default scene, as `photon view`.
        None => view(None, None, None),
    }
}

/// Opens the app; without a display it says what to do instead.
#[cfg(feature = "gui")]
fn view(scene: Option<PathBuf>, reference: Option<PathBuf>, demo: Option<PathBuf>) -> Result<()> {
    let g = guards();
    photon_app::set_load_options(photon_scene::LoadOptions {
        overrides: Vec::new(),
        allow_outside_paths: g.allow_outside_paths,
        memory_limit: Some(g.memory_limit),
    });
    photon_app::run(scene, reference, demo).map_err(|e| {
        anyhow::anyhow!("{e}\n(no display? `photon render -o out.png` renders without one)")
    })
}

/// Built without the app (`--no-default-features`): says how to get it.
#[cfg(not(feature = "gui"))]
fn view(_: Option<PathBuf>, _: Option<PathBuf>, _: Option<PathBuf>) -> Result<()> {
    bail!(
        "this photon was built without the app (the `gui` feature); \
`photon render -o out.png` renders headless, `photon --help` lists every command, and \
`cargo install --path .` (default features) builds the app too"
    )
}

/// Parses `-D name=value` definitions.
fn parse_define(s: &str) -> Result<(String, String), String> {
    s.split_once('=')
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .ok_or_else(|| format!("'{s}' is not name=value"))
}

/// Loads `path`, or the built-in default scene when none is given.
fn load_scene(path: Option<&Path>, defines: &[(String, String)]) -> Result<Scene> {
    let g = guards();
    let opts = photon_scene::LoadOptions {
        overrides: defines.to_vec(),
        allow_outside_paths: g.allow_outside_paths,
        memory_limit: Some(g.memory_limit),
    };
    match path {
        Some(p) => Ok(photon_scene::load_file_with(p, &opts)?),
        None => {
            let mut s = photon_scene::load_str_with(
                DEFAULT_SCENE,
                "<default scene: cornell-glass>",
                Path::new("."),
                &opts,
            )?;
            s.name = "default (cornell-glass)".into();
            Ok(s)
        }
    }
}

/// Parses `WxH`.
fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("'{s}' is not WxH (e.g. 512x512)"))?;
    let w: u32 = w
        .parse()
        .map_err(|_| format!("width '{w}' is not a number"))?;
    let h: u32 = h
        .parse()
        .map_err(|_| format!("height '{h}' is not a number"))?;
    if w == 0 || h == 0 {
        return Err(format!("{w}x{h}: each side must be at least 1"));
    }
    Ok((w, h))
}

/// Refuses work that would exceed the memory limit (see [`photon_core::render::budget`]) or
/// the accepted ranges, before starting it: `scene` as it will be rendered, at `width × height`
/// with `spp` samples.
fn check_limits(scene: &Scene, width: u32, height: u32, spp: u32) -> Result<()> {
    if width == 0 || height == 0 {
        bail!("image size {width}x{height}: each side must be at least 1");
    }
    if spp == 0 || spp > 1 << 16 {
        bail!("spp {spp} is out of range: 1 to 65536");
    }
    MemoryEstimate::of(&scene.settings, width, height).check(&guards().memory_limit)?;
    Ok(())
}

/// A helper for error context on output paths.
/// Refuses an output image that is neither `.png` nor `.exr`.
fn check_image_ext(path: &Path) -> Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("png" | "exr")) {
        bail!(
            "output {}: unsupported format (allowed: .png, .exr)",
            path.display()
        );
    }
    Ok(())
}

/// `--spp`'s values: 1 to 65536, checked while parsing (a usage error).
fn spp_parser() -> clap::builder::RangedI64ValueParser<u32> {
    clap::value_parser!(u32).range(1..=1 << 16)
}

/// `--threads`' values: 1 to 1024, checked while parsing (a usage error).
fn threads_parser() -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1024)
}

/// The worker threads for `--threads` (default: every core) and their number; `threads` was
/// checked by [`threads_parser`] while parsing.
fn thread_pool(threads: Option<usize>) -> Result<(rayon::ThreadPool, usize)> {
    let n = threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .context("starting worker threads")?;
    Ok((pool, n))
}

fn ensure_parent(path: &Path) -> Result<PathBuf> {
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!("output directory {} does not exist", parent.display());
    }
    Ok(path.to_path_buf())
}

/// Refuses to write `output` over one of the command's `inputs` (the scene, a reference): an
/// output is written atomically, so a mistyped name would silently replace the input whole.
fn refuse_overwriting(output: &Path, inputs: &[Option<&Path>]) -> Result<()> {
    let Ok(out) = output.canonicalize() else {
        return Ok(()); // Not there yet: nothing to overwrite.
    };
    for input in inputs.iter().flatten() {
        if input.canonicalize().is_ok_and(|i| i == out) {
            bail!(
                "output {} is the input {}: refusing to overwrite it (choose another output name)",
                output.display(),
                input.display()
            );
        }
    }
    Ok(())
}
