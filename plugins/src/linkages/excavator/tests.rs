//! The excavator linkage against the data sheet, hand calculations and the laws of mechanics.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

use super::*;

fn machine(payload: f64) -> Excavator {
    ExcavatorConfig { payload_mass: payload, ..Default::default() }.excavator().unwrap()
}

/// A configuration from unit-box coordinates, inside the joint limits.
fn at(e: &Excavator, u: [f64; 4]) -> Vec<f64> {
    e.joints().iter().zip(u).map(|(j, u)| j.from_unit(u)).collect()
}

#[test]
fn joint_ranges_derived_from_the_strokes_match_the_data_sheet() {
    let e = machine(0.0);
    let deg = |j: usize| [e.joints()[j].min.to_degrees(), e.joints()[j].max.to_degrees()];
    let [b0, b1] = deg(1);
    let [s0, s1] = deg(2);
    assert!((b0 + 16.5).abs() < 0.2 && (b1 - 54.3).abs() < 0.2, "boom {b0}..{b1}");
    assert!((s0 + 145.7).abs() < 0.2 && (s1 + 22.3).abs() < 0.2, "stick {s0}..{s1}");
    // The bucket's range is where its cylinder runs from closed to fully out through the
    // four-bar: at each end the cylinder is at a stroke end, and in between the four-bar closes
    // and the length changes monotonically (one joint angle per cylinder length).
    let (k0, k1) = (e.joints()[3].min, e.joints()[3].max);
    let [closed, stroke] = BUCKET_STROKE;
    let length = |t: f64| e.actuators(&[0.0, 0.0, -1.5, t]).0[3];
    let ends = [length(k0), length(k1)];
    assert!((ends[0].min(ends[1]) - closed).abs() < 1e-6, "bucket cylinder at the range ends: {ends:?}");
    assert!((ends[0].max(ends[1]) - (closed + stroke)).abs() < 1e-6, "bucket cylinder at the range ends: {ends:?}");
    let samples: Vec<f64> = (0..=200).map(|i| length(k0 + (k1 - k0) * f64::from(i) / 200.0)).collect();
    assert!(samples.iter().all(|l| l.is_finite()), "the four-bar closes across the range");
    let rising = samples[1] > samples[0];
    assert!(samples.windows(2).all(|w| (w[1] > w[0]) == rising), "the cylinder length is monotone in the angle");
    // The span this geometry gives (134°), a typical bucket rotation for the class.
    let span = (k1 - k0).to_degrees();
    assert!((span - 134.1).abs() < 0.5, "bucket span {span}°");
    // At the range ends the cylinders are closed and fully out.
    let q = [0.0, e.joints()[1].max, e.joints()[2].min, e.joints()[3].min];
    let (l, _) = e.actuators(&q);
    assert!((l[1] - 3.73).abs() < 1e-6 && (l[2] - 3.90).abs() < 1e-6, "{l:?}");
}

#[test]
fn static_holding_torques_match_a_hand_calculation() {
    // Boom horizontal, stick hanging straight down, bucket in line with the stick: every
    // centre of mass's horizontal distance from the boom pivot, by hand from the data sheet.
    let e = machine(0.0);
    let q = [0.0, 0.0, (-90f64).to_radians(), 0.0];
    let g = 9.81;
    let boom = 1307.0 * 3.44;
    let stick = 700.5 * (7.11 + 0.296); // the stick frame turned −90°: (1.176, 0.296) → (0.296, −1.176)
    let bucket = 900.0 * (7.11 - 0.53); // (1.02, −0.53) → (−0.53, −1.02)
    let expected_boom = g * (boom + stick + bucket);
    let expected_stick = g * (700.5 * 0.296 - 900.0 * 0.53);
    let expected_bucket = g * 900.0 * (-0.53);
    let (_, gravity) = e.arm.bias_and_gravity(&q, &[0.0; 4]);
    assert!((gravity[1] - expected_boom).abs() < 1e-6 * expected_boom, "{} vs {expected_boom}", gravity[1]);
    assert!((gravity[2] - expected_stick).abs() < 1e-6, "{} vs {expected_stick}", gravity[2]);
    assert!((gravity[3] - expected_bucket).abs() < 1e-6, "{} vs {expected_bucket}", gravity[3]);
    assert!(gravity[0].abs() < 1e-9, "gravity does not turn the swing");
}

#[test]
fn the_mass_matrix_is_symmetric_positive_definite_over_the_whole_range() {
    let e = machine(2000.0);
    let steps = 6;
    for i in 0..steps * steps * steps * steps {
        let u = [i % steps, (i / steps) % steps, (i / steps / steps) % steps, i / steps / steps / steps]
            .map(|k| f64::from(k) / f64::from(steps - 1));
        let m = e.arm.mass_matrix(&at(&e, u));
        assert!((&m - m.transpose()).abs().max() < 1e-9);
        assert!(m.clone().cholesky().is_some(), "not positive definite at {u:?}: {m}");
    }
}

#[test]
fn the_swing_inertia_grows_with_the_reach() {
    let e = machine(0.0);
    let swing_inertia = |stick: f64| e.arm.mass_matrix(&[0.0, 0.3, stick, -0.5])[(0, 0)];
    assert!(swing_inertia(e.joints()[2].max) > 1.3 * swing_inertia(e.joints()[2].min));
}

/// ∂M/∂q_k by central differences.
fn mass_derivatives(e: &Excavator, q: &[f64]) -> Vec<DMatrix<f64>> {
    let h = 1e-6;
    (0..4)
        .map(|k| {
            let (mut a, mut b) = (q.to_vec(), q.to_vec());
            a[k] += h;
            b[k] -= h;
            (e.arm.mass_matrix(&a) - e.arm.mass_matrix(&b)) / (2.0 * h)
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_closed_form_mass_matrix_is_the_one_inverse_dynamics_gives(u in proptest::array::uniform4(0.0f64..1.0), payload in 0.0f64..2000.0) {
        let e = machine(payload);
        let q = at(&e, u);
        let m = e.dynamics(&q, &[0.0; 4]).unwrap().mass;
        // The whole matrix in the closed form, against the columns of inverse dynamics.
        let mut closed = [0.0; 16];
        prop_assert!(!e.mass_matrix(&q, &mut [0.0; 9]), "a 3 x 3 `out` is refused");
        prop_assert!(e.mass_matrix(&q, &mut closed));
        let scale = m.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        for j in 0..4 {
            for k in 0..4 {
                let (c, r) = (closed[4 * j + k], m[(j, k)]);
                prop_assert!((c - r).abs() <= 1e-9 * scale, "M[{}][{}]: {} vs {}", j, k, c, r);
            }
        }
    }

    #[test]
    fn the_trait_defaults_from_the_dynamics_agree_with_the_excavator_s_own_passes(u in proptest::array::uniform4(0.0f64..1.0), qd in proptest::array::uniform4(-1.0f64..1.0), qdd in proptest::array::uniform4(-5.0f64..5.0)) {
        // A linkage that gives only its dynamics gets its inertias and accelerating loads from
        // `LinkageModel`'s defaults; the excavator's closed form and single pass must agree.
        struct DynamicsOnly(Excavator);
        impl LinkageModel for DynamicsOnly {
            fn joints(&self) -> &[Joint] {
                self.0.joints()
            }
            fn tip(&self, q: &[f64]) -> nalgebra::Point3<f64> {
                self.0.tip(q)
            }
            fn link_points(&self, q: &[f64], out: &mut Vec<nalgebra::Point3<f64>>) {
                self.0.link_points(q, out);
            }
            fn dynamics(&self, q: &[f64], qd: &[f64]) -> Option<LinkageDynamics> {
                self.0.dynamics(q, qd)
            }
        }
        let plain = DynamicsOnly(machine(1000.0));
        let e = machine(1000.0);
        let q = at(&e, u);
        let state = MachineState { t: 0.0, q: q.clone(), qd: qd.to_vec() };
        let (_, dl) = e.actuators(&q);
        let (mut own, mut default) = ([0.0; 4], [0.0; 4]);
        let (mut own_mass, mut default_mass) = ([0.0; 16], [0.0; 16]);
        prop_assert!(e.mass_matrix(&q, &mut own_mass) && plain.mass_matrix(&q, &mut default_mass));
        prop_assert!(!plain.mass_matrix(&q, &mut [0.0; 4]), "an `out` of another length is refused");
        let scale = own_mass.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        for (i, (a, b)) in own_mass.iter().zip(&default_mass).enumerate() {
            prop_assert!((a - b).abs() <= 1e-9 * scale, "mass {}: {} vs {}", i, a, b);
        }
        prop_assert!(e.actuator_loads_accelerating(&state, &qdd, &dl, &mut own));
        prop_assert!(plain.actuator_loads_accelerating(&state, &qdd, &dl, &mut default));
        for j in 0..4 {
            prop_assert!((own[j] - default[j]).abs() <= 1e-7 * own[j].abs().max(1.0), "load {}: {} vs {}", j, own[j], default[j]);
        }
    }

    #[test]
    fn the_loads_of_an_accelerating_linkage_are_its_equation_of_motion(u in proptest::array::uniform4(0.0f64..1.0), qd in proptest::array::uniform4(-1.0f64..1.0), qdd in proptest::array::uniform4(-5.0f64..5.0), payload in 0.0f64..2000.0) {
        // One inverse-dynamics pass against M(q)·q̈ + V(q, q̇) + G(q) from the mass matrix, through
        // the actuator map; with q̈ = 0 they are the loads that hold the state.
        let e = machine(payload);
        let q = at(&e, u);
        let state = MachineState { t: 0.0, q: q.clone(), qd: qd.to_vec() };
        let (_, dl) = e.actuators(&q);
        let d = e.dynamics(&q, &qd).unwrap();
        let tau = &d.mass * DVector::from_row_slice(&qdd) + &d.bias;
        let mut loads = [0.0; 4];
        prop_assert!(e.actuator_loads_accelerating(&state, &qdd, &dl, &mut loads));
        for j in 0..4 {
            let expected = tau[j] / dl[j];
            prop_assert!((loads[j] - expected).abs() <= 1e-7 * expected.abs().max(1.0), "joint {}: {} vs {}", j, loads[j], expected);
        }
        let mut held = [0.0; 4];
        prop_assert!(e.actuator_loads(&state, &mut held));
        let mut still = [0.0; 4];
        prop_assert!(e.actuator_loads_accelerating(&state, &[0.0; 4], &dl, &mut still));
        // The same pass: bit for bit.
        prop_assert_eq!(held.map(f64::to_bits), still.map(f64::to_bits));
        // Slices that do not hold the four joints are refused, and `out` is left alone.
        let mut five = [7.0; 5];
        prop_assert!(!e.actuator_loads_accelerating(&state, &qdd, &dl, &mut five), "an `out` of five");
        prop_assert_eq!(five.map(f64::to_bits), [7.0_f64; 5].map(f64::to_bits));
        prop_assert!(!e.actuator_loads_accelerating(&state, &qdd[..3], &dl, &mut loads), "three accelerations");
        prop_assert!(!e.actuator_loads_accelerating(&state, &qdd, &dl[..3], &mut loads), "three actuator rates");
    }

    #[test]
    fn the_holding_pass_is_inverse_dynamics_at_rest_accelerations_to_the_last_bit(u in proptest::array::uniform4(0.0f64..1.0), qd in proptest::array::uniform4(-1.5f64..1.5), payload in 0.0f64..2000.0) {
        // The pass written out for an arm in its plane leaves out only terms that are 0 there:
        // the same numbers as the general pass, bit for bit (a signed zero aside, + 0.0).
        let e = machine(payload);
        prop_assert!(e.arm.lies_in_its_plane());
        let plane = e.arm.plane(&at(&e, u));
        let held = e.arm.holding_at(&plane, &qd);
        let general = e.arm.inverse_dynamics_at(&plane, &qd, &[0.0; 4], 1.0);
        prop_assert_eq!(held.map(|t| (t + 0.0).to_bits()), general.map(|t| (t + 0.0).to_bits()));
        // An arm out of its plane takes the general pass.
        let mut tilted = e.arm.clone();
        tilted.bodies[2].com.z = 0.3;
        prop_assert!(!tilted.lies_in_its_plane());
        let plane = tilted.plane(&at(&e, u));
        let general = tilted.inverse_dynamics_at(&plane, &qd, &[0.0; 4], 1.0);
        prop_assert_eq!(tilted.holding_at(&plane, &qd).map(f64::to_bits), general.map(f64::to_bits));
    }

    #[test]
    fn the_map_and_the_loads_in_one_call_are_the_two_calls_results(u in proptest::array::uniform4(0.0f64..1.0), qd in proptest::array::uniform4(-1.0f64..1.0), payload in 0.0f64..2000.0) {
        // One call shares the joints' sines and cosines (the stick's and the bucket's own angles
        // from the bodies' by the angle-difference formulas): the same numbers to rounding.
        let e = machine(payload);
        let state = MachineState { t: 0.0, q: at(&e, u), qd: qd.to_vec() };
        let (mut length, mut dlength, mut loads) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        prop_assert!(e.actuator_geometry_and_loads(&state, &mut length, &mut dlength, &mut loads));
        let (l, dl) = e.actuators(&state.q);
        let mut held = [0.0; 4];
        prop_assert!(e.actuator_loads(&state, &mut held));
        for j in 0..4 {
            for (name, one, two) in [("length", length[j], l[j]), ("rate", dlength[j], dl[j]), ("load", loads[j], held[j])] {
                prop_assert!((one - two).abs() <= 1e-12 * two.abs().max(1.0), "{} {}: {} vs {}", name, j, one, two);
            }
        }
        // Slices that do not hold the four joints are refused.
        prop_assert!(!e.actuator_geometry_and_loads(&state, &mut length, &mut dlength, &mut [0.0; 3]));
    }

    #[test]
    fn kinetic_energy_from_the_bodies_is_half_qdot_m_qdot(u in proptest::array::uniform4(0.0f64..1.0), qd in proptest::array::uniform4(-1.0f64..1.0)) {
        let e = machine(1000.0);
        let q = at(&e, u);
        let v = DVector::from_row_slice(&qd);
        let from_m = 0.5 * (v.transpose() * e.arm.mass_matrix(&q) * &v)[(0, 0)];
        let direct = e.arm.kinetic_energy(&q, &qd);
        prop_assert!((from_m - direct).abs() <= 1e-9 * direct.max(1.0), "{from_m} vs {direct}");
    }

    #[test]
    fn gravity_terms_are_the_gradient_of_the_potential(u in proptest::array::uniform4(0.0f64..1.0)) {
        let e = machine(1000.0);
        let q = at(&e, u);
        let (_, gravity) = e.arm.bias_and_gravity(&q, &[0.0; 4]);
        for k in 0..4 {
            let h = 1e-6;
            let (mut a, mut b) = (q.clone(), q.clone());
            a[k] += h;
            b[k] -= h;
            let fd = (e.arm.potential_energy(&a) - e.arm.potential_energy(&b)) / (2.0 * h);
            prop_assert!((gravity[k] - fd).abs() < 1e-4 * gravity.amax().max(1.0), "joint {k}: {} vs {fd}", gravity[k]);
        }
    }

    #[test]
    fn inverse_dynamics_match_the_lagrangian_by_finite_differences(
        u in proptest::array::uniform4(0.0f64..1.0), qd in proptest::array::uniform4(-1.0f64..1.0), qdd in proptest::array::uniform4(-2.0f64..2.0)
    ) {
        // τ = d/dt(∂T/∂q̇) − ∂T/∂q + ∂U/∂q = M q̈ + Ṁ q̇ − ½ [q̇ᵀ ∂_k M q̇]_k + ∇U.
        let e = machine(1000.0);
        let q = at(&e, u);
        let v = DVector::from_row_slice(&qd);
        let dm = mass_derivatives(&e, &q);
        let m_dot: DMatrix<f64> = dm.iter().zip(&qd).map(|(d, r)| d * *r).fold(DMatrix::zeros(4, 4), |a, b| a + b);
        let mut tau = e.arm.mass_matrix(&q) * DVector::from_row_slice(&qdd) + &m_dot * &v;
        let h = 1e-6;
        for k in 0..4 {
            tau[k] -= 0.5 * (v.transpose() * &dm[k] * &v)[(0, 0)];
            let (mut a, mut b) = (q.clone(), q.clone());
            a[k] += h;
            b[k] -= h;
            tau[k] += (e.arm.potential_energy(&a) - e.arm.potential_energy(&b)) / (2.0 * h);
        }
        let rnea = e.arm.inverse_dynamics(&q, &qd, &qdd, 1.0);
        for k in 0..4 {
            prop_assert!((rnea[k] - tau[k]).abs() < 1e-4 * tau.amax().max(1.0), "joint {k}: {} vs {}", rnea[k], tau[k]);
        }
    }

    #[test]
    fn m_dot_minus_two_c_is_skew_symmetric(u in proptest::array::uniform4(0.0f64..1.0), qd in proptest::array::uniform4(-1.0f64..1.0)) {
        // C from the Christoffel symbols of M: C_ij = Σ_k ½ (∂_k M_ij + ∂_j M_ik − ∂_i M_jk) q̇_k;
        // its product with q̇ must be the velocity part of the bias, V = bias − G.
        let e = machine(1000.0);
        let q = at(&e, u);
        let dm = mass_derivatives(&e, &q);
        let c = DMatrix::from_fn(4, 4, |i, j| (0..4).map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k]).sum::<f64>());
        let m_dot: DMatrix<f64> = dm.iter().zip(&qd).map(|(d, r)| d * *r).fold(DMatrix::zeros(4, 4), |a, b| a + b);
        let n = &m_dot - &c * 2.0;
        let scale = m_dot.amax().max(1.0);
        prop_assert!((&n + n.transpose()).amax() < 1e-5 * scale, "{}", (&n + n.transpose()).amax());
        let (bias, gravity) = e.arm.bias_and_gravity(&q, &qd);
        let v = &c * DVector::from_row_slice(&qd);
        prop_assert!((&bias - &gravity - &v).amax() < 1e-4 * v.amax().max(1.0));
    }

    #[test]
    fn inverse_kinematics_round_trips_forward_kinematics(u in proptest::array::uniform4(0.02f64..0.98), by_bucket in any::<bool>()) {
        let orientation = if by_bucket { TipOrientation::Bucket } else { TipOrientation::Pitch };
        let e = ExcavatorConfig { tip_orientation: orientation, ..Default::default() }.excavator().unwrap();
        let q = at(&e, u);
        let mut c = Vec::new();
        e.tip_coordinates(&q, &mut c);
        let ik = e.inverse_kinematics(&c, &q).unwrap();
        prop_assert!(ik.residual < 1e-9, "{}", ik.residual);
        let mut back = Vec::new();
        e.tip_coordinates(&ik.q, &mut back);
        for (a, b) in c.iter().zip(&back) {
            prop_assert!((a - b).abs() < 1e-9);
        }
    }
}

#[test]
fn an_unreachable_tip_gets_a_residual_not_a_crash() {
    let e = machine(0.0);
    let far = e.inverse_kinematics(&[30.0, 2.0, 0.0, 0.0], &[0.0; 4]).unwrap();
    assert!(far.residual > 10.0, "{}", far.residual);
    for (q, j) in far.q.iter().zip(e.joints()) {
        assert!(*q >= j.min - 1e-12 && *q <= j.max + 1e-12);
    }
    assert!(matches!(e.inverse_kinematics(&[1.0, 2.0], &[0.0; 4]), Err(KinematicsError::WrongLength { .. })));
}

#[test]
fn a_passive_arm_under_gravity_conserves_energy() {
    let e = machine(2000.0);
    let energy = |q: &[f64], qd: &[f64]| e.arm.kinetic_energy(q, qd) + e.arm.potential_energy(q);
    let accel = |q: &[f64], qd: &[f64]| -> Vec<f64> {
        let (bias, _) = e.arm.bias_and_gravity(q, qd);
        let m = e.arm.mass_matrix(q);
        m.cholesky().unwrap().solve(&(-bias)).iter().copied().collect()
    };
    let mut q = vec![0.0, 0.4, -1.2, -0.8];
    let mut qd = vec![0.3, 0.0, 0.2, -0.1];
    let e0 = energy(&q, &qd);
    let dt = 1e-3;
    for _ in 0..1000 {
        // Classical Runge–Kutta on (q, q̇).
        let add = |x: &[f64], k: &[f64], s: f64| -> Vec<f64> { x.iter().zip(k).map(|(a, b)| a + s * b).collect() };
        let k1v = accel(&q, &qd);
        let k1q = qd.clone();
        let (q2, v2) = (add(&q, &k1q, dt / 2.0), add(&qd, &k1v, dt / 2.0));
        let k2v = accel(&q2, &v2);
        let (q3, v3) = (add(&q, &v2, dt / 2.0), add(&qd, &k2v, dt / 2.0));
        let k3v = accel(&q3, &v3);
        let (q4, v4) = (add(&q, &v3, dt), add(&qd, &k3v, dt));
        let k4v = accel(&q4, &v4);
        for i in 0..4 {
            q[i] += dt / 6.0 * (k1q[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            qd[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
    }
    let drift = (energy(&q, &qd) - e0).abs() / e0.abs();
    assert!(drift < 1e-7, "relative energy drift {drift}");
    assert!(qd.iter().any(|v| v.abs() > 0.5), "the arm fell: the test exercised the dynamics");
}
