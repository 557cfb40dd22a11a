//! Pins files: one pin a line, `VERTEX U V`, the vertex 0-based in the mesh file's order.
//! Blank lines and `#` comments are allowed.

use glam::DVec2;

use super::LoadErrorKind;
use crate::mesh::VertexId;
use crate::param::Pin;

/// Parses a pins file; `vertex_count` bounds the indices.
pub fn parse(text: &str, vertex_count: usize) -> Result<Vec<Pin<VertexId>>, LoadErrorKind> {
    let mut pins: Vec<Pin<VertexId>> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let words: Vec<&str> = content.split_whitespace().collect();
        let invalid = |what: String| LoadErrorKind::Invalid(format!("line {line}: {what}"));
        if words.len() != 3 {
            return Err(invalid(format!(
                "expected `VERTEX U V` (3 values), found {} in '{content}'",
                words.len()
            )));
        }
        let vertex: u32 = words[0].parse().map_err(|_| {
            invalid(format!(
                "'{}' is not a vertex index (0-based whole number)",
                words[0]
            ))
        })?;
        if vertex as usize >= vertex_count {
            return Err(invalid(format!(
                "vertex {vertex} does not exist: the mesh has {vertex_count} vertices (indices are 0-based)"
            )));
        }
        let number = |w: &str| -> Result<f64, LoadErrorKind> {
            w.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| invalid(format!("'{w}' is not a finite number")))
        };
        let uv = DVec2::new(number(words[1])?, number(words[2])?);
        let vertex = VertexId(vertex);
        if let Some(previous) = pins.iter().find(|p| p.vertex == vertex) {
            return Err(invalid(format!(
                "vertex {vertex} is pinned twice (first at {}, {})",
                previous.uv.x, previous.uv.y
            )));
        }
        pins.push(Pin { vertex, uv });
    }
    Ok(pins)
}

/// Reads a pins file from disk, errors naming the file.
pub fn load(
    path: &std::path::Path,
    vertex_count: usize,
) -> Result<Vec<Pin<VertexId>>, super::LoadError> {
    let with_path = |kind| super::LoadError {
        path: path.to_path_buf(),
        kind,
    };
    let text = super::read_text_capped(path, super::MAX_LIST_BYTES)
        .map_err(|e| with_path(LoadErrorKind::Read(e)))?;
    parse(&text, vertex_count).map_err(with_path)
}
