//! glTF 2.0 (`.gltf` and `.glb`) import and export.
//!
//! Import takes every triangle primitive of the default scene (or of every scene when none is
//! marked default, or of every mesh when the file has no scene), applies the node transforms,
//! and welds vertices by exact position, so that vertices a glTF exporter split at UV seams
//! become one vertex again and the split becomes a seam in the per-corner UVs.
//!
//! Export writes one glTF vertex per distinct (vertex, UV) pair, with `POSITION` min/max filled
//! in as the specification requires, as a `.gltf` with an embedded buffer or as a `.glb`.

use std::collections::BTreeMap;
use std::path::Path;

use base64::Engine as _;
use glam::{DMat4, DVec2, DVec3};
use serde_json::json;

use super::uv_axis;
use super::{ExportData, LoadErrorKind};
use crate::mesh::{SurfaceWithAttributes, TriMesh};

struct Primitive {
    positions: Vec<DVec3>,
    uvs: Option<Vec<DVec2>>,
    triangles: Vec<[u32; 3]>,
}

/// Loads a glTF or GLB file (external buffers are looked up next to it).
pub fn load(path: &Path) -> Result<SurfaceWithAttributes, LoadErrorKind> {
    let (document, buffers, _images) = gltf::import(path).map_err(describe_gltf_error)?;
    // The accessor readers index into buffers; a malformed file must give an error, not a
    // panic, so reading is guarded as a last resort.
    let primitives = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        collect_primitives(&document, &buffers)
    }))
    .map_err(|_| {
        LoadErrorKind::Invalid(
            "an accessor points outside its buffer; the file is damaged (re-export it)".to_string(),
        )
    })??;
    weld(primitives)
}

fn describe_gltf_error(error: gltf::Error) -> LoadErrorKind {
    let text = match &error {
        gltf::Error::Io(e) => format!("cannot read a buffer or the file: {e}"),
        gltf::Error::Deserialize(e) => format!("this is not valid glTF JSON: {e}"),
        gltf::Error::Validation(list) => {
            let shown: Vec<String> = list
                .iter()
                .take(4)
                .map(|(path, what)| format!("{}: {what}", path))
                .collect();
            format!("the glTF is invalid: {}", shown.join("; "))
        }
        gltf::Error::Binary(e) => format!("this is not a valid GLB file: {e:?}"),
        other => other.to_string(),
    };
    LoadErrorKind::Invalid(text)
}

fn collect_primitives(
    document: &gltf::Document,
    buffers: &[gltf::buffer::Data],
) -> Result<Vec<Primitive>, LoadErrorKind> {
    let mut instances: Vec<(gltf::Mesh<'_>, DMat4)> = Vec::new();
    let scenes: Vec<gltf::Scene<'_>> = match document.default_scene() {
        Some(scene) => vec![scene],
        None => document.scenes().collect(),
    };
    if scenes.is_empty() {
        instances.extend(document.meshes().map(|m| (m, DMat4::IDENTITY)));
    }
    for scene in &scenes {
        let mut stack: Vec<(gltf::Node<'_>, DMat4)> =
            scene.nodes().map(|n| (n, DMat4::IDENTITY)).collect();
        stack.reverse();
        while let Some((node, parent)) = stack.pop() {
            let local =
                DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
            let world = parent * local;
            if let Some(mesh) = node.mesh() {
                instances.push((mesh, world));
            }
            let mut children: Vec<_> = node.children().map(|c| (c, world)).collect();
            children.reverse();
            stack.extend(children);
        }
    }

    let mut primitives = Vec::new();
    let mut skipped_modes = 0;
    for (mesh, transform) in instances {
        for primitive in mesh.primitives() {
            if primitive.mode() != gltf::mesh::Mode::Triangles {
                skipped_modes += 1;
                continue;
            }
            let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| d.0.as_slice()));
            let Some(read_positions) = reader.read_positions() else {
                continue;
            };
            let positions: Vec<DVec3> = read_positions
                .map(|p| {
                    transform.transform_point3(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
                })
                .collect();
            if let Some(bad) = positions.iter().position(|p| !p.is_finite()) {
                return Err(LoadErrorKind::Invalid(format!(
                    "mesh '{}' has a NaN or infinite position at vertex {bad}",
                    mesh.name().unwrap_or("unnamed")
                )));
            }
            let indices: Vec<u32> = match reader.read_indices() {
                Some(indices) => indices.into_u32().collect(),
                None => (0..positions.len() as u32).collect(),
            };
            if let Some(&bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
                return Err(LoadErrorKind::Invalid(format!(
                    "mesh '{}' uses vertex {bad}, but its primitive has {} vertices",
                    mesh.name().unwrap_or("unnamed"),
                    positions.len()
                )));
            }
            // A mirroring transform reverses the winding; undo that so the surface keeps its
            // outward orientation.
            let mirrored = transform.determinant() < 0.0;
            let triangles = indices
                .chunks_exact(3)
                .map(|t| {
                    if mirrored {
                        [t[0], t[2], t[1]]
                    } else {
                        [t[0], t[1], t[2]]
                    }
                })
                .collect();
            let uvs = reader.read_tex_coords(0).map(|t| {
                t.into_f32()
                    .map(|uv| uv_axis::from_gltf(DVec2::new(uv[0] as f64, uv[1] as f64)))
                    .collect()
            });
            primitives.push(Primitive {
                positions,
                uvs,
                triangles,
            });
        }
    }
    if primitives.iter().all(|p| p.triangles.is_empty()) {
        let extra = if skipped_modes > 0 {
            format!(
                " ({skipped_modes} primitives are points, lines or strips, which uvlab does not read)"
            )
        } else {
            String::new()
        };
        return Err(LoadErrorKind::Invalid(format!(
            "the file has no triangle primitive with positions in its scene{extra}"
        )));
    }
    Ok(primitives)
}

/// Merges primitives and welds bit-identical positions, numbering vertices in order of first
/// appearance.
fn weld(primitives: Vec<Primitive>) -> Result<SurfaceWithAttributes, LoadErrorKind> {
    let mut positions = Vec::new();
    let mut ids: BTreeMap<[u64; 3], u32> = BTreeMap::new();
    let mut triangles = Vec::new();
    let all_have_uvs = primitives.iter().all(|p| p.uvs.is_some());
    let mut corner_uvs = Vec::new();
    let mut warnings = Vec::new();
    if !all_have_uvs && primitives.iter().any(|p| p.uvs.is_some()) {
        warnings.push("only some primitives have TEXCOORD_0; their UVs were ignored".to_string());
    }
    for primitive in &primitives {
        let local_to_welded: Vec<u32> = primitive
            .positions
            .iter()
            .map(|p| {
                let next = positions.len() as u32;
                *ids.entry(p.to_array().map(f64::to_bits))
                    .or_insert_with(|| {
                        positions.push(*p);
                        next
                    })
            })
            .collect();
        for tri in &primitive.triangles {
            triangles.push(tri.map(|i| local_to_welded[i as usize]));
            if all_have_uvs {
                let uvs = primitive.uvs.as_ref().unwrap();
                for &i in tri {
                    corner_uvs.push(uvs.get(i as usize).copied().ok_or_else(|| {
                        LoadErrorKind::Invalid(format!(
                            "TEXCOORD_0 has {} entries but POSITION has {}",
                            uvs.len(),
                            primitive.positions.len()
                        ))
                    })?);
                }
            }
        }
    }
    Ok(SurfaceWithAttributes {
        mesh: TriMesh::new(positions, triangles),
        corner_uvs: all_have_uvs.then_some(corner_uvs),
        corner_normals: None,
        warnings,
    })
}

/// The glTF vertex buffer of a mesh: one vertex per distinct (vertex, chart, UV).
struct GltfVertices {
    positions: Vec<[f32; 3]>,
    uvs: Option<Vec<[f32; 2]>>,
    indices: Vec<u32>,
}

fn split_vertices(data: &ExportData<'_>) -> GltfVertices {
    let mesh = data.mesh;
    let Some(corner_uvs) = data.corner_uvs else {
        return GltfVertices {
            positions: mesh
                .positions
                .iter()
                .map(|p| p.as_vec3().to_array())
                .collect(),
            uvs: None,
            indices: mesh.triangles.iter().flatten().copied().collect(),
        };
    };
    let mut ids: BTreeMap<(u32, u32, u64, u64), u32> = BTreeMap::new();
    let mut positions = Vec::new();
    let mut uvs = Vec::new();
    let mut indices = Vec::with_capacity(corner_uvs.len());
    for (corner, uv) in corner_uvs.iter().enumerate() {
        let face = corner / 3;
        let vertex = mesh.triangles[face][corner % 3];
        let chart = data.face_charts.map_or(0, |c| c[face]);
        let next = positions.len() as u32;
        let id = *ids
            .entry((vertex, chart, uv.x.to_bits(), uv.y.to_bits()))
            .or_insert_with(|| {
                positions.push(mesh.positions[vertex as usize].as_vec3().to_array());
                uvs.push(uv_axis::to_gltf(*uv).as_vec2().to_array());
                next
            });
        indices.push(id);
    }
    GltfVertices {
        positions,
        uvs: Some(uvs),
        indices,
    }
}

/// Builds the glTF JSON and the binary buffer it describes.
fn document_and_buffer(data: &ExportData<'_>) -> (serde_json::Value, Vec<u8>) {
    let vertices = split_vertices(data);
    let mut buffer: Vec<u8> = Vec::new();
    let mut min = [f32::INFINITY; 3];
    let mut max = [f32::NEG_INFINITY; 3];
    for p in &vertices.positions {
        for k in 0..3 {
            min[k] = min[k].min(p[k]);
            max[k] = max[k].max(p[k]);
        }
        buffer.extend(p.iter().flat_map(|c| c.to_le_bytes()));
    }
    let positions_len = buffer.len();
    let uvs_offset = buffer.len();
    if let Some(uvs) = &vertices.uvs {
        buffer.extend(uvs.iter().flatten().flat_map(|c| c.to_le_bytes()));
    }
    let uvs_len = buffer.len() - uvs_offset;
    let indices_offset = buffer.len();
    buffer.extend(vertices.indices.iter().flat_map(|i| i.to_le_bytes()));
    let indices_len = buffer.len() - indices_offset;

    let count = vertices.positions.len();
    let mut buffer_views = vec![
        json!({"buffer": 0, "byteOffset": 0, "byteLength": positions_len, "target": 34962}),
        json!({"buffer": 0, "byteOffset": indices_offset, "byteLength": indices_len, "target": 34963}),
    ];
    let mut accessors = vec![
        json!({"bufferView": 0, "componentType": 5126, "count": count, "type": "VEC3",
               "min": min, "max": max}),
        json!({"bufferView": 1, "componentType": 5125, "count": vertices.indices.len(),
               "type": "SCALAR"}),
    ];
    let mut attributes = json!({"POSITION": 0});
    if vertices.uvs.is_some() {
        buffer_views.push(
            json!({"buffer": 0, "byteOffset": uvs_offset, "byteLength": uvs_len,
                                 "target": 34962}),
        );
        accessors.push(
            json!({"bufferView": 2, "componentType": 5126, "count": count,
                              "type": "VEC2"}),
        );
        attributes["TEXCOORD_0"] = json!(2);
    }
    let buffer_entry = json!({"byteLength": buffer.len()});
    let document = json!({
        "asset": {"version": "2.0", "generator": "uvlab"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": 1, "mode": 4}]}],
        "buffers": [buffer_entry],
        "bufferViews": buffer_views,
        "accessors": accessors,
    });
    (document, buffer)
}

/// A `.gltf` file with its buffer embedded as a base64 data URI.
pub fn write_gltf(data: &ExportData<'_>) -> Vec<u8> {
    let (mut document, buffer) = document_and_buffer(data);
    document["buffers"][0]["uri"] = json!(format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&buffer)
    ));
    serde_json::to_vec_pretty(&document).expect("a JSON value always serialises")
}

/// A binary `.glb` file: header, JSON chunk, BIN chunk, each padded to four bytes.
pub fn write_glb(data: &ExportData<'_>) -> Vec<u8> {
    let (document, mut buffer) = document_and_buffer(data);
    let mut json = serde_json::to_vec(&document).expect("a JSON value always serialises");
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    while buffer.len() % 4 != 0 {
        buffer.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + buffer.len();
    let mut out = Vec::with_capacity(total);
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out.extend((buffer.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(buffer);
    out
}
