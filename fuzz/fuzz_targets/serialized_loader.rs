//! Any bytes as a Mitsuba `.serialized` file, each of its first meshes read: a mesh or an error
//! naming the file, never a panic, hang or out-of-memory.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for index in 0..3 {
        match photon_scene::serialized::parse_serialized(data, "fuzz.serialized", index) {
            Ok(m) => assert!(m.is_consistent()),
            Err(e) => assert_eq!(e.file, "fuzz.serialized"),
        }
    }
});
