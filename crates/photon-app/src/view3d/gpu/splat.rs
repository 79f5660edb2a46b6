//! The photon splat: compute passes that keep, per pixel, the nearest photon in front of the
//! surfaces and then its colour, and the composite that draws the result.

use super::pipelines::FullScreen;
use super::{COLOR_FORMAT, DEPTH_FORMAT, Target};
use bytemuck::{Pod, Zeroable};
use eframe::wgpu;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct SplatParams {
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) count: u32,
    pub(super) row: u32,
}

/// The photon splat: two compute pipelines and the composite that draws their result.
pub(super) struct Splat {
    pub(super) params: wgpu::Buffer,
    pub(super) layout: wgpu::BindGroupLayout,
    pub(super) read_layout: wgpu::BindGroupLayout,
    pub(super) depth: wgpu::ComputePipeline,
    pub(super) color: wgpu::ComputePipeline,
    pub(super) composite: wgpu::RenderPipeline,
}

fn storage_entry(
    binding: u32,
    read_only: bool,
    vis: wgpu::ShaderStages,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: vis,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

fn uniform_entry(binding: u32, vis: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: vis,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

impl Splat {
    pub(super) fn new(
        device: &wgpu::Device,
        module: &wgpu::ShaderModule,
        uniform_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let cs = wgpu::ShaderStages::COMPUTE;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("photon splat"),
            entries: &[
                storage_entry(0, true, cs),
                storage_entry(1, false, cs),
                storage_entry(2, false, cs),
                wgpu::BindGroupLayoutEntry {
                    binding: 3,
                    visibility: cs,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                uniform_entry(4, cs),
            ],
        });
        let fs = wgpu::ShaderStages::FRAGMENT;
        let read_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("photon splat composite"),
            entries: &[storage_entry(0, true, fs), uniform_entry(1, fs)],
        });
        let compute_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("photon splat"),
            bind_group_layouts: &[Some(uniform_layout), Some(&layout)],
            immediate_size: 0,
        });
        let compute = |entry: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&compute_layout),
                module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let composite_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("photon splat composite"),
            bind_group_layouts: &[Some(uniform_layout), Some(&read_layout)],
            immediate_size: 0,
        });
        let composite = FullScreen {
            label: "photon splat composite",
            fragment: "fs_splat",
            format: COLOR_FORMAT,
            depth: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: Default::default(),
                bias: Default::default(),
            }),
        }
        .pipeline(device, &composite_layout, module);
        Self {
            params: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("photon splat params"),
                size: std::mem::size_of::<SplatParams>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            depth: compute("cs_splat_depth"),
            color: compute("cs_splat_color"),
            layout,
            read_layout,
            composite,
        }
    }

    /// Splats `count` photons (`buffer`) into `target`'s per-pixel buffers: the nearest in
    /// front of the surfaces, then its colour.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn dispatch(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target,
        uniform_group: &wgpu::BindGroup,
        count: u32,
        buffer: &wgpu::Buffer,
    ) {
        encoder.clear_buffer(&target.nearest, 0, None);
        encoder.clear_buffer(&target.colors, 0, None);
        let groups = count.div_ceil(64);
        let gx = groups.min(65_535);
        let gy = groups.div_ceil(gx);
        let sp = SplatParams {
            width: target.size[0],
            height: target.size[1],
            count,
            row: gx * 64,
        };
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&sp));
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("photon splat"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: target.nearest.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: target.colors.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&target.depth_view),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: self.params.as_entire_binding(),
                },
            ],
        });
        for pipeline in [&self.depth, &self.color] {
            let mut cp = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("photon splat"),
                timestamp_writes: None,
            });
            cp.set_pipeline(pipeline);
            cp.set_bind_group(0, uniform_group, &[]);
            cp.set_bind_group(1, &group, &[]);
            cp.dispatch_workgroups(gx, gy, 1);
        }
    }
}
