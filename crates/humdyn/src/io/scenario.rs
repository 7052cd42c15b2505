//! Scenario files: one TOML file says what to simulate — the body, its
//! initial state, the forces, the formulation and integrator, the duration
//! and output rate, and what to write. `humdyn run SCENARIO -o OUTDIR`
//! runs one; `humdyn simulate` builds the same [`ScenarioSpec`] from its
//! flags. Every section but `[body]` may be left out; unknown keys are
//! errors, and so are out-of-range values, with the key and its line.
//!
//! ```toml
//! description = "A man falls limp from standing."
//! expected = "..."
//!
//! [body]
//! human = { height = 1.75, mass = 70.0, sex = "male" }   # or: model = "robot.urdf", floating = true
//!
//! [initial]
//! pose = "standing"         # or q = [...], or random_seed = 7
//! coordinates = { knee_r = 0.5 }              # by name, on top of the pose, rad or m
//! velocities = { root_wx = 4.0, root_vz = 3.0 }  # by name (others zero, or v = [...]), rad/s or m/s
//!
//! [forces]
//! damping = true
//! limits = true
//! limit_frequency = 10.0    # Hz
//! limit_damping = 0.75      # s/rad
//! torques = "torques.csv"   # applied joint forces over time (relative to the scenario file)
//! hold_pose = { stiffness = 2e4, damping = 2e3 }   # or: a PD holding the initial pose, N·m/rad, N·m·s/rad
//!
//! [environment]             # ground contact (leave the section out for none)
//! ground_height = 0.0       # m
//! ground_normal = [0.0, 0.0, 1.0]
//! feet = true               # the human model's heel, metatarsal and toe contacts (or "left", "right": one foot)
//! segments = false          # every segment ellipsoid touches the ground too
//! sites = []                # other sites of the model as point contacts
//! penetration_bound = 0.05  # m: deeper stops the run
//! contact = { stiffness = 2.4e5, exponent = 1.5, dissipation = 3.0, friction = 0.8 }   # see contact::law
//! # or rigid contacts with impacts (reduced formulation; not with segments):
//! # rigid = { restitution = 0.0, friction = 0.8, capture_velocity = 0.01 }
//! # trampoline = { mass = 5.0, stiffness = 5e3, damping = 50.0, height = 1.0 }  # the feet land on its bed
//!
//! [[environment.handhold]]  # a hand closed on a bar where the site is at the start
//! site = "palm_r"
//! grip = "revolute"         # or "spherical"
//! axis = [0.0, 1.0, 0.0]    # the bar's axis, world (revolute grips)
//!
//! [simulation]
//! duration = 1.0            # s
//! rate = 100.0              # output samples per second
//! formulation = "reduced"   # or "body"
//! integrator = "bdf"        # or "rk45", "semi-implicit"
//! rtol = 1e-6
//! atol = 1e-8
//! step = 1e-4               # s, semi-implicit Euler only
//!
//! [output]
//! trajectory = "timeseries.csv"
//! stats = "stats.json"
//!
//! [motion]                  # a prescribed motion: the run is then its inverse dynamics
//! gait = { speed = 1.2, cadence = 110.0 }   # the gait pattern (any two of speed, cadence, step_length)
//! # or one cycle of key frames of the model's coordinates (Model::q_names):
//! # keyframes = { period = 1.2, times = [0.0, 0.3, 0.6, 0.9], degrees = true,
//! #               coordinates = { hip_r_1x = [...], knee_r = [...] } }
//! pelvis_tilt = 10.0        # degrees, anterior
//! cycles = 1
//! right_support = [0.0, 0.5]   # the part of each cycle the right leg supports
//! double_support = 0.15     # both feet down after each change of support, fraction of the cycle
//!
//! [actuation]               # joint torques from a tracking controller (sim::Tracking)
//! law = "computed-torque"   # or "pd" (with stiffness, N·m/rad, and damping, N·m·s/rad)
//! frequency = 6.0           # Hz: the error dynamics ë + 2ζω ė + ω² e = 0
//! damping_ratio = 1.0
//! max_torque = 400.0        # N·m, every actuated coordinate (default: no limit)
//! joint_max_torque = { ankle_r = 200.0 }   # N·m, per joint
//! residuals = { stiffness = [2e4, 2e3], damping = [2e3, 2e2] }   # root residual actuators (off unless given)
//!
//! [actuation.reference]     # key frames followed, on top of the initial pose (leave out: hold it)
//! times = [0.0, 0.5, 1.0]
//! period = 1.5              # periodic; without it the first and last frames hold
//! degrees = true            # rotations in degrees (translations stay in m)
//! coordinates = { knee_r = [0.0, 60.0, 0.0] }
//! advance = { root_x = 3.5 }   # rates on top of the frames (m/s, rad/s)
//!
//! [[environment.ball]]      # a free solid ball the feet kick (it rests on or flies over the ground)
//! mass = 0.43               # kg
//! radius = 0.11             # m
//! position = [0.3, 0.1, 0.11]   # its centre at the start, m
//! velocity = [0.0, 0.0, 0.0]    # m/s
//! restitution = 0.6         # of its collisions at impact_speed (sets the contact law's dissipation)
//! impact_speed = 15.0       # m/s
//! contact = { stiffness = 2e5 }   # its compliant law with the feet and the ground
//!
//! [[check]]                 # the stated outcome: a statistic of a results column within bounds
//! name = "supporting hip rise and fall (m)"
//! column = "support_hip_height"   # or a key figure of summary.json (statistic = "value")
//! statistic = "range"       # min, max, mean, range, final, minima_per_cycle, value
//! during = "flight"         # only the samples in flight (or "contact"); default all
//! min = 0.02
//! max = 0.06
//! ```
//!
//! A prescribed motion is replayed on the Euler-angle, rigid-spine human
//! body (`variants = ["euler", "rigid-spine"]`), placed on the ground with
//! its supporting foot planted (`motion::planted`); `[simulation] rate`
//! sets its frames per second and `duration` is the motion's (cycles ×
//! period). `humdyn run` writes `timeseries.csv`/`.sto` and `summary.json`
//! with the key figures and each check's value and verdict.

use crate::Model;
use crate::algorithms::{JointLimits, LimitLaw};
use crate::contact::{CompliantLaw, ContactLaw, Contacts, Environment, Grip, RigidLaw};
use crate::human::{HumanOptions, Sex, human};
use crate::io::ImportError;
use crate::io::load::load_model;
use crate::io::torques::read_torques;
use crate::sim::{Actuation, Formulation, IntegratorKind, JointForces, Settings};
use nalgebra::Vector3;
use rand::SeedableRng;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The file as written (every field optional but the body).
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// What the scenario shows.
    pub description: Option<String>,
    /// The outcome to expect, in words and figures.
    pub expected: Option<String>,
    /// The body.
    pub body: BodySpec,
    /// Its initial state.
    #[serde(default)]
    pub initial: InitialSpec,
    /// The forces in its joints.
    #[serde(default)]
    pub forces: ForcesSpec,
    /// The surfaces it touches.
    pub environment: Option<EnvironmentSpec>,
    /// Integration settings.
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// The files written.
    #[serde(default)]
    pub output: OutputSpec,
    /// A prescribed motion (the run is then its inverse dynamics).
    pub motion: Option<MotionSpec>,
    /// Joint torques from a tracking controller.
    pub actuation: Option<ActuationSpec>,
    /// The stated outcome, as checks on the results' columns.
    #[serde(default)]
    pub check: Vec<CheckSpec>,
}

/// `[motion]`: a prescribed motion of the human body — the gait pattern or
/// key frames of the model's coordinates — placed on the ground with its
/// supporting foot planted; the run is its inverse dynamics, with the
/// ground reactions estimated.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// The gait pattern: any two of `speed` (m/s), `cadence` (steps/min),
    /// `step_length` (m).
    pub gait: Option<GaitSpec>,
    /// Key frames of one cycle.
    pub keyframes: Option<KeyFramesSpec>,
    /// Anterior tilt of the pelvis, degrees (default 10).
    #[serde(default = "default_tilt")]
    pub pelvis_tilt: f64,
    /// Number of cycles (default 1).
    #[serde(default = "default_cycles")]
    pub cycles: f64,
    /// The part of each cycle the right leg supports, as fractions of the
    /// cycle (default `[0.0, 0.5]`: from its heel strike to the left's).
    #[serde(default = "default_support")]
    pub right_support: [f64; 2],
    /// The double support after each change of supporting foot, as a
    /// fraction of the cycle (default 0.15).
    #[serde(default = "default_double_support")]
    pub double_support: f64,
}

fn default_double_support() -> f64 {
    0.15
}

fn default_tilt() -> f64 {
    10.0
}
fn default_cycles() -> f64 {
    1.0
}
fn default_support() -> [f64; 2] {
    [0.0, 0.5]
}

/// `[actuation]`: joint torques from a tracking controller
/// ([`crate::sim::Tracking`]) following `reference`, with torque limits
/// and, if asked for, root residual actuators.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ActuationSpec {
    /// `pd` or `computed-torque`.
    pub law: String,
    /// PD stiffness, N·m/rad.
    pub stiffness: Option<f64>,
    /// PD damping, N·m·s/rad.
    pub damping: Option<f64>,
    /// Computed torque: natural frequency of the error dynamics, Hz.
    pub frequency: Option<f64>,
    /// Computed torque: damping ratio of the error dynamics (default 1).
    pub damping_ratio: Option<f64>,
    /// Torque limit of every actuated coordinate, N·m (default: none).
    pub max_torque: Option<f64>,
    /// Torque limits per joint, N·m.
    #[serde(default)]
    pub joint_max_torque: BTreeMap<String, f64>,
    /// Root residual actuators (off unless given).
    pub residuals: Option<ResidualsSpec>,
    /// The key frames followed (leave out to hold the initial pose).
    pub reference: Option<ReferenceSpec>,
}

/// `[actuation] residuals = { stiffness = [N/m, N·m/rad], damping = [N·s/m, N·m·s/rad] }`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ResidualsSpec {
    /// Translational and rotational stiffness.
    pub stiffness: [f64; 2],
    /// Translational and rotational damping.
    pub damping: [f64; 2],
}

/// `[actuation.reference]`: key frames of the model's coordinates on top
/// of the initial pose.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Frame times, s.
    pub times: Vec<f64>,
    /// A periodic reference's period, s (the first frame repeats then);
    /// without it the first and last frames hold beyond the ends.
    pub period: Option<f64>,
    /// Rotations in degrees rather than radians.
    #[serde(default)]
    pub degrees: bool,
    /// Per model coordinate (`Model::q_names`), one value per frame.
    pub coordinates: BTreeMap<String, Vec<f64>>,
    /// Rates added on top of the frames, per coordinate (m/s, rad/s).
    #[serde(default)]
    pub advance: BTreeMap<String, f64>,
}

/// `[[environment.ball]]`: a free solid ball touching the ground and the
/// feet.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BallSpec {
    /// Its name (default `ball`, then `ball_2` ...).
    pub name: Option<String>,
    /// Mass, kg.
    pub mass: f64,
    /// Radius, m.
    pub radius: f64,
    /// Its centre at the start, world, m.
    pub position: [f64; 3],
    /// Its velocity at the start, world, m/s.
    pub velocity: Option<[f64; 3]>,
    /// The compliant law of its contacts with the feet and the ground
    /// (default: the environment's law's defaults with 2e5 N/m^1.5).
    pub contact: Option<CompliantLaw>,
    /// The coefficient of restitution of its collisions at `impact_speed`:
    /// sets the law's Hunt–Crossley dissipation.
    pub restitution: Option<f64>,
    /// The approach speed `restitution` holds at, m/s (default 10).
    pub impact_speed: Option<f64>,
}

/// `[motion] gait = { ... }`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GaitSpec {
    /// Walking speed, m/s.
    pub speed: Option<f64>,
    /// Steps per minute.
    pub cadence: Option<f64>,
    /// Step length, m.
    pub step_length: Option<f64>,
}

/// `[motion.keyframes]`: the frames of one cycle.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct KeyFramesSpec {
    /// The cycle's duration, s: the first frame repeats at this time.
    pub period: f64,
    /// Frame times within `[0, period)`, s.
    pub times: Vec<f64>,
    /// Values in degrees (rotations) rather than radians.
    #[serde(default)]
    pub degrees: bool,
    /// Per model coordinate (`Model::q_names`), one value per frame.
    pub coordinates: BTreeMap<String, Vec<f64>>,
}

/// `[[check]]`: a statement of the expected outcome — a statistic of a
/// results column within bounds.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CheckSpec {
    /// What is checked, in words.
    pub name: String,
    /// The results column, or a key figure of the run's summary
    /// (`summary.json`'s `figures`: `flight_time_max_s`, `ball_restitution` ...).
    pub column: String,
    /// `min`, `max`, `mean`, `range` (max − min), `final`, or
    /// `minima_per_cycle` (the major lows: local minima deeper than half
    /// the column's range on both sides, per cycle of the motion; a whole
    /// number of cycles wraps around); `value` for a key figure.
    pub statistic: String,
    /// Only the samples `in flight` (every foot contact open) or `in
    /// contact` (some foot contact closed).
    pub during: Option<String>,
    /// Lower bound, if any.
    pub min: Option<f64>,
    /// Upper bound, if any.
    pub max: Option<f64>,
}

/// `[body]`: the human model or a model file.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// The 17-segment human body.
    pub human: Option<HumanSpec>,
    /// A model file (.urdf, .osim or .toml), relative to the scenario file.
    pub model: Option<String>,
    /// Add a free root joint (URDF files).
    #[serde(default)]
    pub floating: bool,
}

/// `[body] human = { ... }`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HumanSpec {
    /// Stature, m.
    pub height: f64,
    /// Body mass, kg.
    pub mass: f64,
    /// `male` or `female`.
    pub sex: String,
    /// `rigid-spine`, `revolute-elbows`, `euler`, `ellipsoids`.
    #[serde(default)]
    pub variants: Vec<String>,
    /// Factor on the soft-tissue stiffness.
    pub tissue_stiffness: Option<f64>,
}

/// `[initial]`: a named pose, explicit coordinates, or a seeded random state.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// A named pose of the model (default: `standing` where the model has
    /// it, else the neutral configuration).
    pub pose: Option<String>,
    /// Coordinates (nq, native layout).
    pub q: Option<Vec<f64>>,
    /// Velocities (nv, native layout); zero when absent.
    pub v: Option<Vec<f64>>,
    /// Coordinates set by name ([`Model::q_names`]) on top of the pose.
    #[serde(default)]
    pub coordinates: BTreeMap<String, f64>,
    /// Velocities set by name ([`Model::v_names`]: `knee_r`, `root_wx`,
    /// `root_vz`, ...; body-frame components for free and ball joints) on
    /// top of `v`.
    #[serde(default)]
    pub velocities: BTreeMap<String, f64>,
    /// Draw a pose within the joint limits and velocities of about 1 rad/s
    /// ([`Model::random_initial_state`]).
    pub random_seed: Option<u64>,
}

/// `[forces]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ForcesSpec {
    /// Joint damping (and the limits' Hunt–Crossley damping) on.
    pub damping: bool,
    /// Joint limits enforced.
    pub limits: bool,
    /// Natural frequency of the limit springs, Hz.
    pub limit_frequency: f64,
    /// Hunt–Crossley damping of the limits, s/rad.
    pub limit_damping: f64,
    /// Applied joint forces over time (CSV, [`crate::io::torques`]),
    /// relative to the scenario file.
    pub torques: Option<String>,
    /// A posture controller holding the initial pose
    /// ([`Actuation::hold_pose`]); not with `torques`.
    pub hold_pose: Option<HoldPoseSpec>,
}

/// `[forces] hold_pose = { stiffness = 2e4, damping = 2e3 }`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HoldPoseSpec {
    /// N·m/rad.
    pub stiffness: f64,
    /// N·m·s/rad.
    pub damping: f64,
}

/// `[environment]`: the ground and the body's contacts with it.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct EnvironmentSpec {
    /// Height of the ground plane, m.
    pub ground_height: f64,
    /// Its outward normal (tilted ground when not +z).
    pub ground_normal: [f64; 3],
    /// The human model's foot contacts (heel, metatarsal heads, toe):
    /// `true`, `false`, or one foot, `"left"` or `"right"` (the other
    /// swings clear of the ground: a kicking foot).
    pub feet: FeetSpec,
    /// Every segment shape as a contact too.
    pub segments: bool,
    /// Sites of the model that touch the ground (point contacts).
    pub sites: Vec<String>,
    /// The deepest penetration allowed, m.
    pub penetration_bound: f64,
    /// The compliant contact law (the default).
    pub contact: Option<CompliantLaw>,
    /// The rigid contact law instead (impacts, unilateral constraints).
    pub rigid: Option<RigidLaw>,
    /// Handholds: sites gripping a fixed bar.
    pub handhold: Vec<HandholdSpec>,
    /// A trampoline bed the feet land on (instead of the ground).
    pub trampoline: Option<TrampolineSpec>,
    /// Balls: free bodies the feet can kick, resting on or flying over the
    /// ground.
    pub ball: Vec<BallSpec>,
}

/// `[environment] feet`: both feet, none, or one.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged, expecting = "true, false, \"left\" or \"right\"")]
pub enum FeetSpec {
    /// Both feet or none.
    Both(bool),
    /// One foot: `left` or `right`.
    One(String),
}

/// `[environment] trampoline = { ... }`: a bed of moving mass on springs
/// (`contact::TrampolineBed`; omitted keys take its defaults: 5 kg, 5 kN/m,
/// 50 N·s/m, surface at 1 m).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrampolineSpec {
    /// Moving mass, kg.
    pub mass: Option<f64>,
    /// Spring stiffness, N/m.
    pub stiffness: Option<f64>,
    /// Spring damping, N·s/m.
    pub damping: Option<f64>,
    /// Height of the unloaded surface, m.
    pub height: Option<f64>,
}

impl TrampolineSpec {
    /// The bed, checked: positive mass and stiffness, non-negative damping,
    /// finite height.
    fn bed(&self) -> Result<crate::contact::TrampolineBed, SpecError> {
        let d = crate::contact::TrampolineBed::default();
        let bed = crate::contact::TrampolineBed {
            mass: self.mass.unwrap_or(d.mass),
            stiffness: self.stiffness.unwrap_or(d.stiffness),
            damping: self.damping.unwrap_or(d.damping),
            height: self.height.unwrap_or(d.height),
            ..d
        };
        for (key, x, ok) in [
            ("environment.trampoline.mass", bed.mass, bed.mass > 0.0),
            ("environment.trampoline.stiffness", bed.stiffness, bed.stiffness > 0.0),
            ("environment.trampoline.damping", bed.damping, bed.damping >= 0.0),
            ("environment.trampoline.height", bed.height, true),
        ] {
            if !(x.is_finite() && ok) {
                return Err(bad(key, format!("{x}, expected a finite{} number", if ok { "" } else { " positive" })));
            }
        }
        Ok(bed)
    }
}

/// A ball's name: its own, else `ball`, `ball_2` ...
fn ball_name(b: &BallSpec, k: usize) -> String {
    b.name.clone().unwrap_or_else(|| if k == 0 { "ball".into() } else { format!("ball_{}", k + 1) })
}

impl BallSpec {
    /// The ball's contact law, checked: its own or the default ball law
    /// (2e5 N/m^1.5), its dissipation set by `restitution` when given.
    fn law(&self, k: usize) -> Result<CompliantLaw, SpecError> {
        let key = |f: &str| format!("environment.ball[{k}].{f}");
        let law = self.contact.unwrap_or(CompliantLaw { stiffness: 2e5, ..CompliantLaw::default() });
        if let Err((field, value)) = law.check() {
            return Err(bad(&key(&format!("contact.{field}")), format!("{value} is out of range")));
        }
        let Some(e) = self.restitution else {
            if self.impact_speed.is_some() {
                return Err(bad(&key("impact_speed"), "is the speed `restitution` holds at: give restitution too"));
            }
            return Ok(law);
        };
        if self.contact.is_some_and(|c| c.dissipation != CompliantLaw::default().dissipation) {
            return Err(bad(&key("restitution"), "sets the contact's dissipation: leave contact.dissipation out"));
        }
        let speed = self.impact_speed.unwrap_or(10.0);
        law.with_restitution(e, speed).ok_or_else(|| {
            bad(
                &key("restitution"),
                format!("{e} at {speed} m/s, expected a coefficient in (0, 1] at a positive speed"),
            )
        })
    }

    /// Checks the mass, radius, position and velocity.
    fn check(&self, k: usize) -> Result<(), SpecError> {
        let key = |f: &str| format!("environment.ball[{k}].{f}");
        for (f, x) in [("mass", self.mass), ("radius", self.radius)] {
            if !(x.is_finite() && x > 0.0) {
                return Err(bad(&key(f), format!("{x}, expected a positive number")));
            }
        }
        for (f, x) in [("position", Some(self.position)), ("velocity", self.velocity)] {
            if let Some(x) = x.filter(|x| !x.iter().all(|c| c.is_finite())) {
                return Err(bad(&key(f), format!("{x:?}, expected finite coordinates")));
            }
        }
        Ok(())
    }
}

/// `[[environment.handhold]]`: a site of the model held where it is at the
/// start.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HandholdSpec {
    /// The holding site (`palm_r` ...).
    pub site: String,
    /// `spherical` (default) or `revolute`.
    #[serde(default)]
    pub grip: Option<String>,
    /// A revolute grip's bar axis, world (default +y).
    pub axis: Option<[f64; 3]>,
    /// Its name in the outputs (default `bar_<site>`).
    pub name: Option<String>,
}

impl Default for EnvironmentSpec {
    fn default() -> Self {
        EnvironmentSpec {
            ground_height: 0.0,
            ground_normal: [0.0, 0.0, 1.0],
            feet: FeetSpec::Both(true),
            segments: false,
            sites: vec![],
            penetration_bound: Environment::default().penetration_bound,
            contact: None,
            rigid: None,
            handhold: vec![],
            trampoline: None,
            ball: vec![],
        }
    }
}

/// The environment a spec describes, on `model` at the start `q0`.
fn environment(model: &Model, e: &EnvironmentSpec, q0: &[f64]) -> Result<Contacts, SpecError> {
    let law: ContactLaw = match (e.contact, e.rigid) {
        (Some(_), Some(_)) => {
            return Err(bad("environment.rigid", "give either contact (compliant) or rigid, not both"));
        }
        (_, Some(r)) => r.into(),
        (c, None) => c.unwrap_or_default().into(),
    };
    if let Err((field, value)) = law.check() {
        let table = if law.rigid().is_some() { "rigid" } else { "contact" };
        return Err(bad(&format!("environment.{table}.{field}"), format!("{value} is out of range")));
    }
    if law.rigid().is_some() && e.segments {
        return Err(bad(
            "environment.segments",
            "segment ellipsoids touch through the compliant law only (leave out rigid, or set segments = false)",
        ));
    }
    let n = Vector3::from(e.ground_normal);
    if !(n.iter().all(|x| x.is_finite()) && n.norm() > 0.0) {
        return Err(bad("environment.ground_normal", format!("{:?}, expected a non-zero vector", e.ground_normal)));
    }
    if !e.ground_height.is_finite() {
        return Err(bad("environment.ground_height", format!("{}, expected a height in m", e.ground_height)));
    }
    let mut env = Environment { penetration_bound: e.penetration_bound, ..Environment::default() };
    let ground = env.add_ground(e.ground_height, n);
    // the feet land on the trampoline's bed when there is one
    let feet_surface = match (&e.trampoline, model.body_index("bed")) {
        (Some(_), Some(b)) => {
            env.add_surface("bed", b, crate::spatial::Transform::identity(), crate::contact::SurfaceShape::Plane)
        }
        _ => ground,
    };
    let sides: &[&str] = match &e.feet {
        FeetSpec::Both(true) => &["r", "l"],
        FeetSpec::Both(false) => &[],
        FeetSpec::One(s) if s == "right" => &["r"],
        FeetSpec::One(s) if s == "left" => &["l"],
        FeetSpec::One(s) => {
            return Err(bad("environment.feet", format!("\"{s}\", expected true, false, \"left\" or \"right\"")));
        }
    };
    for side in sides {
        env.add_human_foot(model, side, feet_surface, law).map_err(|err| {
            bad("environment.feet", format!("{err}: the foot contacts are the human model's (set feet = false)"))
        })?;
    }
    let sites: Vec<&str> = e.sites.iter().map(String::as_str).collect();
    env.add_site_contacts(model, &sites, ground, law, None).map_err(|err| bad("environment.sites", err.to_string()))?;
    if e.segments {
        // the segments' shapes (a ball's and a bed's surfaces have their own contacts)
        let carried: Vec<usize> = (0..e.ball.len())
            .filter_map(|k| model.body_index(&ball_name(&e.ball[k], k)))
            .chain(e.trampoline.as_ref().and_then(|_| model.body_index("bed")))
            .collect();
        env.add_shape_contacts(model, ground, law, &carried);
    }
    for (k, b) in e.ball.iter().enumerate() {
        let name = ball_name(b, k);
        let law = b.law(k)?;
        let body = model.body_index(&name).ok_or_else(|| bad(&format!("environment.ball[{k}]"), "not in the model"))?;
        let surface = env.add_surface(
            name.clone(),
            body,
            crate::spatial::Transform::identity(),
            crate::contact::SurfaceShape::Sphere { radius: b.radius },
        );
        // the ball on the ground, and the feet's shapes on the ball
        env.add_contact(crate::contact::Contact {
            name: name.clone(),
            body,
            placement: crate::spatial::Transform::identity(),
            shape: crate::contact::ContactShape::Sphere { radius: b.radius },
            surface: ground,
            law: law.into(),
            group: Some(name.clone()),
        });
        for foot in ["foot_r", "foot_l"] {
            let Some(fb) = model.body_index(foot) else { continue };
            for (n, s) in model.shapes().iter().filter(|s| s.body == fb).enumerate() {
                let shape = match s.geometry {
                    crate::model::Geometry::Ellipsoid { semi_axes } => {
                        crate::contact::ContactShape::Ellipsoid { semi_axes }
                    }
                    crate::model::Geometry::Sphere { radius } => crate::contact::ContactShape::Sphere { radius },
                    crate::model::Geometry::Box { .. } => continue,
                };
                env.add_contact(crate::contact::Contact {
                    // one contact per shape of the foot (the human's foot has one)
                    name: if n == 0 { format!("{name}_{foot}") } else { format!("{name}_{foot}_{n}") },
                    body: fb,
                    placement: s.placement,
                    shape,
                    surface,
                    law: law.into(),
                    group: Some(format!("{name}_{foot}")),
                });
            }
        }
    }
    for (k, h) in e.handhold.iter().enumerate() {
        let key = |f: &str| format!("environment.handhold[{k}].{f}");
        let frame = model
            .frame_index(&h.site)
            .map(|i| &model.frames()[i])
            .ok_or_else(|| bad(&key("site"), format!("\"{}\" is not a site of the model", h.site)))?;
        let grip = match h.grip.as_deref().unwrap_or("spherical") {
            "spherical" => Grip::Spherical,
            "revolute" => {
                let axis = Vector3::from(h.axis.unwrap_or([0.0, 1.0, 0.0]));
                match axis.try_normalize(0.0).filter(|a| a.iter().all(|x| x.is_finite())) {
                    Some(axis) => Grip::Revolute { axis },
                    None => return Err(bad(&key("axis"), format!("{:?}, expected a non-zero vector", h.axis))),
                }
            }
            other => return Err(bad(&key("grip"), format!("\"{other}\", expected \"spherical\" or \"revolute\""))),
        };
        if h.axis.is_some() && grip == Grip::Spherical {
            return Err(bad(&key("axis"), "an axis is for revolute grips (set grip = \"revolute\")"));
        }
        let mut data = model.data();
        crate::algorithms::forward_kinematics(model, &mut data, q0)
            .map_err(|err| bad(&key("site"), err.to_string()))?;
        let anchor = data.placement(frame.body).act_point(&frame.placement.trans);
        let name = h.name.clone().unwrap_or_else(|| format!("bar_{}", h.site));
        env.add_handhold(model, q0, name, frame.body, anchor, grip)
            .map_err(|err| bad(&key("site"), err.to_string()))?;
    }
    Contacts::new(model, env).map_err(|err| bad("environment", err.to_string()))
}

impl Default for ForcesSpec {
    fn default() -> Self {
        let law = LimitLaw::default();
        ForcesSpec {
            damping: true,
            limits: true,
            limit_frequency: law.frequency,
            limit_damping: law.damping,
            torques: None,
            hold_pose: None,
        }
    }
}

/// `[simulation]`: the [`Settings`].
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Simulated time, s.
    pub duration: f64,
    /// Output samples per second.
    pub rate: f64,
    /// `reduced` or `body`.
    pub formulation: String,
    /// `bdf`, `rk45` or `semi-implicit`.
    pub integrator: String,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Semi-implicit Euler step, s.
    pub step: f64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        let s = Settings::default();
        SimulationSpec {
            duration: s.duration,
            rate: s.rate,
            formulation: s.formulation.name().into(),
            integrator: s.integrator.name().into(),
            rtol: s.rtol,
            atol: s.atol,
            step: s.step,
        }
    }
}

/// `[output]`: file names inside the output folder.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// The samples (CSV, [`crate::sim::Recording`]'s columns).
    pub trajectory: String,
    /// The run's statistics (JSON).
    pub stats: String,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec { trajectory: "timeseries.csv".into(), stats: "stats.json".into() }
    }
}

/// A value that cannot be used: the key (`section.key`) and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{key}`: {message}")]
pub struct SpecError {
    /// The key, e.g. `simulation.duration`.
    pub key: String,
    /// What was expected and what was found.
    pub message: String,
}

fn bad(key: &str, message: impl Into<String>) -> SpecError {
    SpecError { key: key.into(), message: message.into() }
}

/// A scenario ready to run.
#[derive(Debug)]
pub struct Scenario {
    /// What the scenario shows.
    pub description: Option<String>,
    /// The outcome to expect.
    pub expected: Option<String>,
    /// The body.
    pub model: Model,
    /// Initial coordinates (nq).
    pub q0: Vec<f64>,
    /// Initial velocities (nv).
    pub v0: Vec<f64>,
    /// The joint forces.
    pub forces: JointForces,
    /// Integration settings.
    pub settings: Settings,
    /// The files to write.
    pub output: OutputSpec,
    /// The prescribed motion, when the run is its inverse dynamics.
    pub motion: Option<crate::motion::PrescribedMotion>,
    /// The stated outcome's checks.
    pub checks: Vec<CheckSpec>,
}

impl Scenario {
    /// Reads and checks a scenario file; errors carry the file and the line
    /// of the offending key.
    pub fn from_file(path: &Path) -> Result<Scenario, ImportError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ImportError::at(0, 0, format!("cannot read the file: {e}")).in_file(file.clone()))?;
        let spec = parse(&text).map_err(|e| e.in_file(file.clone()))?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Scenario::from_spec(&spec, &base).map_err(|e| match e {
            ResolveError::Spec(e) => {
                let line = line_of(&text, &e.key);
                ImportError::at(line, 0, e.to_string()).in_file(file)
            }
            ResolveError::File(e) => e,
        })
    }

    /// Checks a spec and builds what it describes; relative paths are
    /// taken from `base`.
    pub fn from_spec(spec: &ScenarioSpec, base: &Path) -> Result<Scenario, ResolveError> {
        let mut model = body(&spec.body, base)?;
        if let Some(t) = spec.environment.as_ref().and_then(|e| e.trampoline.as_ref()) {
            let mut m = model.spec().clone();
            crate::contact::add_trampoline_bed(&mut m, "bed", &t.bed()?);
            model = crate::model::ModelBuilder::from_spec(m)
                .build()
                .and_then(|model| crate::algorithms::check_mass_matrix(&model).map(|()| model))
                .map_err(|e| bad("environment.trampoline", format!("the bed cannot join the model: {e}")))?;
        }
        let balls = spec.environment.as_ref().map_or(&[][..], |e| &e.ball[..]);
        if !balls.is_empty() {
            let mut m = model.spec().clone();
            for (k, b) in balls.iter().enumerate() {
                b.check(k)?;
                let name = ball_name(b, k);
                if m.bodies.iter().any(|x| x.name == name) {
                    return Err(
                        bad(&format!("environment.ball[{k}].name"), format!("the model has a body `{name}`")).into()
                    );
                }
                crate::contact::add_ball(&mut m, &name, b.mass, b.radius, Vector3::from(b.position));
            }
            model = crate::model::ModelBuilder::from_spec(m)
                .build()
                .and_then(|model| crate::algorithms::check_mass_matrix(&model).map(|()| model))
                .map_err(|e| bad("environment.ball", format!("the ball cannot join the model: {e}")))?;
        }
        if !balls.is_empty() && spec.initial.random_seed.is_some() {
            return Err(bad(
                "initial.random_seed",
                "draws every coordinate, a ball's too: give the body's pose and the balls' positions instead",
            )
            .into());
        }
        let (mut q0, mut v0) = initial(&model, &spec.initial)?;
        for (k, b) in balls.iter().enumerate() {
            let body = model.body_index(&ball_name(b, k)).unwrap_or(0);
            let (iq, iv) = (model.idx_q(body), model.idx_v(body));
            // where the file puts it, unturned (its body axes the world's),
            // unless `initial.q` gives every coordinate itself
            if spec.initial.q.is_none() {
                q0[iq..iq + 7].copy_from_slice(&[b.position[0], b.position[1], b.position[2], 1.0, 0.0, 0.0, 0.0]);
            }
            if let Some(velocity) = b.velocity {
                v0[iv + 3..iv + 6].copy_from_slice(&velocity);
            }
        }
        let settings = settings(&spec.simulation)?;
        let f = &spec.forces;
        let mut forces = JointForces::new(&model);
        forces.damping = f.damping;
        if !(f.limit_frequency.is_finite() && f.limit_frequency > 0.0) {
            return Err(bad(
                "forces.limit_frequency",
                format!("{}, expected a positive number of Hz", f.limit_frequency),
            )
            .into());
        }
        if !(f.limit_damping.is_finite() && f.limit_damping >= 0.0) {
            return Err(bad(
                "forces.limit_damping",
                format!("{}, expected a non-negative number of s/rad", f.limit_damping),
            )
            .into());
        }
        let law = LimitLaw { frequency: f.limit_frequency, damping: if f.damping { f.limit_damping } else { 0.0 } };
        forces.limits = f.limits.then(|| JointLimits::new(&model, law));
        if let Some(t) = &f.torques {
            forces.actuation = Actuation::Table(read_torques(&base.join(t), &model)?);
        }
        if let Some(h) = &f.hold_pose {
            if f.torques.is_some() {
                return Err(bad("forces.hold_pose", "give either torques or hold_pose, not both").into());
            }
            for (key, x) in [("forces.hold_pose.stiffness", h.stiffness), ("forces.hold_pose.damping", h.damping)] {
                if !(x.is_finite() && x >= 0.0) {
                    return Err(bad(key, format!("{x}, expected a non-negative number")).into());
                }
            }
            forces.actuation = Actuation::hold_pose(&model, q0.clone(), h.stiffness, h.damping);
        }
        if let Some(a) = &spec.actuation {
            if f.torques.is_some() || f.hold_pose.is_some() || spec.motion.is_some() {
                return Err(bad(
                    "actuation",
                    "the joint torques come from one source: leave out forces.torques, forces.hold_pose and [motion]",
                )
                .into());
            }
            forces.actuation = tracking(&model, a, &q0)?.into();
        }
        if let Some(e) = &spec.environment {
            let contacts = environment(&model, e, &q0)?;
            if contacts.has_constraints() && settings.formulation == Formulation::Body {
                return Err(bad(
                    "simulation.formulation",
                    "rigid contacts and handholds are simulated in reduced coordinates: set formulation = \"reduced\"",
                )
                .into());
            }
            forces.contacts = Some(contacts);
        }
        for (key, name) in [("output.trajectory", &spec.output.trajectory), ("output.stats", &spec.output.stats)] {
            if name.is_empty() || Path::new(name).components().count() != 1 {
                return Err(bad(
                    key,
                    format!("\"{name}\", expected a plain file name (written inside the output folder)"),
                )
                .into());
            }
        }
        let motion = spec.motion.as_ref().map(|m| prescribed(&model, m)).transpose()?;
        for (k, c) in spec.check.iter().enumerate() {
            const STATS: [&str; 7] = ["min", "max", "mean", "range", "final", "minima_per_cycle", "value"];
            if c.during.is_some() && c.statistic == "value" {
                return Err(bad(
                    &format!("check[{k}].during"),
                    "selects samples of a column; a key figure (statistic = \"value\") has none",
                )
                .into());
            }
            if let Some(d) = c.during.as_deref().filter(|d| !["flight", "contact"].contains(d)) {
                return Err(
                    bad(&format!("check[{k}].during"), format!("\"{d}\", expected \"flight\" or \"contact\"")).into()
                );
            }
            if !STATS.contains(&c.statistic.as_str()) {
                return Err(bad(
                    &format!("check[{k}].statistic"),
                    format!("\"{}\", expected one of {}", c.statistic, STATS.join(", ")),
                )
                .into());
            }
            if c.min.is_none() && c.max.is_none() {
                return Err(
                    bad(&format!("check[{k}].min"), "give a lower bound (min), an upper bound (max) or both").into()
                );
            }
        }
        Ok(Scenario {
            description: spec.description.clone(),
            expected: spec.expected.clone(),
            model,
            q0,
            v0,
            forces,
            settings,
            output: spec.output.clone(),
            motion,
            checks: spec.check.clone(),
        })
    }
}

/// Why a spec could not be resolved: a bad value, or a file it names.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ResolveError {
    /// A value out of range or inconsistent.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// A model or torque file that cannot be read.
    #[error(transparent)]
    File(#[from] ImportError),
}

/// Parses a scenario file's text (unknown keys and wrong types are errors
/// with their line and column).
pub fn parse(text: &str) -> Result<ScenarioSpec, ImportError> {
    toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map(|s| position(text, s.start)).unwrap_or((0, 0));
        ImportError::at(line, column, e.message().to_string())
    })
}

/// 1-based line and column of byte `offset`.
fn position(text: &str, offset: usize) -> (u32, u32) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map(|l| l.chars().count()).unwrap_or(0) + 1;
    (line as u32, column as u32)
}

/// The line where `section.key` (or `section.table.key`) is set, 0 when it
/// is not written out: the first line in the section's table that assigns
/// the key, inline tables included; the table's header when the key is a
/// table (`actuation.reference`).
fn line_of(text: &str, dotted: &str) -> u32 {
    // `section.key`, `section.table.key` for a key of a table or of an
    // inline table, or `section.array[k].key` for a key of the k-th
    // `[[section.array]]`
    match dotted.split_once('[') {
        Some((head, rest)) => {
            let (k, field) = rest.split_once("].").unwrap_or((rest, ""));
            line_in(text, head, k.parse::<usize>().ok(), field.rsplit('.').next().unwrap_or(field))
        }
        None => {
            let key = dotted.rsplit('.').next().unwrap_or(dotted);
            let header = text.lines().position(|l| {
                let l = l.split('#').next().unwrap_or("").trim();
                l.starts_with('[') && l.trim_matches(|c| c == '[' || c == ']').trim() == dotted
            });
            let table = dotted.rsplit_once('.').map_or("", |(s, _)| s);
            let first = dotted.split_once('.').map_or("", |(s, _)| s);
            header
                .map(|k| k as u32 + 1)
                .into_iter()
                .chain([table, first].map(|s| line_in(text, s, None, key)))
                .find(|&l| l > 0)
                .unwrap_or(0)
        }
    }
}

/// The first line in table `section` (its `occurrence`-th, for arrays of
/// tables) that assigns `key`, 0 when none does.
fn line_in(text: &str, section: &str, occurrence: Option<usize>, key: &str) -> u32 {
    let mut current = "";
    let mut seen = 0usize;
    for (k, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.starts_with('[') {
            current = line.trim_matches(|c| c == '[' || c == ']').trim();
            if current == section {
                seen += 1;
            }
            continue;
        }
        if current != section || occurrence.is_some_and(|o| o + 1 != seen) {
            continue;
        }
        let assigns = line.split([',', '{']).any(|part| {
            let part = part.trim();
            part.strip_prefix(key).is_some_and(|rest| rest.trim_start().starts_with('='))
        });
        if assigns {
            return k as u32 + 1;
        }
    }
    0
}

fn body(b: &BodySpec, base: &Path) -> Result<Model, ResolveError> {
    match (&b.human, &b.model) {
        (Some(h), None) => {
            if b.floating {
                return Err(bad("body.floating", "applies to a model file; the human body's root is free").into());
            }
            let sex = Sex::from_name(&h.sex)
                .ok_or_else(|| bad("body.human.sex", format!("\"{}\", expected male or female", h.sex)))?;
            let mut o = HumanOptions::new(h.height, h.mass, sex);
            for v in &h.variants {
                o.apply_variant(v).map_err(|e| bad("body.human.variants", e))?;
            }
            if let Some(k) = h.tissue_stiffness {
                o.tissue_stiffness = k;
            }
            human(&o).map_err(|e| {
                let key = match e {
                    crate::human::HumanError::Height(_) => "body.human.height",
                    crate::human::HumanError::Mass(_) => "body.human.mass",
                    crate::human::HumanError::TissueStiffness(_) => "body.human.tissue_stiffness",
                    crate::human::HumanError::Build(_) | crate::human::HumanError::Length { .. } => "body.human",
                };
                bad(key, e.to_string()).into()
            })
        }
        (None, Some(m)) => Ok(load_model(&base.join(m), b.floating)?.model),
        (Some(_), Some(_)) => Err(bad("body", "give either `human` or `model`, not both").into()),
        (None, None) => Err(bad("body", "missing: give `human = { height, mass, sex }` or `model = \"file\"`").into()),
    }
}

fn initial(model: &Model, i: &InitialSpec) -> Result<(Vec<f64>, Vec<f64>), SpecError> {
    if let Some(seed) = i.random_seed {
        if i.q.is_some() || i.v.is_some() || i.pose.is_some() || !i.coordinates.is_empty() || !i.velocities.is_empty() {
            return Err(bad("initial.random_seed", "draws the whole state: leave out the other initial keys"));
        }
        let (q, v) = model.random_initial_state(&mut rand_pcg::Pcg64::seed_from_u64(seed));
        return Ok((q.as_slice().to_vec(), v.as_slice().to_vec()));
    }
    let mut q = match (&i.pose, &i.q) {
        (Some(_), Some(_)) => return Err(bad("initial.q", "give either `pose` or `q`, not both")),
        (Some(name), None) => model.pose(name).map(<[f64]>::to_vec).ok_or_else(|| {
            let known: Vec<&str> = model.spec().poses.iter().map(|p| p.name.as_str()).collect();
            let known = if known.is_empty() { "none".to_string() } else { known.join(", ") };
            bad("initial.pose", format!("the model has no pose \"{name}\" (it has: {known})"))
        })?,
        (None, Some(q)) => q.clone(),
        (None, None) => {
            model.pose("standing").map(<[f64]>::to_vec).unwrap_or_else(|| model.neutral().as_slice().to_vec())
        }
    };
    set_named(&mut q, &model.q_names(), &i.coordinates, "initial.coordinates")?;
    model
        .check_configuration("q", &q, crate::model::QUATERNION_TOLERANCE)
        .map_err(|e| bad("initial.q", e.to_string()))?;
    let mut v = match &i.v {
        Some(v) => {
            model.check_len("v", v.len(), true).map_err(|e| bad("initial.v", e.to_string()))?;
            v.clone()
        }
        None => vec![0.0; model.nv()],
    };
    set_named(&mut v, &model.v_names(), &i.velocities, "initial.velocities")?;
    crate::model::check_finite("v", &v).map_err(|e| bad("initial.v", e.to_string()))?;
    Ok((q, v))
}

/// Sets entries of `x` by their `names`.
fn set_named(x: &mut [f64], names: &[String], values: &BTreeMap<String, f64>, key: &str) -> Result<(), SpecError> {
    for (name, value) in values {
        let Some(k) = names.iter().position(|n| n == name) else {
            let shown: Vec<&str> = names.iter().take(8).map(String::as_str).collect();
            return Err(bad(key, format!("`{name}` is not a name of the model (names: {}, ...)", shown.join(", "))));
        };
        x[k] = *value;
    }
    Ok(())
}

/// The key frames of `coordinates` (model coordinate names, one value per
/// time) at `times`, as a smooth motion, with each column's configuration
/// index: periodic with `period` (times within `[0, period)`, the first
/// frame repeating at `period`), else holding its ends. `degrees` scales
/// the rotational coordinates (not translations). Errors name `key`.
fn key_frames(
    model: &Model,
    key: &str,
    times: &[f64],
    period: Option<f64>,
    degrees: bool,
    coordinates: &BTreeMap<String, Vec<f64>>,
) -> Result<(crate::motion::KeyFrameMotion, Vec<usize>), SpecError> {
    use crate::motion::{KeyFrameMotion, KeyFrames};
    if let Some(p) = period {
        if !(p.is_finite() && p > 0.0) {
            return Err(bad(&format!("{key}.period"), format!("{p}, expected a positive duration in s")));
        }
        if let Some(&t) = times.iter().find(|&&t| !(0.0..p).contains(&t)) {
            return Err(bad(&format!("{key}.times"), format!("{t} s is outside [0, period = {p} s)")));
        }
    }
    let q_names = model.q_names();
    let mut names = vec![];
    let mut index = vec![];
    let mut scale = vec![];
    for (name, values) in coordinates {
        let Some(i) = q_names.iter().position(|n| n == name) else {
            return Err(bad(
                &format!("{key}.coordinates"),
                format!("\"{name}\" is not a coordinate of the model (e.g. hip_r_1x, knee_r, ankle_r)"),
            ));
        };
        if values.len() != times.len() {
            return Err(bad(
                &format!("{key}.coordinates"),
                format!("\"{name}\" has {} values for {} times", values.len(), times.len()),
            ));
        }
        let body = model.body_of_q(i).unwrap_or(1);
        use crate::model::JointType;
        let translation = match model.joint(body).kind() {
            JointType::Prismatic { .. } => true,
            JointType::Free | JointType::Spring6 => i - model.idx_q(body) < 3,
            _ => false,
        };
        names.push(name.clone());
        index.push(i);
        scale.push(if degrees && !translation { std::f64::consts::PI / 180.0 } else { 1.0 });
    }
    let mut times = times.to_vec();
    let mut values: Vec<Vec<f64>> =
        (0..times.len()).map(|f| coordinates.values().zip(&scale).map(|(v, s)| v[f] * s).collect()).collect();
    if let Some(p) = period {
        times.push(p);
        if let Some(first) = values.first().cloned() {
            values.push(first);
        }
    }
    let motion = KeyFrameMotion::new(&KeyFrames { names, times, values, periodic: period.is_some() })
        .map_err(|e| bad(key, e.to_string()))?;
    Ok((motion, index))
}

/// The tracking controller of `[actuation]` on `model` from `q0`.
fn tracking(model: &Model, a: &ActuationSpec, q0: &[f64]) -> Result<crate::sim::Tracking, SpecError> {
    use crate::sim::{Reference, Residuals, Tracking, TrackingLaw};
    let gain = |name: &str, x: Option<f64>, default: Option<f64>| -> Result<f64, SpecError> {
        let key = format!("actuation.{name}");
        match x.or(default) {
            Some(x) if x.is_finite() && x >= 0.0 => Ok(x),
            Some(x) => Err(bad(&key, format!("{x}, expected a non-negative number"))),
            None => Err(bad(&key, format!("missing: the {} law needs it", a.law))),
        }
    };
    let unused = |names: [(&str, Option<f64>); 2]| -> Result<(), SpecError> {
        match names.iter().find(|(_, x)| x.is_some()) {
            Some((n, _)) => Err(bad(&format!("actuation.{n}"), format!("is not a parameter of the {} law", a.law))),
            None => Ok(()),
        }
    };
    let law = match a.law.as_str() {
        "pd" => {
            unused([("frequency", a.frequency), ("damping_ratio", a.damping_ratio)])?;
            TrackingLaw::Pd {
                stiffness: gain("stiffness", a.stiffness, None)?,
                damping: gain("damping", a.damping, None)?,
            }
        }
        "computed-torque" => {
            unused([("stiffness", a.stiffness), ("damping", a.damping)])?;
            TrackingLaw::ComputedTorque {
                frequency: gain("frequency", a.frequency, None)?,
                damping_ratio: gain("damping_ratio", a.damping_ratio, Some(1.0))?,
            }
        }
        other => return Err(bad("actuation.law", format!("\"{other}\", expected \"pd\" or \"computed-torque\""))),
    };
    let reference = match &a.reference {
        None => Reference::hold(q0.to_vec()),
        Some(r) => {
            let (motion, _) = key_frames(model, "actuation.reference", &r.times, r.period, r.degrees, &r.coordinates)?;
            let advance: Vec<(String, f64)> = r.advance.iter().map(|(k, v)| (k.clone(), *v)).collect();
            Reference::new(model, q0.to_vec(), motion, &advance)
                .map_err(|e| bad("actuation.reference", e.to_string()))?
        }
    };
    let max = a.max_torque.unwrap_or(f64::INFINITY);
    let mut t = Tracking::new(model, reference, law, max).map_err(|e| bad("actuation.max_torque", e.to_string()))?;
    for (joint, &m) in &a.joint_max_torque {
        let body = model
            .joint_index(joint)
            .ok_or_else(|| bad("actuation.joint_max_torque", format!("`{joint}` is not a joint of the model")))?;
        t.limit_joint(model, body, m).map_err(|e| bad("actuation.joint_max_torque", e.to_string()))?;
    }
    match a.residuals {
        Some(r) => {
            t = t
                .with_residuals(model, Residuals { stiffness: r.stiffness, damping: r.damping })
                .map_err(|e| bad("actuation.residuals", e.to_string()))?;
        }
        None if t.follows_root(model) => {
            return Err(bad(
                "actuation.reference.coordinates",
                "the root's position is followed by residual actuators only (give `residuals`); the joints drive the rest",
            ));
        }
        None => {}
    }
    Ok(t)
}

/// The prescribed motion of `[motion]` on the human `model`.
fn prescribed(model: &Model, m: &MotionSpec) -> Result<crate::motion::PrescribedMotion, SpecError> {
    use crate::motion::Source;
    use crate::motion::{GaitParameters, GaitPattern};
    for j in ["root", "hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"] {
        if model.joint_index(j).is_none() {
            return Err(bad("motion", format!("a prescribed motion needs the human body (no joint `{j}`)")));
        }
    }
    if !matches!(model.joint(model.joint_index("hip_r").unwrap_or(1)).kind(), crate::model::JointType::Euler { .. })
        || model
            .joint_index("waist")
            .is_none_or(|w| !matches!(model.joint(w).kind(), crate::model::JointType::Euler { .. }))
    {
        return Err(bad(
            "body.human.variants",
            "a prescribed motion is replayed on the Euler-angle, rigid-spine body: add variants = [\"euler\", \"rigid-spine\"]",
        ));
    }
    let source = match (&m.gait, &m.keyframes) {
        (Some(g), None) => {
            let p = GaitParameters { speed: g.speed, cadence: g.cadence, step_length: g.step_length };
            Source::Gait(Box::new(GaitPattern::new(&p).map_err(|e| bad("motion.gait", e.to_string()))?))
        }
        (None, Some(k)) => {
            let (motion, index) =
                key_frames(model, "motion.keyframes", &k.times, Some(k.period), k.degrees, &k.coordinates)?;
            Source::KeyFrames(motion, index)
        }
        _ => return Err(bad("motion", "give either `gait` or `keyframes`")),
    };
    if !(m.cycles.is_finite() && m.cycles > 0.0) {
        return Err(bad("motion.cycles", format!("{}, expected a positive number of cycles", m.cycles)));
    }
    if !(m.pelvis_tilt.is_finite() && m.pelvis_tilt.abs() <= 45.0) {
        return Err(bad("motion.pelvis_tilt", format!("{}, expected degrees within ±45", m.pelvis_tilt)));
    }
    if !(0.0..0.5).contains(&m.double_support) {
        return Err(bad(
            "motion.double_support",
            format!("{}, expected a fraction of the cycle in [0, 0.5)", m.double_support),
        ));
    }
    if m.right_support.iter().any(|x| !(0.0..=1.0).contains(x)) {
        return Err(bad(
            "motion.right_support",
            format!("{:?}, expected fractions of the cycle in [0, 1]", m.right_support),
        ));
    }
    Ok(crate::motion::PrescribedMotion {
        source,
        pelvis_tilt: m.pelvis_tilt.to_radians(),
        cycles: m.cycles,
        right_support: m.right_support,
        double_support: m.double_support,
    })
}

fn settings(s: &SimulationSpec) -> Result<Settings, SpecError> {
    let formulation = Formulation::from_name(&s.formulation)
        .ok_or_else(|| bad("simulation.formulation", format!("\"{}\", expected reduced or body", s.formulation)))?;
    let integrator = IntegratorKind::from_name(&s.integrator).ok_or_else(|| {
        bad("simulation.integrator", format!("\"{}\", expected bdf, rk45 or semi-implicit", s.integrator))
    })?;
    let settings = Settings {
        duration: s.duration,
        rate: s.rate,
        formulation,
        integrator,
        rtol: s.rtol,
        atol: s.atol,
        step: s.step,
    };
    settings.check().map_err(|e| match e {
        crate::sim::SimError::Setting { name, problem } => bad(&format!("simulation.{name}"), problem),
        other => bad("simulation", other.to_string()),
    })?;
    Ok(settings)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_found_on_their_lines() {
        let text =
            "[body]\nhuman = { height = 9.0, mass = 70.0, sex = \"male\" }\n\n[simulation]\n# c\nduration = -1\n";
        assert_eq!(line_of(text, "simulation.duration"), 6);
        assert_eq!(line_of(text, "body.human"), 2);
        assert_eq!(line_of(text, "body.human.mass"), 2);
        assert_eq!(line_of(text, "simulation.rate"), 0);
    }

    #[test]
    fn bad_values_name_their_key() {
        let cases = [
            ("[body]\n", "body"),
            ("[body]\nhuman = { height = 9.0, mass = 70.0, sex = \"male\" }\n", "body.human.height"),
            ("[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"x\" }\n", "body.human.sex"),
            (
                "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[simulation]\nduration = 0\n",
                "simulation.duration",
            ),
            (
                "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[simulation]\nintegrator = \"euler\"\n",
                "simulation.integrator",
            ),
            (
                "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[initial]\npose = \"sitting\"\n",
                "initial.pose",
            ),
            ("[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[initial]\nv = [1.0]\n", "initial.v"),
            (
                "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[output]\nstats = \"../x.json\"\n",
                "output.stats",
            ),
        ];
        let h = "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\", variants = [\"euler\"] }\n";
        let extra = [
            ("[actuation]\nlaw = \"pid\"\n", "actuation.law"),
            ("[actuation]\nlaw = \"computed-torque\"\n", "actuation.frequency"),
            ("[actuation]\nlaw = \"computed-torque\"\nfrequency = 5.0\nstiffness = 1.0\n", "actuation.stiffness"),
            ("[actuation]\nlaw = \"pd\"\nstiffness = -1.0\ndamping = 1.0\n", "actuation.stiffness"),
            ("[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\nmax_torque = 0.0\n", "actuation.max_torque"),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\njoint_max_torque = { elbow = 3.0 }\n",
                "actuation.joint_max_torque",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\n[actuation.reference]\ntimes = [0.0, 1.0]\ncoordinates = { root_qw = [1.0, 1.0] }\n",
                "actuation.reference",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\n[actuation.reference]\ntimes = [0.0, 1.0]\ncoordinates = { knee = [1.0, 1.0] }\n",
                "actuation.reference.coordinates",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\n[forces]\nhold_pose = { stiffness = 1.0, damping = 1.0 }\n",
                "actuation",
            ),
            (
                "[environment]\n[[environment.ball]]\nmass = -1.0\nradius = 0.1\nposition = [0.0, 0.0, 0.1]\n",
                "environment.ball[0].mass",
            ),
            (
                "[environment]\n[[environment.ball]]\nmass = 0.4\nradius = 0.1\nposition = [0.0, 0.0, 0.1]\nrestitution = 1.5\n",
                "environment.ball[0].restitution",
            ),
            (
                "[environment]\n[[environment.ball]]\nmass = 0.4\nradius = 0.1\nposition = [0.0, 0.0, 0.1]\nimpact_speed = 3.0\n",
                "environment.ball[0].impact_speed",
            ),
            ("[environment]\nfeet = \"middle\"\n", "environment.feet"),
            (
                "[[check]]\nname = \"x\"\ncolumn = \"com_z\"\nstatistic = \"max\"\nduring = \"night\"\nmax = 1.0\n",
                "check[0].during",
            ),
            (
                "[[check]]\nname = \"x\"\ncolumn = \"flight_phases\"\nstatistic = \"value\"\nduring = \"flight\"\nmax = 1.0\n",
                "check[0].during",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\n[actuation.reference]\ntimes = [0.0, 1.0]\ncoordinates = { root_x = [0.0, 1.0] }\n",
                "actuation.reference.coordinates",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\njoint_max_torque = { root = 3.0 }\n",
                "actuation.joint_max_torque",
            ),
            (
                "[initial]\nrandom_seed = 3\n[environment]\n[[environment.ball]]\nmass = 0.4\nradius = 0.1\nposition = [0.0, 0.0, 0.1]\n",
                "initial.random_seed",
            ),
        ];
        for (tail, key) in extra {
            let text = format!("{h}{tail}");
            let spec = parse(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
            match Scenario::from_spec(&spec, Path::new(".")) {
                Err(ResolveError::Spec(e)) => {
                    assert_eq!(e.key, key, "{text}: {e}");
                    assert!(line_of(&text, &e.key) > 0 || key == "actuation.frequency", "{text}: no line for {key}");
                }
                other => panic!("{text}: {other:?}"),
            }
        }
        for (text, key) in cases {
            let spec = parse(text).unwrap();
            match Scenario::from_spec(&spec, Path::new(".")) {
                Err(ResolveError::Spec(e)) => assert_eq!(e.key, key, "{text}: {e}"),
                other => panic!("{text}: {other:?}"),
            }
        }
    }

    #[test]
    fn balls_start_where_the_file_puts_them_with_one_ground_contact() {
        let text = "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[initial]\nq = QS\n[environment]\nsegments = true\n[[environment.ball]]\nmass = 0.4\nradius = 0.1\nposition = [1.0, 2.0, 0.5]\nvelocity = [3.0, 0.0, 0.0]\n";
        // from the pose (no q): the file's position
        let from_pose = text.replace("[initial]\nq = QS\n", "");
        let s = Scenario::from_spec(&parse(&from_pose).unwrap(), Path::new(".")).unwrap();
        let b = s.model.body_index("ball").unwrap();
        let (iq, iv) = (s.model.idx_q(b), s.model.idx_v(b));
        assert_eq!(&s.q0[iq..iq + 7], &[1.0, 2.0, 0.5, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(&s.v0[iv + 3..iv + 6], &[3.0, 0.0, 0.0]);
        let env = s.forces.contacts.as_ref().unwrap().environment();
        let on_ground: Vec<&str> = env.contacts.iter().filter(|c| c.body == b).map(|c| c.name.as_str()).collect();
        assert_eq!(on_ground, ["ball"], "one ground contact for the ball, not a segment's too");
    }

    #[test]
    fn unknown_keys_are_errors_with_their_line() {
        let e = parse("[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[simulation]\nduraton = 1\n")
            .unwrap_err();
        assert_eq!(e.line, 4, "{e}");
        assert!(e.message.contains("duraton"), "{e}");
    }
}
