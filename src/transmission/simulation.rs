//! A running transmission: the model built from a configuration, its integrator state and its
//! inputs, advanced from one communication point to the next. The FMI layer and the CLI both
//! drive this; it knows nothing of either.

use super::integrator::{Dopri5State, IntegrationError, OdeSystem, Tolerances};
use super::torsional::{STATES, TorsionalState, TorsionalTransmission};
use crate::config::{Config, ConfigError, Fidelity};
use serde::{Deserialize, Serialize};

/// The inputs over a communication step: values at `reference_time` and first-order
/// derivatives (FMI `canInterpolateInputs`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Speed of the motor end of the input shaft, rad/s.
    pub input_speed: f64,
    pub input_speed_rate: f64,
    /// Torque drawn by the load at the hub, N·m.
    pub load_torque: f64,
    pub load_torque_rate: f64,
    pub reference_time: f64,
}

impl Inputs {
    pub fn constant(input_speed: f64, load_torque: f64) -> Self {
        Inputs { input_speed, input_speed_rate: 0.0, load_torque, load_torque_rate: 0.0, reference_time: 0.0 }
    }

    fn at(&self, time: f64) -> (f64, f64) {
        let dt = time - self.reference_time;
        (self.input_speed + self.input_speed_rate * dt, self.load_torque + self.load_torque_rate * dt)
    }
}

/// The outputs of FMU.md at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outputs {
    pub input_torque: f64,
    pub output_speed: f64,
    pub transmission_error: f64,
    pub mesh_force: f64,
    pub mesh_stiffness: f64,
    pub pairs_in_contact: i32,
    /// Force of the shafts on the housing through bearings 1–4, housing frame, N.
    pub bearing_forces: [[f64; 2]; 4],
    /// Displacements of the pinion and wheel centres, m.
    pub pinion_centre: [f64; 2],
    pub wheel_centre: [f64; 2],
    pub mesh_power_loss: f64,
}

impl Outputs {
    /// The first output that is not finite, by name.
    pub fn first_not_finite(&self) -> Option<(&'static str, f64)> {
        let named = [
            ("input_torque", self.input_torque),
            ("output_speed", self.output_speed),
            ("transmission_error", self.transmission_error),
            ("mesh_force", self.mesh_force),
            ("mesh_stiffness", self.mesh_stiffness),
            ("mesh_power_loss", self.mesh_power_loss),
        ];
        named.into_iter().find(|(_, v)| !v.is_finite()).or_else(|| {
            self.bearing_forces.iter().flatten().find(|v| !v.is_finite()).map(|v| ("bearing force", *v))
        })
    }
}

/// Why a simulation could not be built or advanced.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    #[error("{0}")]
    Config(#[from] ConfigError),
    #[error("integration failed: {0}")]
    Integration(#[from] IntegrationError),
    #[error("{name} became {value} at t = {time} s: the simulation diverged")]
    Diverged { name: &'static str, value: f64, time: f64 },
    #[error(
        "transmission_error became {value} m at t = {time} s, beyond one module ({module} m): the \
         teeth would pass through each other, the load is far beyond what the model describes"
    )]
    OutOfRange { value: f64, module: f64, time: f64 },
}

/// What must be saved to continue a simulation exactly (with its configuration).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationState {
    pub integrator: Dopri5State<STATES>,
    pub inputs: Inputs,
}

/// The model with its inputs: the ODE system the integrator sees.
struct Driven<'a> {
    model: &'a TorsionalTransmission,
    inputs: &'a Inputs,
}

impl OdeSystem<STATES> for Driven<'_> {
    fn derivatives(&mut self, t: f64, y: &[f64; STATES], dy: &mut [f64; STATES]) {
        let (speed, torque) = self.inputs.at(t);
        self.model.derivatives(y, speed, torque, dy);
    }
}

/// A transmission in time.
#[derive(Debug, Clone)]
pub struct Simulation {
    model: TorsionalTransmission,
    tolerances: Tolerances<STATES>,
    max_step_mesh_fraction: f64,
    /// |transmission error| beyond this (one module) is a failure, not a result.
    deflection_limit: f64,
    state: SimulationState,
}

impl Simulation {
    /// Builds the model of `config` and starts it at `start_time` with `inputs`: at the
    /// quasi-static equilibrium of those inputs, or at rest in tight drive contact.
    pub fn new(config: &Config, start_time: f64, inputs: Inputs) -> Result<Self, SimulationError> {
        config.validate()?;
        if config.fidelity != Fidelity::Iso {
            return Err(ConfigError::Invalid {
                key: "fidelity".into(),
                message: format!(
                    "{:?} is not available in this version: the hybrid contact solve and its tables are \
                     still being built; use \"iso\"",
                    config.fidelity
                )
                .to_lowercase(),
            }
            .into());
        }
        let model = TorsionalTransmission::new(config)?;
        let inputs = Inputs { reference_time: start_time, ..inputs };
        let (speed, torque) = inputs.at(start_time);
        let solution: TorsionalState =
            if config.solver.start_at_equilibrium { model.equilibrium(speed, torque) } else { [0.0; STATES] };
        let tolerances = model.tolerances(config.solver.relative_tolerance, config.solver.absolute_tolerance);
        let first_step = 1e-6;
        Ok(Simulation {
            model,
            tolerances,
            max_step_mesh_fraction: config.solver.max_step_mesh_fraction,
            deflection_limit: config.module,
            state: SimulationState { integrator: Dopri5State::new(start_time, solution, first_step), inputs },
        })
    }

    /// Non-finite outputs, or a deflection of the mesh beyond one module, are failures (checked
    /// after every advance, and by the FMU at initialisation).
    pub fn check_outputs(&self) -> Result<(), SimulationError> {
        let outputs = self.outputs();
        if let Some((name, value)) = outputs.first_not_finite() {
            return Err(SimulationError::Diverged { name, value, time: self.time() });
        }
        if outputs.transmission_error.abs() > self.deflection_limit {
            return Err(SimulationError::OutOfRange {
                value: outputs.transmission_error,
                module: self.deflection_limit,
                time: self.time(),
            });
        }
        Ok(())
    }

    /// Restores a saved state into a simulation built from the same configuration.
    pub fn restore(&mut self, state: SimulationState) {
        self.state = state;
    }

    pub fn state(&self) -> &SimulationState {
        &self.state
    }

    pub fn time(&self) -> f64 {
        self.state.integrator.time
    }

    pub fn model(&self) -> &TorsionalTransmission {
        &self.model
    }

    /// Sets the inputs from now on (values now, and their rates).
    pub fn set_inputs(&mut self, inputs: Inputs) {
        self.state.inputs = Inputs { reference_time: self.time(), ..inputs };
    }

    pub fn inputs(&self) -> &Inputs {
        &self.state.inputs
    }

    /// Largest step: a fraction of the mesh period at the current speed (MODEL.md §7).
    fn max_step(&self) -> f64 {
        let speed = TorsionalTransmission::pinion_speed(&self.state.integrator.solution)
            .abs()
            .max(self.state.inputs.at(self.time()).0.abs())
            .max(1.0);
        self.max_step_mesh_fraction * self.model.mesh.mesh_period(speed)
    }

    /// A lower bound on the integrator steps that reaching `target` takes: the integrator never
    /// steps further than the maximum step (a fraction of the mesh period at the current speed).
    pub fn min_steps_to(&self, target: f64) -> f64 {
        (target - self.time()) / self.max_step()
    }

    /// Integrates to exactly `target`; refuses to return diverged outputs.
    pub fn advance_to(&mut self, target: f64) -> Result<(), SimulationError> {
        let max_step = self.max_step();
        let mut system = Driven { model: &self.model, inputs: &self.state.inputs };
        self.state.integrator.advance_to(&mut system, target, max_step, &self.tolerances)?;
        self.check_outputs()
    }

    /// The outputs of FMU.md now.
    pub fn outputs(&self) -> Outputs {
        let y = &self.state.integrator.solution;
        let (speed, _) = self.state.inputs.at(self.time());
        let r = self.model.response(y, speed);
        Outputs {
            input_torque: r.input_torque,
            output_speed: TorsionalTransmission::hub_speed(y),
            transmission_error: r.mesh.deflection,
            mesh_force: r.mesh.normal_force,
            mesh_stiffness: r.mesh.stiffness,
            pairs_in_contact: r.mesh.pairs_in_contact,
            bearing_forces: r.bearing_forces,
            // Rigid supports in this rung: the centres stay where they are.
            pinion_centre: [0.0; 2],
            wheel_centre: [0.0; 2],
            mesh_power_loss: r.mesh.friction_power,
        }
    }

    /// Steps accepted and rejected so far.
    pub fn step_counts(&self) -> (u64, u64) {
        (self.state.integrator.accepted_steps, self.state.integrator.rejected_steps)
    }
}
