//! Typed numberings. A vertex number means something different in the input mesh, in the mesh
//! cut along its seams, and inside one chart; faces, corners and charts have numbers of their
//! own. Each numbering is its own type, so the compiler says which one a value is in
//! (geometry-central's typed handles are the model).
//!
//! Corners are numbered `3 · face + slot` in the order of [`super::TriMesh::triangles`]: use
//! [`CornerId::new`], [`FaceId::corners`] and [`CornerId::face`] rather than that arithmetic.

macro_rules! numbering {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(
            Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash,
            serde::Serialize, serde::Deserialize,
        )]
        #[serde(transparent)]
        #[repr(transparent)]
        pub struct $name(pub u32);

        impl $name {
            /// The number as an index into the arrays of this numbering.
            pub fn index(self) -> usize {
                self.0 as usize
            }

            /// The `i`th element of this numbering.
            pub fn from_index(i: usize) -> Self {
                Self(u32::try_from(i).expect("meshes have fewer than 2³² elements"))
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                self.0.fmt(f)
            }
        }
    };
}

numbering!(
    /// A vertex of the input mesh, as numbered in its file (0-based): what pins, seams files
    /// and sessions name.
    VertexId
);
numbering!(
    /// A vertex of the mesh cut along its seams: a seam vertex has one copy per side.
    CutVertexId
);
numbering!(
    /// A vertex of one chart, numbered within the chart (what a method solves for).
    ChartVertexId
);
numbering!(
    /// A face; cutting keeps the face numbering, so it is the same in the input and cut meshes.
    FaceId
);
numbering!(
    /// A corner (a face's vertex slot): `3 · face + slot`. Per-corner UVs are indexed by it.
    CornerId
);
numbering!(
    /// A chart of a layout.
    ChartId
);

impl FaceId {
    /// The face's three corners, in the triangle's order.
    pub fn corners(self) -> [CornerId; 3] {
        [0, 1, 2].map(|slot| CornerId::new(self, slot))
    }

    /// The face's corner in `slot` (0, 1 or 2).
    pub fn corner(self, slot: usize) -> CornerId {
        CornerId::new(self, slot)
    }
}

impl CornerId {
    /// The corner in `slot` (0, 1 or 2) of `face`.
    pub fn new(face: FaceId, slot: usize) -> Self {
        debug_assert!(slot < 3, "a triangle has three corners");
        Self(3 * face.0 + slot as u32)
    }

    pub fn face(self) -> FaceId {
        FaceId(self.0 / 3)
    }

    pub fn slot(self) -> usize {
        (self.0 % 3) as usize
    }
}

impl CutVertexId {
    /// The copy that keeps `vertex`'s own number when the mesh is cut: the copy on the side of
    /// the vertex's smallest face (`seams::cut` numbers the other copies after the input's
    /// vertices).
    pub fn kept_copy_of(vertex: VertexId) -> Self {
        Self(vertex.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_and_faces_convert_both_ways() {
        let face = FaceId(7);
        let corners = face.corners();
        assert_eq!(corners.map(|c| c.0), [21, 22, 23]);
        for (slot, corner) in corners.iter().enumerate() {
            assert_eq!(corner.face(), face);
            assert_eq!(corner.slot(), slot);
        }
        assert_eq!(face.corner(2), CornerId(23));
    }

    #[test]
    fn numbers_serialize_as_plain_integers() {
        assert_eq!(serde_json::to_string(&VertexId(5)).unwrap(), "5");
        assert_eq!(serde_json::from_str::<ChartId>("3").unwrap(), ChartId(3));
    }
}
