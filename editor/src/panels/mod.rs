//! The editor's panels, each named as the window shows it. A panel draws from what it is
//! given and hands back [`Command`](crate::command::Command)s; state it needs between
//! frames (text being typed) it owns.

pub mod close_prompt;
pub mod conflict;
pub mod diagnostics;
pub mod forms;
pub mod graph_panel;
pub mod preview_panel;
pub mod recovery;
pub mod scene;
pub mod species_list;
pub mod toolbar;
