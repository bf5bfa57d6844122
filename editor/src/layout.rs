//! Where the state graph's nodes go: a layered layout (states in columns by how many
//! transitions they are from the initial state, left to right as the wires run, `any`
//! first, a parent's children kept together below it, inside its frame), and the view
//! that fits every node in the canvas.

use std::collections::{BTreeMap, HashMap};
use std::hash::BuildHasher;

use egui::emath::TSTransform;
use egui::{Pos2, Rect, Vec2, pos2, vec2};
use petgraph::stable_graph::{NodeIndex, StableDiGraph};
use rust_sugiyama::configure::{Config, CrossingMinimization};

use crate::route::{self, Wire};

/// Where each state's node sits on the graph canvas, kept beside the species file (not in
/// its comments) as `NAME.layout.json`.
pub type Layout = BTreeMap<String, [f32; 2]>;

/// Room for a node's header, and for each of its transition rows.
const HEADER: f32 = 70.0;
const ROW: f32 = 26.0;
/// Space between two nodes one under the other.
const GAP: f32 = 40.0;

/// A transition row's guard field is at least this wide, so that short guards line up.
pub const GUARD_FIELD: f32 = 150.0;
/// And at most this wide: a longer guard scrolls in its field (its hover shows it all).
pub const GUARD_FIELD_MAX: f32 = 360.0;
/// What a guard field takes beside its text: its margins and the cursor.
pub const GUARD_MARGIN: f32 = 12.0;
/// Room a guard's character takes at the theme's body size, at most (most of a guard's
/// glyphs take 5 to 7 points; `m` and `w` take 10).
const GUARD_CHAR: f32 = 8.0;

/// The width of the guard fields of a node whose longest guard is `chars` characters,
/// at most: the text and the field's margins, between [`GUARD_FIELD`] and
/// [`GUARD_FIELD_MAX`].
#[must_use]
pub fn guard_field_width(chars: usize) -> f32 {
    #[expect(clippy::cast_precision_loss, reason = "a guard's length")]
    let text = chars as f32 * GUARD_CHAR;
    (text + GUARD_MARGIN).clamp(GUARD_FIELD, GUARD_FIELD_MAX)
}

/// The size a node of `rows` transitions, whose longest guard is `guard_chars`
/// characters, takes on the canvas, at most (a little more than the graph draws, so that
/// what does not overlap here does not overlap there).
#[must_use]
pub fn node_size(rows: usize, guard_chars: usize) -> Vec2 {
    #[expect(clippy::cast_precision_loss, reason = "a handful of rows")]
    let rows = rows as f32;
    let wider = guard_field_width(guard_chars) - GUARD_FIELD;
    vec2(300.0 + wider, HEADER + ROW * (rows + 1.0))
}

/// A state as the layout sees it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Node {
    /// Its name (`any` for the pseudo-state).
    pub name: String,
    /// Its transition rows.
    pub rows: usize,
    /// How many characters the guard its rows are as wide as has: the graph draws every
    /// node of a species as wide as its longest guard, so that the nodes of a column
    /// line up and a long guard changes the layout's shape no more than it must.
    pub guard_chars: usize,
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
            guard_chars: 0,
            parent: None,
            initial: None,
        }
    }

    /// The size it takes on the canvas, at most ([`node_size`]).
    #[must_use]
    pub fn size(&self) -> Vec2 {
        node_size(self.rows, self.guard_chars)
    }
}

/// How far out from its states the graph draws a group's frame. The layout leaves
/// twice this around a group, so the frames of neighbours never touch.
pub const GROUP_PAD: f32 = 16.0;
/// Space between two layers: room for the wires and their labels.
const LAYER_GAP: f32 = 110.0;

/// A layered layout of `nodes`, given the transitions `(from, to)` and the initial
/// state, left to right as the wires run (out of a state's right side, into the next
/// one's left), for a canvas of `aspect` (width over height). Each level of nesting is
/// laid out by Sugiyama's method (cycle breaking, layers, crossing reduction,
/// coordinates), a parent with everything nested in it as one block: the parent's node
/// at its top left, its children's own layout below it, inside its frame. Of the
/// crossing reductions tried (median and barycentre, with and without transposing
/// neighbours), each with its layers wrapped into rows for canvases of the given shape
/// and of wider ones (fewer rows) down to one row, the one whose routed wires cross
/// least is kept, of those that show at least [`WRAP_SLACK`] as large on the canvas as
/// the largest would.
#[must_use]
pub fn layered(nodes: &[Node], edges: &[(String, String)], initial: &str, aspect: f32) -> Layout {
    let nodes = &well_nested(nodes);
    let aspect = aspect.clamp(0.2, 5.0);
    let tried = [
        (CrossingMinimization::Median, true),
        (CrossingMinimization::Barycenter, true),
        (CrossingMinimization::Barycenter, false),
    ];
    // The canvas's own shape first, so that of two that cross as often it is kept.
    let laid: Vec<(Layout, f32)> = [1.0, 1.5, 2.5, f32::INFINITY]
        .into_iter()
        .flat_map(|wider| {
            let machine = Machine {
                nodes,
                edges,
                aspect,
                row_aspect: aspect * wider,
            };
            tried.map(|(c, transpose)| {
                let layout = machine.layout(initial, &config(c, transpose));
                let scale = shown_scale(nodes, &layout, aspect);
                (layout, scale)
            })
        })
        .collect();
    let best = laid.iter().map(|(_, s)| *s).fold(0.0, f32::max);
    laid.into_iter()
        .filter(|(_, scale)| *scale >= best * WRAP_SLACK)
        .map(|(layout, _)| layout)
        .min_by_key(|layout| crossings_of(nodes, edges, layout))
        .unwrap_or_default()
}

/// How large a layout wrapped into fewer rows than the canvas's shape asks for must
/// show, against the largest, to be kept for crossing less: a row break turns wires
/// back across each other, which costs more than a little size (the graph's text is at
/// life size whatever the fit).
pub const WRAP_SLACK: f32 = 0.6;

/// How large `layout` shows on a canvas of `aspect` (against one of height 1).
fn shown_scale(nodes: &[Node], layout: &Layout, aspect: f32) -> f32 {
    let bounds = nodes
        .iter()
        .filter_map(|n| Some(node_rect(*layout.get(&n.name)?, n.size())))
        .reduce(Rect::union)
        .unwrap_or(Rect::from_min_size(Pos2::ZERO, Vec2::splat(1.0)));
    (aspect / bounds.width().max(1.0)).min(1.0 / bounds.height().max(1.0))
}

/// The plain barycentric layered layout for a canvas of `aspect`: Sugiyama's method with
/// the barycentre heuristic alone (no transposing), the yardstick [`layered`] is measured
/// against.
#[must_use]
pub fn plain_barycentric(
    nodes: &[Node],
    edges: &[(String, String)],
    initial: &str,
    aspect: f32,
) -> Layout {
    let nodes = &well_nested(nodes);
    let machine = Machine {
        nodes,
        edges,
        aspect: aspect.clamp(0.2, 5.0),
        row_aspect: aspect.clamp(0.2, 5.0),
    };
    machine.layout(initial, &config(CrossingMinimization::Barycenter, false))
}

/// The crate's settings for one way of reducing crossings.
fn config(c_minimization: CrossingMinimization, transpose: bool) -> Config {
    Config {
        vertex_spacing: 0.0,
        c_minimization,
        transpose,
        ..Config::default()
    }
}

/// What the wires of a layout are routed among: the nodes' rects, the parents' frames,
/// and the wires.
pub type Routing = (Vec<Rect>, Vec<Rect>, Vec<Wire>);

/// The nodes' rects, the parents' frames and the wires between the nodes in `layout`:
/// each transition leaves from its row's pin on its state's right side (the graph's
/// rows, in file order).
#[must_use]
pub fn wires_of(nodes: &[Node], edges: &[(String, String)], layout: &Layout) -> Routing {
    let rects: Vec<Rect> = nodes
        .iter()
        .map(|n| node_rect(layout.get(&n.name).copied().unwrap_or_default(), n.size()))
        .collect();
    let index = |name: &str| nodes.iter().position(|n| n.name == name);
    let mut row = vec![0usize; nodes.len()];
    let mut wires = Vec::new();
    for (edge, (f, t)) in edges.iter().enumerate() {
        let Some(source) = index(f) else { continue };
        let k = row[source];
        row[source] += 1;
        let Some(target) = index(t).filter(|&t| t != source) else {
            continue;
        };
        #[expect(clippy::cast_precision_loss, reason = "a handful of rows")]
        let y = rects[source].top() + HEADER + ROW * (k as f32 + 0.5);
        wires.push(Wire {
            from: pos2(rects[source].right(), y),
            source,
            target,
            edge,
            label: String::new(),
        });
    }
    let frames = frames_of(nodes, &rects);
    (rects, frames, wires)
}

/// The frame of every parent state (`nesting` maps a child to its parent) around its
/// node and all its descendants' (`rects`), each reaching out [`GROUP_PAD`] further than
/// the frames it holds; outermost first, so inner frames are painted over outer ones.
#[must_use]
pub fn frames<S: BuildHasher, T: BuildHasher>(
    nesting: &HashMap<String, String, S>,
    rects: &HashMap<String, Rect, T>,
) -> Vec<(String, Rect)> {
    fn frame<S: BuildHasher, T: BuildHasher>(
        name: &str,
        nesting: &HashMap<String, String, S>,
        rects: &HashMap<String, Rect, T>,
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
            inner.expand(GROUP_PAD)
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
        .filter_map(|p| Some((p.clone(), frame(p, nesting, rects, 0)?)))
        .collect()
}

/// The frames [`frames`] draws around the parents of `nodes`, whose rects are `rects`.
fn frames_of(nodes: &[Node], rects: &[Rect]) -> Vec<Rect> {
    let nesting: HashMap<String, String> = nodes
        .iter()
        .filter_map(|n| Some((n.name.clone(), n.parent.clone()?)))
        .collect();
    let rects: HashMap<String, Rect> = nodes
        .iter()
        .zip(rects)
        .map(|(n, r)| (n.name.clone(), *r))
        .collect();
    frames(&nesting, &rects)
        .into_iter()
        .map(|(_, r)| r)
        .collect()
}

/// How many times the routed wires of `layout` cross.
#[must_use]
pub fn crossings_of(nodes: &[Node], edges: &[(String, String)], layout: &Layout) -> usize {
    let (rects, frames, wires) = wires_of(nodes, edges, layout);
    route::crossings(&route::route(&rects, &frames, &wires, &|_| Vec2::ZERO))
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
    /// The shape of canvas layers running on too long are wrapped into rows for (wider
    /// than `aspect`: fewer rows; infinite: one row).
    row_aspect: f32,
}

/// States laid out, relative to the top left corner of the room they take.
struct Block {
    size: Vec2,
    places: Vec<(String, Vec2)>,
}

impl Machine<'_> {
    /// Every state placed, with `config`'s crossing reduction.
    fn layout(&self, initial: &str, config: &Config) -> Layout {
        let tops: Vec<usize> = (0..self.nodes.len())
            .filter(|&i| self.nodes[i].parent.is_none())
            .collect();
        let start = self.top_of(initial, None);
        self.level(&tops, start, config)
            .places
            .into_iter()
            .map(|(name, at)| (name, [at.x.round(), at.y.round()]))
            .collect()
    }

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

    /// `members` (siblings, each with what is nested in it as one block) in layers left
    /// to right as the wires between them run: cycles broken, layers assigned, crossings
    /// reduced and coordinates given by Sugiyama's method (the `rust-sugiyama` crate),
    /// with `config`. Parts not joined by any wire are stacked top to bottom, the one
    /// holding `start` first.
    fn level(&self, members: &[usize], start: Option<usize>, config: &Config) -> Block {
        let level = members.first().and_then(|&m| self.parent(m));
        let blocks: Vec<Block> = members.iter().map(|&m| self.block(m, config)).collect();
        let slot = |i: usize| members.iter().position(|&m| m == i);
        let mut graph: StableDiGraph<usize, ()> = StableDiGraph::new();
        let ids: Vec<NodeIndex> = (0..members.len()).map(|k| graph.add_node(k)).collect();
        let mut joined = std::collections::BTreeSet::new();
        for (f, t) in self.edges {
            let a = self.top_of(f, level).and_then(slot);
            let b = self.top_of(t, level).and_then(slot);
            if let (Some(a), Some(b)) = (a, b)
                && a != b
                && joined.insert((a, b))
            {
                graph.add_edge(ids[a], ids[b], ());
            }
        }
        // The crate lays layers top to bottom: it is given each block turned a quarter,
        // with the room between layers and between neighbours as part of its size.
        let size = |_: NodeIndex, &k: &usize| {
            let s = blocks[k].size;
            (f64::from(s.y + GAP), f64::from(s.x + LAYER_GAP))
        };
        let parts = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            rust_sugiyama::from_graph(&graph, &size, config)
        }))
        .unwrap_or_default();
        let mut placed: Vec<Vec<(usize, Vec2)>> = parts
            .into_iter()
            .map(|(part, _, _)| {
                part.into_iter()
                    .filter_map(|(id, (along, layer))| {
                        let k = *graph.node_weight(id)?;
                        #[expect(clippy::cast_possible_truncation, reason = "canvas units")]
                        let centre = vec2(layer as f32, along as f32);
                        Some((k, centre - blocks[k].size / 2.0))
                    })
                    .collect()
            })
            .collect();
        // Whatever the crate left out (it never should) goes in a part of its own.
        for k in 0..members.len() {
            if !placed.iter().flatten().any(|(j, _)| *j == k) {
                placed.push(vec![(k, Vec2::ZERO)]);
            }
        }
        let first = start.and_then(slot);
        placed.sort_by_key(|part| {
            let min = part.iter().map(|(k, _)| *k).min().unwrap_or(usize::MAX);
            (!part.iter().any(|(k, _)| Some(*k) == first), min)
        });
        // Only the top level wraps to the canvas: inside a parent's frame the children
        // keep their layers left to right (wrapped, a frame's few children stood in one
        // column and its wires tangled through it).
        let placed: Vec<Vec<(usize, Vec2)>> = placed
            .into_iter()
            .flat_map(|part| {
                if level.is_none() {
                    self.wrap(&blocks, part)
                } else {
                    vec![part]
                }
            })
            .collect();
        self.pack(&blocks, &placed)
    }

    /// A part whose layers run on too long for the canvas, cut into rows of layers (as
    /// many layers a row as show it largest on a canvas of the machine's aspect), each
    /// row a part of its own.
    fn wrap(&self, blocks: &[Block], part: Vec<(usize, Vec2)>) -> Vec<Vec<(usize, Vec2)>> {
        if self.row_aspect.is_infinite() {
            return vec![part];
        }
        // The part's layers, left to right, by the centre line their blocks share.
        let mut layers: Vec<(f32, Vec<(usize, Vec2)>)> = Vec::new();
        for (k, at) in part {
            let centre = at.x + blocks[k].size.x / 2.0;
            match layers.iter_mut().find(|(c, _)| (c - centre).abs() < 1.0) {
                Some((_, members)) => members.push((k, at)),
                None => layers.push((centre, vec![(k, at)])),
            }
        }
        layers.sort_by(|a, b| a.0.total_cmp(&b.0));
        let extent = |members: &[(usize, Vec2)], axis: fn(Vec2) -> f32| {
            let lo = members
                .iter()
                .map(|(_, at)| axis(*at))
                .fold(f32::INFINITY, f32::min);
            let hi = members
                .iter()
                .map(|(k, at)| axis(*at + blocks[*k].size))
                .fold(f32::NEG_INFINITY, f32::max);
            (lo, hi)
        };
        let size_with = |per_row: usize| {
            layers.chunks(per_row).fold(Vec2::ZERO, |size, row| {
                let all: Vec<(usize, Vec2)> = row.iter().flat_map(|(_, m)| m.clone()).collect();
                let (x0, x1) = extent(&all, |v| v.x);
                let (y0, y1) = extent(&all, |v| v.y);
                vec2(size.x.max(x1 - x0), size.y + (y1 - y0) + GAP * 2.0)
            })
        };
        let scale = |size: Vec2| (self.row_aspect / size.x.max(1.0)).min(1.0 / size.y.max(1.0));
        let per_row = (1..=layers.len().max(1))
            .max_by(|&a, &b| {
                scale(size_with(a))
                    .total_cmp(&scale(size_with(b)))
                    .then(a.cmp(&b))
            })
            .unwrap_or(1);
        layers
            .chunks(per_row)
            .map(|row| row.iter().flat_map(|(_, m)| m.clone()).collect())
            .collect()
    }

    /// Parts placed by the crate, each as `(block, top left)`, packed into rows about as
    /// wide as a canvas of the machine's aspect would show them best.
    fn pack(&self, blocks: &[Block], parts: &[Vec<(usize, Vec2)>]) -> Block {
        let boxes: Vec<(Vec2, Vec2)> = parts
            .iter()
            .map(|part| {
                let min = part
                    .iter()
                    .fold(Vec2::splat(f32::INFINITY), |m, (_, at)| m.min(*at));
                let max = part
                    .iter()
                    .fold(Vec2::splat(f32::NEG_INFINITY), |m, (k, at)| {
                        m.max(*at + blocks[*k].size)
                    });
                (min, max - min)
            })
            .collect();
        let area: f32 = boxes
            .iter()
            .map(|(_, s)| (s.x + LAYER_GAP) * (s.y + GAP))
            .sum();
        let widest = boxes.iter().map(|(_, s)| s.x).fold(0.0, f32::max);
        let row_width = widest.max((area * self.aspect).sqrt());
        let (mut x, mut y, mut row_height, mut width) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
        let mut places = Vec::new();
        for (part, (min, size)) in parts.iter().zip(&boxes) {
            if x > 0.0 && x + size.x > row_width {
                (x, y, row_height) = (0.0, y + row_height + GAP * 2.0, 0.0);
            }
            for (k, at) in part {
                let offset = *at - *min + vec2(x, y);
                places.extend(
                    blocks[*k]
                        .places
                        .iter()
                        .map(|(n, p)| (n.clone(), *p + offset)),
                );
            }
            x += size.x + LAYER_GAP;
            width = width.max(x - LAYER_GAP);
            row_height = row_height.max(size.y);
        }
        Block {
            size: vec2(width, y + row_height),
            places,
        }
    }

    /// The block of `nodes[i]`: its node alone, or its group (the parent's node at the
    /// top left, its children's level below it, the frame's room around).
    fn block(&self, i: usize, config: &Config) -> Block {
        let node = &self.nodes[i];
        let own = node.size();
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
        // Children laid out as a level of their own under their parent, indented.
        let inner = self.level(&children, initial.or(children.first().copied()), config);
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

/// The smallest scale a fit (and the user's zoom) goes to: the graph's text at the
/// theme's body size, the smallest that reads (at 0.5 `flee` read `fiee` and
/// underscores vanished). Zooming out stops here; a larger graph is panned.
pub const MIN_SCALE: f32 = 1.0;

/// The transform from graph to screen that shows every rect of `nodes` inside `view`,
/// with a margin, no larger than life and no smaller than [`MIN_SCALE`]. A graph too
/// big for the view at that scale is shown from its top left corner, where the layered
/// layout starts (the initial state's layer).
#[must_use]
pub fn fit(nodes: &[Rect], view: Rect) -> TSTransform {
    let Some(bounds) = nodes.iter().copied().reduce(Rect::union) else {
        return TSTransform::IDENTITY;
    };
    let area = view.shrink(24.0);
    let scale = (area.width() / bounds.width().max(1.0))
        .min(area.height() / bounds.height().max(1.0))
        .clamp(MIN_SCALE, 1.0);
    // Centred along each axis it fits on, from its start along one it does not.
    let along = |axis: fn(Vec2) -> f32| {
        if axis(bounds.size()) * scale <= axis(area.size()) {
            axis(area.center().to_vec2()) - axis(bounds.center().to_vec2()) * scale
        } else {
            axis(area.min.to_vec2()) - axis(bounds.min.to_vec2()) * scale
        }
    };
    TSTransform {
        scaling: scale,
        translation: vec2(along(|v| v.x), along(|v| v.y)),
    }
}

/// The rect of a node of `size` placed at `at`.
#[must_use]
pub fn node_rect(at: [f32; 2], size: Vec2) -> Rect {
    Rect::from_min_size(Pos2::new(at[0], at[1]), size)
}

/// A free spot near `wanted` for a new node of `size`: the first, going down, that
/// overlaps no node of `layout` (whose sizes `size_of` gives).
#[must_use]
pub fn free_spot(
    layout: &Layout,
    size_of: impl Fn(&str) -> Vec2,
    wanted: Pos2,
    size: Vec2,
) -> [f32; 2] {
    let mut at = wanted;
    for _ in 0..200 {
        let rect = node_rect([at.x, at.y], size).expand(GAP / 2.0);
        let clash = layout
            .iter()
            .any(|(name, &p)| node_rect(p, size_of(name)).intersects(rect));
        if !clash {
            break;
        }
        at += vec2(0.0, size.y + GAP);
    }
    [at.x.round(), at.y.round()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn fit_puts_every_node_inside_a_view_big_enough_and_starts_a_bigger_graph_top_left() {
        let nodes = [
            node_rect([-200.0, -90.0], node_size(3, 20)),
            node_rect([150.0, 200.0], node_size(1, 0)),
        ];
        let view = Rect::from_min_size(pos2(100.0, 50.0), vec2(800.0, 600.0));
        let t = fit(&nodes, view);
        assert!((t.scaling - MIN_SCALE).abs() < 1e-6, "no larger than life");
        for n in nodes {
            let on_screen = Rect::from_min_max(t * n.min, t * n.max);
            assert!(view.contains_rect(on_screen), "{on_screen:?} in {view:?}");
        }
        let far = [
            node_rect([-2000.0, -900.0], node_size(3, 0)),
            node_rect([1500.0, 2000.0], node_size(1, 0)),
        ];
        let t = fit(&far, view);
        assert!(t.scaling >= MIN_SCALE, "never below the readable scale");
        let first = Rect::from_min_max(t * far[0].min, t * far[0].max);
        assert!(
            view.contains(first.min),
            "the top left node is in view: {first:?}"
        );
    }
}
