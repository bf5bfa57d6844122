//! The frame of every parent state, drawn around its children.

use std::collections::HashMap;

use egui::{Color32, Rect};

use super::NO_COLOUR;
use crate::layout;

/// A group's frame: where, and its parent's colour.
#[derive(Debug, Clone, Copy)]
pub(super) struct GroupFrame {
    pub(super) rect: Rect,
    pub(super) colour: Color32,
}

/// The frame of every parent state around its node and all its descendants' (as drawn
/// last frame), outermost first, so inner frames are painted over outer ones; in its
/// parent's colour.
pub(super) fn group_frames(
    nesting: &HashMap<String, String>,
    rects: &HashMap<String, Rect>,
    colours: &HashMap<String, Color32>,
) -> Vec<GroupFrame> {
    layout::frames(nesting, rects)
        .into_iter()
        .map(|(parent, rect)| GroupFrame {
            rect,
            colour: colours.get(&parent).copied().unwrap_or(NO_COLOUR),
        })
        .collect()
}
