//! Islands in the UV panel, as Blender's UV editor has them: selection (click, shift-click,
//! box, lasso (`super::lasso`), linked, all, none, invert, synchronized between the views) and
//! the island tools: grab
//! (G), rotate (R), scale (S) and mirror (Ctrl+M, then X or Y), with the pointer or a typed
//! value, X or Y to constrain, Ctrl to snap; Enter or a click confirms, Esc or a right click
//! cancels. A confirmed transform is an edit: the islands keep their place through later
//! solves and packing (`unwrap::island_moves`), until they are packed again (Ctrl+P).
//!
//! While a transform runs, the islands follow the pointer on screen only; the layout is
//! solved again once, when it is confirmed.

use glam::DVec2;

use super::face_selection::SelectMode;
use super::{Command, UvlabApp};
use crate::render::scene::FACE_SELECTED;
use crate::unwrap::island_moves::{Affine2, IslandMove};

/// Selection and the transform in progress.
#[derive(Clone, Debug, Default)]
pub struct IslandEditing {
    /// Per face of the document: selected.
    pub selected: Vec<bool>,
    /// Per edge of the document's topology: selected (edge mode).
    pub edges: Vec<bool>,
    /// Per vertex of the document: selected (vertex mode; empty in the other modes).
    pub vertices: Vec<bool>,
    /// Whether a click or a box takes faces or whole islands.
    pub mode: super::face_selection::SelectMode,
    /// B was pressed: the next drag in the UV panel boxes islands.
    pub box_armed: bool,
    pub transform: Option<super::island_transform::IslandTransform>,
    /// Where the box drag began, in points.
    pub box_from: Option<egui::Pos2>,
    /// The lasso being drawn (Ctrl+right-drag in the UV panel), in points.
    pub lasso: Option<Vec<egui::Pos2>>,
    /// Whether the pointer is over the UV panel this frame.
    pub pointer_over_uv: bool,
    /// The UV under the pointer this frame (followed outside the UV panel while a transform
    /// runs).
    pub pointer: Option<DVec2>,
}

impl IslandEditing {
    pub fn any_selected(&self) -> bool {
        self.selected.iter().any(|&s| s)
    }
}

impl UvlabApp {
    /// The charts with a selected face, in the layout on screen.
    pub fn selected_charts(&self) -> Vec<bool> {
        let Some(outcome) = &self.outcome else {
            return Vec::new();
        };
        let layout = &outcome.layout;
        let mut charts = vec![false; layout.chart_count];
        for (f, &chart) in layout.face_chart.iter().enumerate() {
            if self.islands.selected.get(f).copied().unwrap_or(false) {
                charts[chart as usize] = true;
            }
        }
        charts
    }

    /// Selects the faces of `charts` (and only those).
    fn select_charts(&mut self, charts: &[bool]) {
        let Some(outcome) = &self.outcome else { return };
        self.islands.selected = outcome
            .layout
            .face_chart
            .iter()
            .map(|&c| charts.get(c as usize).copied().unwrap_or(false))
            .collect();
        self.refresh_selection();
    }

    /// A click on `face` (or on nothing): its island alone, or added or taken away with
    /// Shift.
    pub(super) fn click_island(&mut self, face: Option<u32>, extend: bool) {
        let Some(outcome) = &self.outcome else { return };
        let mut charts = if extend {
            self.selected_charts()
        } else {
            vec![false; outcome.layout.chart_count]
        };
        if let Some(face) = face {
            let chart = outcome.layout.face_chart[face as usize] as usize;
            charts[chart] = !(extend && charts[chart]);
        }
        self.select_charts(&charts);
    }

    /// Clicks and box drags with the navigate tool: a click selects the island under it (or
    /// none), Shift adds or takes away; after B, a drag in the UV panel boxes islands.
    pub(super) fn select_tool(
        &mut self,
        input: &super::viewport::ViewInput,
        in_uv: bool,
        hover: super::tools::Hover,
        shift: bool,
    ) {
        let transforming = self.islands.transform.is_some()
            || self
                .pending
                .iter()
                .any(|c| matches!(c, Command::TransformIslands(_)));
        let response = &input.response;
        if transforming || !response.hovered() && !response.dragged() {
            return;
        }
        if in_uv && self.lasso_tool(response) {
            return;
        }
        if in_uv && self.islands.box_armed {
            if response.drag_started_by(egui::PointerButton::Primary) {
                self.islands.box_from = response.ctx.input(|i| i.pointer.press_origin());
            }
            if response.drag_stopped()
                && let (Some(from), Some(to)) = (
                    self.islands.box_from.take(),
                    response.ctx.input(|i| i.pointer.latest_pos()),
                )
                && let (Some(a), Some(b)) = (self.screen_to_uv(from), self.screen_to_uv(to))
            {
                self.islands.box_armed = false;
                self.box_select(a.min(b), a.max(b));
            }
            return;
        }
        if response.clicked() {
            let alt = response.ctx.input(|i| i.modifiers.alt);
            match self.islands.mode {
                _ if alt => {
                    self.islands.mode = SelectMode::Edges;
                    self.click_edge(hover.edge, shift, true);
                }
                SelectMode::Vertices => self.click_vertex(hover.vertex, shift),
                SelectMode::Edges => self.click_edge(hover.edge, shift, false),
                SelectMode::Faces => self.click_face(hover.face, shift),
                SelectMode::Islands => self.click_island(hover.face, shift),
            }
        }
    }

    /// The box being dragged, over the views.
    pub(super) fn draw_box(&self, ui: &egui::Ui) {
        if let (Some(from), Some(to)) =
            (self.islands.box_from, ui.input(|i| i.pointer.latest_pos()))
        {
            let rect = egui::Rect::from_two_pos(from, to);
            let stroke = egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 140, 20));
            ui.painter()
                .rect_stroke(rect, 0.0, stroke, egui::StrokeKind::Middle);
        }
    }

    /// Adds the faces (in island mode, the islands of the faces) whose centre lies inside the
    /// UV box `lo`–`hi`.
    pub(super) fn box_select(&mut self, lo: DVec2, hi: DVec2) {
        self.select_within(&|p: DVec2| p.cmpge(lo).all() && p.cmple(hi).all());
    }

    /// Adds the faces (islands, edges, by the mode) that lie `inside` a region of the UV
    /// panel: a face by its centre, an edge by both ends.
    pub(super) fn select_within(&mut self, inside: &dyn Fn(DVec2) -> bool) {
        let Some(outcome) = &self.outcome else { return };
        let layout = &outcome.layout;
        let mut charts = self.selected_charts();
        let mut faces = self.islands.selected.clone();
        faces.resize(layout.face_chart.len(), false);
        for (f, &chart) in layout.face_chart.iter().enumerate() {
            let [a, b, c] = layout.face_uvs(crate::mesh::FaceId::from_index(f));
            let centre = (a + b + c) / 3.0;
            if inside(centre) {
                charts[chart as usize] = true;
                faces[f] = true;
            }
        }
        match self.islands.mode {
            SelectMode::Vertices => self.select_vertices_within(inside),
            SelectMode::Edges => self.select_edges_within(inside),
            SelectMode::Faces => {
                self.islands.selected = faces;
                self.refresh_selection();
            }
            SelectMode::Islands => self.select_charts(&charts),
        }
    }

    pub(super) fn apply_selection_command(&mut self, command: Command) {
        if self.islands.mode == SelectMode::Vertices && self.apply_vertex_command(&command) {
            return;
        }
        let charts = self.selected_charts();
        let edge_mode = self.islands.mode == SelectMode::Edges;
        match command {
            Command::SelectAll if edge_mode => self.select_all_edges(Some(true)),
            Command::SelectNone if edge_mode => self.select_all_edges(Some(false)),
            Command::SelectInvert if edge_mode => self.select_all_edges(None),
            Command::SelectAll => self.select_charts(&vec![true; charts.len()]),
            Command::SelectNone => self.select_charts(&vec![false; charts.len()]),
            Command::SelectInvert if self.islands.mode == SelectMode::Faces => {
                let mut faces = self.islands.selected.clone();
                faces.resize(self.document.mesh.face_count(), false);
                self.islands.selected = faces.iter().map(|&s| !s).collect();
                self.refresh_selection();
            }
            Command::SelectInvert => {
                let inverted: Vec<bool> = charts.iter().map(|&s| !s).collect();
                self.select_charts(&inverted);
            }
            Command::SetSelectMode(mode) => self.set_select_mode(mode),
            Command::GrowSelection => self.grow_selection(true),
            Command::ShrinkSelection => self.grow_selection(false),
            Command::SelectLinked => {
                if let (Some(face), Some(outcome)) = (self.hover.face, &self.outcome) {
                    let mut charts = charts;
                    charts[outcome.layout.face_chart[face as usize] as usize] = true;
                    self.select_charts(&charts);
                }
            }
            Command::BoxSelect => self.islands.box_armed = true,
            Command::StartTransform(kind) => self.start_transform(kind),
            _ => unreachable!("only selection commands are sent here"),
        }
    }

    /// The edit a confirmed transform makes: each selected island's move becomes `t` after its
    /// placement now, and every other island is held where it is shown (moving one island
    /// leaves the others in place, as in Blender, until they are packed again). An island
    /// with pins of the user's (under a method that honours them) moves its pins instead:
    /// they place it.
    pub(super) fn transform_islands(&mut self, t: Affine2) {
        let charts = self.selected_charts();
        self.transform_each_island(|c| charts[c].then_some(t));
    }

    /// [`UvlabApp::transform_islands`] with a map of each island's own (`None`: held where it
    /// is).
    pub(super) fn transform_each_island(&mut self, map_of: impl Fn(usize) -> Option<Affine2>) {
        let Some(outcome) = &self.outcome else { return };
        let layout = &outcome.layout;
        let pinned = crate::unwrap::pipeline::pinned_charts(self.settings.method, &outcome.charts);
        let is_pinned = |c: usize| pinned.get(c).copied().unwrap_or(false);
        let chart_of_vertex = |v: u32| {
            let face = self
                .document
                .topology
                .vertex_faces(v)
                .iter()
                .copied()
                .min()?;
            Some(layout.face_chart[face as usize] as usize)
        };
        // A conformal solve keeps orientation: mirrored pins would fold their chart.
        let mut mirrored_pins = false;
        for pin in &mut self.settings.pins {
            if let Some(c) = chart_of_vertex(pin.vertex.0)
                && is_pinned(c)
                && let Some(t) = map_of(c)
            {
                if t.determinant() < 0.0 {
                    mirrored_pins = true;
                } else {
                    pin.uv = t.apply(pin.uv);
                }
            }
        }
        if mirrored_pins {
            self.status = "Pinned islands are placed by their pins and cannot be mirrored; \
                           unpin them first."
                .into();
        }
        self.settings.moves = crate::unwrap::island_moves::naming_faces(layout)
            .iter()
            .enumerate()
            .filter(|&(c, &face)| !is_pinned(c) && face != u32::MAX)
            .map(|(c, &face)| {
                let placement = outcome.chart_placements.get(c).copied();
                let placement = placement.unwrap_or(Affine2::IDENTITY);
                let (transform, held) = match map_of(c) {
                    Some(t) => (t.after(&placement), false),
                    None => (placement, true),
                };
                IslandMove {
                    face,
                    transform,
                    held,
                }
            })
            .collect();
    }

    /// Ctrl+A: the selected islands (all, with none selected) scaled about their centres to
    /// one texel density, the area-weighted mean of theirs (UV area over surface area).
    pub(super) fn average_island_scale(&mut self) {
        let Some(outcome) = &self.outcome else { return };
        let layout = &outcome.layout;
        let mut charts = self.selected_charts();
        if !charts.iter().any(|&s| s) {
            charts.iter_mut().for_each(|s| *s = true);
        }
        let n = layout.chart_count;
        let (mut uv_area, mut area) = (vec![0.0; n], vec![0.0; n]);
        let (mut lo, mut hi) = (vec![DVec2::MAX; n], vec![DVec2::MIN; n]);
        for (f, &c) in layout.face_chart.iter().enumerate() {
            let [a, b, d] = layout.face_uvs(crate::mesh::FaceId::from_index(f));
            let c = c as usize;
            uv_area[c] += 0.5 * (b - a).perp_dot(d - a).abs();
            area[c] += self.document.mesh.triangle_area(f);
            for p in [a, b, d] {
                (lo[c], hi[c]) = (lo[c].min(p), hi[c].max(p));
            }
        }
        let chosen = |c: usize| charts[c] && area[c] > 0.0 && uv_area[c] > 0.0;
        let (total_uv, total) = (0..n)
            .filter(|&c| chosen(c))
            .fold((0.0, 0.0), |(u, a), c| (u + uv_area[c], a + area[c]));
        if total <= 0.0 {
            return;
        }
        // Density as a length ratio: √(UV area / surface area).
        let target = (total_uv / total).sqrt();
        self.transform_each_island(|c| {
            chosen(c).then(|| {
                let factor = target / (uv_area[c] / area[c]).sqrt();
                Affine2::scale_about(0.5 * (lo[c] + hi[c]), factor, factor)
            })
        });
        self.status = "Islands scaled to one texel density.".into();
    }

    /// Ctrl+P: the selected islands packed again around the others, which stay where they are
    /// shown (every island packed anew, with none selected).
    pub(super) fn pack_islands(&mut self) {
        let charts = self.selected_charts();
        let any = charts.iter().any(|&s| s);
        // Only the selected islands are packed: every other one is held where it is shown.
        if any {
            self.transform_each_island(|_| None);
        }
        if let Some(outcome) = &self.outcome {
            let face_chart = &outcome.layout.face_chart;
            self.settings
                .moves
                .retain(|m| any && !charts[face_chart[m.face as usize] as usize]);
        }
        if self.settings.pack.is_none() {
            self.settings.pack = Some(Default::default());
        }
    }

    /// The selection's flag on the vertices on the GPU.
    pub(super) fn refresh_selection(&mut self) {
        mark_selected(&mut self.vertices, &self.islands.selected);
        let (mesh, selected) = (&self.document.mesh, &self.islands.vertices);
        crate::render::scene::mark_vertices(&mut self.vertices, mesh, selected);
        self.upload_vertices();
    }

    /// The vertices, with flags changed in place, to the GPU (the coarse stand-in would not
    /// show the flags: the full mesh is drawn until the next rebuild).
    pub(super) fn upload_vertices(&mut self) {
        if let Some(gpu) = &mut self.gpu {
            let state = &gpu.render_state;
            gpu.mesh.update(&state.device, &state.queue, &self.vertices);
            gpu.coarse = None;
        }
        self.scene_generation += 1;
    }
}

/// Sets or clears [`FACE_SELECTED`] on each face's three vertices.
pub(super) fn mark_selected(vertices: &mut [crate::render::Vertex], selected: &[bool]) {
    crate::render::scene::set_face_flag(vertices, selected, FACE_SELECTED);
}
