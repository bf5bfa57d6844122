//! Per-state movement: one barracuda body lurks at a fifth of its cruising speed and
//! strikes at twice it, with half again its top speed. Measured as the mean speed of the
//! fish in each state over a run among prey.

mod common;

use glam::Vec3;

#[test]
fn the_barracuda_is_slow_in_lurk_and_fast_in_strike() {
    let (barracuda, tetra) = (common::species("barracuda"), common::species("neon_tetra"));
    let cruise = barracuda.file.body.cruise_speed;
    let top = barracuda.file.body.max_speed;
    let mut world = common::open_world(Vec3::new(30.0, 10.0, 30.0), &[barracuda, tetra], 5);
    let hunter = world.spawn(0, Vec3::new(0.0, 5.0, 0.0), Vec3::X);
    common::spawn_ball(&mut world, 1, 60, Vec3::new(6.0, 5.0, 0.0), 3.0);
    let (mut lurk, mut strike) = ((0.0_f32, 0_u32), (0.0_f32, 0_u32));
    let mut fastest = 0.0_f32;
    common::run(&mut world, 60.0, |w| {
        let speed = w.fish.vel(hunter).length();
        let sum = match w.state_name(hunter) {
            "lurk" => &mut lurk,
            _ => &mut strike,
        };
        sum.0 += speed;
        sum.1 += 1;
        fastest = fastest.max(speed);
    });
    assert!(
        lurk.1 > 60 && strike.1 > 60,
        "both states were lived in: {lurk:?} {strike:?}"
    );
    #[expect(clippy::cast_precision_loss, reason = "step counts")]
    let (lurk, strike) = (lurk.0 / lurk.1 as f32, strike.0 / strike.1 as f32);
    eprintln!("mean speed: lurk {lurk} m/s, strike {strike} m/s, fastest {fastest} m/s");
    assert!(lurk < 0.5 * cruise, "lurking is slow: {lurk} m/s");
    assert!(
        strike > 3.0 * lurk,
        "striking is fast: {strike} vs {lurk} m/s"
    );
    assert!(
        fastest > top * 1.05,
        "a strike beats the body's top speed: {fastest} > {top}"
    );
}
