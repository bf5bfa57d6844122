//! Where the state graph's wires run and their labels sit: orthogonal paths around the
//! nodes (never under them) found by A* on a sparse grid of lanes beside the nodes, each
//! ending in an arrowhead just outside its target's left border; wires between the same
//! pair of states kept apart; labels placed where they cover no node and no other label.

use std::collections::HashSet;

use egui::{Pos2, Rect, Vec2, pos2, vec2};

/// How far a wire keeps from a node, and the spacing of the lanes beside a node.
pub const CLEARANCE: f32 = 12.0;
/// The lanes beside each node side (more lanes: more wires side by side).
const LANES: usize = 3;
/// The arrowhead's length.
pub const ARROW: f32 = 9.0;
/// What a bend costs, in graph units of length (fewer bends read better).
const BEND: u32 = 40;
/// What running along a stretch another wire already uses costs, per unit.
const SHARED: u32 = 6;
/// How near a group's frame a wire may run alongside it: nearer, it reads as the frame's
/// border (crossing a frame is free).
pub const FRAME_KEEP: f32 = 9.0;
/// What running alongside a frame's border costs, per unit: as good as never, where
/// there is another way.
const ALONG_FRAME: u32 = 40;
/// The longest label drawn in full; longer ones are shortened (the full text on hover).
pub const LABEL_CHARS: usize = 28;

/// A wire to route: from an output pin on its source's right border into its target.
#[derive(Debug, Clone, PartialEq)]
pub struct Wire {
    /// The output pin, on the source node's right border.
    pub from: Pos2,
    /// The source node (index into the nodes).
    pub source: usize,
    /// The target node.
    pub target: usize,
    /// The transition it draws (its index in the file).
    pub edge: usize,
    /// Its label: event and guard.
    pub label: String,
}

/// A routed wire.
#[derive(Debug, Clone, PartialEq)]
pub struct Routed {
    /// The path, corner by corner, from the pin to the arrowhead's tip.
    pub points: Vec<Pos2>,
    /// The arrowhead: tip, then the two corners of its base.
    pub arrow: [Pos2; 3],
    /// Where its label goes and the text drawn there (shortened when it had to be),
    /// when a free place was found.
    pub label: Option<(Rect, String)>,
}

/// Routes `wires` among `nodes` (graph coordinates), crossing the groups' `frames` but
/// not running along their borders; `measure` gives a label's size.
#[must_use]
pub fn route(
    nodes: &[Rect],
    frames: &[Rect],
    wires: &[Wire],
    measure: &dyn Fn(&str) -> Vec2,
) -> Vec<Routed> {
    let ends = arrival_points(nodes, wires);
    let grid = Grid::new(nodes, frames, wires, &ends);
    let mut used = HashSet::new();
    let mut routed: Vec<Routed> = wires
        .iter()
        .zip(&ends)
        .map(|(w, &end)| {
            let out = pos2(nodes[w.source].right().max(w.from.x), w.from.y);
            let mut points = grid.path(w.from, out, end, &mut used);
            let tip = end;
            points.push(tip);
            let base = tip.x - ARROW;
            Routed {
                points: simplify(points),
                arrow: [
                    tip,
                    pos2(base, tip.y - ARROW * 0.5),
                    pos2(base, tip.y + ARROW * 0.5),
                ],
                label: None,
            }
        })
        .collect();
    place_labels(nodes, wires, &mut routed, measure);
    routed
}

/// Where each wire arrives: a point just left of its target's left border, the wires
/// into one node spread evenly along it (so wires between the same states never meet).
fn arrival_points(nodes: &[Rect], wires: &[Wire]) -> Vec<Pos2> {
    let mut out = vec![Pos2::ZERO; wires.len()];
    for (t, node) in nodes.iter().enumerate() {
        let mut into: Vec<usize> = (0..wires.len()).filter(|&i| wires[i].target == t).collect();
        // Top to bottom as their sources sit, so wires into a node do not cross there.
        into.sort_by(|&a, &b| wires[a].from.y.total_cmp(&wires[b].from.y).then(a.cmp(&b)));
        #[expect(clippy::cast_precision_loss, reason = "a handful of wires")]
        let step = node.height() / (into.len() + 1) as f32;
        for (k, &i) in into.iter().enumerate() {
            #[expect(clippy::cast_precision_loss, reason = "a handful of wires")]
            let y = node.top() + step * (k + 1) as f32;
            out[i] = pos2(node.left() - 1.0, y);
        }
    }
    out
}

/// The lanes a wire may run along: lines beside every node side and on both sides of
/// every frame's, and through every wire's ends.
struct Grid {
    xs: Vec<f32>,
    ys: Vec<f32>,
    /// The nodes grown by a little less than the clearance: a lane never enters one.
    blocked: Vec<Rect>,
    /// The groups' frames, whose borders wires keep off.
    frames: Vec<Rect>,
}

/// A point of the grid and the way the path came into it (0 none, 1 rightwards, 2
/// leftwards, 3 down, 4 up).
type At = (usize, usize, u8);

impl Grid {
    fn new(nodes: &[Rect], frames: &[Rect], wires: &[Wire], ends: &[Pos2]) -> Self {
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for n in nodes {
            #[expect(clippy::cast_precision_loss, reason = "a few lanes")]
            for k in 1..=LANES {
                let d = CLEARANCE * k as f32;
                xs.extend([n.left() - d, n.right() + d]);
                ys.extend([n.top() - d, n.bottom() + d]);
            }
        }
        // A lane each side of a frame's border, clear of it.
        for f in frames {
            for d in [-CLEARANCE, CLEARANCE] {
                xs.extend([f.left() + d, f.right() + d]);
                ys.extend([f.top() + d, f.bottom() + d]);
            }
        }
        for (w, e) in wires.iter().zip(ends) {
            let out = nodes[w.source].right().max(w.from.x);
            xs.extend([out + CLEARANCE, e.x - CLEARANCE - ARROW]);
            ys.extend([w.from.y, e.y]);
        }
        let tidy = |v: &mut Vec<f32>| {
            v.sort_by(f32::total_cmp);
            v.dedup_by(|a, b| (*a - *b).abs() < 0.5);
        };
        tidy(&mut xs);
        tidy(&mut ys);
        let blocked = nodes.iter().map(|n| n.expand(CLEARANCE * 0.75)).collect();
        Self {
            xs,
            ys,
            blocked,
            frames: frames.to_vec(),
        }
    }

    fn point(&self, (x, y, _): At) -> Pos2 {
        pos2(self.xs[x], self.ys[y])
    }

    fn nearest(v: &[f32], to: f32) -> usize {
        (0..v.len())
            .min_by(|&a, &b| (v[a] - to).abs().total_cmp(&(v[b] - to).abs()))
            .unwrap_or(0)
    }

    /// Whether the straight stretch from `a` to `b` stays clear of every node.
    fn clear(&self, a: Pos2, b: Pos2) -> bool {
        let span = Rect::from_two_pos(a, b);
        !self.blocked.iter().any(|n| n.intersects(span))
    }

    /// Whether the straight stretch from `a` to `b` runs alongside a frame's border.
    fn along_frame(&self, a: Pos2, b: Pos2) -> bool {
        self.frames.iter().any(|f| along_border(*f, a, b))
    }

    /// The path from the pin `from` (inside its node or on its border; `out` is where
    /// its row meets the border) to the arrowhead's base before `to`: out rightwards,
    /// around the nodes, into the target from the left. Stretches other wires use cost
    /// more, so wires keep apart where there is room.
    fn path(
        &self,
        from: Pos2,
        out: Pos2,
        to: Pos2,
        used: &mut HashSet<(usize, usize, u8)>,
    ) -> Vec<Pos2> {
        let start = (
            Self::nearest(&self.xs, out.x + CLEARANCE),
            Self::nearest(&self.ys, out.y),
            1,
        );
        let goal = (
            Self::nearest(&self.xs, to.x - CLEARANCE - ARROW),
            Self::nearest(&self.ys, to.y),
        );
        let found = pathfinding::directed::astar::astar(
            &start,
            |&at| self.moves(at, used),
            |&(x, y, _)| {
                let (p, g) = (self.point((x, y, 0)), self.point((goal.0, goal.1, 0)));
                cost((p - g).x.abs() + (p - g).y.abs())
            },
            |&(x, y, dir)| (x, y) == goal && dir == 1,
        );
        let mut points = vec![from];
        match found {
            Some((path, _)) => {
                for pair in path.windows(2) {
                    used.insert(segment_key(pair[0], pair[1]));
                }
                points.extend(path.into_iter().map(|at| self.point(at)));
            }
            // Boxed in (nodes overlapping): straight across.
            None => points.push(pos2(to.x - ARROW, to.y)),
        }
        points.push(pos2(to.x - ARROW, to.y));
        points
    }

    /// The grid points next to `at` along each lane, with what going there costs.
    fn moves(&self, (x, y, dir): At, used: &HashSet<(usize, usize, u8)>) -> Vec<(At, u32)> {
        let here = self.point((x, y, 0));
        let mut out = Vec::with_capacity(4);
        let steps = [
            ((x + 1 < self.xs.len()).then_some((x + 1, y)), 1),
            (x.checked_sub(1).map(|x| (x, y)), 2),
            ((y + 1 < self.ys.len()).then_some((x, y + 1)), 3),
            (y.checked_sub(1).map(|y| (x, y)), 4),
        ];
        for (next, way) in steps {
            let Some((nx, ny)) = next else { continue };
            // Never straight back along the stretch it came by.
            if matches!((dir, way), (1, 2) | (2, 1) | (3, 4) | (4, 3)) {
                continue;
            }
            let there = self.point((nx, ny, 0));
            if !self.clear(here, there) {
                continue;
            }
            let length = (there - here).length();
            let key = segment_key((x, y, way), (nx, ny, way));
            let shared = if used.contains(&key) {
                SHARED * cost(length).max(1)
            } else {
                0
            };
            let bend = if dir != 0 && dir != way { BEND } else { 0 };
            let along = if self.along_frame(here, there) {
                ALONG_FRAME * cost(length).max(1)
            } else {
                0
            };
            out.push(((nx, ny, way), cost(length) + shared + bend + along));
        }
        out
    }
}

/// Whether the straight (level or upright) stretch from `a` to `b` runs alongside one
/// of `frame`'s sides, nearer it than [`FRAME_KEEP`], for more than a point.
#[must_use]
pub fn along_border(frame: Rect, a: Pos2, b: Pos2) -> bool {
    let overlap = |lo: f32, hi: f32, from: f32, to: f32| hi.min(to) - lo.max(from) > 0.5;
    if (a.y - b.y).abs() < 0.01 {
        let (lo, hi) = (a.x.min(b.x), a.x.max(b.x));
        [frame.top(), frame.bottom()]
            .iter()
            .any(|y| (a.y - y).abs() < FRAME_KEEP)
            && overlap(lo, hi, frame.left(), frame.right())
    } else if (a.x - b.x).abs() < 0.01 {
        let (lo, hi) = (a.y.min(b.y), a.y.max(b.y));
        [frame.left(), frame.right()]
            .iter()
            .any(|x| (a.x - x).abs() < FRAME_KEEP)
            && overlap(lo, hi, frame.top(), frame.bottom())
    } else {
        false
    }
}

/// A stretch between two neighbouring grid points, the same whichever way it is run.
fn segment_key(a: At, b: At) -> (usize, usize, u8) {
    let (lo, hi) = if (a.0, a.1) <= (b.0, b.1) {
        (a, b)
    } else {
        (b, a)
    };
    let axis = u8::from(lo.0 == hi.0) + 1;
    (lo.0 * 4096 + lo.1, hi.0 * 4096 + hi.1, axis)
}

/// A length as A*'s whole-number cost.
fn cost(length: f32) -> u32 {
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a canvas length, positive and far below u32::MAX"
    )]
    let c = length.round().max(0.0) as u32;
    c
}

/// The path without points in the middle of a straight stretch, nor repeated ones.
fn simplify(points: Vec<Pos2>) -> Vec<Pos2> {
    let mut out: Vec<Pos2> = Vec::with_capacity(points.len());
    for p in points {
        if out.last().is_some_and(|l| l.distance(p) < 0.01) {
            continue;
        }
        if out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            let straight = ((a.x - b.x).abs() < 0.01 && (b.x - p.x).abs() < 0.01)
                || ((a.y - b.y).abs() < 0.01 && (b.y - p.y).abs() < 0.01);
            if straight {
                out.pop();
            }
        }
        out.push(p);
    }
    out
}

/// A label shortened to `chars` characters with an ellipsis.
#[must_use]
pub fn shortened(text: &str, chars: usize) -> String {
    if text.chars().count() > chars {
        format!(
            "{}...",
            text.chars()
                .take(chars.saturating_sub(3))
                .collect::<String>()
        )
    } else {
        text.to_owned()
    }
}

/// Puts each wire's label at the first place along its path, from the middle of its
/// longest stretches outwards, where it covers no node and no label placed before it;
/// tried in full, then shortened, then not drawn (its text stays on the wire's hover).
fn place_labels(
    nodes: &[Rect],
    wires: &[Wire],
    routed: &mut [Routed],
    measure: &dyn Fn(&str) -> Vec2,
) {
    let mut taken: Vec<Rect> = Vec::new();
    for (wire, r) in wires.iter().zip(routed.iter_mut()) {
        if wire.label.is_empty() {
            continue;
        }
        let texts = [
            shortened(&wire.label, LABEL_CHARS),
            shortened(&wire.label, 14),
        ];
        r.label = texts.into_iter().find_map(|text| {
            let size = measure(&text) + vec2(4.0, 2.0);
            spots(&r.points, size)
                .find(|spot| !nodes.iter().chain(&taken).any(|n| n.intersects(*spot)))
                .map(|spot| (spot, text))
        });
        if let Some((spot, _)) = &r.label {
            taken.push(spot.expand(1.0));
        }
    }
}

/// Places a label of `size` may go along a path: on each stretch (longest first), at
/// points from its middle outwards, on the stretch and beside it.
fn spots(points: &[Pos2], size: Vec2) -> impl Iterator<Item = Rect> + '_ {
    let mut stretches: Vec<(Pos2, Pos2)> = points.windows(2).map(|p| (p[0], p[1])).collect();
    stretches.sort_by(|a, b| (b.1 - b.0).length().total_cmp(&(a.1 - a.0).length()));
    stretches.into_iter().flat_map(move |(a, b)| {
        let across = if (a.y - b.y).abs() < 0.01 {
            vec2(0.0, size.y * 0.5 + 2.0)
        } else {
            vec2(size.x * 0.5 + 2.0, 0.0)
        };
        [0.5, 0.35, 0.65, 0.2, 0.8, 0.05, 0.95]
            .into_iter()
            .flat_map(move |t| {
                let at = a + (b - a) * t;
                [at, at - across, at + across].map(|c| Rect::from_center_size(c, size))
            })
    })
}

/// How many times two different wires cross (a stretch of one passing over a stretch of
/// another; running alongside is not a crossing).
#[must_use]
pub fn crossings(routed: &[Routed]) -> usize {
    let mut n = 0;
    for (i, a) in routed.iter().enumerate() {
        for b in &routed[i + 1..] {
            for sa in a.points.windows(2) {
                for sb in b.points.windows(2) {
                    n += usize::from(cross(sa[0], sa[1], sb[0], sb[1]));
                }
            }
        }
    }
    n
}

/// Whether two segments cross at a point inside both.
fn cross(a: Pos2, b: Pos2, c: Pos2, d: Pos2) -> bool {
    let side = |p: Pos2, q: Pos2, r: Pos2| (q - p).x * (r - p).y - (q - p).y * (r - p).x;
    let (d1, d2) = (side(c, d, a), side(c, d, b));
    let (d3, d4) = (side(a, b, c), side(a, b, d));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measure(text: &str) -> Vec2 {
        #[expect(clippy::cast_precision_loss, reason = "short labels")]
        vec2(text.chars().count() as f32 * 6.5, 14.0)
    }

    #[test]
    fn a_wire_goes_around_a_node_in_its_way() {
        let nodes = [
            Rect::from_min_size(pos2(0.0, 0.0), vec2(100.0, 60.0)),
            Rect::from_min_size(pos2(200.0, -20.0), vec2(100.0, 100.0)),
            Rect::from_min_size(pos2(400.0, 0.0), vec2(100.0, 60.0)),
        ];
        // The pin a little inside its node's border, as the graph draws it.
        let wire = Wire {
            from: pos2(92.0, 30.0),
            source: 0,
            target: 2,
            edge: 0,
            label: "hunger > 0.5".into(),
        };
        let routed = route(&nodes, &[], &[wire], &measure);
        let path = &routed[0].points;
        for s in path.windows(2) {
            let span = Rect::from_two_pos(s[0], s[1]);
            assert!(
                !span.intersects(nodes[1]),
                "{path:?} runs under the middle node"
            );
        }
        assert!(
            routed[0].arrow.iter().all(|p| p.x < nodes[2].left()),
            "arrowhead outside"
        );
        let (label, _) = routed[0].label.clone().expect("a label");
        assert!(nodes.iter().all(|n| !n.intersects(label)));
    }

    #[test]
    fn a_wire_into_a_group_crosses_its_frame_and_keeps_off_its_border() {
        // A state on the left, and two in a group to its right: the wire goes up into
        // the group's top state, whose left side is on the frame's.
        let nodes = [
            Rect::from_min_size(pos2(0.0, 150.0), vec2(300.0, 80.0)),
            Rect::from_min_size(pos2(442.0, 50.0), vec2(300.0, 100.0)),
            Rect::from_min_size(pos2(442.0, 200.0), vec2(300.0, 100.0)),
        ];
        let frame = nodes[1].union(nodes[2]).expand(16.0);
        let wire = Wire {
            from: pos2(292.0, 183.0),
            source: 0,
            target: 1,
            edge: 0,
            label: String::new(),
        };
        let runs_along = |frames: &[Rect]| {
            let routed = route(&nodes, frames, std::slice::from_ref(&wire), &measure);
            routed[0]
                .points
                .windows(2)
                .any(|s| along_border(frame, s[0], s[1]))
        };
        assert!(
            runs_along(&[]),
            "unaware of the frame, the wire runs down its border"
        );
        assert!(!runs_along(&[frame]), "aware of it, it keeps off");
    }

    #[test]
    fn crossing_segments_are_counted_and_touching_ones_are_not() {
        let r = |p: &[(f32, f32)]| Routed {
            points: p.iter().map(|&(x, y)| pos2(x, y)).collect(),
            arrow: [Pos2::ZERO; 3],
            label: None,
        };
        let plus = [r(&[(0.0, 5.0), (10.0, 5.0)]), r(&[(5.0, 0.0), (5.0, 10.0)])];
        assert_eq!(crossings(&plus), 1);
        let tee = [r(&[(0.0, 5.0), (10.0, 5.0)]), r(&[(5.0, 5.0), (5.0, 10.0)])];
        assert_eq!(crossings(&tee), 0);
    }
}
