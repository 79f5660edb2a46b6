//! `photon` with no arguments opens the app window on the default scene: run under Xvfb (a
//! virtual X display) with software rendering, it must start, render and stay up without a
//! panic. `.ci/run` installs Xvfb and Mesa's software Vulkan, so in CI (`CI` set) a missing
//! `xvfb-run` fails the test; elsewhere the test says so and passes (the UI itself is tested
//! headless in crates/photon-app/tests/ui.rs).
#![cfg(feature = "gui")]

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn the_app_opens_on_the_default_scene_under_xvfb() {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        assert!(
            std::env::var_os("CI").is_none(),
            "xvfb-run is not installed, and CI must run the window test (.ci/run installs it)"
        );
        eprintln!("xvfb-run not installed: skipping the window test");
        return;
    }
    let dir = std::env::temp_dir().join(format!("photon-app-window-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let runtime = dir.join("xdg");
    std::fs::create_dir_all(&runtime).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700)).unwrap();
    }
    let log = dir.join("stderr.txt");
    // The window stays up for 20 s; `timeout` ends it (and xvfb-run with it).
    let mut child = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24", "timeout", "20"])
        .arg(env!("CARGO_BIN_EXE_photon"))
        .env("XDG_RUNTIME_DIR", &runtime)
        // A fresh home: no settings saved by an earlier run are restored.
        .env("HOME", &dir)
        .env("XDG_DATA_HOME", dir.join("data"))
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .expect("start xvfb-run");
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            break None;
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    let stderr = std::fs::read_to_string(&log).unwrap_or_default();
    assert!(!stderr.contains("panicked"), "the app panicked:\n{stderr}");
    assert!(
        !stderr.contains("cannot open the app window"),
        "no window:\n{stderr}"
    );
    // `timeout` exits with 124 when it had to stop the app: it was still running after 20 s.
    let code = status.and_then(|s| s.code());
    assert_eq!(
        code,
        Some(124),
        "the app exited early ({code:?}):\n{stderr}"
    );
}
