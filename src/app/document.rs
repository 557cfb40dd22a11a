//! The open document: a mesh as the app holds it, with its topology and findings, and the
//! file-name rules for saving it (suggested names, the `.orig` copy kept before a save over it).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::io;
use crate::mesh::{SurfaceWithAttributes, Topology, TriMesh, ValidationReport};

use super::DEFAULT_MESH_NAME;
use super::DEFAULT_MESH_OBJ;

/// A mesh as the app holds it: the loaded surface and what is derived from it.
pub struct Document {
    pub name: String,
    /// Where it was loaded from (none for the built-in mesh).
    pub path: Option<PathBuf>,
    /// Shared with the solver thread.
    pub mesh: Arc<TriMesh>,
    /// Normals per corner from the file, carried through to export.
    pub corner_normals: Option<Vec<glam::DVec3>>,
    /// UVs per corner from the file, if it had them (Edit → Use the file's UVs keeps them).
    pub file_uvs: Option<Vec<glam::DVec2>>,
    /// What the loader noticed (and duplicate faces dropped).
    pub warnings: Vec<String>,
    pub topology: Arc<Topology>,
    pub report: ValidationReport,
    /// The user agreed to save over the opened mesh (asked once per document).
    pub overwrite_confirmed: bool,
    /// The file the mesh was opened from; `path` follows "Save as".
    pub source: Option<PathBuf>,
}

impl Document {
    /// Whether `path` is the file this document was opened from.
    pub fn is_source(&self, path: &Path) -> bool {
        let canonical = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
        self.source
            .as_deref()
            .is_some_and(|source| canonical(source) == canonical(path))
    }
}

impl Document {
    pub fn new(name: String, path: Option<PathBuf>, surface: SurfaceWithAttributes) -> Self {
        let (surface, topology) = crate::unwrap::pipeline::prepare(surface);
        let report = ValidationReport::check(&surface.mesh, &topology);
        Self {
            name,
            mesh: Arc::new(surface.mesh),
            corner_normals: surface.corner_normals,
            file_uvs: surface.corner_uvs,
            warnings: surface.warnings,
            topology: Arc::new(topology),
            report,
            overwrite_confirmed: false,
            source: path.clone(),
            path,
        }
    }

    pub fn default_mesh() -> Self {
        let surface = crate::io::obj_from_bytes(DEFAULT_MESH_OBJ)
            .expect("the embedded default mesh is valid OBJ (checked by a test)");
        Self::new(DEFAULT_MESH_NAME.to_string(), None, surface)
    }

    pub fn load(path: &Path) -> Result<Self, io::LoadError> {
        let surface = io::load(path)?;
        Ok(Self::new(
            io::normalized_path(path).display().to_string(),
            Some(path.to_path_buf()),
            surface,
        ))
    }
}

/// Before the first save over an opened mesh: a copy of it beside it, `NAME.orig.EXT`, unless
/// one is there already.
pub(super) fn keep_original(path: &Path) -> Result<(), String> {
    let (Some(stem), Some(extension)) = (path.file_stem(), path.extension()) else {
        return Ok(());
    };
    let backup = path.with_file_name(format!(
        "{}.orig.{}",
        stem.to_string_lossy(),
        extension.to_string_lossy()
    ));
    if backup.exists() || !path.exists() {
        return Ok(());
    }
    std::fs::copy(path, &backup).map(|_| ()).map_err(|e| {
        format!(
            "{}: cannot keep a copy of the original ({e}); nothing was overwritten. Use Save as.",
            io::normalized_path(&backup).display()
        )
    })
}

pub(super) fn suggested_name(document: &Document, extension: &str) -> String {
    let stem = document
        .path
        .as_deref()
        .and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "mug".into());
    format!("{stem}_uv.{extension}")
}
