//! Wavefront OBJ import and export.
//!
//! Import reads `v`, `vt`, `vn` and `f` (every index form, negative indices, polygons fanned into
//! triangles); objects and groups all go into one mesh. Vertices keep the file's order and count,
//! unreferenced ones included, so that an exported file matches the input's `v` lines one to one.
//! (tobj renumbers positions per object in first-use order and drops unused ones, which breaks
//! that promise; it is used in the tests as a cross-check of the triangulation instead.)
//!
//! Export writes one `vt` per vertex per chart, shared by every corner of that vertex inside the
//! chart, so a seam is exactly where an edge's two sides use different `vt` indices.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use glam::{DVec2, DVec3};

use super::{ExportData, LoadErrorKind};
use crate::mesh::{SurfaceWithAttributes, TriMesh};

/// One corner of a face as written: 0-based indices after resolving negative ones.
#[derive(Clone, Copy)]
struct FaceCorner {
    position: usize,
    uv: Option<usize>,
    normal: Option<usize>,
}

/// Parses OBJ text. Errors name the line and the element.
pub fn parse(text: &str) -> Result<SurfaceWithAttributes, LoadErrorKind> {
    let mut positions: Vec<DVec3> = Vec::new();
    let mut uvs: Vec<DVec2> = Vec::new();
    let mut normals: Vec<DVec3> = Vec::new();
    // Triangles with the line of their face, checked against the final counts at the end so
    // that files which define vertices after faces still load.
    let mut corners: Vec<[FaceCorner; 3]> = Vec::new();
    let mut corner_lines: Vec<(usize, usize)> = Vec::new(); // (line, face index in the file)
    let mut face_count = 0usize;

    for (line_index, raw_line) in text.lines().enumerate() {
        let line_number = line_index + 1;
        let line = raw_line.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        match keyword {
            "v" => {
                let xyz = parse_numbers::<3>(&mut words, line_number, "vertex", positions.len())?;
                let p = DVec3::from_array(xyz);
                if !p.is_finite() {
                    return Err(LoadErrorKind::Invalid(format!(
                        "line {line_number}: vertex {} has a NaN or infinite coordinate ({line}); \
                         fix or remove that vertex",
                        positions.len()
                    )));
                }
                positions.push(p);
            }
            "vt" => {
                let mut values = [0.0; 2];
                for (i, word) in words.take(2).enumerate() {
                    values[i] = parse_float(word, line_number, "texture coordinate", uvs.len())?;
                }
                if !values.iter().all(|v| v.is_finite()) {
                    return Err(LoadErrorKind::Invalid(format!(
                        "line {line_number}: texture coordinate {} is NaN or infinite",
                        uvs.len()
                    )));
                }
                uvs.push(DVec2::from_array(values));
            }
            "vn" => {
                let xyz = parse_numbers::<3>(&mut words, line_number, "normal", normals.len())?;
                normals.push(DVec3::from_array(xyz));
            }
            "f" => {
                let polygon: Vec<FaceCorner> = words
                    .map(|w| {
                        parse_corner(w, line_number, positions.len(), uvs.len(), normals.len())
                    })
                    .collect::<Result<_, _>>()?;
                if polygon.len() < 3 {
                    return Err(LoadErrorKind::Invalid(format!(
                        "line {line_number}: face {face_count} has {} vertices, but a face needs \
                         at least 3 (is the file truncated?)",
                        polygon.len()
                    )));
                }
                // Fan triangulation, as tobj and most exporters do.
                for i in 1..polygon.len() - 1 {
                    corners.push([polygon[0], polygon[i], polygon[i + 1]]);
                    corner_lines.push((line_number, face_count));
                }
                face_count += 1;
            }
            _ => {} // o, g, s, usemtl, mtllib, l, p and extensions carry nothing uvlab uses
        }
    }

    if positions.is_empty() && corners.is_empty() {
        return Err(LoadErrorKind::Invalid(
            "the file has no vertices and no faces (`v` and `f` lines); is it an OBJ file?"
                .to_string(),
        ));
    }
    if corners.is_empty() {
        return Err(LoadErrorKind::Invalid(format!(
            "the file has {} vertices but no faces (`f` lines); uvlab needs a triangle or \
             polygon mesh",
            positions.len()
        )));
    }

    for (tri, &(line, face)) in corners.iter().zip(&corner_lines) {
        for corner in tri {
            check_index(
                corner.position,
                positions.len(),
                ("vertex", "vertices", "v"),
                line,
                face,
            )?;
            if let Some(uv) = corner.uv {
                let what = ("texture coordinate", "texture coordinates", "vt");
                check_index(uv, uvs.len(), what, line, face)?;
            }
            if let Some(n) = corner.normal {
                check_index(n, normals.len(), ("normal", "normals", "vn"), line, face)?;
            }
        }
    }

    let triangles = corners
        .iter()
        .map(|tri| tri.map(|c| c.position as u32))
        .collect();
    let mut warnings = Vec::new();
    let corner_uvs = gather_corner_attribute(
        &corners,
        |c| c.uv,
        &uvs,
        "texture coordinates",
        &mut warnings,
    );
    let corner_normals =
        gather_corner_attribute(&corners, |c| c.normal, &normals, "normals", &mut warnings);
    Ok(SurfaceWithAttributes {
        mesh: TriMesh::new(positions, triangles),
        corner_uvs,
        corner_normals,
        warnings,
    })
}

fn gather_corner_attribute<T: Copy>(
    corners: &[[FaceCorner; 3]],
    index: impl Fn(&FaceCorner) -> Option<usize>,
    values: &[T],
    what: &str,
    warnings: &mut Vec<String>,
) -> Option<Vec<T>> {
    let with = corners
        .iter()
        .flatten()
        .filter(|c| index(c).is_some())
        .count();
    if with == 0 {
        return None;
    }
    if with < 3 * corners.len() {
        warnings.push(format!(
            "only {with} of {} face corners have {what}; they were ignored",
            3 * corners.len()
        ));
        return None;
    }
    Some(
        corners
            .iter()
            .flatten()
            .map(|c| values[index(c).unwrap()])
            .collect(),
    )
}

/// `what`: (singular, plural, OBJ keyword) of the element the index refers to.
fn check_index(
    index: usize,
    count: usize,
    (singular, plural, keyword): (&str, &str, &str),
    line: usize,
    face: usize,
) -> Result<(), LoadErrorKind> {
    if index < count {
        return Ok(());
    }
    Err(LoadErrorKind::Invalid(format!(
        "face {face} (line {line}) uses {singular} {}, but the file has {count} {plural} \
         (`{keyword}` lines); fix the face or add the missing {plural}",
        index + 1
    )))
}

fn parse_float(word: &str, line: usize, what: &str, index: usize) -> Result<f64, LoadErrorKind> {
    word.parse::<f64>().map_err(|_| {
        LoadErrorKind::Invalid(format!(
            "line {line}: {what} {index} has '{word}' where a number should be"
        ))
    })
}

fn parse_numbers<const N: usize>(
    words: &mut std::str::SplitWhitespace<'_>,
    line: usize,
    what: &str,
    index: usize,
) -> Result<[f64; N], LoadErrorKind> {
    let mut values = [0.0; N];
    for (i, value) in values.iter_mut().enumerate() {
        let word = words.next().ok_or_else(|| {
            LoadErrorKind::Invalid(format!(
                "line {line}: {what} {index} has {i} coordinates, but needs {N} (is the file \
                 truncated?)"
            ))
        })?;
        *value = parse_float(word, line, what, index)?;
    }
    Ok(values)
}

/// Parses `v`, `v/vt`, `v//vn` or `v/vt/vn`; negative indices count back from the last element
/// defined so far, as the OBJ format says.
fn parse_corner(
    word: &str,
    line: usize,
    positions: usize,
    uvs: usize,
    normals: usize,
) -> Result<FaceCorner, LoadErrorKind> {
    let mut parts = word.split('/');
    let resolve = |part: Option<&str>,
                   defined: usize,
                   what: &str|
     -> Result<Option<usize>, LoadErrorKind> {
        let Some(part) = part.filter(|p| !p.is_empty()) else {
            return Ok(None);
        };
        let value: i64 = part.parse().map_err(|_| {
            LoadErrorKind::Invalid(format!(
                "line {line}: face corner '{word}' has '{part}' where a {what} index should be"
            ))
        })?;
        match value {
            0 => Err(LoadErrorKind::Invalid(format!(
                "line {line}: face corner '{word}' uses {what} index 0, but OBJ indices start at 1"
            ))),
            v if v > 0 => Ok(Some(v as usize - 1)),
            v => {
                let back = v.unsigned_abs() as usize;
                if back > defined {
                    Err(LoadErrorKind::Invalid(format!(
                        "line {line}: face corner '{word}' uses relative {what} index {v}, but \
                         only {defined} {what}s are defined before it"
                    )))
                } else {
                    Ok(Some(defined - back))
                }
            }
        }
    };
    let position = resolve(parts.next(), positions, "vertex")?.ok_or_else(|| {
        LoadErrorKind::Invalid(format!(
            "line {line}: face corner '{word}' has no vertex index"
        ))
    })?;
    let uv = resolve(parts.next(), uvs, "texture coordinate")?;
    let normal = resolve(parts.next(), normals, "normal")?;
    Ok(FaceCorner {
        position,
        uv,
        normal,
    })
}

/// Writes OBJ text: `v` in the mesh's order, then `vt` (one per vertex per chart), `vn`, `f`.
/// One `vt` per group of corners with the same vertex, chart and UV bits (without charts,
/// corners of a vertex with bit-equal UVs share one), numbered in order of each group's first
/// corner, so the file is the same on every run. Returns each corner's `vt` index and the
/// first corner of each `vt`.
///
/// Corners are grouped vertex by vertex (a counting sort), so that the cost stays linear in
/// the corners: a map keyed by all corners took a second on a 1.4M-face mesh.
fn shared_uv_indices(
    mesh: &TriMesh,
    uvs: &[glam::DVec2],
    face_charts: Option<&[u32]>,
) -> (Vec<u32>, Vec<u32>) {
    let vertex_of = |corner: usize| mesh.triangles[corner / 3][corner % 3] as usize;
    let key = |corner: u32| {
        let c = corner as usize;
        let chart = face_charts.map_or(0, |charts| charts[c / 3]);
        (chart, uvs[c].x.to_bits(), uvs[c].y.to_bits(), corner)
    };
    let same_group = |a: u32, b: u32| {
        let (ka, kb) = (key(a), key(b));
        (ka.0, ka.1, ka.2) == (kb.0, kb.1, kb.2)
    };
    let n = mesh.vertex_count();
    let mut start = vec![0u32; n + 1];
    for corner in 0..uvs.len() {
        start[vertex_of(corner) + 1] += 1;
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut next = start.clone();
    let mut by_vertex = vec![0u32; uvs.len()];
    for corner in 0..uvs.len() {
        let v = vertex_of(corner);
        by_vertex[next[v] as usize] = corner as u32;
        next[v] += 1;
    }
    // The first corner of each corner's group: sorted by key, a group is a run, and its
    // first entry has the smallest corner.
    let mut first = vec![0u32; uvs.len()];
    for v in 0..n {
        let corners = &mut by_vertex[start[v] as usize..start[v + 1] as usize];
        corners.sort_unstable_by_key(|&c| key(c));
        for run in corners.chunk_by(|&a, &b| same_group(a, b)) {
            for &c in run {
                first[c as usize] = run[0];
            }
        }
    }
    let mut corner_index = vec![0u32; uvs.len()];
    let mut order = Vec::new();
    for corner in 0..uvs.len() {
        let leader = first[corner] as usize;
        corner_index[corner] = if leader == corner {
            order.push(corner as u32);
            order.len() as u32 - 1
        } else {
            corner_index[leader]
        };
    }
    (corner_index, order)
}

pub fn write(data: &ExportData<'_>) -> String {
    let mesh = data.mesh;
    let mut out = String::with_capacity(64 * (mesh.vertex_count() + 2 * mesh.face_count()));
    out.push_str("# written by uvlab\n");
    for p in &mesh.positions {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }

    let uv_index = data.corner_uvs.map(|uvs| {
        let (corner_index, order) = shared_uv_indices(mesh, uvs, data.face_charts);
        for &corner in &order {
            let uv = uvs[corner as usize];
            let _ = writeln!(out, "vt {} {}", uv.x, uv.y);
        }
        corner_index
    });

    let normal_index = data.corner_normals.map(|normals| {
        let mut index: BTreeMap<[u64; 3], u32> = BTreeMap::new();
        let mut corner_index = Vec::with_capacity(normals.len());
        for n in normals {
            let next = index.len() as u32;
            let id = *index
                .entry(n.to_array().map(f64::to_bits))
                .or_insert_with(|| {
                    let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
                    next
                });
            corner_index.push(id);
        }
        corner_index
    });

    for (face, tri) in mesh.triangles.iter().enumerate() {
        out.push('f');
        for (corner, &v) in tri.iter().enumerate() {
            let c = crate::mesh::FaceId::from_index(face).corner(corner).index();
            let _ = match (&uv_index, &normal_index) {
                (None, None) => write!(out, " {}", v + 1),
                (Some(t), None) => write!(out, " {}/{}", v + 1, t[c] + 1),
                (None, Some(n)) => write!(out, " {}//{}", v + 1, n[c] + 1),
                (Some(t), Some(n)) => write!(out, " {}/{}/{}", v + 1, t[c] + 1, n[c] + 1),
            };
        }
        out.push('\n');
    }
    out
}
