use glam::Vec3;

/// Moves a surface point off the surface along `n` (the side the new ray leaves toward) by a few
/// units in the last place of its coordinates (Wächter & Binder, Ray Tracing Gems ch. 6).
///
/// A fixed epsilon fails both for tiny scenes (it jumps through thin objects) and for scenes far
/// from the origin (it is below the spacing of floats there); this scales with the coordinates.
/// Near zero the spacing of floats vanishes but the error of a hit point does not (it comes from
/// the vertices and ray origins, as large as the scene), so there the offset is a fixed fraction
/// of `scene_scale`, the largest coordinate magnitude of the scene: Wächter and Binder's
/// constants are for scenes of size ~1, and a scene 10⁻³ wide needs them 10⁻³ as large.
// ANCHOR: offset
pub fn offset_ray_origin(p: Vec3, n: Vec3, scene_scale: f32) -> Vec3 {
    const ORIGIN: f32 = 1.0 / 32.0;
    const FLOAT_SCALE: f32 = 1.0 / 65536.0;
    const INT_SCALE: f32 = 256.0;
    let (origin, float_scale) = (ORIGIN * scene_scale, FLOAT_SCALE * scene_scale);
    let of = |pc: f32, nc: f32| -> f32 {
        let oi = (INT_SCALE * nc) as i32;
        let bits = pc.to_bits() as i32;
        let moved = f32::from_bits(if pc < 0.0 { bits - oi } else { bits + oi } as u32);
        if pc.abs() < origin {
            pc + float_scale * nc
        } else {
            moved
        }
    };
    Vec3::new(of(p.x, n.x), of(p.y, n.y), of(p.z, n.z))
}
// ANCHOR_END: offset
