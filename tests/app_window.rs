//! The app in a real window: started with no arguments under an X server (Xvfb in CI), it
//! opens a window titled uvlab that shows the default mesh, and keeps running.
//!
//! Needs a display: `.ci/run` starts Xvfb and sets DISPLAY. Without one the test says so and
//! does nothing, except under CI (CI=true), where a missing display is a failure.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn tool(name: &str, args: &[&str]) -> Option<String> {
    let output = Command::new(name).args(args).output().ok()?;
    output
        .status
        .success()
        .then(|| String::from_utf8_lossy(&output.stdout).into_owned())
}

#[test]
fn starts_under_x_and_shows_the_mug() {
    if std::env::var_os("DISPLAY").is_none() {
        assert!(
            std::env::var("CI").is_err(),
            "CI must provide a display (Xvfb) for this test"
        );
        eprintln!("no DISPLAY: skipping the window test (run it under xvfb-run)");
        return;
    }
    // A recovery file of its own, so that nothing left by another run is offered.
    let state = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_uvlab"))
        .env("UVLAB_RECOVERY", state.path().join("recovery.uvlab"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the app starts");
    // Wait for the window, then for the first solve to land on screen.
    let start = Instant::now();
    let mut window = None;
    while start.elapsed() < Duration::from_secs(60) && window.is_none() {
        std::thread::sleep(Duration::from_millis(500));
        assert!(child.try_wait().unwrap().is_none(), "the app exited early");
        window = tool("xdotool", &["search", "--name", "^uvlab$"])
            .and_then(|ids| ids.lines().next().map(str::to_owned));
    }
    let window = window.expect("a window titled uvlab appears within a minute");
    // The first solve and frame may take a while on a loaded machine: look again until the
    // checkerboard shows, for up to a minute.
    let shot = tempfile::Builder::new().suffix(".png").tempfile().unwrap();
    let mut last = (0, 0, 0);
    let start = Instant::now();
    let shows_checker = loop {
        std::thread::sleep(Duration::from_secs(1));
        assert!(child.try_wait().unwrap().is_none(), "the app keeps running");
        if tool(
            "import",
            &["-window", &window, shot.path().to_str().unwrap()],
        )
        .is_some()
            && let Ok(image) = image::open(shot.path())
        {
            last = checker_pixels(&image.to_rgba8());
            let (light, dark, area) = last;
            if light > area / 20 && dark > area / 20 {
                break true;
            }
        }
        if start.elapsed() > Duration::from_secs(60) {
            break false;
        }
    };
    child.kill().ok();
    child.wait().ok();
    let (light, dark, area) = last;
    assert!(
        shows_checker,
        "the 3D view shows a checkerboard ({light} light, {dark} dark of {area})"
    );
}

/// Near-white and checker-dark pixels in the left half of the 3D view's middle.
fn checker_pixels(image: &image::RgbaImage) -> (usize, usize, usize) {
    let (w, h) = image.dimensions();
    let (mut light, mut dark) = (0usize, 0usize);
    for y in h / 4..3 * h / 4 {
        for x in w / 4..w / 2 {
            let [r, g, b, _] = image.get_pixel(x, y).0;
            let sum = r as u32 + g as u32 + b as u32;
            if sum > 3 * 200 {
                light += 1;
            } else if sum < 3 * 90 && sum > 3 * 40 {
                dark += 1;
            }
        }
    }
    (light, dark, ((w / 4) * (h / 2)) as usize)
}
