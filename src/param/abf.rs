//! Angle-based flattening, ABF++.
//!
//! Sheffer, Lévy, Mogilnitsky, Bogomyakov, "ABF++: Fast and Robust Angle Based Flattening",
//! ACM TOG 2005. The unknowns are the UV angles `α` of every corner; they should stay close to
//! the surface's angles `β` (scaled around interior vertices so that they sum to 2π):
//!
//! ```text
//! minimize ½ Σ_c w_c (α_c − β_c)²,  w_c = 1/β_c²,
//! subject to, per triangle t:          Σ_{c ∈ t} α_c = π,
//!            per interior vertex v:    Σ_{c at v} α_c = 2π,
//!                                      Π sin α_next − Π sin α_prev = 0   (the sine law
//!                                      around v: the edges out of v close up).
//! ```
//!
//! Newton steps on the Lagrangian, with the Hessian in the angles taken as `Λ = diag(w)`
//! (ABF++'s simplification). The KKT system `[Λ Jᵀ; J 0]` is reduced twice: `Λ` is diagonal,
//! and so is `J₁ Λ⁻¹ J₁ᵀ` (each angle is in one triangle), leaving a symmetric positive
//! definite system in the two multipliers of each interior vertex, assembled per triangle as
//! `J₂ₜ (Λₜ⁻¹ − Λₜ⁻¹ 1 1ᵀ Λₜ⁻¹ / 1ᵀΛₜ⁻¹1) J₂ₜᵀ`. Its pattern is the vertex graph: analysed once,
//! refactorized each step.
//!
//! The UVs come from the angles by the angle-based LSCM: the conformal energy depends on the
//! triangles' angles only, so LSCM with cotan weights from `α` gives the map whose triangles
//! are closest to similar to the angles found.
//!
//! When Newton does not converge (the constraints' residual stays above [`CONVERGED`]), or a
//! step is not finite, the chart falls back to LSCM on the surface's own angles, and the
//! diagnostics say so.

use std::time::Instant;

use glam::DVec3;

use super::{Diagnostics, Iterate, ParamError, ParamResult, Pin, disk_boundary, elapsed_ms};
use crate::linalg::ordering::vertex_graph_amd;
use crate::linalg::{CholeskyOrdering, SparseCholesky, SparseMatrix, matrix_from_triplets};
use crate::mesh::{NO_EDGE, Topology, TriMesh};

/// The constraints are met once no triangle's or vertex's angle sum, nor any sine-law
/// product, is off by more than this.
pub const CONVERGED: f64 = 1e-9;
/// The smallest target angle (radians): a sliver's weight 1/β² stays finite.
const MIN_ANGLE: f64 = 1e-3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AbfOptions {
    /// Newton steps at most.
    pub iterations: usize,
}

impl Default for AbfOptions {
    fn default() -> Self {
        Self { iterations: 20 }
    }
}

/// The angles ABF++ found, per corner (`angles[face][k]` at corner k).
#[derive(Clone, Debug)]
pub struct AbfAngles {
    pub angles: Vec<[f64; 3]>,
    /// The largest constraint residual after each step (radians, or a sine product).
    pub residuals: Vec<f64>,
    /// Whether the constraints were met within [`CONVERGED`].
    pub converged: bool,
    /// Whether the caller stopped the steps before they converged.
    pub stopped: bool,
}

/// The target angles per corner: the surface's, clamped away from 0 and π and scaled around
/// interior vertices so that they sum to 2π.
fn target_angles(mesh: &TriMesh, interior: &[u32]) -> Vec<[f64; 3]> {
    let corner_angle = |tri: [u32; 3], k: usize| -> f64 {
        let p = tri.map(|v| mesh.positions[v as usize]);
        let (a, b): (DVec3, DVec3) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
        a.angle_between(b)
    };
    let surface: Vec<[f64; 3]> = mesh
        .triangles
        .iter()
        .map(|&tri| [0, 1, 2].map(|k| corner_angle(tri, k)))
        .collect();
    let mut targets: Vec<[f64; 3]> = surface
        .into_iter()
        .map(|a| {
            a.map(|x| {
                if x.is_finite() {
                    x.clamp(MIN_ANGLE, std::f64::consts::PI - MIN_ANGLE)
                } else {
                    1.0
                }
            })
        })
        .collect();
    let mut sums = vec![0.0; mesh.vertex_count()];
    for (tri, angles) in mesh.triangles.iter().zip(&targets) {
        for k in 0..3 {
            sums[tri[k] as usize] += angles[k];
        }
    }
    for (tri, angles) in mesh.triangles.iter().zip(&mut targets) {
        for k in 0..3 {
            let v = tri[k] as usize;
            if interior[v] != u32::MAX && sums[v] > 0.0 {
                angles[k] *= std::f64::consts::TAU / sums[v];
            }
        }
    }
    targets
}

/// One column of the constraint Jacobian `J₂` (an angle): up to three rows (the planar row of
/// its vertex, the sine-law rows of the other two), `u32::MAX` when the vertex is not interior.
type Column = [(u32, f64); 3];

/// A column's non-zero entries (row, value); unused places hold row `u32::MAX`.
fn rows(column: &Column) -> impl Iterator<Item = (u32, f64)> + '_ {
    column.iter().copied().filter(|(row, _)| *row != u32::MAX)
}

/// The unknowns of the Newton iteration and what stays fixed between its steps.
struct Newton<'a> {
    mesh: &'a TriMesh,
    /// Per vertex: its index among the interior vertices, or `u32::MAX` on the boundary.
    interior: Vec<u32>,
    m: usize,
    beta: Vec<[f64; 3]>,
    weight: Vec<[f64; 3]>,
    alpha: Vec<[f64; 3]>,
    lambda_triangle: Vec<f64>,
    lambda_interior: Vec<f64>,
    solver: Option<SparseCholesky>,
    /// The reduced system's pattern and where each step's entries go in it.
    pattern: Option<(SparseMatrix, Vec<u32>)>,
}

/// The constraints at the current angles, and the Jacobian columns they were found with.
struct Constraints {
    columns: Vec<[Column; 3]>,
    triangle: Vec<f64>,
    interior: Vec<f64>,
    /// The largest of them in magnitude.
    worst: f64,
}

impl<'a> Newton<'a> {
    fn new(mesh: &'a TriMesh, topology: &Topology) -> Self {
        let n = mesh.vertex_count();
        let mut on_boundary = vec![false; n];
        for &v in topology.boundary_loops.iter().flatten() {
            on_boundary[v as usize] = true;
        }
        let mut interior = vec![u32::MAX; n];
        let mut count = 0u32;
        for v in 0..n {
            if !on_boundary[v] && !topology.vertex_faces(v as u32).is_empty() {
                interior[v] = count;
                count += 1;
            }
        }
        let m = count as usize;
        let beta = target_angles(mesh, &interior);
        let weight = beta.iter().map(|b| b.map(|x| 1.0 / (x * x))).collect();
        Self {
            mesh,
            m,
            alpha: beta.clone(),
            beta,
            weight,
            lambda_triangle: vec![0.0; mesh.face_count()],
            lambda_interior: vec![0.0; 2 * m],
            interior,
            solver: None,
            pattern: None,
        }
    }

    /// Triangle sums, vertex sums and sine laws at the current angles.
    fn constraints(&self) -> Constraints {
        let (mesh, interior, m, alpha) = (self.mesh, &self.interior, self.m, &self.alpha);
        let sine: Vec<[f64; 3]> = alpha.iter().map(|a| a.map(f64::sin)).collect();
        let mut constraint_interior = vec![0.0; 2 * m];
        for i in 0..m {
            constraint_interior[i] = -std::f64::consts::TAU;
            constraint_interior[m + i] = 1.0;
        }
        let mut prev_product = vec![1.0; m];
        let mut triangle = vec![0.0; mesh.face_count()];
        for (f, tri) in mesh.triangles.iter().enumerate() {
            triangle[f] = alpha[f].iter().sum::<f64>() - std::f64::consts::PI;
            for k in 0..3 {
                let i = interior[tri[k] as usize];
                if i != u32::MAX {
                    constraint_interior[i as usize] += alpha[f][k];
                    constraint_interior[m + i as usize] *= sine[f][(k + 1) % 3];
                    prev_product[i as usize] *= sine[f][(k + 2) % 3];
                }
            }
        }
        for i in 0..m {
            constraint_interior[m + i] -= prev_product[i];
        }
        let worst = triangle
            .iter()
            .chain(&constraint_interior)
            .fold(0.0f64, |worst, c| worst.max(c.abs()));
        Constraints {
            columns: jacobian_columns(mesh, interior, alpha, &sine, m),
            triangle,
            interior: constraint_interior,
            worst,
        }
    }

    /// One Newton step on the angles and multipliers, from the constraints at the current
    /// angles.
    fn step(&mut self, c: Constraints) -> Result<(), ParamError> {
        let faces = self.mesh.face_count();
        let (m, columns) = (self.m, &c.columns);
        // The Lagrangian's gradient in the angles.
        let gradient: Vec<[f64; 3]> = (0..faces)
            .map(|f| {
                [0, 1, 2].map(|k| {
                    let own = self.weight[f][k] * (self.alpha[f][k] - self.beta[f][k]);
                    rows(&columns[f][k]).fold(own + self.lambda_triangle[f], |g, (row, value)| {
                        g + self.lambda_interior[row as usize] * value
                    })
                })
            })
            .collect();
        // r = C − J Λ⁻¹ g, then the reduced system in the interior multipliers.
        let mut r1 = c.triangle;
        let mut rhs = c.interior;
        let first = self.pattern.is_none();
        let mut triplets = Vec::with_capacity(if first { faces * 40 } else { 0 });
        let mut entries = Vec::with_capacity(faces * 40);
        for f in 0..faces {
            let inverse = self.weight[f].map(|w| 1.0 / w);
            let sum: f64 = inverse.iter().sum();
            for k in 0..3 {
                r1[f] -= gradient[f][k] * inverse[k];
                for (row, value) in rows(&columns[f][k]) {
                    rhs[row as usize] -= value * inverse[k] * gradient[f][k];
                }
            }
            // rhs −= J₂ₜ Λₜ⁻¹ 1 · r1ₜ / Σ; matrix += J₂ₜ Mₜ J₂ₜᵀ.
            for k in 0..3 {
                for (row, value) in rows(&columns[f][k]) {
                    rhs[row as usize] -= value * inverse[k] * r1[f] / sum;
                }
            }
            for a in 0..3 {
                for b in 0..3 {
                    let diagonal = if a == b { inverse[a] } else { 0.0 };
                    let reduced = diagonal - inverse[a] * inverse[b] / sum;
                    for (row, va) in rows(&columns[f][a]) {
                        for (col, vb) in rows(&columns[f][b]) {
                            if row >= col {
                                entries.push(va * reduced * vb);
                                if first {
                                    triplets.push((row, col, 0.0));
                                }
                            }
                        }
                    }
                }
            }
        }
        if m > 0 {
            self.solve_reduced(&triplets, &entries, &mut rhs)?;
        }
        let step_interior = rhs;
        for f in 0..faces {
            let inverse = self.weight[f].map(|w| 1.0 / w);
            let applied = |k: usize| -> f64 {
                rows(&columns[f][k])
                    .map(|(row, value)| value * step_interior[row as usize])
                    .sum()
            };
            let coupled: f64 = (0..3).map(|k| inverse[k] * applied(k)).sum();
            let step_triangle = (r1[f] - coupled) / inverse.iter().sum::<f64>();
            self.lambda_triangle[f] += step_triangle;
            for k in 0..3 {
                let step = -(gradient[f][k] + step_triangle + applied(k)) * inverse[k];
                self.alpha[f][k] = (self.alpha[f][k] + step).clamp(0.0, std::f64::consts::PI);
            }
        }
        for (lambda, step) in self.lambda_interior.iter_mut().zip(&step_interior) {
            *lambda += step;
        }
        Ok(())
    }

    /// Solves the reduced system in place. The entries come in the same order every step: the
    /// first step finds where each goes in the pattern (`triplets`), the others only add them.
    fn solve_reduced(
        &mut self,
        triplets: &[(u32, u32, f64)],
        entries: &[f64],
        rhs: &mut [f64],
    ) -> Result<(), ParamError> {
        let m = self.m;
        let (matrix, slots) = self.pattern.get_or_insert_with(|| {
            let matrix = matrix_from_triplets(2 * m, triplets);
            let slots = triplets
                .iter()
                .map(|&(r, c, _)| {
                    let range = matrix.symbolic().col_range(c as usize);
                    let rows = &matrix.symbolic().row_idx()[range.clone()];
                    (range.start + rows.binary_search(&r).expect("in the pattern")) as u32
                })
                .collect::<Vec<u32>>();
            (matrix, slots)
        });
        let values = matrix.val_mut();
        values.fill(0.0);
        for (&slot, value) in slots.iter().zip(entries) {
            values[slot as usize] += value;
        }
        match self.solver.as_mut() {
            Some(solver) => solver.refactor(matrix)?,
            None => {
                let order = vertex_graph_amd(&self.mesh.triangles, &self.interior, m)?
                    .into_iter()
                    .flat_map(|v| [v, m as u32 + v])
                    .collect();
                self.solver = Some(SparseCholesky::new(
                    matrix,
                    CholeskyOrdering::Custom(order),
                )?)
            }
        }
        self.solver
            .as_ref()
            .expect("factorized")
            .solve_in_place(rhs);
        Ok(())
    }
}

/// Hears the angles after a Newton step, the step's number (1 for the first) and the
/// residual it started from; returns `false` to stop.
pub type StepListener<'a> = dyn FnMut(&[[f64; 3]], usize, f64) -> bool + 'a;

/// ABF++'s angles for a disk chart. `on_step` hears the angles after each Newton step, with
/// the step's number and the constraints' residual before it; it returns `false` to stop
/// there (the angles reached are returned, `stopped` set).
pub fn abf_angles(
    mesh: &TriMesh,
    topology: &Topology,
    options: AbfOptions,
    on_step: &mut StepListener,
) -> Result<AbfAngles, ParamError> {
    disk_boundary(mesh, topology)?;
    let mut newton = Newton::new(mesh, topology);
    let mut residuals = Vec::new();
    let (mut converged, mut stopped) = (false, false);
    loop {
        let constraints = newton.constraints();
        let residual = constraints.worst;
        if !residual.is_finite() {
            break;
        }
        residuals.push(residual);
        if residual < CONVERGED {
            converged = true;
            break;
        }
        if residuals.len() > options.iterations {
            break;
        }
        newton.step(constraints)?;
        if !on_step(&newton.alpha, residuals.len(), residual) {
            stopped = true;
            break;
        }
    }
    Ok(AbfAngles {
        angles: newton.alpha,
        residuals,
        converged,
        stopped,
    })
}

/// Each corner's column of `J₂`: the planar constraint of its own vertex (1), and the
/// sine-law constraints of the vertex before it (where it is the "next" angle) and after it
/// (the "prev" angle), with their derivatives.
fn jacobian_columns(
    mesh: &TriMesh,
    interior: &[u32],
    alpha: &[[f64; 3]],
    sine: &[[f64; 3]],
    m: usize,
) -> Vec<[Column; 3]> {
    // Products of the sines around each vertex without one factor, from the factor's
    // neighbours in a per-vertex list (no division by a sine that may be zero).
    let mut fans: Vec<Vec<(usize, usize)>> = vec![Vec::new(); m];
    for (f, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let i = interior[tri[k] as usize];
            if i != u32::MAX {
                fans[i as usize].push((f, k));
            }
        }
    }
    let none = (u32::MAX, 0.0);
    let mut columns = vec![[[none; 3]; 3]; mesh.face_count()];
    for (f, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let own = interior[tri[k] as usize];
            if own != u32::MAX {
                columns[f][k][0] = (own, 1.0);
            }
        }
    }
    for (i, fan) in fans.iter().enumerate() {
        for side in [1usize, 2] {
            let factors: Vec<f64> = fan.iter().map(|&(f, k)| sine[f][(k + side) % 3]).collect();
            let mut prefix = vec![1.0; factors.len() + 1];
            for j in 0..factors.len() {
                prefix[j + 1] = prefix[j] * factors[j];
            }
            let mut suffix = 1.0;
            for j in (0..factors.len()).rev() {
                let others = prefix[j] * suffix;
                suffix *= factors[j];
                let (f, k) = fan[j];
                let c = (k + side) % 3;
                let sign = if side == 1 { 1.0 } else { -1.0 };
                columns[f][c][side] = (m as u32 + i as u32, sign * alpha[f][c].cos() * others);
            }
        }
    }
    columns
}

/// The angle-based LSCM: LSCM whose cotan weights come from `angles` (per corner).
fn angle_based_lscm(
    mesh: &TriMesh,
    topology: &Topology,
    pins: &[Pin],
    angles: &[[f64; 3]],
) -> Result<ParamResult, ParamError> {
    let mut weights = vec![0.0; topology.edges.len()];
    for (f, a) in angles.iter().enumerate() {
        for side in 0..3 {
            let edge = topology.face_edges[f][side];
            if edge != NO_EDGE {
                let opposite = a[(side + 2) % 3];
                weights[edge as usize] += 0.5 * (opposite.cos() / opposite.sin().max(1e-12));
            }
        }
    }
    super::lscm::lscm_with_edge_weights(mesh, topology, pins, Some(&weights))
}

/// ABF++, then the angle-based LSCM with `pins` (or two chosen automatically). Falls back to
/// LSCM on the surface's angles, with a note, when ABF++ does not converge.
///
/// `on_iterate` hears every Newton step (its `energy` is the constraints' residual the step
/// started from) and returns `false` to stop there; the UVs are those of the angles reached.
/// With `stream_uvs` each step's UVs are reconstructed for it (an LSCM solve a step);
/// without, its `uvs` are empty, for callers that only use it to stop.
pub fn abf(
    mesh: &TriMesh,
    topology: &Topology,
    pins: &[Pin],
    options: AbfOptions,
    stream_uvs: bool,
    on_iterate: &mut dyn FnMut(&Iterate) -> bool,
) -> Result<ParamResult, ParamError> {
    let start = Instant::now();
    let mut on_step = |angles: &[[f64; 3]], step: usize, residual: f64| {
        let uvs = if stream_uvs {
            match angle_based_lscm(mesh, topology, pins, angles) {
                Ok(result) => result.uvs,
                // A step whose angles LSCM cannot use is not shown; the run goes on.
                Err(_) => return true,
            }
        } else {
            Vec::new()
        };
        on_iterate(&Iterate {
            iteration: step,
            uvs: &uvs,
            energy: residual,
            step: 1.0,
            elapsed_ms: elapsed_ms(start),
        })
    };
    let angles = abf_angles(mesh, topology, options, &mut on_step)?;
    let abf_ms = elapsed_ms(start);
    let residual = angles.residuals.last().copied().unwrap_or(f64::NAN);
    let steps = angles.residuals.len().saturating_sub(1);
    if !angles.converged && !angles.stopped {
        let mut result = super::lscm(mesh, topology, pins)?;
        result.diagnostics.notes.push(format!(
            "ABF++ did not converge in {steps} Newton steps (constraint residual {residual:.1e}); \
             fell back to LSCM"
        ));
        result.diagnostics.energies = angles.residuals;
        return Ok(result);
    }
    let mut result = angle_based_lscm(mesh, topology, pins, &angles.angles)?;
    let d: &mut Diagnostics = &mut result.diagnostics;
    d.assembly_ms += abf_ms;
    d.iterations = if angles.stopped { steps + 1 } else { steps };
    d.energies = angles.residuals;
    d.notes.push(format!(
        "ABF++: {} Newton steps, constraint residual {residual:.1e}",
        d.iterations
    ));
    Ok(result)
}
