//! Settings survive a restart: what the app saves it restores, for the same scene only.

use photon_app::persist::Saved;
use photon_app::{PhotonApp, Placement};

#[test]
fn saved_settings_come_back_for_the_same_scene() {
    let mut app = PhotonApp::with_options(None, false, None);
    let s = app.scene_mut().unwrap();
    s.settings.lookup_size = 57;
    s.settings.normal_exclusion = false;
    s.settings.global_photons = 123_456;
    s.spp = 3;
    app.view3d_mut().kd_depth = 4;
    app.view3d_mut().paths_shown = 25;
    app.set_placement(Placement::Below);
    let text = app.saved().to_string();

    let mut restored = PhotonApp::with_options(None, false, Some(Saved::parse(&text)));
    let s = restored.scene_mut().unwrap();
    assert_eq!(s.settings.lookup_size, 57);
    assert!(!s.settings.normal_exclusion);
    assert_eq!(s.settings.global_photons, 123_456);
    assert_eq!(s.spp, 3);
    assert_eq!(restored.view3d().kd_depth, 4);
    assert_eq!(restored.view3d().paths_shown, 25);
    assert_eq!(restored.placement(), Placement::Below);

    // Saved for a scene that is gone: the default scene opens with its own photon settings
    // (they were saved for the other scene); the view settings still apply.
    let gone = text.replace("scene=\n", "scene=nowhere.xml\n");
    let mut fresh = PhotonApp::with_options(None, false, Some(Saved::parse(&gone)));
    assert!(fresh.error().is_some_and(|e| e.contains("nowhere.xml")));
    assert_eq!(fresh.view3d().kd_depth, 4);
    assert_eq!(fresh.scene_mut().unwrap().settings.lookup_size, 120);

    // Garbage is ignored, never fatal.
    let junk = PhotonApp::with_options(
        None,
        false,
        Some(Saved::parse("k=\nlookup_size=abc\nkd_depth=-3\n=\n")),
    );
    assert_eq!(junk.view3d().kd_depth, 0);

    // A saved value outside its setting's range is refused with the range, never clamped: the
    // default stays and the app says what it did not restore.
    let out_of_range = text
        .replace("lookup_size=57", "lookup_size=0")
        .replace("final_gather=0", "final_gather=5000");
    let app = PhotonApp::with_options(None, false, Some(Saved::parse(&out_of_range)));
    let e = app.error().unwrap_or_default();
    assert!(
        e.contains("lookup_size") && e.contains("1 to 10000") && e.contains("0 to 4096"),
        "{e}"
    );
    let mut app = app;
    let s = app.scene_mut().unwrap();
    assert_eq!(s.settings.lookup_size, 120);
    assert_eq!(s.settings.final_gather, 0);
    assert_eq!(s.settings.global_photons, 123_456);
}
