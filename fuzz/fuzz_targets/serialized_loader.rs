//! Any bytes as a Mitsuba `.serialized` file, each of its first meshes read: a mesh or an error
//! naming the file, never a panic, hang or out-of-memory.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for index in 0..3 {
        match photon_scene::serialized::parse_serialized(data, "fuzz.serialized", index) {
            Ok(m) => {
                let n = m.positions.len();
                assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < n));
                assert!(m.positions.iter().all(|p| p.is_finite()));
                assert!(m.normals.as_ref().is_none_or(|v| v.len() == n));
                assert!(m.uvs.as_ref().is_none_or(|v| v.len() == n));
            }
            Err(e) => assert_eq!(e.file, "fuzz.serialized"),
        }
    }
});
