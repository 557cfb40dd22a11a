//! As-rigid-as-possible parametrization, and its blend with as-similar-as-possible.
//!
//! Liu, Zhang, Xu, Gotsman, Gortler, "A Local/Global Approach to Mesh Parameterization",
//! SGP 2008. Each triangle `t` is laid flat isometrically (local coordinates `x`), and the
//! energy
//!
//! ```text
//! E(u, L) = ½ Σ_t Σ_{(i,j) ∈ t} cot θ_ij · ‖(u_i − u_j) − L_t (x_i − x_j)‖²
//! ```
//!
//! is minimized in turn over the per-triangle linear maps `L_t` (local step: the rotation
//! closest to the triangle's Jacobian, from a 2 × 2 SVD, closed form) and over the UVs `u`
//! (global step: the cotan Laplacian, the same matrix every iteration, so it is factorized
//! once and each iteration is two back-substitutions). Both steps lower `E`, so the energy
//! never increases (ARAP, rigidity 1).
//!
//! `rigidity` λ blends the local step: `L_t = ((1 − λ) s_t + λ) R_t`, with `s_t` the best
//! scale of a similarity: λ = 0 is ASAP (conformal, like LSCM), λ = 1 is ARAP (as isometric as
//! possible). The blend is a teaching knob; its energy is the ARAP energy's only at λ = 1.
//!
//! ARAP can flip triangles: nothing in the energy forbids it (SLIM does). The caller counts
//! flips in the result.
//!
//! Inputs: a disk chart and a start map (per-vertex UVs, e.g. Tutte or LSCM). Output: UVs per
//! vertex, the energy of each iteration in the diagnostics. One vertex is held where the start
//! put it (ARAP fixes everything but a translation).

use std::time::Instant;

use glam::DVec2;

use super::flat_triangles::{FlatTriangle, flatten_all, is_mirrored};
use super::{Diagnostics, Iterate, ParamError, ParamResult, check_start, elapsed_ms};
use crate::linalg::{CholeskyOrdering, ColumnFactor, SparseCholesky, matrix_from_triplets};
use crate::mesh::{Topology, TriMesh};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArapOptions {
    /// Iterations at most (local + global steps).
    pub iterations: usize,
    /// λ: 1 rigid (ARAP), 0 similar (ASAP).
    pub rigidity: f64,
    /// Stop once the energy falls by less than this fraction in one iteration.
    pub tolerance: f64,
}

impl Default for ArapOptions {
    fn default() -> Self {
        Self {
            iterations: 100,
            rigidity: 1.0,
            tolerance: 1e-9,
        }
    }
}

/// ARAP (or the ASAP–ARAP blend) from `start`, calling `on_iterate` after every iteration; it
/// returns `false` to stop (a cancelled stream keeps the last iterate).
pub fn arap(
    mesh: &TriMesh,
    topology: &Topology,
    start: &[DVec2],
    options: ArapOptions,
    on_iterate: &mut dyn FnMut(&Iterate) -> bool,
) -> Result<ParamResult, ParamError> {
    check_start(mesh, topology, start)?;
    let begin = Instant::now();
    let n = mesh.vertex_count();
    // The local frames follow the start's orientation, or every rotation would fight it.
    let triangles = flatten_all(mesh, is_mirrored(mesh, start));
    let cotangents: Vec<[f64; 3]> = triangles.iter().map(FlatTriangle::cotangents).collect();
    let area: f64 = triangles.iter().map(|t| t.area).sum();
    if area.is_nan() || area <= 0.0 {
        return Err(ParamError::BadStart("the chart has no area".into()));
    }

    // The cotan Laplacian without the held vertex 0 (unknown i is vertex i + 1).
    let mut triplets = Vec::with_capacity(12 * mesh.face_count());
    for (f, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (i, j) = (tri[k], tri[(k + 1) % 3]);
            let w = 0.5 * cotangents[f][k];
            for (a, b, value) in [(i, i, w), (j, j, w), (i, j, -w), (j, i, -w)] {
                if a > 0 && b > 0 && a >= b {
                    triplets.push((a - 1, b - 1, value));
                }
            }
        }
    }
    let assembly_ms = elapsed_ms(begin);
    let factor_start = Instant::now();
    let laplacian = matrix_from_triplets(n - 1, &triplets);
    let solver = SparseCholesky::new(&laplacian, CholeskyOrdering::Amd)?.take_column_factor();
    let factorization_ms = elapsed_ms(factor_start);

    let mut uvs = start.to_vec();
    let mut maps = vec![[[0.0; 2]; 2]; mesh.face_count()];
    let mut energies = Vec::new();
    let mut previous = f64::INFINITY;
    let solve_start = Instant::now();
    for iteration in 1..=options.iterations {
        local_step(
            mesh,
            &triangles,
            &cotangents,
            &uvs,
            options.rigidity,
            &mut maps,
        );
        global_step(mesh, &triangles, &cotangents, &maps, &solver, &mut uvs);
        let energy = energy(mesh, &triangles, &cotangents, &uvs, &maps) / area;
        energies.push(energy);
        let keep_going = on_iterate(&Iterate {
            iteration,
            uvs: &uvs,
            energy,
            step: 1.0,
            elapsed_ms: elapsed_ms(begin),
        });
        let converged = previous.is_finite()
            && previous - energy <= options.tolerance * previous.abs().max(1e-300);
        previous = energy;
        if !keep_going || converged {
            break;
        }
    }
    let notes = vec![format!(
        "{} {} iterations, energy {:.6} (ARAP can flip triangles; flips are counted)",
        if options.rigidity >= 1.0 {
            "ARAP:"
        } else {
            "ASAP–ARAP blend:"
        },
        energies.len(),
        energies.last().copied().unwrap_or(f64::NAN),
    )];
    Ok(ParamResult {
        uvs,
        diagnostics: Diagnostics {
            assembly_ms,
            factorization_ms,
            solve_ms: elapsed_ms(solve_start),
            iterations: energies.len(),
            energies,
            notes,
            ..Default::default()
        },
    })
}

/// Per triangle, the map closest to its current Jacobian: a rotation (rigidity 1), a
/// similarity (0), or between.
fn local_step(
    mesh: &TriMesh,
    triangles: &[FlatTriangle],
    cotangents: &[[f64; 3]],
    uvs: &[DVec2],
    rigidity: f64,
    maps: &mut [[[f64; 2]; 2]],
) {
    for (f, tri) in mesh.triangles.iter().enumerate() {
        let flat = &triangles[f];
        // S = Σ cot · (u_i − u_j)(x_i − x_j)ᵀ, and Σ cot · |x_i − x_j|² for the scale.
        let mut s = [[0.0; 2]; 2];
        let mut norm = 0.0;
        for k in 0..3 {
            let l = (k + 1) % 3;
            let du = uvs[tri[k] as usize] - uvs[tri[l] as usize];
            let dx = flat.corners[k] - flat.corners[l];
            let w = cotangents[f][k];
            s[0][0] += w * du.x * dx.x;
            s[0][1] += w * du.x * dx.y;
            s[1][0] += w * du.y * dx.x;
            s[1][1] += w * du.y * dx.y;
            norm += w * dx.length_squared();
        }
        let (rotation, trace) = closest_rotation(s);
        let similarity_scale = if norm > 0.0 { trace / norm } else { 1.0 };
        let scale = (1.0 - rigidity) * similarity_scale + rigidity;
        maps[f] = rotation.map(|row| row.map(|x| x * scale));
    }
}

/// The rotation `R` maximizing tr(Rᵀ S) (orthogonal Procrustes, with det R = 1), and that
/// trace. For 2 × 2 matrices, in closed form: S = a·[[1, 0], [0, 1]] + b·[[0, −1], [1, 0]] + …
/// has its closest rotation along (a, b), with a = (s00 + s11)/2, b = (s10 − s01)/2.
fn closest_rotation(s: [[f64; 2]; 2]) -> ([[f64; 2]; 2], f64) {
    let a = s[0][0] + s[1][1];
    let b = s[1][0] - s[0][1];
    let length = (a * a + b * b).sqrt();
    if length == 0.0 {
        return ([[1.0, 0.0], [0.0, 1.0]], 0.0);
    }
    let (c, sn) = (a / length, b / length);
    // tr(Rᵀ S) = c (s00 + s11) + sn (s10 − s01) = |(a, b)|.
    ([[c, -sn], [sn, c]], length)
}

/// The UVs minimizing the energy for the maps of the local step: `L u = b`, vertex 0 held.
fn global_step(
    mesh: &TriMesh,
    triangles: &[FlatTriangle],
    cotangents: &[[f64; 3]],
    maps: &[[[f64; 2]; 2]],
    solver: &ColumnFactor,
    uvs: &mut [DVec2],
) {
    let n = mesh.vertex_count();
    let mut rhs = vec![DVec2::ZERO; n];
    for (f, tri) in mesh.triangles.iter().enumerate() {
        let m = maps[f];
        let apply =
            |v: DVec2| DVec2::new(m[0][0] * v.x + m[0][1] * v.y, m[1][0] * v.x + m[1][1] * v.y);
        for k in 0..3 {
            let l = (k + 1) % 3;
            let (i, j) = (tri[k] as usize, tri[l] as usize);
            let target = apply(triangles[f].corners[k] - triangles[f].corners[l]);
            let w = 0.5 * cotangents[f][k];
            rhs[i] += w * target;
            rhs[j] -= w * target;
        }
    }
    // The held vertex moves the right-hand side of its neighbours.
    let held = uvs[0];
    for (f, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (i, j) = (tri[k] as usize, tri[(k + 1) % 3] as usize);
            let w = 0.5 * cotangents[f][k];
            if j == 0 && i != 0 {
                rhs[i] += w * held;
            }
            if i == 0 && j != 0 {
                rhs[j] += w * held;
            }
        }
    }
    // Both axes in one back-substitution (two columns, column-major).
    let mut b: Vec<[f64; 2]> = rhs[1..].iter().map(|v| v.to_array()).collect();
    solver.solve_rows_in_place(&mut b);
    for (uv, x) in uvs[1..].iter_mut().zip(b) {
        *uv = DVec2::from_array(x);
    }
}

/// ½ Σ_t Σ cot · ‖(u_i − u_j) − L_t (x_i − x_j)‖².
fn energy(
    mesh: &TriMesh,
    triangles: &[FlatTriangle],
    cotangents: &[[f64; 3]],
    uvs: &[DVec2],
    maps: &[[[f64; 2]; 2]],
) -> f64 {
    let mut total = 0.0;
    for (f, tri) in mesh.triangles.iter().enumerate() {
        let m = maps[f];
        for k in 0..3 {
            let l = (k + 1) % 3;
            let dx = triangles[f].corners[k] - triangles[f].corners[l];
            let target = DVec2::new(
                m[0][0] * dx.x + m[0][1] * dx.y,
                m[1][0] * dx.x + m[1][1] * dx.y,
            );
            let du = uvs[tri[k] as usize] - uvs[tri[l] as usize];
            total += 0.5 * cotangents[f][k] * (du - target).length_squared();
        }
    }
    total
}
