//! Every user action as one command, with its label and shortcut: menus, keys and tests all go
//! through [`Command`], and the app applies them after the frame that sent them.

use std::path::PathBuf;

use super::face_selection::SelectMode;
use super::island_transform::TransformKind;
use super::tools::Tool;
use crate::distortion::Measure;
use crate::param::{BoundaryShape, BoundarySpacing};
use crate::render::{Overlays, Shading};
use crate::unwrap::{Iterative, Method};

#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    Open,
    OpenPath(PathBuf),
    Save,
    SaveAs,
    ExportLayoutPng,
    Quit,
    Undo,
    Redo,
    SetMethod(Method),
    /// Iterations, energy and rigidity of the iterative methods.
    SetIterative(Iterative),
    /// End the running method's iterations with the iterate reached.
    StopIterating,
    /// Abandon the running solve; the layout shown stays.
    CancelSolve,
    SetShading(Shading),
    SetMeasure(Measure),
    FrameAll,
    ToggleWireframe,
    SetTool(Tool),
    /// Seams on every edge sharper than the angle (degrees), replacing the current ones.
    SeamsFromSharp(f64),
    ClearSeams,
    /// Only the cuts needed to make disks.
    CutToDisk,
    /// Segmentation into charts.
    SegmentCharts,
    ClearPins,
    /// The angle of the "sharp edges" seam command, degrees.
    SetSharpAngle(f64),
    /// The distortion budget of the segmentation command (the layout's mean symmetric
    /// Dirichlet).
    SetDistortionBudget(f64),
    /// The hull fill of the segmentation command (0: no cuts for packing).
    SetHullFill(f64),
    SetBoundary(BoundaryShape),
    SetSpacing(BoundarySpacing),
    /// Pack into the unit square (with the default margin) or not.
    SetPacking(bool),
    SetPatternScale(f32),
    SetPatternColors([[u8; 3]; 2]),
    SetOverlays(Overlays),
    /// A heatmap range shared by every method, or `None` for automatic.
    SetFixedRange(Option<(f64, f64)>),
    /// Open a lesson (by name) on its first figure.
    OpenLesson(&'static str),
    /// Show figure N of the open lesson.
    ShowFigure(usize),
    /// Show kept iterate N of the last run in both views (`None`: the result), playing on
    /// from it or not.
    ScrubTo(Option<usize>, bool),
    /// Show Tissot's indicatrices with these options, or hide them.
    SetTissot(Option<crate::distortion::tissot::TissotOptions>),
    /// Keep the layout shown as A, to compare the layouts that follow (B) with it.
    KeepAsA,
    /// End the comparison.
    StopComparing,
    /// Brush the histogram's bins, first to last (inclusive); `None` ends the brush.
    Brush(Option<(usize, usize)>),
    /// The seam brush: toggle one edge.
    ToggleSeam(u32),
    /// The seam brush: paint (or erase) the shortest edge path between two vertices.
    PaintSeams {
        from: u32,
        to: u32,
        erase: bool,
    },
    /// The pin tool: pin or unpin a vertex.
    TogglePin(crate::mesh::VertexId),
    OpenSession,
    SaveSession,
    /// Save the mesh with its UVs at this path (what Save as picked).
    SaveTo(PathBuf),
    /// Export the UV layout as a PNG at this path.
    ExportPngTo(PathBuf),
    /// Save the session at this path.
    SaveSessionTo(PathBuf),
    /// Save over the opened mesh, confirmed (a copy of the original is kept the first time).
    SaveOverSource,
    /// Back to the UV panel taking half of the views (after the window was resized small).
    ResetSplit,
    /// Island selection (view state, not undone).
    SelectAll,
    SelectNone,
    SelectInvert,
    /// The island under the pointer, added to the selection.
    SelectLinked,
    /// The next drag in the UV panel selects the islands it boxes.
    BoxSelect,
    /// Move, turn, scale or mirror the selected islands with the pointer or typed values.
    StartTransform(TransformKind),
    /// The selected islands carried by this map of the UV plane (what a transform ends in).
    TransformIslands(crate::unwrap::island_moves::Affine2),
    /// Pack the selected islands again (all, with none selected): their moves are dropped.
    PackIslands,
    /// The opened file's own UVs kept as they are, each island held where it lies.
    UseFileUvs,
    /// Join the selected islands along the seams they share.
    StitchIslands,
    /// Scale the selected islands (all, with none selected) to one texel density.
    AverageIslandScale,
    /// Pin the selected vertices where they are shown (true), or unpin them.
    PinSelected(bool),
    /// Whether clicks and boxes select vertices, edges, faces or islands.
    SetSelectMode(super::face_selection::SelectMode),
    /// The selection grown by the faces around it, or shrunk by its border.
    GrowSelection,
    ShrinkSelection,
    /// Seams along the border of the selected faces: they become an island of their own.
    SplitSelection,
    /// U: the menu of methods to unwrap the selection with, at the pointer.
    UnwrapMenu,
    /// Unwrap the selected faces (all, with none selected) with this method; the rest keep
    /// their UVs.
    Unwrap(Method),
    /// Ctrl+E: the seam menu at the pointer.
    SeamMenu,
    /// Mark or clear seams on the selected edges, or mark the islands' borders.
    EditSeams(super::edge_selection::SeamEdit),
    /// Seam and pin edits solved at once, or waiting for U.
    SetLiveUnwrap(bool),
    /// Shift+W: the align menu at the pointer.
    AlignMenu,
    /// Align the selected islands, or straighten the selected edges.
    Align(super::align::AlignKind),
}

impl Command {
    pub fn label(&self) -> String {
        match self {
            Command::Open => "Open…".into(),
            Command::OpenPath(path) => path.display().to_string(),
            Command::Save => "Save".into(),
            Command::SaveAs => "Save as…".into(),
            Command::ExportLayoutPng => "Export UV layout as PNG…".into(),
            Command::Quit => "Quit".into(),
            Command::Undo => "Undo".into(),
            Command::Redo => "Redo".into(),
            Command::SetMethod(method) => method.label().into(),
            Command::SetIterative(_) => "Iteration options".into(),
            Command::StopIterating => "Stop".into(),
            Command::CancelSolve => "Cancel".into(),
            Command::SetShading(shading) => shading.label().into(),
            Command::SetMeasure(measure) => measure.name().into(),
            Command::FrameAll => "Frame all".into(),
            Command::ToggleWireframe => "Wireframe".into(),
            Command::SetTool(tool) => tool.label().into(),
            Command::SeamsFromSharp(angle) => format!("Seams from sharp edges (> {angle:.0}°)"),
            Command::ClearSeams => "Clear seams".into(),
            Command::CutToDisk => "Automatic: cut to disks".into(),
            Command::SegmentCharts => "Automatic: segment into charts".into(),
            Command::ClearPins => "Clear pins".into(),
            Command::SetSharpAngle(angle) => format!("Sharp-edge angle {angle:.0}°"),
            Command::SetDistortionBudget(budget) => format!("Distortion budget {budget:.3}"),
            Command::SetHullFill(fill) => format!("Hull fill for packing {fill:.2}"),
            Command::SetBoundary(shape) => {
                format!("Boundary: {}", crate::choice::Choice::name(*shape))
            }
            Command::SetSpacing(spacing) => {
                format!("Spacing: {}", crate::choice::Choice::name(*spacing))
            }
            Command::SetPacking(true) => "Pack into the unit square".into(),
            Command::SetPacking(false) => "Do not pack".into(),
            Command::SetPatternScale(_) => "Pattern scale".into(),
            Command::SetPatternColors(_) => "Pattern colours".into(),
            Command::SetOverlays(_) => "Overlays".into(),
            Command::SetFixedRange(Some(_)) => "Fixed colour range".into(),
            Command::SetFixedRange(None) => "Automatic colour range".into(),
            Command::Brush(Some((a, b))) => format!("Brush histogram bins {a} to {b}"),
            Command::Brush(None) => "Clear the histogram brush".into(),
            Command::OpenLesson(name) => crate::lessons::title(name).into(),
            Command::ShowFigure(k) => format!("Show figure {}", k + 1),
            Command::ScrubTo(Some(i), _) => format!("Show iterate {i}"),
            Command::ScrubTo(None, _) => "Show the result".into(),
            Command::SetTissot(Some(_)) => "Tissot's indicatrices".into(),
            Command::SetTissot(None) => "Hide Tissot's indicatrices".into(),
            Command::KeepAsA => "Compare: keep this layout as A".into(),
            Command::StopComparing => "Stop comparing".into(),
            Command::ToggleSeam(edge) => format!("Toggle seam on edge {edge}"),
            Command::PaintSeams { erase: false, .. } => "Paint seams".into(),
            Command::PaintSeams { erase: true, .. } => "Erase seams".into(),
            Command::TogglePin(vertex) => format!("Toggle pin on vertex {vertex}"),
            Command::OpenSession => "Open session…".into(),
            Command::SaveSession => "Save session…".into(),
            Command::SaveTo(path) => format!("Save as {}", path.display()),
            Command::ExportPngTo(path) => format!("Export the UV layout to {}", path.display()),
            Command::SaveSessionTo(path) => format!("Save the session as {}", path.display()),
            Command::SaveOverSource => "Overwrite the opened mesh".into(),
            Command::ResetSplit => "Reset the split between the views".into(),
            other => other.editing_label(),
        }
    }

    /// The labels of the selection, island, seam and unwrap commands.
    fn editing_label(&self) -> String {
        match self {
            Command::SelectAll => "Select all islands".into(),
            Command::SelectNone => "Select none".into(),
            Command::SelectInvert => "Invert the selection".into(),
            Command::SelectLinked => "Select the island under the pointer".into(),
            Command::BoxSelect => "Box select (drag in the UV panel)".into(),
            Command::StartTransform(kind) => kind.label().into(),
            Command::TransformIslands(_) => "Transform islands".into(),
            Command::PackIslands => "Pack islands (the selected, or all)".into(),
            Command::UseFileUvs => "Use the file's UVs".into(),
            Command::StitchIslands => "Stitch the selected islands".into(),
            Command::AverageIslandScale => "Average the islands' scale (texel density)".into(),
            Command::SetSelectMode(mode) => mode.label().into(),
            Command::PinSelected(true) => "Pin the selected vertices".into(),
            Command::PinSelected(false) => "Unpin the selected vertices".into(),
            Command::GrowSelection => "Grow the selection".into(),
            Command::ShrinkSelection => "Shrink the selection".into(),
            Command::SplitSelection => "Split the selected faces into an island".into(),
            Command::UnwrapMenu => "Unwrap selected…".into(),
            Command::Unwrap(method) => format!("Unwrap selected: {}", method.label()),
            Command::SeamMenu => "Seams…".into(),
            Command::EditSeams(edit) => edit.label().into(),
            Command::SetLiveUnwrap(true) => "Live unwrap".into(),
            Command::SetLiveUnwrap(false) => "Live unwrap off".into(),
            Command::AlignMenu => "Align…".into(),
            Command::Align(kind) => kind.label().into(),
            // label() names every other command.
            other => format!("{other:?}"),
        }
    }

    /// A shorter label for buttons in the side panel.
    pub fn short_label(&self) -> String {
        match self {
            Command::CutToDisk => "Cut to disks".into(),
            Command::SegmentCharts => "Segment".into(),
            other => other.label(),
        }
    }

    /// What the command does, for tooltips.
    pub fn tooltip(&self) -> String {
        match self {
            Command::CutToDisk => "Only the cuts needed to flatten".into(),
            Command::SegmentCharts => "Automatic charts".into(),
            Command::ClearSeams => "Remove every seam".into(),
            Command::SeamsFromSharp(_) => "Seams on every edge sharper than the angle".into(),
            Command::ClearPins => "Remove every pin".into(),
            Command::ResetSplit => "The UV panel back to half of the views".into(),
            Command::KeepAsA => "Keep the layout shown as A, above the views. Change the method, \
                its options, the seams or the pins: the new layout (B) is compared with A on one \
                colour range, with their difference ln(B / A) and both summaries in one table."
                .into(),
            Command::StopIterating => {
                "End the iterations here and keep the iterate reached (Esc)".into()
            }
            Command::CancelSolve => {
                "Abandon this solve; the layout shown stays until a setting changes".into()
            }
            other => other.label(),
        }
    }

    /// Blender's key for the command (the keymap may bind another).
    pub fn default_shortcut(&self) -> Option<egui::KeyboardShortcut> {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let key = |modifiers, key| Some(KeyboardShortcut::new(modifiers, key));
        match self {
            Command::Open => key(Modifiers::COMMAND, Key::O),
            Command::Save => key(Modifiers::COMMAND, Key::S),
            Command::SaveAs => key(Modifiers::COMMAND | Modifiers::SHIFT, Key::S),
            Command::Quit => key(Modifiers::COMMAND, Key::Q),
            Command::Undo => key(Modifiers::COMMAND, Key::Z),
            Command::Redo => key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z),
            Command::FrameAll => key(Modifiers::NONE, Key::F),
            Command::ToggleWireframe => key(Modifiers::NONE, Key::W),
            Command::SetTool(Tool::Navigate) => key(Modifiers::NONE, Key::N),
            Command::SetTool(Tool::Seams) => key(Modifiers::NONE, Key::S),
            Command::SetTool(Tool::Pins) => key(Modifiers::NONE, Key::P),
            Command::StopIterating => key(Modifiers::NONE, Key::Escape),
            Command::SelectAll => key(Modifiers::NONE, Key::A),
            Command::SelectNone => key(Modifiers::ALT, Key::A),
            Command::SelectInvert => key(Modifiers::COMMAND, Key::I),
            Command::SelectLinked => key(Modifiers::NONE, Key::L),
            Command::BoxSelect => key(Modifiers::NONE, Key::B),
            Command::StartTransform(kind) => key(kind.modifiers(), kind.key()),
            Command::PackIslands => key(Modifiers::COMMAND, Key::P),
            Command::StitchIslands => key(Modifiers::NONE, Key::V),
            Command::AverageIslandScale => key(Modifiers::COMMAND, Key::A),
            Command::SetSelectMode(SelectMode::Vertices) => key(Modifiers::NONE, Key::Num1),
            Command::SetSelectMode(SelectMode::Edges) => key(Modifiers::NONE, Key::Num2),
            Command::SetSelectMode(SelectMode::Faces) => key(Modifiers::NONE, Key::Num3),
            Command::SetSelectMode(SelectMode::Islands) => key(Modifiers::NONE, Key::Num4),
            Command::GrowSelection => key(Modifiers::COMMAND, Key::Equals),
            Command::ShrinkSelection => key(Modifiers::COMMAND, Key::Minus),
            Command::SplitSelection => key(Modifiers::NONE, Key::Y),
            Command::PinSelected(true) => key(Modifiers::SHIFT, Key::P),
            Command::PinSelected(false) => key(Modifiers::ALT, Key::P),
            Command::UnwrapMenu => key(Modifiers::NONE, Key::U),
            Command::SeamMenu => key(Modifiers::COMMAND, Key::E),
            Command::AlignMenu => key(Modifiers::SHIFT, Key::W),
            _ => None,
        }
    }

    /// The command's name in the keymap file, for the commands with a shortcut.
    pub fn key_name(&self) -> Option<&'static str> {
        Some(match self {
            Command::Open => "open",
            Command::Save => "save",
            Command::SaveAs => "save-as",
            Command::Quit => "quit",
            Command::Undo => "undo",
            Command::Redo => "redo",
            Command::FrameAll => "frame-all",
            Command::ToggleWireframe => "wireframe",
            Command::SetTool(Tool::Navigate) => "navigate",
            Command::SetTool(Tool::Seams) => "seam-brush",
            Command::SetTool(Tool::Pins) => "pins",
            Command::StopIterating => "stop",
            Command::SelectAll => "select-all",
            Command::SelectNone => "select-none",
            Command::SelectInvert => "select-invert",
            Command::SelectLinked => "select-linked",
            Command::BoxSelect => "box-select",
            Command::StartTransform(TransformKind::Grab) => "grab",
            Command::StartTransform(TransformKind::Rotate) => "rotate",
            Command::StartTransform(TransformKind::Scale) => "scale",
            Command::StartTransform(TransformKind::Mirror) => "mirror",
            Command::PackIslands => "pack",
            Command::StitchIslands => "stitch",
            Command::AverageIslandScale => "average-scale",
            Command::SetSelectMode(SelectMode::Vertices) => "vertex-mode",
            Command::SetSelectMode(SelectMode::Edges) => "edge-mode",
            Command::SetSelectMode(SelectMode::Faces) => "face-mode",
            Command::SetSelectMode(SelectMode::Islands) => "island-mode",
            Command::GrowSelection => "grow",
            Command::ShrinkSelection => "shrink",
            Command::SplitSelection => "split",
            Command::PinSelected(true) => "pin-selected",
            Command::PinSelected(false) => "unpin-selected",
            Command::UnwrapMenu => "unwrap",
            Command::SeamMenu => "seam-menu",
            Command::AlignMenu => "align-menu",
            _ => return None,
        })
    }

    /// The commands with a shortcut, for the key handler and the help window.
    pub fn with_shortcuts() -> Vec<Command> {
        vec![
            Command::Open,
            Command::Save,
            Command::SaveAs,
            Command::Quit,
            Command::Undo,
            Command::Redo,
            Command::FrameAll,
            Command::ToggleWireframe,
            Command::SetTool(Tool::Navigate),
            Command::SetTool(Tool::Seams),
            Command::SetTool(Tool::Pins),
            Command::StopIterating,
            Command::SelectAll,
            Command::SelectNone,
            Command::SelectInvert,
            Command::SelectLinked,
            Command::BoxSelect,
            Command::StartTransform(TransformKind::Grab),
            Command::StartTransform(TransformKind::Rotate),
            Command::StartTransform(TransformKind::Scale),
            Command::StartTransform(TransformKind::Mirror),
            Command::PackIslands,
            Command::StitchIslands,
            Command::AverageIslandScale,
            Command::SetSelectMode(SelectMode::Vertices),
            Command::SetSelectMode(SelectMode::Edges),
            Command::SetSelectMode(SelectMode::Faces),
            Command::SetSelectMode(SelectMode::Islands),
            Command::GrowSelection,
            Command::ShrinkSelection,
            Command::SplitSelection,
            Command::PinSelected(true),
            Command::PinSelected(false),
            Command::UnwrapMenu,
            Command::SeamMenu,
            Command::AlignMenu,
        ]
    }
}
