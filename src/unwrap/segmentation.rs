//! Segmentation into charts, then unwrapping, then splitting in two the charts that fail their
//! checks (flips, self-overlaps, too much distortion), until none fails; then merging
//! neighbours back while the layout stays within its distortion budget. Distortion splits
//! stop after `max_rounds`; a chart that flips or overlaps itself is split for up to
//! [`SOUNDNESS_ROUNDS`] rounds more, since a layout must be sound (a single triangle always
//! is, so these splits end). A noisy scan needs them: its splitting can run out of rounds
//! with a chart still overlapping itself.
//!
//! Charts are grown by normal cone (`seams::segment`), small ones merged, and their borders
//! shortened (`seams::smooth_borders`, again after each split, between the new halves only).
//! A split's border is first moved to the cheapest cut near it (`seams::cheapest_border`),
//! each edge costing its length weighed by how visible the surface is there.
//! Each round cuts only the labels that changed (`super::chart_pieces`, label by label, on all
//! cores) and solves only the charts that changed (the [`ChartCache`]); the solve time
//! reported is the sum. A chart already failing is not searched for overlaps. A chart its
//! method cannot solve (its faces with area meeting at a vertex only, between faces with no
//! area) fails too, and is split; one left so at the end is the run's error. A split must
//! leave area on both sides (other seeds are tried when it does not, as collapsed vertices
//! make edges of no length that the cheapest border follows); a chart with one face with
//! area among faces with none stays whole. Once no chart fails, neighbouring charts
//! are merged ([`super::chart_merging`]; not when the user pinned vertices, whose charts the
//! pins define), and one more round cuts and checks the merged charts, whose solves the merge
//! left in the cache. The rounds solve on all cores and report no iterates; when the caller
//! listens for them, the final charts solved in this run are solved again in turn, reporting
//! theirs ([`solve_charts_heard_again`]). When the layout is packed, the charts that fill
//! their convex hulls poorly are then cut for packing ([`super::packing_splits`]), within
//! [`PACKING_SEAM_FRACTION`] more border, and one more round checks the parts.

use std::collections::BTreeSet;

use glam::DVec2;

use super::chart_cache::ChartCache;
use super::chart_merging::{
    DistortionBudget, MergeInputs, MergedChart, chart_energies, merge_charts, try_disk,
};
use super::chart_pieces::{PieceChart, assemble, cut_piece, with_seams};
use super::charts::{
    Chart, ChartSet, SolvedCharts, non_manifold_edges, solve_charts_heard_again,
    solve_charts_or_lay_as_points,
};
use super::packing_splits::{CutOptions, keep_within, packing_parts};
use super::pipeline::Progress;
use super::{Segmentation, Settings, UnwrapError};
use crate::distortion::{Measure, MeasureOptions, overlapping_pairs_among, triangle_maps_among};
use crate::mesh::{Topology, TriMesh, UvLayout};
use crate::seams::cheapest_border::settle_border;
use crate::seams::segment::{grow_charts, merge_small_charts, split_in_two};
use crate::seams::smooth_borders::smooth_borders;

/// Rounds after `max_rounds` in which charts that flip or overlap themselves are still split.
pub const SOUNDNESS_ROUNDS: usize = 48;

/// How much the cuts for packing may add to the charts' borders (the seams between charts and
/// the mesh's own boundary), as a fraction of them.
pub const PACKING_SEAM_FRACTION: f64 = 0.15;

/// Segments `mesh` under `segmentation` and solves the charts with `settings`.
pub fn segment_and_solve(
    mesh: &TriMesh,
    topology: &Topology,
    segmentation: &Segmentation,
    settings: &Settings,
    progress: &Progress,
    cache: &mut ChartCache,
) -> Result<(ChartSet, SolvedCharts), UnwrapError> {
    let all: Vec<u32> = (0..mesh.face_count() as u32).collect();
    // What cutting each edge costs, for the splits' borders and the merges' ranks.
    let seam_cost = crate::seams::visibility::edge_seam_costs(
        mesh,
        topology,
        segmentation.seam_visibility_weight,
    );
    let mut labels = grow_charts(mesh, topology, &all, segmentation.max_angle_degrees, 0);
    let min_area = mesh.total_area() * segmentation.min_chart_area_fraction;
    merge_small_charts(
        mesh,
        topology,
        &mut labels,
        min_area,
        segmentation.max_angle_degrees,
    );
    smooth_borders(mesh, topology, &mut labels, |_| true);
    let mut notes = Vec::new();
    non_manifold_edges(topology, &mut notes);
    let mut round = 0;
    // The charts of earlier rounds, by their faces.
    let mut seen: BTreeSet<Vec<u32>> = BTreeSet::new();
    let mut solve_ms = 0.0;
    // The charts of each label, cut on their own; a label whose faces changed is cut again.
    // Indexed by label (labels stay few: two more per split).
    let mut pieces: Vec<Option<Vec<PieceChart>>> = Vec::new();
    // Whether the charts were merged yet (once, after the splitting converges), and from how
    // many.
    let mut merged = false;
    let mut charts_before_merging = 0;
    // Whether a chart over the distortion cap was left whole, the distortion splits' rounds
    // having run out.
    let mut left_over_cap = false;
    // Whether the charts were cut for packing yet (once, after merging), and how many charts
    // were cut into how many parts.
    let cuts_for_packing_allowed = segmentation.min_hull_fill > 0.0
        && settings.pack.is_some()
        && settings.pins.is_empty()
        && settings.moves.is_empty();
    let mut cut_for_packing = false;
    let mut charts_cut_for_packing = (0, 0);
    // The rounds' solves report no iterates: the final charts' are heard at the end.
    let heard = progress.on_iterate.is_some() && settings.method.is_iterative();
    let quiet = Progress {
        on_iterate: None,
        ..*progress
    };
    let finish = |chart_set: ChartSet,
                  mut result: SolvedCharts,
                  cache: &mut ChartCache|
     -> Result<(ChartSet, SolvedCharts), UnwrapError> {
        if heard {
            progress.stage(super::pipeline::Stage::Solving);
            let again = solve_charts_heard_again(
                &chart_set.cut_mesh,
                &chart_set.charts,
                settings,
                cache,
                progress,
            )?;
            result = SolvedCharts {
                solve_ms: result.solve_ms + again.solve_ms,
                ..again
            };
        }
        Ok((with_seams(mesh, topology, chart_set), result))
    };
    loop {
        progress.stage(super::pipeline::Stage::Segmenting { round: round + 1 });
        let label_count = labels.iter().max().map_or(0, |&m| m as usize + 1);
        pieces.resize_with(label_count, || None);
        let mut faces_of: Vec<Vec<u32>> = vec![Vec::new(); label_count];
        for (f, &label) in labels.iter().enumerate() {
            if pieces[label as usize].is_none() {
                faces_of[label as usize].push(f as u32);
            }
        }
        let to_cut: Vec<(usize, Vec<u32>)> = faces_of
            .into_iter()
            .enumerate()
            .filter(|(_, faces)| !faces.is_empty())
            .collect();
        let cut =
            crate::parallel::map_items(&to_cut, |(_, faces)| cut_piece(mesh, topology, faces, &[]));
        for ((label, _), charts) in to_cut.iter().zip(cut) {
            pieces[*label] = Some(charts?);
        }
        let all: Vec<PieceChart> = pieces
            .iter_mut()
            .filter_map(Option::take)
            .flatten()
            .collect();
        let (chart_set, input_vertices) = assemble(mesh, topology, all, notes.clone());
        // A chart its method cannot solve is split like one that fails its checks.
        let (mut result, _, mut unsolved) = solve_charts_or_lay_as_points(
            &chart_set.cut_mesh,
            &chart_set.charts,
            settings,
            cache,
            &quiet,
        )?;
        // The charts this round made are checked; one found in the cache from an earlier
        // solve is checked all the same, so a layout does not depend on what came before.
        let fresh: Vec<bool> = chart_set
            .charts
            .iter()
            .map(|c| seen.insert(c.faces.clone()))
            .collect();
        // Each round solves only the new charts; the time that counts is the sum.
        solve_ms += result.solve_ms;
        result.solve_ms = solve_ms;
        // Past `max_rounds` a chart over the distortion cap is left as it is.
        let distortion_splits = round < segmentation.max_rounds;
        let checked: Vec<u32> = (0..mesh.face_count() as u32)
            .filter(|&f| fresh[result.layout.face_chart[f as usize] as usize])
            .collect();
        // Which charts fail: flipped triangles, self-overlaps, or too much distortion.
        let layout = &result.layout;
        let mut bad = vec![false; layout.chart_count];
        // For a chart that overlaps itself, the split goes between an overlapping pair.
        let mut split_seeds: Vec<Option<(u32, u32)>> = vec![None; layout.chart_count];
        let mut energy = vec![(0.0, 0.0); layout.chart_count];
        for (&f, map) in checked
            .iter()
            .zip(triangle_maps_among(mesh, layout, &checked))
        {
            let c = layout.face_chart[f as usize] as usize;
            // A face with no area on the surface has none in UV either: that is no failure
            // of the chart, and splitting it off would leave a chart that cannot be unwrapped.
            bad[c] |= map.flipped || (map.degenerate && map.area > 0.0);
            let value = Measure::SymmetricDirichlet.evaluate(&map, MeasureOptions::default());
            if value.is_finite() {
                energy[c].0 += value * map.area;
                energy[c].1 += map.area;
            }
        }
        for &(c, _) in &unsolved {
            bad[c] = true;
        }
        for (c, &(weighted, area)) in energy.iter().enumerate() {
            let over_cap = area > 0.0 && weighted / area > segmentation.max_symmetric_dirichlet;
            bad[c] |= distortion_splits && over_cap;
            left_over_cap |= !distortion_splits && over_cap;
        }
        // A chart already failing is split anyway: looking for its overlaps would only cost.
        let still_good: Vec<u32> = checked
            .iter()
            .copied()
            .filter(|&f| !bad[layout.face_chart[f as usize] as usize])
            .collect();
        for (a, b) in overlapping_pairs_among(mesh, layout, &still_good) {
            let (ca, cb) = (layout.face_chart[a as usize], layout.face_chart[b as usize]);
            if ca == cb {
                bad[ca as usize] = true;
                split_seeds[ca as usize].get_or_insert((a, b));
            }
        }
        let splittable: Vec<usize> = (0..layout.chart_count)
            .filter(|&c| fresh[c] && bad[c] && chart_set.charts[c].faces.len() > 1)
            .collect();
        let out_of_rounds = round >= segmentation.max_rounds + SOUNDNESS_ROUNDS;
        if splittable.is_empty() || out_of_rounds {
            // A chart no split could help (one seen before, or out of rounds) keeps its error.
            if !unsolved.is_empty() {
                return Err(unsolved.swap_remove(0).1);
            }
            if !merged && settings.pins.is_empty() && !out_of_rounds {
                merged = true;
                progress.stage(super::pipeline::Stage::Merging);
                let unions = merge_round(
                    mesh,
                    topology,
                    &chart_set,
                    layout,
                    settings,
                    segmentation,
                    &seam_cost,
                    progress,
                );
                if progress.cancelled() {
                    return Err(UnwrapError::Cancelled);
                }
                if !unions.is_empty() {
                    charts_before_merging = chart_set.charts.len();
                    relabel_merged(&mut labels, &mut pieces, &chart_set, unions, cache);
                    round += 1;
                    continue;
                }
            }
            if !cut_for_packing && !out_of_rounds && cuts_for_packing_allowed {
                cut_for_packing = true;
                progress.stage(super::pipeline::Stage::CuttingForPacking);
                let budget = distortion_budget(segmentation);
                let solve = |faces: &[u32]| try_disk(mesh, topology, faces, settings, budget);
                let options = CutOptions {
                    min_fill: segmentation.min_hull_fill,
                    min_area: mesh.total_area() * segmentation.min_chart_area_fraction,
                    seam_cost: &seam_cost,
                    solve: &solve,
                };
                let mut parts = crate::parallel::map_items(&chart_set.charts, |chart| {
                    let uvs: Vec<DVec2> = chart
                        .faces
                        .iter()
                        .flat_map(|&f| &layout.corner_uvs[3 * f as usize..3 * f as usize + 3])
                        .copied()
                        .collect();
                    packing_parts(mesh, topology, &chart.faces, &uvs, &options)
                });
                if progress.cancelled() {
                    return Err(UnwrapError::Cancelled);
                }
                let seams = border_length(mesh, topology, &layout.face_chart);
                keep_within(&mut parts, PACKING_SEAM_FRACTION * seams);
                if parts.iter().any(|p| p.count() > 1) {
                    // Each chart its own label, and each part past a cut chart's first a new
                    // one; the charts left whole keep their pieces, the cut ones are cut again.
                    let count = chart_set.charts.len();
                    pieces.clear();
                    pieces.resize_with(count, || None);
                    let mut next = count as u32;
                    let kept = chart_set.charts.into_iter().zip(input_vertices);
                    for (c, ((chart, input_vertex), parts_of_chart)) in kept.zip(parts).enumerate()
                    {
                        let (part, parts) = (&parts_of_chart.part, parts_of_chart.count());
                        if parts == 1 {
                            for &f in &chart.faces {
                                labels[f as usize] = c as u32;
                            }
                            let piece = PieceChart {
                                chart,
                                input_vertex,
                            };
                            pieces[c] = Some(vec![piece]);
                            continue;
                        }
                        charts_cut_for_packing.0 += 1;
                        charts_cut_for_packing.1 += parts as usize;
                        for (&f, &p) in chart.faces.iter().zip(part) {
                            labels[f as usize] = if p == 0 { c as u32 } else { next + p - 1 };
                        }
                        next += parts - 1;
                        // The parts as solved: the next round finds them in the cache.
                        for (key, solved) in parts_of_chart.solved_parts() {
                            cache.insert(key, solved, false);
                        }
                    }
                    round += 1;
                    continue;
                }
            }
            let mut note = format!(
                "segmentation: {} charts after {round} rounds of splitting charts that flipped, \
                 overlapped themselves or exceeded symmetric Dirichlet {}",
                layout.chart_count, segmentation.max_symmetric_dirichlet,
            );
            if left_over_cap {
                note += &format!(
                    " (over it only in the first {} rounds: charts over it after them were \
                     left whole)",
                    segmentation.max_rounds
                );
            }
            if charts_before_merging > 0 {
                note += &format!(", and of merging {charts_before_merging} charts");
            }
            if charts_cut_for_packing.0 > 0 {
                note += &format!(
                    ", {} of them parts of {} charts cut for packing (each had covered less \
                     than {} of its convex hull)",
                    charts_cut_for_packing.1, charts_cut_for_packing.0, segmentation.min_hull_fill
                );
            }
            if !splittable.is_empty() {
                note += &format!(
                    "; {} charts still flip or overlap themselves: the rounds ran out",
                    splittable.len()
                );
            }
            let mut chart_set = chart_set;
            chart_set.notes.push(note);
            return finish(chart_set, result, cache);
        }
        round += 1;
        // Keep the pieces of the labels that do not change, for the next round; a label with
        // a chart to split is cut again (with any other chart it has).
        let label_of = |chart: &Chart| labels[chart.faces[0] as usize];
        let changed: BTreeSet<u32> = splittable
            .iter()
            .map(|&c| label_of(&chart_set.charts[c]))
            .collect();
        let mut to_split = Vec::with_capacity(splittable.len());
        let kept = chart_set.charts.into_iter().zip(input_vertices).enumerate();
        for (c, (chart, input_vertex)) in kept {
            let label = label_of(&chart);
            if !changed.contains(&label) {
                let piece = PieceChart {
                    chart,
                    input_vertex,
                };
                pieces[label as usize]
                    .get_or_insert_with(Vec::new)
                    .push(piece);
            } else if splittable.binary_search(&c).is_ok() {
                to_split.push((chart.faces, split_seeds[c]));
            }
        }
        // Split on all cores; the labels of split `k` are `first + 2k` and `first + 2k + 1`.
        let first_label = label_count as u32;
        let halves = crate::parallel::map_items(&to_split, |(faces, seeds)| {
            split_with_area_on_both_sides(mesh, topology, faces, *seeds, &seam_cost)
        });
        for (k, ((faces, _), half)) in to_split.iter().zip(&halves).enumerate() {
            for (&f, &h) in faces.iter().zip(half) {
                labels[f as usize] = first_label + 2 * k as u32 + h;
            }
        }
        smooth_borders(mesh, topology, &mut labels, |label| label >= first_label);
        // Shortening a border along edges of no length can move every face with area to one
        // side, and make the chart whole again: such a split is kept as it was made.
        for (k, ((faces, _), half)) in to_split.iter().zip(&halves).enumerate() {
            let first = first_label + 2 * k as u32;
            let smoothed: Vec<u32> = faces
                .iter()
                .map(|&f| labels[f as usize].wrapping_sub(first).min(2))
                .collect();
            if half.contains(&1) && !both_have_area(mesh, faces, &smoothed) {
                for (&f, &h) in faces.iter().zip(half) {
                    labels[f as usize] = first + h;
                }
            }
        }
    }
}

/// `faces` split in two (halves 0 and 1, in the order of `faces`) around `seeds` (or two
/// far-apart faces), its border settled on the cheapest cut near it by `seam_cost`, with
/// area on both sides; all 0 when no split has.
fn split_with_area_on_both_sides(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    seeds: Option<(u32, u32)>,
    seam_cost: &[f64],
) -> Vec<u32> {
    // A half with no area (zero-area triangles split off) has nothing to flatten. The
    // cheapest border runs along edges of no length where vertices were collapsed, and
    // can cut off just such a half; the split is then made without settling its
    // border, then from two far-apart faces instead of the given seeds, and last from
    // the two faces with area farthest apart. A chart with only one face with area
    // stays whole, as it was (and solved).
    let has_area = |half: &[u32]| both_have_area(mesh, faces, half);
    let tries = [seeds, None];
    let seed_tries = if seeds.is_some() {
        &tries[..]
    } else {
        &tries[1..]
    };
    for (&seeds, settle) in seed_tries
        .iter()
        .flat_map(|seeds| [(seeds, true), (seeds, false)])
    {
        let mut half = split_in_two(mesh, topology, faces, seeds, 0);
        if settle {
            settle_border(topology, faces, &mut half, seam_cost);
        }
        if has_area(&half) {
            return half;
        }
    }
    let centroid = |f: u32| {
        let [a, b, c] = mesh.triangles[f as usize].map(|v| mesh.positions[v as usize]);
        (a + b + c) / 3.0
    };
    let with_area = || {
        faces
            .iter()
            .copied()
            .filter(|&f| mesh.triangle_area(f as usize) > 0.0)
    };
    if let Some(first) = with_area().next() {
        let from = centroid(first);
        // Another face than the first even where two faces lie on one another.
        let farthest = with_area()
            .filter(|&f| f != first)
            .map(|f| (centroid(f).distance_squared(from), f))
            .fold((f64::NEG_INFINITY, first), |best, next| {
                if next.0 > best.0 { next } else { best }
            })
            .1;
        let half = split_in_two(mesh, topology, faces, Some((first, farthest)), 0);
        if farthest != first && has_area(&half) {
            return half;
        }
    }
    vec![0; faces.len()]
}

/// Whether both halves of `faces` (`half[i]` 0 or 1 for `faces[i]`; any other value is in
/// neither) have area.
fn both_have_area(mesh: &TriMesh, faces: &[u32], half: &[u32]) -> bool {
    let mut area = [0.0; 3];
    for (&f, &h) in faces.iter().zip(half) {
        area[h.min(2) as usize] += mesh.triangle_area(f as usize);
    }
    area[0].min(area[1]) > 1e-12 * (area[0] + area[1] + area[2])
}

/// The unions of `chart_set`'s charts (solved as `layout`) that keep the layout within the
/// segmentation's budget, pairs ranked by `seam_cost`.
#[allow(clippy::too_many_arguments)] // each is a distinct input of the merge, documented here
fn merge_round(
    mesh: &TriMesh,
    topology: &Topology,
    chart_set: &ChartSet,
    layout: &UvLayout,
    settings: &Settings,
    segmentation: &Segmentation,
    seam_cost: &[f64],
    progress: &Progress,
) -> Vec<MergedChart> {
    let faces: Vec<&[u32]> = chart_set
        .charts
        .iter()
        .map(|c| c.faces.as_slice())
        .collect();
    let budget = distortion_budget(segmentation);
    let energy = chart_energies(mesh, layout);
    let inputs = MergeInputs {
        mesh,
        topology,
        charts: &faces,
        energy: &energy,
        settings,
        budget,
        seam_cost,
    };
    merge_charts(&inputs, &|| progress.cancelled())
}

/// Gives each union of `unions` a label of its own and each other chart one too, and leaves
/// every label to be cut again; the unions' solves go into `cache`, where the next round
/// finds them.
fn relabel_merged(
    labels: &mut [u32],
    pieces: &mut Vec<Option<Vec<PieceChart>>>,
    chart_set: &ChartSet,
    unions: Vec<MergedChart>,
    cache: &mut ChartCache,
) {
    for (c, chart) in chart_set.charts.iter().enumerate() {
        for &f in &chart.faces {
            labels[f as usize] = c as u32;
        }
    }
    let first_union = chart_set.charts.len() as u32;
    for (label, union) in (first_union..).zip(unions) {
        for &f in &union.faces {
            labels[f as usize] = label;
        }
        let (key, solved) = union.solved;
        cache.insert(key, solved, false);
    }
    pieces.clear();
}

/// What the merges and the cuts for packing hold each chart and the layout to.
fn distortion_budget(segmentation: &Segmentation) -> DistortionBudget {
    DistortionBudget {
        mean: segmentation.layout_symmetric_dirichlet,
        chart_mean: segmentation.max_symmetric_dirichlet,
        chart_p95: segmentation.max_symmetric_dirichlet_p95,
    }
}

/// The 3D length of the charts' borders (`face_chart`): the edges between faces of different
/// charts and the mesh's boundary edges, each once.
fn border_length(mesh: &TriMesh, topology: &Topology, face_chart: &[u32]) -> f64 {
    let mut length = 0.0;
    for (e, &[a, b]) in topology.edges.iter().enumerate() {
        let border = match topology.edge_faces(e as u32) {
            [_] => true,
            [f, g] => face_chart[*f as usize] != face_chart[*g as usize],
            _ => false,
        };
        if border {
            length += mesh.positions[a as usize].distance(mesh.positions[b as usize]);
        }
    }
    length
}
