//! The fuzz targets' inputs, run on stable as ordinary tests: every seed and every input that
//! once crashed a target (`fuzz/regressions/`) must load or fail with a located error, never
//! panic. The fuzzing itself runs with `cargo fuzz` (fuzz/README.md).

use photon_core::render::budget::MemoryLimit;
use std::path::{Path, PathBuf};

/// The files in each of `dirs` (under fuzz/), sorted; every folder must exist and hold at
/// least one input, so a lost or emptied folder fails instead of testing nothing.
fn files(dirs: &[&str]) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut v = Vec::new();
    for d in dirs {
        let found: Vec<PathBuf> = std::fs::read_dir(root.join(d))
            .unwrap_or_else(|e| panic!("fuzz/{d}: {e}"))
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .collect();
        assert!(!found.is_empty(), "fuzz/{d} holds no input");
        v.extend(found);
    }
    v.sort();
    v
}

#[test]
fn scene_parser_inputs_load_or_fail_located() {
    let inputs = files(&["seeds/scene_parser", "regressions/scene_parser"]);
    assert!(inputs.len() >= 40, "{} inputs", inputs.len());
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/meshes");
    let opts = photon_scene::LoadOptions {
        memory_limit: Some(MemoryLimit::user("1G").unwrap()),
        ..Default::default()
    };
    for p in inputs {
        let bytes = std::fs::read(&p).unwrap();
        let Ok(text) = std::str::from_utf8(&bytes) else {
            continue;
        };
        let r = std::panic::catch_unwind(|| {
            photon_scene::load_str_with(text, "fuzz.xml", &base, &opts).map(|_| ())
        });
        match r {
            Err(_) => panic!("{} panics the scene parser", p.display()),
            Ok(Err(e)) => assert!(e.line >= 1 || e.kind == photon_scene::ErrorKind::Io, "{e}"),
            Ok(Ok(())) => {}
        }
    }
}

#[test]
fn obj_loader_inputs_load_or_fail_located() {
    for p in files(&["seeds/obj_loader"]) {
        let bytes = std::fs::read(&p).unwrap();
        let Ok(text) = std::str::from_utf8(&bytes) else {
            continue;
        };
        let r =
            std::panic::catch_unwind(|| photon_scene::obj::parse_obj(text, "fuzz.obj").map(|_| ()));
        match r {
            Err(_) => panic!("{} panics the OBJ loader", p.display()),
            Ok(Err(e)) => assert!(e.line >= 1 && e.col >= 1, "{e}"),
            Ok(Ok(())) => {}
        }
    }
}

#[test]
fn ply_loader_inputs_load_or_fail_located() {
    for p in files(&["seeds/ply_loader"]) {
        let bytes = std::fs::read(&p).unwrap();
        let r = std::panic::catch_unwind(|| photon_scene::ply::parse_ply(&bytes, "fuzz.ply"));
        match r {
            Err(_) => panic!("{} panics the PLY loader", p.display()),
            Ok(Err(e)) => assert!(e.line >= 1 || e.message.contains("at byte"), "{e}"),
            Ok(Ok(m)) => assert!(m.is_consistent(), "{}", p.display()),
        }
    }
}

#[test]
fn serialized_loader_inputs_load_or_fail_naming_the_file() {
    let mut read = 0;
    for p in files(&["seeds/serialized_loader"]) {
        let bytes = std::fs::read(&p).unwrap();
        for index in 0..3 {
            let r = std::panic::catch_unwind(|| {
                photon_scene::serialized::parse_serialized(&bytes, "fuzz.serialized", index)
            });
            match r {
                Err(_) => panic!("{} panics the serialized loader", p.display()),
                Ok(Err(e)) => assert_eq!(e.file, "fuzz.serialized"),
                Ok(Ok(m)) => {
                    read += 1;
                    assert!(m.is_consistent(), "{}", p.display());
                }
            }
        }
    }
    // The valid seeds' meshes (two files of two) do read.
    assert!(read >= 4, "{read} meshes read");
}

/// Every folder of inputs under fuzz/regressions/ is one a test above runs: a crash kept for a
/// target these tests do not read would never be checked.
#[test]
fn every_regression_folder_is_run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/regressions");
    for e in std::fs::read_dir(&root).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(
            ["scene_parser", "ply_loader", "serialized_loader"].contains(&name.as_str()),
            "fuzz/regressions/{name} is run by no test in tests/fuzz_regressions.rs"
        );
    }
}
