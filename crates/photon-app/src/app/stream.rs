//! One render stream of the app: its job, the updates it takes from the worker, its latest
//! image and texture.

use crate::worker::{RenderJob, Update};
use photon_core::World;
use photon_core::image::Image;
use photon_core::integrator::SppmStats;
use photon_core::photon::PhotonMaps;
use photon_core::render::RenderStats;
use photon_core::scene::PhotonSettings;
use std::sync::Arc;

/// One render stream: its job, latest image and texture.
#[derive(Default)]
pub(super) struct Stream {
    pub(super) job: Option<RenderJob>,
    pub(super) image: Option<Image>,
    pub(super) texture: Option<egui::TextureHandle>,
    pub(super) progress: (u32, u32),
    pub(super) elapsed_s: f64,
    pub(super) stats: Option<RenderStats>,
    pub(super) reused: bool,
    /// The settings it renders with.
    pub(super) settings: Option<PhotonSettings>,
    /// Why the job failed, if it did (refused, or a panic on its thread, caught).
    pub(super) failed: Option<String>,
    /// A progressive render's pixel state after its last pass (what the inspector reads).
    pub(super) sppm: Option<Arc<SppmStats>>,
}

/// A job's photon figures, world and maps, as its `Photons` update brought them.
pub(super) type MapsArrived = (RenderStats, Arc<World>, Arc<PhotonMaps>);

impl Stream {
    /// True once its job has ended: finished, cancelled or failed.
    pub(super) fn finished(&self) -> bool {
        self.job.is_none()
    }

    /// Takes the job's pending updates: keeps the newest image and the photon figures, ends
    /// the job when it says so. Returns the photon maps if they arrived, and whether a new image
    /// did.
    pub(super) fn poll(&mut self) -> (Option<MapsArrived>, bool) {
        let (mut photons, mut new_image, mut finished) = (None, false, false);
        let Some(job) = &self.job else {
            return (None, false);
        };
        loop {
            let u = match job.updates.try_recv() {
                Ok(u) => u,
                Err(std::sync::mpsc::TryRecvError::Empty) => break,
                // The thread is gone without saying it finished: never wait for it.
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    if !finished {
                        self.failed.get_or_insert_with(|| {
                            "the render thread ended without finishing".into()
                        });
                    }
                    finished = true;
                    break;
                }
            };
            match u {
                Update::Photons {
                    stats,
                    world,
                    maps,
                    reused,
                } => {
                    self.stats = Some(stats.clone());
                    self.reused = reused;
                    photons = Some((stats, world, maps));
                }
                Update::Image {
                    image,
                    done,
                    total,
                    elapsed_s,
                } => {
                    self.progress = (done, total);
                    self.elapsed_s = elapsed_s;
                    self.image = Some(image);
                    self.texture = None;
                    new_image = true;
                }
                Update::Failed(why) => self.failed = Some(why),
                Update::Sppm(state) => self.sppm = Some(state),
                Update::Finished => finished = true,
            }
            if finished {
                break;
            }
        }
        if finished {
            self.job = None;
        }
        (photons, new_image)
    }
}
