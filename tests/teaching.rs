//! The teaching views' arithmetic, without a window: the histogram that the editor brushes,
//! and the legend's scale it lies on.

use uvlab::distortion::Measure;
use uvlab::distortion::histogram::Histogram;
use uvlab::fixtures::shared_mesh;
use uvlab::mesh::Topology;
use uvlab::render::heat_scale::{HeatRange, HeatScale};
use uvlab::render::scene::face_values;
use uvlab::unwrap::pipeline::{self, Progress};
use uvlab::unwrap::{Method, Settings};

/// Camelhead under LSCM: long tails in every measure, so all three kinds of bin are used.
fn camelhead_lscm() -> (uvlab::mesh::TriMesh, pipeline::Outcome) {
    let mesh = shared_mesh("camelhead.obj");
    let topology = Topology::build(&mesh);
    let settings = Settings {
        method: Method::Lscm,
        ..Default::default()
    };
    let outcome = pipeline::compute(&mesh, &topology, &settings, &Progress::default()).unwrap();
    (mesh, outcome)
}

fn surface_area(mesh: &uvlab::mesh::TriMesh) -> f64 {
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum()
}

/// The histogram on the legend's axis, for `measure`, with 40 bins between the ends.
fn histogram_of(outcome: &pipeline::Outcome, measure: Measure) -> (Vec<f64>, Histogram) {
    let values = face_values(&outcome.maps, measure);
    let areas: Vec<f64> = outcome.maps.iter().map(|m| m.area).collect();
    let scale = HeatScale::new(measure, &values, &areas, HeatRange::Auto);
    let histogram = Histogram::new(&values, &areas, scale.low, scale.high, 40, scale.is_log());
    (values, histogram)
}

#[test]
fn histogram_bins_sum_to_the_surface_area() {
    let (mesh, outcome) = camelhead_lscm();
    let area = surface_area(&mesh);
    for measure in [
        Measure::ConformalRatio,
        Measure::Dirichlet,
        Measure::AreaRatio,
        Measure::AngleDistortion,
    ] {
        let (_, histogram) = histogram_of(&outcome, measure);
        let counted = histogram.total() + histogram.undefined_area;
        assert!(
            (counted - area).abs() <= 1e-9 * area,
            "{measure:?}: bins hold {counted}, the surface is {area}"
        );
        let inner: f64 = histogram.area[1..=40].iter().sum();
        assert!(
            inner > 0.5 * area,
            "{measure:?}: most of the area is on the bar"
        );
        assert!(
            histogram.area[41] > 0.0,
            "{measure:?}: the tail above the 95th percentile has its own bin"
        );
    }
}

/// Brushing bins selects the faces whose values lie in those bins' value range, and no
/// other: checked against the ranges themselves, not against `bin_of`.
#[test]
fn brushing_a_bin_range_selects_exactly_the_triangles_in_it() {
    let (_, outcome) = camelhead_lscm();
    for measure in [Measure::ConformalRatio, Measure::Dirichlet] {
        let (values, histogram) = histogram_of(&outcome, measure);
        for (first, last) in [(1, 1), (5, 12), (30, 40), (38, 41), (0, 3)] {
            let low = if first == 0 {
                f64::NEG_INFINITY
            } else {
                histogram.bin_range(first).0
            };
            let high = if last == 41 {
                f64::INFINITY
            } else {
                histogram.bin_range(last).1
            };
            let brushed = histogram.faces_in(&values, first, last);
            let brushed_set: std::collections::BTreeSet<u32> = brushed.iter().copied().collect();
            let mut within = 0;
            for (f, &v) in values.iter().enumerate() {
                let inside = v >= low && (v < high || (v == high && last >= 40));
                // A value within a rounding step of a bin edge may fall on either side.
                let near_edge = (v - low).abs() <= 1e-12 * v.abs().max(1.0)
                    || (v - high).abs() <= 1e-12 * v.abs().max(1.0);
                if near_edge {
                    continue;
                }
                assert_eq!(
                    brushed_set.contains(&(f as u32)),
                    inside,
                    "{measure:?} bins {first}..={last}: face {f} with value {v} (range {low}..{high})"
                );
                within += inside as usize;
            }
            assert!(
                first == 0 || within > 0,
                "{measure:?} bins {first}..={last} hold triangles"
            );
        }
    }
}
