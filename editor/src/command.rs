//! What a panel asks the editor to do. Panels draw from the documents and the preview
//! and hand back commands; the app carries them out, so no panel reaches into another's
//! state or into the app.

use crate::edit::Edit;

/// Which side of a conflict a clash is settled with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The editor's text.
    Mine,
    /// The file on disk.
    Disk,
}

/// A request from a panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// An edit of the current species file.
    Edit(Edit),
    /// Write the current species file.
    Save,
    /// Undo in the current document.
    Undo,
    /// Redo in the current document.
    Redo,
    /// Open the species with this file stem.
    SelectSpecies(String),
    /// Make a species file from the document at `template`, named `name`.
    CreateSpecies {
        /// The new species' name.
        name: String,
        /// The index of the document it copies.
        template: usize,
    },
    /// Select a state of the current graph (its form opens).
    SelectState(String),
    /// Set the count of the scene's population `index`.
    SetPopulation {
        /// The population.
        index: usize,
        /// Its new count.
        count: u32,
    },
    /// Write the scene's pending populations (a species made while it could not be
    /// written).
    SaveScene,
    /// Show the field or state that holds this key.
    GoTo(String),
    /// Lay the current graph out again for a canvas of this aspect.
    AutoLayout(f32),
    /// Settle clash `index` of the current document's conflict with `side`.
    Resolve {
        /// The clash.
        index: usize,
        /// Whose text it keeps.
        side: Side,
    },
    /// Settle every clash of the current document's conflict with `side`.
    ResolveAll(Side),
    /// Recover the current document's journal (its text becomes the unsaved edit).
    Recover,
    /// Throw the current document's journal away.
    DiscardRecovery,
    /// Show this on the status line.
    Say(String),
}
