//! The pin tool: a click pins or unpins a vertex (the chart's first user pin brings an
//! automatic partner, so nothing moves), and a drag in the UV panel moves a pin with its chart
//! following live: under LSCM one factorization per drag and a back-substitution per frame;
//! under SLIM a soft-pin iteration per frame from the last frame's map, which never folds.

use glam::DVec2;

use super::super::{Command, UvlabApp};
use super::{DragSolver, Hover, PinDrag};
use crate::mesh::{ChartVertexId, CutVertexId, FaceId, VertexId};
use crate::param::Pin;
use crate::param::lscm::{LscmOrdering, LscmSolver};
use crate::param::slim::SoftPinDrag;
use crate::unwrap::Method;

/// SLIM iterations per pointer move of a pin drag: one keeps a 20k-face chart near 30 frames a
/// second on two cores, and the chart catches up with the pointer once it rests.
const SLIM_ITERATIONS_PER_FRAME: usize = 1;

/// Past this many charts, two rings a chart would cover both views (an automatic segmentation
/// of a scan makes thousands), and each costs a ray in 3D every frame.
pub const AUTOMATIC_PINS_OF_EVERY_CHART_UP_TO: usize = 32;

impl UvlabApp {
    /// The pin tool on one view's pointer: in the UV panel a drag moves the pin pressed (live),
    /// and in either view a click pins or unpins the vertex (or the pin marker) under it.
    pub(in crate::app) fn pin_tool(
        &mut self,
        response: &egui::Response,
        in_uv: bool,
        hover: Hover,
        pointer_uv: Option<DVec2>,
    ) {
        let press_pin = if in_uv { self.press_pin } else { None };
        if in_uv
            && response.drag_started_by(egui::PointerButton::Primary)
            && let Some(v) = press_pin.or(self.press_hover.vertex)
        {
            self.start_pin_drag(v);
        }
        if in_uv
            && self.pin_drag.is_some()
            && let Some(uv) = pointer_uv
        {
            self.drag_pin_to(uv);
            // SLIM keeps iterating towards the pointer while it rests, until the map settles.
            if let Some(PinDrag {
                solver: DragSolver::Slim(slim),
                ..
            }) = &self.pin_drag
                && !slim.settled()
            {
                response.ctx.request_repaint();
            }
        }
        if in_uv && response.drag_stopped() {
            self.end_pin_drag();
        }
        if response.clicked()
            && let Some(v) = press_pin.or(hover.vertex)
        {
            self.send(Command::TogglePin(v));
        }
    }

    /// The face a pin on `vertex` belongs to: the smallest face around it, whose side of a
    /// seam keeps the vertex's own number when the mesh is cut.
    fn pin_face(&self, vertex: VertexId) -> Option<u32> {
        self.document
            .topology
            .vertex_faces(vertex.0)
            .iter()
            .copied()
            .min()
    }

    /// The UV of `vertex` on its pin face's side, in the layout on screen.
    pub fn current_uv(&self, vertex: VertexId) -> Option<DVec2> {
        let face = FaceId(self.pin_face(vertex)?);
        let layout = &self.outcome.as_ref()?.layout;
        Some(layout.uv(self.document.mesh.corner_of(face, vertex.0)?))
    }

    fn chart_of_vertex(&self, vertex: VertexId) -> Option<usize> {
        let face = self.pin_face(vertex)?;
        Some(self.outcome.as_ref()?.layout.face_chart[face as usize] as usize)
    }

    /// Pins or unpins `vertex`. A chart that gets its first user pin also keeps its automatic
    /// partner pin where it is now, so nothing moves until a pin is dragged.
    pub fn toggle_pin(&mut self, vertex: VertexId) {
        if let Some(i) = self.settings.pins.iter().position(|p| p.vertex == vertex) {
            self.settings.pins.remove(i);
            return;
        }
        let (Some(uv), Some(chart)) = (self.current_uv(vertex), self.chart_of_vertex(vertex))
        else {
            return;
        };
        let partners = if self.user_pins_in(chart).is_empty() {
            self.automatic_partner(chart, vertex)
        } else {
            Vec::new()
        };
        self.settings.pins.push(Pin { vertex, uv });
        self.settings.pins.extend(partners);
        self.settings.pins.sort_by_key(|p| p.vertex);
        if !self.settings.method.uses_pins() {
            self.status = "Pins take effect with LSCM, SLIM and ABF++.".into();
        }
    }

    /// Partner pins for a chart that gets its first user pin at `except`, each at its current
    /// UV, so that nothing moves.
    ///
    /// The chart's own automatic pins come first: the layout on screen is the LSCM minimizer
    /// with those two held, so holding them where they are and adding the new pin where its
    /// vertex already is leaves that minimizer unchanged. (Two other pins would not: LSCM with
    /// different pins is a different map, with its own stretch and flips.) An automatic pin on
    /// a seam vertex's other copy cannot be named by an input vertex; then the partner is the
    /// chart's vertex farthest from `except` in UV.
    fn automatic_partner(&self, chart: usize, except: VertexId) -> Vec<Pin<VertexId>> {
        if let Some(pins) = self.automatic_pins_of(chart, except) {
            return pins;
        }
        self.farthest_partner(chart, except).into_iter().collect()
    }

    /// The chart's automatic pins at their UVs on screen, when each sits on the copy its input
    /// vertex names (and none is `except`).
    fn automatic_pins_of(&self, chart: usize, except: VertexId) -> Option<Vec<Pin<VertexId>>> {
        let chart_pins = self.outcome.as_ref()?.chart_pins.get(chart)?;
        if !chart_pins.automatic || chart_pins.pins.is_empty() {
            return None;
        }
        let mut pins = Vec::with_capacity(chart_pins.pins.len());
        for (pin, &copy) in chart_pins.pins.iter().zip(&chart_pins.cut_vertices) {
            if copy != CutVertexId::kept_copy_of(pin.vertex) {
                return None;
            }
            if pin.vertex != except {
                pins.push(Pin {
                    vertex: pin.vertex,
                    uv: self.uv_of_copy(chart, copy)?,
                });
            }
        }
        Some(pins)
    }

    /// The chart's vertex farthest from `except` in UV, among the vertices whose own copy lies
    /// in this chart, pinned at its current UV.
    fn farthest_partner(&self, chart: usize, except: VertexId) -> Option<Pin<VertexId>> {
        let (Some(origin), Some(outcome)) = (self.current_uv(except), &self.outcome) else {
            return None;
        };
        let layout = &outcome.layout;
        let mesh = &self.document.mesh;
        let mut best: Option<(f64, VertexId, DVec2)> = None;
        for (f, tri) in mesh.triangles.iter().enumerate() {
            if layout.face_chart[f] as usize != chart {
                continue;
            }
            for (k, &v) in tri.iter().enumerate() {
                let v = VertexId(v);
                // Only the copy a pin on `v` would take: the one on `v`'s smallest face.
                if v == except || self.pin_face(v) != Some(f as u32) {
                    continue;
                }
                let uv = layout.uv(FaceId::from_index(f).corner(k));
                let d = uv.distance_squared(origin);
                if best.is_none_or(|b| d > b.0 || (d == b.0 && v < b.1)) {
                    best = Some((d, v, uv));
                }
            }
        }
        best.filter(|b| b.0 > 0.0)
            .map(|(_, vertex, uv)| Pin { vertex, uv })
    }

    fn user_pins_in(&self, chart: usize) -> Vec<Pin<VertexId>> {
        self.settings
            .pins
            .iter()
            .filter(|p| self.chart_of_vertex(p.vertex) == Some(chart))
            .copied()
            .collect()
    }

    /// Pins to draw: (vertex, UV, chosen automatically). Automatic pins of every chart up to
    /// [`AUTOMATIC_PINS_OF_EVERY_CHART_UP_TO`] charts, past that of the selected islands and
    /// the one under the pointer only.
    pub fn pin_markers(&self) -> Vec<(VertexId, DVec2, bool)> {
        let mut markers: Vec<(VertexId, DVec2, bool)> = self
            .settings
            .pins
            .iter()
            .map(|p| (p.vertex, p.uv, false))
            .collect();
        if let Some(drag) = &self.pin_drag {
            for (v, uv) in drag.vertices.iter().zip(&drag.uvs) {
                if let Some(m) = markers.iter_mut().find(|m| m.0 == *v) {
                    m.1 = *uv;
                }
            }
        }
        if let Some(outcome) = &self.outcome {
            let every = outcome.chart_pins.len() <= AUTOMATIC_PINS_OF_EVERY_CHART_UP_TO;
            let selected = if every {
                Vec::new()
            } else {
                self.selected_charts()
            };
            let layout = &outcome.layout;
            let hovered = self
                .hover
                .face
                .and_then(|f| layout.face_chart.get(f as usize));
            for (chart, pins) in outcome.chart_pins.iter().enumerate() {
                let shown = every
                    || selected.get(chart).copied().unwrap_or(false)
                    || hovered == Some(&(chart as u32));
                if !pins.automatic || !shown {
                    continue;
                }
                for (pin, &copy) in pins.pins.iter().zip(&pins.cut_vertices) {
                    if let Some(uv) = self.uv_of_copy(chart, copy) {
                        markers.push((pin.vertex, uv, true));
                    }
                }
            }
        }
        markers
    }

    /// The UVs on screen of `chart`'s vertices (numbered as in the chart's mesh).
    fn chart_uvs(&self, chart: usize) -> Option<Vec<DVec2>> {
        let outcome = self.outcome.as_ref()?;
        let chart = outcome.chart_set.as_ref()?.charts.get(chart)?;
        let mut uvs = vec![DVec2::ZERO; chart.mesh.vertex_count()];
        for (k, &f) in chart.faces.iter().enumerate() {
            let corners = outcome.layout.face_uvs(FaceId(f));
            for (&v, uv) in chart.mesh.triangles[k].iter().zip(corners) {
                uvs[v as usize] = uv;
            }
        }
        Some(uvs)
    }

    /// The UV of vertex `copy` of the cut mesh, which belongs to `chart`.
    fn uv_of_copy(&self, chart: usize, copy: CutVertexId) -> Option<DVec2> {
        let outcome = self.outcome.as_ref()?;
        let chart_set = outcome.chart_set.as_ref()?;
        let faces = &chart_set.charts.get(chart)?.faces;
        faces.iter().find_map(|&f| {
            let corner = chart_set.cut_mesh.corner_of(FaceId(f), copy.0)?;
            Some(outcome.layout.uv(corner))
        })
    }

    /// Starts dragging the user pin on `vertex`: under LSCM factorizes its chart's system
    /// once; under SLIM sets up soft-pin iterations from the chart's map on screen.
    pub fn start_pin_drag(&mut self, vertex: VertexId) -> bool {
        let method = self.settings.method;
        if !matches!(method, Method::Lscm | Method::Slim)
            || !self.settings.pins.iter().any(|p| p.vertex == vertex)
        {
            return false;
        }
        let Some(chart_index) = self.chart_of_vertex(vertex) else {
            return false;
        };
        let Some(chart_set) = self.outcome.as_ref().and_then(|o| o.chart_set.clone()) else {
            return false;
        };
        let chart = &chart_set.charts[chart_index];
        // The panel stays where it is from now on: re-framing to the dragged layout would move
        // the pin away from the pointer.
        self.uv_auto_frame = false;
        let mut pins = self.user_pins_in(chart_index);
        if pins.len() < 2 {
            // A single pin drags the chart along with it: its partner stays fixed.
            let partners = self.automatic_partner(chart_index, vertex);
            pins.extend(partners.iter().copied());
            self.settings.pins.extend(partners);
            self.settings.pins.sort_by_key(|p| p.vertex);
        }
        // Pins name input vertices; each holds the copy that kept its number.
        let local: Option<Vec<u32>> = pins
            .iter()
            .map(|p| {
                let copy = CutVertexId::kept_copy_of(p.vertex);
                chart.local_vertex(copy).map(|v| v.0)
            })
            .collect();
        let Some(local) = local.filter(|l| l.len() >= 2) else {
            return false;
        };
        let solver = if method == Method::Slim {
            let Some(start) = self.chart_uvs(chart_index) else {
                return false;
            };
            let soft: Vec<Pin> = local
                .iter()
                .zip(&pins)
                .map(|(&v, p)| Pin {
                    vertex: ChartVertexId(v),
                    uv: p.uv,
                })
                .collect();
            // A chart on screen that folds (another method made it) cannot start a drag that
            // must stay injective: the pin then moves on release, as under the other methods.
            let Ok(drag) = SoftPinDrag::new(
                (*chart.mesh).clone(),
                &start,
                &soft,
                self.settings.iterative.energy,
            ) else {
                return false;
            };
            DragSolver::Slim(Box::new(drag))
        } else {
            let Ok(solver) = LscmSolver::new(
                &chart.mesh,
                &chart.topology,
                &local,
                LscmOrdering::default(),
            ) else {
                return false;
            };
            DragSolver::Lscm(Box::new(solver))
        };
        let dragged = pins.iter().position(|p| p.vertex == vertex).unwrap();
        self.pin_drag = Some(PinDrag {
            chart: chart_index,
            solver,
            vertices: pins.iter().map(|p| p.vertex).collect(),
            uvs: pins.iter().map(|p| p.uv).collect(),
            dragged,
        });
        true
    }

    /// Moves the dragged pin to `uv` and re-solves its chart by back-substitution.
    pub fn drag_pin_to(&mut self, uv: DVec2) {
        let Some(drag) = &mut self.pin_drag else {
            return;
        };
        let moved = drag.uvs[drag.dragged] != uv;
        drag.uvs[drag.dragged] = uv;
        if let DragSolver::Slim(slim) = &drag.solver
            && slim.settled()
            && !moved
        {
            return;
        }
        let local_uvs = match &mut drag.solver {
            DragSolver::Lscm(solver) => solver.solve(&drag.uvs),
            DragSolver::Slim(slim) => match slim.step(&drag.uvs, SLIM_ITERATIONS_PER_FRAME) {
                Ok(uvs) => uvs.to_vec(),
                Err(_) => return,
            },
        };
        let Some(outcome) = &mut self.outcome else {
            return;
        };
        let Some(chart_set) = outcome.chart_set.clone() else {
            return;
        };
        let chart = &chart_set.charts[drag.chart];
        for (k, &f) in chart.faces.iter().enumerate() {
            let triangle = chart.mesh.triangles[k];
            let uvs = outcome.layout.face_uvs_mut(FaceId(f));
            for (uv, &v) in uvs.iter_mut().zip(&triangle) {
                *uv = local_uvs[v as usize];
            }
        }
        let faces = chart.faces.clone();
        self.refresh_face_uvs(&faces);
    }

    /// Ends the drag: the pins' new places become the edit state (one undo step), and the
    /// worker solves the whole layout again, which reproduces what the drag showed.
    pub fn end_pin_drag(&mut self) {
        let Some(drag) = self.pin_drag.take() else {
            return;
        };
        for (v, uv) in drag.vertices.iter().zip(&drag.uvs) {
            if let Some(pin) = self.settings.pins.iter_mut().find(|p| p.vertex == *v) {
                pin.uv = *uv;
            }
        }
    }

    pub fn is_dragging_pin(&self) -> bool {
        self.pin_drag.is_some()
    }
}
