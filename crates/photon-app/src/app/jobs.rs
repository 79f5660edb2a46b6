//! The render jobs behind the image: starting the main stream (over reusable photon maps when
//! only estimate settings changed) and the compared one, taking their updates, and keeping the
//! textures up to date.

use super::*;

impl PhotonApp {
    /// The photon maps to reuse for `settings`, if they were traced for this scene with the
    /// same photon-pass settings.
    pub(super) fn reusable(
        &self,
        settings: &PhotonSettings,
    ) -> Option<(Arc<World>, Arc<PhotonMaps>, RenderStats)> {
        self.prepared
            .as_ref()
            .filter(|p| {
                p.serial == self.serial && p.world.scene.settings.same_photon_pass(settings)
            })
            .map(|p| (p.world.clone(), p.maps.clone(), p.stats.clone()))
    }

    /// (Re)starts rendering with the current settings, reusing photon maps where it can.
    pub(super) fn start(&mut self, ctx: &egui::Context) {
        let Some(scene) = self.scene.clone() else {
            return;
        };
        self.started = true;
        let reuse = self.reusable(&scene.settings);
        self.main = Stream {
            progress: (0, scene.spp),
            settings: Some(scene.settings.clone()),
            ..Default::default()
        };
        self.other = Stream::default();
        self.diff_texture = None;
        self.heat_texture = None;
        self.pending_other = match self.compare {
            Compare::Off => None,
            Compare::CornerFix => {
                let mut flipped = scene.clone();
                flipped.settings.normal_exclusion = !scene.settings.normal_exclusion;
                Some(flipped)
            }
            Compare::Remedy(r) => {
                let mut flipped = scene.clone();
                flipped.settings = r.flipped(&scene.settings);
                Some(flipped)
            }
            Compare::Pinned => self.pinned.clone().map(|settings| {
                let mut a = scene.clone();
                a.settings = settings;
                a
            }),
        };
        let wake = {
            let ctx = ctx.clone();
            move || ctx.request_repaint()
        };
        let opts = JobOptions {
            reuse,
            threads: self.threads.clone(),
            inject_panic: std::mem::take(&mut self.inject_failure),
        };
        self.main.job = Some(RenderJob::start_job(scene, self.component, opts, wake));
        self.start_other(ctx);
    }

    /// Starts the compared stream once photon maps it can share exist (or with its own).
    pub(super) fn start_other(&mut self, ctx: &egui::Context) {
        let Some(scene) = &self.pending_other else {
            return;
        };
        let reuse = self.reusable(&scene.settings);
        let ready = self
            .prepared
            .as_ref()
            .is_some_and(|p| p.serial == self.serial);
        if reuse.is_none() && !ready {
            // The main stream is still tracing: wait for its maps rather than trace twice.
            return;
        }
        let scene = self.pending_other.take().expect("checked above");
        self.other = Stream {
            progress: (0, scene.spp),
            settings: Some(scene.settings.clone()),
            ..Default::default()
        };
        let ctx = ctx.clone();
        let opts = JobOptions {
            reuse,
            threads: self.threads.clone(),
            inject_panic: false,
        };
        self.other.job = Some(RenderJob::start_job(
            scene,
            self.component,
            opts,
            move || ctx.request_repaint(),
        ));
    }

    pub(super) fn poll(&mut self, ctx: &egui::Context) {
        if let Some(p) = &self.prepared {
            self.radius.update(ctx, &p.world, &p.maps);
        }
        let (photons, new_image) = self.main.poll();
        if new_image {
            self.heat_texture = None;
            self.diff_texture = None;
        }
        let new_maps = photons.is_some();
        if let Some((stats, world, maps)) = photons {
            let same_maps = self
                .prepared
                .as_ref()
                .is_some_and(|p| Arc::ptr_eq(&p.maps, &maps));
            self.prepared = Some(Prepared {
                serial: self.serial,
                world: world.clone(),
                maps: maps.clone(),
                stats,
            });
            if !same_maps {
                self.view3d.set_world(world);
                self.view3d.set_maps(maps);
            }
        }
        if new_maps {
            // Settings changed under an open inspector: inspect the same pixel again.
            if let Some(ins) = &self.inspection {
                let (px, py) = ins.pixel;
                self.inspect(px, py);
            }
            self.start_other(ctx);
        }
        if self.other.poll().1 {
            self.diff_texture = None;
        }
        self.update_textures(ctx);
    }

    pub(super) fn update_textures(&mut self, ctx: &egui::Context) {
        if self.main.texture.is_none()
            && let Some(img) = &self.main.image
        {
            self.main.texture = Some(texture(ctx, "render", img, self.exposure));
        }
        if self.other.texture.is_none()
            && let Some(img) = &self.other.image
        {
            self.other.texture = Some(texture(ctx, "other", img, self.exposure));
        }
        if self.compare != Compare::Off
            && self.diff_texture.is_none()
            && let (Some(a), Some(b)) = (&self.main.image, &self.other.image)
            && a.width == b.width
            && a.height == b.height
        {
            // |B − A| × 4, so the corner problem's light leaks stand out.
            let diff = Image {
                width: a.width,
                height: a.height,
                data: a
                    .data
                    .iter()
                    .zip(&b.data)
                    .map(|(x, y)| (*x - *y).abs() * 4.0)
                    .collect(),
            };
            self.diff_texture = Some(texture(ctx, "difference", &diff, self.exposure));
        }
        if self.heatmap
            && self.heat_texture.is_none()
            && let (Some(img), Some(r)) = (&self.main.image, &self.reference)
            && img.width == r.width
            && img.height == r.height
        {
            self.heat_texture = Some(ctx.load_texture(
                "error heat-map",
                heat_map(img, r),
                egui::TextureOptions::NEAREST,
            ));
        }
    }
}
