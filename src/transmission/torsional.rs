//! The torsional transmission of the `iso` rung: pinion, wheel and load hub rotations with the
//! input and output shafts as torsional spring-dampers, the lumped mesh between the gears,
//! and rigid supports whose bearing forces follow from the mesh force by statics (MODEL.md §1).
//!
//! States (7): θp, ωp, θw, ωw, θL, ωL and θm, the angle of the motor end of the input shaft
//! (integrated from the imposed input speed). Angles in each body's positive sense.

pub use super::bodies::GearBody;
use crate::config::{Config, ConfigError};
use crate::contact::lumped::{GearPairState, LumpedMesh, MeshForces};
use crate::geometry::PairGeometry;

/// Number of first-order states.
pub const STATES: usize = 7;
/// The state vector.
pub type TorsionalState = [f64; STATES];

const PINION_ANGLE: usize = 0;
const PINION_SPEED: usize = 1;
const WHEEL_ANGLE: usize = 2;
const WHEEL_SPEED: usize = 3;
const HUB_ANGLE: usize = 4;
const HUB_SPEED: usize = 5;
const MOTOR_ANGLE: usize = 6;

/// Standard gravity, m/s².
const GRAVITY: f64 = 9.80665;

/// A torsional spring-damper.
#[derive(Debug, Clone, PartialEq)]
pub struct TorsionalShaft {
    /// G·π·d⁴/(32ℓ), N·m/rad.
    pub stiffness: f64,
    /// N·m·s/rad.
    pub damping: f64,
}

impl TorsionalShaft {
    fn new(shaft: &crate::config::ShaftConfig, config: &Config, modal_inertia: f64) -> Self {
        use crate::shaft;
        let shear_modulus =
            shaft::shear_modulus(config.material.youngs_modulus, config.material.poisson_ratio);
        let stiffness = shaft::torsional_stiffness(shear_modulus, shaft.diameter, shaft.torsional_length);
        let damping = shaft::damping_from_ratio(shaft.torsional_damping_ratio, stiffness, modal_inertia);
        TorsionalShaft { stiffness, damping }
    }
}

/// The transmission of the `iso` rung.
#[derive(Debug, Clone, PartialEq)]
pub struct TorsionalTransmission {
    pub pinion: GearBody,
    pub wheel: GearBody,
    pub hub_inertia: f64,
    pub input_shaft: TorsionalShaft,
    pub output_shaft: TorsionalShaft,
    pub mesh: LumpedMesh,
    /// Share of a gear's support force taken by its first bearing (1 or 3): b/(a + b).
    first_bearing_share: [f64; 2],
    gravity: bool,
}

/// Everything the outputs need at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TorsionalResponse {
    pub mesh: MeshForces,
    /// Torque the input shaft transmits at its motor end, N·m.
    pub input_torque: f64,
    /// Torque of the output shaft on the load hub, N·m.
    pub output_torque: f64,
    /// Force of each shaft on the housing through bearings 1–4, N.
    pub bearing_forces: [[f64; 2]; 4],
}

impl TorsionalTransmission {
    pub fn new(config: &Config) -> Result<Self, ConfigError> {
        let geometry = PairGeometry::from_config(config)?;
        let pair = &geometry.relations;
        let pinion = GearBody::from_config(&config.pinion, pair.reference_radius[0], config);
        let wheel = GearBody::from_config(&config.wheel, pair.reference_radius[1], config);
        let [base_pinion, base_wheel] = pair.base_radius;
        // Equivalent mass of the gear pair along the line of action.
        let equivalent_mass = pinion.polar_inertia * wheel.polar_inertia
            / (pinion.polar_inertia * base_wheel * base_wheel
                + wheel.polar_inertia * base_pinion * base_pinion);
        let mesh = LumpedMesh::new(config, &geometry, equivalent_mass)?;
        let hub_inertia = config.load_hub.inertia;
        // Modal inertias of each shaft's own mode: the pinion against the imposed motor
        // speed; wheel and hub against each other.
        let input_shaft = TorsionalShaft::new(&config.input_shaft, config, pinion.polar_inertia);
        let output_modal = wheel.polar_inertia * hub_inertia / (wheel.polar_inertia + hub_inertia);
        let output_shaft = TorsionalShaft::new(&config.output_shaft, config, output_modal);
        let share = |s: &crate::config::ShaftConfig| s.bearing_span_b / (s.bearing_span_a + s.bearing_span_b);
        Ok(TorsionalTransmission {
            pinion,
            wheel,
            hub_inertia,
            input_shaft,
            output_shaft,
            mesh,
            first_bearing_share: [share(&config.input_shaft), share(&config.output_shaft)],
            gravity: config.gravity,
        })
    }

    /// Forces and torques at a state, with the motor end turning at `input_speed`.
    pub fn response(&self, y: &TorsionalState, input_speed: f64) -> TorsionalResponse {
        let mesh = self.mesh.forces(&GearPairState {
            pinion_angle: y[PINION_ANGLE],
            pinion_speed: y[PINION_SPEED],
            wheel_angle: y[WHEEL_ANGLE],
            wheel_speed: y[WHEEL_SPEED],
            ..GearPairState::default()
        });
        let input_torque = self.input_shaft.stiffness * (y[MOTOR_ANGLE] - y[PINION_ANGLE])
            + self.input_shaft.damping * (input_speed - y[PINION_SPEED]);
        let output_torque = self.output_shaft.stiffness * (y[WHEEL_ANGLE] - y[HUB_ANGLE])
            + self.output_shaft.damping * (y[WHEEL_SPEED] - y[HUB_SPEED]);
        // Rigid supports: each gear's support force is what the mesh (and gravity) put on it,
        // split between its two bearings by the lever rule; the shaft passes it to the housing.
        let weight = |mass: f64| if self.gravity { [0.0, -mass * GRAVITY] } else { [0.0, 0.0] };
        let on_pinion = [-mesh.force_on_wheel[0], -mesh.force_on_wheel[1]];
        let on_wheel = mesh.force_on_wheel;
        let gear_loads = [add(on_pinion, weight(self.pinion.mass)), add(on_wheel, weight(self.wheel.mass))];
        let mut bearing_forces = [[0.0; 2]; 4];
        for (gear, load) in gear_loads.iter().enumerate() {
            let first = self.first_bearing_share[gear];
            bearing_forces[2 * gear] = [first * load[0], first * load[1]];
            bearing_forces[2 * gear + 1] = [(1.0 - first) * load[0], (1.0 - first) * load[1]];
        }
        TorsionalResponse { mesh, input_torque, output_torque, bearing_forces }
    }

    /// dy/dt with the motor end at `input_speed` and the load torque `load_torque` on the hub.
    pub fn derivatives(
        &self,
        y: &TorsionalState,
        input_speed: f64,
        load_torque: f64,
        dy: &mut TorsionalState,
    ) {
        let r = self.response(y, input_speed);
        dy[PINION_ANGLE] = y[PINION_SPEED];
        dy[PINION_SPEED] = (r.input_torque + r.mesh.pinion_torque) / self.pinion.polar_inertia;
        dy[WHEEL_ANGLE] = y[WHEEL_SPEED];
        dy[WHEEL_SPEED] = (r.mesh.wheel_torque - r.output_torque) / self.wheel.polar_inertia;
        dy[HUB_ANGLE] = y[HUB_SPEED];
        dy[HUB_SPEED] = (r.output_torque - load_torque) / self.hub_inertia;
        dy[MOTOR_ANGLE] = input_speed;
    }

    /// The quasi-static equilibrium at the start: steady rotation at `input_speed`, the load
    /// torque carried through both shafts and the mesh, with the deflections that carry it
    /// (friction at the starting contact included). θp = 0 is the start of a mesh cycle.
    pub fn equilibrium(&self, input_speed: f64, load_torque: f64) -> TorsionalState {
        let [base_pinion, base_wheel] = self.mesh.base_radius();
        let wheel_speed = input_speed * base_pinion / base_wheel;
        let mut y = [0.0; STATES];
        y[PINION_SPEED] = input_speed;
        y[WHEEL_SPEED] = wheel_speed;
        y[HUB_SPEED] = wheel_speed;
        // Mesh deflection d carrying the wheel torque: fixed-point iteration on the friction
        // torque, which depends on the force (a few per cent of it).
        let backlash = self.mesh.normal_backlash();
        let mut wheel_torque_needed = load_torque;
        for _ in 0..20 {
            let stiffness = self.mesh.stiffness_at(0.0);
            let force = wheel_torque_needed.abs() / base_wheel;
            let deflection =
                if wheel_torque_needed >= 0.0 { force / stiffness } else { -backlash - force / stiffness };
            y[WHEEL_ANGLE] = -deflection / base_wheel;
            let mesh = self.response(&y, input_speed).mesh;
            // The elastic part must make up the load and what friction takes or gives.
            let friction_part = mesh.wheel_torque - mesh.normal_force * base_wheel * deflection.signum();
            wheel_torque_needed = load_torque - friction_part;
        }
        y[HUB_ANGLE] = y[WHEEL_ANGLE] - load_torque / self.output_shaft.stiffness;
        let pinion_mesh_torque = self.response(&y, input_speed).mesh.pinion_torque;
        y[MOTOR_ANGLE] = -pinion_mesh_torque / self.input_shaft.stiffness;
        y
    }

    /// Tolerances per state: absolute angles get no relative part (they grow without bound).
    pub fn tolerances(
        &self,
        relative: f64,
        absolute: f64,
    ) -> crate::transmission::integrator::Tolerances<STATES> {
        let mut relative_applies = [true; STATES];
        for angle in [PINION_ANGLE, WHEEL_ANGLE, HUB_ANGLE, MOTOR_ANGLE] {
            relative_applies[angle] = false;
        }
        crate::transmission::integrator::Tolerances {
            relative,
            absolute: [absolute; STATES],
            relative_applies,
        }
    }

    /// Speed of the load hub in a state.
    pub fn hub_speed(y: &TorsionalState) -> f64 {
        y[HUB_SPEED]
    }

    /// Pinion speed in a state.
    pub fn pinion_speed(y: &TorsionalState) -> f64 {
        y[PINION_SPEED]
    }
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}
