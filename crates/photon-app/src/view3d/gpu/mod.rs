//! The 3D view's GPU side: pipelines created once, vertex buffers uploaded only when their
//! layer changes, and a frame drawn offscreen (with its own depth buffer) then copied into egui.
//!
//! egui's render pass has no depth buffer, so the scene is drawn into an offscreen colour +
//! depth target in `prepare` and blitted in `paint`. The same [`Gpu3d::encode`] renders
//! offscreen for the frame-time benchmark and tests.

mod pipelines;
mod splat;

use bytemuck::{Pod, Zeroable};
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use eframe::wgpu;
use glam::{Mat4, Vec3};
use pipelines::{blit_pipeline, layer_pipeline};
use splat::Splat;
use std::collections::HashMap;
use std::sync::Arc;

/// Set when the GPU the 3D view was registered with cannot run the photon splat (no compute
/// shaders: OpenGL on llvmpipe, say), so the view can say why it draws no photons.
pub static NO_PHOTON_SPLAT: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// The offscreen colour format: display-encoded bytes, no sRGB conversion on write.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A mesh vertex: position, normal, colour (sRGB bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct MeshVertex {
    /// World position.
    pub pos: [f32; 3],
    /// Normal (the shading uses its orientation toward the eye).
    pub normal: [f32; 3],
    /// Colour, RGBA bytes.
    pub color: [u8; 4],
}

/// A line or point vertex: position and colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FlatVertex {
    /// World position.
    pub pos: [f32; 3],
    /// Colour, RGBA bytes.
    pub color: [u8; 4],
}

/// A photon: position and its colour in each colour mode (power, map, bounce), so switching
/// modes changes one uniform instead of re-uploading a million points.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct PhotonVertex {
    /// World position.
    pub pos: [f32; 3],
    /// Colours by power, by map, by bounce.
    pub colors: [[u8; 4]; 3],
    /// The stored surface normal (signed bytes, w unused): photons on walls seen from behind
    /// are hidden like the walls.
    pub normal: [i8; 4],
}

/// How a layer is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LayerKind {
    /// Shaded triangles.
    Mesh,
    /// Line segments, hidden behind geometry.
    Lines,
    /// Line segments drawn over everything (the gather sphere: small and always wanted).
    LinesOnTop,
    /// Points drawn over everything.
    PointsOnTop,
    /// Photons (points with three colour modes), hidden behind geometry.
    Photons,
}

/// One layer's vertices. `generation` changes whenever the data does: the GPU copy is only
/// replaced then.
#[derive(Clone)]
pub struct Layer {
    /// A name, unique per view.
    pub name: &'static str,
    /// How it is drawn.
    pub kind: LayerKind,
    /// Bumped on every change.
    pub generation: u64,
    /// The vertices, as bytes.
    pub bytes: Arc<Vec<u8>>,
    /// Vertices to draw (a prefix: the photon slider changes only this).
    pub count: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    mode: [u32; 4],
}

/// Everything one frame needs besides the layers.
#[derive(Clone, Copy, Debug)]
pub struct FrameParams {
    /// World to clip space (wgpu's z in [0, 1]).
    pub view_proj: Mat4,
    /// The eye.
    pub eye: Vec3,
    /// How far points and lines are pulled toward the eye, world units.
    pub pull: f32,
    /// Photon colour mode: 0 power, 1 map, 2 bounce.
    pub photon_mode: u32,
    /// Hide faces seen from behind.
    pub cull_back: bool,
    /// Background, RGBA bytes.
    pub background: [u8; 4],
}

struct Uploaded {
    generation: u64,
    buffer: wgpu::Buffer,
}

struct Target {
    size: [u32; 2],
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    blit_group: wgpu::BindGroup,
    /// Per pixel: the nearest photon's depth key, then its colour (the compute splat).
    nearest: wgpu::Buffer,
    colors: wgpu::Buffer,
    composite_group: Option<wgpu::BindGroup>,
}

impl Target {
    /// A render pass into this target whose colour starts as `color` says: `Clear` for the
    /// first pass of a frame, which also clears the depth and keeps it for the photon splat;
    /// `Load` for a later one, which reads the depth and need not keep it.
    fn pass<'e>(
        &self,
        encoder: &'e mut wgpu::CommandEncoder,
        label: &str,
        color: wgpu::LoadOp<wgpu::Color>,
    ) -> wgpu::RenderPass<'e> {
        let first = matches!(color, wgpu::LoadOp::Clear(_));
        let depth_ops = if first {
            (wgpu::LoadOp::Clear(1.0), wgpu::StoreOp::Store)
        } else {
            (wgpu::LoadOp::Load, wgpu::StoreOp::Discard)
        };
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: color,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: depth_ops.0,
                    store: depth_ops.1,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }
}

/// The GPU resources of the 3D view, kept in egui's callback resources.
pub struct Gpu3d {
    uniforms: wgpu::Buffer,
    uniform_group: wgpu::BindGroup,
    pipelines: HashMap<LayerKind, wgpu::RenderPipeline>,
    blit: wgpu::RenderPipeline,
    blit_layout: wgpu::BindGroupLayout,
    splat: Option<Splat>,
    buffers: HashMap<&'static str, Uploaded>,
    target: Option<Target>,
}

impl Gpu3d {
    /// Creates the pipelines; `output_format` is the format of egui's framebuffer.
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("photon 3d view"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("photon 3d uniforms"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT | wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("photon 3d uniforms"),
            size: std::mem::size_of::<Uniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let uniform_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("photon 3d uniforms"),
            layout: &uniform_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("photon 3d"),
            bind_group_layouts: &[Some(&uniform_layout)],
            immediate_size: 0,
        });
        let pipeline = |kind| layer_pipeline(device, &layout, &module, kind);
        let pipelines = [
            LayerKind::Mesh,
            LayerKind::Lines,
            LayerKind::LinesOnTop,
            LayerKind::PointsOnTop,
        ]
        .into_iter()
        .map(|k| (k, pipeline(k)))
        .collect();
        let (blit, blit_layout) = blit_pipeline(device, &module, output_format);
        // Downlevel devices (old GL) may lack compute shaders or storage buffers: the view then
        // works without photons rather than failing to start.
        let limits = device.limits();
        let splat = (limits.max_compute_workgroups_per_dimension > 0
            && limits.max_storage_buffers_per_shader_stage >= 3)
            .then(|| Splat::new(device, &module, &uniform_layout));
        NO_PHOTON_SPLAT.store(splat.is_none(), std::sync::atomic::Ordering::Relaxed);
        if splat.is_none() {
            eprintln!("photon: this GPU has no compute shaders; the 3D view draws no photons");
        }
        Self {
            uniforms,
            uniform_group,
            pipelines,
            blit,
            blit_layout,
            splat,
            buffers: HashMap::new(),
            target: None,
        }
    }

    /// Registers the 3D view's resources with eframe's (or a test harness's) wgpu renderer.
    pub fn register(render_state: &egui_wgpu::RenderState) {
        let gpu = Gpu3d::new(&render_state.device, render_state.target_format);
        render_state.renderer.write().callback_resources.insert(gpu);
    }

    fn ensure_target(&mut self, device: &wgpu::Device, size: [u32; 2]) {
        let size = [size[0].max(1), size[1].max(1)];
        if self.target.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("photon 3d colour"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let depth = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("photon 3d depth"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let color_view = color.create_view(&Default::default());
        let blit_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("photon 3d blit"),
            layout: &self.blit_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&color_view),
            }],
        });
        let pixels = wgpu::BufferDescriptor {
            label: Some("photon splat pixels"),
            size: size[0] as u64 * size[1] as u64 * 4,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        };
        let nearest = device.create_buffer(&pixels);
        let colors = device.create_buffer(&pixels);
        let composite_group = self.splat.as_ref().map(|splat| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("photon splat composite"),
                layout: &splat.read_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: colors.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: splat.params.as_entire_binding(),
                    },
                ],
            })
        });
        self.target = Some(Target {
            size,
            color,
            color_view,
            depth_view: depth.create_view(&Default::default()),
            blit_group,
            nearest,
            colors,
            composite_group,
        });
    }

    /// Uploads every layer whose vertices changed since its last upload.
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, layers: &[Layer]) {
        for l in layers {
            let fresh = self
                .buffers
                .get(l.name)
                .is_some_and(|b| b.generation == l.generation);
            if !fresh && !l.bytes.is_empty() {
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(l.name),
                    size: l.bytes.len() as u64,
                    // Photons are read by the compute splat, everything else as vertices.
                    usage: wgpu::BufferUsages::VERTEX
                        | wgpu::BufferUsages::STORAGE
                        | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                queue.write_buffer(&buffer, 0, &l.bytes);
                self.buffers.insert(
                    l.name,
                    Uploaded {
                        generation: l.generation,
                        buffer,
                    },
                );
            }
        }
    }

    /// Uploads what changed and records the frame into the offscreen target of `size` pixels.
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        size: [u32; 2],
        params: &FrameParams,
        layers: &[Layer],
    ) {
        self.ensure_target(device, size);
        let u = Uniforms {
            view_proj: params.view_proj.to_cols_array_2d(),
            eye: params.eye.extend(params.pull).to_array(),
            mode: [params.photon_mode, params.cull_back as u32, 0, 0],
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        self.upload(device, queue, layers);
        let target = self.target.as_ref().expect("target was just made");
        let [r, g, b, a] = params.background.map(|c| c as f64 / 255.0);
        let draw = |pass: &mut wgpu::RenderPass<'_>, kinds: &[LayerKind]| {
            pass.set_bind_group(0, &self.uniform_group, &[]);
            for kind in kinds {
                pass.set_pipeline(&self.pipelines[kind]);
                for l in layers.iter().filter(|l| l.kind == *kind && l.count > 0) {
                    if let Some(b) = self.buffers.get(l.name) {
                        pass.set_vertex_buffer(0, b.buffer.slice(..));
                        pass.draw(0..l.count, 0..1);
                    }
                }
            }
        };
        // Pass 1: the surfaces, keeping their depth for the photon splat.
        {
            let clear = wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a });
            let mut pass = target.pass(encoder, "photon 3d surfaces", clear);
            draw(&mut pass, &[LayerKind::Mesh]);
        }
        // The photons: nearest per pixel in front of the surfaces, then its colour.
        let photons = layers
            .iter()
            .filter(|l| l.kind == LayerKind::Photons && l.count > 0)
            .find_map(|l| self.buffers.get(l.name).map(|b| (l.count, &b.buffer)));
        let photons = photons.zip(self.splat.as_ref());
        if let Some(((count, buffer), splat)) = photons {
            splat.dispatch(
                device,
                queue,
                encoder,
                target,
                &self.uniform_group,
                count,
                buffer,
            );
        }
        // Pass 2: the photons over the surfaces, then lines and points.
        let mut pass = target.pass(encoder, "photon 3d overlays", wgpu::LoadOp::Load);
        if let (Some((_, splat)), Some(group)) = (photons, &target.composite_group) {
            pass.set_pipeline(&splat.composite);
            pass.set_bind_group(0, &self.uniform_group, &[]);
            pass.set_bind_group(1, group, &[]);
            pass.draw(0..3, 0..1);
        }
        draw(
            &mut pass,
            &[
                LayerKind::Lines,
                LayerKind::LinesOnTop,
                LayerKind::PointsOnTop,
            ],
        );
    }

    /// Renders one frame offscreen and reads it back (tests and the frame-time benchmark).
    pub fn render_to_image(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: [u32; 2],
        params: &FrameParams,
        layers: &[Layer],
    ) -> Vec<u8> {
        let mut encoder = device.create_command_encoder(&Default::default());
        self.encode(device, queue, &mut encoder, size, params, layers);
        let target = self.target.as_ref().expect("encode made the target");
        let row = (size[0] * 4).div_ceil(256) * 256;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("photon 3d readback"),
            size: row as u64 * size[1] as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            target.color.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(size[1]),
                },
            },
            wgpu::Extent3d {
                width: size[0],
                height: size[1],
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        let slice = readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        let _ = device.poll(wgpu::PollType::wait_indefinitely());
        let data = slice
            .get_mapped_range()
            .expect("the readback buffer is mapped");
        let mut out = Vec::with_capacity((size[0] * size[1] * 4) as usize);
        for y in 0..size[1] as usize {
            let start = y * row as usize;
            out.extend_from_slice(&data[start..start + size[0] as usize * 4]);
        }
        out
    }
}

/// One frame of the 3D view as an egui paint callback.
pub struct Frame3d {
    /// Size of the view in pixels.
    pub size_px: [u32; 2],
    /// Camera and modes.
    pub params: FrameParams,
    /// What to draw.
    pub layers: Vec<Layer>,
}

impl CallbackTrait for Frame3d {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(gpu) = resources.get_mut::<Gpu3d>() {
            gpu.encode(
                device,
                queue,
                encoder,
                self.size_px,
                &self.params,
                &self.layers,
            );
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        if let Some(gpu) = resources.get::<Gpu3d>()
            && let Some(t) = &gpu.target
        {
            pass.set_pipeline(&gpu.blit);
            pass.set_bind_group(0, &t.blit_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}
