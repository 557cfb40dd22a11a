//! The one settings type: everything that determines a layout.
//!
//! Every caller (the command line's `unwrap` and `render`, sessions, the editor's worker)
//! builds a [`Settings`] and hands it to [`super::pipeline::compute`]. Its serde form is the
//! session file's `options`; seam edges and pins are kept out of it there (the session lists
//! them at its top level, by vertex pairs and vertices of the mesh file, which outlive the
//! edge numbering of one topology).

use serde::{Deserialize, Serialize};

use crate::choice::Choice;
use crate::mesh::VertexId;
use crate::pack::PackOptions;
use crate::param::slim::SlimEnergy;
use crate::param::{BoundaryShape, BoundarySpacing, Pin};
use crate::unwrap::island_moves::IslandMove;
use crate::unwrap::kept_uvs::KeptUvs;

/// The parametrization method of every chart.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Tutte's barycentric embedding (uniform weights, fixed convex boundary).
    Tutte,
    /// Floater's mean-value coordinates (fixed convex boundary).
    MeanValue,
    /// Harmonic map with cotan weights (fixed convex boundary).
    Harmonic,
    /// Least squares conformal maps (free boundary, pins).
    #[default]
    Lscm,
    /// Spectral conformal parametrization (free boundary, no pins).
    Scp,
    /// Scalable locally injective mappings: minimizes a distortion energy from Tutte's
    /// embedding (or LSCM's, with pins), never flipping a triangle.
    Slim,
    /// As rigid as possible (local/global) from LSCM; the rigidity blends towards ASAP. Can
    /// flip triangles.
    Arap,
    /// ABF++: the angles closest to the surface's that close up into a flat map, then the
    /// angle-based LSCM (pins as LSCM's).
    Abf,
}

impl Choice for Method {
    const ALL: &'static [Self] = &Method::ALL;
    const WHAT: &'static str = "method";
    fn name(self) -> &'static str {
        Method::name(self)
    }
}
crate::choice_text!(Method);

impl Method {
    pub const ALL: [Method; 8] = [
        Method::Tutte,
        Method::MeanValue,
        Method::Harmonic,
        Method::Lscm,
        Method::Scp,
        Method::Slim,
        Method::Arap,
        Method::Abf,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Method::Tutte => "tutte",
            Method::MeanValue => "mean-value",
            Method::Harmonic => "harmonic",
            Method::Lscm => "lscm",
            Method::Scp => "scp",
            Method::Slim => "slim",
            Method::Arap => "arap",
            Method::Abf => "abf",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Method::Tutte => "Tutte (uniform)",
            Method::MeanValue => "Mean value",
            Method::Harmonic => "Harmonic (cotan)",
            Method::Lscm => "LSCM",
            Method::Scp => "Spectral conformal",
            Method::Slim => "SLIM",
            Method::Arap => "ARAP",
            Method::Abf => "ABF++",
        }
    }

    /// Whether the boundary is fixed to a shape (and boundary options apply).
    pub fn has_fixed_boundary(self) -> bool {
        matches!(self, Method::Tutte | Method::MeanValue | Method::Harmonic)
    }

    /// Whether the method honours pins.
    pub fn uses_pins(self) -> bool {
        matches!(self, Method::Lscm | Method::Slim | Method::Abf)
    }

    /// Whether the method iterates (and [`Iterative`] options apply; for ABF++ its
    /// iterations are Newton steps).
    pub fn is_iterative(self) -> bool {
        matches!(self, Method::Slim | Method::Arap | Method::Abf)
    }
}

/// Options of the iterative methods.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Iterative {
    /// Iterations at most (each method also stops once its energy stops falling); `None`: the
    /// method's own default ([`Iterative::iterations_for`]).
    pub iterations: Option<usize>,
    /// The energy SLIM minimizes.
    pub energy: SlimEnergy,
    /// ARAP's λ: 1 as rigid as possible, 0 as similar as possible (conformal).
    pub rigidity: f64,
}

impl Default for Iterative {
    fn default() -> Self {
        Self {
            iterations: None,
            energy: SlimEnergy::SymmetricDirichlet,
            rigidity: 1.0,
        }
    }
}

/// Most iterations a request may ask for.
pub const MAX_ITERATIONS: usize = 10_000;

impl Iterative {
    /// The iterations `method` runs: the user's, or by default 20 for SLIM (which converges
    /// in tens) and 100 for ARAP (whose iterations are cheaper and slower to converge).
    pub fn iterations_for(&self, method: Method) -> usize {
        self.iterations
            .unwrap_or(if method == Method::Arap { 100 } else { 20 })
    }
}

/// Options of the segmentation into charts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Segmentation {
    /// Largest angle between a face's normal and its chart's mean normal, in degrees.
    pub max_angle_degrees: f64,
    /// The distortion budget: the area-weighted mean symmetric Dirichlet energy of the whole
    /// layout that merging charts may reach (each chart scaled to its surface area).
    pub layout_symmetric_dirichlet: f64,
    /// Largest area-weighted mean symmetric Dirichlet energy a chart may keep (larger ones are
    /// split).
    pub max_symmetric_dirichlet: f64,
    /// Largest 95th percentile (by area) of symmetric Dirichlet a merged chart may keep.
    pub max_symmetric_dirichlet_p95: f64,
    /// How many rounds split the charts over the distortion cap in two and unwrap them again.
    /// Charts that flip or overlap themselves are split for up to
    /// [`super::segmentation::SOUNDNESS_ROUNDS`] rounds more.
    pub max_rounds: usize,
    /// Charts smaller than this fraction of the surface are merged into a neighbour when the
    /// union still fits the normal cone.
    pub min_chart_area_fraction: f64,
    /// How much the segmentation prefers seams where the surface is seen least: a split's
    /// border settles on the cheapest cut near it and merges are ranked by the seam they
    /// remove, each edge costing its length times `0.1 + w · visibility`
    /// (`seams::visibility`); 0 weighs length alone.
    pub seam_visibility_weight: f64,
    /// When the layout is packed, a chart whose layout covers less than this fraction of its
    /// convex hull is cut in two along a straight line in UV where the halves cover theirs
    /// best, if that raises the fraction by 0.08 or more (`packing_splits`); the halves are
    /// looked at again, down to parts of `min_chart_area_fraction` of the surface, and the cuts
    /// that save most hull per length of seam are kept, adding at most 15 % to the charts'
    /// borders. Compact charts leave less of the square empty, for a little more seam. 0
    /// never cuts.
    pub min_hull_fill: f64,
}

impl Default for Segmentation {
    fn default() -> Self {
        Self {
            max_angle_degrees: 50.0,
            layout_symmetric_dirichlet: 1.04,
            max_symmetric_dirichlet: 1.1,
            max_symmetric_dirichlet_p95: 1.24,
            max_rounds: 16,
            min_chart_area_fraction: 0.01,
            seam_visibility_weight: 1.0,
            min_hull_fill: 0.75,
        }
    }
}

impl Segmentation {
    /// The default segmentation under one knob, the layout's mean symmetric Dirichlet: each
    /// chart may keep a mean 2.5 times its excess over an isometry and a 95th percentile six
    /// times it (the default 1.04 allows charts 1.1 and 1.24).
    pub fn with_budget(mean: f64) -> Self {
        let excess = mean - 1.0;
        Self {
            layout_symmetric_dirichlet: mean,
            max_symmetric_dirichlet: 1.0 + 2.5 * excess,
            max_symmetric_dirichlet_p95: 1.0 + 6.0 * excess,
            ..Self::default()
        }
    }
}

/// Where the seams come from.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "kebab-case")]
pub enum SeamChoice {
    /// No seams: each component must already be a disk (non-manifold edges are still split).
    None,
    /// Only the cuts needed to make every component a disk.
    #[default]
    Auto,
    /// Sharp edges (dihedral angle above `angle`, degrees), then what else is needed.
    Sharp { angle: f64 },
    /// Segmentation into charts, each cut to a disk; charts that flip, overlap themselves or
    /// exceed the distortion bound are segmented again, finer.
    Charts(Segmentation),
    /// These edges (ids of the mesh's topology, sorted), then what else is needed. A session
    /// lists them at its top level, so they are not part of this value's serde form.
    Edges {
        #[serde(skip)]
        edges: Vec<u32>,
    },
}

impl SeamChoice {
    /// The choice's name, as `--seams` takes it (a seams file is `edges`).
    pub fn mode_name(&self) -> &'static str {
        match self {
            SeamChoice::None => "none",
            SeamChoice::Auto => "auto",
            SeamChoice::Sharp { .. } => "sharp",
            SeamChoice::Charts(_) => "charts",
            SeamChoice::Edges { .. } => "edges",
        }
    }

    /// Hand seams (edge ids), empty for the other choices.
    pub fn edges(&self) -> &[u32] {
        match self {
            SeamChoice::Edges { edges } => edges,
            _ => &[],
        }
    }
}

/// Everything that determines the layout. Small and comparable: undo, the worker's "newest
/// request wins" and the result cache compare it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    pub method: Method,
    /// Boundary shape of the fixed-boundary methods.
    pub boundary: BoundaryShape,
    /// Boundary spacing of the fixed-boundary methods.
    pub spacing: BoundarySpacing,
    pub seams: SeamChoice,
    /// Iterations, energy and rigidity of SLIM and ARAP.
    pub iterative: Iterative,
    /// Pack into the unit square after unwrapping (`None`: charts stay where the method put
    /// them, side by side).
    pub pack: Option<PackOptions>,
    /// Pins by vertex of the input mesh (LSCM only). A session lists them at its top level.
    #[serde(skip)]
    pub pins: Vec<Pin<VertexId>>,
    /// Charts moved by hand (by a face of the input mesh), sorted by face: they keep their
    /// placement, and packing leaves them where they are. A session lists them at its top
    /// level.
    #[serde(skip)]
    pub moves: Vec<IslandMove>,
    /// Faces whose UVs are kept as given, not solved (what "unwrap selected" leaves of the
    /// rest). A session lists them at its top level.
    #[serde(skip)]
    pub kept: KeptUvs,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            method: Method::Lscm,
            boundary: BoundaryShape::Circle,
            spacing: BoundarySpacing::ArcLength,
            seams: SeamChoice::Auto,
            pins: Vec::new(),
            iterative: Iterative::default(),
            pack: Some(PackOptions::default()),
            moves: Vec::new(),
            kept: KeptUvs::default(),
        }
    }
}

/// A setting outside the range it allows.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SettingsError {
    #[error("{name} is {value}, but it must be a number from {low} to {high}")]
    OutOfRange {
        name: &'static str,
        value: String,
        low: String,
        high: String,
    },
    #[error(
        "pin {index} (vertex {vertex}) has UV ({}, {}); pins need finite UVs within ±1e6",
        short_number(*u),
        short_number(*v)
    )]
    PinNotFinite {
        index: usize,
        vertex: VertexId,
        u: f64,
        v: f64,
    },
    #[error(
        "island move {index} (face {face}) is not a finite, invertible map with entries within \
         ±1e6"
    )]
    MoveNotValid { index: usize, face: u32 },
    #[error("the kept UVs of face {face} are not finite numbers within ±1e6")]
    KeptNotFinite { face: u32 },
    #[error(
        "kept UVs need seams by edges: a segmentation would cut the kept islands anew (set the \
         seams by edges, or unwrap every face)"
    )]
    KeptWithSegmentation,
}

/// Largest texture size the packer takes, in texels.
pub const MAX_TEXTURE_SIZE: u32 = 65_536;
/// Largest pin coordinate: beyond it the solve loses every digit of the chart's shape.
pub const MAX_PIN_COORDINATE: f64 = 1e6;
/// Smallest |determinant| of an island move: below it the chart collapses to a line.
pub const MIN_MOVE_DETERMINANT: f64 = 1e-12;

impl Settings {
    /// Checks every value against the range it allows, naming the setting and the range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let range = |name: &'static str, value: f64, low: f64, high: f64| {
            if value.is_finite() && (low..=high).contains(&value) {
                Ok(())
            } else {
                Err(SettingsError::OutOfRange {
                    name,
                    value: value.to_string(),
                    low: low.to_string(),
                    high: high.to_string(),
                })
            }
        };
        if let Some(pack) = &self.pack {
            range(
                "the texture size",
                pack.texture_size as f64,
                1.0,
                MAX_TEXTURE_SIZE as f64,
            )?;
            // A margin of a quarter of the texture leaves room for at least one chart.
            let most = pack.texture_size as f64 / 4.0;
            range("the margin (texels)", pack.margin_texels, 0.0, most)?;
        }
        if let Some(iterations) = self.iterative.iterations {
            range(
                "the iterations",
                iterations as f64,
                1.0,
                MAX_ITERATIONS as f64,
            )?;
        }
        range("the rigidity", self.iterative.rigidity, 0.0, 1.0)?;
        match &self.seams {
            SeamChoice::Sharp { angle } => {
                range("the sharp-edge angle (degrees)", *angle, 0.0, 180.0)?
            }
            SeamChoice::Charts(segmentation) => {
                range(
                    "the segmentation's normal cone (degrees)",
                    segmentation.max_angle_degrees,
                    1.0,
                    180.0,
                )?;
                range(
                    "the segmentation's symmetric Dirichlet bound",
                    segmentation.max_symmetric_dirichlet,
                    1.0,
                    1e6,
                )?;
                range(
                    "the segmentation's budget of mean symmetric Dirichlet",
                    segmentation.layout_symmetric_dirichlet,
                    1.0,
                    1e6,
                )?;
                range(
                    "the segmentation's 95th percentile of symmetric Dirichlet",
                    segmentation.max_symmetric_dirichlet_p95,
                    1.0,
                    1e6,
                )?;
                range(
                    "the segmentation's smallest chart fraction",
                    segmentation.min_chart_area_fraction,
                    0.0,
                    1.0,
                )?;
                range(
                    "the segmentation's smallest hull fill",
                    segmentation.min_hull_fill,
                    0.0,
                    1.0,
                )?;
            }
            _ => {}
        }
        for (index, pin) in self.pins.iter().enumerate() {
            let ok = |x: f64| x.is_finite() && x.abs() <= MAX_PIN_COORDINATE;
            if !(ok(pin.uv.x) && ok(pin.uv.y)) {
                return Err(SettingsError::PinNotFinite {
                    index,
                    vertex: pin.vertex,
                    u: pin.uv.x,
                    v: pin.uv.y,
                });
            }
        }
        for (index, m) in self.moves.iter().enumerate() {
            let t = &m.transform;
            let bounded = t.0.iter().flatten().all(|x| x.abs() <= MAX_PIN_COORDINATE);
            if !(t.is_finite() && bounded && t.determinant().abs() >= MIN_MOVE_DETERMINANT) {
                return Err(SettingsError::MoveNotValid {
                    index,
                    face: m.face,
                });
            }
        }
        if let Some(k) = self.kept.first_out_of_bounds(MAX_PIN_COORDINATE) {
            return Err(SettingsError::KeptNotFinite { face: k.face });
        }
        if !self.kept.is_empty() && matches!(self.seams, SeamChoice::Charts(_)) {
            return Err(SettingsError::KeptWithSegmentation);
        }
        Ok(())
    }
}

/// A number as a message shows it: huge or tiny ones in scientific notation, not 300 digits.
fn short_number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serde_form_keeps_edges_and_pins_out() {
        let settings = Settings {
            seams: SeamChoice::Edges { edges: vec![3, 4] },
            pins: vec![Pin {
                vertex: VertexId(1),
                uv: glam::DVec2::ONE,
            }],
            ..Default::default()
        };
        let text = serde_json::to_string(&settings).unwrap();
        assert!(text.contains(r#""seams":{"mode":"edges"}"#), "{text}");
        assert!(!text.contains("pins"), "{text}");
        let back: Settings = serde_json::from_str(&text).unwrap();
        assert_eq!(back.seams, SeamChoice::Edges { edges: vec![] });
        assert!(back.pins.is_empty());
    }

    #[test]
    fn iterative_options_round_trip_and_old_files_get_the_defaults() {
        let settings = Settings {
            method: Method::Slim,
            iterative: Iterative {
                iterations: Some(7),
                energy: SlimEnergy::Conformal,
                rigidity: 0.25,
            },
            ..Default::default()
        };
        let text = serde_json::to_string(&settings).unwrap();
        assert!(text.contains(r#""energy":"conformal""#), "{text}");
        let back: Settings = serde_json::from_str(&text).unwrap();
        assert_eq!(back, settings);
        // A session written before the iterative methods has no such field.
        let old: Settings = serde_json::from_str(r#"{"method": "lscm"}"#).unwrap();
        assert_eq!(old.iterative, Iterative::default());
        assert_eq!(old.iterative.iterations_for(Method::Arap), 100);
        assert_eq!(old.iterative.iterations_for(Method::Slim), 20);
        let bad = Settings {
            iterative: Iterative {
                rigidity: 1.5,
                ..Default::default()
            },
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("rigidity"));
    }

    #[test]
    fn charts_carry_their_segmentation() {
        let text = r#"{"seams": {"mode": "charts", "max_angle_degrees": 30}}"#;
        let settings: Settings = serde_json::from_str(text).unwrap();
        let SeamChoice::Charts(segmentation) = settings.seams else {
            panic!("{:?}", settings.seams)
        };
        assert_eq!(segmentation.max_angle_degrees, 30.0);
        assert_eq!(segmentation.max_rounds, Segmentation::default().max_rounds);
    }

    #[test]
    fn names_parse_back() {
        for &method in Method::ALL.iter() {
            assert_eq!(method.name().parse::<Method>(), Ok(method));
        }
        let error = "slim2".parse::<Method>().unwrap_err().to_string();
        assert!(error.contains("unknown method `slim2`"), "{error}");
        assert!(error.contains("tutte, mean-value"), "{error}");
    }

    #[test]
    fn out_of_range_values_are_named() {
        let mut settings = Settings::default();
        settings.pack.as_mut().unwrap().margin_texels = f64::NAN;
        let error = settings.validate().unwrap_err().to_string();
        assert!(error.contains("margin"), "{error}");
        settings.pack.as_mut().unwrap().margin_texels = -50.0;
        assert!(settings.validate().is_err());
        settings.pack.as_mut().unwrap().margin_texels = 4.0;
        settings.pack.as_mut().unwrap().texture_size = 0;
        assert!(settings.validate().is_err());
        settings.pack = None;
        settings.pins.push(Pin {
            vertex: VertexId(0),
            uv: glam::DVec2::new(1e308, 0.0),
        });
        assert!(settings.validate().is_err());
    }
}
