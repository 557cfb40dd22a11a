//! Lessons: scenes generated in code that each show one idea of the lecture, with a short
//! text and the figures that make the point (a mesh, how its layout is made, the measure to
//! look at). The editor's Lessons menu opens them; `uvlab lesson NAME -o DIR` writes each
//! figure's picture and numbers, for slides.
//!
//! A figure's layout is made by a method through the one pipeline ([`Settings`]), or by a map
//! projection of the sphere ([`projections`]), which no method computes.

pub mod projections;

use std::sync::Arc;

use crate::distortion::Measure;
use crate::fixtures;
use crate::mesh::{Topology, TriMesh, UvLayout};
use crate::param::BoundaryShape;
use crate::unwrap::pipeline::{self, Outcome, PipelineError, Progress};
use crate::unwrap::{Method, SeamChoice, Settings};
use projections::Projection;

/// How a figure's layout is made.
#[derive(Clone, Debug, PartialEq)]
pub enum Make {
    /// A method, through the pipeline.
    Method(Settings),
    /// A projection of the unit sphere, vertex by vertex, as one chart.
    Projection(Projection),
}

/// One figure of a lesson.
#[derive(Clone, Debug)]
pub struct Figure {
    /// What it shows, in a few words (the picture's caption).
    pub caption: String,
    pub mesh: Arc<TriMesh>,
    pub make: Make,
    /// The measure its heatmap shows.
    pub measure: Measure,
}

impl Figure {
    fn new(caption: impl Into<String>, mesh: &Arc<TriMesh>, make: Make, measure: Measure) -> Self {
        Self {
            caption: caption.into(),
            mesh: mesh.clone(),
            make,
            measure,
        }
    }

    /// The figure's layout with its distortion.
    pub fn compute(&self) -> Result<Outcome, PipelineError> {
        let topology = Topology::build(&self.mesh);
        match &self.make {
            Make::Method(settings) => {
                pipeline::compute(&self.mesh, &topology, settings, &Progress::default())
            }
            Make::Projection(projection) => {
                let uvs = into_unit_square(&projection.project_all(&self.mesh.positions));
                let layout = UvLayout::single_chart(&self.mesh, &uvs);
                Ok(pipeline::describe(&self.mesh, layout))
            }
        }
    }
}

/// `uvs` scaled uniformly and moved to sit centred in the unit square, as a packed layout
/// would (a projection's own units are the sphere's).
fn into_unit_square(uvs: &[glam::DVec2]) -> Vec<glam::DVec2> {
    let (lo, hi) = uvs.iter().fold(
        (glam::DVec2::INFINITY, glam::DVec2::NEG_INFINITY),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let size = (hi - lo).max_element();
    if !(size > 0.0 && size.is_finite()) {
        return uvs.to_vec();
    }
    let offset = glam::DVec2::splat(0.5) - 0.5 * (lo + hi) / size;
    uvs.iter().map(|&p| p / size + offset).collect()
}

/// A lesson: its name (for the command line), title, text and figures.
#[derive(Clone, Debug)]
pub struct Lesson {
    pub name: &'static str,
    pub title: &'static str,
    pub text: &'static str,
    pub figures: Vec<Figure>,
}

/// The lessons' names, in the menu's order.
pub const NAMES: [&str; 7] = [
    "developable",
    "projections",
    "boundary",
    "negative-weights",
    "resolution",
    "cuts",
    "overlap",
];

/// The title of lesson `name` (without building its scenes).
pub fn title(name: &str) -> &'static str {
    match name {
        "developable" => "Developable vs curved",
        "projections" => "Map projections on a sphere cap",
        "boundary" => "Fixed vs free boundary",
        "negative-weights" => "Negative cotan weights",
        "resolution" => "Resolution independence",
        "cuts" => "More cuts, less distortion",
        "overlap" => "Local vs global injectivity",
        _ => "",
    }
}

/// The lesson called `name`, its scenes built.
pub fn lesson(name: &str) -> Option<Lesson> {
    Some(match name {
        "developable" => developable(),
        "projections" => projections_lesson(),
        "boundary" => boundary(),
        "negative-weights" => negative_weights(),
        "resolution" => resolution(),
        "cuts" => cuts(),
        "overlap" => overlap(),
        _ => return None,
    })
}

/// `method` with the default seams and packing (charts side by side in the unit square).
fn method(method: Method) -> Settings {
    Settings {
        method,
        ..Default::default()
    }
}

fn fixed_circle(method: Method) -> Settings {
    Settings {
        boundary: BoundaryShape::Circle,
        ..self::method(method)
    }
}

fn developable() -> Lesson {
    let cylinder = Arc::new(fixtures::cylinder_patch(16));
    let cone = Arc::new(fixtures::cone_patch(16));
    let cap = Arc::new(fixtures::sphere_cap(12, 36, 70.0));
    let arap = || Make::Method(method(Method::Arap));
    Lesson {
        name: "developable",
        title: title("developable"),
        text: "A cylinder and a cone can be unrolled: cut open, they flatten with no stretch at \
               all, every measure at its ideal. A sphere cap cannot: its Gaussian curvature is \
               not zero, and Gauss's Theorema Egregium says an isometry keeps it, so any map to \
               the plane stretches somewhere. ARAP, the most rigid map, shows how much.",
        figures: vec![
            Figure::new(
                "half cylinder, ARAP",
                &cylinder,
                arap(),
                Measure::SymmetricDirichlet,
            ),
            Figure::new(
                "cone patch, ARAP",
                &cone,
                arap(),
                Measure::SymmetricDirichlet,
            ),
            Figure::new(
                "sphere cap (70°), ARAP",
                &cap,
                arap(),
                Measure::SymmetricDirichlet,
            ),
        ],
    }
}

fn projections_lesson() -> Lesson {
    let cap = Arc::new(fixtures::sphere_cap(16, 48, 70.0));
    let figure = |caption: &str, make, measure| Figure::new(caption, &cap, make, measure);
    Lesson {
        name: "projections",
        title: title("projections"),
        text: "Cartographers met this problem first. The stereographic projection keeps angles \
               (conformal ratio 1) and lets areas grow towards the rim; Lambert's azimuthal \
               projection keeps areas (area ratio 1) and shears shapes instead; Mercator keeps \
               angles with areas growing fastest. LSCM finds a conformal map of its own, \
               harmonic maps fix the rim to a circle, and SLIM trades angle for area.",
        figures: vec![
            figure(
                "stereographic",
                Make::Projection(Projection::Stereographic),
                Measure::ConformalRatio,
            ),
            figure(
                "Lambert azimuthal equal-area",
                Make::Projection(Projection::LambertEqualArea),
                Measure::AreaRatio,
            ),
            figure(
                "Mercator (transverse)",
                Make::Projection(Projection::Mercator),
                Measure::AreaRatio,
            ),
            figure(
                "LSCM",
                Make::Method(method(Method::Lscm)),
                Measure::ConformalRatio,
            ),
            figure(
                "harmonic, rim on a circle",
                Make::Method(fixed_circle(Method::Harmonic)),
                Measure::ConformalRatio,
            ),
            figure(
                "SLIM",
                Make::Method(method(Method::Slim)),
                Measure::SymmetricDirichlet,
            ),
        ],
    }
}

/// A figure made by `settings`, its heatmap on the conformal ratio.
fn conformal_figure(caption: &str, mesh: &Arc<TriMesh>, settings: Settings) -> Figure {
    Figure::new(
        caption,
        mesh,
        Make::Method(settings),
        Measure::ConformalRatio,
    )
}

fn boundary() -> Lesson {
    // A long strip: a circle is the wrong shape for its boundary.
    let strip = Arc::new(fixtures::grid(24, |s, t| {
        let angle = 0.8 * std::f64::consts::PI * s;
        glam::DVec3::new(4.0 * angle.cos(), 4.0 * angle.sin(), t)
    }));
    let figure = |caption: &str, settings| conformal_figure(caption, &strip, settings);
    Lesson {
        name: "boundary",
        title: title("boundary"),
        text: "Tutte and harmonic maps need the boundary fixed first, here on a circle. A long \
               strip forced into a circle is squashed across and stretched along, however good \
               the interior weights. LSCM leaves the boundary free and finds the shape the strip \
               wants: nearly no angle distortion.",
        figures: vec![
            figure("Tutte, boundary on a circle", fixed_circle(Method::Tutte)),
            figure(
                "harmonic, boundary on a circle",
                fixed_circle(Method::Harmonic),
            ),
            figure("LSCM, free boundary", method(Method::Lscm)),
        ],
    }
}

fn negative_weights() -> Lesson {
    let strip = Arc::new(fixtures::obtuse_strip());
    let figure = |caption: &str, settings| conformal_figure(caption, &strip, settings);
    Lesson {
        name: "negative-weights",
        title: title("negative-weights"),
        text: "Cotan weights are negative on edges opposite two obtuse angles, and then Tutte's \
               theorem no longer holds: a harmonic map may fold triangles over (drawn red). \
               Tutte's uniform weights and Floater's mean-value weights are positive, so their \
               maps into a convex boundary never flip, on any mesh.",
        figures: vec![
            figure("harmonic (cotan weights)", fixed_circle(Method::Harmonic)),
            figure("Tutte (uniform weights)", fixed_circle(Method::Tutte)),
            figure(
                "mean value (positive weights)",
                fixed_circle(Method::MeanValue),
            ),
        ],
    }
}

fn resolution() -> Lesson {
    let cylinder = |s: f64, t: f64| {
        let angle = std::f64::consts::PI * s;
        glam::DVec3::new(angle.cos(), 2.0 * t, angle.sin())
    };
    let regular = Arc::new(fixtures::grid(16, cylinder));
    // The same surface with its columns crowded to one side.
    let graded = Arc::new(fixtures::grid(16, move |s, t| cylinder(s * s, t)));
    let lscm = || Make::Method(method(Method::Lscm));
    let tutte = || Make::Method(fixed_circle(Method::Tutte));
    let m = Measure::ConformalRatio;
    Lesson {
        name: "resolution",
        title: title("resolution"),
        text: "A parametrization of the surface should not depend on how it was tessellated. \
               LSCM discretizes a smooth energy, so two tessellations of one half cylinder give \
               the same map. Tutte's uniform weights see only the connectivity: where the \
               triangles crowd, the map crowds too.",
        figures: vec![
            Figure::new("LSCM, regular tessellation", &regular, lscm(), m),
            Figure::new("LSCM, graded tessellation", &graded, lscm(), m),
            Figure::new("Tutte, regular tessellation", &regular, tutte(), m),
            Figure::new("Tutte, graded tessellation", &graded, tutte(), m),
        ],
    }
}

/// Meridian cuts on a sphere of `rings × sectors`: `count` full meridians, evenly spaced.
pub fn meridian_cuts(topology: &Topology, rings: usize, sectors: usize, count: usize) -> Vec<u32> {
    let south = (1 + (rings - 1) * sectors) as u32;
    let ring = |r: usize, s: usize| (1 + (r - 1) * sectors + s) as u32;
    let mut edges = Vec::new();
    for k in 0..count {
        let s = k * sectors / count.max(1);
        let mut path = vec![0u32];
        path.extend((1..rings).map(|r| ring(r, s)));
        path.push(south);
        for pair in path.windows(2) {
            if let Some(edge) = topology.find_edge(pair[0], pair[1]) {
                edges.push(edge);
            }
        }
    }
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// The most cuts of the cuts lesson.
pub const MAX_CUTS: usize = 8;

fn cuts() -> Lesson {
    let (rings, sectors) = (16, 48);
    let sphere = Arc::new(fixtures::uv_sphere(rings, sectors));
    let topology = Topology::build(&sphere);
    let figures = (1..=MAX_CUTS)
        .map(|count| {
            let settings = Settings {
                seams: SeamChoice::Edges {
                    edges: meridian_cuts(&topology, rings, sectors, count),
                },
                ..method(Method::Lscm)
            };
            let caption = if count == 1 {
                "1 cut (one meridian)".to_string()
            } else {
                format!("{count} cuts ({count} lunes)")
            };
            Figure::new(
                caption,
                &sphere,
                Make::Method(settings),
                Measure::SymmetricDirichlet,
            )
        })
        .collect();
    Lesson {
        name: "cuts",
        title: title("cuts"),
        text: "A closed surface must be cut before it can be flattened, and each cut buys less \
               distortion with more seam. Cut along one meridian, the sphere opens into one \
               chart stretched badly at the poles; cut along more, it peels into lunes like an \
               orange, each nearly developable. The plot is distortion against seam length.",
        figures,
    }
}

fn overlap() -> Lesson {
    let strip = Arc::new(fixtures::helicoid_strip(40, 1.4, 0.3));
    Lesson {
        name: "overlap",
        title: title("overlap"),
        text: "No triangle of this LSCM map is flipped: it is locally injective. But the helicoid \
               strip winds more than once around its axis, and flattened conformally it winds \
               more than a full turn of the plane too, so the chart overlaps itself (hatched). \
               Local injectivity does not give a bijection; cut the chart or pack it in pieces.",
        figures: vec![Figure::new(
            "helicoid strip, LSCM",
            &strip,
            Make::Method(method(Method::Lscm)),
            Measure::ConformalRatio,
        )],
    }
}
