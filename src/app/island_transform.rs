//! The island transform in progress: grab (G), rotate (R), scale (S) and mirror (Ctrl+M, then
//! X or Y), with the pointer or a typed value (a distance, degrees or a factor), X or Y to hold
//! it to an axis, Ctrl to snap. Enter or a click confirms it, Esc or a right click cancels it.
//! The islands follow on screen only; a confirmed transform is one edit
//! ([`Command::TransformIslands`]), solved once.

use glam::DVec2;

use super::{Command, UvlabApp};
use crate::unwrap::island_moves::Affine2;

/// Grid step of a snapped grab, in UV units.
const GRAB_SNAP: f64 = 1.0 / 64.0;
/// Step of a snapped rotation, degrees.
const ROTATE_SNAP_DEGREES: f64 = 15.0;
/// Step of a snapped scale.
const SCALE_SNAP: f64 = 0.1;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransformKind {
    Grab,
    Rotate,
    Scale,
    /// Waits for X or Y.
    Mirror,
}

impl TransformKind {
    pub const ALL: [TransformKind; 4] = [
        TransformKind::Grab,
        TransformKind::Rotate,
        TransformKind::Scale,
        TransformKind::Mirror,
    ];

    pub fn label(self) -> &'static str {
        match self {
            TransformKind::Grab => "Grab islands",
            TransformKind::Rotate => "Rotate islands",
            TransformKind::Scale => "Scale islands (S over the UV panel)",
            TransformKind::Mirror => "Mirror islands, then X or Y",
        }
    }

    pub fn key(self) -> egui::Key {
        match self {
            TransformKind::Grab => egui::Key::G,
            TransformKind::Rotate => egui::Key::R,
            TransformKind::Scale => egui::Key::S,
            TransformKind::Mirror => egui::Key::M,
        }
    }

    pub fn modifiers(self) -> egui::Modifiers {
        match self {
            TransformKind::Mirror => egui::Modifiers::COMMAND,
            _ => egui::Modifiers::NONE,
        }
    }
}

/// The axis a transform is held to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    U,
    V,
}

/// A transform in progress.
#[derive(Clone, Debug)]
pub struct IslandTransform {
    pub kind: TransformKind,
    /// The faces of the islands it carries.
    faces: Vec<u32>,
    /// The layout's corner UVs when it began.
    base: Vec<DVec2>,
    /// The islands' bounding-box centre: what turns and scales stay about.
    center: DVec2,
    /// The pointer's UV when it began (for a transform begun from a menu, when the pointer
    /// first came over the UV panel).
    start: Option<DVec2>,
    /// A typed value (digits, sign, point): a distance, degrees or a factor.
    pub typed: String,
    pub axis: Option<Axis>,
    /// The map shown now.
    pub current: Affine2,
}

impl IslandTransform {
    /// The map for the pointer at `pointer` (typed values win over the pointer).
    fn map_for(&self, pointer: DVec2, snap: bool) -> Affine2 {
        let start = self.start.unwrap_or(pointer);
        let typed: Option<f64> = self.typed.parse().ok().filter(|x: &f64| x.is_finite());
        let snapped = |x: f64, step: f64| if snap { (x / step).round() * step } else { x };
        match self.kind {
            TransformKind::Grab => {
                let mut d = match typed {
                    Some(x) => match self.axis {
                        Some(Axis::V) => DVec2::new(0.0, x),
                        _ => DVec2::new(x, 0.0),
                    },
                    None => (pointer - start).map(|x| snapped(x, GRAB_SNAP)),
                };
                match self.axis {
                    Some(Axis::U) => d.y = 0.0,
                    Some(Axis::V) => d.x = 0.0,
                    None => {}
                }
                Affine2::translation(d)
            }
            TransformKind::Rotate => {
                let angle_of = |p: DVec2| (p - self.center).to_angle();
                let degrees = typed.unwrap_or_else(|| {
                    snapped(
                        (angle_of(pointer) - angle_of(start)).to_degrees(),
                        ROTATE_SNAP_DEGREES,
                    )
                });
                Affine2::rotation_about(self.center, degrees.to_radians())
            }
            TransformKind::Scale => {
                let from = (start - self.center).length().max(1e-9);
                let factor = typed.unwrap_or_else(|| {
                    snapped((pointer - self.center).length() / from, SCALE_SNAP)
                });
                let factor = if factor.abs() < 1e-6 { 1e-6 } else { factor };
                let (sx, sy) = match self.axis {
                    Some(Axis::U) => (factor, 1.0),
                    Some(Axis::V) => (1.0, factor),
                    None => (factor, factor),
                };
                Affine2::scale_about(self.center, sx, sy)
            }
            TransformKind::Mirror => match self.axis {
                Some(Axis::U) => Affine2::scale_about(self.center, -1.0, 1.0),
                Some(Axis::V) => Affine2::scale_about(self.center, 1.0, -1.0),
                None => Affine2::IDENTITY,
            },
        }
    }

    /// What the status bar says while it runs.
    pub fn describe(&self) -> String {
        let axis = match self.axis {
            Some(Axis::U) => " along U",
            Some(Axis::V) => " along V",
            None => "",
        };
        let [[a, _, c], [d, e, f]] = self.current.0;
        let value = match self.kind {
            TransformKind::Grab => format!("by ({c:.4}, {f:.4})"),
            TransformKind::Rotate => format!("by {:.1}°", d.atan2(a).to_degrees()),
            TransformKind::Scale => format!("by ({a:.3}, {e:.3})"),
            TransformKind::Mirror => return "Mirror: press X or Y".into(),
        };
        let typed = if self.typed.is_empty() {
            String::new()
        } else {
            format!(" (typed {})", self.typed)
        };
        format!(
            "{:?}{axis} {value}{typed}: Enter or click to confirm, Esc or right-click to cancel, X / Y to constrain, Ctrl to snap",
            self.kind
        )
    }
}

impl UvlabApp {
    /// Begins a transform of the selected islands at the pointer (begun from a menu, when
    /// the pointer comes over the UV panel).
    pub(super) fn start_transform(&mut self, kind: TransformKind) {
        let Some(outcome) = &self.outcome else {
            return;
        };
        let layout = &outcome.layout;
        let faces: Vec<u32> = (0..layout.face_chart.len() as u32)
            .filter(|&f| {
                self.islands
                    .selected
                    .get(f as usize)
                    .copied()
                    .unwrap_or(false)
            })
            .collect();
        if faces.is_empty() {
            self.status = "Select islands first: click one in the UV panel, or A for all.".into();
            return;
        }
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for &f in &faces {
            for uv in layout.face_uvs(crate::mesh::FaceId(f)) {
                (lo, hi) = (lo.min(uv), hi.max(uv));
            }
        }
        self.islands.transform = Some(IslandTransform {
            kind,
            faces,
            base: layout.corner_uvs.clone(),
            center: 0.5 * (lo + hi),
            start: self
                .islands
                .pointer_over_uv
                .then_some(self.islands.pointer)
                .flatten(),
            typed: String::new(),
            axis: None,
            current: Affine2::IDENTITY,
        });
    }

    /// Follows the pointer (and typed keys) with the transform in progress; ends it on
    /// Enter, a click, Esc or a right click.
    pub(super) fn update_transform(&mut self, ctx: &egui::Context) {
        let Some(mut transform) = self.islands.transform.take() else {
            return;
        };
        let (confirm, cancel, snap) = transform_keys(ctx, &mut transform);
        if transform.start.is_none() && self.islands.pointer_over_uv {
            transform.start = self.islands.pointer;
        }
        let pointer = match transform.start {
            Some(start) => self.islands.pointer.unwrap_or(start),
            None => transform.center,
        };
        transform.current = transform.map_for(pointer, snap);
        let confirm =
            confirm || (transform.kind == TransformKind::Mirror && transform.axis.is_some());
        if let Some(outcome) = &mut self.outcome {
            let shown = if cancel {
                Affine2::IDENTITY
            } else {
                transform.current
            };
            for &f in &transform.faces {
                for corner in crate::mesh::FaceId(f).corners() {
                    let k = corner.index();
                    outcome.layout.corner_uvs[k] = shown.apply(transform.base[k]);
                }
            }
        }
        self.refresh_face_uvs(&transform.faces);
        if cancel {
            self.status = "Transform cancelled.".into();
        } else if confirm {
            self.status.clear();
            self.send(Command::TransformIslands(transform.current));
        } else {
            self.status = transform.describe();
            self.islands.transform = Some(transform);
        }
        ctx.request_repaint();
    }
}

/// This frame's keys and buttons for the transform in progress (taken from egui, so that no
/// other shortcut sees them): whether to confirm, to cancel, and to snap.
fn transform_keys(ctx: &egui::Context, transform: &mut IslandTransform) -> (bool, bool, bool) {
    let (mut confirm, mut cancel) = (false, false);
    let snap = ctx.input_mut(|input| {
        for event in std::mem::take(&mut input.events) {
            match event {
                egui::Event::Text(text) => transform.typed.extend(
                    text.chars()
                        .filter(|c| c.is_ascii_digit() || *c == '.' || *c == '-'),
                ),
                egui::Event::Key {
                    key, pressed: true, ..
                } => match key {
                    egui::Key::Enter => confirm = true,
                    egui::Key::Escape => cancel = true,
                    egui::Key::Backspace => {
                        transform.typed.pop();
                    }
                    egui::Key::X => transform.axis = Some(Axis::U),
                    egui::Key::Y => transform.axis = Some(Axis::V),
                    _ => {}
                },
                egui::Event::PointerButton {
                    button,
                    pressed: true,
                    ..
                } => match button {
                    egui::PointerButton::Primary => confirm = true,
                    egui::PointerButton::Secondary => cancel = true,
                    _ => input.events.push(event),
                },
                other => input.events.push(other),
            }
        }
        input.modifiers.command
    });
    (confirm, cancel, snap)
}
