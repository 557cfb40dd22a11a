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

/// Loads a glTF or GLB file from its `bytes` (external buffers are looked up next to `path`,
/// never outside its folder). Images are not read: the geometry does not need them.
pub fn load(path: &Path, bytes: &[u8]) -> Result<SurfaceWithAttributes, LoadErrorKind> {
    check_position_accessors(bytes)?;
    let gltf::Gltf { document, blob } =
        gltf::Gltf::from_slice(bytes).map_err(describe_gltf_error)?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let buffers = read_buffers(&document, blob, folder)?;
    check_scene_graph(&document)?;
    // The accessor readers index into buffers; every accessor used is checked against its
    // buffer first, and reading is still guarded as a last resort.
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

/// Every primitive's POSITION accessor exists. The crate's own validation indexes it without
/// looking (gltf-json 1.4.1, `mesh.rs`: a panic on a file that names accessor 5 of 3, found by
/// fuzzing), so this is checked first, on the JSON read without validation. Anything that
/// does not parse here is left for the crate to report.
fn check_position_accessors(bytes: &[u8]) -> Result<(), LoadErrorKind> {
    use gltf::json::validation::Checked;
    let json = if bytes.starts_with(b"glTF") {
        match gltf::binary::Glb::from_slice(bytes) {
            Ok(glb) => glb.json,
            Err(_) => return Ok(()),
        }
    } else {
        std::borrow::Cow::Borrowed(bytes)
    };
    let Ok(root) = gltf::json::Root::from_slice(&json) else {
        return Ok(());
    };
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = primitive
                .attributes
                .get(&Checked::Valid(gltf::json::mesh::Semantic::Positions));
            if let Some(index) = position.filter(|i| i.value() >= root.accessors.len()) {
                return Err(LoadErrorKind::Invalid(format!(
                    "mesh {m}, primitive {p}: POSITION is accessor {}, but the file has {} \
                     accessors; the file is damaged (re-export it)",
                    index.value(),
                    root.accessors.len()
                )));
            }
        }
    }
    Ok(())
}

/// Each buffer's bytes: the GLB blob, a data URI, or a file beside the glTF, each at least as
/// long as the buffer says (and no more than that is read).
fn read_buffers(
    document: &gltf::Document,
    mut blob: Option<Vec<u8>>,
    folder: &Path,
) -> Result<Vec<Vec<u8>>, LoadErrorKind> {
    let invalid = |text: String| LoadErrorKind::Invalid(text);
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let i = buffer.index();
        let length = buffer.length();
        if length as u64 > super::MAX_MESH_BYTES {
            return Err(invalid(format!(
                "buffer {i} claims {length} bytes, more than uvlab reads ({} MiB)",
                super::MAX_MESH_BYTES >> 20
            )));
        }
        let mut data = match buffer.source() {
            gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                invalid(format!(
                    "buffer {i} is the binary chunk, but the file has none (is it a .gltf that \
                     lost its .bin?)"
                ))
            })?,
            gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
                let (_, payload) = uri.split_once(";base64,").ok_or_else(|| {
                    invalid(format!(
                        "buffer {i}: its data URI is not base64 (only `data:…;base64,` is read)"
                    ))
                })?;
                base64::engine::general_purpose::STANDARD
                    .decode(payload)
                    .map_err(|e| {
                        invalid(format!(
                            "buffer {i}: its data URI is not valid base64 ({e})"
                        ))
                    })?
            }
            gltf::buffer::Source::Uri(uri) => {
                let relative = percent_decoded(uri);
                let relative = Path::new(&relative);
                let escapes = relative.is_absolute()
                    || relative.components().any(|c| {
                        !matches!(
                            c,
                            std::path::Component::Normal(_) | std::path::Component::CurDir
                        )
                    });
                if escapes {
                    return Err(invalid(format!(
                        "buffer {i} names '{uri}', outside the glTF's folder; uvlab reads buffers \
                         only from the glTF's folder or below"
                    )));
                }
                let file = folder.join(relative);
                super::read_prefix(&file, length as u64).map_err(|e| {
                    invalid(format!("buffer {i}: cannot read '{}': {e}", file.display()))
                })?
            }
        };
        if data.len() < length {
            return Err(invalid(format!(
                "buffer {i} is {} bytes long, but the file says {length}; the file is truncated",
                data.len()
            )));
        }
        data.truncate(length);
        buffers.push(data);
    }
    Ok(buffers)
}

/// `%20` and friends in a relative URI, decoded.
fn percent_decoded(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[k] == b'%'
            && k + 2 < bytes.len()
            && let (Some(h), Some(l)) = (hex(bytes[k + 1]), hex(bytes[k + 2]))
        {
            out.push((h * 16 + l) as u8);
            k += 3;
        } else {
            out.push(bytes[k]);
            k += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The nodes must form trees (the specification's rule): a node reached twice, for instance
/// one that is its own child, would otherwise be instanced without end.
fn check_scene_graph(document: &gltf::Document) -> Result<(), LoadErrorKind> {
    let mut parent = vec![None; document.nodes().len()];
    for node in document.nodes() {
        for child in node.children() {
            if let Some(other) = parent[child.index()].replace(node.index()) {
                return Err(LoadErrorKind::Invalid(format!(
                    "node {} is a child of both node {other} and node {}; glTF nodes must form \
                     trees",
                    child.index(),
                    node.index()
                )));
            }
        }
    }
    // With at most one parent each, a cycle is a chain of parents that comes back.
    for start in 0..parent.len() {
        let mut steps = 0;
        let mut at = start;
        while let Some(up) = parent[at] {
            steps += 1;
            if up == start || steps > parent.len() {
                return Err(LoadErrorKind::Invalid(format!(
                    "node {start} is its own ancestor; glTF nodes must form trees"
                )));
            }
            at = up;
        }
    }
    Ok(())
}

/// Checks an accessor before the crate reads it: the component type and shape `wanted` by its
/// use, and every element inside its buffer view and buffer (sparse ones too).
fn check_accessor(
    accessor: &gltf::Accessor<'_>,
    what: &str,
    allowed: &[gltf::accessor::DataType],
    dimensions: gltf::accessor::Dimensions,
    buffers: &[Vec<u8>],
) -> Result<(), LoadErrorKind> {
    let invalid = |text: String| Err(LoadErrorKind::Invalid(text));
    let i = accessor.index();
    if !allowed.contains(&accessor.data_type()) || accessor.dimensions() != dimensions {
        return invalid(format!(
            "accessor {i} ({what}) is {:?} {:?}; {what} must be {:?} of {}",
            accessor.dimensions(),
            accessor.data_type(),
            dimensions,
            allowed
                .iter()
                .map(|t| format!("{t:?}"))
                .collect::<Vec<_>>()
                .join(" or ")
        ));
    }
    let element = accessor.size();
    let fits = |view: &gltf::buffer::View<'_>, offset: usize, count: usize, size: usize| {
        let stride = view.stride().unwrap_or(size).max(size);
        let end = match count {
            0 => Some(0),
            n => (n - 1)
                .checked_mul(stride)
                .and_then(|x| x.checked_add(offset))
                .and_then(|x| x.checked_add(size)),
        };
        let view_end = view.offset().checked_add(view.length());
        let buffer_len = buffers.get(view.buffer().index()).map_or(0, Vec::len);
        matches!((end, view_end), (Some(end), Some(view_end)) if end <= view.length() && view_end <= buffer_len)
    };
    if let Some(view) = accessor.view()
        && !fits(&view, accessor.offset(), accessor.count(), element)
    {
        return invalid(format!(
            "accessor {i} ({what}): its {} elements run past the end of buffer view {} or its \
             buffer; the file is damaged",
            accessor.count(),
            view.index()
        ));
    }
    if accessor.view().is_none() {
        // All zeros but for a sparse part: its size is only the count's word, so it may be no
        // larger than all the file's buffers together.
        let total: usize = buffers.iter().map(Vec::len).sum();
        if accessor
            .count()
            .checked_mul(element)
            .is_none_or(|bytes| bytes > total)
        {
            return invalid(format!(
                "accessor {i} ({what}) claims {} elements without a buffer view, more than the \
                 file's buffers hold; the file is damaged",
                accessor.count()
            ));
        }
    }
    if let Some(sparse) = accessor.sparse() {
        let count = sparse.count();
        let index_size = match sparse.indices().index_type() {
            gltf::accessor::sparse::IndexType::U8 => 1,
            gltf::accessor::sparse::IndexType::U16 => 2,
            gltf::accessor::sparse::IndexType::U32 => 4,
        };
        if count > accessor.count()
            || !fits(
                &sparse.indices().view(),
                sparse.indices().offset(),
                count,
                index_size,
            )
            || !fits(
                &sparse.values().view(),
                sparse.values().offset(),
                count,
                element,
            )
        {
            return invalid(format!(
                "accessor {i} ({what}): its sparse part ({count} entries) does not fit its \
                 buffers; the file is damaged"
            ));
        }
    }
    Ok(())
}

fn describe_gltf_error(error: gltf::Error) -> LoadErrorKind {
    let text = match &error {
        gltf::Error::Io(e) => format!("cannot read the file: {e}"),
        gltf::Error::Deserialize(e) => format!("this is not valid glTF JSON: {e}"),
        gltf::Error::Validation(list) => {
            let shown: Vec<String> = list
                .iter()
                .take(4)
                .map(|(path, what)| format!("{}: {what}", path))
                .collect();
            format!("the glTF is invalid: {}", shown.join("; "))
        }
        gltf::Error::Binary(e) => format!("this is not a valid GLB file: {e}"),
        other => other.to_string(),
    };
    LoadErrorKind::Invalid(text)
}

fn collect_primitives(
    document: &gltf::Document,
    buffers: &[Vec<u8>],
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
            use gltf::accessor::{DataType, Dimensions};
            let Some(position_accessor) = primitive.get(&gltf::Semantic::Positions) else {
                continue;
            };
            check_accessor(
                &position_accessor,
                "POSITION",
                &[DataType::F32],
                Dimensions::Vec3,
                buffers,
            )?;
            let index_accessor = primitive.indices();
            if let Some(accessor) = &index_accessor {
                check_accessor(
                    accessor,
                    "indices",
                    &[DataType::U8, DataType::U16, DataType::U32],
                    Dimensions::Scalar,
                    buffers,
                )?;
            }
            let uv_accessor = primitive.get(&gltf::Semantic::TexCoords(0));
            if let Some(accessor) = &uv_accessor {
                check_accessor(
                    accessor,
                    "TEXCOORD_0",
                    &[DataType::F32, DataType::U8, DataType::U16],
                    Dimensions::Vec2,
                    buffers,
                )?;
            }
            let corners = index_accessor
                .as_ref()
                .map_or(position_accessor.count(), |a| a.count());
            if corners % 3 != 0 {
                return Err(LoadErrorKind::Invalid(format!(
                    "mesh '{}' has {corners} corners in a triangle primitive, not a multiple of \
                     3; the file is damaged",
                    mesh.name().unwrap_or("unnamed")
                )));
            }
            let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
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
