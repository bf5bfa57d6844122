//! Where the state graph's nodes go: a layered layout (states in columns by how many
//! transitions they are from the initial state, left to right as the wires run, `any`
//! first, a parent's children kept together below it, inside its frame), and the view
//! that fits every node in the canvas.

use std::collections::VecDeque;

use egui::emath::TSTransform;
use egui::{Pos2, Rect, Vec2, vec2};

use super::document::Layout;

/// Room for a node's header, and for each of its transition rows.
const HEADER: f32 = 70.0;
const ROW: f32 = 26.0;
/// Space between two nodes one under the other.
const GAP: f32 = 40.0;

/// The size a node of `rows` transitions takes on the canvas, at most (a little more
/// than the graph draws, so that what does not overlap here does not overlap there).
#[must_use]
pub fn node_size(rows: usize) -> Vec2 {
    #[expect(clippy::cast_precision_loss, reason = "a handful of rows")]
    let rows = rows as f32;
    vec2(300.0, HEADER + ROW * (rows + 1.0))
}

/// A state as the layout sees it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Node {
    /// Its name (`any` for the pseudo-state).
    pub name: String,
    /// Its transition rows.
    pub rows: usize,
    /// The state it is nested in, if any.
    pub parent: Option<String>,
    /// The child it enters first, when it is a parent.
    pub initial: Option<String>,
}

impl Node {
    /// A state at the top level.
    #[must_use]
    pub fn top(name: &str, rows: usize) -> Self {
        Self {
            name: name.to_owned(),
            rows,
            parent: None,
            initial: None,
        }
    }
}

/// How far out from its states the graph draws a group's frame. The layout leaves
/// twice this around a group, so the frames of neighbours never touch.
pub const GROUP_PAD: f32 = 16.0;
/// Space between two layers: room for the wires and their labels.
const LAYER_GAP: f32 = 110.0;

/// A layered layout of `nodes`, given the transitions `(from, to)` and the initial
/// state, left to right as the wires run (out of a state's right side, into the next
/// one's left): each top-level state, with everything nested in it as one block, in the
/// layer of its distance from the initial one (`any` first, unreachable ones last); the
/// states of a layer one under the other. A group is the parent's node at its top left
/// and its children in a column below it, indented, in the order they are reached from
/// its initial child, inside the room its frame needs.
#[must_use]
pub fn layered(nodes: &[Node], edges: &[(String, String)], initial: &str, aspect: f32) -> Layout {
    let nodes = &well_nested(nodes);
    let machine = Machine {
        nodes,
        edges,
        aspect: aspect.clamp(0.2, 5.0),
    };
    let tops: Vec<usize> = (0..nodes.len())
        .filter(|&i| nodes[i].parent.is_none())
        .collect();
    let start = machine.top_of(initial, None);
    let mut layout = Layout::new();
    for (name, at) in machine.level(&tops, start).places {
        layout.insert(name, [at.x.round(), at.y.round()]);
    }
    layout
}

/// `nodes` with every parent that is not a state, or that is part of a cycle of
/// parents, taken away (a file with errors still draws).
fn well_nested(nodes: &[Node]) -> Vec<Node> {
    let parent_of = |name: &str| {
        nodes
            .iter()
            .find(|n| n.name == name)
            .map(|n| n.parent.as_deref())
    };
    let reaches_top = |node: &Node| {
        let mut at = node.parent.as_deref();
        for _ in 0..nodes.len() {
            match at {
                None => return true,
                Some(p) => match parent_of(p) {
                    None => return false,
                    Some(up) => at = up,
                },
            }
        }
        false
    };
    nodes
        .iter()
        .map(|n| Node {
            parent: n.parent.clone().filter(|_| reaches_top(n)),
            ..n.clone()
        })
        .collect()
}

/// The states and transitions being laid out.
struct Machine<'a> {
    nodes: &'a [Node],
    edges: &'a [(String, String)],
    /// The canvas's width over its height.
    aspect: f32,
}

/// States laid out, relative to the top left corner of the room they take.
struct Block {
    size: Vec2,
    places: Vec<(String, Vec2)>,
}

impl Machine<'_> {
    fn index(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.name == name)
    }

    fn parent(&self, i: usize) -> Option<usize> {
        self.nodes[i].parent.as_deref().and_then(|p| self.index(p))
    }

    /// The state `name` is in (itself or an ancestor) whose parent is `level` (`None`:
    /// the top level), if it is in one.
    fn top_of(&self, name: &str, level: Option<usize>) -> Option<usize> {
        let mut at = self.index(name)?;
        loop {
            let up = self.parent(at);
            if up == level {
                return Some(at);
            }
            at = up?;
        }
    }

    /// The layer of each of `members` (siblings): `any` 0, then how many transitions
    /// from `start` (a transition of a state inside a member, or of `any`, leaves from
    /// the member), unreachable ones after all others.
    fn ranks(&self, members: &[usize], start: Option<usize>) -> Vec<usize> {
        let level = members.first().and_then(|&m| self.parent(m));
        let mut rank: Vec<Option<usize>> = vec![None; members.len()];
        let slot = |i: usize| members.iter().position(|&m| m == i);
        let mut queue = VecDeque::new();
        if let Some(s) = start.and_then(slot) {
            rank[s] = Some(1);
            queue.push_back(s);
        }
        while let Some(s) = queue.pop_front() {
            let next: Vec<usize> = self
                .edges
                .iter()
                .filter(|(f, _)| f == "any" || self.top_of(f, level) == Some(members[s]))
                .filter_map(|(_, to)| self.top_of(to, level).and_then(slot))
                .collect();
            for t in next {
                if rank[t].is_none() {
                    rank[t] = Some(rank[s].unwrap_or(0) + 1);
                    queue.push_back(t);
                }
            }
        }
        let last = rank.iter().flatten().max().map_or(1, |r| r + 1);
        members
            .iter()
            .zip(&rank)
            .map(|(&m, r)| match r {
                _ if self.nodes[m].name == "any" => 0,
                Some(r) => *r,
                None => last,
            })
            .collect()
    }

    /// The top level: its states in layers left to right, those of a layer one under
    /// the other; the layers wrapped into rows, as many a row as shows them largest in a
    /// canvas of the machine's aspect.
    fn level(&self, members: &[usize], start: Option<usize>) -> Block {
        let rank = self.ranks(members, start);
        let columns: Vec<Block> = (0..=rank.iter().copied().max().unwrap_or(0))
            .map(|layer| {
                let in_layer: Vec<usize> = members
                    .iter()
                    .zip(&rank)
                    .filter(|(_, r)| **r == layer)
                    .map(|(&m, _)| m)
                    .collect();
                self.column(&in_layer)
            })
            .filter(|c| !c.places.is_empty())
            .collect();
        let size_with = |per_row: usize| {
            columns.chunks(per_row).fold(Vec2::ZERO, |size, row| {
                let width = row.iter().map(|c| c.size.x + LAYER_GAP).sum::<f32>() - LAYER_GAP;
                let height = row.iter().map(|c| c.size.y).fold(0.0, f32::max);
                vec2(size.x.max(width), size.y + height + LAYER_GAP)
            }) - vec2(0.0, LAYER_GAP)
        };
        let scale = |size: Vec2| (self.aspect / size.x.max(1.0)).min(1.0 / size.y.max(1.0));
        // The most layers a row among those that show the machine largest.
        let per_row = (1..=columns.len().max(1))
            .max_by(|&a, &b| scale(size_with(a)).total_cmp(&scale(size_with(b))))
            .unwrap_or(1);
        let mut places = Vec::new();
        let mut y = 0.0;
        for row in columns.chunks(per_row) {
            let mut x = 0.0;
            let mut height: f32 = 0.0;
            for c in row {
                places.extend(c.places.iter().map(|(n, at)| (n.clone(), *at + vec2(x, y))));
                x += c.size.x + LAYER_GAP;
                height = height.max(c.size.y);
            }
            y += height + LAYER_GAP;
        }
        Block {
            size: size_with(per_row),
            places,
        }
    }

    /// `members` one under the other, in the order given.
    fn column(&self, members: &[usize]) -> Block {
        let mut places = Vec::new();
        let (mut y, mut width): (f32, f32) = (0.0, 0.0);
        for &m in members {
            let b = self.block(m);
            places.extend(b.places.into_iter().map(|(n, at)| (n, at + vec2(0.0, y))));
            y += b.size.y + GAP;
            width = width.max(b.size.x);
        }
        Block {
            size: vec2(width, (y - GAP).max(0.0)),
            places,
        }
    }

    /// The block of `nodes[i]`: its node alone, or its group (the parent's node at the
    /// top left, its children's level below it, the frame's room around).
    fn block(&self, i: usize) -> Block {
        let node = &self.nodes[i];
        let own = node_size(node.rows);
        let children: Vec<usize> = (0..self.nodes.len())
            .filter(|&c| self.parent(c) == Some(i))
            .collect();
        if children.is_empty() {
            return Block {
                size: own,
                places: vec![(node.name.clone(), Vec2::ZERO)],
            };
        }
        let pad = GROUP_PAD * 2.0;
        let initial = node
            .initial
            .as_deref()
            .and_then(|s| self.top_of(s, Some(i)));
        // Children in a column under their parent, indented, in the order they are
        // reached from the initial child.
        let rank = self.ranks(&children, initial.or(children.first().copied()));
        let mut order: Vec<(usize, usize)> = rank.into_iter().zip(children).collect();
        order.sort_unstable();
        let ordered: Vec<usize> = order.into_iter().map(|(_, c)| c).collect();
        let inner = self.column(&ordered);
        let below = vec2(pad, pad + own.y + GAP);
        let mut places = vec![(node.name.clone(), vec2(pad, pad))];
        places.extend(inner.places.into_iter().map(|(n, at)| (n, at + below)));
        Block {
            size: vec2(
                own.x.max(inner.size.x) + 2.0 * pad,
                below.y + inner.size.y + pad,
            ),
            places,
        }
    }
}

/// The smallest scale a fit (and the user's zoom) goes to.
pub const MIN_SCALE: f32 = 0.05;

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
        .clamp(MIN_SCALE, 1.0);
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
