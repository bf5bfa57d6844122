//! The state graph's automatic layout: no two nodes overlap, a fit shows every node
//! where the graph fits the view at the readable scale and its start (top left) where
//! it does not, every wire runs around the nodes, keeps off the groups' frame borders
//! and ends in an arrowhead at its target's border, no label covers a node or another
//! label, and the wires cross no more often than in a plain barycentric layered layout
//! (nor, for a shipped species, than in the editor of level 3), for every shipped
//! species and for a generated species of 30 states.

use std::path::Path;

use egui::{Rect, pos2, vec2};
use shoal_editor::layout::{
    GROUP_PAD, MIN_SCALE, Node, crossings_of, fit, layered, node_rect, plain_barycentric, wires_of,
};
use shoal_editor::route::{self, Routed};

/// States with their transition rows and parents, `(from, to)` edges, and the initial
/// state.
type Machine = (Vec<Node>, Vec<(String, String)>, String);

/// A label's size in the graph's font, about.
fn measure(text: &str) -> egui::Vec2 {
    #[expect(clippy::cast_precision_loss, reason = "short labels")]
    vec2(text.chars().count() as f32 * 6.5, 14.0)
}

/// The wires of a layout: around every node, into their target's border, arrowheads
/// and labels clear of every node, labels clear of each other; returns how often the
/// wires cross.
fn check_wires(
    name: &str,
    states: &[Node],
    edges: &[(String, String)],
    layout: &shoal_editor::Layout,
) -> usize {
    let (rects, frames, mut wires) = wires_of(states, edges, layout);
    for w in &mut wires {
        w.label = format!("{} -> {} if hunger > 0.4", edges[w.edge].0, edges[w.edge].1);
    }
    let routed: Vec<Routed> = route::route(&rects, &frames, &wires, &measure);
    for (w, r) in wires.iter().zip(&routed) {
        let target = rects[w.target];
        let what = format!("{name}: {} -> {}", edges[w.edge].0, edges[w.edge].1);
        for s in r.points.windows(2) {
            let span = Rect::from_two_pos(s[0], s[1]);
            for n in &rects {
                assert!(
                    !span.intersects(n.shrink(0.5)),
                    "{what} runs under a node: {:?}",
                    r.points
                );
            }
            for f in &frames {
                assert!(
                    !route::along_border(*f, s[0], s[1]),
                    "{what} runs along the border of the frame {f:?}: {:?}",
                    r.points
                );
            }
        }
        let tip = r.arrow[0];
        assert!(
            (tip.x - target.left()).abs() <= 2.0
                && (target.top()..=target.bottom()).contains(&tip.y),
            "{what}: the arrowhead is not at the target's border"
        );
        for p in r.arrow {
            assert!(
                rects.iter().all(|n| !n.shrink(0.5).contains(p)),
                "{what}: arrowhead under a node"
            );
        }
    }
    let labels: Vec<Rect> = routed
        .iter()
        .filter_map(|r| r.label.as_ref().map(|l| l.0))
        .collect();
    for (i, a) in labels.iter().enumerate() {
        assert!(
            rects.iter().all(|n| !n.intersects(*a)),
            "{name}: a label covers a node"
        );
        for b in &labels[i + 1..] {
            assert!(!a.intersects(*b), "{name}: two labels overlap");
        }
    }
    assert!(
        labels.len() * 10 >= wires.len() * 9,
        "{name}: only {} of {} wires labelled",
        labels.len(),
        wires.len()
    );
    route::crossings(&routed)
}

/// The canvas shapes (width over height) the layouts are checked at.
const ASPECTS: [f32; 3] = [0.6, 1.0, 1.8];

/// The crossings of each shipped species' layout at [`ASPECTS`] in the editor of level 3
/// (before nodes grew to their guards and children were laid out in layers inside their
/// parents' frames): a layout may cross no more often.
const LEVEL_3: [(&str, [usize; 3]); 9] = [
    ("barracuda", [8, 8, 0]),
    ("bull_shark", [4, 4, 0]),
    ("cardinal_tetra", [6, 2, 2]),
    ("curious_dolphin", [9, 7, 7]),
    ("diver", [0, 0, 0]),
    ("dolphin", [9, 7, 7]),
    ("guppy", [12, 6, 8]),
    ("neon_tetra", [6, 2, 2]),
    ("neon_tetra_feeding", [14, 9, 10]),
];

/// Crossings of the layout against the plain barycentric one's for the same canvas
/// shapes, and against level 3's for a shipped species (`stem`), said and checked.
fn check_crossings(
    name: &str,
    stem: Option<&str>,
    states: &[Node],
    edges: &[(String, String)],
    initial: &str,
) {
    let before = stem.map(|stem| {
        LEVEL_3.iter().find(|(s, _)| *s == stem).map_or_else(
            || panic!("{stem}: no level-3 crossings to hold it to"),
            |(_, c)| *c,
        )
    });
    for (k, aspect) in ASPECTS.into_iter().enumerate() {
        let ours = crossings_of(states, edges, &layered(states, edges, initial, aspect));
        let plain = plain_barycentric(states, edges, initial, aspect);
        let plain = crossings_of(states, edges, &plain);
        println!("crossings {name} at aspect {aspect}: {ours} (plain barycentric {plain})");
        assert!(
            ours <= plain,
            "{name}: {ours} crossings, more than the plain layout's {plain}"
        );
        if let Some(before) = before {
            assert!(
                ours <= before[k],
                "{name} at aspect {aspect}: {ours} crossings, more than level 3's {}",
                before[k]
            );
        }
    }
}

/// The machine of a species file.
fn machine(path: &Path) -> Machine {
    let species = shoal_schema::load_species(path).unwrap_or_else(|e| panic!("{e:?}"));
    let file = &species.file;
    let rows = |name: &str| file.transitions.iter().filter(|t| t.from == name).count();
    // Every node as wide as the species' longest guard, as the graph draws them.
    let longest = file
        .transitions
        .iter()
        .map(|t| t.when.chars().count())
        .max()
        .unwrap_or(0);
    let mut states: Vec<Node> = file
        .states
        .iter()
        .map(|(s, st)| Node {
            name: s.clone(),
            rows: rows(s),
            guard_chars: longest,
            parent: st.parent.clone(),
            initial: st.initial.clone(),
        })
        .collect();
    if file.transitions.iter().any(|t| t.from == "any") {
        states.push(Node {
            guard_chars: longest,
            ..Node::top("any", rows("any"))
        });
    }
    let edges = file
        .transitions
        .iter()
        .map(|t| (t.from.clone(), t.to.clone()))
        .collect();
    (states, edges, file.initial_state.clone())
}

fn check(
    name: &str,
    stem: Option<&str>,
    states: &[Node],
    edges: &[(String, String)],
    initial: &str,
) {
    for aspect in ASPECTS {
        check_for(name, states, edges, initial, aspect);
    }
    check_crossings(name, stem, states, edges, initial);
}

/// The bounds of every node of a layout.
fn bounds(states: &[Node], layout: &shoal_editor::Layout) -> Rect {
    states
        .iter()
        .map(|n| node_rect(layout[&n.name], n.size()))
        .reduce(Rect::union)
        .expect("states")
}

fn check_for(name: &str, states: &[Node], edges: &[(String, String)], initial: &str, aspect: f32) {
    let layout = layered(states, edges, initial, aspect);
    check_wires(name, states, edges, &layout);
    assert_eq!(layout.len(), states.len(), "{name}: every state placed");
    let rects: Vec<(String, Rect)> = states
        .iter()
        .map(|n| (n.name.clone(), node_rect(layout[&n.name], n.size())))
        .collect();
    for (i, (a, ra)) in rects.iter().enumerate() {
        for (b, rb) in &rects[i + 1..] {
            assert!(!ra.intersects(*rb), "{name}: `{a}` and `{b}` overlap");
        }
    }
    for view in [
        Rect::from_min_size(pos2(300.0, 60.0), vec2(560.0, 500.0)),
        Rect::from_min_size(pos2(0.0, 0.0), vec2(1100.0, 900.0)),
    ] {
        let t = fit(&rects.iter().map(|(_, r)| *r).collect::<Vec<_>>(), view);
        assert!(t.scaling >= MIN_SCALE, "{name}: below the readable scale");
        let all = rects
            .iter()
            .map(|(_, r)| *r)
            .reduce(Rect::union)
            .expect("nodes");
        let fits = all.width() <= view.width() - 48.0 && all.height() <= view.height() - 48.0;
        assert!(
            view.contains(t * all.min),
            "{name}: the graph's start (top left) outside the view"
        );
        for (s, r) in rects.iter().filter(|_| fits) {
            let on_screen = Rect::from_min_max(t * r.min, t * r.max);
            assert!(
                view.contains_rect(on_screen),
                "{name}: `{s}` outside the view"
            );
        }
    }
}

#[test]
fn every_shipped_species_lays_out_without_overlap_and_fits_or_shows_its_start_readably() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../species");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("species") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let (states, edges, initial) = machine(&path);
            let stem = path.file_stem().and_then(|s| s.to_str());
            check(&path.display().to_string(), stem, &states, &edges, &initial);
            n += 1;
        }
    }
    assert!(n >= 7, "{n} species checked");
}

#[test]
fn a_thirty_state_species_lays_out_without_overlap_and_fits_or_shows_its_start_readably() {
    // A chain with branches back and across, and an `any` escape.
    let states: Vec<Node> = (0..30)
        .map(|i| Node::top(&format!("s{i}"), 1 + i % 3))
        .collect();
    let mut edges = Vec::new();
    for i in 0..30 {
        edges.push((format!("s{i}"), format!("s{}", (i + 1) % 30)));
        if i % 3 == 0 {
            edges.push((format!("s{i}"), format!("s{}", (i * 7) % 30)));
        }
        if i % 5 == 0 {
            edges.push((format!("s{i}"), "s0".to_owned()));
        }
    }
    let mut states = states;
    states.push(Node::top("any", 1));
    edges.push(("any".into(), "s29".into()));
    check("thirty states", None, &states, &edges, "s0");
}

#[test]
fn nested_states_are_laid_out_together_inside_their_parents_frame() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../species/guppy.toml");
    let (states, edges, initial) = machine(&path);
    let layout = layered(&states, &edges, &initial, 0.7);
    let rect = |n: &Node| node_rect(layout[&n.name], n.size());
    let inside = |n: &Node, group: &str| {
        let mut at = Some(n);
        while let Some(node) = at {
            if node.name == group {
                return true;
            }
            at = node
                .parent
                .as_ref()
                .and_then(|p| states.iter().find(|s| &s.name == p));
        }
        false
    };
    let parents: Vec<&Node> = states
        .iter()
        .filter(|p| states.iter().any(|c| c.parent.as_ref() == Some(&p.name)))
        .collect();
    assert_eq!(parents.len(), 2, "the guppy has two groups");
    for p in &parents {
        // The frame the graph draws: around the parent and all it holds.
        let frame = states
            .iter()
            .filter(|n| inside(n, &p.name))
            .map(rect)
            .reduce(Rect::union)
            .expect("a group")
            .expand(GROUP_PAD);
        for n in states.iter().filter(|n| !inside(n, &p.name)) {
            assert!(
                !frame.intersects(rect(n)),
                "`{}` is inside the frame of `{}`",
                n.name,
                p.name
            );
        }
        for c in states.iter().filter(|c| c.parent.as_ref() == Some(&p.name)) {
            assert!(
                rect(c).min.y > rect(p).max.y,
                "`{}` is below its parent `{}`",
                c.name,
                p.name
            );
        }
    }
}

#[test]
fn layers_wrap_into_rows_to_the_shape_of_the_canvas() {
    let states: Vec<Node> = (0..12).map(|i| Node::top(&format!("s{i}"), 1)).collect();
    let edges: Vec<(String, String)> = (0..11)
        .map(|i| (format!("s{i}"), format!("s{}", i + 1)))
        .collect();
    let shape = |aspect: f32| {
        let b = bounds(&states, &layered(&states, &edges, "s0", aspect));
        b.width() / b.height()
    };
    let (tall, wide) = (shape(0.6), shape(3.0));
    assert!(
        tall < 1.5,
        "a chain of twelve in a tall canvas wraps: {tall}"
    );
    assert!(
        wide > 3.0 * tall,
        "and runs on in a wide one: {wide} vs {tall}"
    );
}

#[test]
fn children_inside_a_frame_stand_in_layers_left_to_right_on_any_canvas() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../species/guppy.toml");
    let (states, edges, initial) = machine(&path);
    for aspect in [0.6, 1.0, 1.8] {
        let layout = layered(&states, &edges, &initial, aspect);
        let x = |s: &str| layout[s][0];
        // `calm`'s children (`shoal` leads to `feed` and `court`, both lead back): in
        // layers side by side, not one column.
        let mut columns: Vec<f32> = ["shoal", "feed", "court"].map(x).to_vec();
        columns.sort_by(f32::total_cmp);
        columns.dedup_by(|a, b| (*a - *b).abs() < 1.0);
        assert!(
            columns.len() >= 2,
            "aspect {aspect}: calm's children in {columns:?}"
        );
        // `threatened`'s two, `flee` and `freeze`, likewise.
        assert!((x("freeze") - x("flee")).abs() >= 1.0, "aspect {aspect}");
    }
}
