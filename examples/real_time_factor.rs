//! Real-time factors of the three rungs at the default operating point (1500 rpm, 300 N·m),
//! measured in one run: `Simulation` for 0.2 s simulated time with communication steps of
//! 1e-4 s (as the FMU is driven), from the equilibrium. Building the model (FE compliance,
//! tabulation) is timed apart; the real-time factor is simulated time / wall time (above 1:
//! faster than real time); the fastest of 5 interleaved runs counts. docs/integrators.md
//! quotes the figures.
//!
//! `cargo run --release --example real_time_factor`

use geardyn::config::{Config, Fidelity};
use geardyn::transmission::{Inputs, Simulation};
use std::time::Instant;

const SIMULATED_TIME: f64 = 0.2;
const COMMUNICATION_STEP: f64 = 1e-4;

fn main() {
    let config = Config::default();
    let inputs = Inputs::constant(config.operating_point.input_speed, config.operating_point.load_torque);
    println!(
        "{} rad/s, {} N·m, {SIMULATED_TIME} s simulated in steps of {COMMUNICATION_STEP} s, rtol {:e}, atol {:e} m\n",
        inputs.input_speed,
        inputs.load_torque,
        config.solver.relative_tolerance,
        config.solver.absolute_tolerance
    );
    println!("| fidelity | build s | wall s | real-time factor | accepted | rejected | µs / step |");
    println!("|---|---|---|---|---|---|---|");
    // The machine is shared: each rung runs REPEATS times, interleaved with the others, and
    // the fastest run counts (the one least disturbed by other processes).
    const REPEATS: usize = 5;
    let rungs = [("iso", Fidelity::Iso), ("tabulated", Fidelity::Tabulated), ("hybrid", Fidelity::Hybrid)];
    let mut walls = [f64::INFINITY; 3];
    let mut rows = [(0.0, 0u64, 0u64); 3];
    for _ in 0..REPEATS {
        for (index, (_, fidelity)) in rungs.iter().enumerate() {
            let config = Config { fidelity: *fidelity, ..config.clone() };
            let begin = Instant::now();
            let mut simulation =
                Simulation::new(&config, 0.0, inputs).expect("the default configuration runs");
            let build = begin.elapsed().as_secs_f64();
            let steps = (SIMULATED_TIME / COMMUNICATION_STEP).round() as usize;
            let begin = Instant::now();
            for k in 1..=steps {
                simulation.advance_to(k as f64 * COMMUNICATION_STEP).expect("the simulation advances");
            }
            let wall = begin.elapsed().as_secs_f64();
            if wall < walls[index] {
                walls[index] = wall;
                let (accepted, rejected) = simulation.step_counts();
                rows[index] = (build, accepted, rejected);
            }
        }
    }
    for (index, (name, _)) in rungs.iter().enumerate() {
        let (build, accepted, rejected) = rows[index];
        let wall = walls[index];
        println!(
            "| {name} | {build:.2} | {wall:.3} | {:.3} | {accepted} | {rejected} | {:.2} |",
            SIMULATED_TIME / wall,
            wall / (accepted + rejected) as f64 * 1e6
        );
    }
    println!(
        "\nhybrid / tabulated wall time: {:.2}; hybrid / iso: {:.2}",
        walls[2] / walls[1],
        walls[2] / walls[0]
    );
}
