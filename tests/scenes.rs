//! Every scene in scenes/ loads and renders with no NaN or infinity in the image.

mod common;
use common::*;

#[test]
fn every_scene_renders_finite() {
    let d = tmp("scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("scenes")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("xml") {
            continue;
        }
        let out = d.join(format!(
            "{}.exr",
            path.file_stem().unwrap().to_str().unwrap()
        ));
        let v = photon_json(&[
            "render",
            s(&path),
            "-o",
            s(&out),
            "--size",
            "48x48",
            "--spp",
            "2",
            "--photons",
            "50000",
            "--caustic-photons",
            "20000",
        ]);
        assert_eq!(v["nan_count"], 0, "{}", path.display());
        let img = photon_core::image::Image::read(&out).unwrap();
        assert_eq!(img.nonfinite_count(), 0);
        assert!(img.mean() > 0.0, "{} is black", path.display());
        n += 1;
    }
    assert!(n >= 4, "expected at least 4 scenes, found {n}");
}
