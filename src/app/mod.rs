//! The desktop app (eframe). Until the editor issue lands this is a viewer: the mesh, shaded
//! and orbitable, beside its topology and validation findings.

mod mesh_view;

use std::path::PathBuf;

use crate::mesh::{SurfaceWithAttributes, Topology, ValidationReport};

/// The mesh that opens when no file is given: a mug modelled for uvlab (see assets/README.md).
pub const DEFAULT_MESH_OBJ: &[u8] = include_bytes!("../../assets/mug.obj");
pub const DEFAULT_MESH_NAME: &str = "mug.obj (built in)";

/// A mesh as the app holds it: the loaded surface and what is derived from it.
pub struct Document {
    pub name: String,
    pub surface: SurfaceWithAttributes,
    pub topology: Topology,
    pub report: ValidationReport,
}

impl Document {
    pub fn new(name: String, surface: SurfaceWithAttributes) -> Self {
        let topology = Topology::build(&surface.mesh);
        let report = ValidationReport::check(&surface.mesh, &topology);
        Self {
            name,
            surface,
            topology,
            report,
        }
    }

    pub fn default_mesh() -> Self {
        let surface = crate::io::obj_from_bytes(DEFAULT_MESH_OBJ)
            .expect("the embedded default mesh is valid OBJ (checked by a test)");
        Self::new(DEFAULT_MESH_NAME.to_string(), surface)
    }
}

pub struct UvlabApp {
    document: Document,
    view: mesh_view::MeshView,
}

impl UvlabApp {
    pub fn new(document: Document) -> Self {
        let view = mesh_view::MeshView::framing(&document.surface.mesh);
        Self { document, view }
    }
}

impl eframe::App for UvlabApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::Panel::left("info")
            .default_size(280.0)
            .show(ui, |ui| {
                info_panel(ui, &self.document);
            });
        egui::CentralPanel::default().show(ui, |ui| {
            self.view.show(ui, &self.document.surface.mesh);
        });
    }
}

fn info_panel(ui: &mut egui::Ui, document: &Document) {
    let mesh = &document.surface.mesh;
    let topology = &document.topology;
    ui.heading(&document.name);
    egui::Grid::new("counts").num_columns(2).show(ui, |ui| {
        let mut row = |label: &str, value: String| {
            ui.label(label);
            ui.label(value);
            ui.end_row();
        };
        row("Vertices", mesh.vertex_count().to_string());
        row("Faces", mesh.face_count().to_string());
        row("Edges", topology.edges.len().to_string());
        row("Components", topology.components.len().to_string());
        row("Boundary loops", topology.boundary_loops.len().to_string());
        row(
            "Euler characteristic",
            topology.euler_characteristic().to_string(),
        );
        row("Genus", topology.genus().to_string());
        row(
            "UVs",
            if document.surface.corner_uvs.is_some() {
                "yes"
            } else {
                "none"
            }
            .into(),
        );
    });
    ui.separator();
    for (i, c) in topology.components.iter().enumerate().take(20) {
        let shape = c.why_not_disk().unwrap_or_else(|| "a disk".to_string());
        ui.label(format!("Component {i}: {} faces; {shape}", c.faces));
    }
    ui.separator();
    let findings = document.report.findings();
    if findings.is_empty() {
        ui.label("No problems found.");
    }
    for finding in findings {
        ui.colored_label(ui.visuals().warn_fg_color, finding);
    }
    for warning in &document.surface.warnings {
        ui.colored_label(ui.visuals().warn_fg_color, warning);
    }
}

/// Starts the desktop app on `file`, or on the built-in mug.
pub fn run(file: Option<PathBuf>) -> anyhow::Result<()> {
    let document = match file {
        Some(path) => {
            let surface = crate::io::load(&path)?;
            Document::new(path.display().to_string(), surface)
        }
        None => Document::default_mesh(),
    };
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("uvlab")
            .with_inner_size([1280.0, 800.0]),
        ..Default::default()
    };
    eframe::run_native(
        "uvlab",
        options,
        Box::new(move |_cc| Ok(Box::new(UvlabApp::new(document)))),
    )
    .map_err(|e| anyhow::anyhow!("cannot start the window: {e}"))
}
