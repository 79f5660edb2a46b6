//! The 3D view: the scene, its lights and camera, and what the photon pass and one estimate did
//! in it — photons, the first photon paths, kd-tree cells and the selected pixel's gather sphere.
//!
//! This half builds vertex layers on the CPU from photon-core's data (nothing here re-implements
//! an algorithm: paths are re-traced with the core's own `retrace_path_with`, cells come from
//! `KdTree::cells`, sphere verdicts from `classify_gather`); [`gpu`] draws them.

pub(crate) mod controls;
pub use controls::swatch;
mod draw;
mod fixtures;
pub mod gpu;
mod paths;

use draw::rgb_bytes;
pub(crate) use draw::{box_lines, cross, line, sphere_circles, split_plane};

use glam::{Mat4, Vec3};
use gpu::{FlatVertex, Frame3d, FrameParams, Layer, LayerKind, PhotonVertex};
use photon_core::World;
use photon_core::estimate::{GatherSphere, Verdict};
use photon_core::kdtree::KdTree;
use photon_core::observe::BounceEvent;
use photon_core::photon::{MapKind, PathKind, Photon, PhotonMaps};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// How photons are coloured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhotonColor {
    /// By their power (colour and brightness relative to the map's mean).
    Power,
    /// By map and path kind: direct, indirect (global map), caustic.
    Map,
    /// By the number of bounces before they were stored.
    Bounce,
}

impl PhotonColor {
    /// A label.
    pub fn name(self) -> &'static str {
        match self {
            PhotonColor::Power => "power",
            PhotonColor::Map => "map",
            PhotonColor::Bounce => "bounce",
        }
    }
}

pub mod palette;

fn generation() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

fn layer<T: bytemuck::Pod>(name: &'static str, kind: LayerKind, v: &[T]) -> Layer {
    Layer {
        name,
        kind,
        generation: generation(),
        bytes: Arc::new(bytemuck::cast_slice(v).to_vec()),
        count: v.len() as u32,
    }
}

/// A linear value in [0, 1] as an sRGB-encoded byte.
pub(crate) fn srgb_byte(v: f32) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let s = if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

fn kind_name(k: PathKind) -> &'static str {
    match k {
        PathKind::Direct => "direct",
        PathKind::Caustic => "caustic",
        PathKind::Indirect => "indirect",
    }
}

/// A kd-tree the view can show.
struct TreeChoice {
    label: String,
    map: MapKind,
    kind: PathKind,
}

/// The orbit camera and everything the 3D view shows.
pub struct View3d {
    // Orbit camera around `target`, in a frame whose up is the scene camera's up.
    target: Vec3,
    up: Vec3,
    yaw: f32,
    pitch: f32,
    distance: f32,
    fov_y: f32,
    scene_size: f32,
    home: (Vec3, f32, f32, f32),
    /// Geometry as edges instead of shaded faces.
    pub wireframe: bool,
    /// Draw photons.
    pub show_photons: bool,
    /// How photons are coloured.
    pub photon_color: PhotonColor,
    /// How many photons are drawn (a uniform sample of all of them for any count).
    pub photons_shown: usize,
    /// How many photon paths are drawn (the first of the chosen map).
    pub paths_shown: usize,
    /// Whose paths: the global or the caustic map's.
    pub paths_map: MapKind,
    /// kd-tree split planes down to this depth (0: none).
    pub kd_depth: u32,
    /// Which kd-tree (index into the map's trees).
    pub kd_tree: usize,
    /// Draw the selected pixel's gather sphere.
    pub show_sphere: bool,
    world: Option<Arc<World>>,
    maps: Option<Arc<PhotonMaps>>,
    trees: Vec<TreeChoice>,
    sphere: Option<GatherSphere>,
    photon_total: usize,
    /// Layers: geometry, lights and camera, photons, paths, kd cells, the gather sphere.
    geometry: Option<Layer>,
    wire: Option<Layer>,
    fixtures: Option<Layer>,
    photons: Option<Layer>,
    paths: Option<Layer>,
    paths_key: (usize, MapKind),
    /// True if the paths drawn are adaptive tracing's proposals (coloured by the chain's
    /// decision, not by event).
    pub paths_are_chain: bool,
    kd: Option<Layer>,
    kd_key: (u32, usize, Option<Vec3>),
    sphere_layer: Option<Layer>,
    step_layer: Option<Layer>,
    /// Split planes drawn per depth (for the label and tests).
    pub kd_planes_per_level: Vec<usize>,
}

impl Default for View3d {
    fn default() -> Self {
        Self {
            target: Vec3::ZERO,
            up: Vec3::Y,
            yaw: 0.0,
            pitch: 0.0,
            distance: 5.0,
            fov_y: 40f32.to_radians(),
            scene_size: 1.0,
            home: (Vec3::ZERO, 0.0, 0.0, 5.0),
            wireframe: false,
            show_photons: true,
            photon_color: PhotonColor::Power,
            photons_shown: 200_000,
            paths_shown: 0,
            paths_map: MapKind::Global,
            kd_depth: 0,
            kd_tree: 0,
            show_sphere: true,
            world: None,
            maps: None,
            trees: Vec::new(),
            sphere: None,
            photon_total: 0,
            geometry: None,
            wire: None,
            fixtures: None,
            photons: None,
            paths: None,
            paths_key: (usize::MAX, MapKind::Global),
            paths_are_chain: false,
            kd: None,
            kd_key: (u32::MAX, 0, None),
            sphere_layer: None,
            step_layer: None,
            kd_planes_per_level: Vec::new(),
        }
    }
}

impl View3d {
    /// Shows `world`: builds its geometry, lights and camera frustum and frames the camera.
    pub fn set_world(&mut self, world: Arc<World>) {
        let scene = &world.scene;
        let (lo, hi) = world.geometry.bounds;
        let (mesh, wire) = fixtures::surfaces(scene);
        let size = (hi - lo).length().max(1e-3);
        self.scene_size = size;
        let (fix, up) = fixtures::lights_and_camera(scene, size);
        let eye = scene.camera.to_world.transform_point3(Vec3::ZERO);
        self.up = up;
        self.target = (lo + hi) * 0.5;
        let to_eye = eye - self.target;
        let dist = to_eye.length().max(size * 0.5);
        let (right, fwd_h) = self.frame();
        let d = to_eye / dist;
        let yaw = d.dot(right).atan2(d.dot(fwd_h));
        let pitch = d.dot(up).clamp(-1.0, 1.0).asin();
        // Start beside and above the scene camera: its frustum and the inside of the scene both show.
        self.yaw = yaw + 0.5;
        self.pitch = (pitch + 0.3).min(1.4);
        self.distance = dist;
        self.home = (self.target, self.yaw, self.pitch, self.distance);
        self.fov_y = 45f32.to_radians();

        self.geometry = Some(layer("geometry", LayerKind::Mesh, &mesh));
        self.wire = Some(layer("wire", LayerKind::Lines, &wire));
        self.fixtures = Some(layer("fixtures", LayerKind::Lines, &fix));
        self.world = Some(world);
        self.maps = None;
        self.photons = None;
        self.paths = None;
        self.kd = None;
        self.sphere = None;
        self.sphere_layer = None;
        self.trees.clear();
        self.kd_planes_per_level.clear();
    }

    /// Horizontal right and forward axes of the orbit frame.
    fn frame(&self) -> (Vec3, Vec3) {
        let helper = if self.up.dot(Vec3::Z).abs() < 0.9 {
            Vec3::Z
        } else {
            Vec3::X
        };
        let right = helper.cross(self.up).normalize();
        let fwd = self.up.cross(right);
        (right, fwd)
    }

    /// The eye position.
    pub fn eye(&self) -> Vec3 {
        let (right, fwd) = self.frame();
        let d = (fwd * self.yaw.cos() + right * self.yaw.sin()) * self.pitch.cos()
            + self.up * self.pitch.sin();
        self.target + d * self.distance
    }

    /// World to clip space for a view of `aspect` (width / height).
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let view = glam::camera::rh::view::look_at_mat4(self.eye(), self.target, self.up);
        let near = (self.distance * 0.01).max(1e-4);
        let far = self.distance * 4.0 + self.scene_size * 4.0;
        glam::camera::rh::proj::directx::perspective(self.fov_y, aspect.max(1e-3), near, far) * view
    }

    /// Shows the photon maps: photons and the list of kd-trees.
    pub fn set_maps(&mut self, maps: Arc<PhotonMaps>) {
        let mut all: Vec<(Photon, MapKind, f32)> = Vec::new();
        self.trees.clear();
        for map in maps.all() {
            // Brightness relative to the map's mean power: the colour shows what a photon
            // carries (bleeding from coloured walls), the brightness how much.
            let n = map.len().max(1) as f32;
            let mean = map
                .parts
                .iter()
                .flat_map(|p| p.tree.iter())
                .map(|ph| photon_core::math::luminance(ph.power()))
                .sum::<f32>()
                / n;
            let scale = if mean > 0.0 { 0.5 / mean } else { 0.0 };
            for part in &map.parts {
                self.trees.push(TreeChoice {
                    label: format!("{} map, {} photons", map.kind.name(), kind_name(part.kind)),
                    map: map.kind,
                    kind: part.kind,
                });
                all.extend(part.tree.iter().map(|ph| (ph, map.kind, scale)));
            }
        }
        // A fixed stride through all photons: any prefix is a uniform sample, so the slider
        // thins the whole distribution out instead of cutting regions off (the kd-tree order is
        // spatially sorted).
        let n = all.len();
        let stride = coprime_stride(n);
        let mut verts = Vec::with_capacity(n);
        let mut i = 0usize;
        for _ in 0..n {
            let (ph, map, scale) = all[i];
            let by_map = match map {
                MapKind::Volume | MapKind::VolumeCaustic => palette::volume(map),
                _ => palette::kind(ph.kind()),
            };
            verts.push(PhotonVertex {
                pos: ph.position,
                colors: [
                    rgb_bytes(ph.power() * scale),
                    by_map,
                    palette::bounce(ph.bounce()),
                ],
                normal: {
                    let n = ph.normal() * 127.0;
                    [n.x as i8, n.y as i8, n.z as i8, 0]
                },
            });
            i = (i + stride) % n.max(1);
        }
        self.photon_total = n;
        self.photons = Some(layer("photons", LayerKind::Photons, &verts));
        // Start on the tree the indirect estimate searches (the one a student asks about).
        if self.kd_tree >= self.trees.len() || self.maps.is_none() {
            self.kd_tree = self
                .trees
                .iter()
                .position(|t| t.map == MapKind::Global && t.kind == PathKind::Indirect)
                .unwrap_or(0);
        }
        self.maps = Some(maps);
        self.paths_key = (usize::MAX, MapKind::Global);
        self.kd_key = (u32::MAX, 0, None);
    }

    /// Shows (or hides) the gather sphere of the selected pixel.
    pub fn set_sphere(&mut self, sphere: Option<GatherSphere>) {
        self.sphere_layer = sphere.as_ref().map(|s| {
            let mut v = Vec::new();
            let n = s.normal;
            // The k-nearest boundary (white), the largest radius (dim) and the normal.
            sphere_circles(&mut v, s.center, n, s.radius, [255, 255, 255, 255]);
            if s.max_radius <= s.extent * 1.001 {
                sphere_circles(&mut v, s.center, n, s.max_radius, [120, 120, 120, 255]);
            }
            line(
                &mut v,
                s.center,
                s.center + n * s.radius,
                [255, 255, 255, 255],
            );
            let mark = s.radius * 0.04;
            for p in &s.photons {
                cross(&mut v, p.position, mark, palette::verdict(p.verdict));
            }
            layer("sphere", LayerKind::LinesOnTop, &v)
        });
        self.sphere = sphere;
        self.kd_key.2 = None;
        self.kd_key.0 = u32::MAX;
    }

    /// Orbits around the gather sphere, close up (if one is shown).
    pub fn focus_sphere(&mut self) {
        if let Some(sph) = &self.sphere {
            self.target = sph.center;
            self.distance = (sph.extent * 3.5).max(self.scene_size * 0.02);
        }
    }

    /// The orbit camera as a demo file's `camera` line: target, yaw, pitch (radians), distance.
    pub fn camera_line(&self) -> String {
        let t = self.target;
        format!(
            "camera {:.4} {:.4} {:.4} {:.4} {:.4} {:.4}",
            t.x, t.y, t.z, self.yaw, self.pitch, self.distance
        )
    }

    /// Sets the orbit camera (what a demo's `camera` line saved).
    pub fn set_orbit(&mut self, target: Vec3, yaw: f32, pitch: f32, distance: f32) {
        self.target = target;
        self.yaw = yaw;
        self.pitch = pitch.clamp(-1.55, 1.55);
        self.distance = distance.max(1e-4);
    }

    /// Back to the starting view.
    pub fn home(&mut self) {
        (self.target, self.yaw, self.pitch, self.distance) = self.home;
    }

    /// Shows what the stepper's current step draws (over everything), or nothing.
    pub fn set_step_overlay(&mut self, lines: Option<&[FlatVertex]>) {
        self.step_layer = lines.map(|v| layer("step", LayerKind::LinesOnTop, v));
    }

    /// The scene's size (its bounding box's diagonal).
    pub fn scene_size(&self) -> f32 {
        self.scene_size
    }

    /// Photons in the maps.
    pub fn photon_total(&self) -> usize {
        self.photon_total
    }

    fn tree(&self) -> Option<&KdTree> {
        let maps = self.maps.as_ref()?;
        let choice = self.trees.get(self.kd_tree)?;
        let map = maps.get(choice.map)?;
        map.part(choice.kind).map(|p| &p.tree)
    }

    fn update_kd(&mut self) {
        let focus = self.sphere.as_ref().map(|s| s.center);
        let key = (self.kd_depth, self.kd_tree, focus);
        if key == self.kd_key {
            return;
        }
        self.kd_key = key;
        self.kd_planes_per_level.clear();
        if self.kd_depth == 0 {
            self.kd = None;
            return;
        }
        let Some(tree) = self.tree() else {
            self.kd = None;
            return;
        };
        let cells = tree.cells(self.kd_depth);
        let mut v = Vec::new();
        let mut per_level = vec![0usize; self.kd_depth as usize];
        box_lines(&mut v, tree.bounds.0, tree.bounds.1, [200, 200, 200, 255]);
        for c in &cells {
            if c.depth < self.kd_depth && c.split.is_some() {
                per_level[c.depth as usize] += 1;
                split_plane(&mut v, c, palette::level(c.depth));
            }
        }
        // The selected node: the deepest drawn cell holding the gather point.
        if let Some(p) = focus
            && let Some(c) = cells.iter().rev().find(|c| {
                c.depth <= self.kd_depth && p.cmpge(c.bounds.0).all() && p.cmple(c.bounds.1).all()
            })
        {
            box_lines(&mut v, c.bounds.0, c.bounds.1, palette::SELECTED);
        }
        while per_level.last() == Some(&0) {
            per_level.pop();
        }
        self.kd_planes_per_level = per_level;
        self.kd = Some(layer("kd", LayerKind::Lines, &v));
    }

    /// The layers to draw now and the frame parameters, for a view of `size` pixels.
    pub fn frame_data(&mut self, size: [u32; 2]) -> (FrameParams, Vec<Layer>) {
        self.update_paths();
        self.update_kd();
        let mut layers = Vec::new();
        let geo = if self.wireframe {
            &self.wire
        } else {
            &self.geometry
        };
        layers.extend(geo.iter().cloned());
        layers.extend(self.fixtures.iter().cloned());
        if self.show_photons
            && let Some(p) = &self.photons
        {
            let mut p = p.clone();
            p.count = p.count.min(self.photons_shown as u32);
            layers.push(p);
        }
        layers.extend(self.paths.iter().cloned());
        layers.extend(self.kd.iter().cloned());
        if self.show_sphere {
            layers.extend(self.sphere_layer.iter().cloned());
        }
        layers.extend(self.step_layer.iter().cloned());
        let aspect = size[0] as f32 / size[1].max(1) as f32;
        let params = FrameParams {
            view_proj: self.view_proj(aspect),
            eye: self.eye(),
            pull: self.scene_size * 0.002,
            photon_mode: match self.photon_color {
                PhotonColor::Power => 0,
                PhotonColor::Map => 1,
                PhotonColor::Bounce => 2,
            },
            cull_back: true,
            background: [24, 24, 28, 255],
        };
        (params, layers)
    }

    /// The view itself: orbit (drag), pan (right or middle drag, or shift + drag), zoom (scroll).
    pub fn show(&mut self, ui: &mut egui::Ui, size: egui::Vec2) {
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        if response.dragged() {
            let d = response.drag_delta();
            let pan = response.dragged_by(egui::PointerButton::Secondary)
                || response.dragged_by(egui::PointerButton::Middle)
                || ui.input(|i| i.modifiers.shift);
            if pan {
                let (right, _) = self.frame();
                let eye_dir = (self.eye() - self.target).normalize();
                let side = eye_dir.cross(self.up).normalize_or(right);
                let upv = side.cross(eye_dir);
                let k = self.distance * 0.0025;
                self.target += side * d.x * k + upv * d.y * k;
            } else {
                self.yaw -= d.x * 0.008;
                self.pitch = (self.pitch + d.y * 0.008).clamp(-1.55, 1.55);
            }
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.distance *= (-scroll * 0.003).exp();
            }
        }
        if response.double_clicked() {
            (self.target, self.yaw, self.pitch, self.distance) = self.home;
        }
        let ppp = ui.ctx().pixels_per_point();
        let size_px = [
            (rect.width() * ppp).round().max(1.0) as u32,
            (rect.height() * ppp).round().max(1.0) as u32,
        ];
        let (params, layers) = self.frame_data(size_px);
        ui.painter()
            .add(eframe::egui_wgpu::Callback::new_paint_callback(
                rect,
                Frame3d {
                    size_px,
                    params,
                    layers,
                },
            ));
    }
}

/// A stride coprime to `n` near `n` × the golden ratio's fraction: stepping by it visits every
/// index once, in an order that spreads any prefix evenly.
fn coprime_stride(n: usize) -> usize {
    if n < 2 {
        return 1;
    }
    let gcd = |mut a: usize, mut b: usize| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let mut s = ((n as f64 * 0.618_033_988_75) as usize).max(1);
    while gcd(s, n) != 1 {
        s += 1;
    }
    s
}

#[cfg(test)]
mod tests;
