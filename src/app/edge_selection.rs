//! Edge selection (Blender's select mode 2) and seams from the selection: a click takes an
//! edge (Shift adds or takes away), Alt+click its edge loop (`seams::loops`: along creases and
//! quad-like loops), a box the edges inside it; Ctrl+E marks the selected edges (in vertex
//! mode, those between selected vertices) as seams,
//! clears them, or marks the borders of the selected islands (all, with none selected). The
//! selected edges are drawn orange in both views, a selected seam red within orange.

use super::UvlabApp;
use crate::render::scene;
use crate::seams::loops::LoopWalker;

/// What Ctrl+E does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeamEdit {
    /// The selected edges become seams.
    Mark,
    /// The selected edges are seams no more.
    Clear,
    /// The borders of the selected islands (all, with none selected) become seams.
    FromIslands,
}

impl SeamEdit {
    pub const ALL: [SeamEdit; 3] = [SeamEdit::Mark, SeamEdit::Clear, SeamEdit::FromIslands];

    pub fn label(self) -> &'static str {
        match self {
            SeamEdit::Mark => "Mark seam",
            SeamEdit::Clear => "Clear seam",
            SeamEdit::FromIslands => "Seams from islands",
        }
    }
}

impl UvlabApp {
    /// A click on `edge` (or on nothing) in edge mode: the edge alone, or added or taken away
    /// with Shift; with `whole_loop`, its edge loop.
    pub(super) fn click_edge(&mut self, edge: Option<u32>, extend: bool, whole_loop: bool) {
        let count = self.document.topology.edges.len();
        let mut selected = if extend {
            self.islands.edges.clone()
        } else {
            vec![false; count]
        };
        selected.resize(count, false);
        if let Some(e) = edge {
            let edges = match (&self.picking, whole_loop) {
                (Some(picking), true) => {
                    let (mesh, topology) = (&self.document.mesh, &self.document.topology);
                    let creases = &picking.creases;
                    LoopWalker::new(mesh, topology, &picking.graph, creases).edge_loop(e)
                }
                _ => vec![e],
            };
            // Shift-click on a selected edge (or loop) takes it away.
            let on = !(extend && selected[e as usize]);
            for e in edges {
                selected[e as usize] = on;
            }
        }
        self.islands.edges = selected;
        self.refresh_edges();
    }

    /// Adds the edges whose two ends both lie `inside` (on some face).
    pub(super) fn select_edges_within(&mut self, inside: &dyn Fn(glam::DVec2) -> bool) {
        let Some(outcome) = &self.outcome else { return };
        let topology = &self.document.topology;
        let mut selected = self.islands.edges.clone();
        selected.resize(topology.edges.len(), false);
        for f in 0..outcome.layout.face_chart.len() {
            let uvs = outcome.layout.face_uvs(crate::mesh::FaceId::from_index(f));
            for corner in 0..3 {
                let (a, b) = (uvs[corner], uvs[(corner + 1) % 3]);
                let edge = topology.face_edges[f][(corner + 1) % 3];
                if edge != crate::mesh::NO_EDGE && inside(a) && inside(b) {
                    selected[edge as usize] = true;
                }
            }
        }
        self.islands.edges = selected;
        self.refresh_edges();
    }

    /// All, none or the other edges.
    pub(super) fn select_all_edges(&mut self, how: Option<bool>) {
        let count = self.document.topology.edges.len();
        let mut selected = self.islands.edges.clone();
        selected.resize(count, false);
        self.islands.edges = match how {
            Some(all) => vec![all; count],
            None => selected.iter().map(|&s| !s).collect(),
        };
        self.refresh_edges();
    }

    /// Ctrl+E: the seams edited from the selection (one undo step).
    pub(super) fn edit_seams(&mut self, edit: SeamEdit) {
        let topology = self.document.topology.clone();
        let vertex_mode = self.islands.mode == super::face_selection::SelectMode::Vertices;
        let picked: Vec<u32> = match edit {
            SeamEdit::Mark | SeamEdit::Clear if vertex_mode => {
                self.edges_between_selected_vertices()
            }
            SeamEdit::Mark | SeamEdit::Clear => (0..topology.edges.len() as u32)
                .filter(|&e| self.islands.edges.get(e as usize).copied().unwrap_or(false))
                .collect(),
            SeamEdit::FromIslands => self.island_borders(),
        };
        if picked.is_empty() {
            self.status = match edit {
                SeamEdit::FromIslands => "Seams from islands: there is no layout yet.".into(),
                _ => "Select edges first: 2 for edge mode, then click, Alt+click or B.".into(),
            };
            return;
        }
        let edges = self.editable_seams();
        let before = edges.len();
        for e in &picked {
            match (edges.binary_search(e), edit) {
                (Err(i), SeamEdit::Mark | SeamEdit::FromIslands) => edges.insert(i, *e),
                (Ok(i), SeamEdit::Clear) => {
                    edges.remove(i);
                }
                _ => {}
            }
        }
        let changed = edges.len().abs_diff(before);
        self.status = format!("{}: {changed} edges changed.", edit.label());
    }

    /// The edges on the border of the selected islands (every island, with none selected):
    /// the seams of the layout shown, around those islands.
    fn island_borders(&self) -> Vec<u32> {
        let Some(outcome) = &self.outcome else {
            return Vec::new();
        };
        let charts = self.selected_charts();
        let any = charts.iter().any(|&s| s);
        let topology = &self.document.topology;
        let layout = &outcome.layout;
        let chosen = |f: u32| !any || charts[layout.face_chart[f as usize] as usize];
        layout
            .seam_edges(&self.document.mesh, topology)
            .into_iter()
            .filter(|&e| topology.edge_faces(e).iter().any(|&f| chosen(f)))
            .collect()
    }

    /// The selected edges (and, with live unwrap off, the seams marked but not unwrapped yet)
    /// on the vertices on the GPU.
    pub(super) fn refresh_edges(&mut self) {
        self.mark_edges();
        self.upload_vertices();
    }

    fn mark_edges(&mut self) {
        let marked = self.marked_seams();
        let topology = &self.document.topology;
        scene::mark_edges(&mut self.vertices, topology, &self.islands.edges, &marked);
    }

    /// Per edge: a seam of the settings drawn as one though the layout may not have it yet
    /// (with live unwrap off, marked seams wait for U).
    pub(super) fn marked_seams(&self) -> Vec<bool> {
        let mut marked = vec![false; self.document.topology.edges.len()];
        if !self.unwrapping.live {
            for &e in self.settings.seams.edges() {
                if let Some(m) = marked.get_mut(e as usize) {
                    *m = true;
                }
            }
        }
        marked
    }
}
