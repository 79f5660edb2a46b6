//! Any bytes as an OBJ mesh: a mesh or a located error, never a panic, hang or out-of-memory.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match photon_scene::obj::parse_obj(text, "fuzz.obj") {
        // Every triangle indexes a vertex; every vertex is finite; per-vertex lists match.
        Ok(m) => assert!(m.is_consistent()),
        Err(e) => assert!(e.line >= 1 && e.col >= 1, "{e}"),
    }
});
