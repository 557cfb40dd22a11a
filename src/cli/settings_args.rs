//! The unwrap settings on the command line: one `clap::Args` struct, flattened into `unwrap`
//! and `render`, so both take the same options with the same defaults. It turns into the
//! core's [`Settings`] in one place, [`SettingsArgs::settings`].
//!
//! The core names its choices ([`Choice`]); [`choice`] adapts them to clap, listing the
//! allowed names in `--help` and in errors.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use clap::builder::{PossibleValuesParser, TypedValueParser};

use crate::choice::Choice;
use crate::io;
use crate::mesh::{SurfaceWithAttributes, Topology};
use crate::pack::PackOptions;
use crate::param::slim::SlimEnergy;
use crate::param::{BoundaryShape, BoundarySpacing};
use crate::unwrap::pipeline;
use crate::unwrap::{Iterative, Method, SeamChoice, Segmentation, Settings};

/// A clap parser for a core choice: its names, parsed with [`Choice::from_name`].
pub fn choice<T: Choice + Send + Sync + Clone>() -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(T::ALL.iter().map(|v| v.name()))
        .map(|name| T::from_name(&name).expect("clap checked the name"))
}

/// A clap parser for a finite number in `low..=high`.
pub fn finite_in(low: f64, high: f64) -> impl Fn(&str) -> Result<f64, String> + Clone {
    move |text: &str| {
        let value: f64 = text
            .trim()
            .parse()
            .map_err(|_| format!("`{text}` is not a number"))?;
        if value.is_finite() && (low..=high).contains(&value) {
            Ok(value)
        } else {
            Err(format!(
                "{text} is outside the allowed range {low} to {high}"
            ))
        }
    }
}

#[derive(Debug, Clone, clap::Args)]
pub struct SettingsArgs {
    /// Parametrization method of every chart [default: lscm; `render` shows a file's own UVs
    /// when it has them and no method is given].
    #[arg(long, value_parser = choice::<Method>())]
    pub method: Option<Method>,
    /// Boundary shape of the fixed-boundary methods (tutte, mean-value, harmonic).
    #[arg(long, value_parser = choice::<BoundaryShape>(), default_value = "circle")]
    pub boundary: BoundaryShape,
    /// Boundary spacing of the fixed-boundary methods.
    #[arg(long, value_parser = choice::<BoundarySpacing>(), default_value = "arc-length")]
    pub spacing: BoundarySpacing,
    /// Seams: auto (only the cuts needed to make disks), none (each part must already be a
    /// disk), charts (segment into near-flat charts), sharp (edges sharper than --angle, then
    /// auto), keep (the input's own UV seams, then auto), or a file with one edge `VA VB` a
    /// line (then auto).
    #[arg(long, default_value = "auto")]
    pub seams: String,
    /// Dihedral angle in degrees above which an edge counts as sharp (--seams sharp).
    #[arg(long, default_value_t = 60.0, value_parser = finite_in(0.0, 180.0))]
    pub angle: f64,
    /// The distortion budget of --seams charts: the layout's mean symmetric Dirichlet energy
    /// (1 is an isometry; each chart may keep 2.5 times the excess, and 6 times it at its 95th
    /// percentile). Lower cuts more charts, higher fewer.
    #[arg(long, default_value_t = Segmentation::default().layout_symmetric_dirichlet,
          value_parser = finite_in(1.001, 10.0))]
    pub max_distortion: f64,
    /// How much --seams charts prefers seams where the surface is seen least (in folds and
    /// hollows), 0 (by length alone) to 10; the default is 1.
    #[arg(long, default_value_t = Segmentation::default().seam_visibility_weight,
          value_parser = finite_in(0.0, 10.0))]
    pub seam_visibility: f64,
    /// With --seams charts and packing, a chart that covers less than this fraction of its
    /// convex hull in UV is cut in two where its halves cover theirs best, so that packing
    /// wastes less of the square, for a little more seam; 0 (never) to 1.
    #[arg(long, default_value_t = Segmentation::default().min_hull_fill,
          value_parser = finite_in(0.0, 1.0))]
    pub min_hull_fill: f64,
    /// Iterations of slim (default 20) and arap (default 100), Newton steps of abf (default
    /// 20), 1 to 10000; each also stops once it has converged.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub iterations: Option<u32>,
    /// The energy slim minimizes.
    #[arg(long, value_parser = choice::<SlimEnergy>(), default_value = "symmetric-dirichlet")]
    pub energy: SlimEnergy,
    /// ARAP's rigidity, 0 (as similar as possible: conformal) to 1 (as rigid as possible).
    #[arg(long, default_value_t = 1.0, value_parser = finite_in(0.0, 1.0))]
    pub rigidity: f64,
    /// Pins for lscm, slim and abf: one `VERTEX U V` a line, vertices 0-based in the input's order.
    #[arg(long)]
    pub pins: Option<PathBuf>,
    /// Pack the charts into the unit square, scaled to a uniform texel density (the default).
    #[arg(long, overrides_with = "no_pack")]
    pub pack: bool,
    /// Leave the charts where the method put them, side by side.
    #[arg(long, overrides_with = "pack")]
    pub no_pack: bool,
    /// Gap between packed charts, in texels of --texture-size (0 to a quarter of it).
    #[arg(long, default_value_t = 4.0, value_parser = finite_in(0.0, 16384.0))]
    pub margin: f64,
    /// Texture size the margin is measured in, texels (1 to 65536).
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub texture_size: u32,
}

impl SettingsArgs {
    /// The core's settings for `surface` (loaded from `input`): seams and pins files read and
    /// checked against the mesh, every value validated.
    pub fn settings(
        &self,
        input: &Path,
        surface: &SurfaceWithAttributes,
        topology: &Topology,
    ) -> anyhow::Result<Settings> {
        let mesh = &surface.mesh;
        let seams = match self.seams.as_str() {
            "none" => SeamChoice::None,
            "auto" => SeamChoice::Auto,
            "sharp" => SeamChoice::Sharp { angle: self.angle },
            "charts" => SeamChoice::Charts(Segmentation {
                seam_visibility_weight: self.seam_visibility,
                min_hull_fill: self.min_hull_fill,
                ..Segmentation::with_budget(self.max_distortion)
            }),
            "keep" => {
                let Some(uvs) = surface.corner_uvs.clone() else {
                    anyhow::bail!(
                        "{}: --seams keep needs UVs in the input, and it has none; use \
                         --seams auto or a seams file",
                        input.display()
                    );
                };
                pipeline::seams_of_uvs(mesh, topology, uvs)
            }
            file => SeamChoice::Edges {
                edges: io::seams_file::load(Path::new(file), topology, mesh.vertex_count())?,
            },
        };
        let pins = match &self.pins {
            Some(path) => io::pins::load(path, mesh.vertex_count())?,
            None => Vec::new(),
        };
        let settings = Settings {
            method: self.method.unwrap_or_default(),
            boundary: self.boundary,
            spacing: self.spacing,
            seams,
            pins,
            moves: Vec::new(),
            kept: Default::default(),
            iterative: Iterative {
                iterations: self.iterations.map(|n| n as usize),
                energy: self.energy,
                rigidity: self.rigidity,
            },
            pack: (!self.no_pack).then_some(PackOptions {
                margin_texels: self.margin,
                texture_size: self.texture_size,
                allow_rotation: true,
                keep_chart_scale: false,
            }),
        };
        settings
            .validate()
            .with_context(|| format!("{}: invalid options", input.display()))?;
        Ok(settings)
    }
}
