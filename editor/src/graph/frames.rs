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
/// last frame), outermost first, so inner frames are painted over outer ones.
pub(super) fn group_frames(
    nesting: &HashMap<String, String>,
    rects: &HashMap<String, Rect>,
    colours: &HashMap<String, Color32>,
) -> Vec<GroupFrame> {
    // A frame reaches out further the more levels it holds.
    fn frame(
        name: &str,
        nesting: &HashMap<String, String>,
        rects: &HashMap<String, Rect>,
        depth: usize,
    ) -> Option<Rect> {
        let own = *rects.get(name)?;
        let inner = nesting
            .iter()
            .filter(|(_, p)| p.as_str() == name)
            .filter_map(|(child, _)| {
                (depth < 8).then(|| frame(child, nesting, rects, depth + 1))?
            })
            .fold(own, Rect::union);
        let has_children = nesting.values().any(|p| p == name);
        Some(if has_children {
            inner.expand(layout::GROUP_PAD)
        } else {
            own
        })
    }
    let mut parents: Vec<&String> = nesting.values().collect();
    parents.sort();
    parents.dedup();
    let depth = |name: &String| {
        std::iter::successors(Some(name), |n| nesting.get(*n))
            .take(9)
            .count()
    };
    parents.sort_by_key(|p| depth(p));
    parents
        .into_iter()
        .filter_map(|p| {
            Some(GroupFrame {
                rect: frame(p, nesting, rects, 0)?,
                colour: colours.get(p).copied().unwrap_or(NO_COLOUR),
            })
        })
        .collect()
}
