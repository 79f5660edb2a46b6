// The 3D view's shaders. Colours arrive display-encoded (sRGB bytes) and are written as they
// are into an Rgba8Unorm target; the blit to egui's framebuffer decodes them if that one is sRGB.

struct Uniforms {
    view_proj: mat4x4<f32>,
    // xyz: the eye; w: how far points and lines are pulled toward the eye (world units), so
    // photons lying on a wall are not hidden by the wall itself.
    eye: vec4<f32>,
    // x: photon colour mode (0 power, 1 map, 2 bounce); y: 1 to hide faces seen from behind.
    mode: vec4<u32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct Shaded {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) world: vec3<f32>,
};

@vertex
fn vs_mesh(@location(0) pos: vec3<f32>, @location(1) normal: vec3<f32>, @location(2) color: vec4<f32>) -> Shaded {
    var o: Shaded;
    o.clip = u.view_proj * vec4<f32>(pos, 1.0);
    o.color = color;
    o.normal = normal;
    o.world = pos;
    return o;
}

@fragment
fn fs_mesh(v: Shaded) -> @location(0) vec4<f32> {
    let to_eye = normalize(u.eye.xyz - v.world);
    let n = normalize(v.normal);
    let c = dot(n, to_eye);
    // "Dollhouse" view: a wall seen from behind is skipped, so orbiting outside a closed room
    // still shows its inside.
    if (u.mode.y == 1u && c < 0.0) {
        discard;
    }
    let shade = 0.3 + 0.7 * abs(c);
    return vec4<f32>(v.color.rgb * shade, 1.0);
}

struct Flat {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

fn pulled(pos: vec3<f32>) -> vec4<f32> {
    let d = u.eye.xyz - pos;
    let len = max(length(d), 1e-6);
    let p = pos + d * min(u.eye.w / len, 0.5);
    return u.view_proj * vec4<f32>(p, 1.0);
}

@vertex
fn vs_flat(@location(0) pos: vec3<f32>, @location(1) color: vec4<f32>) -> Flat {
    var o: Flat;
    o.clip = pulled(pos);
    o.color = color;
    return o;
}

@fragment
fn fs_flat(v: Flat) -> @location(0) vec4<f32> {
    return v.color;
}

// Photons are splatted by a compute shader rather than drawn as points: a software rasteriser
// (lavapipe) sets up every point primitive on its own, ~200 ns each, while the compute pass runs
// all photons in SIMD lanes. Pass 1 keeps the nearest photon depth per pixel (atomicMax on an
// inverted key), pass 2 writes the colour of the photon that won, the composite draws them.

struct Splat {
    width: u32,
    height: u32,
    count: u32,
    // Threads per row of the dispatch (workgroups in x × 64).
    row: u32,
};

@group(1) @binding(0) var<storage, read> photons: array<u32>;
@group(1) @binding(1) var<storage, read_write> nearest: array<atomic<u32>>;
@group(1) @binding(2) var<storage, read_write> colors: array<u32>;
@group(1) @binding(3) var scene_depth: texture_depth_2d;
@group(1) @binding(4) var<uniform> sp: Splat;

// Pixel index and depth key of photon `i`, or key 0 if it is culled, off screen or hidden
// behind geometry. A photon record is 7 words: position, three colours, normal.
fn splat_target(i: u32) -> vec2<u32> {
    let b = i * 7u;
    let pos = vec3<f32>(bitcast<f32>(photons[b]), bitcast<f32>(photons[b + 1u]), bitcast<f32>(photons[b + 2u]));
    let normal = unpack4x8snorm(photons[b + 6u]).xyz;
    if (u.mode.y == 1u && dot(normal, u.eye.xyz - pos) < 0.0) {
        return vec2<u32>(0u, 0u);
    }
    let c = pulled(pos);
    if (c.w <= 0.0) {
        return vec2<u32>(0u, 0u);
    }
    let ndc = c.xyz / c.w;
    if (abs(ndc.x) >= 1.0 || abs(ndc.y) >= 1.0 || ndc.z < 0.0 || ndc.z > 1.0) {
        return vec2<u32>(0u, 0u);
    }
    let px = min(u32((ndc.x * 0.5 + 0.5) * f32(sp.width)), sp.width - 1u);
    let py = min(u32((0.5 - ndc.y * 0.5) * f32(sp.height)), sp.height - 1u);
    if (ndc.z > textureLoad(scene_depth, vec2<i32>(i32(px), i32(py)), 0)) {
        return vec2<u32>(0u, 0u);
    }
    // Depths in [0, 1] have increasing bit patterns; inverted so that 0 means "empty".
    return vec2<u32>(py * sp.width + px, 0xffffffffu - bitcast<u32>(ndc.z));
}

// The photon a thread splats (the dispatch is a grid of rows) and splat_target's answer for
// it; key 0 past the last photon too.
fn thread_target(id: vec3<u32>) -> vec3<u32> {
    let i = id.y * sp.row + id.x;
    if (i >= sp.count) {
        return vec3<u32>(0u, 0u, 0u);
    }
    return vec3<u32>(splat_target(i), i);
}

// Pass 1: the nearest depth key per pixel.
@compute @workgroup_size(64)
fn cs_splat_depth(@builtin(global_invocation_id) id: vec3<u32>) {
    let t = thread_target(id);
    if (t.y != 0u) {
        atomicMax(&nearest[t.x], t.y);
    }
}

// Pass 2: the colour of the photon that won its pixel (in the colouring the mode picks).
@compute @workgroup_size(64)
fn cs_splat_color(@builtin(global_invocation_id) id: vec3<u32>) {
    let t = thread_target(id);
    if (t.y != 0u && atomicLoad(&nearest[t.x]) == t.y) {
        colors[t.x] = photons[t.z * 7u + 3u + min(u.mode.x, 2u)];
    }
}

@group(1) @binding(0) var<storage, read> splatted: array<u32>;
@group(1) @binding(1) var<uniform> sp_read: Splat;

// Blit: one triangle covering the viewport, sampling the offscreen image.
@group(0) @binding(0) var blit_tex: texture_2d<f32>;

struct Blit {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_blit(@builtin(vertex_index) i: u32) -> Blit {
    let x = f32((i << 1u) & 2u);
    let y = f32(i & 2u);
    var o: Blit;
    o.clip = vec4<f32>(x * 2.0 - 1.0, 1.0 - y * 2.0, 0.0, 1.0);
    o.uv = vec2<f32>(x, y);
    return o;
}

@fragment
fn fs_splat(v: Blit) -> @location(0) vec4<f32> {
    let p = vec2<u32>(v.clip.xy);
    let c = splatted[p.y * sp_read.width + p.x];
    if (c == 0u) {
        discard;
    }
    return unpack4x8unorm(c);
}

fn fetch(uv: vec2<f32>) -> vec4<f32> {
    let size = vec2<f32>(textureDimensions(blit_tex));
    let p = vec2<i32>(clamp(uv * size, vec2<f32>(0.0), size - 1.0));
    return textureLoad(blit_tex, p, 0);
}

@fragment
fn fs_blit_gamma(v: Blit) -> @location(0) vec4<f32> {
    return fetch(v.uv);
}

fn to_linear(c: f32) -> f32 {
    if (c <= 0.04045) {
        return c / 12.92;
    }
    return pow((c + 0.055) / 1.055, 2.4);
}

@fragment
fn fs_blit_linear(v: Blit) -> @location(0) vec4<f32> {
    let c = fetch(v.uv);
    return vec4<f32>(to_linear(c.r), to_linear(c.g), to_linear(c.b), c.a);
}
