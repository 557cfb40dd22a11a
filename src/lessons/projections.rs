//! Three classical map projections of the unit sphere, for the map-projection lesson: each
//! takes a cap around the north pole (+z) to the plane, vertex by vertex.
//!
//! - Stereographic, from the south pole: `(x, y) / (1 + z)`. Conformal (angles kept, areas
//!   grow away from the centre).
//! - Lambert azimuthal equal-area, centred on the north pole: `√(2 / (1 + z)) · (x, y)`.
//!   Equiareal (areas kept, shapes sheared away from the centre).
//! - Mercator, transverse (its equator through the cap's centre, so the cap stays finite):
//!   longitude `atan2(y, z)`, latitude `asin(x)`, then `(λ, ln tan(π/4 + φ/2))`. Conformal,
//!   with area growing as `1/cos²φ`.
//!
//! A mesh's triangles are chords, so each measure is exact only in the limit: the error falls
//! with the mesh's resolution, which is what the lesson's test checks.

use glam::{DVec2, DVec3};

/// A projection of the sphere to the plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projection {
    Stereographic,
    LambertEqualArea,
    Mercator,
}

impl Projection {
    pub fn name(self) -> &'static str {
        match self {
            Projection::Stereographic => "stereographic",
            Projection::LambertEqualArea => "Lambert azimuthal equal-area",
            Projection::Mercator => "Mercator (transverse)",
        }
    }

    /// The image of `p` (normalized onto the unit sphere first).
    pub fn project(self, p: DVec3) -> DVec2 {
        let p = p.normalize_or_zero();
        match self {
            Projection::Stereographic => DVec2::new(p.x, p.y) / (1.0 + p.z).max(1e-12),
            Projection::LambertEqualArea => {
                DVec2::new(p.x, p.y) * (2.0 / (1.0 + p.z).max(1e-12)).sqrt()
            }
            Projection::Mercator => {
                let longitude = p.y.atan2(p.z);
                let latitude = p.x.clamp(-1.0, 1.0).asin();
                let y = (std::f64::consts::FRAC_PI_4 + 0.5 * latitude).tan().ln();
                // (latitude up, longitude across) keeps the orientation of the other two.
                DVec2::new(-longitude, y)
            }
        }
    }

    /// The image of every vertex of `positions`.
    pub fn project_all(self, positions: &[DVec3]) -> Vec<DVec2> {
        positions.iter().map(|&p| self.project(p)).collect()
    }
}
