//! Each chart's method, with the start map the iterative ones need.
//!
//! - SLIM starts from Tutte's embedding on a circle (injective by Tutte's theorem, and the
//!   start libigl's SLIM is usually given). With user pins it starts from LSCM with the same
//!   pins, which puts them exactly where asked, and holds them hard; when that LSCM map folds a
//!   triangle, from Tutte with soft pins instead, so the start is still injective.
//! - ARAP starts from LSCM (free boundary, automatic pins), which is close to the ARAP
//!   solution in shape.

use glam::DVec2;

use super::flaps::without_flaps;
use super::{Method, Settings};
use crate::linalg::SolveError;
use crate::mesh::{ChartVertexId, Topology, TriMesh};
use crate::param::abf::{AbfOptions, abf};
use crate::param::arap::{ArapOptions, arap};
use crate::param::slim::{SOFT_PIN_WEIGHT, SlimOptions, slim};
use crate::param::{
    self, BoundaryShape, BoundarySpacing, Iterate, ParamError, ParamResult, Pin, folded_triangles,
};
use crate::unwrap::Chart;

/// Parametrizes one chart with `settings.method`, reporting each iterate of an iterative
/// method to `on_iterate` (which returns `false` to stop the iterations there). `listening`:
/// whether the iterates' UVs are used (ABF++ computes them for it only then).
pub fn solve_chart(
    chart: &Chart,
    settings: &Settings,
    pins: &[Pin],
    listening: bool,
    on_iterate: &mut dyn FnMut(&Iterate) -> bool,
) -> Result<ParamResult, ParamError> {
    let mesh = &chart.mesh;
    if has_no_area(mesh) {
        return Err(ParamError::NoArea);
    }
    let result = solve_around_flaps(chart, settings, pins, listening, on_iterate);
    match result {
        Err(ParamError::Solve(SolveError::NotPositiveDefinite | SolveError::Singular)) => {
            Err(sliver_diagnosis(chart)
                .or_else(|| no_area_joints(chart))
                .unwrap_or_else(|| result.unwrap_err()))
        }
        other => other,
    }
}

/// Relative to its longest edge, a triangle lower than this is a sliver.
const SLIVER_HEIGHT: f64 = 1e-6;

/// Why a chart's factorization failed, when slivers are the cause.
fn sliver_diagnosis(chart: &Chart) -> Option<ParamError> {
    let slivers: Vec<usize> = (0..chart.mesh.face_count())
        .filter(|&f| {
            let (twice_area, longest) = chart.mesh.twice_area_and_longest_squared(f);
            // height = 2A / longest edge; compared with the longest edge.
            twice_area > 0.0 && twice_area < SLIVER_HEIGHT * longest
        })
        .collect();
    let first = *slivers.first()?;
    Some(ParamError::Slivers {
        count: slivers.len(),
        first_face: chart.faces[first],
    })
}

/// Why a chart's factorization failed, when its triangles with area fall apart into parts
/// that only triangles with no area hold together (`super::area_parts`).
fn no_area_joints(chart: &Chart) -> Option<ParamError> {
    let parts = super::area_parts::area_parts(chart)?;
    let first =
        (0..chart.mesh.face_count()).find(|&f| super::flaps::has_no_area(&chart.mesh, f))?;
    Some(ParamError::JoinedByNoArea {
        parts: parts.iter().max().map_or(0, |&p| p as usize + 1),
        first_face: chart.faces[first],
    })
}

/// [`solve_chart`], with vertices that lie on no triangle with area placed after the rest
/// (`super::flaps`).
fn solve_around_flaps(
    chart: &Chart,
    settings: &Settings,
    pins: &[Pin],
    listening: bool,
    on_iterate: &mut dyn FnMut(&Iterate) -> bool,
) -> Result<ParamResult, ParamError> {
    let mesh = &chart.mesh;
    let Some(reduced) = without_flaps(mesh) else {
        return solve_mesh(mesh, &chart.topology, settings, pins, listening, on_iterate);
    };
    let mut chart_vertex = vec![0u32; reduced.mesh.vertex_count()];
    for (v, &k) in reduced.kept.iter().enumerate() {
        if k != u32::MAX {
            chart_vertex[k as usize] = v as u32;
        }
    }
    let kept_pins: Option<Vec<Pin>> = pins
        .iter()
        .map(|p| {
            let k = reduced.kept[p.vertex.index()];
            (k != u32::MAX).then_some(Pin {
                vertex: ChartVertexId(k),
                uv: p.uv,
            })
        })
        .collect();
    // A pin on a flap vertex: nothing sound to do but try the chart as it is.
    let Some(kept_pins) = kept_pins else {
        return solve_mesh(mesh, &chart.topology, settings, pins, listening, on_iterate);
    };
    let mut on_reduced_iterate = |iterate: &Iterate| {
        // An iterate may carry no UVs (ABF++'s steps, when no one shows them): nothing to
        // expand then.
        if iterate.uvs.is_empty() {
            return on_iterate(iterate);
        }
        let uvs = reduced.expand(mesh, iterate.uvs);
        on_iterate(&Iterate {
            uvs: &uvs,
            ..*iterate
        })
    };
    let mut result = solve_mesh(
        &reduced.mesh,
        &reduced.topology,
        settings,
        &kept_pins,
        listening,
        &mut on_reduced_iterate,
    )?;
    result.uvs = reduced.expand(mesh, &result.uvs);
    for pin in &mut result.diagnostics.pins {
        pin.vertex = ChartVertexId(chart_vertex[pin.vertex.index()]);
    }
    let flap_vertices = reduced.kept.iter().filter(|&&k| k == u32::MAX).count();
    result.diagnostics.notes.push(format!(
        "{flap_vertices} vertices lie on no triangle with area (collinear or collapsed corners): \
         the chart was solved without their triangles, and they were placed along them"
    ));
    Ok(result)
}

/// [`solve_chart`] on a mesh whose every vertex has a triangle with area.
fn solve_mesh(
    mesh: &TriMesh,
    topology: &Topology,
    settings: &Settings,
    pins: &[Pin],
    listening: bool,
    on_iterate: &mut dyn FnMut(&Iterate) -> bool,
) -> Result<ParamResult, ParamError> {
    let (shape, spacing) = (settings.boundary, settings.spacing);
    let iterations = settings.iterative.iterations_for(settings.method);
    let mut result = match settings.method {
        Method::Tutte => param::tutte(mesh, topology, shape, spacing)?,
        Method::MeanValue => param::mean_value(mesh, topology, shape, spacing)?,
        Method::Harmonic => param::harmonic(mesh, topology, shape, spacing)?,
        Method::Lscm => param::lscm(mesh, topology, pins)?,
        Method::Scp => param::spectral_conformal(mesh, topology)?,
        Method::Slim => {
            let tutte = || {
                param::tutte(
                    mesh,
                    topology,
                    BoundaryShape::Circle,
                    BoundarySpacing::ArcLength,
                )
                .map(|r| at_surface_scale(mesh, r.uvs))
            };
            let mut options = SlimOptions {
                iterations,
                energy: settings.iterative.energy,
                ..Default::default()
            };
            let mut start_note = None;
            let start: Vec<DVec2> = if pins.is_empty() {
                tutte()?
            } else {
                let lscm = param::lscm(mesh, topology, pins)?.uvs;
                let folded = folded_triangles(mesh, &lscm);
                if folded == 0 {
                    lscm
                } else {
                    options.soft_pin_weight = Some(SOFT_PIN_WEIGHT);
                    start_note = Some(format!(
                        "SLIM started from Tutte with soft pins: LSCM with these pins folds \
                         {folded} triangles"
                    ));
                    tutte()?
                }
            };
            let mut result = slim(mesh, topology, &start, pins, options, on_iterate)?;
            result.diagnostics.notes.extend(start_note);
            result
        }
        Method::Abf => {
            let options = AbfOptions { iterations };
            abf(mesh, topology, pins, options, listening, on_iterate)?
        }
        Method::Arap => {
            let start = param::lscm(mesh, topology, &[])?.uvs;
            let options = ArapOptions {
                iterations,
                rigidity: settings.iterative.rigidity,
                ..Default::default()
            };
            let mut result = arap(mesh, topology, &start, options, on_iterate)?;
            let folded = folded_triangles(mesh, &result.uvs);
            if folded > 0 {
                result.diagnostics.notes.push(format!(
                    "ARAP folded or collapsed {folded} triangles (its energy does not forbid it; SLIM does)"
                ));
            }
            result
        }
    };
    if !pins.is_empty() && !settings.method.uses_pins() {
        result.diagnostics.notes.push(format!(
            "{} pins ignored: only LSCM, SLIM and ABF++ use pins",
            pins.len()
        ));
    }
    Ok(result)
}

/// `uvs` scaled about their centroid so that their area is the surface's: the start SLIM
/// converges fastest from, since its energy is at its lowest near that scale.
fn at_surface_scale(mesh: &crate::mesh::TriMesh, mut uvs: Vec<DVec2>) -> Vec<DVec2> {
    let scale = param::surface_area_scale(mesh, &uvs);
    if scale.is_finite() && scale > 0.0 {
        let centroid = uvs.iter().sum::<DVec2>() / uvs.len() as f64;
        uvs.iter_mut()
            .for_each(|uv| *uv = centroid + (*uv - centroid) * scale);
    }
    uvs
}

/// Whether a chart's triangles have no area to speak of: below 1e-12 of its bounding box's
/// squared diagonal (a collinear strip, or every triangle collapsed). Every method would put
/// all its vertices on one point or fail to factorize.
pub(super) fn has_no_area(mesh: &TriMesh) -> bool {
    let Some((low, high)) = mesh.bounding_box() else {
        return false;
    };
    let area = mesh.total_area();
    area.is_nan() || area <= 1e-12 * (high - low).length_squared()
}
