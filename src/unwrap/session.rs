//! Session files (`.uvlab`, JSON): everything that determines a layout, so that a session made
//! by hand in the editor is a reproducible test case. The format is documented in
//! `docs/SESSION.md`.
//!
//! ```json
//! {"version": 1, "mesh": "model.obj", "mesh_hash": "fnv1a64:…",
//!  "seams": [[a, b], …], "pins": [[vertex, u, v], …], "method": "lscm",
//!  "options": {…}, "view": {…}}
//! ```
//!
//! The mesh path is relative to the session file (or `builtin:mug.obj`, the editor's default
//! mesh). Seams are vertex pairs (0-based, in the mesh file's order), pins `[vertex, u, v]`.
//! `mesh_hash`, `options` and `view` may be left out; unknown keys are ignored, so later
//! versions can add some.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::Method;
use super::pipeline::{Seams, Settings};
use crate::mesh::{SurfaceWithAttributes, Topology, TriMesh};
use crate::pack::PackOptions;
use crate::param::{BoundaryShape, BoundarySpacing, Pin};

pub const VERSION: u32 = 1;
/// The name a session uses for the editor's built-in mesh.
pub const BUILTIN_MESH: &str = "builtin:mug.obj";

/// How seams beyond the listed ones are chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SeamMode {
    /// The listed seams, then whatever cuts are needed to make disks.
    #[default]
    Edges,
    /// Only the cuts needed to make disks (the list is ignored).
    Auto,
    /// Segmentation into charts (the list is ignored).
    Charts,
    /// Sharp edges above `sharp_angle` (the list is ignored).
    Sharp,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SessionOptions {
    pub boundary: BoundaryShape,
    pub spacing: BoundarySpacing,
    pub seam_mode: SeamMode,
    pub sharp_angle: f64,
    pub pack: bool,
    pub margin: f64,
    pub texture_size: u32,
}

impl Default for SessionOptions {
    fn default() -> Self {
        let pack = PackOptions::default();
        Self {
            boundary: BoundaryShape::default(),
            spacing: BoundarySpacing::default(),
            seam_mode: SeamMode::Edges,
            sharp_angle: 60.0,
            pack: true,
            margin: pack.margin_texels,
            texture_size: pack.texture_size,
        }
    }
}

/// The cameras, as the editor left them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SessionView {
    pub target: [f32; 3],
    pub distance: f32,
    pub yaw: f32,
    pub pitch: f32,
    pub uv_center: [f32; 2],
    pub uv_half_height: f32,
}

/// The file as stored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionFile {
    pub version: u32,
    pub mesh: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_hash: Option<String>,
    #[serde(default)]
    pub seams: Vec<[u32; 2]>,
    #[serde(default)]
    pub pins: Vec<(u32, f64, f64)>,
    #[serde(default)]
    pub method: Method,
    #[serde(default)]
    pub options: SessionOptions,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<SessionView>,
}

#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error("{}: cannot read the session: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: not a valid session file: {source}", path.display())]
    Parse {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("{}: session version {found}, but this uvlab reads version {VERSION}", path.display())]
    Version { path: PathBuf, found: u32 },
    #[error("{}: {source}", path.display())]
    Mesh {
        path: PathBuf,
        source: crate::io::LoadError,
    },
    #[error(
        "{}: seam {index} ({a}, {b}) is not an edge of the mesh{hint}",
        path.display()
    )]
    NotAnEdge {
        path: PathBuf,
        index: usize,
        a: u32,
        b: u32,
        hint: String,
    },
    #[error(
        "{}: pin {index} is on vertex {vertex}, but the mesh has {count} vertices",
        path.display()
    )]
    PinOutOfRange {
        path: PathBuf,
        index: usize,
        vertex: u32,
        count: usize,
    },
    #[error("{}: pin {index} has a UV that is not a finite number", path.display())]
    PinNotFinite { path: PathBuf, index: usize },
    #[error("{}: cannot write the session: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// A session applied to its mesh.
pub struct LoadedSession {
    /// The mesh file (`None` for the built-in mesh).
    pub mesh_path: Option<PathBuf>,
    pub surface: SurfaceWithAttributes,
    pub topology: Topology,
    pub settings: Settings,
    pub view: Option<SessionView>,
    /// Set when the mesh's content no longer matches the hash saved with the session.
    pub mesh_changed: Option<String>,
}

/// FNV-1a, 64 bits, of a file's bytes, as the session stores it.
pub fn content_hash(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= b as u64;
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    format!("fnv1a64:{hash:016x}")
}

/// Reads the session at `path` and applies it to its mesh.
pub fn load(path: &Path) -> Result<LoadedSession, SessionError> {
    let text = std::fs::read_to_string(path).map_err(|source| SessionError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let file: SessionFile = serde_json::from_str(&text).map_err(|source| SessionError::Parse {
        path: path.to_path_buf(),
        source,
    })?;
    if file.version != VERSION {
        return Err(SessionError::Version {
            path: path.to_path_buf(),
            found: file.version,
        });
    }
    let (mesh_path, surface, bytes) = if file.mesh == BUILTIN_MESH {
        let bytes = crate::io::BUILTIN_MUG_OBJ;
        let surface = crate::io::obj_from_bytes(bytes).expect("the built-in mesh is valid");
        (None, surface, bytes.to_vec())
    } else {
        let base = path.parent().unwrap_or(Path::new("."));
        let mesh_path = base.join(&file.mesh);
        let bytes = std::fs::read(&mesh_path).unwrap_or_default();
        let surface = crate::io::load(&mesh_path).map_err(|source| SessionError::Mesh {
            path: path.to_path_buf(),
            source,
        })?;
        (Some(mesh_path), surface, bytes)
    };
    let mesh_changed = file.mesh_hash.as_ref().and_then(|saved| {
        let now = content_hash(&bytes);
        (saved != &now).then(|| {
            format!(
                "{}: the mesh {} changed since the session was saved (hash {saved}, now \
                 {now}); seams and pins may no longer fit it",
                path.display(),
                file.mesh
            )
        })
    });
    // As the editor and `unwrap` do: duplicate faces are dropped, with a warning.
    let (mut surface, dropped) = surface.without_duplicate_faces();
    surface.warnings.extend(dropped);
    let topology = Topology::build(&surface.mesh);
    let settings = settings_of(path, &file, &surface.mesh, &topology)?;
    Ok(LoadedSession {
        mesh_path,
        surface,
        topology,
        settings,
        view: file.view,
        mesh_changed,
    })
}

/// The settings a session describes, checked against its mesh.
pub fn settings_of(
    path: &Path,
    file: &SessionFile,
    mesh: &TriMesh,
    topology: &Topology,
) -> Result<Settings, SessionError> {
    let options = &file.options;
    let seams = match options.seam_mode {
        SeamMode::Auto => Seams::Auto,
        SeamMode::Charts => Seams::Charts,
        SeamMode::Sharp => Seams::Sharp(options.sharp_angle),
        SeamMode::Edges => {
            let mut edges = Vec::with_capacity(file.seams.len());
            for (index, &[a, b]) in file.seams.iter().enumerate() {
                match topology.find_edge(a, b) {
                    Some(e) => edges.push(e),
                    None => {
                        let count = mesh.vertex_count() as u32;
                        let hint = if a >= count || b >= count {
                            format!(" (the mesh has {count} vertices, numbered from 0)")
                        } else {
                            String::new()
                        };
                        return Err(SessionError::NotAnEdge {
                            path: path.to_path_buf(),
                            index,
                            a,
                            b,
                            hint,
                        });
                    }
                }
            }
            edges.sort_unstable();
            edges.dedup();
            if edges.is_empty() {
                Seams::Auto
            } else {
                Seams::Edges(edges)
            }
        }
    };
    let mut pins = Vec::with_capacity(file.pins.len());
    for (index, &(vertex, u, v)) in file.pins.iter().enumerate() {
        if vertex as usize >= mesh.vertex_count() {
            return Err(SessionError::PinOutOfRange {
                path: path.to_path_buf(),
                index,
                vertex,
                count: mesh.vertex_count(),
            });
        }
        if !(u.is_finite() && v.is_finite()) {
            return Err(SessionError::PinNotFinite {
                path: path.to_path_buf(),
                index,
            });
        }
        pins.push(Pin {
            vertex,
            uv: glam::DVec2::new(u, v),
        });
    }
    Ok(Settings {
        method: file.method,
        boundary: options.boundary,
        spacing: options.spacing,
        seams,
        pins,
        pack: options.pack.then_some(PackOptions {
            margin_texels: options.margin,
            texture_size: options.texture_size,
            allow_rotation: true,
        }),
    })
}

/// The session of `settings` on the mesh at `mesh_path` (`None`: the built-in mesh), to be
/// saved at `session_path`.
pub fn describe(
    session_path: &Path,
    mesh_path: Option<&Path>,
    settings: &Settings,
    topology: &Topology,
    view: Option<SessionView>,
) -> SessionFile {
    let (mesh, mesh_hash) = match mesh_path {
        None => (
            BUILTIN_MESH.to_string(),
            Some(content_hash(crate::io::BUILTIN_MUG_OBJ)),
        ),
        Some(mesh_path) => {
            let base = session_path.parent().unwrap_or(Path::new(""));
            let hash = std::fs::read(mesh_path).ok().map(|b| content_hash(&b));
            (relative_path(base, mesh_path), hash)
        }
    };
    let (seam_mode, sharp_angle, seams) = match &settings.seams {
        Seams::Auto => (SeamMode::Auto, 60.0, Vec::new()),
        Seams::Charts => (SeamMode::Charts, 60.0, Vec::new()),
        Seams::Sharp(angle) => (SeamMode::Sharp, *angle, Vec::new()),
        Seams::Edges(edges) => (
            SeamMode::Edges,
            60.0,
            edges.iter().map(|&e| topology.edges[e as usize]).collect(),
        ),
    };
    let pack = settings.pack.unwrap_or_default();
    SessionFile {
        version: VERSION,
        mesh,
        mesh_hash,
        seams,
        pins: settings
            .pins
            .iter()
            .map(|p| (p.vertex, p.uv.x, p.uv.y))
            .collect(),
        method: settings.method,
        options: SessionOptions {
            boundary: settings.boundary,
            spacing: settings.spacing,
            seam_mode,
            sharp_angle,
            pack: settings.pack.is_some(),
            margin: pack.margin_texels,
            texture_size: pack.texture_size,
        },
        view,
    }
}

/// Writes the session atomically (a temporary file, then a rename).
pub fn save(path: &Path, file: &SessionFile) -> Result<(), SessionError> {
    let mut text = serde_json::to_string_pretty(file).expect("sessions serialize");
    text.push('\n');
    crate::io::write_atomically(path, text.as_bytes()).map_err(|source| SessionError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// `target` relative to the folder `base` when it lies under it, else absolute.
fn relative_path(base: &Path, target: &Path) -> String {
    let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let (base, target) = (absolute(base), absolute(target));
    // Walk up from base until target is below it, with one `..` per step.
    let mut ups = 0;
    let mut ancestor = base.as_path();
    loop {
        if let Ok(rest) = target.strip_prefix(ancestor) {
            let mut relative = PathBuf::new();
            for _ in 0..ups {
                relative.push("..");
            }
            relative.push(rest);
            return relative.to_string_lossy().replace('\\', "/");
        }
        match ancestor.parent() {
            Some(parent) => {
                ancestor = parent;
                ups += 1;
            }
            None => return target.to_string_lossy().into_owned(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths() {
        let r = relative_path(Path::new("/a/b"), Path::new("/a/b/c/m.obj"));
        assert_eq!(r, "c/m.obj");
        let r = relative_path(Path::new("/a/b"), Path::new("/a/x/m.obj"));
        assert_eq!(r, "../x/m.obj");
    }

    #[test]
    fn hash_is_stable() {
        assert_eq!(content_hash(b""), "fnv1a64:cbf29ce484222325");
        assert_ne!(content_hash(b"a"), content_hash(b"b"));
    }

    #[test]
    fn a_hand_written_session_needs_only_mesh_and_version() {
        let file: SessionFile =
            serde_json::from_str(r#"{"version": 1, "mesh": "m.obj", "later_key": 3}"#).unwrap();
        assert_eq!(file.method, Method::Lscm);
        assert!(file.options.pack);
        assert!(file.view.is_none());
    }
}
