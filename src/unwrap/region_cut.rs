//! Cutting along a seam set region by region, with the cut of each region kept for the next
//! cut of the same mesh: a seam edit cuts again only the one or two regions it changed.
//!
//! A region is a set of faces joined across edges that are neither seams nor non-manifold.
//! Each is cut on its own (`super::chart_pieces::cut_piece`) along its slits (the seams inside
//! it, which do not separate it), then cut to disks; what comes out depends on the region's
//! faces and slits only, so a [`RegionCuts`] keeps it under exactly those. The regions missing
//! are cut on all cores, and the chart set is assembled from the pieces in time linear in the
//! mesh. A cut with nothing kept and one with everything kept give the same chart set, so the
//! editor's live edits and a headless replay agree. It is the chart set one cut of the whole
//! mesh gives (tested), but for where cutting to a disk meets a tie between equally short
//! cuts: the extra copies of split vertices are numbered region by region, and ties go by
//! that numbering.

use std::collections::BTreeMap;

use super::UnwrapError;
use super::chart_pieces::{PieceChart, assemble, cut_piece, with_seams};
use super::charts::ChartSet;
use crate::mesh::{Topology, TriMesh};

/// A region as its cut sees it: its faces and its slits (edges of the whole mesh), sorted.
type RegionKey = (Vec<u32>, Vec<u32>);

/// The cuts of regions of one mesh, kept from one cut to the next. Regions not used by a cut
/// are dropped at its end, so it holds one chart set's pieces at most.
#[derive(Default)]
pub struct RegionCuts {
    entries: BTreeMap<RegionKey, (Vec<PieceChart>, u64)>,
    generation: u64,
    /// Regions cut in the last cut, and taken from what was kept.
    pub cut: usize,
    pub reused: usize,
}

/// The regions of `topology` under `is_seam` (one flag per edge): each region's faces, sorted,
/// and its slits; regions in order of their smallest face.
pub fn regions(topology: &Topology, is_seam: &[bool]) -> Vec<RegionKey> {
    // Union-find over faces, joined edge by edge: the edges are read in order, which on a
    // large mesh is several times faster than a flood fill's jumps from face to face.
    let face_count = topology.face_edges.len();
    let mut parent: Vec<u32> = (0..face_count as u32).collect();
    fn root(parent: &mut [u32], mut f: u32) -> u32 {
        while parent[f as usize] != f {
            let up = parent[parent[f as usize] as usize];
            parent[f as usize] = up;
            f = up;
        }
        f
    }
    for (e, &seam) in is_seam.iter().enumerate() {
        if let (false, &[a, b]) = (seam, topology.edge_faces(e as u32)) {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            // The smaller face is the root, so each region's root is its smallest face.
            parent[ra.max(rb) as usize] = ra.min(rb);
        }
    }
    let mut region = vec![u32::MAX; face_count];
    let mut faces_of: Vec<Vec<u32>> = Vec::new();
    for f in 0..face_count as u32 {
        let r = root(&mut parent, f);
        if r == f {
            region[f as usize] = faces_of.len() as u32;
            faces_of.push(Vec::new());
        }
        let label = region[r as usize];
        region[f as usize] = label;
        faces_of[label as usize].push(f);
    }
    let mut slits_of = vec![Vec::new(); faces_of.len()];
    for (e, _) in is_seam.iter().enumerate().filter(|(_, seam)| **seam) {
        if let [a, b] = *topology.edge_faces(e as u32)
            && region[a as usize] == region[b as usize]
        {
            slits_of[region[a as usize] as usize].push(e as u32);
        }
    }
    faces_of.into_iter().zip(slits_of).collect()
}

impl RegionCuts {
    pub fn new() -> Self {
        Self::default()
    }

    /// Cuts `mesh` into disk charts along the edges flagged in `is_seam` (non-manifold edges
    /// among them), taking the regions cut before from here and keeping this cut's.
    pub fn cut(
        &mut self,
        mesh: &TriMesh,
        topology: &Topology,
        is_seam: &[bool],
        notes: Vec<String>,
    ) -> Result<ChartSet, UnwrapError> {
        self.generation += 1;
        let generation = self.generation;
        let keys = regions(topology, is_seam);
        let missing: Vec<&RegionKey> = keys
            .iter()
            .filter(|key| !self.entries.contains_key(*key))
            .collect();
        let cut = crate::parallel::map_items(&missing, |(faces, slits)| {
            cut_piece(mesh, topology, faces, slits)
        });
        self.cut = missing.len();
        self.reused = keys.len() - missing.len();
        for (key, pieces) in missing.into_iter().zip(cut) {
            self.entries.insert(key.clone(), (pieces?, generation));
        }
        let mut pieces = Vec::with_capacity(keys.len());
        for key in &keys {
            let (charts, used) = self.entries.get_mut(key).expect("every region was cut");
            *used = generation;
            pieces.extend(charts.iter().cloned());
        }
        self.entries.retain(|_, (_, used)| *used == generation);
        let (chart_set, _) = assemble(mesh, topology, pieces, notes);
        Ok(with_seams(mesh, topology, chart_set))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures;
    use crate::unwrap::chart_pieces::tests::assert_same_chart_sets;
    use crate::unwrap::charts::{cut_whole, non_manifold_edges};

    /// Every `step`-th edge from `first` as a seam, non-manifold edges too.
    fn scattered_seams(topology: &Topology, first: usize, step: usize) -> Vec<bool> {
        let mut is_seam: Vec<bool> = (0..topology.edges.len())
            .map(|e| e >= first && (e - first).is_multiple_of(step))
            .collect();
        for e in non_manifold_edges(topology, &mut Vec::new()) {
            is_seam[e as usize] = true;
        }
        is_seam
    }

    #[test]
    fn regions_with_slits_are_cut_as_a_whole_cut_would() {
        for mesh in [
            fixtures::perturbed_planar(12, 5, 0.3),
            fixtures::genus(2, 7),
            fixtures::uv_sphere(8, 12),
            fixtures::non_manifold_fin(),
        ] {
            let topology = Topology::build(&mesh);
            for (first, step) in [(0, 7), (3, 11), (1, 40), (0, usize::MAX)] {
                let is_seam = scattered_seams(&topology, first, step);
                let slits: usize = regions(&topology, &is_seam)
                    .iter()
                    .map(|(_, s)| s.len())
                    .sum();
                let whole = cut_whole(&mesh, &topology, &is_seam);
                let by_region = RegionCuts::new()
                    .cut(&mesh, &topology, &is_seam, Vec::new())
                    .unwrap();
                assert_same_chart_sets(&mesh, &by_region, &whole);
                if step == 7 && mesh.face_count() > 10 {
                    assert!(slits > 0, "the test cuts no slit");
                }
            }
        }
    }

    /// A cut that takes most regions from an earlier cut is the fresh cut, byte for byte.
    #[test]
    fn a_cut_reusing_regions_is_the_fresh_cut() {
        let mesh = fixtures::genus(2, 9);
        let topology = Topology::build(&mesh);
        let mut kept = RegionCuts::new();
        // Four bands of faces, each with slits.
        let band = |f: u32| f as usize * 4 / mesh.face_count();
        let mut before = scattered_seams(&topology, 0, 13);
        for (e, seam) in before.iter_mut().enumerate() {
            if let [a, b] = *topology.edge_faces(e as u32) {
                *seam |= band(a) != band(b);
            }
        }
        kept.cut(&mesh, &topology, &before, Vec::new()).unwrap();
        let mut after = before.clone();
        let edited = (0..after.len()).find(|&e| !after[e]).unwrap();
        after[edited] = true;
        let reused = kept.cut(&mesh, &topology, &after, Vec::new()).unwrap();
        assert!(
            kept.reused > 0 && kept.cut > 0,
            "{} {}",
            kept.reused,
            kept.cut
        );
        let fresh = RegionCuts::new()
            .cut(&mesh, &topology, &after, Vec::new())
            .unwrap();
        assert_eq!(reused.cut_mesh, fresh.cut_mesh);
        assert_eq!(reused.original_vertex, fresh.original_vertex);
        assert_eq!(reused.seam_edges, fresh.seam_edges);
        let charts = |set: &ChartSet| -> Vec<_> {
            set.charts
                .iter()
                .map(|c| (c.faces.clone(), c.vertices.clone(), c.mesh.clone()))
                .collect()
        };
        assert_eq!(charts(&reused), charts(&fresh));
    }
}
