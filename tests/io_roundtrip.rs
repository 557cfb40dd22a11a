//! OBJ → mesh → OBJ and glTF → mesh → glTF keep topology and UVs; glTF welding turns split
//! vertices back into one vertex with a UV seam; the OBJ triangulation agrees with tobj's.

use glam::{DVec2, DVec3};
use uvlab::io::{self, ExportData};
use uvlab::mesh::{SurfaceWithAttributes, Topology, TriMesh};

/// Two objects: a quad and a pentagon sharing an edge (a UV seam between them), with normals,
/// negative indices and a group.
const POLYGONS: &str = "\
# test
o first
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 2 0.5 0
v 1.5 1.5 0
v 3 3 3
vt 0 0
vt 0.5 0
vt 0.5 0.5
vt 0 0.5
vt 0.6 0
vt 0.6 0.5
vt 1 0.25
vt 0.9 0.8
vn 0 0 1
f 1/1/1 2/2/1 3/3/1 4/4/1
g second
f 2/5/1 5/7/1 -2/8/1 3/6/1
";

fn parse(text: &str) -> SurfaceWithAttributes {
    io::obj_from_bytes(text.as_bytes()).expect("valid OBJ")
}

fn export(surface: &SurfaceWithAttributes) -> ExportData<'_> {
    ExportData {
        mesh: &surface.mesh,
        corner_uvs: surface.corner_uvs.as_deref(),
        face_charts: None,
        corner_normals: surface.corner_normals.as_deref(),
    }
}

#[test]
fn obj_polygons_triangulate_like_tobj() {
    let surface = parse(POLYGONS);
    assert_eq!(surface.mesh.face_count(), 2 + 2);
    // Unreferenced vertex 7 is kept: the file's v lines map one to one.
    assert_eq!(surface.mesh.vertex_count(), 7);
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj_buf(&mut POLYGONS.as_bytes(), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .unwrap();
    let mut theirs: Vec<[[u64; 3]; 3]> = Vec::new();
    for model in &models {
        let m = &model.mesh;
        for tri in m.indices.chunks(3) {
            theirs.push(std::array::from_fn(|k| {
                let i = tri[k] as usize * 3;
                std::array::from_fn(|c| (m.positions[i + c] as f64).to_bits())
            }));
        }
    }
    let ours: Vec<[[u64; 3]; 3]> = (0..surface.mesh.face_count())
        .map(|f| {
            surface
                .mesh
                .triangle_positions(f)
                .map(|p| p.to_array().map(|c| (c as f32 as f64).to_bits()))
        })
        .collect();
    assert_eq!(ours, theirs);
}

#[test]
fn obj_round_trip_keeps_vertices_topology_uvs_and_normals() {
    let surface = parse(POLYGONS);
    let written = io::obj::write(&export(&surface));
    let again = parse(&written);
    assert_eq!(again.mesh, surface.mesh);
    assert_eq!(again.corner_uvs, surface.corner_uvs);
    assert_eq!(again.corner_normals, surface.corner_normals);
    // The seam between the two objects: vertex 1 (0-based) has uv 1 in the quad, uv 4 in the
    // pentagon; written as two vt lines, so 8 vt in all.
    assert_eq!(written.lines().filter(|l| l.starts_with("vt ")).count(), 8);
    // Writing again gives the same bytes.
    assert_eq!(io::obj::write(&export(&again)), written);
}

#[test]
fn obj_export_with_charts_writes_one_vt_per_vertex_per_chart() {
    // Two triangles sharing edge 1-2, in different charts, with equal UVs on the shared edge:
    // without charts they would share vt; with charts they must not.
    let mesh = TriMesh::new(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.0)],
        vec![[0, 1, 2], [1, 3, 2]],
    );
    let uvs = vec![
        DVec2::ZERO,
        DVec2::X,
        DVec2::Y,
        DVec2::X,
        DVec2::ONE,
        DVec2::Y,
    ];
    let charts = [0, 1];
    let data = ExportData {
        mesh: &mesh,
        corner_uvs: Some(&uvs),
        face_charts: Some(&charts),
        corner_normals: None,
    };
    let text = io::obj::write(&data);
    assert_eq!(text.lines().filter(|l| l.starts_with("vt ")).count(), 6);
    let shared = io::obj::write(&ExportData {
        face_charts: None,
        ..data
    });
    assert_eq!(shared.lines().filter(|l| l.starts_with("vt ")).count(), 4);
}

/// Faces as sorted lists of (position, uv) bit patterns, independent of vertex numbering.
fn face_signature(surface: &SurfaceWithAttributes) -> Vec<[([u32; 3], [u32; 2]); 3]> {
    let uvs = surface.corner_uvs.as_ref().unwrap();
    let mut faces: Vec<_> = (0..surface.mesh.face_count())
        .map(|f| {
            let p = surface.mesh.triangle_positions(f);
            let mut corners: [([u32; 3], [u32; 2]); 3] = std::array::from_fn(|k| {
                let uv = uvs[3 * f + k];
                (
                    p[k].to_array().map(|c| (c as f32).to_bits()),
                    // Rounded to 1e-6: UVs pass through f32 and the v flip.
                    [
                        (uv.x * 1e6).round() as i64 as u32,
                        (uv.y * 1e6).round() as i64 as u32,
                    ],
                )
            });
            // Rotate so the smallest corner is first, keeping the winding.
            let first = (0..3).min_by_key(|&k| corners[k]).unwrap();
            corners.rotate_left(first);
            corners
        })
        .collect();
    faces.sort();
    faces
}

#[test]
fn gltf_and_glb_round_trip_weld_splits_back_into_seams() {
    let surface = parse(POLYGONS);
    let dir = tempfile::tempdir().unwrap();
    for name in ["mesh.gltf", "mesh.glb"] {
        let path = dir.path().join(name);
        io::save(&path, &export(&surface)).unwrap();
        let again = io::load(&path).unwrap();
        // 6 referenced vertices; glTF drops the unreferenced one. The seam vertices 1 and 2
        // were split into two glTF vertices each and are welded back into one.
        assert_eq!(again.mesh.vertex_count(), 6, "{name}");
        assert_eq!(again.mesh.face_count(), surface.mesh.face_count());
        assert_eq!(face_signature(&again), face_signature(&surface), "{name}");
        let topology = Topology::build(&again.mesh);
        assert_eq!(topology.components.len(), 1);
        assert!(topology.components[0].is_disk());
        // And once more: glTF → mesh → glTF → mesh gives the same mesh.
        let path2 = dir.path().join(format!("again-{name}"));
        io::save(&path2, &export(&again)).unwrap();
        let third = io::load(&path2).unwrap();
        assert_eq!(third.mesh, again.mesh);
        assert_eq!(third.corner_uvs, again.corner_uvs);
    }
}

#[test]
fn gltf_export_fills_position_bounds_and_flips_v() {
    let surface = parse(POLYGONS);
    let bytes = io::gltf::write_gltf(&export(&surface));
    let json: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
    let position = &json["accessors"][json["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
        .as_u64()
        .unwrap() as usize];
    assert_eq!(position["min"], serde_json::json!([0.0, 0.0, 0.0]));
    assert_eq!(position["max"], serde_json::json!([2.0, 1.5, 0.0]));
    // 6 vertices, two of them split at the seam: 8 glTF vertices.
    assert_eq!(position["count"], 8);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.gltf");
    std::fs::write(&path, &bytes).unwrap();
    let (doc, buffers, _) = gltf::import(&path).unwrap();
    let primitive = doc.meshes().next().unwrap().primitives().next().unwrap();
    let reader = primitive.reader(|b| Some(&buffers[b.index()]));
    let first_uv = reader
        .read_tex_coords(0)
        .unwrap()
        .into_f32()
        .next()
        .unwrap();
    // The first corner is vertex 0 with uvlab uv (0, 0): glTF stores v = 1.
    assert_eq!(first_uv, [0.0, 1.0]);
}

#[test]
fn gltf_node_transforms_apply_and_mirroring_keeps_orientation() {
    let tetrahedron = TriMesh::new(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
    );
    let signed_volume = |m: &TriMesh| -> f64 {
        (0..m.face_count())
            .map(|f| {
                let [a, b, c] = m.triangle_positions(f);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    };
    assert!(signed_volume(&tetrahedron) > 0.0);
    let bytes = io::gltf::write_gltf(&ExportData::mesh_only(&tetrahedron));
    let mut json: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
    json["nodes"] = serde_json::json!([{"children": [1], "translation": [10.0, 0.0, 0.0]}, {"mesh": 0, "scale": [-2.0, 1.0, 1.0]}]);
    json["scenes"][0]["nodes"] = serde_json::json!([0]);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mirrored.gltf");
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    let loaded = io::load(&path).unwrap();
    assert_eq!(loaded.mesh.positions[1], DVec3::new(8.0, 0.0, 0.0)); // vertex X, scaled by -2, moved by 10
    assert!(
        signed_volume(&loaded.mesh) > 0.0,
        "winding was not fixed after the mirror"
    );
}

#[test]
fn saving_is_atomic_and_reports_bad_paths() {
    let mesh = TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]]);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.obj");
    io::save(&path, &ExportData::mesh_only(&mesh)).unwrap();
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        names,
        vec![std::ffi::OsString::from("out.obj")],
        "no temporary file left behind"
    );
    let error = io::save(
        &dir.path().join("missing/out.obj"),
        &ExportData::mesh_only(&mesh),
    )
    .unwrap_err();
    assert!(error.to_string().contains("missing/out.obj"), "{error}");
    let error = io::save(&dir.path().join("out.stl"), &ExportData::mesh_only(&mesh)).unwrap_err();
    assert!(error.to_string().contains("unknown file type"), "{error}");
}

#[test]
fn embedded_default_mesh_is_two_closed_clean_pieces() {
    let document = uvlab::app::Document::default_mesh();
    assert!(
        document.report.is_clean(),
        "{:?}",
        document.report.findings()
    );
    assert_eq!(document.topology.components.len(), 2);
    for component in &document.topology.components {
        assert_eq!(component.boundary_loops, 0);
        assert_eq!(component.genus, Some(0));
    }
}

#[test]
fn a_packed_multi_chart_layout_round_trips_through_gltf_and_glb() {
    use uvlab::mesh::UvLayout;
    use uvlab::unwrap::{SeamChoice, Settings, pipeline};
    let document = uvlab::app::Document::default_mesh();
    let (mesh, topology) = (&*document.mesh, &*document.topology);
    let settings = Settings {
        seams: SeamChoice::Charts(Default::default()),
        ..Settings::default()
    };
    let outcome =
        pipeline::compute(mesh, topology, &settings, &pipeline::Progress::default()).unwrap();
    let layout = &outcome.layout;
    assert!(layout.chart_count > 3, "{} charts", layout.chart_count);
    // Seam edges by their end positions, which do not depend on vertex numbering.
    let seam_positions = |mesh: &TriMesh, topology: &Topology, edges: &[u32]| {
        let mut ends: Vec<[[u32; 3]; 2]> = edges
            .iter()
            .map(|&e| {
                let mut ends = topology.edges[e as usize]
                    // (+ 0.0 makes −0 and 0 one key: the file may write either.)
                    .map(|v| {
                        mesh.positions[v as usize]
                            .to_array()
                            .map(|c| (c as f32 + 0.0).to_bits())
                    });
                ends.sort();
                ends
            })
            .collect();
        ends.sort();
        ends
    };
    let seams = seam_positions(mesh, topology, &layout.seam_edges(mesh, topology));
    assert!(!seams.is_empty());

    let dir = tempfile::tempdir().unwrap();
    for name in ["charts.gltf", "charts.glb"] {
        let path = dir.path().join(name);
        let data = ExportData {
            mesh,
            corner_uvs: Some(&layout.corner_uvs),
            face_charts: Some(&layout.face_chart),
            corner_normals: None,
        };
        io::save(&path, &data).unwrap();
        let again = io::load(&path).unwrap();
        // Split vertices are welded back: the same vertices, the same faces in order.
        assert_eq!(again.mesh.vertex_count(), mesh.vertex_count(), "{name}");
        assert_eq!(again.mesh.face_count(), mesh.face_count(), "{name}");
        for f in 0..mesh.face_count() {
            let as_f32 = |p: [DVec3; 3]| p.map(|p| p.as_vec3());
            assert_eq!(
                as_f32(again.mesh.triangle_positions(f)),
                as_f32(mesh.triangle_positions(f)),
                "{name}: face {f}"
            );
        }
        // The same UVs (through f32), so the same charts and the same seams.
        let uvs = again.corner_uvs.clone().expect("the UVs are read back");
        for (k, (read, written)) in uvs.iter().zip(&layout.corner_uvs).enumerate() {
            assert!(
                (*read - *written).abs().max_element() < 1e-6,
                "{name}: corner {k}: {read} vs {written}"
            );
        }
        let again_topology = Topology::build(&again.mesh);
        let read_layout = UvLayout::from_corner_uvs(&again.mesh, &again_topology, uvs);
        assert_eq!(read_layout.chart_count, layout.chart_count, "{name}");
        // Charts may be numbered otherwise: the same faces are together.
        let mut pairs: Vec<(u32, u32)> = read_layout
            .face_chart
            .iter()
            .copied()
            .zip(layout.face_chart.iter().copied())
            .collect();
        pairs.sort();
        pairs.dedup();
        assert_eq!(
            pairs.len(),
            layout.chart_count,
            "{name}: one chart for one chart"
        );
        let read_seams = seam_positions(
            &again.mesh,
            &again_topology,
            &read_layout.seam_edges(&again.mesh, &again_topology),
        );
        let missing = seams.iter().filter(|s| !read_seams.contains(s)).count();
        let extra = read_seams.iter().filter(|s| !seams.contains(s)).count();
        assert!(
            missing == 0 && extra == 0,
            "{name}: the same seams: {} written, {} read, {missing} missing, {extra} extra",
            seams.len(),
            read_seams.len()
        );
    }
}
