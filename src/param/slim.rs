//! Scalable locally injective mappings: SLIM.
//!
//! Rabinovich, Poranne, Panozzo, Sorkine-Hornung, "Scalable Locally Injective Mappings",
//! ACM TOG 2017. Minimizes `Σ_t A_t e(σ₁, σ₂)` over the UVs, `σ` the singular values of each
//! triangle's Jacobian, for a rotation-invariant distortion energy `e`:
//!
//! - symmetric Dirichlet `(σ₁² + σ₁⁻² + σ₂² + σ₂⁻²) / 4` (1 for an isometry, the default);
//! - its exponential, `exp(s · (symmetric Dirichlet − 1))`, which punishes the worst triangles
//!   harder;
//! - conformal AMIPS `(σ₁/σ₂ + σ₂/σ₁) / 2` (1 for a similarity).
//!
//! Every energy is infinite when a triangle degenerates, so a map that starts injective stays
//! injective as long as no step crosses a degeneracy. Each iteration:
//!
//! 1. per triangle, the SVD `J = U Σ Vᵀ` (closed form for 2 × 2), the closest target map
//!    `T = U diag(t) Vᵀ` (a rotation, or for AMIPS a similarity of scale √(σ₁σ₂)), and the
//!    weights `m_i² = e'(σ_i) / (2 (σ_i − t_i))`, which make the quadratic proxy
//!    `Σ_t A_t ‖W_t (J_t − T_t)‖²` with `W = U diag(m) Uᵀ` tangent to the energy;
//! 2. one sparse solve of the proxy (plus a small proximal term, and the soft pins). Its
//!    pattern is the vertex graph with u and v coupled, the same every iteration: analysed
//!    once, then only factorized numerically;
//! 3. the flip-avoiding line search: the largest step before any triangle's signed area
//!    reaches zero (the smallest positive root of a quadratic per triangle), times 0.8, halved
//!    until the energy decreases. The energy therefore never increases.
//!
//! Pins: hard (the pinned vertices stay where the start put them, which must be at the pins)
//! or soft (a penalty `w ‖u − p‖²`, so a start that does not meet them can move towards them
//! and stay injective, as a pin drag needs).
//!
//! Inputs: a disk chart, an injective start map (Tutte's embedding is one), pins. Output: UVs,
//! and per iteration the energy (over the chart's area), the step taken and the time. Triangles
//! without area carry no energy and are reported.

use std::time::Instant;

use glam::DVec2;

use super::flat_triangles::{flatten_all, is_mirrored};
use super::{Diagnostics, Iterate, ParamError, ParamResult, Pin, check_start, elapsed_ms};
use crate::choice::Choice;
use crate::linalg::ordering::vertex_graph_amd;
use crate::linalg::{CholeskyOrdering, SparseCholesky, SparseMatrix};
use crate::mesh::{Topology, TriMesh};
use faer::sparse::SymbolicSparseColMat;
use std::borrow::Cow;

/// The distortion energy SLIM minimizes.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum SlimEnergy {
    #[default]
    SymmetricDirichlet,
    ExpSymmetricDirichlet,
    Conformal,
}

impl Choice for SlimEnergy {
    const ALL: &'static [Self] = &[
        SlimEnergy::SymmetricDirichlet,
        SlimEnergy::ExpSymmetricDirichlet,
        SlimEnergy::Conformal,
    ];
    const WHAT: &'static str = "energy";
    fn name(self) -> &'static str {
        match self {
            SlimEnergy::SymmetricDirichlet => "symmetric-dirichlet",
            SlimEnergy::ExpSymmetricDirichlet => "exp-symmetric-dirichlet",
            SlimEnergy::Conformal => "conformal",
        }
    }
}
crate::choice_text!(SlimEnergy);

impl SlimEnergy {
    pub fn label(self) -> &'static str {
        match self {
            SlimEnergy::SymmetricDirichlet => "Symmetric Dirichlet",
            SlimEnergy::ExpSymmetricDirichlet => "Exponential symmetric Dirichlet",
            SlimEnergy::Conformal => "Conformal (AMIPS)",
        }
    }
}

/// The exponent's factor `s` of the exponential symmetric Dirichlet energy.
const EXP_FACTOR: f64 = 1.0;
/// Weight of the proximal term `p ‖x − x_k‖²` (libigl's value): it makes the system definite
/// without pins, and is small beside the proxy's entries, which are scale-free (Dirichlet-like).
const PROXIMAL: f64 = 1e-4;
/// The step is this fraction of the step to the first degeneracy.
const STEP_BEFORE_FLIP: f64 = 0.8;
/// Halvings of the step before the line search gives up (the iterate then stays).
const LINE_SEARCH_HALVINGS: usize = 12;
/// Triangles with less than this fraction of the mean area carry no energy.
const DEGENERATE_AREA: f64 = 1e-12;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlimOptions {
    /// Iterations at most.
    pub iterations: usize,
    pub energy: SlimEnergy,
    /// Stop once the energy falls by less than this fraction in one iteration.
    pub tolerance: f64,
    /// `None`: pins are hard (held where the start put them). `Some(w)`: soft, a penalty of
    /// weight `w` per pin (scale-free; 1e5 holds them to about 1e-5 of the chart's size).
    pub soft_pin_weight: Option<f64>,
}

impl Default for SlimOptions {
    fn default() -> Self {
        Self {
            iterations: 20,
            energy: SlimEnergy::SymmetricDirichlet,
            tolerance: 1e-8,
            soft_pin_weight: None,
        }
    }
}

/// The SVD `J = U diag(σ) Vᵀ` of a 2 × 2 matrix with `U`, `V` rotations (each stored as its
/// cosine and sine), `σ₁ ≥ |σ₂|`, and `σ₂ < 0` when `det J < 0`.
#[derive(Clone, Copy, Debug)]
struct Svd2 {
    u: Rotation,
    sigma: [f64; 2],
    v: Rotation,
}

/// `(cos α, sin α)` of a rotation by α.
type Rotation = [f64; 2];

/// `[[a, b], [c, d]]`: rows are u and v, columns the flat frame's x and y.
type Mat2 = [[f64; 2]; 2];

/// Closed form: `J = Rot(φ) diag(q + r, q − r) Rot(θ)` with `e + ih = q e^{iα₂}`,
/// `f + ig = r e^{iα₁}`, `φ = (α₂ + α₁)/2` and `θ = (α₂ − α₁)/2`, so `U = Rot(φ)` and
/// `V = Rot(−θ) = Rot(α₁ − φ)`. The angles are never formed: rotations are unit complex
/// numbers, and only one half angle is taken (either of its two branches gives a valid SVD,
/// since `V` is derived from `U`). No trigonometric call: this runs for every triangle at every
/// iteration.
fn svd2(j: Mat2) -> Svd2 {
    let [[a, b], [c, d]] = j;
    let (e, f, g, h) = ((a + d) / 2.0, (a - d) / 2.0, (c + b) / 2.0, (c - b) / 2.0);
    let (q, r) = ((e * e + h * h).sqrt(), (f * f + g * g).sqrt());
    let unit = |x: f64, y: f64, length: f64| {
        if length > 0.0 {
            [x / length, y / length]
        } else {
            [1.0, 0.0]
        }
    };
    let (w2, w1) = (unit(e, h, q), unit(f, g, r));
    let u = half_angle(multiply(w2, w1));
    Svd2 {
        u,
        sigma: [q + r, q - r],
        v: multiply(w1, [u[0], -u[1]]),
    }
}

fn multiply(a: Rotation, b: Rotation) -> Rotation {
    [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]]
}

/// A rotation by half of `w`'s angle (one of the two), accurate on both sides of ±π.
fn half_angle([c, s]: Rotation) -> Rotation {
    if c >= 0.0 {
        let ch = ((1.0 + c) / 2.0).sqrt();
        [ch, s / (2.0 * ch)]
    } else {
        let sh = ((1.0 - c) / 2.0).sqrt();
        [s / (2.0 * sh), sh]
    }
}

/// The singular values of [`svd2`] alone (no angles, so cheaper for energy evaluations).
fn singular_values(j: Mat2) -> [f64; 2] {
    let [[a, b], [c, d]] = j;
    let (e, f, g, h) = ((a + d) / 2.0, (a - d) / 2.0, (c + b) / 2.0, (c - b) / 2.0);
    let (q, r) = ((e * e + h * h).sqrt(), (f * f + g * g).sqrt());
    [q + r, q - r]
}

/// `Rot(u) diag(d) Rot(v)ᵀ`.
fn compose(u: Rotation, d: [f64; 2], v: Rotation) -> Mat2 {
    let [cu, su] = u;
    let [cv, sv] = v;
    // Rot(u) diag(d) = [[cu d0, −su d1], [su d0, cu d1]]; times Rot(v)ᵀ = [[cv, sv], [−sv, cv]].
    [
        [
            cu * d[0] * cv + su * d[1] * sv,
            cu * d[0] * sv - su * d[1] * cv,
        ],
        [
            su * d[0] * cv - cu * d[1] * sv,
            su * d[0] * sv + cu * d[1] * cv,
        ],
    ]
}

impl SlimEnergy {
    /// The energy of one triangle from its singular values; infinite once it degenerates or
    /// flips.
    fn value(self, sigma: [f64; 2]) -> f64 {
        let [s1, s2] = sigma;
        if s2 <= 0.0 || !s2.is_finite() || !s1.is_finite() {
            return f64::INFINITY;
        }
        let dirichlet = (s1 * s1 + 1.0 / (s1 * s1) + s2 * s2 + 1.0 / (s2 * s2)) / 4.0;
        match self {
            SlimEnergy::SymmetricDirichlet => dirichlet,
            SlimEnergy::ExpSymmetricDirichlet => (EXP_FACTOR * (dirichlet - 1.0)).exp(),
            SlimEnergy::Conformal => (s1 / s2 + s2 / s1) / 2.0,
        }
    }

    /// The target singular values `t` and the proxy weights `m²`, per singular value.
    fn reweight(self, sigma: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        let [s1, s2] = sigma;
        match self {
            SlimEnergy::SymmetricDirichlet | SlimEnergy::ExpSymmetricDirichlet => {
                let factor = match self {
                    SlimEnergy::ExpSymmetricDirichlet => EXP_FACTOR * self.value(sigma),
                    _ => 1.0,
                };
                // e'(σ) = (σ − σ⁻³)/2 · factor; m² = e'(σ) / (2 (σ − 1)), which tends to
                // factor at σ = 1.
                let weight = |s: f64| {
                    if (s - 1.0).abs() < 1e-8 {
                        factor
                    } else {
                        factor * (s - s.powi(-3)) / (4.0 * (s - 1.0))
                    }
                };
                ([1.0, 1.0], [weight(s1), weight(s2)])
            }
            SlimEnergy::Conformal => {
                let scale = (s1 * s2).sqrt();
                // e'(σ₁) = 1/(2σ₂) − σ₂/(2σ₁²), and symmetrically; m² tends to 1/scale² as
                // the triangle becomes similar.
                let derivative = [
                    1.0 / (2.0 * s2) - s2 / (2.0 * s1 * s1),
                    1.0 / (2.0 * s1) - s1 / (2.0 * s2 * s2),
                ];
                let weight = |k: usize| {
                    let gap = sigma[k] - scale;
                    if gap.abs() < 1e-8 * scale {
                        1.0 / (scale * scale)
                    } else {
                        derivative[k] / (2.0 * gap)
                    }
                };
                ([scale, scale], [weight(0), weight(1)])
            }
        }
    }
}

/// The chart, its frames and the system's pattern: everything that stays the same from one
/// iteration to the next.
struct Problem<'a> {
    /// Borrowed for one run, owned by a [`SoftPinDrag`] that outlives its caller's borrow.
    mesh: Cow<'a, TriMesh>,
    /// Per face: its area (0 for a degenerate face, which carries no energy).
    areas: Vec<f64>,
    /// Per face: the gradient of each corner's hat function in the flat frame.
    gradients: Vec<[DVec2; 3]>,
    /// Per vertex: its u unknown (v is the next), or `u32::MAX` for a hard-pinned vertex.
    unknown: Vec<u32>,
    /// Soft pins and their weight.
    soft_pins: Vec<Pin>,
    soft_weight: f64,
    /// The lower triangle of the system, values rewritten every iteration.
    matrix: SparseMatrix,
    /// Per face, per (row corner k, column corner l, row component α, column component β),
    /// the index of that entry in `matrix`'s values, or `u32::MAX` (upper triangle or pinned).
    slots: Vec<[u32; 36]>,
    /// Index of each unknown's diagonal entry in `matrix`'s values.
    diagonal: Vec<u32>,
    ordering: Vec<u32>,
}

/// The lower triangle of the system's pattern, built from the vertex graph rather than from
/// triplets (several times faster on large charts): unknowns `2v` (u) and `2v + 1` (v) of free
/// vertex `v`, and each free vertex's column holds its own two rows, then rows `2r` and
/// `2r + 1` of each neighbour `r > v`, in increasing order.
struct InterleavedPattern {
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    /// Per free vertex, its neighbours with a higher number (CSR over `later_start`).
    later_start: Vec<u32>,
    later: Vec<u32>,
}

impl InterleavedPattern {
    fn new(triangles: &[[u32; 3]], free_vertex: &[u32], free: usize) -> Self {
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(3 * triangles.len());
        for tri in triangles {
            for k in 0..3 {
                let (a, b) = (
                    free_vertex[tri[k] as usize],
                    free_vertex[tri[(k + 1) % 3] as usize],
                );
                if a != u32::MAX && b != u32::MAX && a != b {
                    pairs.push((a.min(b), a.max(b)));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut later_start = vec![0u32; free + 1];
        for &(a, _) in &pairs {
            later_start[a as usize + 1] += 1;
        }
        for v in 0..free {
            later_start[v + 1] += later_start[v];
        }
        let later: Vec<u32> = pairs.into_iter().map(|(_, b)| b).collect();
        let mut col_ptr = Vec::with_capacity(2 * free + 1);
        let mut row_idx = Vec::with_capacity(4 * later.len() + 3 * free);
        col_ptr.push(0);
        for v in 0..free as u32 {
            let neighbours =
                &later[later_start[v as usize] as usize..later_start[v as usize + 1] as usize];
            for own in [2 * v, 2 * v + 1] {
                row_idx.extend(own..2 * v + 2);
                row_idx.extend(neighbours.iter().flat_map(|&r| [2 * r, 2 * r + 1]));
                col_ptr.push(row_idx.len() as u32);
            }
        }
        Self {
            col_ptr,
            row_idx,
            later_start,
            later,
        }
    }

    /// Where entry (`2 row + α`, `2 column + β`) is in the values, for `row ≥ column`; `None`
    /// for the one entry of a diagonal block above the diagonal.
    fn slot(&self, row: u32, column: u32, alpha: u32, beta: u32) -> Option<u32> {
        let start = self.col_ptr[(2 * column + beta) as usize];
        if row == column {
            return (alpha >= beta).then_some(start + alpha - beta);
        }
        let range = self.later_start[column as usize] as usize
            ..self.later_start[column as usize + 1] as usize;
        let t = self.later[range]
            .binary_search(&row)
            .expect("a neighbour in the pattern") as u32;
        // The column's own rows come first: two in u's column, one in v's.
        Some(start + (2 - beta) + 2 * t + alpha)
    }

    fn into_matrix(self) -> SparseMatrix {
        let size = self.col_ptr.len() - 1;
        let nnz = self.row_idx.len();
        let symbolic =
            SymbolicSparseColMat::<u32>::new_checked(size, size, self.col_ptr, None, self.row_idx);
        SparseMatrix::new(symbolic, vec![0.0; nnz])
    }
}

fn slot_index(k: usize, l: usize, alpha: usize, beta: usize) -> usize {
    ((k * 3 + l) * 2 + alpha) * 2 + beta
}

impl<'a> Problem<'a> {
    fn new(
        mesh: Cow<'a, TriMesh>,
        start: &[DVec2],
        hard_pins: &[Pin],
        soft_pins: Vec<Pin>,
        soft_weight: f64,
    ) -> Result<Self, ParamError> {
        let flats = flatten_all(&mesh, is_mirrored(&mesh, start));
        let mean_area = flats.iter().map(|t| t.area).sum::<f64>() / flats.len() as f64;
        let areas: Vec<f64> = flats
            .iter()
            .map(|t| {
                if t.area > DEGENERATE_AREA * mean_area {
                    t.area
                } else {
                    0.0
                }
            })
            .collect();
        let gradients = flats.iter().map(|t| t.gradients()).collect();
        let n = mesh.vertex_count();
        let mut pinned = vec![false; n];
        for pin in hard_pins {
            pinned[pin.vertex.index()] = true;
        }
        let mut unknown = vec![u32::MAX; n];
        let mut free = 0u32;
        for v in 0..n {
            if !pinned[v] {
                unknown[v] = 2 * free;
                free += 1;
            }
        }
        let free_vertex: Vec<u32> = unknown
            .iter()
            .map(|&u| if u == u32::MAX { u } else { u / 2 })
            .collect();
        let pattern = InterleavedPattern::new(&mesh.triangles, &free_vertex, free as usize);
        let mut slots = vec![[u32::MAX; 36]; mesh.face_count()];
        for (face, tri) in mesh.triangles.iter().enumerate() {
            for (k, l) in (0..3).flat_map(|k| (0..3).map(move |l| (k, l))) {
                let (row, column) = (free_vertex[tri[k] as usize], free_vertex[tri[l] as usize]);
                if row == u32::MAX || column == u32::MAX || row < column {
                    continue;
                }
                for (alpha, beta) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                    if let Some(slot) = pattern.slot(row, column, alpha, beta) {
                        slots[face][slot_index(k, l, alpha as usize, beta as usize)] = slot;
                    }
                }
            }
        }
        let diagonal = (0..free)
            .flat_map(|v| {
                [
                    pattern.col_ptr[2 * v as usize],
                    pattern.col_ptr[2 * v as usize + 1],
                ]
            })
            .collect();
        let matrix = pattern.into_matrix();
        let ordering = vertex_graph_amd(&mesh.triangles, &free_vertex, free as usize)?
            .into_iter()
            .flat_map(|v| [2 * v, 2 * v + 1])
            .collect();
        Ok(Self {
            mesh,
            areas,
            gradients,
            unknown,
            soft_pins,
            soft_weight,
            matrix,
            slots,
            diagonal,
            ordering,
        })
    }

    fn jacobian(&self, face: usize, uvs: &[DVec2]) -> Mat2 {
        jacobian(self.mesh.triangles[face], &self.gradients[face], uvs)
    }

    /// `Σ_t A_t e(σ_t) + w Σ_pins ‖u − p‖²`: infinite once a triangle with area folds.
    fn objective(&self, energy: SlimEnergy, uvs: &[DVec2]) -> f64 {
        let mut total = 0.0;
        for (face, &area) in self.areas.iter().enumerate() {
            if area > 0.0 {
                total += area * energy.value(singular_values(self.jacobian(face, uvs)));
                if !total.is_finite() {
                    return f64::INFINITY;
                }
            }
        }
        let pins: f64 = self
            .soft_pins
            .iter()
            .map(|p| (uvs[p.vertex.index()] - p.uv).length_squared())
            .sum();
        total + self.soft_weight * pins
    }

    /// Faces with area whose map folds or degenerates under `uvs`.
    fn folded_faces(&self, uvs: &[DVec2]) -> usize {
        (0..self.areas.len())
            .filter(|&f| self.areas[f] > 0.0 && singular_values(self.jacobian(f, uvs))[1] <= 0.0)
            .count()
    }

    /// Reweights every triangle at `uvs`, assembles the proxy into `self.matrix` and returns
    /// its right-hand side.
    fn assemble(&mut self, energy: SlimEnergy, uvs: &[DVec2]) -> Vec<f64> {
        let size = self.diagonal.len();
        let mut rhs = vec![0.0; size];
        let values = self.matrix.val_mut();
        values.fill(0.0);
        for (v, &u) in self.unknown.iter().enumerate() {
            if u != u32::MAX {
                values[self.diagonal[u as usize] as usize] += PROXIMAL;
                values[self.diagonal[u as usize + 1] as usize] += PROXIMAL;
                rhs[u as usize] += PROXIMAL * uvs[v].x;
                rhs[u as usize + 1] += PROXIMAL * uvs[v].y;
            }
        }
        for pin in &self.soft_pins {
            let u = self.unknown[pin.vertex.index()];
            if u != u32::MAX {
                values[self.diagonal[u as usize] as usize] += self.soft_weight;
                values[self.diagonal[u as usize + 1] as usize] += self.soft_weight;
                rhs[u as usize] += self.soft_weight * pin.uv.x;
                rhs[u as usize + 1] += self.soft_weight * pin.uv.y;
            }
        }
        for face in 0..self.areas.len() {
            let area = self.areas[face];
            if area == 0.0 {
                continue;
            }
            let g = self.gradients[face];
            let tri = self.mesh.triangles[face];
            let svd = svd2(jacobian(tri, &g, uvs));
            let (target, weight) = energy.reweight(svd.sigma);
            // M = WᵀW = U diag(m²) Uᵀ and M T = U diag(m² t) Vᵀ.
            let m = compose(svd.u, weight, svd.u);
            let mt = compose(svd.u, [weight[0] * target[0], weight[1] * target[1]], svd.v);
            for k in 0..3 {
                let row_vertex = tri[k] as usize;
                let row = self.unknown[row_vertex];
                if row == u32::MAX {
                    continue;
                }
                for alpha in 0..2 {
                    rhs[row as usize + alpha] +=
                        area * (mt[alpha][0] * g[k].x + mt[alpha][1] * g[k].y);
                }
                for l in 0..3 {
                    let stiffness = area * g[k].dot(g[l]);
                    let column_vertex = tri[l] as usize;
                    let column = self.unknown[column_vertex];
                    for alpha in 0..2 {
                        for beta in 0..2 {
                            let value = stiffness * m[alpha][beta];
                            if column == u32::MAX {
                                rhs[row as usize + alpha] -= value * uvs[column_vertex][beta];
                            } else {
                                let slot = self.slots[face][slot_index(k, l, alpha, beta)];
                                if slot != u32::MAX {
                                    values[slot as usize] += value;
                                }
                            }
                        }
                    }
                }
            }
        }
        rhs
    }

    /// The largest step along `direction` before a triangle with area degenerates.
    fn step_to_first_degeneracy(&self, uvs: &[DVec2], direction: &[DVec2]) -> f64 {
        let mut smallest = f64::INFINITY;
        for (face, tri) in self.mesh.triangles.iter().enumerate() {
            if self.areas[face] == 0.0 {
                continue;
            }
            let [a, b, c] = tri.map(|v| v as usize);
            let (e1, e2) = (uvs[b] - uvs[a], uvs[c] - uvs[a]);
            let (f1, f2) = (direction[b] - direction[a], direction[c] - direction[a]);
            // Twice the signed area along the step: q t² + l t + c0.
            let q = f1.perp_dot(f2);
            let l = e1.perp_dot(f2) + f1.perp_dot(e2);
            let c0 = e1.perp_dot(e2);
            smallest = smallest.min(smallest_positive_root(q, l, c0));
        }
        smallest
    }
}

/// The Jacobian of the map of one triangle, from its corners' hat-function gradients.
fn jacobian(tri: [u32; 3], gradients: &[DVec2; 3], uvs: &[DVec2]) -> Mat2 {
    let mut j = [[0.0; 2]; 2];
    for k in 0..3 {
        let uv = uvs[tri[k] as usize];
        j[0][0] += uv.x * gradients[k].x;
        j[0][1] += uv.x * gradients[k].y;
        j[1][0] += uv.y * gradients[k].x;
        j[1][1] += uv.y * gradients[k].y;
    }
    j
}

/// The smallest `t > 0` with `q t² + l t + c = 0`, or infinity.
fn smallest_positive_root(q: f64, l: f64, c: f64) -> f64 {
    let scale = q.abs().max(l.abs()).max(c.abs());
    if scale == 0.0 {
        return f64::INFINITY;
    }
    let (q, l, c) = (q / scale, l / scale, c / scale);
    let positive = |t: f64| if t > 0.0 { t } else { f64::INFINITY };
    if q.abs() < 1e-12 {
        return if l == 0.0 {
            f64::INFINITY
        } else {
            positive(-c / l)
        };
    }
    let discriminant = l * l - 4.0 * q * c;
    if discriminant < 0.0 {
        return f64::INFINITY;
    }
    // The stable pair of roots: t₁ = (−l − sign(l)√Δ) / 2q, t₂ = c / (q t₁).
    let root = discriminant.sqrt();
    let w = -0.5 * (l + root.copysign(l));
    let t1 = w / q;
    let t2 = if w == 0.0 { f64::INFINITY } else { c / w };
    positive(t1).min(positive(t2))
}

/// SLIM from `start`, which must be injective, calling `on_iterate` after every accepted
/// iteration; it returns `false` to stop (a cancelled stream keeps the last iterate).
pub fn slim(
    mesh: &TriMesh,
    topology: &Topology,
    start: &[DVec2],
    pins: &[Pin],
    options: SlimOptions,
    on_iterate: &mut dyn FnMut(&Iterate) -> bool,
) -> Result<ParamResult, ParamError> {
    check_start(mesh, topology, start)?;
    let begin = Instant::now();
    let n = mesh.vertex_count();
    check_pins(pins, n)?;
    let size = start
        .iter()
        .fold(DVec2::INFINITY, |m, p| m.min(*p))
        .distance(start.iter().fold(DVec2::NEG_INFINITY, |m, p| m.max(*p)));
    let (hard, soft, soft_weight) = match options.soft_pin_weight {
        None => {
            if let Some(p) = pins
                .iter()
                .find(|p| start[p.vertex.index()].distance(p.uv) > 1e-9 * size.max(1e-300))
            {
                return Err(ParamError::BadStart(format!(
                    "the start map puts pinned vertex {} at ({}, {}), not at its pin ({}, {}); \
                     hard pins need a start that meets them (use soft pins otherwise)",
                    p.vertex.index(),
                    start[p.vertex.index()].x,
                    start[p.vertex.index()].y,
                    p.uv.x,
                    p.uv.y
                )));
            }
            (pins.to_vec(), Vec::new(), 0.0)
        }
        Some(weight) => (Vec::new(), pins.to_vec(), weight),
    };
    let mut problem = Problem::new(Cow::Borrowed(mesh), start, &hard, soft, soft_weight)?;
    let total_area: f64 = problem.areas.iter().sum();
    if total_area.is_nan() || total_area <= 0.0 {
        return Err(ParamError::BadStart("the chart has no area".into()));
    }
    let folded = problem.folded_faces(start);
    if folded > 0 {
        return Err(ParamError::BadStart(format!(
            "it folds or collapses {folded} of {} triangles; SLIM needs an injective start \
             (Tutte's embedding is one)",
            mesh.face_count()
        )));
    }
    let mut notes = Vec::new();
    let degenerate = problem.areas.iter().filter(|&&a| a == 0.0).count();
    if degenerate > 0 {
        notes.push(format!(
            "{degenerate} triangles without area carry no energy"
        ));
    }
    let assembly_ms = elapsed_ms(begin);

    let mut uvs = start.to_vec();
    // The exponential energy overflows on a start far from isometric: warm up with the
    // symmetric Dirichlet energy until it does not.
    let mut energy = options.energy;
    if energy == SlimEnergy::ExpSymmetricDirichlet && !problem.objective(energy, &uvs).is_finite() {
        energy = SlimEnergy::SymmetricDirichlet;
    }
    let mut warm_up = 0;
    let mut current = problem.objective(energy, &uvs);
    let mut solver: Option<SparseCholesky> = None;
    let mut factorization_ms = 0.0;
    let (mut energies, mut steps, mut iteration_ms) = (Vec::new(), Vec::new(), Vec::new());
    let solve_start = Instant::now();
    for iteration in 1..=options.iterations {
        let iteration_start = Instant::now();
        if energy != options.energy && problem.objective(options.energy, &uvs).is_finite() {
            energy = options.energy;
            current = problem.objective(energy, &uvs);
        }
        if energy != options.energy {
            warm_up += 1;
        }
        let Some((step, next, value)) = iterate(
            &mut problem,
            &mut solver,
            energy,
            &uvs,
            current,
            &mut factorization_ms,
        )?
        else {
            notes.push(format!(
                "iteration {iteration}: no step lowers the energy; stopped"
            ));
            break;
        };
        let decrease = current - value;
        uvs = next;
        current = value;
        let normalized = current / total_area;
        energies.push(normalized);
        steps.push(step);
        iteration_ms.push(elapsed_ms(iteration_start));
        let keep_going = on_iterate(&Iterate {
            iteration,
            uvs: &uvs,
            energy: normalized,
            step,
            elapsed_ms: elapsed_ms(begin),
        });
        let converged = energy == options.energy && decrease <= options.tolerance * current.abs();
        if !keep_going || converged {
            break;
        }
    }
    if warm_up > 0 {
        notes.push(format!(
            "the first {warm_up} iterations minimized the symmetric Dirichlet energy: the \
             exponential one overflows that far from an isometry"
        ));
    }
    notes.push(format!(
        "SLIM ({}): {} iterations, energy {:.6}",
        options.energy.label(),
        energies.len(),
        current / total_area
    ));
    Ok(ParamResult {
        uvs,
        diagnostics: Diagnostics {
            assembly_ms,
            factorization_ms,
            solve_ms: elapsed_ms(solve_start),
            iterations: energies.len(),
            energies,
            steps,
            iteration_ms,
            pins: pins.to_vec(),
            notes,
            ..Default::default()
        },
    })
}

fn check_pins(pins: &[Pin], n: usize) -> Result<(), ParamError> {
    let mut seen = vec![false; n];
    for pin in pins {
        let v = pin.vertex.index();
        if v >= n {
            return Err(ParamError::PinOutOfRange {
                vertex: v as u32,
                count: n,
            });
        }
        if std::mem::replace(&mut seen[v], true) {
            return Err(ParamError::DuplicatePin(v as u32));
        }
    }
    Ok(())
}

/// A drag has settled once an iteration lowers the energy by less than this fraction.
const SETTLED: f64 = 1e-7;

/// Weight of a soft pin (libigl's default): the pin is met to about 1e-5 of the chart's size.
pub const SOFT_PIN_WEIGHT: f64 = 1e5;

/// SLIM under soft pins that move, for a pin drag in the editor: each [`SoftPinDrag::step`]
/// moves the pins' targets and runs iterations from the map the last one left. The line search
/// keeps every triangle's orientation, so the chart stays injective however far the pins go;
/// between steps it only relaxes towards what a full solve with the pins there would give.
/// The pattern is analysed once per drag, each iteration refactorizes.
pub struct SoftPinDrag {
    problem: Problem<'static>,
    solver: Option<SparseCholesky>,
    energy: SlimEnergy,
    uvs: Vec<DVec2>,
    /// Whether the last step's iterations stopped lowering the energy.
    settled: bool,
}

impl SoftPinDrag {
    /// Starts from `start`, which must be injective (the layout on screen, when SLIM made it);
    /// `pins` are the soft pins (their vertices, and their first targets).
    pub fn new(
        mesh: TriMesh,
        start: &[DVec2],
        pins: &[Pin],
        energy: SlimEnergy,
    ) -> Result<Self, ParamError> {
        let problem = Problem::new(Cow::Owned(mesh), start, &[], pins.to_vec(), SOFT_PIN_WEIGHT)?;
        let folded = problem.folded_faces(start);
        if folded > 0 {
            return Err(ParamError::BadStart(format!(
                "it folds or collapses {folded} triangles; a SLIM drag needs an injective start"
            )));
        }
        Ok(Self {
            problem,
            solver: None,
            energy,
            uvs: start.to_vec(),
            settled: false,
        })
    }

    /// Whether the map stopped changing with the pins where they are: more steps with the
    /// same targets would not move it.
    pub fn settled(&self) -> bool {
        self.settled
    }

    /// Moves pin `k` to `targets[k]` and runs up to `iterations` iterations; the map.
    pub fn step(&mut self, targets: &[DVec2], iterations: usize) -> Result<&[DVec2], ParamError> {
        for (pin, &target) in self.problem.soft_pins.iter_mut().zip(targets) {
            pin.uv = target;
        }
        let mut unused_ms = 0.0;
        self.settled = false;
        // The energy with the pins where they now are; each iteration returns the next one.
        let mut current = self.problem.objective(self.energy, &self.uvs);
        for _ in 0..iterations {
            if !current.is_finite() {
                self.settled = true;
                break;
            }
            match iterate(
                &mut self.problem,
                &mut self.solver,
                self.energy,
                &self.uvs,
                current,
                &mut unused_ms,
            )? {
                Some((_, next, value)) => {
                    self.uvs = next;
                    self.settled = current - value <= SETTLED * current.abs();
                    current = value;
                }
                None => self.settled = true,
            }
            if self.settled {
                break;
            }
        }
        Ok(&self.uvs)
    }
}

/// One SLIM iteration from `uvs`, whose energy is `current`: reweight and assemble the proxy,
/// factorize it (the symbolic analysis on the first call only), solve, and search along the
/// direction. The step taken, the new UVs and their energy; `None` when no step lowers it.
fn iterate(
    problem: &mut Problem,
    solver: &mut Option<SparseCholesky>,
    energy: SlimEnergy,
    uvs: &[DVec2],
    current: f64,
    factorization_ms: &mut f64,
) -> Result<Option<(f64, Vec<DVec2>, f64)>, ParamError> {
    let mut rhs = problem.assemble(energy, uvs);
    let factor_start = Instant::now();
    match solver.as_mut() {
        Some(solver) => solver.refactor(&problem.matrix)?,
        None => {
            let ordering = CholeskyOrdering::Custom(problem.ordering.clone());
            *solver = Some(SparseCholesky::new(&problem.matrix, ordering)?);
        }
    }
    *factorization_ms += elapsed_ms(factor_start);
    solver
        .as_ref()
        .expect("factorized")
        .solve_in_place(&mut rhs);
    let direction: Vec<DVec2> = (0..uvs.len())
        .map(|v| match problem.unknown[v] {
            u32::MAX => DVec2::ZERO,
            u => DVec2::new(rhs[u as usize], rhs[u as usize + 1]) - uvs[v],
        })
        .collect();
    Ok(line_search(problem, energy, uvs, &direction, current))
}

/// The flip-avoiding line search: from 0.8 of the step to the first degeneracy (at most the
/// full step), halved until the energy decreases. The step taken, the UVs and their energy.
fn line_search(
    problem: &Problem,
    energy: SlimEnergy,
    uvs: &[DVec2],
    direction: &[DVec2],
    current: f64,
) -> Option<(f64, Vec<DVec2>, f64)> {
    let mut step = (STEP_BEFORE_FLIP * problem.step_to_first_degeneracy(uvs, direction)).min(1.0);
    let mut trial = vec![DVec2::ZERO; uvs.len()];
    for _ in 0..=LINE_SEARCH_HALVINGS {
        for (t, (x, d)) in trial.iter_mut().zip(uvs.iter().zip(direction)) {
            *t = *x + step * *d;
        }
        let value = problem.objective(energy, &trial);
        if value < current {
            return Some((step, trial, value));
        }
        step /= 2.0;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::matrix_from_triplets;

    /// The pattern and slots built from the vertex graph are those of the triplets of every
    /// face's entries (`(face, slot, row, column)` for each stored entry).
    fn for_each_entry_reference(
        mesh: &TriMesh,
        unknown: &[u32],
        mut f: impl FnMut(usize, usize, u32, u32),
    ) {
        for (face, tri) in mesh.triangles.iter().enumerate() {
            for k in 0..3 {
                let row = unknown[tri[k] as usize];
                for l in 0..3 {
                    let column = unknown[tri[l] as usize];
                    if row == u32::MAX || column == u32::MAX {
                        continue;
                    }
                    for alpha in 0..2 {
                        for beta in 0..2 {
                            let (r, c) = (row + alpha as u32, column + beta as u32);
                            if r >= c {
                                f(face, slot_index(k, l, alpha, beta), r, c);
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn pattern_and_slots_match_the_triplets() {
        let mesh = crate::fixtures::perturbed_planar(7, 5, 0.3);
        let topology = crate::mesh::Topology::build(&mesh);
        let start = crate::fixtures::tutte_circle(&mesh, &topology);
        let pins = [Pin {
            vertex: crate::mesh::ids::ChartVertexId::from_index(3),
            uv: start[3],
        }];
        let problem = Problem::new(Cow::Borrowed(&mesh), &start, &pins, Vec::new(), 0.0).unwrap();
        let size = problem.diagonal.len();
        let mut triplets: Vec<(u32, u32, f64)> = (0..size as u32).map(|i| (i, i, 0.0)).collect();
        for_each_entry_reference(&mesh, &problem.unknown, |_, _, r, c| {
            triplets.push((r, c, 0.0))
        });
        let reference = matrix_from_triplets(size, &triplets);
        let ours = problem.matrix.symbolic();
        assert_eq!(ours.col_ptr(), reference.symbolic().col_ptr());
        assert_eq!(ours.row_idx(), reference.symbolic().row_idx());
        let mut expected = vec![[u32::MAX; 36]; mesh.face_count()];
        for_each_entry_reference(&mesh, &problem.unknown, |face, slot, r, c| {
            let range = ours.col_range(c as usize);
            let offset = ours.row_idx()[range.clone()].binary_search(&r).unwrap();
            expected[face][slot] = (range.start + offset) as u32;
        });
        assert_eq!(problem.slots, expected);
        for (i, &d) in problem.diagonal.iter().enumerate() {
            assert_eq!(ours.row_idx()[d as usize] as usize, i);
        }
    }

    #[test]
    fn svd_reconstructs_the_matrix() {
        let mut state = 7u64;
        let mut random = || 4.0 * crate::fixtures::noise(&mut state);
        let sweep: Vec<Mat2> = (0..2000)
            .map(|_| [[random(), random()], [random(), random()]])
            .collect();
        let special = [
            [[1.0, 0.0], [0.0, 1.0]],
            [[2.0, 0.3], [-0.7, 0.5]],
            [[0.0, -1.0], [1.0, 0.0]],
            [[1.0, 2.0], [3.0, 4.0]],
            [[0.2, 0.0], [0.0, -3.0]],
            // Rotations by about ±π, where the half angle changes branch.
            [[-1.0, 1e-9], [-1e-9, -1.0]],
            [[-1.0, -1e-9], [1e-9, -1.0]],
            [[-1.0, 0.0], [0.0, 1.0]],
            [[0.0, 0.0], [0.0, 0.0]],
            [[1.0, 1.0], [1.0, 1.0]],
        ];
        for j in special.into_iter().chain(sweep) {
            let svd = svd2(j);
            for rotation in [svd.u, svd.v] {
                assert!((rotation[0].hypot(rotation[1]) - 1.0).abs() < 1e-12);
            }
            let back = compose(svd.u, svd.sigma, svd.v);
            for r in 0..2 {
                for c in 0..2 {
                    assert!((back[r][c] - j[r][c]).abs() < 1e-12, "{j:?} -> {back:?}");
                }
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            assert!((svd.sigma[0] * svd.sigma[1] - det).abs() < 1e-12);
            assert!(svd.sigma[0] >= svd.sigma[1].abs());
        }
    }

    #[test]
    fn proxy_weights_are_tangent_to_the_energy() {
        // d/dσ [m² (σ − t)²] at σ must equal e'(σ), checked by finite differences.
        for energy in SlimEnergy::ALL.iter().copied() {
            for sigma in [[1.7, 0.4], [1.2, 0.9], [3.0, 2.5]] {
                let (target, weight) = energy.reweight(sigma);
                for k in 0..2 {
                    let h = 1e-6;
                    let (mut up, mut down) = (sigma, sigma);
                    up[k] += h;
                    down[k] -= h;
                    let numeric = (energy.value(up) - energy.value(down)) / (2.0 * h);
                    let proxy = 2.0 * weight[k] * (sigma[k] - target[k]);
                    assert!(
                        (numeric - proxy).abs() < 1e-5 * numeric.abs().max(1.0),
                        "{energy:?} {sigma:?} {k}: {numeric} vs {proxy}"
                    );
                }
            }
        }
    }

    #[test]
    fn smallest_positive_root_of_quadratics() {
        assert!((smallest_positive_root(1.0, -3.0, 2.0) - 1.0).abs() < 1e-12);
        assert!((smallest_positive_root(0.0, -2.0, 1.0) - 0.5).abs() < 1e-12);
        assert_eq!(smallest_positive_root(1.0, 1.0, 1.0), f64::INFINITY);
        assert_eq!(smallest_positive_root(0.0, 1.0, 1.0), f64::INFINITY);
        assert!((smallest_positive_root(-1.0, 0.0, 4.0) - 2.0).abs() < 1e-12);
    }
}
