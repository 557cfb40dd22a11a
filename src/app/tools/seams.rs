//! The seam brush: a click toggles an edge, a stroke paints (or, with Ctrl, erases) seams along
//! the edges between the vertices the pointer passes: straight along a crease or an edge loop
//! where the stroke follows one (`seams::loops`), else the shortest edge path.

use super::super::{Command, UvlabApp};
use super::{Hover, Stroke};
use crate::seams::loops::LoopWalker;
use crate::seams::paths::shortest_path_nearby;
use crate::unwrap::SeamChoice;

impl UvlabApp {
    /// The seam brush on one view's pointer: a stroke paints along the surface between the
    /// vertices it passes (erasing with Ctrl), a click toggles the edge under it.
    pub(in crate::app) fn seam_tool(
        &mut self,
        response: &egui::Response,
        hover: Hover,
        erase: bool,
    ) {
        if response.drag_started_by(egui::PointerButton::Primary) {
            self.stroke = Some(Stroke {
                last_vertex: self.press_hover.vertex.or(hover.vertex),
                erase,
            });
        }
        if response.dragged_by(egui::PointerButton::Primary)
            && let (Some(stroke), Some(v)) = (&mut self.stroke, hover.vertex)
        {
            let (last, erase) = (stroke.last_vertex, stroke.erase);
            stroke.last_vertex = Some(v);
            if let Some(u) = last.filter(|&u| u != v) {
                self.send(Command::PaintSeams {
                    from: u.0,
                    to: v.0,
                    erase,
                });
            }
        }
        if response.drag_stopped() {
            self.stroke = None;
        }
        if response.clicked()
            && let Some(edge) = hover.edge
        {
            self.send(Command::ToggleSeam(edge));
        }
    }

    /// The user's seam list, made editable: starting from the seams on screen when they came
    /// from another source (automatic cuts, segmentation, sharp edges).
    pub(in crate::app) fn editable_seams(&mut self) -> &mut Vec<u32> {
        if !matches!(self.settings.seams, SeamChoice::Edges { .. }) {
            let current = self
                .outcome
                .as_ref()
                .map(|o| o.seam_edges.clone())
                .unwrap_or_default();
            self.settings.seams = SeamChoice::Edges { edges: current };
        }
        match &mut self.settings.seams {
            SeamChoice::Edges { edges } => edges,
            _ => unreachable!("set just above"),
        }
    }

    pub fn toggle_seam(&mut self, edge: u32) {
        let edges = self.editable_seams();
        match edges.binary_search(&edge) {
            Ok(i) => {
                edges.remove(i);
            }
            Err(i) => edges.insert(i, edge),
        }
    }

    /// Adds (or with `erase`, removes) the seams along the edges between two vertices: the
    /// straight walk along creases and loops when there is one, else the shortest path.
    pub fn paint_seams(&mut self, from: u32, to: u32, erase: bool) {
        let Some(picking) = &self.picking else { return };
        let (mesh, topology) = (&self.document.mesh, &self.document.topology);
        let Some(shortest) = shortest_path_nearby(&picking.graph, topology, from, to) else {
            return;
        };
        let length: f64 = shortest
            .iter()
            .map(|&e| picking.graph.lengths[e as usize])
            .sum();
        let walker = LoopWalker::new(mesh, topology, &picking.graph, &picking.creases);
        let path = walker.straight_path(from, to, length).unwrap_or(shortest);
        let edges = self.editable_seams();
        for e in path {
            match (edges.binary_search(&e), erase) {
                (Err(i), false) => edges.insert(i, e),
                (Ok(i), true) => {
                    edges.remove(i);
                }
                _ => {}
            }
        }
    }
}
