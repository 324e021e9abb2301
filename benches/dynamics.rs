//! Speed of the excavator linkage's dynamics: one inverse-dynamics evaluation (Newton–Euler),
//! the mass matrix (from inverse dynamics and in closed form), everything `LinkageModel::dynamics`
//! returns (M, V + G, G), the holding loads V + G by the general pass at q̈ = 0 and by the pass
//! written out for an arm in its plane (the same numbers; their ratio is printed), and the
//! cylinder map with the holding loads in one call (what the learned model asks for each step).
//!
//! `cargo bench --bench dynamics`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hexopt::core::traits::LinkageModel;
use hexopt::plugins::linkages::excavator::ExcavatorConfig;

mod support;

fn dynamics(c: &mut Criterion) {
    hexopt::plugins::link();
    let excavator = ExcavatorConfig { payload_mass: 2000.0, ..Default::default() }.excavator().unwrap();
    let (q, qd, qdd) = ([0.3, 0.4, -1.2, 0.8], [0.5, 0.1, -0.2, 0.3], [0.2, -0.4, 0.6, 1.0]);
    let mut group = c.benchmark_group("excavator dynamics");
    group.bench_function("forward kinematics (pose)", |b| b.iter(|| excavator.arm.pose(black_box(&q)).tip));
    group.bench_function("inverse dynamics τ(q, q̇, q̈)", |b| {
        b.iter(|| excavator.arm.inverse_dynamics(black_box(&q), &qd, &qdd, 1.0));
    });
    group.bench_function("mass matrix M(q)", |b| b.iter(|| excavator.arm.mass_matrix(black_box(&q))));
    group.bench_function("mass matrix M(q), closed form", |b| {
        b.iter(|| excavator.arm.mass_matrix_closed_form(black_box(&q)));
    });
    group.bench_function("LinkageModel::dynamics (M, V + G, G)", |b| b.iter(|| excavator.dynamics(black_box(&q), &qd)));
    let plane = excavator.arm.plane(&q);
    group.bench_function("holding loads V + G, general pass at zero accelerations", |b| {
        b.iter(|| excavator.arm.inverse_dynamics_at(black_box(&plane), &qd, &[0.0; 4], 1.0));
    });
    group.bench_function("holding loads V + G, written out for an arm in its plane", |b| {
        b.iter(|| excavator.arm.holding_at(black_box(&plane), &qd));
    });
    let state = hexopt::core::MachineState { t: 0.0, q: q.to_vec(), qd: qd.to_vec() };
    let (mut length, mut dlength, mut loads) = ([0.0; 4], [0.0; 4], [0.0; 4]);
    group.bench_function("cylinder map and holding loads, one call", |b| {
        b.iter(|| excavator.actuator_geometry_and_loads(black_box(&state), &mut length, &mut dlength, &mut loads));
    });
    group.finish();
    holding_ratio(&excavator.arm, &plane, &qd);
}

/// The written-out holding pass's speed-up over the general one, timed in turns in this process
/// (each one's least time over seven rounds of 200,000 passes).
fn holding_ratio(
    arm: &hexopt::plugins::linkages::excavator::Arm,
    plane: &hexopt::plugins::linkages::excavator::Plane,
    qd: &[f64; 4],
) {
    let passes = 200_000;
    let least = support::least_taking_turns(7, 2, |i| {
        for _ in 0..passes {
            if i == 0 {
                black_box(arm.inverse_dynamics_at(black_box(plane), qd, &[0.0; 4], 1.0));
            } else {
                black_box(arm.holding_at(black_box(plane), qd));
            }
        }
    });
    println!(
        "holding loads: general pass {:.0} ns, written out {:.0} ns ({:.2}x faster)",
        least[0] / f64::from(passes) * 1e9,
        least[1] / f64::from(passes) * 1e9,
        least[0] / least[1]
    );
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
