//! Spectral conformal parametrization: no pins needed.
//!
//! Mullen, Tong, Alliez, Desbrun, "Spectral conformal parameterization", SGP 2008. Minimises the
//! conformal energy `E_C = ½ xᵀ H x` (LSCM's) subject to `xᵀ B x = 1` and zero B-weighted mean,
//! where `B` is the boundary mass: the smallest non-trivial generalized eigenvector of
//! `H x = λ B x`. Constant maps (translations) are the trivial eigenvectors with λ = 0.
//!
//! Solved by inverse iteration on one Cholesky factorization of `H + δB` (δ tiny, so the matrix
//! is positive definite; the shift leaves the eigenvectors unchanged), projecting out the
//! constants each step. Every step is a back-substitution.
//!
//! Inputs: a disk chart. Output: UVs scaled so that the UV area equals the 3D area, with the
//! bounding box's corner at the origin.

use std::time::Instant;

use glam::{DVec2, DVec3};

use super::{Diagnostics, ParamError, ParamResult, boundary_half_edges, disk_boundary, elapsed_ms};
use crate::linalg::operators::conformal_energy_triplets;
use crate::linalg::{CholeskyOrdering, SparseCholesky, matrix_from_triplets};
use crate::mesh::{Topology, TriMesh};

const MAX_ITERATIONS: usize = 300;
/// Stop when the Rayleigh quotient changes by less than this, relatively.
const TOLERANCE: f64 = 1e-13;

pub fn spectral_conformal(mesh: &TriMesh, topology: &Topology) -> Result<ParamResult, ParamError> {
    let boundary = disk_boundary(mesh, topology)?;
    let start = Instant::now();
    let n = mesh.vertex_count();
    let h = conformal_energy_triplets(mesh, topology, &boundary_half_edges(topology));

    // Lumped boundary mass: half the length of the two boundary edges at each boundary vertex.
    let mut mass = vec![0.0; n];
    for k in 0..boundary.len() {
        let (a, b) = (boundary[k], boundary[(k + 1) % boundary.len()]);
        let length = mesh.positions[a as usize].distance(mesh.positions[b as usize]);
        mass[a as usize] += 0.5 * length;
        mass[b as usize] += 0.5 * length;
    }
    let diagonal_scale = h.iter().filter(|e| e.0 == e.1).map(|e| e.2).sum::<f64>() / (2 * n) as f64;
    let mass_scale = mass.iter().sum::<f64>() / boundary.len() as f64;
    let shift = 1e-9 * diagonal_scale / mass_scale;
    let mut lower: Vec<_> = h.iter().copied().filter(|&(r, c, _)| r >= c).collect();
    for v in 0..n as u32 {
        let m = mass[v as usize];
        if m > 0.0 {
            lower.push((2 * v, 2 * v, shift * m));
            lower.push((2 * v + 1, 2 * v + 1, shift * m));
        }
    }
    let matrix = matrix_from_triplets(2 * n, &lower);
    let assembly_ms = elapsed_ms(start);
    let factor_start = Instant::now();
    // Inverse iteration back-substitutes the same factor tens of times: the plain-column copy
    // solves faster than faer's supernodal solve on a mesh's small supernodes.
    let solver = SparseCholesky::new(&matrix, CholeskyOrdering::Amd)?.take_column_factor();
    let factorization_ms = elapsed_ms(factor_start);

    let solve_start = Instant::now();
    let b_mass = |x: &[f64]| -> Vec<f64> { (0..2 * n).map(|i| mass[i / 2] * x[i]).collect() };
    let total_mass: f64 = mass.iter().sum();
    let project_and_normalise = |x: &mut [f64]| {
        for axis in 0..2 {
            let mean = (0..n).map(|v| mass[v] * x[2 * v + axis]).sum::<f64>() / total_mass;
            (0..n).for_each(|v| x[2 * v + axis] -= mean);
        }
        let norm = (0..2 * n)
            .map(|i| mass[i / 2] * x[i] * x[i])
            .sum::<f64>()
            .sqrt();
        x.iter_mut().for_each(|value| *value /= norm);
    };
    let energy = |x: &[f64]| -> f64 {
        h.iter()
            .map(|&(r, c, v)| x[r as usize] * v * x[c as usize])
            .sum()
    };

    // A deterministic start with components along every mode: two generic linear functions of
    // the position plus a small pseudo-random term.
    let axis_u = DVec3::new(0.57, 0.33, 0.75);
    let axis_v = DVec3::new(-0.41, 0.83, 0.37);
    let mut state = 0x9E3779B97F4A7C15u64;
    let mut x: Vec<f64> = mesh
        .positions
        .iter()
        .flat_map(|p| {
            let mut noise = || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            [
                p.dot(axis_u) + 1e-3 * noise(),
                p.dot(axis_v) + 1e-3 * noise(),
            ]
        })
        .collect();
    project_and_normalise(&mut x);
    let mut eigenvalue = energy(&x);
    let mut iterations = 0;
    let mut converged = false;
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        let mut y: Vec<[f64; 1]> = b_mass(&x).into_iter().map(|v| [v]).collect();
        solver.solve_rows_in_place(&mut y);
        let mut y: Vec<f64> = y.into_iter().map(|[v]| v).collect();
        project_and_normalise(&mut y);
        x = y;
        let next = energy(&x);
        let change = (next - eigenvalue).abs() / next.abs().max(1e-300);
        eigenvalue = next;
        if change < TOLERANCE {
            converged = true;
            break;
        }
    }
    // Eigen-residual ‖H x − λ B x‖ / ‖λ B x‖.
    let mut hx = vec![0.0; 2 * n];
    for &(r, c, v) in &h {
        hx[r as usize] += v * x[c as usize];
    }
    let bx = b_mass(&x);
    let residual = (0..2 * n)
        .map(|i| (hx[i] - eigenvalue * bx[i]).powi(2))
        .sum::<f64>()
        .sqrt()
        / (eigenvalue.abs() * bx.iter().map(|v| v * v).sum::<f64>().sqrt()).max(1e-300);

    let mut uvs: Vec<DVec2> = (0..n).map(|v| DVec2::new(x[2 * v], x[2 * v + 1])).collect();
    normalise_to_surface_area(mesh, &mut uvs);
    let mut notes = Vec::new();
    if !converged {
        notes.push(format!(
            "inverse iteration stopped after {MAX_ITERATIONS} steps before converging"
        ));
    }
    Ok(ParamResult {
        uvs,
        diagnostics: Diagnostics {
            assembly_ms,
            factorization_ms,
            solve_ms: elapsed_ms(solve_start),
            residual,
            iterations,
            notes,
            ..Default::default()
        },
    })
}

/// Scales UVs so their total (unsigned) area equals the 3D area and moves the bounding box's
/// lower corner to the origin.
fn normalise_to_surface_area(mesh: &TriMesh, uvs: &mut [DVec2]) {
    // UVs without area (a degenerate chart) keep their scale: never a NaN written.
    let scale = Some(super::surface_area_scale(mesh, uvs))
        .filter(|s| s.is_finite())
        .unwrap_or(1.0);
    let lowest = uvs
        .iter()
        .fold(DVec2::splat(f64::INFINITY), |m, uv| m.min(*uv));
    uvs.iter_mut().for_each(|uv| *uv = (*uv - lowest) * scale);
}
