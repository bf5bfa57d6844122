//! Where the state graph's nodes go: a layered layout (states in rows by how many
//! transitions they are from the initial state, `any` at the top; the canvas beside the
//! preview is taller than it is wide), and the view that fits every node in the canvas.

use std::collections::{HashMap, VecDeque};

use egui::emath::TSTransform;
use egui::{Pos2, Rect, Vec2, vec2};

use super::document::Layout;

/// Room for a node's header, and for each of its transition rows.
const HEADER: f32 = 70.0;
const ROW: f32 = 26.0;
/// Space between two nodes, and between two layers.
const GAP: f32 = 40.0;

/// The size a node of `rows` transitions takes on the canvas, at most (a little more
/// than the graph draws, so that what does not overlap here does not overlap there).
#[must_use]
pub fn node_size(rows: usize) -> Vec2 {
    #[expect(clippy::cast_precision_loss, reason = "a handful of rows")]
    let rows = rows as f32;
    vec2(300.0, HEADER + ROW * (rows + 1.0))
}

/// A layered layout of `states` (each with its number of transition rows), given the
/// transitions `(from, to)` and the initial state: each state in the layer of its
/// distance from the initial one (unreachable ones last, `any` first), layers top to
/// bottom, the states of a layer side by side and centred.
#[must_use]
pub fn layered(states: &[(String, usize)], edges: &[(String, String)], initial: &str) -> Layout {
    let index: HashMap<&str, usize> = states
        .iter()
        .enumerate()
        .map(|(i, (s, _))| (s.as_str(), i))
        .collect();
    let mut column = vec![usize::MAX; states.len()];
    let mut queue = VecDeque::new();
    if let Some(&start) = index.get(initial) {
        column[start] = 1;
        queue.push_back(start);
    }
    while let Some(s) = queue.pop_front() {
        for (from, to) in edges {
            let (Some(&f), Some(&t)) = (index.get(from.as_str()), index.get(to.as_str())) else {
                continue;
            };
            if f == s && column[t] == usize::MAX {
                column[t] = column[s] + 1;
                queue.push_back(t);
            }
        }
    }
    let last = column
        .iter()
        .filter(|&&c| c != usize::MAX)
        .max()
        .copied()
        .unwrap_or(1)
        + 1;
    for (c, (name, _)) in column.iter_mut().zip(states) {
        if name == "any" {
            *c = 0;
        } else if *c == usize::MAX {
            // Reached only through `any` (or not at all): a column of their own.
            *c = last;
        }
    }
    let mut layout = Layout::new();
    let mut y = 0.0;
    for layer in 0..=last {
        let members: Vec<usize> = (0..states.len()).filter(|&i| column[i] == layer).collect();
        if members.is_empty() {
            continue;
        }
        let width = node_size(0).x + GAP;
        #[expect(clippy::cast_precision_loss, reason = "a handful of states a layer")]
        let mut x = -(members.len() as f32) * width / 2.0;
        let mut tallest: f32 = 0.0;
        for i in members {
            layout.insert(states[i].0.clone(), [x.round(), y]);
            tallest = tallest.max(node_size(states[i].1).y);
            x += width;
        }
        y += (tallest + GAP).round();
    }
    layout
}

/// The transform from graph to screen that shows every rect of `nodes` inside `view`,
/// with a margin, no larger than life.
#[must_use]
pub fn fit(nodes: &[Rect], view: Rect) -> TSTransform {
    let Some(bounds) = nodes.iter().copied().reduce(Rect::union) else {
        return TSTransform::IDENTITY;
    };
    let area = view.shrink(24.0);
    let scale = (area.width() / bounds.width().max(1.0))
        .min(area.height() / bounds.height().max(1.0))
        .clamp(0.05, 1.0);
    TSTransform {
        scaling: scale,
        translation: area.center().to_vec2() - bounds.center().to_vec2() * scale,
    }
}

/// The rect of a node placed at `at` with `rows` transition rows.
#[must_use]
pub fn node_rect(at: [f32; 2], rows: usize) -> Rect {
    Rect::from_min_size(Pos2::new(at[0], at[1]), node_size(rows))
}

/// A free spot near `wanted` for a new node of `rows` rows: the first, going down, that
/// overlaps no node of `layout` (whose row counts `rows_of` gives).
#[must_use]
pub fn free_spot(
    layout: &Layout,
    rows_of: impl Fn(&str) -> usize,
    wanted: Pos2,
    rows: usize,
) -> [f32; 2] {
    let mut at = wanted;
    for _ in 0..200 {
        let rect = node_rect([at.x, at.y], rows).expand(GAP / 2.0);
        let clash = layout
            .iter()
            .any(|(name, &p)| node_rect(p, rows_of(name)).intersects(rect));
        if !clash {
            break;
        }
        at += vec2(0.0, node_size(rows).y + GAP);
    }
    [at.x.round(), at.y.round()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn fit_puts_every_node_inside_the_view() {
        let nodes = [
            node_rect([-2000.0, -900.0], 3),
            node_rect([1500.0, 2000.0], 1),
        ];
        let view = Rect::from_min_size(pos2(100.0, 50.0), vec2(500.0, 300.0));
        let t = fit(&nodes, view);
        for n in nodes {
            let on_screen = Rect::from_min_max(t * n.min, t * n.max);
            assert!(view.contains_rect(on_screen), "{on_screen:?} in {view:?}");
        }
    }
}
