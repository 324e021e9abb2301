//! Speed of the excavator linkage's dynamics: one inverse-dynamics evaluation (Newton–Euler),
//! the mass matrix (from inverse dynamics and in closed form), everything `LinkageModel::dynamics`
//! returns (M, V + G, G), and the cylinder map with the holding loads in one call (what the
//! learned model asks for each step).
//!
//! `cargo bench --bench dynamics`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hexopt::core::traits::LinkageModel;
use hexopt::plugins::linkages::excavator::ExcavatorConfig;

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
    let state = hexopt::core::MachineState { t: 0.0, q: q.to_vec(), qd: qd.to_vec() };
    let (mut length, mut dlength, mut loads) = ([0.0; 4], [0.0; 4], [0.0; 4]);
    group.bench_function("cylinder map and holding loads, one call", |b| {
        b.iter(|| excavator.actuator_geometry_and_loads(black_box(&state), &mut length, &mut dlength, &mut loads));
    });
    group.finish();
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
