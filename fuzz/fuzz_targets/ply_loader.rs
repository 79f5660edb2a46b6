//! Any bytes as a PLY mesh: a mesh or a located error, never a panic, hang or out-of-memory.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match photon_scene::ply::parse_ply(data, "fuzz.ply") {
        // Every triangle indexes a vertex; every vertex is finite; per-vertex lists match.
        Ok(m) => assert!(m.is_consistent()),
        // Text errors name a line and column; binary ones the byte, in the message.
        Err(e) => assert!(e.line >= 1 || e.message.contains("at byte"), "{e}"),
    }
});
