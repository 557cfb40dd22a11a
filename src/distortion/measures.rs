//! The distortion measures of the lecture, as functions of the singular values σ1 ≥ σ2 of a
//! triangle's Jacobian in the chosen direction.
//!
//! | measure | formula | ideal | reference |
//! |---|---|---|---|
//! | Dirichlet | (σ1² + σ2²)/2 | 1 | Pinkall & Polthier 1993 |
//! | conformal | (σ1 − σ2)²/2 | 0 | Lévy et al. 2002 |
//! | conformal ratio | σ1/σ2 | 1 | |
//! | MIPS | σ1/σ2 + σ2/σ1 | 2 | Hormann & Greiner 2000 |
//! | area-preserving MIPS | (σ1/σ2 + σ2/σ1)(σ1σ2 + 1/(σ1σ2))^θ | 2·2^θ | Degener et al. 2003 |
//! | Green–Lagrange | (σ1² − 1)² + (σ2² − 1)² | 0 | Maillot et al. 1993 |
//! | L² stretch | √((σ1² + σ2²)/2) | 1 | Sander et al. 2001 |
//! | L∞ stretch | σ1 | 1 | Sander et al. 2001 |
//! | symmetric stretch | max(σ1, 1/σ2) | 1 | Sorkine et al. 2002 |
//! | area ratio | σ1σ2 | 1 | |
//! | symmetric Dirichlet | (σ1² + σ1⁻² + σ2² + σ2⁻²)/4 | 1 | Smith & Schaefer 2015 |
//! | angle distortion | mean \|UV angle − 3D angle\| in degrees | 0 | |

use super::TriangleMap;

/// Which map a measure is evaluated on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// The parametrization P: UV → surface, as the lecture and Sander's stretch define them
    /// (σ of `[P_u P_v]`): a stretch above 1 means a texel covers more than its share of surface.
    #[default]
    UvToSurface,
    /// The flattening f: surface → UV (the inverse; σ of f are 1/σ of P).
    SurfaceToUv,
}

impl crate::choice::Choice for Direction {
    const ALL: &'static [Self] = &[Direction::UvToSurface, Direction::SurfaceToUv];
    const WHAT: &'static str = "direction";
    fn name(self) -> &'static str {
        match self {
            Direction::UvToSurface => "uv-to-surface",
            Direction::SurfaceToUv => "surface-to-uv",
        }
    }
}
crate::choice_text!(Direction);

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MeasureOptions {
    pub direction: Direction,
    /// Exponent θ of the area-preserving MIPS energy.
    pub amips_theta: f64,
}

impl Default for MeasureOptions {
    fn default() -> Self {
        Self {
            direction: Direction::default(),
            amips_theta: 1.0,
        }
    }
}

#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Measure {
    Dirichlet,
    Conformal,
    ConformalRatio,
    Mips,
    AreaMips,
    GreenLagrange,
    StretchL2,
    StretchLinf,
    StretchSymmetric,
    AreaRatio,
    SymmetricDirichlet,
    AngleDistortion,
}

impl crate::choice::Choice for Measure {
    const ALL: &'static [Self] = &Measure::ALL;
    const WHAT: &'static str = "measure";
    fn name(self) -> &'static str {
        Measure::name(self)
    }
}
crate::choice_text!(Measure);

impl Measure {
    pub const ALL: [Measure; 12] = [
        Measure::Dirichlet,
        Measure::Conformal,
        Measure::ConformalRatio,
        Measure::Mips,
        Measure::AreaMips,
        Measure::GreenLagrange,
        Measure::StretchL2,
        Measure::StretchLinf,
        Measure::StretchSymmetric,
        Measure::AreaRatio,
        Measure::SymmetricDirichlet,
        Measure::AngleDistortion,
    ];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Measure::Dirichlet => "dirichlet",
            Measure::Conformal => "conformal",
            Measure::ConformalRatio => "conformal-ratio",
            Measure::Mips => "mips",
            Measure::AreaMips => "area-mips",
            Measure::GreenLagrange => "green-lagrange",
            Measure::StretchL2 => "stretch-l2",
            Measure::StretchLinf => "stretch-linf",
            Measure::StretchSymmetric => "stretch-symmetric",
            Measure::AreaRatio => "area-ratio",
            Measure::SymmetricDirichlet => "symmetric-dirichlet",
            Measure::AngleDistortion => "angle-distortion",
        }
    }

    /// The value of an undistorted (isometric) triangle.
    pub fn ideal(self, theta: f64) -> f64 {
        match self {
            Measure::Conformal | Measure::GreenLagrange | Measure::AngleDistortion => 0.0,
            Measure::Mips => 2.0,
            Measure::AreaMips => 2.0 * 2f64.powf(theta),
            _ => 1.0,
        }
    }

    /// The measure from singular values σ1 ≥ σ2 > 0 (angle distortion needs the triangle: use
    /// [`Measure::evaluate`]).
    pub fn from_singular_values(self, sigma1: f64, sigma2: f64, theta: f64) -> f64 {
        let (s1, s2) = (sigma1, sigma2);
        match self {
            Measure::Dirichlet => 0.5 * (s1 * s1 + s2 * s2),
            Measure::Conformal => 0.5 * (s1 - s2).powi(2),
            Measure::ConformalRatio => s1 / s2,
            Measure::Mips => s1 / s2 + s2 / s1,
            Measure::AreaMips => {
                let area_term = s1 * s2 + 1.0 / (s1 * s2);
                // θ = 1 is the default: no powf for it, the same value.
                let area_factor = if theta == 1.0 {
                    area_term
                } else {
                    area_term.powf(theta)
                };
                (s1 / s2 + s2 / s1) * area_factor
            }
            Measure::GreenLagrange => (s1 * s1 - 1.0).powi(2) + (s2 * s2 - 1.0).powi(2),
            Measure::StretchL2 => (0.5 * (s1 * s1 + s2 * s2)).sqrt(),
            Measure::StretchLinf => s1,
            Measure::StretchSymmetric => s1.max(1.0 / s2),
            Measure::AreaRatio => s1 * s2,
            Measure::SymmetricDirichlet => {
                0.25 * (s1 * s1 + 1.0 / (s1 * s1) + s2 * s2 + 1.0 / (s2 * s2))
            }
            Measure::AngleDistortion => f64::NAN,
        }
    }

    pub fn evaluate(self, triangle: &TriangleMap, options: MeasureOptions) -> f64 {
        if self == Measure::AngleDistortion {
            return triangle.angle_distortion_degrees;
        }
        let (s1, s2) = triangle.singular_values(options.direction);
        self.from_singular_values(s1, s2, options.amips_theta)
    }

    /// True for measures that read the same in both directions.
    pub fn is_symmetric(self) -> bool {
        matches!(
            self,
            Measure::ConformalRatio
                | Measure::Mips
                | Measure::SymmetricDirichlet
                | Measure::AngleDistortion
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isometry_gives_every_ideal() {
        for m in Measure::ALL
            .iter()
            .filter(|m| **m != Measure::AngleDistortion)
        {
            assert!(
                (m.from_singular_values(1.0, 1.0, 1.0) - m.ideal(1.0)).abs() < 1e-15,
                "{m:?}"
            );
        }
    }

    #[test]
    fn known_singular_values() {
        let (s1, s2, theta) = (2.0, 0.5, 1.0);
        let value = |m: Measure| m.from_singular_values(s1, s2, theta);
        assert_eq!(value(Measure::Dirichlet), 2.125);
        assert_eq!(value(Measure::Conformal), 1.125);
        assert_eq!(value(Measure::ConformalRatio), 4.0);
        assert_eq!(value(Measure::Mips), 4.25);
        assert_eq!(value(Measure::AreaMips), 4.25 * 2.0); // area ratio 1: (1 + 1)^1
        assert_eq!(value(Measure::GreenLagrange), 9.0 + 0.5625);
        assert_eq!(value(Measure::StretchL2), 2.125f64.sqrt());
        assert_eq!(value(Measure::StretchLinf), 2.0);
        assert_eq!(value(Measure::StretchSymmetric), 2.0);
        assert_eq!(value(Measure::AreaRatio), 1.0);
        assert_eq!(
            value(Measure::SymmetricDirichlet),
            0.25 * (4.0 + 0.25 + 0.25 + 4.0)
        );
        // A pure scale by 3: conformal, area ratio 9.
        assert_eq!(
            Measure::ConformalRatio.from_singular_values(3.0, 3.0, 1.0),
            1.0
        );
        assert_eq!(Measure::AreaRatio.from_singular_values(3.0, 3.0, 1.0), 9.0);
        assert_eq!(
            Measure::StretchSymmetric.from_singular_values(1.0, 0.25, 1.0),
            4.0
        );
    }

    #[test]
    fn symmetric_measures_agree_in_both_directions() {
        let (s1, s2) = (3.0, 0.7);
        for m in Measure::ALL
            .iter()
            .filter(|m| m.is_symmetric() && **m != Measure::AngleDistortion)
        {
            let forward = m.from_singular_values(s1, s2, 1.0);
            let backward = m.from_singular_values(1.0 / s2, 1.0 / s1, 1.0);
            assert!((forward - backward).abs() < 1e-12, "{m:?}");
        }
    }
}
