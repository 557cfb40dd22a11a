//! LSCM through the boundary's Schur complement: one Laplacian factorization instead of one of
//! twice its size.
//!
//! The LSCM energy matrix of the free unknowns is `H = [[L, 0], [0, L]] + A`: the same cotan
//! Laplacian `L` for u and for v, plus the signed-area term `A`, which couples the u and v of
//! boundary vertices only (the set `B`). With `L` factored once, the boundary first, all of it:
//!
//! - `S = L_BB − L_BI L_II⁻¹ L_IB`, the Laplacian's Schur complement on `B`, is `R_BB R_BBᵀ`,
//!   the last block of the Cholesky factor `R` when `B` is ordered last (and `S⁻¹` is the
//!   boundary block of `L⁻¹`);
//! - with `z = L⁻¹ b` (both right-hand sides at once), the boundary unknowns solve the dense
//!   system `[[S, A_uv], [A_vu, S]] [u_B; v_B] = [S z_uB; S z_vB]`, of size 2|B|;
//! - then `w = S (z_B − x_B)` is what the area term adds on the boundary rows, and
//!   `x = z − L⁻¹ w` everywhere.
//!
//! Two solves with the factor of `L` (two right-hand sides each), and dense work of size
//! |B|³. The factor of `L` has about half the non-zeros of the factor of `H`, and its numeric
//! factorization takes about half the time. A chart with a long boundary for its size (most of
//! the segmentation's charts) would make the dense part dominate: [`BoundarySchur::new`]
//! declines those, and the caller factors `H` itself.

use crate::linalg::ordering::amd_of_pattern;
use crate::linalg::{
    CholeskyOrdering, ColumnFactor, SolveError, SparseCholesky, matrix_from_triplets,
};

/// Boundaries longer than this many free vertices are left to the factorization of `H`.
const MOST_BOUNDARY_VERTICES: usize = 256;

pub struct BoundarySchur {
    /// The factor of `L`, boundary last.
    factor: ColumnFactor,
    /// The free vertices of `B`, in increasing order.
    boundary: Vec<u32>,
    /// `S`, dense, row-major, |B| × |B|.
    schur: Vec<f64>,
    /// The dense Cholesky factor of the boundary system (lower, row-major, 2|B| × 2|B|).
    boundary_factor: Vec<f64>,
}

impl BoundarySchur {
    /// From the lower triangle of `H` (`free_block`: triplets over the 2m interleaved free
    /// unknowns, `2f` for u and `2f + 1` for v). `None` when `H` is not of the form above or
    /// its boundary is too long.
    pub fn new(free_block: &[(u32, u32, f64)], m: usize) -> Result<Option<Self>, SolveError> {
        let mut laplacian = Vec::with_capacity(free_block.len() / 2);
        let mut laplacian_v = Vec::with_capacity(free_block.len() / 2);
        let mut area = Vec::new();
        let mut on_boundary = vec![false; m];
        for &(r, c, value) in free_block {
            let (fr, fc) = (r / 2, c / 2);
            match (r % 2, c % 2) {
                (0, 0) => laplacian.push((fr, fc, value)),
                (1, 1) => laplacian_v.push((fr, fc, value)),
                _ => {
                    on_boundary[fr as usize] = true;
                    on_boundary[fc as usize] = true;
                    area.push((r, c, value));
                }
            }
        }
        let boundary: Vec<u32> = (0..m as u32).filter(|&f| on_boundary[f as usize]).collect();
        let b = boundary.len();
        // The dense part costs about b³; factoring H, about m^1.5 (nested dissection's count
        // for a surface mesh), and the Schur complement saves about half of it.
        let dense_work = (b as f64).powi(3);
        if b == 0 || b > MOST_BOUNDARY_VERTICES || dense_work > 4.0 * (m as f64).powf(1.5) {
            return Ok(None);
        }
        let l = matrix_from_triplets(m, &laplacian);
        // The same triplets in the same order (as the assembly emits them) make the same
        // matrix; otherwise the two are compared once assembled.
        if laplacian != laplacian_v {
            let l_v = matrix_from_triplets(m, &laplacian_v);
            if l.symbolic().col_ptr() != l_v.symbolic().col_ptr()
                || l.symbolic().row_idx() != l_v.symbolic().row_idx()
                || l.val() != l_v.val()
            {
                return Ok(None);
            }
        }
        let factor = factor_laplacian(&l, &boundary, &on_boundary)?;
        let schur = factor.trailing_gram(b);

        // The boundary system, [u_B; v_B], row-major.
        // Each boundary vertex's place in `boundary`.
        let mut position = vec![usize::MAX; m];
        for (k, &f) in boundary.iter().enumerate() {
            position[f as usize] = k;
        }
        let n = 2 * b;
        let mut system = vec![0.0; n * n];
        for i in 0..b {
            for j in 0..b {
                system[i * n + j] = schur[i * b + j];
                system[(b + i) * n + b + j] = schur[i * b + j];
            }
        }
        let unknown = |x: u32| (x % 2) as usize * b + position[(x / 2) as usize];
        for &(r, c, value) in &area {
            let (i, j) = (unknown(r), unknown(c));
            system[i * n + j] += value;
            if i != j {
                system[j * n + i] += value;
            }
        }
        let boundary_factor = dense_cholesky(system, n).ok_or(SolveError::NotPositiveDefinite)?;
        Ok(Some(Self {
            factor,
            boundary,
            schur,
            boundary_factor,
        }))
    }

    /// Solves `H x = rhs` in place (interleaved free unknowns).
    pub fn solve_in_place(&self, rhs: &mut [f64]) {
        let b = self.boundary.len();
        let mut z: Vec<[f64; 2]> = rhs.chunks(2).map(|p| [p[0], p[1]]).collect();
        self.factor.solve_rows_in_place(&mut z);
        let z_boundary: Vec<[f64; 2]> = self.boundary.iter().map(|&f| z[f as usize]).collect();
        let s_z = self.times_schur(&z_boundary);
        let mut x: Vec<f64> = (0..2 * b).map(|i| s_z[i % b][i / b]).collect();
        dense_solve(&self.boundary_factor, 2 * b, &mut x);
        let difference: Vec<[f64; 2]> = (0..b)
            .map(|k| [z_boundary[k][0] - x[k], z_boundary[k][1] - x[b + k]])
            .collect();
        let w = self.times_schur(&difference);
        let mut correction = vec![[0.0; 2]; z.len()];
        for (k, &f) in self.boundary.iter().enumerate() {
            correction[f as usize] = w[k];
        }
        self.factor.solve_rows_in_place(&mut correction);
        for (f, (z, y)) in z.iter().zip(&correction).enumerate() {
            rhs[2 * f] = z[0] - y[0];
            rhs[2 * f + 1] = z[1] - y[1];
        }
    }

    /// `S y` for two boundary vectors at once.
    fn times_schur(&self, y: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let b = self.boundary.len();
        (0..b)
            .map(|i| {
                let row = &self.schur[i * b..][..b];
                row.iter()
                    .zip(y)
                    .fold([0.0; 2], |[s, t], (&a, yj)| [s + a * yj[0], t + a * yj[1]])
            })
            .collect()
    }

    /// Non-zeros of the factors (sparse and dense), a measure of fill-in.
    pub fn factor_len(&self) -> usize {
        self.factor.nonzeros() + self.boundary_factor.len() / 2
    }
}

/// Laplacians at least this large keep their analysis for the next chart of the same pattern.
const KEPT_FROM_VERTICES: usize = 4096;
/// How many analyses are kept (the most recent).
const KEPT_ANALYSES: usize = 4;

/// An analysis kept with the pattern and boundary it was made for: a chart solved again
/// (another method and back, new pins on the same vertices, a repeated run) skips the
/// ordering and the symbolic analysis, and only factors the new values. The values of each
/// factorization go to its column factor, not into the kept analysis.
struct KeptAnalysis {
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    boundary: Vec<u32>,
    factor: SparseCholesky,
}

static KEPT: std::sync::Mutex<Vec<KeptAnalysis>> = std::sync::Mutex::new(Vec::new());

/// Forgets the kept analyses, so that the next solve of any chart is a first one (benches
/// measure both).
pub fn forget_kept_analyses() {
    KEPT.lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .clear();
}

/// The factor of `l` with the free vertices `boundary` last and the others in AMD's order of
/// `l`'s own pattern, from a kept analysis of the same pattern when there is one.
fn factor_laplacian(
    l: &crate::linalg::SparseMatrix,
    boundary: &[u32],
    on_boundary: &[bool],
) -> Result<ColumnFactor, SolveError> {
    let pattern = l.symbolic();
    let same = |kept: &KeptAnalysis| {
        kept.col_ptr == pattern.col_ptr()
            && kept.row_idx == pattern.row_idx()
            && kept.boundary == boundary
    };
    {
        let mut kept = KEPT.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(k) = kept.iter().position(same) {
            let mut entry = kept.remove(k);
            let refactored = entry.factor.refactor(l);
            let factor = refactored.map(|()| entry.factor.take_column_factor());
            kept.push(entry);
            return factor;
        }
    }
    let mut forward: Vec<u32> = amd_of_pattern(pattern)?
        .into_iter()
        .filter(|&f| !on_boundary[f as usize])
        .collect();
    forward.extend(boundary);
    let mut factor = SparseCholesky::new(l, CholeskyOrdering::Custom(forward))?;
    // The values go to the column factor; a kept analysis makes new ones when it refactors.
    let column_factor = factor.take_column_factor();
    if l.nrows() >= KEPT_FROM_VERTICES {
        let mut kept = KEPT.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if kept.len() == KEPT_ANALYSES {
            kept.remove(0);
        }
        kept.push(KeptAnalysis {
            col_ptr: pattern.col_ptr().to_vec(),
            row_idx: pattern.row_idx().to_vec(),
            boundary: boundary.to_vec(),
            factor,
        });
    }
    Ok(column_factor)
}

/// The lower Cholesky factor of the dense symmetric positive definite `a` (row-major, n × n),
/// or `None` when a pivot is not positive.
fn dense_cholesky(mut a: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    for j in 0..n {
        let mut diagonal = a[j * n + j];
        for k in 0..j {
            diagonal -= a[j * n + k] * a[j * n + k];
        }
        if diagonal.is_nan() || diagonal <= 0.0 {
            return None;
        }
        let pivot = diagonal.sqrt();
        a[j * n + j] = pivot;
        for i in j + 1..n {
            let (row_i, row_j) = (i * n, j * n);
            let mut value = a[row_i + j];
            for k in 0..j {
                value -= a[row_i + k] * a[row_j + k];
            }
            a[row_i + j] = value / pivot;
        }
        for i in 0..j {
            a[i * n + j] = 0.0;
        }
    }
    Some(a)
}

/// Solves `R Rᵀ x = b` in place with the lower factor `r` of [`dense_cholesky`].
fn dense_solve(r: &[f64], n: usize, x: &mut [f64]) {
    for i in 0..n {
        let mut value = x[i];
        for k in 0..i {
            value -= r[i * n + k] * x[k];
        }
        x[i] = value / r[i * n + i];
    }
    for i in (0..n).rev() {
        let mut value = x[i];
        for k in i + 1..n {
            value -= r[k * n + i] * x[k];
        }
        x[i] = value / r[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use crate::fixtures;
    use crate::param::lscm::{LscmOrdering, LscmSolver};
    use glam::DVec2;

    #[test]
    fn the_schur_complement_gives_the_full_systems_map_first_time_and_again() {
        let mesh = fixtures::shared_mesh("camelhead.obj");
        let topology = crate::mesh::Topology::build(&mesh);
        let pins = [3261, 4359];
        let pin_uvs = [DVec2::ZERO, DVec2::X];
        let solve = |ordering| {
            let solver = LscmSolver::new(&mesh, &topology, &pins, ordering).unwrap();
            (solver.solve(&pin_uvs), solver.factor_len())
        };
        let (whole, whole_len) = solve(LscmOrdering::FullMatrix);
        super::forget_kept_analyses();
        let (first, schur_len) = solve(LscmOrdering::BoundarySchur);
        let (again, _) = solve(LscmOrdering::BoundarySchur);
        // The kept analysis changes nothing, to the bit.
        assert_eq!(first, again);
        // Half the fill of the whole system's factor, and the same map.
        assert!(
            2 * schur_len < whole_len + whole_len / 10,
            "{schur_len} vs {whole_len}"
        );
        let worst = first
            .iter()
            .zip(&whole)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{worst}");
    }
}
