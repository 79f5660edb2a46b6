//! Any bytes as a scene file: loading must return a scene or a located error, never panic,
//! hang or run out of memory.
#![no_main]

use libfuzzer_sys::fuzz_target;
use photon_core::render::budget::MemoryLimit;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let opts = photon_scene::LoadOptions {
        // A fixed limit: the fuzzer's scenes are judged alike on every machine.
        memory_limit: Some(MemoryLimit::user("1G").unwrap()),
        ..Default::default()
    };
    // Mesh files resolve in the seed folder (the meshes of the corpus live there).
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("seeds/meshes");
    if let Err(e) = photon_scene::load_str_with(text, "fuzz.xml", &base, &opts) {
        // Every error is located inside the text it came from (or is about a file).
        assert!(e.line >= 1 || e.kind == photon_scene::ErrorKind::Io, "{e}");
    }
});
