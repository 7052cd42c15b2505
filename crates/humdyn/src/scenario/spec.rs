//! The scenario file as written: every section and key, its defaults,
//! and the closed choices it names (read by serde: an unknown key or name
//! is an error at its line and column).

use crate::algorithms::LimitLaw;
use crate::contact::{CompliantLaw, Environment, RigidLaw};
use crate::error::named_choices;
use crate::human::{SegmentLengths, Sex, Variant};
use crate::sim::Settings;
use serde::Deserialize;
use std::collections::BTreeMap;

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
    pub simulation: Settings,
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
    /// Whether the root's path is balanced over the feet (residual
    /// reduction, [`crate::motion`]'s balance; default true).
    #[serde(default = "default_balance")]
    pub balance: bool,
}

fn default_balance() -> bool {
    true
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
    /// The control law.
    pub law: ActuationLaw,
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
    /// The statistic of the column (or `value` for a key figure).
    pub statistic: Statistic,
    /// Only the samples in flight or in contact.
    pub during: Option<During>,
    /// Lower bound, if any.
    pub min: Option<f64>,
    /// Upper bound, if any.
    pub max: Option<f64>,
}

/// A check's statistic of its column.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(try_from = "String")]
pub enum Statistic {
    /// The least value.
    Min,
    /// The greatest value.
    Max,
    /// The mean.
    Mean,
    /// Max − min.
    Range,
    /// The last value.
    Final,
    /// The major lows: local minima deeper than half the column's range on
    /// both sides, per cycle of the motion (a whole number of cycles wraps
    /// around; a run that is not cyclic counts them over the whole run).
    MinimaPerCycle,
    /// A key figure's value (`summary.json`'s `figures`), not a column's.
    Value,
}

named_choices!(Statistic, "min, max, mean, range, final, minima_per_cycle or value", {
    Min => "min",
    Max => "max",
    Mean => "mean",
    Range => "range",
    Final => "final",
    MinimaPerCycle => "minima_per_cycle",
    Value => "value",
});

/// Which samples a check reads.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(try_from = "String")]
pub enum During {
    /// In flight: every foot contact open.
    Flight,
    /// In contact: some foot contact closed.
    Contact,
}

named_choices!(During, "flight or contact", {
    Flight => "flight",
    Contact => "contact",
});

/// `[actuation] law`: the tracking controller's law.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(try_from = "String")]
pub enum ActuationLaw {
    /// `pd`: proportional-derivative, with `stiffness` and `damping`.
    Pd,
    /// `computed-torque`: floating-base computed torque, with `frequency`
    /// and `damping_ratio`.
    ComputedTorque,
}

named_choices!(ActuationLaw, "pd or computed-torque", {
    Pd => "pd",
    ComputedTorque => "computed-torque",
});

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
    pub sex: Sex,
    /// `rigid-spine`, `revolute-elbows`, `euler`, `ellipsoids`.
    #[serde(default)]
    pub variants: Vec<Variant>,
    /// Factor on the soft-tissue stiffness.
    pub tissue_stiffness: Option<f64>,
    /// The subject's own segment lengths, m (`thigh`, `shank`, `foot`,
    /// `ankle_height`, `hip_separation`, `heel_behind_ankle`, `trunk`,
    /// `upper_arm`, `forearm`); each one given replaces the table value.
    #[serde(default)]
    pub lengths: SegmentLengths,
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
    /// Coordinates set by name ([`Model::q_names`](crate::model::Model::q_names)) on top of the pose.
    #[serde(default)]
    pub coordinates: BTreeMap<String, f64>,
    /// Velocities set by name ([`Model::v_names`](crate::model::Model::v_names): `knee_r`, `root_wx`,
    /// `root_vz`, ...; body-frame components for free and ball joints) on
    /// top of `v`.
    #[serde(default)]
    pub velocities: BTreeMap<String, f64>,
    /// Draw a pose within the joint limits and velocities of about 1 rad/s
    /// ([`Model::random_initial_state`](crate::model::Model::random_initial_state)).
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
    /// ([`Actuation::hold_pose`](crate::sim::Actuation::hold_pose)); not with `torques`.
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
    One(Side),
}

/// `left` or `right`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(try_from = "String")]
pub enum Side {
    /// The left foot.
    Left,
    /// The right foot.
    Right,
}

named_choices!(Side, "left or right", {
    Left => "left",
    Right => "right",
});

/// `[[environment.handhold]] grip`: how the hand holds its bar.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(try_from = "String")]
pub enum GripSpec {
    /// A ball joint at the grip point.
    Spherical,
    /// A hinge about the bar's axis.
    Revolute,
}

named_choices!(GripSpec, "spherical or revolute", {
    Spherical => "spherical",
    Revolute => "revolute",
});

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

/// `[[environment.handhold]]`: a site of the model held where it is at the
/// start.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HandholdSpec {
    /// The holding site (`palm_r` ...).
    pub site: String,
    /// `spherical` (default) or `revolute`.
    #[serde(default)]
    pub grip: Option<GripSpec>,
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

/// `[output]`: file names inside the output folder.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// The samples (CSV, [`crate::sim::Recording`]'s columns).
    pub trajectory: String,
    /// The run's statistics (JSON).
    pub stats: String,
    /// A scenario of a prescribed motion (a path relative to this file)
    /// whose results a forward run is compared with: overlaid in the
    /// `comparison` figure, their differences in `summary.json`.
    pub compare: Option<String>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec { trajectory: "timeseries.csv".into(), stats: "stats.json".into(), compare: None }
    }
}
