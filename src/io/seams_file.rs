//! Seams files: one edge a line, `VA VB`, 0-based vertex indices in the mesh file's order.
//! Blank lines and `#` comments are allowed.

use super::LoadErrorKind;
use crate::mesh::Topology;

/// Parses a seams file into sorted, deduplicated edge ids of `topology`.
pub fn parse(
    text: &str,
    topology: &Topology,
    vertex_count: usize,
) -> Result<Vec<u32>, LoadErrorKind> {
    let mut edges = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let invalid = |what: String| LoadErrorKind::Invalid(format!("line {line}: {what}"));
        let words: Vec<&str> = content.split_whitespace().collect();
        if words.len() != 2 {
            return Err(invalid(format!(
                "expected `VA VB` (two vertex indices), found '{content}'"
            )));
        }
        let vertex = |w: &str| -> Result<u32, LoadErrorKind> {
            let v: u32 = w.parse().map_err(|_| {
                invalid(format!(
                    "'{w}' is not a vertex index (0-based whole number)"
                ))
            })?;
            if v as usize >= vertex_count {
                return Err(invalid(format!(
                    "vertex {v} does not exist: the mesh has {vertex_count} vertices (indices are 0-based)"
                )));
            }
            Ok(v)
        };
        let (a, b) = (vertex(words[0])?, vertex(words[1])?);
        let edge = topology.find_edge(a, b).ok_or_else(|| {
            invalid(format!(
                "vertices {a} and {b} are not joined by an edge of the mesh"
            ))
        })?;
        edges.push(edge);
    }
    edges.sort_unstable();
    edges.dedup();
    Ok(edges)
}

/// Reads a seams file from disk, errors naming the file.
pub fn load(
    path: &std::path::Path,
    topology: &Topology,
    vertex_count: usize,
) -> Result<Vec<u32>, super::LoadError> {
    let with_path = |kind| super::LoadError {
        path: path.to_path_buf(),
        kind,
    };
    let text = super::read_text_capped(path, super::MAX_LIST_BYTES)
        .map_err(|e| with_path(LoadErrorKind::Read(e)))?;
    parse(&text, topology, vertex_count).map_err(with_path)
}
