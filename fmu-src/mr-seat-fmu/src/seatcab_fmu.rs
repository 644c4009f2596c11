//! `SeatCab`: the variable table of the plant FMU and its adapter onto the `seat-cab` model.

use seat_cab::{Bump, Plant, PlantParams, PlantState, Road, RoadError, RoadSpec};
use serde::{Deserialize, Serialize};

use fmi2_slave::{
    ConfigError, DefaultExperiment, Experiment, InstanceContext, Item, Log, Model, ModelError,
    ModelInfo, Outcome, SimpleType, Unit, Values, Variable,
};

const P: PlantParams = PlantParams::PAPER;
/// State-only outputs: no direct feedthrough, so no algebraic loop through this FMU.
const STATE_ONLY: &[&str] = &[];

const fn output(name: &'static str, d: &'static str, unit: &'static str) -> Variable {
    fmi2_slave::table::real(name)
        .describe(d)
        .output(STATE_ONLY)
        .unit(unit)
}

use fmi2_slave::table::fixed_real as parameter;

/// The ISO 8608 road classes; the value k is the class whose `G_d(n_0)` is `4^(k-1) 16e-6 m3`.
static ROAD_CLASS_ITEMS: [Item; 8] = [
    Item::new("A", 1, "G_d(n_0) = 16e-6 m3"),
    Item::new("B", 2, "G_d(n_0) = 64e-6 m3"),
    Item::new("C", 3, "G_d(n_0) = 256e-6 m3"),
    Item::new("D", 4, "G_d(n_0) = 1024e-6 m3"),
    Item::new("E", 5, "G_d(n_0) = 4096e-6 m3"),
    Item::new("F", 6, "G_d(n_0) = 16384e-6 m3"),
    Item::new("G", 7, "G_d(n_0) = 65536e-6 m3"),
    Item::new("H", 8, "G_d(n_0) = 262144e-6 m3"),
];
static ROAD_CLASS_TYPE: SimpleType = SimpleType {
    name: "RoadClass",
    description: "ISO 8608 road class, by the level G_d(n_0) of the displacement PSD at n_0 = 0.1 cycles/m",
    items: &ROAD_CLASS_ITEMS,
};

fmi2_slave::variable_table! {
    /// The plant's variables: value references and typed accessors.
    mod vr, static VARIABLES;
    DAMPER_FORCE: f64 = real("damper_force")
        .describe("MR damper force F, held over the step; acts -F on the seat and +F on the cab (Eq. 1)")
        .input()
        .unit("N")
        .start_real(0.0)
        .nominal(100.0),
    ROAD_DISPLACEMENT: f64 = real("road_displacement")
        .describe("Road (base) displacement z_0 at the communication point (ignored when road_generator is true)")
        .input()
        .unit("m")
        .start_real(0.0)
        .nominal(0.03),
    ROAD_VELOCITY: f64 = real("road_velocity")
        .describe("Road slope over the coming step: z_0 goes linearly to road_displacement + h road_velocity (ignored when road_generator is true)")
        .input()
        .unit("m/s")
        .start_real(0.0)
        .nominal(0.1),
    SEAT_DISPLACEMENT: f64 = output("seat_displacement", "Seat displacement z_s about static equilibrium", "m"),
    SEAT_VELOCITY: f64 = output("seat_velocity", "Seat velocity dz_s/dt", "m/s"),
    SEAT_ACCELERATION: f64 = output("seat_acceleration", "Seat acceleration d2z_s/dt2 of Eq. 1 with the damper force held over the last step", "m/s2"),
    STROKE: f64 = output("stroke", "Damper stroke x = z_s - z_c (positive in extension)", "m"),
    STROKE_VELOCITY: f64 = output("stroke_velocity", "Stroke velocity dz_s/dt - dz_c/dt", "m/s"),
    DRIVER_ACCELERATION: f64 = output("driver_acceleration", "Driver body acceleration d2z_b/dt2 (Eq. 1)", "m/s2"),
    CAB_ACCELERATION: f64 = output("cab_acceleration", "Cab floor acceleration d2z_c/dt2 of Eq. 1 with the road and the damper force of the last step", "m/s2"),
    BASE_DISPLACEMENT: f64 = output("base_displacement", "Road displacement z_0 at the present time (the input's or the generator's)", "m"),
    M_B: f64 = parameter("m_b", "Driver body mass (Table 3)", "kg", P.m_b),
    K_B: f64 = parameter("k_b", "Driver body stiffness (Table 3)", "N/m", P.k_b),
    C_B: f64 = parameter("c_b", "Driver body damping (Table 3)", "N.s/m", P.c_b),
    M_S: f64 = parameter("m_s", "Seat mass (Table 3)", "kg", P.m_s),
    K_S: f64 = parameter("k_s", "Seat suspension spring between seat and cab (Table 3); the seat's damping is the MR damper's", "N/m", P.k_s),
    M_C: f64 = parameter("m_c", "Cab mass (Table 3)", "kg", P.m_c),
    K_C: f64 = parameter("k_c", "Cab mount stiffness on the road (Table 3)", "N/m", P.k_c),
    C_C: f64 = parameter("c_c", "Cab mount damping on the road (Table 3)", "N.s/m", P.c_c),
    ROAD_SPEED: f64 = parameter("road_speed", "Generator: vehicle speed", "m/s", 1.0),
    ROAD_DURATION: f64 = parameter("road_duration", "Generator: length in time of the generated road; a step past it is an error", "s", 60.0),
    ROAD_RATE: f64 = parameter("road_rate", "Generator: sampling rate of the road (linear in between)", "Hz", 1000.0),
    BUMP_HEIGHT: f64 = parameter("bump_height", "Generator: height H of the (H/2)(1 - cos(2 pi v (t - bump_time)/L)) bump added to the road (0 = none, negative = pothole)", "m", 0.0),
    BUMP_LENGTH: f64 = parameter("bump_length", "Generator: length L of the bump", "m", 0.5),
    BUMP_TIME: f64 = parameter("bump_time", "Generator: start of the bump", "s", 0.0),
    ROAD_CLASS: i32 = enumeration("road_class", &ROAD_CLASS_TYPE)
        .describe("Generator: ISO 8608 road class, 1 = A ... 4 = D ... 8 = H (G_d(n_0) = 4^(class-1) 16e-6 m3)")
        .fixed_parameter()
        .start_integer(4),
    ROAD_SEED: i32 = integer("road_seed")
        .describe("Generator: seed of the random phases (NumPy's default_rng(seed): the road of validation/src/mrseat/roads.py, harmonic method)")
        .fixed_parameter()
        .start_integer(0)
        .range_integer(0, i32::MAX),
    ROAD_GENERATOR: bool = boolean("road_generator")
        .describe("true: the road comes from the built-in seeded ISO 8608 generator; false: from road_displacement and road_velocity")
        .fixed_parameter()
        .start_boolean(false),
}

static UNITS: [Unit; 9] = [
    Unit::si("m", 0, 1, 0, 0),
    Unit::si("m/s", 0, 1, -1, 0),
    Unit::si("m/s2", 0, 1, -2, 0),
    Unit::si("N", 1, 1, -2, 0),
    Unit::si("kg", 1, 0, 0, 0),
    Unit::si("N/m", 1, 0, -2, 0),
    Unit::si("N.s/m", 1, 0, -1, 0),
    Unit::si("s", 0, 0, 1, 0),
    Unit::si("Hz", 0, 0, -1, 0),
];

static INFO: ModelInfo = ModelInfo {
    identifier: "SeatCab",
    description: "3-DOF driver-seat-cab plant of Eq. 1 / Table 3 of Yang et al., exact over each step, road as input or from a seeded ISO 8608 generator",
    version: "1.0.0",
    variables: &VARIABLES,
    units: &UNITS,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.001,
        tolerance: None,
    },
    documentation_html: include_str!("seatcab_doc.html"),
    resources: &[],
};

fn plant_params(v: &Values) -> PlantParams {
    PlantParams {
        m_b: vr::M_B.get(v),
        k_b: vr::K_B.get(v),
        c_b: vr::C_B.get(v),
        m_s: vr::M_S.get(v),
        k_s: vr::K_S.get(v),
        m_c: vr::M_C.get(v),
        k_c: vr::K_C.get(v),
        c_c: vr::C_C.get(v),
    }
}

fn road_spec(v: &Values) -> Option<RoadSpec> {
    vr::ROAD_GENERATOR.get(v).then(|| RoadSpec {
        class: vr::ROAD_CLASS.get(v),
        speed: vr::ROAD_SPEED.get(v),
        seed: vr::ROAD_SEED.get(v),
        duration: vr::ROAD_DURATION.get(v),
        rate: vr::ROAD_RATE.get(v),
        bump: (vr::BUMP_HEIGHT.get(v) != 0.0).then(|| Bump {
            height: vr::BUMP_HEIGHT.get(v),
            length: vr::BUMP_LENGTH.get(v),
            start: vr::BUMP_TIME.get(v),
        }),
    })
}

/// The model's field names are the FMU's, but for the road's.
fn describe_road(e: &RoadError) -> String {
    let name = match e.field {
        "class" => "road_class",
        "speed" => "road_speed",
        "seed" => "road_seed",
        "duration" => "road_duration",
        "rate" => "road_rate",
        other => other,
    };
    format!("parameter {name}: {}", e.message)
}

pub struct SeatCabFmu {
    plant: Plant,
    road: Option<(RoadSpec, Road)>,
}

#[derive(Clone, Serialize, Deserialize)]
pub struct SeatCabFmuState {
    params: PlantParams,
    road: Option<RoadSpec>,
    plant: PlantState,
}

impl SeatCabFmu {
    fn build(params: PlantParams, spec: Option<RoadSpec>) -> Result<Self, String> {
        let plant = Plant::new(params).map_err(|e| e.to_string())?;
        let road = match spec {
            Some(s) => Some((s, Road::generate(&s).map_err(|e| describe_road(&e))?)),
            None => None,
        };
        Ok(SeatCabFmu { plant, road })
    }

    /// The road at `t` from the generator, or None when the road comes from the inputs.
    fn road_at(&self, t: f64) -> Option<Result<f64, String>> {
        self.road.as_ref().map(|(_, road)| {
            road.at(t).ok_or_else(|| {
                format!(
                    "time {t} s lies past road_duration = {} s of the generated road",
                    road.duration()
                )
            })
        })
    }
}

impl Model for SeatCabFmu {
    type State = SeatCabFmuState;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn instantiate(_: &InstanceContext, _: &Values) -> Result<Self, ConfigError> {
        Ok(Self::build(P, None)?)
    }

    fn initialize(
        &mut self,
        v: &mut Values,
        e: &Experiment,
        _: &mut dyn Log,
    ) -> Result<(), ConfigError> {
        let mut fmu = Self::build(plant_params(v), road_spec(v))?;
        let z0 = match fmu.road_at(e.start_time) {
            Some(z) => z?,
            None => vr::ROAD_DISPLACEMENT.get(v),
        };
        fmu.plant.set_state(PlantState {
            z0,
            ..PlantState::REST
        });
        *self = fmu;
        Ok(())
    }

    fn parameters_changed(&mut self, _: &Values) -> Result<(), ConfigError> {
        Ok(())
    }

    fn compute_outputs(&mut self, v: &mut Values, _: &mut dyn Log) -> Result<Outcome, ModelError> {
        self.write_outputs(v);
        Ok(Outcome::Ok)
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        _: &mut dyn Log,
    ) -> Result<Outcome, ModelError> {
        let (z0_start, z0_end) = match (self.road_at(t), self.road_at(t + h)) {
            (Some(a), Some(b)) => (a.map_err(ModelError::Error)?, b.map_err(ModelError::Error)?),
            _ => {
                let z = vr::ROAD_DISPLACEMENT.get(v);
                (z, z + h * vr::ROAD_VELOCITY.get(v))
            }
        };
        self.plant
            .step(vr::DAMPER_FORCE.get(v), z0_start, z0_end, h);
        self.write_outputs(v);
        Ok(Outcome::Ok)
    }

    fn state(&self) -> SeatCabFmuState {
        SeatCabFmuState {
            params: *self.plant.params(),
            road: self.road.as_ref().map(|(s, _)| *s),
            plant: *self.plant.state(),
        }
    }

    fn set_state(&mut self, s: SeatCabFmuState, _: &Values) -> Result<(), ConfigError> {
        s.plant.check()?;
        let same_road = self.road.as_ref().map(|(r, _)| *r) == s.road;
        let mut fmu = if same_road {
            SeatCabFmu {
                plant: Plant::new(s.params).map_err(|e| e.to_string())?,
                road: self.road.take(),
            }
        } else {
            Self::build(s.params, s.road)?
        };
        fmu.plant.set_state(s.plant);
        *self = fmu;
        Ok(())
    }
}

impl SeatCabFmu {
    /// The outputs of the present state.
    fn write_outputs(&self, v: &mut Values) {
        let p = &self.plant;
        let x = p.state().x;
        let [driver, seat, cab] = p.accelerations();
        vr::SEAT_DISPLACEMENT.set(v, x[1]);
        vr::SEAT_VELOCITY.set(v, x[4]);
        vr::SEAT_ACCELERATION.set(v, seat);
        vr::STROKE.set(v, p.stroke());
        vr::STROKE_VELOCITY.set(v, p.stroke_velocity());
        vr::DRIVER_ACCELERATION.set(v, driver);
        vr::CAB_ACCELERATION.set(v, cab);
        vr::BASE_DISPLACEMENT.set(v, p.state().z0);
    }
}
