//! Stitch (V) in the editor: the selected islands joined along the seams they share, the
//! largest held still and the others moved onto it (`unwrap::stitch`).

use super::UvlabApp;

impl UvlabApp {
    /// V: the selected islands stitched along the seams they share, as in Blender: the
    /// largest stays exactly where it is, and each other island that shares a seam with what
    /// is stitched so far (larger first) is moved onto it, its side of the seam snapped to the
    /// other's (`unwrap::stitch`). Every island then keeps its UVs as shown (kept UVs, held),
    /// and the stitched edges are seams no more, so the joined islands are one.
    pub(super) fn stitch_islands(&mut self) {
        let Some(outcome) = &self.outcome else { return };
        let layout = &outcome.layout;
        let charts = self.selected_charts();
        let (mesh, topology) = (self.document.mesh.clone(), self.document.topology.clone());
        let (mesh, topology) = (&*mesh, &*topology);
        let mut sizes = vec![0usize; layout.chart_count];
        for &c in &layout.face_chart {
            sizes[c as usize] += 1;
        }
        let mut order: Vec<u32> = (0..layout.chart_count as u32)
            .filter(|&c| charts[c as usize])
            .collect();
        order.sort_by_key(|&c| (std::cmp::Reverse(sizes[c as usize]), c));
        let Some((&largest, _)) = order.split_first() else {
            self.status =
                "Stitch: select islands that share a seam (Shift-click the second).".into();
            return;
        };
        // Stitched one at a time into a layout that follows, so each sees the ones before.
        let mut current = layout.clone();
        let mut joined = vec![largest];
        let mut stitched_edges = Vec::new();
        let mut folded = 0;
        let seams = layout.seam_edges(mesh, topology);
        loop {
            let next = order.iter().filter(|c| !joined.contains(c)).find_map(|&c| {
                let result = joined.iter().find_map(|&fixed| {
                    crate::unwrap::stitch::stitch(mesh, topology, &current, &seams, fixed, c)
                })?;
                Some((c, result))
            });
            let Some((moving, result)) = next else { break };
            for (f, uvs) in &result.faces {
                current
                    .face_uvs_mut(crate::mesh::FaceId(*f))
                    .copy_from_slice(uvs);
            }
            // The moved island now counts as part of the one it joined.
            for c in current.face_chart.iter_mut() {
                if *c == moving {
                    *c = largest;
                }
            }
            stitched_edges.extend(result.edges);
            folded += result.folded;
            joined.push(moving);
        }
        if stitched_edges.is_empty() {
            self.status =
                "Stitch: select islands that share a seam (Shift-click the second).".into();
            return;
        }
        stitched_edges.sort_unstable();
        let mut edges = self.editable_seams().clone();
        edges.retain(|e| stitched_edges.binary_search(e).is_err());
        // Nothing is unwrapped: every face keeps its UVs as stitched, every island held.
        let none = vec![false; mesh.face_count()];
        self.settings = crate::unwrap::kept_uvs::unwrap_selected(
            mesh,
            topology,
            &self.settings,
            &current,
            &edges,
            &none,
        );
        self.status = match folded {
            0 => format!(
                "Stitched {} islands along {} edges.",
                joined.len(),
                stitched_edges.len()
            ),
            n => format!(
                "Stitched {} islands along {} edges; {n} triangles fold (undo, or unwrap them with U).",
                joined.len(),
                stitched_edges.len()
            ),
        };
    }
}
