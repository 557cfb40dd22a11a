//! `uvlab render`: deterministic bytes, images that show something, clear errors.

mod common;

use common::{shared_mesh, stderr, uvlab};

fn render(args: &[&str], output: &std::path::Path) -> Vec<u8> {
    let mut all = args.to_vec();
    let out = output.to_str().unwrap();
    all.extend(["-o", out]);
    let result = uvlab(&all);
    assert!(
        result.status.success(),
        "render failed: {}",
        stderr(&result)
    );
    std::fs::read(output).unwrap()
}

/// Fraction of pixels in the columns `x0..x1` that are not the background or backdrop greys.
fn coloured_fraction(image: &image::RgbaImage, x0: u32, x1: u32) -> f64 {
    let mut coloured = 0usize;
    for y in 0..image.height() {
        for x in x0..x1 {
            let [r, g, b, _] = image.get_pixel(x, y).0;
            let grey = r.abs_diff(g) < 6 && g.abs_diff(b) < 8 && r < 100;
            if !grey {
                coloured += 1;
            }
        }
    }
    coloured as f64 / ((x1 - x0) * image.height()) as f64
}

#[test]
fn split_heatmap_is_deterministic_and_not_blank() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    let args = [
        "render",
        mesh.to_str().unwrap(),
        "--view",
        "split",
        "--shading",
        "heatmap",
        "--measure",
        "conformal",
        "--size",
        "640x320",
    ];
    let first = render(&args, &dir.path().join("a.png"));
    let second = render(&args, &dir.path().join("b.png"));
    assert!(first == second, "two renders of the same input differ");
    let image = image::load_from_memory(&first).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (640, 320));
    // The camel in 3D covers a good part of the left half; the disk most of the right.
    let left = coloured_fraction(&image, 0, 320);
    let right = coloured_fraction(&image, 320, 640);
    assert!(left > 0.1, "3D half nearly empty: {left}");
    assert!(right > 0.3, "UV half nearly empty: {right}");
}

#[test]
fn every_shading_renders_something_different() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("decimated-knight.obj");
    let mut images = Vec::new();
    for shading in ["checker", "grid", "circles", "heatmap", "charts", "plain"] {
        let path = dir.path().join(format!("{shading}.png"));
        let bytes = render(
            &[
                "render",
                mesh.to_str().unwrap(),
                "--view",
                "3d",
                "--shading",
                shading,
                "--seams",
                "charts",
                "--size",
                "200x200",
            ],
            &path,
        );
        images.push((shading, bytes));
    }
    for i in 0..images.len() {
        for j in i + 1..images.len() {
            assert!(
                images[i].1 != images[j].1,
                "{} and {} render the same",
                images[i].0,
                images[j].0
            );
        }
    }
}

#[test]
fn file_uvs_are_used_without_a_method() {
    let dir = tempfile::tempdir().unwrap();
    let unwrapped = dir.path().join("knight.obj");
    let mesh = shared_mesh("decimated-knight.obj");
    let result = uvlab(&[
        "unwrap",
        mesh.to_str().unwrap(),
        "-o",
        unwrapped.to_str().unwrap(),
        "--seams",
        "auto",
        "--pack",
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    let out = dir.path().join("uv.png");
    let result = uvlab(&[
        "render",
        unwrapped.to_str().unwrap(),
        "--view",
        "uv",
        "--size",
        "128x128",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    // The same file with its UVs mirrored (u → 1 − u) renders another picture: the render
    // shows the file's UVs. Re-unwrapping would draw the same geometry the same way, byte for
    // byte, whatever the file's UVs.
    let text = std::fs::read_to_string(&unwrapped).unwrap();
    let mirrored: String = text
        .lines()
        .map(|line| match line.strip_prefix("vt ") {
            Some(rest) => {
                let uv: Vec<f64> = rest
                    .split_whitespace()
                    .map(|x| x.parse().unwrap())
                    .collect();
                format!("vt {} {}\n", 1.0 - uv[0], uv[1])
            }
            None => format!("{line}\n"),
        })
        .collect();
    let mirrored_obj = dir.path().join("mirrored.obj");
    std::fs::write(&mirrored_obj, mirrored).unwrap();
    let mirrored_png = dir.path().join("mirrored.png");
    let result = uvlab(&[
        "render",
        mirrored_obj.to_str().unwrap(),
        "--view",
        "uv",
        "--size",
        "128x128",
        "-o",
        mirrored_png.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    assert_ne!(
        std::fs::read(&out).unwrap(),
        std::fs::read(&mirrored_png).unwrap(),
        "the render ignores the file's UVs"
    );
}

#[test]
fn bad_size_and_missing_file_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let mesh = shared_mesh("spot.obj");
    let result = uvlab(&[
        "render",
        mesh.to_str().unwrap(),
        "--size",
        "big",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(result.status.code(), Some(2));
    assert!(
        stderr(&result).contains("--size big"),
        "{}",
        stderr(&result)
    );
    let result = uvlab(&["render", "no/such.obj", "-o", out.to_str().unwrap()]);
    assert_eq!(result.status.code(), Some(2));
    assert!(
        stderr(&result).contains("no/such.obj"),
        "{}",
        stderr(&result)
    );
    assert!(!out.exists(), "a failed render leaves no image");
}

/// A mesh too large for one buffer (1.4M faces take 282 MB; wgpu allows 256 MB) is drawn from
/// several, each a whole number of triangles: camelhead drawn from buffers of 300 vertices
/// gives the same pixels as from one buffer, wireframe and all.
#[test]
fn a_mesh_in_many_buffers_draws_the_same_pixels() {
    use uvlab::render::headless::Headless;
    use uvlab::render::scene::{self, FaceMarks, HeatRange};
    use uvlab::render::{GpuMesh, OrbitCamera, Overlays, Shading, Style, View, Viewport};
    use uvlab::unwrap::pipeline::{self, Progress};
    let Ok(headless) = Headless::new() else {
        eprintln!("no graphics adapter: skipped");
        return;
    };
    let mesh = uvlab::fixtures::shared_mesh("camelhead.obj");
    let topology = uvlab::mesh::Topology::build(&mesh);
    let outcome = pipeline::compute(
        &mesh,
        &topology,
        &uvlab::unwrap::Settings::default(),
        &Progress::none(),
    )
    .unwrap();
    let (colors, _) = scene::face_colors(
        &outcome.maps,
        &outcome.layout,
        Shading::Heatmap,
        uvlab::distortion::Measure::ConformalRatio,
        HeatRange::Auto,
    );
    let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
    let vertices = scene::build_vertices(&mesh, &topology, &outcome.layout, &colors, &marks);
    let (min, max) = mesh.bounding_box().unwrap();
    let view = View::Surface(OrbitCamera::framing(min.as_vec3(), max.as_vec3()));
    let viewport = Viewport {
        x: 0,
        y: 0,
        width: 640,
        height: 480,
    };
    let style = Style {
        shading: Shading::Heatmap,
        overlays: Overlays {
            wireframe: true,
            ..Default::default()
        },
        ..Default::default()
    };
    let draw = |gpu_mesh: &GpuMesh| {
        headless
            .render(gpu_mesh, 640, 480, &[(viewport, view)], &style)
            .unwrap()
    };
    let whole = draw(&GpuMesh::new(&headless.device, &vertices));
    let chunked = draw(&GpuMesh::in_chunks_of(&headless.device, &vertices, 300));
    assert!(whole == chunked, "the chunked draw differs");
    let background = whole.get_pixel(0, 0);
    let drawn = whole.pixels().filter(|p| *p != background).count();
    assert!(drawn > 20_000, "only {drawn} pixels drawn");
}

/// The editor draws a large mesh coarse while a view moves, then in parts: the parts add up
/// to exactly the whole drawing, and the coarse stand-in covers the same pixels as the full
/// mesh, with the same pattern, to within a sliver along the outline.
#[test]
fn a_large_mesh_in_parts_is_the_whole_and_its_coarse_stand_in_looks_alike() {
    use uvlab::render::headless::{Headless, read_back};
    use uvlab::render::scene::{self, FaceMarks};
    use uvlab::render::{GpuMesh, OrbitCamera, Shading, Style, Target, View, Viewport, coarse};
    use uvlab::unwrap::pipeline::{self, Progress};
    let Ok(headless) = Headless::new() else {
        eprintln!("no graphics adapter: skipped");
        return;
    };
    let once = uvlab::fixtures::subdivided(&uvlab::fixtures::shared_mesh("camelhead.obj"));
    let mesh = uvlab::fixtures::subdivided(&once);
    assert!(mesh.face_count() > coarse::COARSE_ABOVE_FACES);
    let topology = uvlab::mesh::Topology::build(&mesh);
    let settings = uvlab::unwrap::Settings {
        method: uvlab::unwrap::Method::Tutte,
        ..Default::default()
    };
    let outcome = pipeline::compute(&mesh, &topology, &settings, &Progress::none()).unwrap();
    let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
    let vertices = scene::build_vertices(&mesh, &topology, &outcome.layout, &[], &marks);
    let full = GpuMesh::new(&headless.device, &vertices);
    let coarse_vertices =
        coarse::coarse_vertices(&vertices, &mesh.triangles, &outcome.layout.face_chart);
    let coarse_mesh = GpuMesh::new(&headless.device, &coarse_vertices);
    assert!(coarse_mesh.face_count() < mesh.face_count() as u32 / 3);

    let (min, max) = mesh.bounding_box().unwrap();
    let view = View::Surface(OrbitCamera::framing(min.as_vec3(), max.as_vec3()));
    let (width, height) = (480, 480);
    let viewport = Viewport {
        x: 0,
        y: 0,
        width,
        height,
    };
    let style = Style {
        shading: Shading::Checker,
        pattern_scale: 48.0,
        ..Default::default()
    };
    let whole = headless
        .render(&full, width, height, &[(viewport, view)], &style)
        .unwrap();
    let target = Target::new(&headless.device, width, height);
    let mut encoder = headless.device.create_command_encoder(&Default::default());
    for start in (0..full.face_count()).step_by(100_000) {
        let end = (start + 100_000).min(full.face_count());
        headless.renderer.draw_part(
            &headless.device,
            &mut encoder,
            &target,
            &full,
            start..end,
            start > 0,
            &view,
            &style,
        );
    }
    headless.queue.submit([encoder.finish()]);
    let parts = read_back(&headless.device, &headless.queue, &target.color).unwrap();
    assert!(parts == whole, "the parts differ from the whole");

    let stand_in = headless
        .render(&coarse_mesh, width, height, &[(viewport, view)], &style)
        .unwrap();
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    whole.save(out.join("large-full.png")).unwrap();
    stand_in.save(out.join("large-coarse.png")).unwrap();
    let background = whole.get_pixel(0, 0);
    let (mut covered, mut outline, mut pattern) = (0, 0, 0);
    for (a, b) in whole.pixels().zip(stand_in.pixels()) {
        let (in_a, in_b) = (a != background, b != background);
        covered += in_a as usize;
        if in_a != in_b {
            outline += 1;
        } else if in_a {
            // Light or dark square of the checker, in both.
            let light = |p: &image::Rgba<u8>| p.0[0] as u32 + p.0[1] as u32 + p.0[2] as u32 > 300;
            pattern += (light(a) != light(b)) as usize;
        }
    }
    assert!(covered > 30_000, "only {covered} pixels drawn");
    assert!(
        outline * 100 < covered,
        "{outline} of {covered} pixels differ in outline"
    );
    assert!(
        pattern * 100 < covered * 3,
        "{pattern} of {covered} pixels differ in pattern"
    );
    eprintln!("covered {covered}, outline differs {outline}, pattern differs {pattern}");
}

/// The heatmap's legend is in the PNG, in its bottom-left corner and nowhere else: with
/// `--no-legend` only that corner changes.
#[test]
fn exported_heatmaps_carry_their_legend() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    let base = [
        "render",
        mesh.to_str().unwrap(),
        "--view",
        "split",
        "--shading",
        "heatmap",
        "--measure",
        "dirichlet",
        "--size",
        "800x400",
    ];
    let with = render(&base, &dir.path().join("with.png"));
    let mut bare_args = base.to_vec();
    bare_args.push("--no-legend");
    let without = render(&bare_args, &dir.path().join("without.png"));
    let [with, without] = [with, without].map(|b| image::load_from_memory(&b).unwrap().to_rgba8());
    let (mut inside, mut outside) = (0, 0);
    for (x, y, p) in with.enumerate_pixels() {
        if p != without.get_pixel(x, y) {
            if x < 400 && y > 400 - 130 {
                inside += 1;
            } else {
                outside += 1;
            }
        }
    }
    assert!(
        inside > 5000,
        "the legend panel changes the corner: {inside} pixels"
    );
    assert_eq!(outside, 0, "nothing else changes");
}

/// `--tissot N` draws ellipses over both views, the same bytes each time; a count out of
/// range is refused by name.
#[test]
fn tissot_ellipses_render_over_both_views() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    let base = [
        "render",
        mesh.to_str().unwrap(),
        "--view",
        "split",
        "--size",
        "640x320",
    ];
    let plain = render(&base, &dir.path().join("plain.png"));
    let mut args = base.to_vec();
    args.extend(["--tissot", "120"]);
    let first = render(&args, &dir.path().join("a.png"));
    let second = render(&args, &dir.path().join("b.png"));
    assert!(first == second, "two renders with ellipses differ");
    let [plain, ellipses] = [plain, first].map(|b| image::load_from_memory(&b).unwrap().to_rgba8());
    for (name, x0, x1) in [("3D", 0, 320), ("UV", 320, 640)] {
        let changed = (0..320)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| plain.get_pixel(x, y) != ellipses.get_pixel(x, y))
            .count();
        assert!(
            changed > 3000,
            "{name} view: {changed} pixels under ellipses"
        );
    }
    let mut bad = base.to_vec();
    bad.extend(["--tissot", "0", "-o", "/tmp/never.png"]);
    let refused = uvlab(&bad);
    assert!(!refused.status.success());
    assert!(
        stderr(&refused).contains("--tissot"),
        "{}",
        stderr(&refused)
    );
}

/// `--compare`: a method against itself gives two identical rows (one colour range for both:
/// the same values, the same colours) and a difference heatmap that is white wherever the
/// mesh is; against another method, the same bytes on every run.
#[test]
fn compare_shares_one_range_and_shows_the_difference() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    let base = [
        "render",
        mesh.to_str().unwrap(),
        "--method",
        "lscm",
        "--size",
        "900x600",
    ];
    let mut same = base.to_vec();
    same.extend(["--compare", "lscm"]);
    let image = render(&same, &dir.path().join("same.png"));
    let image = image::load_from_memory(&image).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (900, 600));
    // Below the "A:"/"B:" labels, the rows are the same pixels.
    let differing = (30..300)
        .flat_map(|y| (0..600).map(move |x| (x, y)))
        .filter(|&(x, y)| image.get_pixel(x, y) != image.get_pixel(x, y + 300))
        .count();
    assert_eq!(differing, 0, "A and B rows differ in {differing} pixels");
    // The difference cell (top right, below its label): grey backdrop or white-ish mesh only.
    let tinted = (50..300)
        .flat_map(|y| (600..900).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let [r, g, b, _] = image.get_pixel(x, y).0;
            r.abs_diff(g) > 12 || g.abs_diff(b) > 12
        })
        .count();
    assert_eq!(tinted, 0, "a method against itself differs nowhere");
    let mut other = base.to_vec();
    other.extend(["--compare", "slim", "--measure", "symmetric-dirichlet"]);
    let first = render(&other, &dir.path().join("a.png"));
    let second = render(&other, &dir.path().join("b.png"));
    assert!(first == second, "two comparisons of the same input differ");
}
