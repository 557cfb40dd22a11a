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
    Read(std::io::Error),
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
#[error("{}: {kind}", normalized_path(path).display())]
pub struct LoadError {
    pub path: PathBuf,
    pub kind: LoadErrorKind,
}

#[derive(Debug, thiserror::Error)]
pub enum SaveError {
    #[error("{}: cannot write the file: {cause}", path.display())]
    Write {
        path: PathBuf,
        cause: std::io::Error,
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
    let bytes = read_capped(path, MAX_MESH_BYTES).map_err(|e| with_path(LoadErrorKind::Read(e)))?;
    from_bytes(format, path, &bytes).map_err(with_path)
}

/// Reads a mesh file's `bytes` in `format` (a glTF's external buffers are looked up beside
/// `path`), with non-finite normals and UVs dropped: what [`load`] does once it has the bytes.
pub fn from_bytes(
    format: Format,
    path: &Path,
    bytes: &[u8],
) -> Result<SurfaceWithAttributes, LoadErrorKind> {
    if bytes.is_empty() {
        return Err(LoadErrorKind::Empty);
    }
    let result = match format {
        Format::Obj => obj_from_bytes(bytes),
        Format::Gltf | Format::Glb => gltf::load(path, bytes),
    };
    result.map(SurfaceWithAttributes::without_non_finite_attributes)
}

/// Loads OBJ from memory (the embedded default mesh, tests).
pub fn obj_from_bytes(bytes: &[u8]) -> Result<SurfaceWithAttributes, LoadErrorKind> {
    if bytes.is_empty() {
        return Err(LoadErrorKind::Empty);
    }
    if let Some(nul) = bytes.iter().position(|&b| b == 0) {
        return Err(LoadErrorKind::NotText(nul));
    }
    // A UTF-8 byte-order mark (some Windows tools write one) is not part of the first line.
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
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
    write_atomically(path, &bytes).map_err(|cause| SaveError::Write {
        path: path.to_path_buf(),
        cause,
    })
}

/// `path` with `.` and `..` resolved lexically, for messages and titles: `a/../b/./m.obj` is
/// `b/m.obj`. A `..` that climbs above the start is kept (`../m.obj`).
pub fn normalized_path(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut parts: Vec<Component> = Vec::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => match parts.last() {
                Some(Component::Normal(_)) => {
                    parts.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => parts.push(component),
            },
            other => parts.push(other),
        }
    }
    if parts.is_empty() {
        return PathBuf::from(".");
    }
    parts.iter().collect()
}

/// Largest mesh file read (OBJ, glTF, GLB): far above any real scan, far below what would
/// exhaust memory.
pub const MAX_MESH_BYTES: u64 = 4 << 30;
/// Largest pins or seams file read.
pub const MAX_LIST_BYTES: u64 = 256 << 20;

/// Reads a whole regular file of at most `max_bytes`. Devices, FIFOs and folders are refused
/// (`/dev/zero` would be read until memory runs out), and so is a larger file, with the limit
/// named.
pub fn read_capped(path: &Path, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    let metadata = std::fs::metadata(path)?;
    if !metadata.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a folder, device or pipe); give a file",
        ));
    }
    let too_large = || {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "the file is larger than uvlab reads ({} MiB)",
                max_bytes >> 20
            ),
        )
    };
    if metadata.len() > max_bytes {
        return Err(too_large());
    }
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    // The file may grow while it is read: never read past the cap.
    std::fs::File::open(path)?
        .take(max_bytes + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large());
    }
    Ok(bytes)
}

/// The first `length` bytes of a regular file (fewer if it is shorter): a glTF buffer, which
/// may sit in a longer file. Devices, FIFOs and folders are refused as by [`read_capped`].
pub fn read_prefix(path: &Path, length: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    if !std::fs::metadata(path)?.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a folder, device or pipe); give a file",
        ));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(length)
        .read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// [`read_capped`], as UTF-8 text (a byte-order mark at the start is dropped).
pub fn read_text_capped(path: &Path, max_bytes: u64) -> std::io::Result<String> {
    let bytes = read_capped(path, max_bytes)?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    String::from_utf8(bytes.to_vec()).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte near byte {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Writes `bytes` to a temporary file in the target's folder, then renames it over the target.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = path.with_file_name(format!(".{file_name}.uvlab-tmp"));
    // The rename would replace a read-only file (and make it writable): refuse instead.
    let existing = std::fs::metadata(path).ok();
    if let Some(metadata) = &existing
        && metadata.permissions().readonly()
    {
        return Err(std::io::Error::new(
            std::io::ErrorKind::PermissionDenied,
            "the file is read-only; save under another name",
        ));
    }
    std::fs::write(&temporary, bytes)?;
    if let Some(metadata) = existing {
        // The new file keeps the old one's permissions.
        let _ = std::fs::set_permissions(&temporary, metadata.permissions());
    }
    std::fs::rename(&temporary, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&temporary);
    })?;
    if let Some(folder) = path.parent() {
        remove_stale_temporaries(folder);
    }
    Ok(())
}

/// A temporary file this old is left from a write that was killed: no write takes this long.
const STALE_TEMPORARY: std::time::Duration = std::time::Duration::from_secs(600);

/// Removes the `.NAME.uvlab-tmp` files that killed writes left in `folder` (only ours, by name,
/// and only stale ones, so a write running in another process keeps its file).
fn remove_stale_temporaries(folder: &Path) {
    let folder = if folder.as_os_str().is_empty() {
        Path::new(".")
    } else {
        folder
    };
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if !(name.starts_with('.') && name.ends_with(".uvlab-tmp")) {
            continue;
        }
        let stale = entry
            .metadata()
            .and_then(|m| m.modified())
            .ok()
            .and_then(|modified| modified.elapsed().ok())
            .is_some_and(|age| age > STALE_TEMPORARY);
        if stale {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_normalized_lexically() {
        let n = |p: &str| normalized_path(Path::new(p)).display().to_string();
        assert_eq!(n("a/../../b/./m.obj"), "../b/m.obj");
        assert_eq!(n("./a/b/../m.obj"), "a/m.obj");
        assert_eq!(n("/x/../y/m.obj"), "/y/m.obj");
        assert_eq!(n("/../m.obj"), "/m.obj");
        assert_eq!(n("."), ".");
    }

    #[test]
    fn a_write_removes_what_killed_writes_left_behind() {
        let dir = tempfile::tempdir().unwrap();
        let stale = dir.path().join(".old.obj.uvlab-tmp");
        let fresh = dir.path().join(".running.obj.uvlab-tmp");
        let other = dir.path().join("notes.txt");
        for path in [&stale, &fresh, &other] {
            std::fs::write(path, b"x").unwrap();
        }
        let an_hour_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
        for path in [&stale, &other] {
            std::fs::File::options()
                .write(true)
                .open(path)
                .unwrap()
                .set_modified(an_hour_ago)
                .unwrap();
        }
        write_atomically(&dir.path().join("out.obj"), b"new").unwrap();
        assert!(!stale.exists(), "a stale temporary file is removed");
        assert!(
            fresh.exists(),
            "a recent one may be another write's, and stays"
        );
        assert!(other.exists(), "files that are not ours stay");
        assert_eq!(std::fs::read(dir.path().join("out.obj")).unwrap(), b"new");
    }

    #[test]
    fn a_byte_order_mark_keeps_the_first_vertex() {
        let surface = obj_from_bytes(b"\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        assert_eq!(surface.mesh.vertex_count(), 3);
        assert_eq!(surface.mesh.face_count(), 1);
    }

    #[test]
    fn devices_and_oversized_files_are_refused() {
        let error = read_capped(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert!(error.to_string().contains("not a regular file"), "{error}");
        let dir = tempfile::tempdir().unwrap();
        let big = dir.path().join("big.txt");
        std::fs::write(&big, vec![b'x'; 2048]).unwrap();
        let error = read_capped(&big, 1024).unwrap_err();
        assert!(error.to_string().contains("larger than"), "{error}");
    }
}
