//! A proven lower bound on the toy task's time to goal, for every command program: a
//! relaxation in which the swing runs at its fastest for the least reach the stick can have at
//! each moment.
//!
//! Whatever its command, the swing's speed toward larger angles is at most (θ_max − θ)/τ_sw, so
//! d/dt ln(θ_max − θ) ≥ −1/τ_sw, and reaching θ₁ = θ_goal − tolerance from θ₀ takes
//! ∫₀ᵀ dt/τ_sw(φ(t)) ≥ ln((θ_max − θ₀)/(θ_max − θ₁)). τ_sw grows with the stick's reach, and the
//! stick's reach has a floor at every moment: it can move in no faster than its lag with the least
//! time constant moving in allows (τ₀, the swing speed only ever slowing it), and it must get back
//! out to the goal's tolerance by T, no faster than its least time constant moving out allows
//! (τ₀ − c). With the swing's time constant at that floor, the integral is an upper bound on what
//! any motion gains by T; the least T at which it reaches the logarithm bounds every motion's time
//! from below. (Toward smaller angles the same holds with θ_min; the stick's own least time to its
//! tolerance is a second bound, and the larger of the two is taken.)
//!
//! It holds for the simulator's model, not only for the continuous one: within a step of dt each
//! joint follows its exact lag with the time constants frozen at the step's start, so the swing's
//! time constant is that of a stick up to one step's motion δ = (φ_max − φ_min)(1 − e^(−dt/τ_min))
//! away; and the simulator interpolates the time to goal inside the step in which it arrives, up to
//! one step before the first sample in the goal. The bound for the simulator subtracts both.

use super::FirstOrderTwoJoint;

/// Subintervals of the integral (each bounded above by the stick's floor at its ends).
const PIECES: usize = 20_000;

impl FirstOrderTwoJoint {
    /// The least time from `start` to within `tolerance` of `goal` (swing, stick; rad) that any
    /// motion of the model can take, for steps of `dt` s (0 for the continuous model).
    pub fn lower_bound(&self, start: [f64; 2], goal: [f64; 2], tolerance: [f64; 2], dt: f64) -> f64 {
        // The stick's least time constants, moving in and out, at any swing speed.
        let c = &self.config;
        let (tau_in, tau_out) =
            (c.stick_tau + c.stick_tau_coupling.min(0.0), c.stick_tau - c.stick_tau_coupling.max(0.0));
        let step_motion = if dt > 0.0 { self.stick.range() * (1.0 - (-dt / tau_in.min(tau_out)).exp()) } else { 0.0 };
        let swing = self.swing_bound(start, goal, tolerance, tau_in, tau_out, step_motion);
        let stick = self.stick_alone_bound(start[1], goal[1], tolerance[1], tau_in, tau_out);
        (swing.max(stick) - dt).max(0.0)
    }

    /// The stick's least time to its tolerance band at its fastest lag, s.
    fn stick_alone_bound(&self, start: f64, goal: f64, tolerance: f64, tau_in: f64, tau_out: f64) -> f64 {
        match lag_log_distance(start, goal, tolerance, [self.stick.min, self.stick.max]) {
            Some((distance, true)) => tau_out * distance,
            Some((distance, false)) => tau_in * distance,
            None => 0.0,
        }
    }

    /// The least T at which the swing, at its fastest for the stick's floor, reaches its
    /// tolerance band, s (0 when it starts inside it).
    fn swing_bound(
        &self,
        start: [f64; 2],
        goal: [f64; 2],
        tolerance: [f64; 2],
        tau_in: f64,
        tau_out: f64,
        step_motion: f64,
    ) -> f64 {
        let Some((needed, _)) = lag_log_distance(start[0], goal[0], tolerance[0], [self.swing.min, self.swing.max])
        else {
            return 0.0;
        };
        let (stick_lo, stick_hi) = (self.stick.min, self.stick.max);
        // The stick's floor: no further in than its fastest lag from the start allows, and far
        // enough out to reach the goal band's lower edge by T at its fastest lag out.
        let moving_in = |t: f64| stick_lo + (start[1] - stick_lo).max(0.0) * (-t / tau_in).exp();
        let target = goal[1] - tolerance[1];
        let getting_out = |t: f64, horizon: f64| stick_hi - (stick_hi - target) * ((horizon - t) / tau_out).exp();
        // ∫₀ᵀ dt/τ_sw, from above: on each piece the in-floor (falling) is least at the piece's
        // end and the out-floor (rising) at its start, and 1/τ_sw falls with the reach.
        let gain = |horizon: f64| {
            let h = horizon / PIECES as f64;
            (0..PIECES)
                .map(|i| {
                    let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
                    let reach = moving_in(b).max(getting_out(a, horizon)).clamp(stick_lo, stick_hi);
                    h / self.swing_tau((reach - step_motion).max(stick_lo))
                })
                .sum::<f64>()
        };
        // The least T with gain(T) ≥ needed: gain grows with T.
        let (mut a, mut b) = (0.0, 1.0);
        while gain(b) < needed {
            (a, b) = (b, 2.0 * b);
            if b > 1e6 {
                return f64::INFINITY;
            }
        }
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if gain(m) < needed { a = m } else { b = m }
        }
        a
    }
}

/// How far, in the logarithm a first-order lag covers at unit rate, a joint in `[lo, hi]` has to go
/// from `start` to the near edge of the band `goal ± tolerance`, and whether toward larger values:
/// a lag toward `hi` moves as d/dt ln(hi − q) = −1/τ at most. `None` when it starts in the band.
fn lag_log_distance(start: f64, goal: f64, tolerance: f64, [lo, hi]: [f64; 2]) -> Option<(f64, bool)> {
    if start < goal - tolerance {
        Some((((hi - start) / (hi - (goal - tolerance))).ln(), true))
    } else if start > goal + tolerance {
        Some((((start - lo) / ((goal + tolerance) - lo)).ln(), false))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use crate::actuators::first_order_two_joint::tests::uncoupled;

    fn deg(x: f64) -> f64 {
        x.to_radians()
    }

    #[test]
    fn without_coupling_the_bound_is_the_closed_form_optimum() {
        // Constant time constants (1.5 s swing): the optimum commands the swing to 210° all the
        // way, 178° of 210° in 1.5·ln(210/32) s, and the stick need not move.
        let m = uncoupled();
        let exact = 1.5 * (210.0f64 / 32.0).ln();
        let bound = m.lower_bound([0.0, deg(-90.0)], [deg(180.0), deg(-90.0)], [deg(2.0); 2], 0.0);
        assert!(bound <= exact && bound > 0.999 * exact, "{bound} vs {exact}");
    }
}
