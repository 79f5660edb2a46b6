//! Any bytes as a PLY mesh: a mesh or a located error, never a panic, hang or out-of-memory.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match photon_scene::ply::parse_ply(data, "fuzz.ply") {
        Ok(m) => {
            // Every triangle indexes a vertex; every vertex is finite; per-vertex lists match.
            let n = m.positions.len();
            assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < n));
            assert!(m.positions.iter().all(|p| p.is_finite()));
            assert!(m.normals.as_ref().is_none_or(|v| v.len() == n));
            assert!(m.uvs.as_ref().is_none_or(|v| v.len() == n));
        }
        // Text errors name a line and column; binary ones the byte, in the message.
        Err(e) => assert!(e.line >= 1 || e.message.contains("at byte"), "{e}"),
    }
});
