//! Seams, cutting to disks, segmentation and packing: topology of the cuts, disks, no flips, no
//! overlaps, margins, determinism, and clear errors for bad seams files.

mod common;

use common::{shared_mesh, stderr, stdout, uvlab};
use glam::{DVec2, DVec3};
use uvlab::distortion::{overlapping_pairs, triangle_maps};
use uvlab::mesh::{Topology, TriMesh};
use uvlab::seams::cut_to_disk::{crease_costs, cut_to_disk};
use uvlab::seams::paths::EdgeGraph;
use uvlab::unwrap::pipeline::{self, Progress};
use uvlab::unwrap::{self, Method, SeamChoice, Settings};

const MESHES: [&str; 6] = [
    "decimated-knight.obj",
    "halftunnel.obj",
    "spot.obj",
    "fertility.obj",
    "camelhead.obj",
    "armadillo.obj",
];

fn load(name: &str) -> TriMesh {
    uvlab::io::load(&shared_mesh(name)).unwrap().mesh
}

#[test]
fn every_shared_mesh_cuts_into_disks_and_tutte_never_flips() {
    for name in MESHES {
        let mesh = load(name);
        let topology = Topology::build(&mesh);
        let settings = Settings {
            method: Method::Tutte,
            seams: SeamChoice::Auto,
            pack: None,
            ..Default::default()
        };
        let result = pipeline::compute(&mesh, &topology, &settings, &Progress::none()).unwrap();
        for chart in &result.chart_set.as_ref().unwrap().charts {
            let component = &chart.topology.components[0];
            assert_eq!(chart.topology.components.len(), 1, "{name}");
            assert_eq!(
                (component.euler_characteristic, component.boundary_loops),
                (1, 1),
                "{name}"
            );
        }
        let maps = triangle_maps(&mesh, &result.layout);
        assert_eq!(
            maps.iter().filter(|t| t.flipped || t.degenerate).count(),
            0,
            "{name}"
        );
    }
}

/// The seam edges as a graph: (vertices, edges, connected components).
fn cut_graph(topology: &Topology, edges: &[u32]) -> (usize, usize, usize) {
    let (vertices, components) = common::edge_graph(topology, edges);
    (vertices.len(), edges.len(), components)
}

#[test]
fn closed_genus_zero_cuts_are_trees_and_genus_g_cuts_have_2g_loops() {
    for (name, genus) in [
        ("decimated-knight.obj", 0),
        ("spot.obj", 0),
        ("armadillo.obj", 0),
        ("fertility.obj", 4),
    ] {
        let mesh = load(name);
        let topology = Topology::build(&mesh);
        let graph = EdgeGraph::new(&mesh, &topology);
        let costs = crease_costs(&mesh, &topology, &graph);
        let cut = cut_to_disk(&mesh, &topology, &graph, &costs, 0);
        let (v, e, c) = cut_graph(&topology, &cut);
        assert_eq!(c, 1, "{name}: the cut graph is connected");
        // Independent cycles of a graph: E − V + C.
        assert_eq!(e + c - v, 2 * genus, "{name}: {e} edges, {v} vertices");
    }
}

#[test]
fn holes_are_joined_to_one_boundary() {
    let mesh = load("halftunnel.obj");
    let topology = Topology::build(&mesh);
    let graph = EdgeGraph::new(&mesh, &topology);
    let costs = crease_costs(&mesh, &topology, &graph);
    let cut = cut_to_disk(&mesh, &topology, &graph, &costs, 0);
    // Three loops, genus 0: two paths join them, and the cut is a forest of two trees or one.
    let (v, e, c) = cut_graph(&topology, &cut);
    assert_eq!(e + c, v, "no cycle in the joining paths");
    let chart_set =
        unwrap::charts::cut_into_charts(&mesh, &topology, &SeamChoice::Auto, &[]).unwrap();
    assert_eq!(chart_set.charts.len(), 1);
    assert!(chart_set.charts[0].topology.components[0].is_disk());
}

fn unwrap_cli(mesh: &str, out: &std::path::Path, extra: &[&str]) -> serde_json::Value {
    let report = out.with_extension("json");
    let mut args = vec![
        "unwrap",
        mesh,
        "-o",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let run = uvlab(&args);
    assert!(run.status.success(), "{mesh} {extra:?}: {}", stderr(&run));
    serde_json::from_slice(&std::fs::read(report).unwrap()).unwrap()
}

#[test]
fn packed_layouts_have_no_overlaps_stay_in_the_square_and_keep_the_margin() {
    let dir = tempfile::tempdir().unwrap();
    for (name, seams, method) in [
        ("decimated-knight.obj", "charts", "lscm"),
        ("spot.obj", "charts", "lscm"),
        ("halftunnel.obj", "auto", "tutte"),
    ] {
        let out = dir.path().join(format!("{name}-{seams}.obj"));
        let mesh_path = shared_mesh(name);
        let report = unwrap_cli(
            mesh_path.to_str().unwrap(),
            &out,
            &[
                "--seams",
                seams,
                "--method",
                method,
                "--pack",
                "--margin",
                "4",
                "--texture-size",
                "512",
            ],
        );
        assert!(
            report["packing"]["utilization"].as_f64().unwrap() > 0.3,
            "{name}: {}",
            report["packing"]
        );
        let stats: serde_json::Value =
            serde_json::from_str(&stdout(&uvlab(&["stats", out.to_str().unwrap(), "--json"])))
                .unwrap();
        assert_eq!(stats["overlapping_pairs"], 0, "{name}");
        assert_eq!(stats["flipped_triangles"], 0, "{name}");
        assert_eq!(stats["inside_unit_square"], true, "{name}");

        // Margin: triangles of different charts are at least 4 texels of 512 apart.
        let surface = uvlab::io::load(&out).unwrap();
        let topology = Topology::build(&surface.mesh);
        let layout = uvlab::mesh::UvLayout::from_corner_uvs(
            &surface.mesh,
            &topology,
            surface.corner_uvs.unwrap(),
        );
        let margin = 4.0 / 512.0;
        let triangles: Vec<[DVec2; 3]> = layout
            .corner_uvs
            .chunks(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        let mut closest = f64::INFINITY;
        for a in 0..triangles.len() {
            for b in a + 1..triangles.len() {
                if layout.face_chart[a] != layout.face_chart[b] {
                    closest = closest.min(triangle_distance(triangles[a], triangles[b], margin));
                }
            }
        }
        assert!(
            closest >= margin * (1.0 - 1e-9),
            "{name}: charts {closest} apart, margin {margin}"
        );
        let edge_gap = layout
            .corner_uvs
            .iter()
            .map(|p| p.x.min(p.y).min(1.0 - p.x).min(1.0 - p.y))
            .fold(f64::INFINITY, f64::min);
        assert!(
            edge_gap >= 0.5 * margin * (1.0 - 1e-9),
            "{name}: {edge_gap} from the square's edge"
        );
    }
}

/// Distance between two disjoint triangles (the smallest vertex–edge distance), or `cap` when
/// their boxes are farther apart than `cap` already.
fn triangle_distance(a: [DVec2; 3], b: [DVec2; 3], cap: f64) -> f64 {
    let lo = |t: &[DVec2; 3]| t[0].min(t[1]).min(t[2]);
    let hi = |t: &[DVec2; 3]| t[0].max(t[1]).max(t[2]);
    let gap = (lo(&a) - hi(&b)).max(lo(&b) - hi(&a)).max(DVec2::ZERO);
    if gap.length() >= cap {
        return cap;
    }
    let point_segment = |p: DVec2, s: DVec2, t: DVec2| {
        let d = t - s;
        let h = ((p - s).dot(d) / d.length_squared().max(1e-300)).clamp(0.0, 1.0);
        (p - (s + d * h)).length()
    };
    let mut best = f64::INFINITY;
    for (x, y) in [(&a, &b), (&b, &a)] {
        for &p in x {
            for k in 0..3 {
                best = best.min(point_segment(p, y[k], y[(k + 1) % 3]));
            }
        }
    }
    best
}

#[test]
fn the_same_input_gives_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("fertility.obj");
    for seams in ["auto", "charts"] {
        let first = dir.path().join(format!("{seams}-1.obj"));
        let second = dir.path().join(format!("{seams}-2.obj"));
        unwrap_cli(
            mesh.to_str().unwrap(),
            &first,
            &["--seams", seams, "--pack"],
        );
        unwrap_cli(
            mesh.to_str().unwrap(),
            &second,
            &["--seams", seams, "--pack"],
        );
        assert_eq!(
            std::fs::read(&first).unwrap(),
            std::fs::read(&second).unwrap(),
            "--seams {seams}"
        );
    }
}

#[test]
fn segmentation_gives_low_distortion_without_overlaps() {
    let mesh = load("spot.obj");
    let topology = Topology::build(&mesh);
    let settings = Settings {
        seams: SeamChoice::Charts(unwrap::Segmentation::default()),
        pack: None,
        ..Default::default()
    };
    let result = pipeline::compute(&mesh, &topology, &settings, &Progress::none()).unwrap();
    assert!(result.layout.chart_count > 1);
    assert!(overlapping_pairs(&mesh, &result.layout).is_empty());
    let report = uvlab::distortion::report(&mesh, &result.layout, Default::default(), false);
    let symmetric_dirichlet = report
        .measure(uvlab::distortion::Measure::SymmetricDirichlet)
        .mean;
    assert!(symmetric_dirichlet < 1.05, "{symmetric_dirichlet}");
    assert_eq!(report.flipped_triangles, 0);
}

#[test]
fn sharp_edges_of_a_cube_make_six_square_charts() {
    let dir = tempfile::tempdir().unwrap();
    let cube = dir.path().join("cube.obj");
    std::fs::write(
        &cube,
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
         f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n",
    )
    .unwrap();
    let out = dir.path().join("cube-out.obj");
    let report = unwrap_cli(
        cube.to_str().unwrap(),
        &out,
        &["--seams", "sharp", "--angle", "60", "--pack"],
    );
    assert_eq!(report["chart_count"], 6);
    // Each square chart is undistorted.
    let ratio = report["distortion"]["measures"]["conformal-ratio"]["max"]
        .as_f64()
        .unwrap();
    assert!((ratio - 1.0).abs() < 1e-6, "{ratio}");
}

#[test]
fn seams_files_are_applied_and_bad_ones_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    let topology = Topology::build(&load("camelhead.obj"));
    // An interior edge leaving the boundary: cutting it opens a slit (a lone interior edge
    // would cut nothing, since neither end's fan is split).
    let boundary = &topology.boundary_loops[0];
    let (a, b) = topology
        .edges
        .iter()
        .enumerate()
        .map(|(e, &[a, b])| (e as u32, a, b))
        .find(|&(e, a, b)| {
            topology.edge_faces(e).len() == 2 && boundary.contains(&a) != boundary.contains(&b)
        })
        .map(|(_, a, b)| (a, b))
        .unwrap();
    let good = dir.path().join("good.txt");
    std::fs::write(&good, format!("# one edge\n{a} {b}\n")).unwrap();
    let out = dir.path().join("out.obj");
    let report = unwrap_cli(
        mesh.to_str().unwrap(),
        &out,
        &["--seams", good.to_str().unwrap()],
    );
    assert_eq!(report["seams"]["edges"], 1);
    for (text, expected) in [
        ("0 99999\n", "line 1: vertex 99999 does not exist"),
        ("0 5000\n", "are not joined by an edge"),
        ("0\n", "expected `VA VB`"),
        ("x 1\n", "'x' is not a vertex index"),
    ] {
        let bad = dir.path().join("bad.txt");
        std::fs::write(&bad, text).unwrap();
        let run = uvlab(&[
            "unwrap",
            mesh.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--seams",
            bad.to_str().unwrap(),
        ]);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{text}: {err}");
        assert!(
            err.contains("bad.txt") && err.contains(expected),
            "{text}: {err}"
        );
    }
    let before = std::fs::read(&out).ok();
    let run = uvlab(&[
        "unwrap",
        mesh.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--seams",
        "keep",
    ]);
    assert!(stderr(&run).contains("needs UVs"), "{}", stderr(&run));
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    assert_eq!(
        std::fs::read(&out).ok(),
        before,
        "a refused run leaves the output as it was"
    );
}

#[test]
fn existing_uv_seams_are_kept() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first.obj");
    let spot = shared_mesh("spot.obj");
    let report = unwrap_cli(spot.to_str().unwrap(), &first, &["--seams", "charts"]);
    let again = dir.path().join("again.obj");
    let kept = unwrap_cli(first.to_str().unwrap(), &again, &["--seams", "keep"]);
    assert_eq!(kept["chart_count"], report["chart_count"]);
    assert_eq!(kept["seams"]["edges"], report["seams"]["edges"]);
}

#[test]
fn non_manifold_and_duplicate_faces_unwrap_with_warnings() {
    let dir = tempfile::tempdir().unwrap();
    // A fan of three quads on one edge (non-manifold), one face given twice, and a bow-tie.
    let mut obj =
        String::from("v 0 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 1 0\nv 0 0 1\nv 0 1 1\n");
    obj += "f 1 3 4 2\nf 2 6 5 1\nf 1 2 8 7\nf 1 3 4\n";
    obj += "v 2 2 0\nv 3 2 0\nv 2 3 0\nv 1 2 0\nv 2 1 0\nf 4 13 9\nf 9 10 11\n";
    let path = dir.path().join("messy.obj");
    std::fs::write(&path, obj).unwrap();
    let out = dir.path().join("messy-out.obj");
    let run = uvlab(&[
        "unwrap",
        path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--seams",
        "auto",
        "--method",
        "tutte",
        "--pack",
    ]);
    let err = stderr(&run);
    assert!(run.status.success(), "{err}");
    assert!(err.contains("duplicate faces"), "{err}");
    assert!(err.contains("non-manifold edges were split"), "{err}");
    assert!(!err.contains("panicked"));
    let stats: serde_json::Value =
        serde_json::from_str(&stdout(&uvlab(&["stats", out.to_str().unwrap(), "--json"]))).unwrap();
    assert_eq!(stats["flipped_triangles"], 0);
    assert_eq!(stats["overlapping_pairs"], 0);
    let _ = DVec3::ZERO;
}

#[test]
fn the_overlap_search_finds_what_testing_every_pair_finds() {
    // Layouts with and without overlaps and flips: free and fixed boundaries on one cut,
    // and charts packed into the square (charts close together, many boundary edges).
    let mut found = 0;
    for name in MESHES {
        let mesh = load(name);
        let topology = Topology::build(&mesh);
        for (method, seams, pack) in [
            (Method::Lscm, SeamChoice::Auto, None),
            (Method::Harmonic, SeamChoice::Auto, None),
            (
                Method::Lscm,
                SeamChoice::Charts(unwrap::Segmentation::default()),
                Some(Default::default()),
            ),
        ] {
            let settings = Settings {
                method,
                seams,
                pack,
                ..Default::default()
            };
            let Ok(result) = pipeline::compute(&mesh, &topology, &settings, &Progress::none())
            else {
                continue;
            };
            let pairs = overlapping_pairs(&mesh, &result.layout);
            let every = uvlab::distortion::overlapping_pairs_testing_all(&mesh, &result.layout);
            assert_eq!(pairs, every, "{name} {method:?}");
            eprintln!("{name} {method:?}: {} pairs", pairs.len());
            found += pairs.len();
        }
    }
    assert!(
        found > 0,
        "no layout overlapped: the search was not put to the test"
    );
}

/// Distortion splits stop after `max_rounds`, but a chart that overlaps itself is split until
/// it does not. A low ramp winding twice round an axis is one chart by its normals, and
/// flattens to a spiral that lies over itself; with no distortion rounds at all (the limit a
/// noisy scan reaches after its 16), it must still come out without an overlap, merged back
/// as far as the budget allows, and the note must say how many rounds that took.
#[test]
fn charts_that_overlap_themselves_are_split_after_the_rounds_run_out() {
    let mesh = uvlab::fixtures::helicoid_strip(40, 2.0, 0.05);
    let topology = Topology::build(&mesh);
    let whole = Settings {
        seams: SeamChoice::None,
        pack: None,
        ..Default::default()
    };
    let one_chart = pipeline::compute(&mesh, &topology, &whole, &Progress::none()).unwrap();
    assert!(
        !overlapping_pairs(&mesh, &one_chart.layout).is_empty(),
        "the premise: the ramp in one chart overlaps itself"
    );
    let settings = Settings {
        seams: SeamChoice::Charts(unwrap::Segmentation {
            max_rounds: 0,
            ..Default::default()
        }),
        pack: None,
        ..Default::default()
    };
    let result = pipeline::compute(&mesh, &topology, &settings, &Progress::none()).unwrap();
    assert!(result.layout.chart_count > 1);
    assert!(overlapping_pairs(&mesh, &result.layout).is_empty());
    assert_eq!(result.report.flipped_triangles, 0);
    let note = result
        .notes
        .iter()
        .find(|n| n.starts_with("segmentation:"))
        .expect("a segmentation note");
    assert!(!note.contains("still flip or overlap"), "{note}");
    let rounds: usize = note
        .split(" rounds")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{note}"));
    assert!(rounds >= 1, "{note}");
}

/// A flat U is one chart by its normals, and flattens without distortion, but fills only 0.62
/// of its convex hull. In charts mode with packing it is cut for packing into pieces that fill
/// their hulls; the cuts stay within the seam budget (15 % of the U's outline), add no
/// distortion, flip nothing and overlap nothing, and the note says so. Without packing, or
/// with `min_hull_fill` 0, the U stays whole. (Packed alone, a U fills its bounding square
/// about as well as its pieces do: what the cuts gain shows among other charts, below.)
#[test]
fn charts_that_fill_their_hulls_poorly_are_cut_for_packing() {
    let mesh = uvlab::fixtures::flat_region(24, |x, y| !(0.25..=0.75).contains(&x) || y < 0.25);
    let topology = Topology::build(&mesh);
    let run = |min_hull_fill: f64, packed: bool| {
        let settings = with_hull_fill(min_hull_fill, packed);
        pipeline::compute(&mesh, &topology, &settings, &Progress::none()).unwrap()
    };
    assert_eq!(run(0.0, true).layout.chart_count, 1);
    assert_eq!(run(0.75, false).layout.chart_count, 1);
    let cut = run(0.75, true);
    assert!(cut.layout.chart_count >= 2, "{:?}", cut.notes);
    // The U's outline: 2 × (1 + 1) + 2 × 3/4 on the inside, less the hollow's top (1/2).
    let outline = 4.0 + 1.5 - 0.5;
    assert!(cut.seam_length > 0.0 && cut.seam_length <= 0.15 * outline + 1e-9);
    assert_eq!(cut.report.flipped_triangles, 0);
    assert!(cut.overlapping_pairs.is_empty());
    let worst = cut
        .maps
        .iter()
        .map(|m| uvlab::distortion::Measure::SymmetricDirichlet.evaluate(m, Default::default()))
        .fold(0.0, f64::max);
    assert!(
        worst < 1.0 + 1e-6,
        "flat pieces flatten without distortion: {worst}"
    );
    let note = cut
        .notes
        .iter()
        .find(|n| n.starts_with("segmentation:"))
        .unwrap();
    assert!(note.contains("cut for packing"), "{note}");
}

/// Charts mode with packing under `min_hull_fill` (0: no cuts for packing).
fn with_hull_fill(min_hull_fill: f64, packed: bool) -> Settings {
    Settings {
        seams: SeamChoice::Charts(unwrap::Segmentation {
            min_hull_fill,
            ..Default::default()
        }),
        pack: packed.then(Default::default),
        ..Default::default()
    }
}

/// On two shared meshes whose charts are concave (fertility's arms and rings, the knight's
/// many small charts), the cuts for packing raise the packer's utilization by 0.04 or more
/// (measured 0.505 → 0.613 and 0.630 → 0.702 by uveval), for at most 15 % more seam, with
/// every UV in the square, no flip, no overlap, and the layout's mean symmetric Dirichlet
/// within issue 11's 1.05 and not above the uncut layout's (the halves are solved anew; it
/// measured lower: 1.033 → 1.026 and 1.039 → 1.029).
#[test]
fn cuts_for_packing_use_more_of_the_square_on_concave_charts() {
    for name in ["fertility.obj", "decimated-knight.obj"] {
        let mesh = load(name);
        let topology = Topology::build(&mesh);
        let run = |min_hull_fill: f64| {
            let settings = with_hull_fill(min_hull_fill, true);
            pipeline::compute(&mesh, &topology, &settings, &Progress::none()).unwrap()
        };
        let (whole, cut) = (run(0.0), run(0.75));
        let utilization = |o: &pipeline::Outcome| o.packing.unwrap().utilization;
        assert!(
            utilization(&cut) >= utilization(&whole) + 0.04,
            "{name}: {} against {}",
            utilization(&cut),
            utilization(&whole)
        );
        assert!(cut.layout.chart_count > whole.layout.chart_count);
        assert!(cut.seam_length <= 1.15 * whole.seam_length, "{name}");
        assert_eq!(cut.report.flipped_triangles, 0, "{name}");
        assert!(cut.overlapping_pairs.is_empty(), "{name}");
        assert!(
            cut.layout
                .corner_uvs
                .iter()
                .all(|uv| uv.cmpge(DVec2::ZERO).all() && uv.cmple(DVec2::ONE).all())
        );
        let mean = |o: &pipeline::Outcome| {
            o.report
                .measure(uvlab::distortion::Measure::SymmetricDirichlet)
                .mean
        };
        assert!(
            mean(&cut) <= 1.05 && mean(&cut) <= mean(&whole) + 0.002,
            "{name}: {} against {}",
            mean(&cut),
            mean(&whole)
        );
    }
}
