//! Wall time of each integrator on the same problem (issue 6): 20 mesh periods of the `iso`
//! transmission at the default operating point (1500 rpm, 300 N·m), rtol 1e-6, atol 1e-9,
//! output every 1e-4 s. Evaluations, steps and errors: `examples/integrator_comparison.rs`;
//! the conclusion: docs/integrators.md.

#[path = "integrator_harness/mod.rs"]
mod harness;

use criterion::{Criterion, criterion_group, criterion_main};
use geardyn::config::Config;
use harness::Method;

fn benchmarks(c: &mut Criterion) {
    let config = Config::default();
    let case = harness::torsional_case(&config, 20, 25);
    // The 15-DOF case goes here too, with its own group.
    let mut group = c.benchmark_group("iso 20 mesh periods, rtol 1e-6");
    for method in Method::ALL {
        group.bench_function(method.label(), |b| {
            b.iter(|| {
                let run = harness::run(&case, method, 1e-6, 1e-9);
                assert!(run.failure.is_none(), "{:?}", run.failure);
                run.evaluations
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = integrators;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(2));
    targets = benchmarks
}
criterion_main!(integrators);
