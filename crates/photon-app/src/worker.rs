//! Rendering off the UI thread: one job at a time, progressive passes, cancellable.

use photon_core::World;
use photon_core::image::Image;
use photon_core::integrator::photon_mapper::{eye_pass_samples, photon_pass};
use photon_core::integrator::{Integrator, Job, SceneIntegrator, SppmStats, for_scene};
use photon_core::observe::NoObserver;
use photon_core::photon::PhotonMaps;
use photon_core::render::budget::{MemoryEstimate, MemoryLimit};
use photon_core::render::{NoProgress, Progress, RenderOptions, RenderStats};
use photon_core::scene::{Component, PhotonSettings, Scene};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

/// What the worker reports.
pub enum Update {
    /// The photon maps are ready: their figures, the scene and maps (for the inspector and the
    /// 3D view), and whether they were reused from an earlier job instead of traced.
    Photons {
        /// The photon pass's figures (those of the traced maps when reused).
        stats: RenderStats,
        /// The scene ready for tracing, with this job's settings.
        world: Arc<World>,
        /// The photon maps.
        maps: Arc<PhotonMaps>,
        /// True if no photon was traced: only an estimate-only setting changed.
        reused: bool,
    },
    /// The image after `done` of `total` passes (the mean of all passes so far).
    Image {
        /// The accumulated image.
        image: Image,
        /// Passes finished.
        done: u32,
        /// Passes planned.
        total: u32,
        /// Seconds since the job started.
        elapsed_s: f64,
    },
    /// A progressive (SPPM) render's final state, every pixel's, after its last pass: what the
    /// pixel inspector reads. Sent before `Finished`.
    Sppm(Arc<SppmStats>),
    /// The job could not run or broke off: why (a refused budget, or a panic on the worker
    /// thread, caught). `Finished` follows.
    Failed(String),
    /// The job ended (finished, cancelled or failed).
    Finished,
}

/// Counts the render threads of one app that are still running: each job holds one count
/// from its thread's start to its end, however it ends (the count is dropped on a panic too).
#[derive(Clone, Debug, Default)]
pub struct ThreadCount(Arc<AtomicUsize>);

impl ThreadCount {
    /// Render threads still running.
    pub fn alive(&self) -> usize {
        self.0.load(Ordering::SeqCst)
    }
}

/// One running thread's share of a [`ThreadCount`], given back when dropped.
struct Alive(Arc<AtomicUsize>);

impl Drop for Alive {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// How a job is started: over earlier photon maps or not, counted where, and whether it must
/// fail on purpose.
#[derive(Default)]
pub struct JobOptions {
    /// Photon maps of an earlier job to reuse (see [`RenderJob::start_with`]).
    pub reuse: Option<(Arc<World>, Arc<PhotonMaps>, RenderStats)>,
    /// Where the job's thread is counted while it runs.
    pub threads: ThreadCount,
    /// For tests of the app's recovery: the worker panics right after its photon pass, as a bug
    /// in the eye pass would.
    pub inject_panic: bool,
}

/// A running render: cancel it, or read its updates.
pub struct RenderJob {
    cancel: Arc<AtomicBool>,
    /// Updates, oldest first.
    pub updates: Receiver<Update>,
}

impl RenderJob {
    /// Starts rendering `scene` at its film size in `scene.spp` passes of one sample each;
    /// `wake` is called after every update (the UI's repaint request).
    pub fn start(scene: Scene, component: Component, wake: impl Fn() + Send + 'static) -> Self {
        Self::start_with(scene, component, None, wake)
    }

    /// Like [`RenderJob::start`], but over photon maps already traced for the same scene:
    /// `reuse` holds the world and maps of an earlier job whose settings differ from `scene`'s
    /// at most in estimate-only ones (see `PhotonSettings::same_photon_pass`). Only the eye
    /// pass runs: changing k, the radius, the filter or the corner fix re-estimates without
    /// re-tracing a photon.
    pub fn start_with(
        scene: Scene,
        component: Component,
        reuse: Option<(Arc<World>, Arc<PhotonMaps>, RenderStats)>,
        wake: impl Fn() + Send + 'static,
    ) -> Self {
        Self::start_job(
            scene,
            component,
            JobOptions {
                reuse,
                ..Default::default()
            },
            wake,
        )
    }

    /// [`RenderJob::start_with`] with every option. A panic on the worker thread is caught and
    /// reported as [`Update::Failed`]; a render whose memory estimate exceeds the limit
    /// (`photon_core::render::budget`) fails before it starts.
    pub fn start_job(
        scene: Scene,
        component: Component,
        opts: JobOptions,
        wake: impl Fn() + Send + 'static,
    ) -> Self {
        let cancel = Arc::new(AtomicBool::new(false));
        // Bounded: a slow UI slows the worker instead of piling up images.
        let (tx, rx) = sync_channel(4);
        let flag = cancel.clone();
        let counter = opts.threads.0.clone();
        counter.fetch_add(1, Ordering::SeqCst);
        let alive = Alive(counter);
        // Detached: see `Drop`.
        let spawned = std::thread::Builder::new()
            .name("photon-render".into())
            .spawn(move || {
                let _alive = alive;
                let run = std::panic::AssertUnwindSafe(|| {
                    render(
                        scene,
                        component,
                        opts.reuse,
                        opts.inject_panic,
                        &flag,
                        &tx,
                        &wake,
                    )
                });
                if let Err(payload) = std::panic::catch_unwind(run) {
                    let _ = tx.send(Update::Failed(format!(
                        "the render stopped with an internal error: {}",
                        panic_message(payload.as_ref())
                    )));
                    let _ = tx.send(Update::Finished);
                    wake();
                }
            });
        if let Err(e) = spawned {
            // No thread: say so through a channel of our own, so the UI shows it as a failure.
            let (tx, rx) = sync_channel(2);
            let _ = tx.send(Update::Failed(format!("cannot start a render thread: {e}")));
            let _ = tx.send(Update::Finished);
            return Self {
                cancel,
                updates: rx,
            };
        }
        Self {
            cancel,
            updates: rx,
        }
    }

    /// Asks the job to stop after the pass it is in.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
}

impl Drop for RenderJob {
    /// Cancels the job without waiting for it: the UI thread never blocks on rendering. The
    /// worker notices at its next pass (or when its next send fails) and ends by itself.
    fn drop(&mut self) {
        self.cancel();
    }
}

/// The text of a panic's payload (what `panic!` was given), where it is text.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".into())
}

/// The eye seed of the app's passes: apart from the photon pass's (the scene's seed), so the
/// independent sampler's pixel streams do not repeat the photons' numbers.
pub fn eye_seed(settings: &PhotonSettings) -> u64 {
    settings.seed.wrapping_add(1)
}

/// The eye pass's progress: none to show, but it stops at its next tile once the job is
/// cancelled, so a job replaced by a newer one (the user moved a slider) stops taking the
/// cores from it within a tile instead of finishing its pass.
struct Cancel<'a>(&'a AtomicBool);

impl Progress for Cancel<'_> {
    fn cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Where a job's updates go: the channel and the UI's wake-up call.
struct Reply<'a> {
    tx: &'a SyncSender<Update>,
    wake: &'a dyn Fn(),
}

impl Reply<'_> {
    /// Sends `u` and wakes the UI; false if the app has gone (the job should stop).
    fn send(&self, u: Update) -> bool {
        let sent = self.tx.send(u).is_ok();
        (self.wake)();
        sent
    }

    /// The job fails with `why` and ends.
    fn fail(&self, why: String) {
        let _ = self.tx.send(Update::Failed(why));
        self.finish();
    }

    /// The job ends.
    fn finish(&self) {
        let _ = self.tx.send(Update::Finished);
        (self.wake)();
    }
}

/// The render's memory, checked against the app's limit before any work.
fn check_budget(scene: &Scene) -> Result<(), String> {
    // The app's settings can ask for more than the scene file did.
    let limit = match crate::app::load_options().memory_limit {
        Some(l) => Ok(l),
        None => MemoryLimit::from_env(),
    }?;
    MemoryEstimate::of(&scene.settings, scene.film.width, scene.film.height)
        .check(&limit)
        .map_err(|e| e.to_string())
}

/// The world to render `scene` in, and the earlier job's maps and figures if they are reused
/// (same geometry and lights: copied rather than rebuilding the BVH).
fn prepare(
    scene: Scene,
    reuse: Option<(Arc<World>, Arc<PhotonMaps>, RenderStats)>,
) -> (Arc<World>, Option<(Arc<PhotonMaps>, RenderStats)>) {
    match reuse {
        Some((old, maps, stats)) => {
            debug_assert!(old.scene.settings.same_photon_pass(&scene.settings));
            let world = World {
                scene,
                geometry: old.geometry.clone(),
                lights: old.lights.clone(),
                specular_bounds: old.specular_bounds.clone(),
                diffuse_area: old.diffuse_area,
                has_media: old.has_media,
                has_null: old.has_null,
            };
            (Arc::new(world), Some((maps, stats)))
        }
        None => (Arc::new(World::new(scene)), None),
    }
}

fn render(
    scene: Scene,
    component: Component,
    reuse: Option<(Arc<World>, Arc<PhotonMaps>, RenderStats)>,
    inject_panic: bool,
    cancel: &AtomicBool,
    tx: &SyncSender<Update>,
    wake: &dyn Fn(),
) {
    let t0 = std::time::Instant::now();
    let reply = Reply { tx, wake };
    if let Err(why) = check_budget(&scene) {
        return reply.fail(why);
    }
    let (w, h) = (scene.film.width, scene.film.height);
    let (world, earlier) = prepare(scene, reuse);
    let opts = RenderOptions {
        width: w,
        height: h,
        spp: 1,
        component,
    };
    // What the command line refuses, the app refuses, with the same reason.
    let integrator = match for_scene(&world, &opts) {
        Ok(i) => i,
        Err(why) => return reply.fail(why.to_string()),
    };
    let reused = earlier.is_some();
    let (maps, mut stats) = earlier.unwrap_or_else(|| {
        let mut stats = RenderStats::default();
        let maps = Arc::new(photon_pass(&world, &NoObserver, &NoProgress, &mut stats));
        (maps, stats)
    });
    let photons = Update::Photons {
        stats: stats.clone(),
        world: world.clone(),
        maps: maps.clone(),
        reused,
    };
    if !reply.send(photons) {
        return;
    }
    if inject_panic {
        panic!("injected failure (a test of the app's recovery)");
    }
    let elapsed = || t0.elapsed().as_secs_f64();
    if let SceneIntegrator::Sppm(sppm) = integrator {
        // Progressive photon mapping: its own passes (eye pass, fresh photons, radius update),
        // each shown as it ends; the maps above are only for the 3D view and the inspector.
        let total = world.scene.settings.sppm_passes;
        let job = Job {
            world: &world,
            opts: &opts,
            obs: &NoObserver,
            progress: &NoProgress,
        };
        let done = sppm.render_passes(&job, &mut |pass, img| {
            !cancel.load(Ordering::Relaxed)
                && reply.send(Update::Image {
                    image: img.clone(),
                    done: pass,
                    total,
                    elapsed_s: elapsed(),
                })
        });
        if let Some(state) = done.sppm {
            let _ = tx.send(Update::Sppm(Arc::new(state)));
        }
        return reply.finish();
    }
    let total = world.scene.spp.max(1);
    let mut sum = Image::new(w, h);
    for pass in 0..total {
        if cancel.load(Ordering::Relaxed) {
            break;
        }
        // Each pass is one sample per pixel over the same photon maps: sample `pass` of every
        // pixel's sequence (the independent sampler's pixel streams start from seed + 1 + pass,
        // apart from the photon pass's).
        let img = eye_pass_samples(
            &world,
            &maps,
            &opts,
            eye_seed(&world.scene.settings),
            pass,
            &NoObserver,
            &Cancel(cancel),
            &mut stats,
        );
        // A pass broken off is missing tiles: not an image to show.
        if cancel.load(Ordering::Relaxed) {
            break;
        }
        for (s, v) in sum.data.iter_mut().zip(&img.data) {
            *s += *v;
        }
        let n = (pass + 1) as f32;
        let mean = Image {
            width: w,
            height: h,
            data: sum.data.iter().map(|c| *c / n).collect(),
        };
        let image = Update::Image {
            image: mean,
            done: pass + 1,
            total,
            elapsed_s: elapsed(),
        };
        if !reply.send(image) {
            return;
        }
    }
    reply.finish();
}
