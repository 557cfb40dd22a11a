//! Vertex selection (Blender's select mode 1): a click takes the vertex nearest the pointer
//! (Shift adds or takes away), a box or a lasso the vertices inside it (any of a seam vertex's
//! copies), A / Alt+A / Ctrl+I all, none, the others, L the islands of the selected vertices,
//! Ctrl+= and Ctrl+− grow and shrink by one ring of edges. A vertex is one vertex of the mesh:
//! selected, it is selected in both views and on both sides of a seam.
//!
//! What the selection feeds: the faces whose three vertices are selected are the selected
//! faces (so U unwraps them and G / R / S carry their islands, as in face mode); Ctrl+E marks
//! or clears the edges whose two ends are selected; Shift+P pins the selected vertices where
//! they are shown and Alt+P unpins them (pins hold under LSCM, and drag with the pin tool).
//! Selected vertices are drawn as orange dots in both views.

use super::UvlabApp;
use crate::mesh::VertexId;

impl UvlabApp {
    /// The selected vertices, one flag per vertex of the mesh.
    fn selected_vertices(&self) -> Vec<bool> {
        let mut selected = self.islands.vertices.clone();
        selected.resize(self.document.mesh.vertex_count(), false);
        selected
    }

    /// A click on `vertex` (or on nothing): the vertex alone, or added or taken away with
    /// Shift.
    pub(super) fn click_vertex(&mut self, vertex: Option<VertexId>, extend: bool) {
        let mut selected = if extend {
            self.selected_vertices()
        } else {
            vec![false; self.document.mesh.vertex_count()]
        };
        if let Some(v) = vertex {
            selected[v.index()] = !(extend && selected[v.index()]);
        }
        self.set_vertex_selection(selected);
    }

    /// Adds the vertices with a copy `inside` a region of the UV panel.
    pub(super) fn select_vertices_within(&mut self, inside: &dyn Fn(glam::DVec2) -> bool) {
        let Some(outcome) = &self.outcome else { return };
        let mut selected = self.selected_vertices();
        let corners = outcome.layout.corner_uvs.iter();
        for (&v, &uv) in self.document.mesh.triangles.iter().flatten().zip(corners) {
            if inside(uv) {
                selected[v as usize] = true;
            }
        }
        self.set_vertex_selection(selected);
    }

    /// All, none or the other vertices.
    pub(super) fn select_all_vertices(&mut self, how: Option<bool>) {
        let selected = match how {
            Some(all) => vec![all; self.document.mesh.vertex_count()],
            None => self.selected_vertices().iter().map(|&s| !s).collect(),
        };
        self.set_vertex_selection(selected);
    }

    /// L: every vertex of an island with a selected vertex (or of the island under the pointer,
    /// with none selected).
    pub(super) fn select_linked_vertices(&mut self) {
        let Some(outcome) = &self.outcome else { return };
        let layout = &outcome.layout;
        let mesh = &self.document.mesh;
        let mut selected = self.selected_vertices();
        let mut charts = vec![false; layout.chart_count];
        for (triangle, &chart) in mesh.triangles.iter().zip(&layout.face_chart) {
            charts[chart as usize] |= triangle.iter().any(|&v| selected[v as usize]);
        }
        if let Some(face) = self.hover.face {
            charts[layout.face_chart[face as usize] as usize] = true;
        }
        for (triangle, &chart) in mesh.triangles.iter().zip(&layout.face_chart) {
            if charts[chart as usize] {
                for &v in triangle {
                    selected[v as usize] = true;
                }
            }
        }
        self.set_vertex_selection(selected);
    }

    /// Ctrl+= / Ctrl+−: the selection grown by every vertex joined to it by an edge, or shrunk
    /// by every selected vertex joined to an unselected one.
    pub(super) fn grow_vertex_selection(&mut self, grow: bool) {
        let selected = self.selected_vertices();
        let mut next = selected.clone();
        for &[a, b] in &self.document.topology.edges {
            let (a, b) = (a as usize, b as usize);
            if selected[a] != selected[b] {
                let (inside, outside) = if selected[a] { (a, b) } else { (b, a) };
                if grow {
                    next[outside] = true;
                } else {
                    next[inside] = false;
                }
            }
        }
        self.set_vertex_selection(next);
    }

    /// The edges whose two ends are selected: what Ctrl+E marks in vertex mode.
    pub(super) fn edges_between_selected_vertices(&self) -> Vec<u32> {
        let selected = self.selected_vertices();
        (0..self.document.topology.edges.len() as u32)
            .filter(|&e| {
                let [a, b] = self.document.topology.edges[e as usize];
                selected[a as usize] && selected[b as usize]
            })
            .collect()
    }

    /// Shift+P pins every selected vertex where it is shown; Alt+P unpins them (one undo step).
    pub(super) fn pin_selected_vertices(&mut self, pin: bool) {
        let selected = self.selected_vertices();
        let chosen: Vec<VertexId> = (0..selected.len() as u32)
            .filter(|&v| selected[v as usize])
            .map(VertexId)
            .collect();
        if chosen.is_empty() {
            self.status = "Select vertices first: 1 for vertex mode, then click or B.".into();
            return;
        }
        let mut changed = 0;
        for v in chosen {
            let pinned = self.settings.pins.iter().any(|p| p.vertex == v);
            if pinned != pin {
                self.toggle_pin(v);
                changed += 1;
            }
        }
        let verb = if pin { "Pinned" } else { "Unpinned" };
        self.status = format!("{verb} {changed} vertices.");
    }

    /// Takes `selected` as the vertex selection: the faces with three selected vertices become
    /// the selected faces, and both are drawn.
    pub(super) fn set_vertex_selection(&mut self, selected: Vec<bool>) {
        self.islands.selected = self
            .document
            .mesh
            .triangles
            .iter()
            .map(|t| t.iter().all(|&v| selected[v as usize]))
            .collect();
        self.islands.vertices = selected;
        self.refresh_selection();
    }

    /// Into vertex mode, the vertices of the selected faces and edges are selected; out of it,
    /// the vertices are no longer drawn (the faces they cover stay selected).
    pub(super) fn set_select_mode(&mut self, mode: super::face_selection::SelectMode) {
        use super::face_selection::SelectMode;
        let was = std::mem::replace(&mut self.islands.mode, mode);
        if mode == SelectMode::Vertices && was != mode {
            let mut selected = vec![false; self.document.mesh.vertex_count()];
            for (f, t) in self.document.mesh.triangles.iter().enumerate() {
                if self.islands.selected.get(f).copied().unwrap_or(false) {
                    t.iter().for_each(|&v| selected[v as usize] = true);
                }
            }
            for (e, &[a, b]) in self.document.topology.edges.iter().enumerate() {
                if self.islands.edges.get(e).copied().unwrap_or(false) {
                    selected[a as usize] = true;
                    selected[b as usize] = true;
                }
            }
            self.set_vertex_selection(selected);
        } else if was == SelectMode::Vertices && mode != was {
            self.islands.vertices.clear();
            self.refresh_selection();
        }
    }

    /// The selection commands that work on vertices in vertex mode; false for the others.
    pub(super) fn apply_vertex_command(&mut self, command: &super::Command) -> bool {
        use super::Command;
        match command {
            Command::SelectAll => self.select_all_vertices(Some(true)),
            Command::SelectNone => self.select_all_vertices(Some(false)),
            Command::SelectInvert => self.select_all_vertices(None),
            Command::SelectLinked => self.select_linked_vertices(),
            Command::GrowSelection => self.grow_vertex_selection(true),
            Command::ShrinkSelection => self.grow_vertex_selection(false),
            _ => return false,
        }
        true
    }
}
