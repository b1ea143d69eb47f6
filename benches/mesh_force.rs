//! One complete mesh-force evaluation of the default FZG C pair (all candidate pairs, the
//! hybrid complementarity solve with FE compliance and Hertz, friction, squeeze film) at the
//! 200 N·m equilibrium and 1500 rpm, warm-started as in a time integration; and the same
//! states through the `tabulated` rung (the lumped mesh with the table of that hybrid mesh),
//! so that one run gives the ratio hybrid/tabulated per evaluation.

use criterion::{Criterion, criterion_group, criterion_main};
use geardyn::analysis::equilibrium;
use geardyn::config::Config;
use geardyn::contact::{HertzParameters, HybridMesh, MeshEvaluation, PairCompliance};
use geardyn::geometry::{GearDeviations, GearRole, PairGeometry};
use std::hint::black_box;
use std::path::Path;

fn mesh_force(c: &mut Criterion) {
    let config = Config::default();
    let pair = PairGeometry::from_config(&config).unwrap();
    let [pinion, wheel] = geardyn::fe::pair_compliance(&config).unwrap();
    let hertz = HertzParameters {
        face_width: config.face_width,
        youngs_modulus: [config.material.youngs_modulus; 2],
        poisson_ratio: [config.material.poisson_ratio; 2],
        reference_depth: [pinion.table.reference_depth, wheel.table.reference_depth],
    };
    let deviations = [GearRole::Pinion, GearRole::Wheel]
        .map(|role| GearDeviations::from_config(&config, &pair, role, Path::new(".")).unwrap());
    let compliance = PairCompliance::Hybrid { tables: Box::new([pinion.table, wheel.table]), hertz };
    let mesh = HybridMesh::new(&config, &pair, deviations, compliance).unwrap();
    let clock = std::time::Instant::now();
    let table = geardyn::contact::tabulated::MeshTable::from_config(&config, &mesh).unwrap();
    println!("tabulated mesh: table built in {:.3} s", clock.elapsed().as_secs_f64());
    let tabulated = geardyn::contact::lumped::LumpedMesh::tabulated(&config, &pair, 0.2, table).unwrap();
    let mut evaluation = MeshEvaluation::default();
    // In double contact (pinion tooth 0 near the start of contact) at the design torque.
    let roll = pair.sharp_tip.start + 0.1 * pair.relations.base_pitch;
    let angle = (roll - mesh.pitch_point_roll_length()) / pair.relations.base_radius[0];
    let point = equilibrium(&mesh, angle, 200.0, 20e-6, &mut evaluation).unwrap();
    let mut state = geardyn::contact::MeshState::default();
    state.coordinates[2] = angle;
    state.coordinates[5] =
        (pair.relations.base_radius[0] * angle - point.transmission_error) / pair.relations.base_radius[1];
    let speed = 1500.0 * std::f64::consts::TAU / 60.0;
    state.velocities[2] = speed;
    state.velocities[5] = speed * 16.0 / 24.0;
    assert!(evaluation.pairs_in_contact == 2, "double contact expected");
    // As in a time integration: each evaluation a little further on (1e-4 rad of pinion
    // turn, about a 0.6 µs step at 1500 rpm × 1000), so the warm start needs Newton steps.
    let mut step = 0usize;
    let ratio = pair.relations.base_radius[0] / pair.relations.base_radius[1];
    let start = state;
    c.bench_function("mesh_force_default_double_contact", |b| {
        b.iter(|| {
            step = (step + 1) % 64;
            let turn = 1e-4 * step as f64;
            let mut moved = start;
            moved.coordinates[2] += turn;
            moved.coordinates[5] += turn * ratio;
            mesh.evaluate(black_box(&moved), &mut evaluation).unwrap();
            black_box(evaluation.generalised_force)
        })
    });
    let mut lumped_evaluation = MeshEvaluation::default();
    c.bench_function("mesh_force_tabulated_double_contact", |b| {
        b.iter(|| {
            step = (step + 1) % 64;
            let turn = 1e-4 * step as f64;
            let mut moved = start;
            moved.coordinates[2] += turn;
            moved.coordinates[5] += turn * ratio;
            tabulated.evaluate(black_box(&moved), &mut lumped_evaluation);
            black_box(lumped_evaluation.generalised_force)
        })
    });
}

criterion_group!(benches, mesh_force);
criterion_main!(benches);
