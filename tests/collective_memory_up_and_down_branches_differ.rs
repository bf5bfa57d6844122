//! Collective memory (Couzin et al. 2002, Fig. 3): with the paper's values (N = 100,
//! `r_r` = 1, α = 270°, θ = 40°/s, s = 3, σ = 0.05, `Δr_a` = 14), the orientation width run
//! up from a torus and back down from a parallel group, each run starting from the world
//! the last one left, ends in different states at the same width: the school remembers.

mod common;

use shoal_study::{Branch, Continuation, Sweep};

/// The widths of the chain: a torus forms at 1, survives 2 on the way up, and gives way to
/// a parallel group at 4, which survives 2 and 1 on the way down.
const WIDTHS: [f64; 3] = [1.0, 2.0, 4.0];

#[test]
fn the_up_branch_mills_where_the_down_branch_is_parallel() {
    let scene = common::scene("species/schooling/scenes/mill.toml");
    let sweep = Sweep {
        vary: vec![(
            "couzin_mill.behaviours.school.orientation".into(),
            WIDTHS.to_vec(),
        )],
        replicates: 3,
        steps: 1500,
        last: 0.3,
        every: 10,
    };
    let scenes = sweep.scenes(&scene).expect("the key exists");
    let continuation = Continuation::new(sweep).expect("a species key");
    let path = continuation.path();
    // Columns: run, replicate, seed, width, then the measures in `METRICS` order.
    let metrics = shoal_study::METRICS;
    let column = |name: &str| 4 + metrics.iter().position(|m| *m == name).expect("a metric");
    let (rotation, polarisation) = (column("largest_rotation"), column("largest_polarisation"));
    for replicate in 0..3 {
        let rows = continuation
            .chain(&scenes, replicate, || {})
            .expect("the chain runs");
        let at = |branch: Branch, width: f64| {
            let k = path
                .iter()
                .position(|&(b, i)| b == branch && (WIDTHS[i] - width).abs() < 1e-9)
                .expect("the width is on the branch");
            let value = |c: usize| rows[k][c].parse::<f64>().expect("a number");
            (value(rotation), value(polarisation))
        };
        for width in [1.0, 2.0] {
            let (m_up, _) = at(Branch::Up, width);
            let (_, p_down) = at(Branch::Down, width);
            assert!(
                m_up > 0.65,
                "seed {replicate}: up at Δr_o = {width}, still a torus (M = {m_up})"
            );
            assert!(
                p_down > 0.65,
                "seed {replicate}: down at Δr_o = {width}, still parallel (P = {p_down})"
            );
        }
    }
}
