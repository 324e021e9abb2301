//! The learned swing motor's line oil (`take_up = "oil_column"`): the motor's torque is its
//! ports' pressure difference, which the flow its valve passes builds against the flow the
//! turning motor swallows, through the oil's stiffness. The swing table gives the torque at which
//! the valve passes the flow of a speed u; stepped through the oil, the table is read at u, and u
//! follows the swing's own speed ω as the oil lets it: with c = −∂T/∂u the table's slope and k the
//! oil's torsional stiffness, dT/dt = −c·u̇ = k·(s·u − ω) (s the pumps' flow share). Where the
//! torque hardly depends on the speed (a relief's plateau) u follows ω at once; where it falls
//! steeply (a closing meter-out, a motor that swallows all its pump gives it) the oil delays the
//! torque by c/k, and after a brake the oil it compressed turns the swing back, as the dynamic
//! mode's does. Stiff oil (k → ∞) is the steady-state table read at ω.
//!
//! The table's torque is a steady state, which the motor reaches only once the pump's flow has
//! compressed the oil between them: with the spool open the inlet port joins the pump's own oil,
//! so a torque that drives the swing builds at most at k_in·(s·u_full − ω) a second, with k_in the
//! inlet's and the pump's oil's stiffness and u_full the speed at which the motor swallows the
//! pump's whole flow. On a relief's plateau, where the table's torque does not depend on the speed,
//! that is what delays the swing's start, as the dynamic mode's pump pressure rises over about
//! 0.06 s.

use hexopt_core::traits::MotorOil;

/// Within this swing spool of neutral the swing is stepped on its table's steady torque at its
/// own speed: the valve's inlet is shut within its 1 mm dead band, where the rebound damping
/// valve joins the ports as their oil would spring the upper structure back, and nearly shut to
/// 2 mm, m. (Chosen on the replays against the dynamic mode: the book's learned-model chapter.)
pub(super) const STEADY_BAND: f64 = 0.002;

/// The swing motor's line oil and the speed at which the swing table reads its torque.
#[derive(Debug, Clone, Copy)]
pub(super) struct SwingOil {
    /// The oil's torsional stiffness at the motor's shaft, N·m/rad.
    stiffness: f64,
    /// The inlet's and the pump's oil's torsional stiffness at the motor's shaft, N·m/rad.
    inlet_stiffness: f64,
    /// The motor's speed at which it swallows its pump's whole flow, rad/s at its shaft.
    full_flow_speed: f64,
    /// The speed u the table is read at (the table's swing speed, rad/s at the joint); `None`
    /// while the swing is stepped on its steady torque.
    table_speed: Option<f64>,
    /// The torque the swing was stepped on last, N·m at the joint; `None` before a rollout's first
    /// step.
    delivered: Option<f64>,
}

/// What the swing's step of the oil starts from: the table's torque and its slope along its
/// speed at the speed the table is read at, and the joint's load and inertia.
pub(super) struct SwingStep {
    /// The table's torque at u, N·m at the joint.
    pub torque: f64,
    /// ∂T/∂u there, N·m·s/rad.
    pub slope: f64,
    /// The load against it (the linkage's, at the joint), N·m.
    pub load: f64,
    /// The upper structure's inertia about the swing axis, kg·m².
    pub inertia: f64,
    /// The gear ratio, motor radians a joint radian.
    pub ratio: f64,
    /// The share of its demanded flow pump 2 gives (the engine's cut), s.
    pub flow_share: f64,
}

impl SwingOil {
    /// The swing motor's oil `oil`, the swing at rest.
    pub(super) fn new(oil: &MotorOil) -> SwingOil {
        SwingOil {
            stiffness: oil.stiffness(),
            inlet_stiffness: oil.inlet_stiffness(),
            full_flow_speed: oil.full_flow_speed(),
            table_speed: None,
            delivered: None,
        }
    }

    /// A new rollout: the swing at rest, its oil at the holding torque.
    pub(super) fn reset(&mut self) {
        self.table_speed = None;
        self.delivered = None;
    }

    /// The table's `torque` (N·m at the joint) as far as the pump's flow can have built it over a
    /// step of `dt` (s) from the torque of the step before: a torque driving the swing the way its
    /// spool turns it (`direction`, the spool's sign) rises at most by
    /// dt·k_in·(s·u_full − ω), ω the swing's `speed` (rad/s), with k_in and u_full taken to the
    /// joint through `step`'s gear ratio and s its flow share. Elsewhere, and at a rollout's first
    /// step, the table's torque.
    pub(super) fn built(&self, torque: f64, direction: f64, step: &SwingStep, speed: f64, dt: f64) -> f64 {
        let Some(before) = self.delivered else { return torque };
        let k = self.inlet_stiffness * step.ratio * step.ratio;
        let full_flow_speed = self.full_flow_speed / step.ratio;
        let rise = (dt * k * (step.flow_share * full_flow_speed - direction * speed)).max(0.0);
        if (torque - before) * direction > rise { before + direction * rise } else { torque }
    }

    /// The speed the swing table is to be read at: u, or `steady` (the swing's own, in the
    /// table's terms) where the oil has none yet.
    pub(super) fn table_speed(&self, steady: f64) -> f64 {
        self.table_speed.unwrap_or(steady)
    }

    /// The swing stepped on its steady `torque` (N·m at the joint; its spool within
    /// [`STEADY_BAND`]): u is dropped, and taken up again from the swing's speed once the spool
    /// opens, and the torque is where the oil's next torque builds from.
    pub(super) fn release(&mut self, torque: f64) {
        self.table_speed = None;
        self.delivered = Some(torque);
    }

    /// One step of `dt` (s) from the swing's speed `speed` (rad/s) at u = `table_speed`, backward
    /// Euler on ω and u together, the torque linear in u about it: returns the swing's new speed.
    /// `step`'s torque is where the oil's next torque builds from ([`SwingOil::built`]).
    pub(super) fn step(&mut self, step: &SwingStep, speed: f64, table_speed: f64, dt: f64) -> f64 {
        self.delivered = Some(step.torque);
        let k = self.stiffness * step.ratio * step.ratio;
        let c = (-step.slope).max(0.0);
        let s = step.flow_share;
        // With u′ = (c·u + dt·k·ω′) / (c + dt·k·s), the oil's torque on the swing is that of a
        // damper of g = dt·k·c / (c + dt·k·s) towards s·u.
        let g = dt * k * c / (c + dt * k * s);
        let new_speed =
            (step.inertia * speed + dt * (step.torque - step.load + g * s * table_speed)) / (step.inertia + dt * g);
        self.table_speed = Some((c * table_speed + dt * k * new_speed) / (c + dt * k * s));
        new_speed
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    fn oil() -> SwingOil {
        SwingOil::new(&MotorOil {
            displacement: 74.0e3 / 106.0 / 29.4e6,
            port_volume: 0.002,
            pump_volume: 0.005,
            pump_flow: 3.575e-3,
            bulk_modulus: 1.0e9,
        })
    }

    /// The shipped machine's swing, at a steady torque that falls with the speed.
    fn swing(speed: f64) -> SwingStep {
        let c = 2.0e5;
        SwingStep { torque: 5.0e4 - c * speed, slope: -c, load: 0.0, inertia: 2.5e5, ratio: 106.0, flow_share: 1.0 }
    }

    #[test]
    fn stiff_oil_is_the_steady_tables_backward_euler() {
        let mut stiff = SwingOil { stiffness: 1e30, ..oil() };
        let (speed, dt) = (0.1, 0.01);
        let step = swing(speed);
        let new = stiff.step(&step, speed, speed, dt);
        // The steady scheme: ω′ = ω + dt·(T − L)/I / (1 − dt·(∂T/∂ω)/I).
        let steady = speed + dt * (step.torque - step.load) / step.inertia / (1.0 - dt * step.slope / step.inertia);
        assert!((new - steady).abs() < 1e-9, "{new} against {steady}");
        assert!((stiff.table_speed(0.0) - new).abs() < 1e-9, "u follows ω at once");
    }

    #[test]
    fn the_oil_settles_on_the_steady_speed_and_its_torque_lags_behind_the_speed() {
        // From rest the swing settles where the table's torque is zero (0.25 rad/s), u with it.
        // The opened spool gives the stall torque at once (u = 0); as the swing speeds up, the
        // oil's pressure falls only as its turning lets the ports' oil expand, and u, the speed
        // of the flow the valve passes at that pressure, stays behind the swing's.
        let mut oil = oil();
        let (mut speed, mut u, dt) = (0.0, 0.0, 0.005);
        for i in 0..20_000 {
            let step = swing(u);
            speed = oil.step(&step, speed, u, dt);
            u = oil.table_speed(speed);
            if i == 100 {
                assert!(0.0 < u && u < speed, "the flow's speed {u} behind the swing's {speed} as it speeds up");
            }
        }
        assert!((speed - 0.25).abs() < 1e-6 && (u - 0.25).abs() < 1e-6, "{speed} {u}");
    }

    #[test]
    fn a_table_flat_along_the_speed_gives_its_torque_at_once() {
        // A relief's plateau: the torque does not depend on the speed, and u follows ω.
        let mut oil = oil();
        let step = SwingStep { slope: 0.0, ..swing(0.0) };
        let speed = oil.step(&step, 0.2, 0.5, 0.01);
        assert!((speed - (0.2 + 0.01 * step.torque / step.inertia)).abs() < 1e-12);
        assert!((oil.table_speed(0.0) - speed).abs() < 1e-12);
    }

    #[test]
    fn a_relief_torque_builds_as_the_pumps_flow_compresses_the_inlets_oil() {
        // From rest, the spool thrown open on the relief's 74 kN·m plateau: the shipped machine's
        // pump (214.5 L/min into 5 L of its own oil and 2 L of the port's) takes about 0.06 s to
        // raise it, as the dynamic mode's pump pressure does.
        let mut oil = oil();
        let (dt, relief, inertia) = (0.001, 74.0e3, 2.5e5);
        let step = SwingStep { torque: relief, slope: 0.0, inertia, ..swing(0.0) };
        let (mut speed, mut torque) = (0.0, 0.0);
        // At rest on its steady torque before the spool opens.
        oil.release(torque);
        let mut reached = None;
        for i in 1..=200 {
            let built = oil.built(relief, 1.0, &step, speed, dt);
            let k = oil.inlet_stiffness * 106.0 * 106.0;
            let most = dt * k * (oil.full_flow_speed / 106.0 - speed);
            assert!(built - torque <= most * (1.0 + 1e-12), "rose {} in a step, at most {most}", built - torque);
            assert!(built <= relief);
            torque = built;
            // On the plateau the oil's step is the built torque's push on the swing's inertia.
            speed = oil.step(&SwingStep { torque, ..step }, speed, speed, dt);
            if reached.is_none() && torque >= relief {
                reached = Some(f64::from(i) * dt);
            }
        }
        let reached = reached.expect("the torque reaches the relief's");
        assert!((0.04..0.08).contains(&reached), "the relief's torque reached after {reached} s");
    }

    #[test]
    fn a_torque_that_falls_or_brakes_is_given_at_once() {
        let mut oil = oil();
        let step = swing(0.0);
        let given = |oil: &SwingOil, torque: f64, speed: f64| oil.built(torque, 1.0, &step, speed, 0.02).to_bits();
        assert_eq!(given(&oil, 5.0e4, 0.0), 5.0e4f64.to_bits(), "a rollout's first step");
        oil.release(6.0e4);
        assert_eq!(given(&oil, 2.0e4, 0.3), 2.0e4f64.to_bits(), "a torque falling from the last");
        assert_eq!(given(&oil, -4.0e4, 0.3), (-4.0e4f64).to_bits(), "a torque against the spool's way");
    }

    proptest! {
        #[test]
        fn a_swing_at_its_steady_speed_stays_there(
            speed in -0.8f64..0.8,
            slope in -3.0e6f64..0.0,
            load in -6.0e4f64..6.0e4,
            inertia in 1.0e5f64..4.0e5,
            share in 0.3f64..1.0,
            dt in 1.0e-3f64..0.05,
        ) {
            // At the table's steady state the torque meets the load and the flow the swing's
            // speed (s·u = ω): the oil neither compresses nor expands, and nothing moves.
            let mut oil = oil();
            let u = speed / share;
            let step = SwingStep { torque: load, slope, load, inertia, ratio: 106.0, flow_share: share };
            let new = oil.step(&step, speed, u, dt);
            prop_assert!((new - speed).abs() < 1e-12 * (1.0 + speed.abs()), "{new} from {speed}");
            prop_assert!((oil.table_speed(0.0) - u).abs() < 1e-9 * (1.0 + u.abs()));
        }

        #[test]
        fn the_oil_moves_the_tables_speed_part_of_the_way_to_the_swings_own(
            speed in -0.8f64..0.8,
            u in -0.8f64..0.8,
            slope in -3.0e6f64..0.0,
            torque in -7.4e4f64..7.4e4,
            inertia in 1.0e5f64..4.0e5,
            share in 0.3f64..1.0,
            dt in 1.0e-3f64..0.05,
        ) {
            // The torque the step applies, T(u′) on the table's tangent at u, lies between the
            // table's torque at u and the torque at the speed the swing's own flow asks for
            // (ω′/s, the stiff-oil torque): the oil moves u part of the way from one to the other.
            let mut oil = oil();
            let step = SwingStep { torque, slope, load: 0.0, inertia, ratio: 106.0, flow_share: share };
            let new = oil.step(&step, speed, u, dt);
            let u_new = oil.table_speed(0.0);
            let (lo, hi) = (u.min(new / share), u.max(new / share));
            prop_assert!(u_new >= lo - 1e-12 && u_new <= hi + 1e-12, "u′ {u_new} outside [{lo}, {hi}]");
            let applied = inertia * (new - speed) / dt;
            let at_u_new = torque + slope * (u_new - u);
            prop_assert!((applied - at_u_new).abs() < 1e-6 * (1.0 + torque.abs()), "{applied} against {at_u_new}");
        }
    }
}
