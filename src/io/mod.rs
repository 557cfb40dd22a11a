//! Reading and writing mesh files: OBJ, glTF and GLB, chosen by the file's extension.
//!
//! Every error names the file, the element and what to do; no user file can panic the loader.
//! Saving writes a temporary file beside the target and renames it, so a crash mid-save never
//! leaves a broken file behind.

pub mod gltf;
pub mod obj;
pub mod pins;
pub mod seams_file;
pub mod uv_axis;

use std::path::{Path, PathBuf};

use glam::{DVec2, DVec3};

use crate::mesh::{SurfaceWithAttributes, TriMesh};

/// What went wrong while loading, without the path (see [`LoadError`]).
#[derive(Debug, thiserror::Error)]
pub enum LoadErrorKind {
    #[error("cannot read the file: {0}")]
    Read(#[from] std::io::Error),
    #[error("the file is empty")]
    Empty,
    #[error(
        "this is not a text file (it has a NUL byte or invalid UTF-8 near byte {0}); an OBJ file is text"
    )]
    NotText(usize),
    #[error("unknown file type '{0}': uvlab reads .obj, .gltf and .glb")]
    UnknownFormat(String),
    #[error("{0}")]
    Invalid(String),
}

/// A loading error with the file it concerns. Displays as `path: what is wrong`.
#[derive(Debug, thiserror::Error)]
#[error("{}: {kind}", path.display())]
pub struct LoadError {
    pub path: PathBuf,
    pub kind: LoadErrorKind,
}

#[derive(Debug, thiserror::Error)]
pub enum SaveError {
    #[error("{}: cannot write the file: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: unknown file type: uvlab writes .obj, .gltf and .glb", path.display())]
    UnknownFormat { path: PathBuf },
}

/// What an exporter writes: the mesh and, optionally, per-corner UVs (with the chart of each
/// face, so that a vertex gets one UV per chart it belongs to) and per-corner normals.
#[derive(Clone, Copy, Debug)]
pub struct ExportData<'a> {
    pub mesh: &'a TriMesh,
    pub corner_uvs: Option<&'a [DVec2]>,
    pub face_charts: Option<&'a [u32]>,
    pub corner_normals: Option<&'a [DVec3]>,
}

impl<'a> ExportData<'a> {
    pub fn mesh_only(mesh: &'a TriMesh) -> Self {
        Self {
            mesh,
            corner_uvs: None,
            face_charts: None,
            corner_normals: None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Obj,
    Gltf,
    Glb,
}

impl Format {
    pub fn from_path(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "obj" => Some(Self::Obj),
            "gltf" => Some(Self::Gltf),
            "glb" => Some(Self::Glb),
            _ => None,
        }
    }
}

/// The editor's built-in mesh: a mug modelled for uvlab (see `assets/README.md`). It lives here,
/// below the app, because sessions may name it (`builtin:mug.obj`).
pub const BUILTIN_MUG_OBJ: &[u8] = include_bytes!("../../assets/mug.obj");

/// Loads a mesh file, choosing the reader by extension.
pub fn load(path: &Path) -> Result<SurfaceWithAttributes, LoadError> {
    let with_path = |kind| LoadError {
        path: path.to_path_buf(),
        kind,
    };
    let format = Format::from_path(path).ok_or_else(|| {
        with_path(LoadErrorKind::UnknownFormat(
            path.extension()
                .map(|e| e.to_string_lossy().into_owned())
                .unwrap_or_default(),
        ))
    })?;
    let bytes = std::fs::read(path).map_err(|e| with_path(LoadErrorKind::Read(e)))?;
    if bytes.is_empty() {
        return Err(with_path(LoadErrorKind::Empty));
    }
    let result = match format {
        Format::Obj => obj_from_bytes(&bytes),
        Format::Gltf | Format::Glb => gltf::load(path),
    };
    result.map_err(with_path)
}

/// Loads OBJ from memory (the embedded default mesh, tests).
pub fn obj_from_bytes(bytes: &[u8]) -> Result<SurfaceWithAttributes, LoadErrorKind> {
    if bytes.is_empty() {
        return Err(LoadErrorKind::Empty);
    }
    if let Some(nul) = bytes.iter().position(|&b| b == 0) {
        return Err(LoadErrorKind::NotText(nul));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| LoadErrorKind::NotText(e.valid_up_to()))?;
    obj::parse(text)
}

/// Writes a mesh file, choosing the writer by extension; atomic (temporary file + rename).
pub fn save(path: &Path, data: &ExportData<'_>) -> Result<(), SaveError> {
    let bytes = match Format::from_path(path) {
        Some(Format::Obj) => obj::write(data).into_bytes(),
        Some(Format::Gltf) => gltf::write_gltf(data),
        Some(Format::Glb) => gltf::write_glb(data),
        None => {
            return Err(SaveError::UnknownFormat {
                path: path.to_path_buf(),
            });
        }
    };
    write_atomically(path, &bytes).map_err(|source| SaveError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `bytes` to a temporary file in the target's folder, then renames it over the target.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = path.with_file_name(format!(".{file_name}.uvlab-tmp"));
    std::fs::write(&temporary, bytes)?;
    std::fs::rename(&temporary, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&temporary);
    })
}
