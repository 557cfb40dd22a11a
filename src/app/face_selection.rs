//! Face selection, beside island selection (Blender's UV select modes: 1 vertices, 2 edges,
//! 3 faces, 4 islands):
//! a click or a box takes single faces, Ctrl+= grows the selection by the faces around its
//! vertices and Ctrl+− shrinks it by the faces on its border, and Y splits the selected faces
//! off into an island of their own (seams along the selection's border). The island tools
//! still carry whole islands: those with a selected face.

use super::UvlabApp;

/// What a click or a box selects.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SelectMode {
    /// Vertices (`super::vertex_selection`).
    Vertices,
    /// Edges, for seams (`super::edge_selection`).
    Edges,
    Faces,
    #[default]
    Islands,
}

impl SelectMode {
    pub fn label(self) -> &'static str {
        match self {
            SelectMode::Vertices => "Select vertices",
            SelectMode::Edges => "Select edges",
            SelectMode::Faces => "Select faces",
            SelectMode::Islands => "Select islands",
        }
    }
}

impl UvlabApp {
    /// A click on `face` in face mode: the face alone, or added or taken away with Shift.
    pub(super) fn click_face(&mut self, face: Option<u32>, extend: bool) {
        let faces = self.document.mesh.face_count();
        let mut selected = if extend {
            self.islands.selected.clone()
        } else {
            vec![false; faces]
        };
        selected.resize(faces, false);
        if let Some(f) = face {
            selected[f as usize] = !(extend && selected[f as usize]);
        }
        self.islands.selected = selected;
        self.refresh_selection();
    }

    /// Grows (or shrinks) the selection by one ring: with `grow`, every face with a vertex of a
    /// selected face joins; otherwise every selected face with a vertex of an unselected face
    /// leaves.
    pub(super) fn grow_selection(&mut self, grow: bool) {
        let mesh = &self.document.mesh;
        let mut selected = self.islands.selected.clone();
        selected.resize(mesh.face_count(), false);
        // A vertex is "touched" by the faces that grow (selected ones) or shrink (the others).
        let mut touched = vec![false; mesh.vertex_count()];
        for (f, tri) in mesh.triangles.iter().enumerate() {
            if selected[f] == grow {
                for &v in tri {
                    touched[v as usize] = true;
                }
            }
        }
        let next: Vec<bool> = mesh
            .triangles
            .iter()
            .enumerate()
            .map(|(f, tri)| {
                let near = tri.iter().any(|&v| touched[v as usize]);
                if grow {
                    selected[f] || near
                } else {
                    selected[f] && !near
                }
            })
            .collect();
        self.islands.selected = next;
        self.refresh_selection();
    }

    /// Y: seams along the border of the selected faces (edges between a selected face and an
    /// unselected one), so that the selection becomes an island of its own.
    pub(super) fn split_selection(&mut self) {
        let topology = self.document.topology.clone();
        let selected = self.islands.selected.clone();
        let is_selected = |f: u32| selected.get(f as usize).copied().unwrap_or(false);
        let border: Vec<u32> = (0..topology.edges.len() as u32)
            .filter(|&e| {
                let faces = topology.edge_faces(e);
                faces.iter().any(|&f| is_selected(f)) && faces.iter().any(|&f| !is_selected(f))
            })
            .collect();
        if border.is_empty() {
            self.status = "Split: select some faces of an island first (3 for face mode).".into();
            return;
        }
        let count = border.len();
        let edges = self.editable_seams();
        for e in border {
            if let Err(i) = edges.binary_search(&e) {
                edges.insert(i, e);
            }
        }
        self.status = format!("Split along {count} edges.");
    }
}
