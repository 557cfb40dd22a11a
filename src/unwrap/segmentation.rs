//! Segmentation into charts, then unwrapping, then splitting in two the charts that fail their
//! checks (flips, self-overlaps, too much distortion), until none fails or the rounds run out.
//!
//! Charts are grown by normal cone (`seams::segment`), small ones merged; each round solves
//! only the charts that changed (the [`ChartCache`]), and the solve time reported is the sum.

use super::charts::{ChartCache, ChartSet, SolvedCharts, cut_into_charts, solve_charts};
use super::pipeline::Progress;
use super::{SeamChoice, Segmentation, Settings, UnwrapError};
use crate::distortion::{Measure, MeasureOptions, overlapping_pairs_among, triangle_maps};
use crate::mesh::{Topology, TriMesh};
use crate::seams::segment::{grow_charts, merge_small_charts, split_in_two};

/// Segments `mesh` under `segmentation` and solves the charts with `settings`.
pub fn segment_and_solve(
    mesh: &TriMesh,
    topology: &Topology,
    segmentation: &Segmentation,
    settings: &Settings,
    progress: &Progress,
) -> Result<(ChartSet, SolvedCharts), UnwrapError> {
    let all: Vec<u32> = (0..mesh.face_count() as u32).collect();
    let mut labels = grow_charts(mesh, topology, &all, segmentation.max_angle_degrees, 0);
    let min_area = mesh.total_area() * segmentation.min_chart_area_fraction;
    merge_small_charts(
        mesh,
        topology,
        &mut labels,
        min_area,
        segmentation.max_angle_degrees,
    );
    let mut round = 0;
    let mut cache = ChartCache::new();
    let mut solve_ms = 0.0;
    loop {
        let seams: Vec<u32> = (0..topology.edges.len() as u32)
            .filter(|&e| {
                let faces = topology.edge_faces(e);
                faces.len() == 2 && labels[faces[0] as usize] != labels[faces[1] as usize]
            })
            .collect();
        let chart_set = cut_into_charts(mesh, topology, &SeamChoice::Edges { edges: seams })?;
        let (mut result, fresh) = solve_charts(
            &chart_set.cut_mesh,
            &chart_set.charts,
            settings,
            &mut cache,
            progress,
        )?;
        // Each round solves only the new charts; the time that counts is the sum.
        solve_ms += result.solve_ms;
        result.solve_ms = solve_ms;
        if round >= segmentation.max_rounds {
            return Ok((chart_set, result));
        }
        let checked: Vec<u32> = (0..mesh.face_count() as u32)
            .filter(|&f| fresh[result.layout.face_chart[f as usize] as usize])
            .collect();
        // Which charts fail: flipped triangles, self-overlaps, or too much distortion.
        let layout = &result.layout;
        let mut bad = vec![false; layout.chart_count];
        // For a chart that overlaps itself, the split goes between an overlapping pair.
        let mut split_seeds: Vec<Option<(u32, u32)>> = vec![None; layout.chart_count];
        let mut energy = vec![(0.0, 0.0); layout.chart_count];
        for (f, map) in triangle_maps(mesh, layout).iter().enumerate() {
            let c = layout.face_chart[f] as usize;
            // A face with no area on the surface has none in UV either: that is no failure
            // of the chart, and splitting it off would leave a chart that cannot be unwrapped.
            bad[c] |= map.flipped || (map.degenerate && map.area > 0.0);
            let value = Measure::SymmetricDirichlet.evaluate(map, MeasureOptions::default());
            if value.is_finite() {
                energy[c].0 += value * map.area;
                energy[c].1 += map.area;
            }
        }
        for (c, &(weighted, area)) in energy.iter().enumerate() {
            bad[c] |= area > 0.0 && weighted / area > segmentation.max_symmetric_dirichlet;
        }
        for (a, b) in overlapping_pairs_among(mesh, layout, &checked) {
            let (ca, cb) = (layout.face_chart[a as usize], layout.face_chart[b as usize]);
            if ca == cb {
                bad[ca as usize] = true;
                split_seeds[ca as usize].get_or_insert((a, b));
            }
        }
        let splittable: Vec<usize> = (0..layout.chart_count)
            .filter(|&c| fresh[c] && bad[c] && chart_set.charts[c].faces.len() > 1)
            .collect();
        if splittable.is_empty() {
            let mut chart_set = chart_set;
            chart_set.notes.push(format!(
                "segmentation: {} charts after {round} rounds of splitting charts that flipped, \
                 overlapped themselves or exceeded symmetric Dirichlet {}",
                layout.chart_count, segmentation.max_symmetric_dirichlet
            ));
            return Ok((chart_set, result));
        }
        round += 1;
        let mut next_label = labels.iter().max().map_or(0, |m| m + 1);
        for c in splittable {
            let faces = &chart_set.charts[c].faces;
            let new = split_in_two(mesh, topology, faces, split_seeds[c], next_label);
            next_label += 2;
            for (&f, &l) in faces.iter().zip(&new) {
                labels[f as usize] = l;
            }
        }
    }
}
