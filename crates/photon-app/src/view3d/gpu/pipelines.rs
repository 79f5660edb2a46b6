//! The 3D view's render pipelines: one per kind of layer, and the blit into egui's framebuffer.

use super::{COLOR_FORMAT, DEPTH_FORMAT, FlatVertex, LayerKind, MeshVertex};
use eframe::wgpu;

/// The render pipeline that draws layers of `kind` (not photons: they are splatted by compute).
pub(super) fn layer_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    kind: LayerKind,
) -> wgpu::RenderPipeline {
    let mesh_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Unorm8x4];
    let flat_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Unorm8x4];
    // Meshes carry normals; lines and points only positions and colours.
    let (vs, fs, stride, attrs): (&str, &str, usize, &[wgpu::VertexAttribute]) =
        if kind == LayerKind::Mesh {
            ("vs_mesh", "fs_mesh", size_of::<MeshVertex>(), &mesh_attrs)
        } else {
            ("vs_flat", "fs_flat", size_of::<FlatVertex>(), &flat_attrs)
        };
    let topology = match kind {
        LayerKind::Mesh => wgpu::PrimitiveTopology::TriangleList,
        LayerKind::Lines | LayerKind::LinesOnTop => wgpu::PrimitiveTopology::LineList,
        LayerKind::PointsOnTop => wgpu::PrimitiveTopology::PointList,
        LayerKind::Photons => unreachable!("photons are splatted by compute"),
    };
    // Layers "on top" (the selected path, the gather's photons) ignore the depth buffer.
    let depth_test = matches!(kind, LayerKind::Mesh | LayerKind::Lines);
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("photon 3d layer"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: stride as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: attrs,
            })],
            compilation_options: Default::default(),
        },
        primitive: wgpu::PrimitiveState {
            topology,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(depth_test),
            depth_compare: Some(if depth_test {
                wgpu::CompareFunction::LessEqual
            } else {
                wgpu::CompareFunction::Always
            }),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fs),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
            compilation_options: Default::default(),
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The pipeline that copies the view's colour target into egui's framebuffer of
/// `output_format` (gamma-encoding it when the framebuffer does not), and its bind group layout.
pub(super) fn blit_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    output_format: wgpu::TextureFormat,
) -> (wgpu::RenderPipeline, wgpu::BindGroupLayout) {
    let blit_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("photon 3d blit"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        }],
    });
    let blit_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("photon 3d blit"),
        bind_group_layouts: &[Some(&blit_layout)],
        immediate_size: 0,
    });
    let fs = if output_format.is_srgb() {
        "fs_blit_linear"
    } else {
        "fs_blit_gamma"
    };
    let blit = FullScreen {
        label: "photon 3d blit",
        fragment: fs,
        format: output_format,
        depth: None,
    }
    .pipeline(device, &blit_pipeline_layout, module);
    (blit, blit_layout)
}

/// A pipeline that draws one full-screen triangle (`vs_blit`) with the fragment shader
/// `fragment` into a target of `format`: the blit into egui's framebuffer and the photon
/// splat's composite differ only in these fields.
pub(super) struct FullScreen {
    /// The pipeline's debug label.
    pub(super) label: &'static str,
    /// The fragment shader's entry point.
    pub(super) fragment: &'static str,
    /// The colour target's format.
    pub(super) format: wgpu::TextureFormat,
    /// The depth attachment's state, if the pass has one.
    pub(super) depth: Option<wgpu::DepthStencilState>,
}

impl FullScreen {
    /// The pipeline, with `layout`'s bindings and the shaders of `module`.
    pub(super) fn pipeline(
        self,
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        module: &wgpu::ShaderModule,
    ) -> wgpu::RenderPipeline {
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some("vs_blit"),
                buffers: &[],
                compilation_options: Default::default(),
            },
            primitive: Default::default(),
            depth_stencil: self.depth,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some(self.fragment),
                targets: &[Some(wgpu::ColorTargetState {
                    format: self.format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
                compilation_options: Default::default(),
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}
