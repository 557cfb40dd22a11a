//! Parametrization methods, one per file, each on one disk-topology chart.
//!
//! Every method takes the chart as a [`TriMesh`] with its [`Topology`] and returns per-vertex
//! UVs with [`Diagnostics`]: the time of each stage, the solver's residual, the pins used.

pub mod abf;
pub mod arap;
pub mod boundary;
pub mod fixed_boundary;
mod flat_triangles;
pub mod lscm;
mod lscm_boundary;
pub mod slim;
pub mod spectral_conformal;

use std::time::Instant;

use glam::DVec2;

pub use boundary::{BoundaryShape, BoundarySpacing};
pub use fixed_boundary::{fixed_boundary, harmonic, mean_value, tutte};
pub use lscm::{LscmSolver, lscm};
pub use spectral_conformal::spectral_conformal;

use crate::linalg::SolveError;
use crate::mesh::{ChartVertexId, Topology, TriMesh};

/// A vertex held at a UV position. `V` says which numbering the vertex is in: a method's pins
/// are the chart's own ([`ChartVertexId`], the default); the user's are the input mesh's
/// ([`crate::mesh::VertexId`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pin<V = ChartVertexId> {
    pub vertex: V,
    pub uv: DVec2,
}

/// One accepted iterate of an iterative method, as its stream reports it.
#[derive(Clone, Copy, Debug)]
pub struct Iterate<'a> {
    /// 1 for the first iteration.
    pub iteration: usize,
    pub uvs: &'a [DVec2],
    /// The energy after this iteration, over the chart's area.
    pub energy: f64,
    /// The fraction of the solve's step that was taken (1 for methods without a line search).
    pub step: f64,
    /// Since the method started.
    pub elapsed_ms: f64,
}

/// What a method reports besides the UVs.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Diagnostics {
    /// Building the matrices, in milliseconds.
    pub assembly_ms: f64,
    /// Ordering, symbolic analysis and numeric factorization.
    pub factorization_ms: f64,
    /// Back-substitution (and iterations, for iterative methods).
    pub solve_ms: f64,
    /// Relative residual ‖A x − b‖ / ‖b‖ of the final linear solve (eigen-residual for SCP).
    pub residual: f64,
    /// Iterations of an iterative method (0 for direct ones).
    pub iterations: usize,
    /// The energy after each iteration of an iterative method, over the chart's area.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub energies: Vec<f64>,
    /// The fraction of each iteration's step that its line search took.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub steps: Vec<f64>,
    /// The time of each iteration, in milliseconds.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub iteration_ms: Vec<f64>,
    /// Edges with a negative cotan weight (harmonic only): where a flip may occur.
    pub negative_cotan_weights: usize,
    /// Pins the solve used (LSCM), in chart vertex numbering.
    pub pins: Vec<Pin>,
    /// True when the pins were chosen automatically because the user gave fewer than two.
    pub automatic_pins: bool,
    /// Anything else worth telling the user.
    pub notes: Vec<String>,
}

/// UVs per chart vertex and how they were obtained.
#[derive(Clone, Debug)]
pub struct ParamResult {
    pub uvs: Vec<DVec2>,
    pub diagnostics: Diagnostics,
}

#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    #[error("the chart is not a disk: {0}; cut it with seams first")]
    NotADisk(String),
    #[error("the chart has no faces")]
    Empty,
    #[error("pin on vertex {vertex}, but the chart has {count} vertices")]
    PinOutOfRange { vertex: u32, count: usize },
    #[error("pin on vertex {0} is given twice")]
    DuplicatePin(u32),
    #[error(
        "all {0} pins of the chart lie at the same UV position, which would collapse it to a \
         point; move at least one pin elsewhere"
    )]
    CoincidentPins(usize),
    #[error("the start map cannot be used: {0}")]
    BadStart(String),
    #[error(
        "it has no area: all its triangles are degenerate (collinear or collapsed vertices), so \
         there is nothing to flatten; remove them or fix the geometry"
    )]
    NoArea,
    #[error(
        "its system cannot be factorized: {count} of its triangles are slivers, thinner than \
         1e-6 of their longest edge (the first is face {first_face}), and their cotangent \
         weights swamp the others' in floating point; remove or repair the slivers, or use \
         the harmonic, Tutte or ARAP method for this mesh"
    )]
    Slivers { count: usize, first_face: u32 },
    #[error(
        "its triangles with area form {parts} parts, held together only by triangles with no \
         area (collapsed or collinear corners; the first is face {first_face}), so nothing \
         fixes one part's place against another's; remove those triangles or merge their \
         coincident vertices, or cut the chart there (`--seams charts` does)"
    )]
    JoinedByNoArea { parts: usize, first_face: u32 },
    #[error(transparent)]
    Solve(#[from] SolveError),
}

/// Checks that a chart is one disk and returns its boundary loop.
pub(crate) fn disk_boundary<'a>(
    mesh: &TriMesh,
    topology: &'a Topology,
) -> Result<&'a [u32], ParamError> {
    if mesh.face_count() == 0 {
        return Err(ParamError::Empty);
    }
    match topology.components.as_slice() {
        [single] if single.is_disk() => Ok(&topology.boundary_loops[0]),
        [single] => Err(ParamError::NotADisk(
            single.why_not_disk().unwrap_or_default(),
        )),
        many => Err(ParamError::NotADisk(format!(
            "it has {} connected pieces",
            many.len()
        ))),
    }
}

/// Checks the chart and the start map of an iterative method: a disk, and a finite UV for
/// every vertex.
pub(crate) fn check_start(
    mesh: &TriMesh,
    topology: &Topology,
    start: &[DVec2],
) -> Result<(), ParamError> {
    disk_boundary(mesh, topology)?;
    if start.len() != mesh.vertex_count() || start.iter().any(|uv| !uv.is_finite()) {
        return Err(ParamError::BadStart(
            "the start map must give every vertex a finite UV".into(),
        ));
    }
    Ok(())
}

/// The factor that scales `uvs` to the surface's area (their unsigned UV area times its
/// square is the 3D area); not finite when the UVs have no area.
pub fn surface_area_scale(mesh: &TriMesh, uvs: &[DVec2]) -> f64 {
    let uv_area: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| uvs[v as usize]);
            0.5 * (b - a).perp_dot(c - a).abs()
        })
        .sum();
    (mesh.total_area() / uv_area).sqrt()
}

/// Boundary half-edges `(i, j)` in face orientation, from the boundary loops.
pub(crate) fn boundary_half_edges(topology: &Topology) -> Vec<(u32, u32)> {
    topology
        .boundary_loops
        .iter()
        .flat_map(|lp| (0..lp.len()).map(move |k| (lp[k], lp[(k + 1) % lp.len()])))
        .collect()
}

/// Triangles that `uvs` fold or collapse: signed area zero, or of the sign opposite to the
/// layout's (a mirrored layout is not folded).
pub fn folded_triangles(mesh: &TriMesh, uvs: &[DVec2]) -> usize {
    let orientation = if flat_triangles::is_mirrored(mesh, uvs) {
        -1.0
    } else {
        1.0
    };
    mesh.triangles
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| uvs[v as usize]);
            orientation * (b - a).perp_dot(c - a) <= 0.0
        })
        .count()
}

/// Milliseconds since `start`.
pub(crate) fn elapsed_ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

/// Relative residual of `A x = b` given the full (symmetric or not) triplets of `A`.
pub(crate) fn relative_residual(triplets: &[(u32, u32, f64)], x: &[f64], b: &[f64]) -> f64 {
    let mut r: Vec<f64> = b.iter().map(|v| -v).collect();
    for &(row, col, value) in triplets {
        r[row as usize] += value * x[col as usize];
    }
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    norm(&r) / norm(b).max(1e-300)
}
