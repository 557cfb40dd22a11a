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

use super::{Method, SeamChoice, Settings};
use crate::distortion::Measure;
use crate::mesh::{SurfaceWithAttributes, Topology, TriMesh};
use crate::pack::PackOptions;
use crate::param::{BoundaryShape, BoundarySpacing, Pin};
use crate::unwrap::island_moves::{Affine2, IslandMove};
use crate::unwrap::kept_uvs::{KeptFace, KeptUvs};

/// The version this uvlab writes. Version 1 (method at the top level, flat options) is still
/// read.
pub const VERSION: u32 = 2;
/// The name a session uses for the editor's built-in mesh.
pub const BUILTIN_MESH: &str = "builtin:mug.obj";
/// Largest session file read: sessions are small, and a larger file is not one.
pub const MAX_SESSION_BYTES: u64 = 256 << 20;

/// The cameras and the look, as the editor left them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SessionView {
    pub target: [f32; 3],
    pub distance: f32,
    pub yaw: f32,
    pub pitch: f32,
    pub uv_center: [f32; 2],
    pub uv_half_height: f32,
    /// The shading's name (`checker`, `heatmap`, …; the renderer's names), if saved.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shading: Option<String>,
    /// The heatmap's measure.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measure: Option<Measure>,
    /// A fixed heatmap range `[low, high]` shared by every method (absent: automatic).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fixed_range: Option<[f64; 2]>,
    /// Pattern repeats per unit of UV.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pattern_scale: Option<f32>,
}

/// The file as stored (version 2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionFile {
    pub version: u32,
    pub mesh: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_hash: Option<String>,
    /// Hand seams as vertex pairs (used when `options.seams` is `edges`).
    #[serde(default)]
    pub seams: Vec<[u32; 2]>,
    #[serde(default)]
    pub pins: Vec<(u32, f64, f64)>,
    /// Islands moved by hand: a face of each (its three vertices) and the map from the chart
    /// as solved to the chart as shown.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub moves: Vec<SessionMove>,
    /// Faces whose UVs are kept as given (what "unwrap selected" left): a face (its three
    /// vertices) and the UVs of those vertices on it, in the same order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub kept: Vec<SessionKept>,
    /// Everything else that determines the layout: the serde form of [`Settings`].
    #[serde(default)]
    pub options: Settings,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<SessionView>,
}

/// An island moved by hand, as a session stores it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionMove {
    /// The vertices of one of the island's faces (in the mesh file's order), in the face's
    /// order.
    pub face: [u32; 3],
    /// `[[a, b, c], [d, e, f]]`: `(u, v) ↦ (a u + b v + c, d u + e v + f)`.
    pub transform: [[f64; 3]; 2],
    /// Held where it was shown, not placed by the user (`IslandMove::held`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub held: bool,
}

/// A face whose UVs are kept, as a session stores it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionKept {
    /// The face's vertices (in the mesh file's order), in the face's order.
    pub face: [u32; 3],
    /// The UV of each of those vertices on this face.
    pub uvs: [[f64; 2]; 3],
}

/// Version 1's options, read and turned into [`Settings`].
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(default)]
struct OptionsV1 {
    boundary: BoundaryShape,
    spacing: BoundarySpacing,
    seam_mode: SeamModeV1,
    sharp_angle: f64,
    pack: bool,
    margin: f64,
    texture_size: u32,
}

impl Default for OptionsV1 {
    fn default() -> Self {
        let pack = PackOptions::default();
        Self {
            boundary: BoundaryShape::default(),
            spacing: BoundarySpacing::default(),
            seam_mode: SeamModeV1::Edges,
            sharp_angle: 60.0,
            pack: true,
            margin: pack.margin_texels,
            texture_size: pack.texture_size,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum SeamModeV1 {
    #[default]
    Edges,
    Auto,
    Charts,
    Sharp,
}

/// A version-1 file.
#[derive(Clone, Debug, Deserialize)]
struct SessionFileV1 {
    mesh: String,
    #[serde(default)]
    mesh_hash: Option<String>,
    #[serde(default)]
    seams: Vec<[u32; 2]>,
    #[serde(default)]
    pins: Vec<(u32, f64, f64)>,
    #[serde(default)]
    method: Method,
    #[serde(default)]
    options: OptionsV1,
    #[serde(default)]
    view: Option<SessionView>,
}

impl SessionFileV1 {
    fn into_current(self) -> SessionFile {
        let o = self.options;
        let seams = match o.seam_mode {
            SeamModeV1::Edges => SeamChoice::Edges { edges: Vec::new() },
            SeamModeV1::Auto => SeamChoice::Auto,
            SeamModeV1::Charts => SeamChoice::Charts(Default::default()),
            SeamModeV1::Sharp => SeamChoice::Sharp {
                angle: o.sharp_angle,
            },
        };
        SessionFile {
            version: VERSION,
            mesh: self.mesh,
            mesh_hash: self.mesh_hash,
            seams: self.seams,
            pins: self.pins,
            moves: Vec::new(),
            kept: Vec::new(),
            options: Settings {
                method: self.method,
                boundary: o.boundary,
                spacing: o.spacing,
                seams,
                pack: o.pack.then_some(PackOptions {
                    margin_texels: o.margin,
                    texture_size: o.texture_size,
                    allow_rotation: true,
                    keep_chart_scale: false,
                }),
                pins: Vec::new(),
                iterative: Default::default(),
                moves: Vec::new(),
                kept: Default::default(),
            },
            view: self.view,
        }
    }
}

/// Why a session's text could not be read.
#[derive(Debug)]
pub enum ParseFailure {
    /// Not JSON, or not a session's fields.
    Syntax(serde_json::Error),
    /// A version this uvlab does not read.
    Version(u32),
}

/// Parses a session file's text, of any version this uvlab reads.
pub fn parse(text: &str) -> Result<SessionFile, ParseFailure> {
    #[derive(Deserialize)]
    struct Version {
        version: u32,
    }
    let version = serde_json::from_str::<Version>(text)
        .map_err(ParseFailure::Syntax)?
        .version;
    match version {
        1 => serde_json::from_str::<SessionFileV1>(text)
            .map(SessionFileV1::into_current)
            .map_err(ParseFailure::Syntax),
        VERSION => {
            let mut value: serde_json::Value =
                serde_json::from_str(text).map_err(ParseFailure::Syntax)?;
            // Without a seam choice, a session means its listed seams (then the needed cuts),
            // as version 1 did; with no seams listed that is the same as `auto`.
            if let Some(object) = value.as_object_mut() {
                let options = object
                    .entry("options")
                    .or_insert_with(|| serde_json::json!({}));
                if let Some(options) = options.as_object_mut() {
                    options
                        .entry("seams")
                        .or_insert_with(|| serde_json::json!({"mode": "edges"}));
                }
            }
            serde_json::from_value::<SessionFile>(value).map_err(ParseFailure::Syntax)
        }
        other => Err(ParseFailure::Version(other)),
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error("{}: cannot read the session: {cause}", path.display())]
    Read {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error("{}: not a valid session file: {cause}", path.display())]
    Parse {
        path: PathBuf,
        cause: serde_json::Error,
    },
    #[error("{}: session version {found}, but this uvlab reads versions 1 to {VERSION}", path.display())]
    Version { path: PathBuf, found: u32 },
    #[error("{}: its mesh: {cause}", path.display())]
    Mesh {
        path: PathBuf,
        cause: crate::io::LoadError,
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
    #[error("{}: pin {index} has a UV that is not a finite number within ±1e6", path.display())]
    PinNotFinite { path: PathBuf, index: usize },
    #[error(
        "{}: island move {index} names the face ({a}, {b}, {c}), which the mesh does not have",
        path.display()
    )]
    MoveNotAFace {
        path: PathBuf,
        index: usize,
        a: u32,
        b: u32,
        c: u32,
    },
    #[error(
        "{}: kept face {index} names the face ({a}, {b}, {c}), which the mesh does not have",
        path.display()
    )]
    KeptNotAFace {
        path: PathBuf,
        index: usize,
        a: u32,
        b: u32,
        c: u32,
    },
    #[error("{}: {cause}", path.display())]
    Settings {
        path: PathBuf,
        cause: super::SettingsError,
    },
    #[error("{}: cannot write the session: {cause}", path.display())]
    Write {
        path: PathBuf,
        cause: std::io::Error,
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
    let text = crate::io::read_text_capped(path, MAX_SESSION_BYTES).map_err(|cause| {
        SessionError::Read {
            path: path.to_path_buf(),
            cause,
        }
    })?;
    let file = match parse(&text) {
        Ok(file) => file,
        Err(ParseFailure::Version(found)) => {
            return Err(SessionError::Version {
                path: path.to_path_buf(),
                found,
            });
        }
        Err(ParseFailure::Syntax(cause)) => {
            return Err(SessionError::Parse {
                path: path.to_path_buf(),
                cause,
            });
        }
    };
    let (mesh_path, surface, bytes) = if file.mesh == BUILTIN_MESH {
        let bytes = crate::io::BUILTIN_MUG_OBJ;
        let surface = crate::io::obj_from_bytes(bytes).expect("the built-in mesh is valid");
        (None, surface, bytes.to_vec())
    } else {
        let base = path.parent().unwrap_or(Path::new("."));
        let mesh_path = base.join(&file.mesh);
        let bytes = std::fs::read(&mesh_path).unwrap_or_default();
        let surface = crate::io::load(&mesh_path).map_err(|cause| SessionError::Mesh {
            path: path.to_path_buf(),
            cause,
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
    // As every caller does: duplicate faces are dropped, with a warning.
    let (surface, topology) = super::pipeline::prepare(surface);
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
    let mut settings = file.options.clone();
    if let SeamChoice::Edges { edges } = &mut settings.seams {
        edges.clear();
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
    }
    settings.pins = Vec::with_capacity(file.pins.len());
    for (index, &(vertex, u, v)) in file.pins.iter().enumerate() {
        if vertex as usize >= mesh.vertex_count() {
            return Err(SessionError::PinOutOfRange {
                path: path.to_path_buf(),
                index,
                vertex,
                count: mesh.vertex_count(),
            });
        }
        let ok = |x: f64| x.is_finite() && x.abs() <= super::settings::MAX_PIN_COORDINATE;
        if !(ok(u) && ok(v)) {
            return Err(SessionError::PinNotFinite {
                path: path.to_path_buf(),
                index,
            });
        }
        settings.pins.push(Pin {
            vertex: crate::mesh::VertexId(vertex),
            uv: glam::DVec2::new(u, v),
        });
    }
    settings.moves = Vec::with_capacity(file.moves.len());
    for (index, m) in file.moves.iter().enumerate() {
        let [a, b, c] = m.face;
        let face = find_face(mesh, topology, m.face).ok_or(SessionError::MoveNotAFace {
            path: path.to_path_buf(),
            index,
            a,
            b,
            c,
        })?;
        settings.moves.push(IslandMove {
            face,
            transform: Affine2(m.transform),
            held: m.held,
        });
    }
    settings.moves.sort_by_key(|m| m.face);
    let mut kept = Vec::with_capacity(file.kept.len());
    for (index, k) in file.kept.iter().enumerate() {
        let [a, b, c] = k.face;
        let face = find_face(mesh, topology, k.face).ok_or(SessionError::KeptNotAFace {
            path: path.to_path_buf(),
            index,
            a,
            b,
            c,
        })?;
        // The face may be stored from another of its corners: UVs go with their vertices.
        let corners = mesh.triangles[face as usize];
        let uvs = corners.map(|v| {
            let i = k.face.iter().position(|&x| x == v).unwrap_or(0);
            glam::DVec2::from_array(k.uvs[i])
        });
        kept.push(KeptFace { face, uvs });
    }
    settings.kept = KeptUvs::new(kept);
    settings
        .validate()
        .map_err(|cause| SessionError::Settings {
            path: path.to_path_buf(),
            cause,
        })?;
    Ok(settings)
}

/// The face with the vertices `[a, b, c]` in this order (up to a rotation).
fn find_face(mesh: &TriMesh, topology: &Topology, [a, b, c]: [u32; 3]) -> Option<u32> {
    if a as usize >= mesh.vertex_count() {
        return None;
    }
    topology.vertex_faces(a).iter().copied().find(|&f| {
        let t = mesh.triangles[f as usize];
        (0..3).any(|k| t[k] == a && t[(k + 1) % 3] == b && t[(k + 2) % 3] == c)
    })
}

/// The session of `settings` on the mesh at `mesh_path` (`None`: the built-in mesh), to be
/// saved at `session_path`.
pub fn describe(
    session_path: &Path,
    mesh_path: Option<&Path>,
    settings: &Settings,
    surface: &TriMesh,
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
    let seams = settings
        .seams
        .edges()
        .iter()
        .map(|&e| topology.edges[e as usize])
        .collect();
    SessionFile {
        version: VERSION,
        mesh,
        mesh_hash,
        seams,
        pins: settings
            .pins
            .iter()
            .map(|p| (p.vertex.0, p.uv.x, p.uv.y))
            .collect(),
        moves: settings
            .moves
            .iter()
            .map(|m| SessionMove {
                face: surface.triangles[m.face as usize],
                transform: m.transform.0,
                held: m.held,
            })
            .collect(),
        kept: settings
            .kept
            .faces()
            .iter()
            .map(|k| SessionKept {
                face: surface.triangles[k.face as usize],
                uvs: k.uvs.map(|uv| uv.to_array()),
            })
            .collect(),
        options: settings.clone(),
        view,
    }
}

/// Writes the session atomically (a temporary file, then a rename).
pub fn save(path: &Path, file: &SessionFile) -> Result<(), SessionError> {
    let mut text = serde_json::to_string_pretty(file).expect("sessions serialize");
    text.push('\n');
    crate::io::write_atomically(path, text.as_bytes()).map_err(|cause| SessionError::Write {
        path: path.to_path_buf(),
        cause,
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
        let file = parse(r#"{"version": 2, "mesh": "m.obj", "later_key": 3}"#).unwrap();
        let expected = Settings {
            seams: SeamChoice::Edges { edges: vec![] },
            ..Default::default()
        };
        assert_eq!(file.options, expected);
        assert!(file.view.is_none());
    }

    #[test]
    fn version_one_reads_into_the_same_settings() {
        let text = r#"{"version": 1, "mesh": "m.obj", "method": "harmonic",
            "options": {"boundary": "square", "seam_mode": "sharp", "sharp_angle": 45,
                        "pack": true, "margin": 2, "texture_size": 512}}"#;
        let file = parse(text).unwrap();
        assert_eq!(file.version, VERSION);
        let o = &file.options;
        assert_eq!(o.method, Method::Harmonic);
        assert_eq!(o.boundary, BoundaryShape::Square);
        assert_eq!(o.seams, SeamChoice::Sharp { angle: 45.0 });
        let pack = o.pack.unwrap();
        assert_eq!((pack.margin_texels, pack.texture_size), (2.0, 512));
        // Version 1 without a seam mode meant "the listed edges, then what is needed".
        let bare = parse(r#"{"version": 1, "mesh": "m.obj"}"#).unwrap();
        assert_eq!(bare.options.seams, SeamChoice::Edges { edges: vec![] });
    }
}
