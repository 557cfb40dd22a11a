//! Align and straighten (Shift+W, as Blender's UV editor): the selected islands lined up on
//! their left, right, bottom or top sides or on one line through their centres, each turned so
//! that its selected edge lies horizontal or vertical, or a selected chain of edges laid
//! straight with its island following (`unwrap::straighten`).

use glam::DVec2;

use super::UvlabApp;
use crate::mesh::FaceId;
use crate::unwrap::island_moves::Affine2;

/// What Shift+W does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AlignKind {
    Left,
    Right,
    Bottom,
    Top,
    /// Centres on one vertical line (their mean U).
    CentresU,
    /// Centres on one horizontal line (their mean V).
    CentresV,
    /// Each island turned so that its first selected edge lies along U or V, whichever is
    /// nearer.
    ToEdge,
    /// The selected chain of edges laid straight, its island following.
    Straighten,
}

impl AlignKind {
    pub const ALL: [AlignKind; 8] = [
        AlignKind::Left,
        AlignKind::Right,
        AlignKind::Bottom,
        AlignKind::Top,
        AlignKind::CentresU,
        AlignKind::CentresV,
        AlignKind::ToEdge,
        AlignKind::Straighten,
    ];

    pub fn label(self) -> &'static str {
        match self {
            AlignKind::Left => "Align left",
            AlignKind::Right => "Align right",
            AlignKind::Bottom => "Align bottom",
            AlignKind::Top => "Align top",
            AlignKind::CentresU => "Align centres vertically",
            AlignKind::CentresV => "Align centres horizontally",
            AlignKind::ToEdge => "Align to the selected edge",
            AlignKind::Straighten => "Straighten the selected edges",
        }
    }
}

impl UvlabApp {
    /// Shift+W's entries: one undoable edit each.
    pub(super) fn align(&mut self, kind: AlignKind) {
        if kind == AlignKind::Straighten {
            return self.straighten_selected();
        }
        let Some(outcome) = &self.outcome else { return };
        let layout = &outcome.layout;
        let islands = self.islands_to_align();
        let n = layout.chart_count;
        let (mut lo, mut hi) = (vec![DVec2::MAX; n], vec![DVec2::MIN; n]);
        for (f, &c) in layout.face_chart.iter().enumerate() {
            for p in layout.face_uvs(FaceId::from_index(f)) {
                (lo[c as usize], hi[c as usize]) = (lo[c as usize].min(p), hi[c as usize].max(p));
            }
        }
        let chosen: Vec<usize> = (0..n).filter(|&c| islands[c]).collect();
        if chosen.is_empty() {
            self.status =
                "Align: select islands first (or edges, for the edge and straighten).".into();
            return;
        }
        let centre = |c: usize| 0.5 * (lo[c] + hi[c]);
        let mean = chosen.iter().map(|&c| centre(c)).sum::<DVec2>() / chosen.len() as f64;
        let least = chosen.iter().fold(DVec2::MAX, |m, &c| m.min(lo[c]));
        let most = chosen.iter().fold(DVec2::MIN, |m, &c| m.max(hi[c]));
        let edge_turn = self.edge_turns();
        self.transform_each_island(|c| {
            if !islands[c] {
                return None;
            }
            let shift = |d: DVec2| Some(Affine2::translation(d));
            match kind {
                AlignKind::Left => shift(DVec2::new(least.x - lo[c].x, 0.0)),
                AlignKind::Right => shift(DVec2::new(most.x - hi[c].x, 0.0)),
                AlignKind::Bottom => shift(DVec2::new(0.0, least.y - lo[c].y)),
                AlignKind::Top => shift(DVec2::new(0.0, most.y - hi[c].y)),
                AlignKind::CentresU => shift(DVec2::new(mean.x - centre(c).x, 0.0)),
                AlignKind::CentresV => shift(DVec2::new(0.0, mean.y - centre(c).y)),
                AlignKind::ToEdge => edge_turn
                    .get(c)
                    .copied()
                    .flatten()
                    .map(|turn| Affine2::rotation_about(centre(c), turn)),
                AlignKind::Straighten => unreachable!("handled above"),
            }
        });
        self.status = format!("{} ({} islands).", kind.label(), chosen.len());
    }

    /// The islands to align: those with a selected face, else those with a selected edge.
    fn islands_to_align(&self) -> Vec<bool> {
        let mut islands = self.selected_charts();
        if !islands.iter().any(|&s| s)
            && let Some(outcome) = &self.outcome
        {
            for (e, _) in self.islands.edges.iter().enumerate().filter(|(_, s)| **s) {
                for &f in self.document.topology.edge_faces(e as u32) {
                    islands[outcome.layout.face_chart[f as usize] as usize] = true;
                }
            }
        }
        islands
    }

    /// Per island, the turn that lays its first selected edge along U or V.
    fn edge_turns(&self) -> Vec<Option<f64>> {
        let Some(outcome) = &self.outcome else {
            return Vec::new();
        };
        let layout = &outcome.layout;
        let (mesh, topology) = (&self.document.mesh, &self.document.topology);
        let mut turns = vec![None; layout.chart_count];
        for (e, _) in self.islands.edges.iter().enumerate().filter(|(_, s)| **s) {
            let [a, b] = topology.edges[e];
            for &f in topology.edge_faces(e as u32) {
                let c = layout.face_chart[f as usize] as usize;
                let corner = |v| mesh.corner_of(FaceId(f), v).map(|k| layout.uv(k));
                if turns[c].is_none()
                    && let (Some(p), Some(q)) = (corner(a), corner(b))
                {
                    let angle = (q - p).to_angle();
                    let quarter = std::f64::consts::FRAC_PI_2;
                    turns[c] = Some((angle / quarter).round() * quarter - angle);
                }
            }
        }
        turns
    }

    /// The selected edges laid straight in their island, the island solved through them; every
    /// face then keeps its UVs as shown (kept, held).
    fn straighten_selected(&mut self) {
        let Some(outcome) = &self.outcome else { return };
        let (mesh, topology) = (self.document.mesh.clone(), self.document.topology.clone());
        let edges: Vec<u32> = (0..topology.edges.len() as u32)
            .filter(|&e| self.islands.edges.get(e as usize).copied().unwrap_or(false))
            .collect();
        let mut layout = outcome.layout.clone();
        match crate::unwrap::straighten::straighten(&mesh, &topology, &layout, &edges) {
            Err(why) => self.status = format!("Straighten: {why} (2 for edge mode)."),
            Ok(done) => {
                for (f, uvs) in &done.faces {
                    layout.face_uvs_mut(FaceId(*f)).copy_from_slice(uvs);
                }
                let seams = self.editable_seams().clone();
                let none = vec![false; mesh.face_count()];
                self.settings = crate::unwrap::kept_uvs::unwrap_selected(
                    &mesh,
                    &topology,
                    &self.settings,
                    &layout,
                    &seams,
                    &none,
                );
                self.status = match done.folded {
                    0 => format!("Straightened {} edges.", edges.len()),
                    n => format!("Straightened {} edges; {n} triangles fold.", edges.len()),
                };
            }
        }
    }
}
