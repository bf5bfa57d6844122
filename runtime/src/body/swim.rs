//! The travelling-wave backbone (docs/model.md, "Swimming"):
//! `F(x,t) = A(x) sin(2π/λ (x − ωt))`, `θᵢ = atan(∂F/∂x (xᵢ, t))`, with the amplitude
//! envelope rising over the rear `reach` of the body and the beat following speed.

use shoal_schema::SwimParams;

/// Advances the wave phase: one tail beat per `1/frequency` seconds at cruise speed,
/// faster when swimming faster.
#[must_use]
pub fn advance_phase(phase: f32, params: &SwimParams, speed: f32, cruise: f32, dt: f32) -> f32 {
    let rate = params.frequency * (0.3 + 0.7 * speed / cruise.max(1e-3)).min(3.0);
    let tau = std::f32::consts::TAU;
    let next = phase + tau * rate * dt;
    // A step moves the phase on by less than a turn: one subtraction wraps it, and gives
    // what `rem_euclid` gives (the difference of two floats within a factor of two of
    // each other is exact). Anything else takes the general remainder.
    if (0.0..tau).contains(&phase) && (0.0..2.0 * tau).contains(&next) {
        if next >= tau { next - tau } else { next }
    } else {
        next.rem_euclid(tau)
    }
}

/// The envelope A(x) and its slope at `x` in body lengths (0 = head, 1 = tail).
fn envelope(params: &SwimParams, x: f32) -> (f32, f32) {
    let start = 1.0 - params.reach.clamp(0.0, 1.0);
    if x <= start || params.reach <= 0.0 {
        return (0.0, 0.0);
    }
    let slope = params.amplitude / (1.0 - start);
    ((x - start) * slope, slope)
}

/// Writes the joint angles θᵢ (radians, yaw about the fish's up) for every joint of the
/// backbone at wave phase `phase`. `angles.len()` is the number of joints used.
pub fn joint_angles(params: &SwimParams, phase: f32, angles: &mut [f32]) {
    let n = angles.len().max(1);
    let k = std::f32::consts::TAU / params.wavelength.max(1e-3);
    for (i, theta) in angles.iter_mut().enumerate() {
        #[expect(clippy::cast_precision_loss, reason = "at most 64 bones")]
        let x = i as f32 / n as f32;
        let (a, da) = envelope(params, x);
        let arg = k * x - phase;
        let slope = da * arg.sin() + a * k * arg.cos();
        *theta = slope.atan();
    }
}

/// Sideways displacement F(x, t) of the backbone at `x` body lengths, for renderers that
/// bend a mesh without a skin.
#[must_use]
pub fn displacement(params: &SwimParams, phase: f32, x: f32) -> f32 {
    let k = std::f32::consts::TAU / params.wavelength.max(1e-3);
    envelope(params, x).0 * (k * x - phase).sin()
}

#[cfg(test)]
mod tests {
    use super::*;
    use shoal_schema::species::SwimPreset;

    #[test]
    fn the_head_is_still_and_the_tail_moves_most() {
        let p = SwimPreset::Carangiform.params();
        let mut angles = [0.0; 8];
        let mut max_head: f32 = 0.0;
        let mut max_tail: f32 = 0.0;
        for step in 0..100 {
            #[expect(clippy::cast_precision_loss, reason = "test steps")]
            let phase = step as f32 * 0.1;
            joint_angles(&p, phase, &mut angles);
            max_head = max_head.max(angles[0].abs());
            max_tail = max_tail.max(angles[7].abs());
        }
        assert!(max_head < 1e-6, "carangiform head is still: {max_head}");
        assert!(max_tail > 0.1, "tail beats: {max_tail}");
    }

    #[test]
    fn anguilliform_bends_the_whole_body() {
        let p = SwimPreset::Anguilliform.params();
        let mut angles = [0.0; 12];
        joint_angles(&p, 1.0, &mut angles);
        assert!(angles[2].abs() > 0.0);
        assert!((displacement(&p, 1.0, 0.0)).abs() < 1e-6);
    }

    #[test]
    fn the_phase_wraps_as_the_general_remainder_does() {
        let p = SwimPreset::Subcarangiform.params();
        let tau = std::f32::consts::TAU;
        let mut rng = crate::random::fish_stream(0x9e37_79b9, 0);
        for _ in 0..20_000 {
            let u = crate::random::unit(&mut rng);
            for (phase, speed) in [
                (u * tau, 2.0),
                (tau - u * 1e-3, 5.0),
                (u * 40.0 - 10.0, 1.0),
            ] {
                let rate = p.frequency * (0.3 + 0.7 * speed / 1.0_f32).min(3.0);
                let general = (phase + tau * rate * 0.016).rem_euclid(tau);
                assert_eq!(
                    advance_phase(phase, &p, speed, 1.0, 0.016).to_bits(),
                    general.to_bits()
                );
            }
        }
    }

    #[test]
    fn faster_swimming_beats_faster() {
        let p = SwimPreset::Subcarangiform.params();
        let slow = advance_phase(0.0, &p, 0.5, 1.0, 0.01);
        let fast = advance_phase(0.0, &p, 2.0, 1.0, 0.01);
        assert!(fast > slow);
    }
}
