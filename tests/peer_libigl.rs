//! Agreement with libigl on camelhead with the same pins and boundary: UVs equal to 1e-6
//! relative (to the layout's size), and the CLI's mean conformal ratio within 1% of libigl's.
//! The reference comes from tests/reference/make_libigl_reference.py.

mod common;

use glam::DVec2;
use uvlab::linalg::operators::EdgeWeights;
use uvlab::mesh::Topology;
use uvlab::param;

fn reference() -> serde_json::Value {
    let text = include_str!("reference/camelhead-libigl.json");
    serde_json::from_str(text).unwrap()
}

fn reference_uv(json: &serde_json::Value, key: &str) -> Vec<(usize, DVec2)> {
    let vertices = json["sample_vertices"].as_array().unwrap();
    let uvs = json[key].as_array().unwrap();
    vertices
        .iter()
        .zip(uvs)
        .map(|(v, uv)| {
            (
                v.as_u64().unwrap() as usize,
                DVec2::new(uv[0].as_f64().unwrap(), uv[1].as_f64().unwrap()),
            )
        })
        .collect()
}

fn assert_close(ours: &[DVec2], theirs: &[(usize, DVec2)], what: &str) {
    let lo = ours.iter().fold(DVec2::INFINITY, |m, p| m.min(*p));
    let hi = ours.iter().fold(DVec2::NEG_INFINITY, |m, p| m.max(*p));
    let size = (hi - lo).max_element();
    let worst = theirs
        .iter()
        .map(|&(v, uv)| (ours[v] - uv).length())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-6 * size,
        "{what}: worst difference {worst:e} for a layout of size {size}"
    );
}

#[test]
fn lscm_matches_libigl_with_the_same_pins() {
    let mesh = uvlab::io::load(&common::shared_mesh("camelhead.obj"))
        .unwrap()
        .mesh;
    let topology = Topology::build(&mesh);
    let pins = uvlab::io::pins::parse(
        include_str!("reference/camelhead-lscm-pins.txt"),
        mesh.vertex_count(),
    )
    .unwrap();
    // The whole mesh is the chart: its vertices are the chart's.
    let pins: Vec<param::Pin> = pins
        .iter()
        .map(|p| param::Pin {
            vertex: uvlab::mesh::ChartVertexId(p.vertex.0),
            uv: p.uv,
        })
        .collect();
    let ours = param::lscm(&mesh, &topology, &pins).unwrap();
    assert_close(&ours.uvs, &reference_uv(&reference(), "lscm_uv"), "LSCM");
}

#[test]
fn harmonic_matches_libigl_with_the_same_boundary() {
    let mesh = uvlab::io::load(&common::shared_mesh("camelhead.obj"))
        .unwrap()
        .mesh;
    let topology = Topology::build(&mesh);
    let boundary = uvlab::io::pins::parse(
        include_str!("reference/camelhead-harmonic-boundary.txt"),
        mesh.vertex_count(),
    )
    .unwrap();
    let fixed: Vec<(u32, DVec2)> = boundary.iter().map(|p| (p.vertex.0, p.uv)).collect();
    let ours = param::fixed_boundary(&mesh, &topology, EdgeWeights::Cotan, &fixed).unwrap();
    assert_close(
        &ours.uvs,
        &reference_uv(&reference(), "harmonic_uv"),
        "harmonic",
    );
}

#[test]
fn cli_lscm_mean_conformal_ratio_is_within_one_percent_of_libigl() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("camel.obj");
    let pins = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/reference/camelhead-lscm-pins.txt"
    );
    let mesh = common::shared_mesh("camelhead.obj");
    let run = common::uvlab(&[
        "unwrap",
        mesh.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--method",
        "lscm",
        "--pins",
        pins,
    ]);
    assert!(run.status.success(), "{}", common::stderr(&run));
    let stats = common::uvlab(&["stats", out.to_str().unwrap(), "--json"]);
    let json: serde_json::Value = serde_json::from_str(&common::stdout(&stats)).unwrap();
    let ours = json["measures"]["conformal-ratio"]["mean"]
        .as_f64()
        .unwrap();
    let theirs = reference()["lscm_mean_conformal_ratio"].as_f64().unwrap();
    assert!(
        (ours - theirs).abs() <= 0.01 * theirs,
        "uvlab {ours} vs libigl {theirs}"
    );
    assert_eq!(json["flipped_triangles"], 0);
}
