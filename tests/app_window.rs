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
    let mut child = Command::new(env!("CARGO_BIN_EXE_uvlab"))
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
    std::thread::sleep(Duration::from_secs(4));
    let shot = tempfile::Builder::new().suffix(".png").tempfile().unwrap();
    let captured = tool(
        "import",
        &["-window", &window, shot.path().to_str().unwrap()],
    );
    assert!(child.try_wait().unwrap().is_none(), "the app keeps running");
    child.kill().ok();
    child.wait().ok();
    assert!(
        captured.is_some(),
        "ImageMagick's import captures the window"
    );
    let image = image::open(shot.path()).unwrap().to_rgba8();
    // The checkerboard mug: many near-white and near-black pixels in the 3D view.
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
    let area = ((w / 4) * (h / 2)) as usize;
    assert!(
        light > area / 20 && dark > area / 20,
        "the 3D view shows a checkerboard ({light} light, {dark} dark of {area})"
    );
}
