//! The integrator comparison of issue 6 on the real transmission: for each integrator and
//! tolerance, right-hand-side evaluations, accepted/rejected steps, wall time and the errors of
//! the final state and of the transmission error (TE) at the output times against a tight
//! reference; then the stiffness estimate (MODEL.md §6–7). Timings with less noise:
//! `cargo bench --bench integrators`. The conclusion is in docs/integrators.md.
//!
//! `cargo run --release --example integrator_comparison`

#[path = "../benches/integrator_harness/mod.rs"]
mod harness;

use geardyn::bearing::BallBearing;
use geardyn::config::Config;
use geardyn::transmission::integrator::OdeSystem;
use harness::{Case, Method, Run};
use nalgebra::{DMatrix, Vector2};
use std::time::Duration;

const MESH_PERIODS: usize = 20;
/// 25 a mesh period: a communication step of 1e-4 s at 1500 rpm (16 teeth).
const OUTPUTS_PER_PERIOD: usize = 25;
const REPETITIONS: usize = 5;

fn main() {
    let config = Config::default();
    let case = harness::torsional_case(&config, MESH_PERIODS, OUTPUTS_PER_PERIOD);
    describe(&case);
    compare(&case);
    // The 15-DOF case goes here: `compare(&its_case)` (see the end of the harness).
    stiffness(&config, &case);
}

fn describe<S, const N: usize>(case: &Case<S, N>) {
    println!("# {}", case.name);
    println!(
        "{N} states, {:.3} ms simulated, max step {:.2} µs, {} output times every {:.1} µs\n",
        case.end_time * 1e3,
        case.max_step * 1e6,
        case.output_times.len(),
        case.output_times[0] * 1e6
    );
}

/// The table, for three tolerance pairs (the default 1e-6/1e-9 in the middle).
fn compare<S: OdeSystem<N> + Clone, const N: usize>(case: &Case<S, N>) {
    let reference = harness::reference(case);
    assert!(reference.failure.is_none(), "reference: {:?}", reference.failure);
    // An independent check of the reference: DOP853 at a tighter tolerance.
    let check = harness::run(case, Method::DifferentialEquationsDop853, 1e-13, 1e-16);
    let check_errors = harness::errors(case, &check, &reference, 1e-12, 1e-15);
    println!(
        "reference: geardyn Dopri5 rtol 1e-12, atol 1e-15, max step/10: {} evaluations; against DOP853 \
         at rtol 1e-13: TE differs by at most {:.2e} nm ({})",
        reference.evaluations,
        check_errors.max_output * 1e9,
        check.failure.as_deref().unwrap_or("ok"),
    );
    let te_range = reference
        .outputs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    println!("TE of the reference over the run: {:.3} … {:.3} µm\n", te_range.0 * 1e6, te_range.1 * 1e6);
    for (relative, absolute) in [(1e-4, 1e-7), (1e-6, 1e-9), (1e-8, 1e-11)] {
        println!("## rtol {relative:e}, atol {absolute:e}\n");
        println!(
            "| method | wall ms | ns / eval | RHS evals | of which Jacobian | accepted | rejected | final state \
             err / tol | TE err at end, nm | max TE err before the end, nm |"
        );
        println!("|---|---|---|---|---|---|---|---|---|---|");
        for method in Method::ALL {
            let runs: Vec<Run<N>> =
                (0..REPETITIONS).map(|_| harness::run(case, method, relative, absolute)).collect();
            let wall = runs.iter().map(|r| r.wall).min().unwrap_or(Duration::ZERO);
            let run = &runs[0];
            let label = if method.per_component_relative() {
                method.label().to_string()
            } else {
                format!("{} ¹", method.label())
            };
            if let Some(failure) = &run.failure {
                println!(
                    "| {label} | {:.2} | | {} | | | | failed: {failure} | | |",
                    wall.as_secs_f64() * 1e3,
                    run.evaluations
                );
                continue;
            }
            let e = harness::errors(case, run, &reference, relative, absolute);
            println!(
                "| {label} | {:.2} | {:.0} | {} | {} | {} | {} | {:.2} | {} | {} |",
                wall.as_secs_f64() * 1e3,
                wall.as_secs_f64() * 1e9 / run.evaluations as f64,
                run.evaluations,
                run.jacobian_evaluations,
                run.accepted,
                run.rejected,
                e.final_state_in_tolerances,
                nanometres(e.final_output),
                nanometres(e.max_output_before_end),
            );
        }
        println!();
    }
    println!(
        "¹ scalar relative tolerance only: it applies to the absolute angles too (ours and \
         differential-equations leave it off them).\n"
    );
}

/// A length in nm with three decimals, "—" where not measured.
fn nanometres(metres: f64) -> String {
    if metres.is_nan() { "—".into() } else { format!("{:.3}", metres * 1e9) }
}

/// |R(z)| of DOPRI5, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 + z⁵/120 + z⁶/600 (Hairer, Nørsett &
/// Wanner, Solving ODEs I, §II.4/IV.2: the 5th-order solution of the 7-stage FSAL tableau).
fn dopri5_amplification(re: f64, im: f64) -> f64 {
    let coefficients = [1.0, 1.0, 0.5, 1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0, 1.0 / 600.0];
    // Horner in complex arithmetic.
    let (mut a, mut b) = (0.0, 0.0);
    for c in coefficients.iter().rev() {
        let (na, nb) = (a * re - b * im + c, a * im + b * re);
        a = na;
        b = nb;
    }
    (a * a + b * b).sqrt()
}

/// The largest h·|λ| along the direction of λ for which DOPRI5 stays stable.
fn stability_limit(re: f64, im: f64) -> f64 {
    let magnitude = (re * re + im * im).sqrt();
    let (ur, ui) = (re / magnitude, im / magnitude);
    let mut x = 0.0;
    while x < 10.0 && dopri5_amplification(x * ur, x * ui) <= 1.0 + 1e-12 {
        x += 1e-4;
    }
    x
}

fn eigenvalues(matrix: Vec<f64>, n: usize) -> Vec<(f64, f64)> {
    let m = DMatrix::from_row_slice(n, n, &matrix);
    m.complex_eigenvalues().iter().map(|z| (z.re, z.im)).collect()
}

fn stiffness<S: OdeSystem<N> + Clone, const N: usize>(config: &Config, case: &Case<S, N>) {
    println!("# Stiffness\n");
    println!(
        "DOPRI5 stability limit of h·|λ|: {:.3} on the negative real axis, {:.3} on the imaginary axis",
        stability_limit(-1.0, 0.0),
        stability_limit(0.0, 1.0)
    );
    // Jacobian eigenvalues along the first mesh period (single and double contact).
    let run = harness::run(case, Method::Ours, 1e-6, 1e-9);
    let mean_step = case.end_time / run.accepted as f64;
    let mut system = case.system.clone();
    let mut state = geardyn::transmission::integrator::Dopri5State::new(0.0, case.start, 1e-6);
    let tolerances = case.tolerances(1e-8, 1e-11);
    let samples = 20;
    let mut worst = (0.0, 0.0, 0.0);
    for k in 0..samples {
        let t = case.end_time / MESH_PERIODS as f64 * k as f64 / samples as f64;
        state.advance_to(&mut system, t, case.max_step, &tolerances).unwrap();
        let j = harness::jacobian(&mut system, t, &state.solution);
        for (re, im) in eigenvalues(j, N) {
            let magnitude = (re * re + im * im).sqrt();
            if magnitude > worst.0 {
                worst = (magnitude, re, im);
            }
        }
    }
    let (magnitude, re, im) = worst;
    let limit = stability_limit(re, im);
    println!(
        "iso model: largest |λ| over a mesh period {magnitude:.4e} 1/s (λ = {re:.3e} ± {im:.4e}i, \
         {:.0} Hz); DOPRI5 limit along it h·|λ| ≤ {limit:.2}",
        im.abs() / std::f64::consts::TAU
    );
    println!(
        "  at the max step {:.2} µs: h·|λ| = {:.3}; at the mean accepted step at rtol 1e-6 ({:.2} µs): {:.3}; \
         stability alone would allow h ≤ {:.1} µs",
        case.max_step * 1e6,
        case.max_step * magnitude,
        mean_step * 1e6,
        mean_step * magnitude,
        limit / magnitude * 1e6
    );

    // The 15-DOF model's bearing nodes: linearised Hertzian stiffness at the static load.
    let model = geardyn::transmission::TorsionalTransmission::new(config).unwrap();
    let [_, base_wheel] = model.mesh.base_radius();
    let normal_force = config.operating_point.load_torque / base_wheel;
    let bearing_config = config.bearing(1);
    let bearing = BallBearing::from_config(bearing_config, &config.material).unwrap();
    let shaft = &config.input_shaft;
    // Bearing 1 takes b/(a + b) of the gear's load (lever rule, MODEL.md §1).
    let share = shaft.bearing_span_b / (shaft.bearing_span_a + shaft.bearing_span_b);
    let alpha = model.mesh.operating_pressure_angle();
    let load_magnitude = share * normal_force;
    let leg = geardyn::shaft::bending_stiffness(
        config.material.youngs_modulus,
        shaft.diameter,
        shaft.bearing_span_a,
        shaft.bearing_span_b,
    ) * share;
    let node_mass = bearing_config.node_mass;
    println!(
        "\nbearing 1: K_b = {:.4e} N/m^1.5, {} balls, clearance {:.1} µm, node mass {node_mass} kg; \
         static load {load_magnitude:.0} N (mesh force {normal_force:.0} N × {share})",
        bearing.hertz_constant(),
        bearing.balls(),
        bearing.radial_clearance() * 1e6
    );
    println!("shaft leg from the pinion to the node: {leg:.4e} N/m");
    let mut highest: f64 = 0.0;
    for cage_angle in [0.0, std::f64::consts::PI / bearing.balls() as f64] {
        // The load on the node along the line of action (direction of no importance with
        // the balls spread evenly; both extreme cage positions are checked).
        let load = Vector2::new(alpha.sin(), alpha.cos()) * load_magnitude;
        let displacement = bearing.static_displacement(load, cage_angle).unwrap();
        let k = bearing.tangent_stiffness(displacement, cage_angle);
        let eig = k.symmetric_eigenvalues();
        let (k_min, k_max) = (eig.min(), eig.max());
        let omega_max = ((k_max + leg) / node_mass).sqrt();
        let omega_min = ((k_min + leg) / node_mass).sqrt();
        highest = highest.max(omega_max);
        println!(
            "  cage at {:.1}°: displacement {:.2} µm, tangent stiffness {:.3e} … {:.3e} N/m; node on \
             bearing + leg: {:.0} … {:.0} Hz, h·ω at the max step {:.3}",
            cage_angle.to_degrees(),
            displacement.norm() * 1e6,
            k_min,
            k_max,
            omega_min / std::f64::consts::TAU,
            omega_max / std::f64::consts::TAU,
            omega_max * case.max_step
        );
    }
    // Light damping: the node's eigenvalues lie near the imaginary axis, at the damping ratio
    // of the bearing damper alone on the node (the shaft's material damping adds a little).
    let damping_ratio = bearing.damping() / (2.0 * node_mass * highest);
    let limit = stability_limit(-damping_ratio, (1.0 - damping_ratio * damping_ratio).sqrt());
    println!(
        "  highest node frequency {:.0} Hz, damping ratio {damping_ratio:.3}: DOPRI5 is stable for h ≤ \
         {:.1} µs (h·ω ≤ {limit:.2}); the max step is {:.2} µs, i.e. h·ω = {:.3}",
        highest / std::f64::consts::TAU,
        limit / highest * 1e6,
        case.max_step * 1e6,
        highest * case.max_step
    );
    // Where stiffness would begin: a mode whose h·ω at the accuracy-driven step exceeds the limit.
    let stiff_omega = limit / mean_step;
    let k_node = highest * highest * node_mass;
    println!(
        "  stiffness would begin above {:.1} kHz (h·ω > {limit:.2} at the mean step {:.2} µs of rtol 1e-6): \
         for this node stiffness ({k_node:.3e} N/m) a node mass below {:.4} kg, or {:.0}× the stiffness",
        stiff_omega / std::f64::consts::TAU / 1e3,
        mean_step * 1e6,
        k_node / (stiff_omega * stiff_omega),
        (stiff_omega / highest).powi(2)
    );
    coupled_modes(config, case.max_step, mean_step);
    for factor in [2.0, 5.0] {
        let load = Vector2::new(alpha.sin(), alpha.cos()) * load_magnitude * factor;
        let displacement = bearing.static_displacement(load, 0.0).unwrap();
        let k_max = bearing.tangent_stiffness(displacement, 0.0).symmetric_eigenvalues().max();
        let omega = ((k_max + leg) / node_mass).sqrt();
        println!(
            "  at {factor}× the load: tangent stiffness {k_max:.3e} N/m, node {:.0} Hz, h·ω = {:.3}",
            omega / std::f64::consts::TAU,
            omega * case.max_step
        );
    }
}

/// The highest natural frequency of the 15-DOF model, linearised at the static load along the
/// line of action (MODEL.md §1: the mesh couples the gear rotations and their translations along
/// it; bending is isotropic, so the perpendicular direction has no mesh spring and lower
/// frequencies). DOFs: θp, θw, θL, u_p, u_w (gear centres along the line of action) and the four
/// bearing nodes along it; the motor end held (imposed speed). Mesh at its double-contact
/// stiffness, bearings at their tangent stiffness under their static loads.
fn coupled_modes(config: &Config, max_step: f64, mean_step: f64) {
    let model = geardyn::transmission::TorsionalTransmission::new(config).unwrap();
    let [base_pinion, base_wheel] = model.mesh.base_radius();
    let normal_force = config.operating_point.load_torque / base_wheel;
    let alpha = model.mesh.operating_pressure_angle();
    let direction = Vector2::new(alpha.sin(), alpha.cos());
    const DOFS: usize = 9;
    let (pinion_angle, wheel_angle, hub_angle, pinion_shift, wheel_shift) = (0, 1, 2, 3, 4);
    let mut stiffness = DMatrix::<f64>::zeros(DOFS, DOFS);
    // Mesh: d = r_bp·θp − r_bw·θw + u_p − u_w.
    let mesh = model.mesh.double_contact_stiffness();
    let g =
        [(pinion_angle, base_pinion), (wheel_angle, -base_wheel), (pinion_shift, 1.0), (wheel_shift, -1.0)];
    for &(i, gi) in &g {
        for &(j, gj) in &g {
            stiffness[(i, j)] += mesh * gi * gj;
        }
    }
    let mut add = |i: usize, j: Option<usize>, k: f64, gi: f64, gj: f64| {
        stiffness[(i, i)] += k * gi * gi;
        if let Some(j) = j {
            stiffness[(j, j)] += k * gj * gj;
            stiffness[(i, j)] += k * gi * gj;
            stiffness[(j, i)] += k * gi * gj;
        }
    };
    add(pinion_angle, None, model.input_shaft.stiffness, 1.0, 0.0);
    add(wheel_angle, Some(hub_angle), model.output_shaft.stiffness, 1.0, -1.0);
    let mut masses = vec![model.pinion.polar_inertia, model.wheel.polar_inertia, model.hub_inertia];
    masses.extend([model.pinion.mass, model.wheel.mass]);
    for (gear, (shaft, shift)) in
        [(&config.input_shaft, pinion_shift), (&config.output_shaft, wheel_shift)].into_iter().enumerate()
    {
        let span = shaft.bearing_span_a + shaft.bearing_span_b;
        let bending = geardyn::shaft::bending_stiffness(
            config.material.youngs_modulus,
            shaft.diameter,
            shaft.bearing_span_a,
            shaft.bearing_span_b,
        );
        for (leg, share) in [shaft.bearing_span_b / span, shaft.bearing_span_a / span].into_iter().enumerate()
        {
            let number = 2 * gear + leg + 1;
            let node = 5 + 2 * gear + leg;
            let bearing_config = config.bearing(number);
            let bearing = BallBearing::from_config(bearing_config, &config.material).unwrap();
            let load = direction * share * normal_force;
            let displacement = bearing.static_displacement(load, 0.0).unwrap();
            let tangent = bearing.tangent_stiffness(displacement, 0.0);
            add(shift, Some(node), bending * share, 1.0, -1.0);
            add(node, None, (direction.transpose() * tangent * direction)[(0, 0)], 1.0, 0.0);
            masses.push(bearing_config.node_mass);
        }
    }
    let scale = DMatrix::from_fn(DOFS, DOFS, |i, j| if i == j { 1.0 / masses[i].sqrt() } else { 0.0 });
    let normalised = &scale * &stiffness * &scale;
    let mut frequencies: Vec<f64> =
        normalised.symmetric_eigenvalues().iter().map(|l| l.max(0.0).sqrt()).collect();
    frequencies.sort_by(f64::total_cmp);
    let highest = *frequencies.last().unwrap();
    println!(
        "\nlinearised 15-DOF model along the line of action (9 DOFs, mesh at double contact): natural \
         frequencies {} Hz",
        frequencies
            .iter()
            .map(|w| format!("{:.0}", w / std::f64::consts::TAU))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "  highest {:.0} Hz: h·ω = {:.3} at the max step {:.2} µs, {:.3} at the mean step {:.2} µs (rtol 1e-6 \
         on the iso model)",
        highest / std::f64::consts::TAU,
        highest * max_step,
        max_step * 1e6,
        highest * mean_step,
        mean_step * 1e6
    );
}
