//! Live unwrap with packing on: a seam or pin edit holds every island it did not touch where
//! it is shown, and the packer places only the new pieces, at the held islands' texel density,
//! in the room left (smaller only where they do not fit; `pack::pack_keeping`). So a seam
//! stroke changes the islands it cuts and nothing else, and packing the one or two new pieces
//! costs a placement, not the whole layout's search.
//!
//! The holds are island moves marked `held` (`unwrap::island_moves`): the session keeps them,
//! so a replay gives the same UVs. Edits that reshape every island (another method or its
//! options, automatic seams, packing on or off) drop them, and every island not placed by hand
//! is packed anew, as before. Ctrl+P packs anew too.
//!
//! What an edit touched is found against the settings the layout on screen was solved under,
//! not the settings before the edit: during a stroke the layout lags a frame or two behind,
//! and an island the stroke cut a frame ago is not held with its old placement.

use super::{Command, UvlabApp};
use crate::unwrap::island_moves::{IslandMove, naming_faces};
use crate::unwrap::{SeamChoice, Settings};

/// Which islands an edit reshapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum EditReach {
    /// Those its seams or pins touch: the others are held.
    SomeIslands,
    /// Every island (another method or its options, automatic seams, packing): holds go.
    EveryIsland,
    /// None: it places islands, or undoes.
    Placement,
}

impl EditReach {
    pub(super) fn of(command: &Command) -> Self {
        match command {
            Command::ToggleSeam(_)
            | Command::PaintSeams { .. }
            | Command::EditSeams(_)
            | Command::SplitSelection
            | Command::TogglePin(_)
            | Command::PinSelected(_) => EditReach::SomeIslands,
            Command::SetMethod(_)
            | Command::SetIterative(_)
            | Command::SetBoundary(_)
            | Command::SetSpacing(_)
            | Command::SetPacking(_)
            | Command::SeamsFromSharp(_)
            | Command::ClearSeams
            | Command::CutToDisk
            | Command::SegmentCharts => EditReach::EveryIsland,
            _ => EditReach::Placement,
        }
    }
}

impl UvlabApp {
    /// After a seam or pin edit, with live unwrap and packing on: every island of the layout
    /// shown that the edit does not touch is held where it is (islands moved by hand keep
    /// their moves), and the holds on touched islands are dropped.
    pub(super) fn hold_untouched_islands(&mut self) {
        if !self.unwrapping.live || self.settings.pack.is_none() {
            return;
        }
        let (Some(outcome), Some(shown)) = (&self.outcome, &self.shown_settings) else {
            return;
        };
        let SeamChoice::Edges { edges: after } = &self.settings.seams else {
            return;
        };
        // Only seams and pins may differ from what was solved: otherwise every island changes.
        let same_but_edits = Settings {
            seams: shown.seams.clone(),
            pins: shown.pins.clone(),
            moves: shown.moves.clone(),
            ..self.settings.clone()
        };
        if same_but_edits != *shown {
            return;
        }
        let layout = &outcome.layout;
        let topology = &self.document.topology;
        // The seams solved: the user's, or the layout's where they were automatic (an edit
        // makes those the user's).
        let before: &[u32] = match &shown.seams {
            SeamChoice::Edges { edges } => edges,
            _ => &outcome.seam_edges,
        };
        let mut touched = vec![false; layout.chart_count];
        for e in sorted_difference(before, after) {
            for &f in topology.edge_faces(e) {
                touched[layout.face_chart[f as usize] as usize] = true;
            }
        }
        type Pins = [crate::param::Pin<crate::mesh::VertexId>];
        let changed = |pins: &'_ Pins, others: &'_ Pins| -> Vec<u32> {
            (pins.iter())
                .filter(|p| !others.iter().any(|q| q.vertex == p.vertex && q.uv == p.uv))
                .map(|p| p.vertex.0)
                .collect()
        };
        let mut changed_pins = changed(&self.settings.pins, &shown.pins);
        changed_pins.extend(changed(&shown.pins, &self.settings.pins));
        for v in changed_pins {
            if let Some(&f) = topology.vertex_faces(v).iter().min() {
                touched[layout.face_chart[f as usize] as usize] = true;
            }
        }
        // Nothing touched: the same charts pack to the same layout without holds.
        if !touched.contains(&true) {
            return;
        }
        let named = |m: &IslandMove| layout.face_chart.get(m.face as usize).map(|&c| c as usize);
        let mut moved = vec![false; layout.chart_count];
        let mut moves: Vec<IslandMove> = Vec::with_capacity(layout.chart_count);
        for m in &self.settings.moves {
            let Some(c) = named(m) else { continue };
            if !(m.held && touched[c]) {
                moved[c] = true;
                moves.push(*m);
            }
        }
        let pinned = crate::unwrap::pipeline::pinned_charts(self.settings.method, &outcome.charts);
        for (c, face) in naming_faces(layout).into_iter().enumerate() {
            let free = !touched[c] && !moved[c] && !pinned.get(c).copied().unwrap_or(false);
            if let (true, Some(&transform)) = (free, outcome.chart_placements.get(c)) {
                moves.push(IslandMove {
                    face,
                    transform,
                    held: true,
                });
            }
        }
        moves.sort_by_key(|m| m.face);
        self.settings.moves = moves;
    }

    /// After an edit that reshapes every island: the holds go, so the islands are packed anew.
    pub(super) fn drop_held_islands(&mut self) {
        self.settings.moves.retain(|m| !m.held);
    }
}

/// The elements in one of two sorted lists and not the other, in order.
fn sorted_difference(a: &[u32], b: &[u32]) -> Vec<u32> {
    use std::cmp::Ordering;
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].cmp(&b[j]) {
            Ordering::Less => {
                out.push(a[i]);
                i += 1;
            }
            Ordering::Greater => {
                out.push(b[j]);
                j += 1;
            }
            Ordering::Equal => (i, j) = (i + 1, j + 1),
        }
    }
    out.extend(&a[i..]);
    out.extend(&b[j..]);
    out
}
