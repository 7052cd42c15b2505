//! Scenario files: one TOML file says what to simulate — the body, its
//! initial state, the forces, the formulation and integrator, the duration
//! and output rate, and what to write. `humdyn run SCENARIO -o OUTDIR`
//! runs one; `humdyn simulate` builds the same [`ScenarioSpec`] from its
//! flags. This is the assembler: it uses every layer below it. Every section but `[body]` may be left out; unknown keys are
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
//! contact = { stiffness = 2.4e5, exponent = 1.5, dissipation = 3.0, friction = 0.8 }   # see contact::CompliantLaw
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
//! compare = "walk.toml"    # a forward run: a prescribed motion's scenario to overlay (relative to this file)
//!
//! [motion]                  # a prescribed motion: the run is then its inverse dynamics
//! gait = { speed = 1.2, cadence = 110.0 }   # the gait pattern (any two of speed, cadence, step_length)
//! # or one cycle of key frames of the model's coordinates (Model::q_names):
//! # keyframes = { period = 1.2, times = [0.0, 0.3, 0.6, 0.9], degrees = true,
//! #               coordinates = { hip_r_1x = [...], knee_r = [...] } }
//! # (besides the model's coordinates: pelvis_tilt, pelvis_obliquity, pelvis_rotation)
//! pelvis_tilt = 10.0        # degrees, anterior
//! cycles = 1
//! right_support = [0.0, 0.5]   # the part of each cycle the right leg supports
//! double_support = 0.15     # both feet down after each change of support, fraction of the cycle
//! balance = true            # the root's path moved so that the ground can carry the motion (residual reduction)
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
//! coordinates = { knee_r = [0.0, 60.0, 0.0] }   # joint angles; root_x|y|z and pelvis_tilt|obliquity|rotation with residuals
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
//! its supporting foot rolling and both legs closed on the ground in double
//! support (`motion::planted`); `[simulation] rate`
//! sets its frames per second and `duration` is the motion's (cycles ×
//! period). `humdyn run` writes `timeseries.csv`/`.sto` and `summary.json`
//! with the key figures and each check's value and verdict.
//!
//! - `spec`: the file as written, with its defaults and closed choices;
//! - `file`: reading it, and the lines of keys, from the parser's spans;
//! - `resolve`: the spec resolved stage by stage into a [`Scenario`];
//! - `environment`: the bodies, surfaces and contacts of `[environment]`;
//! - `checks`: the stated outcome's checks and their statistics;
//! - `error`: what cannot be resolved, by dotted key.

mod checks;
mod environment;
mod error;
mod file;
mod resolve;
mod spec;

pub use error::{ResolveError, SpecError};
pub use file::parse;
pub use resolve::Scenario;
pub use spec::{
    ActuationLaw, ActuationSpec, BallSpec, BodySpec, CheckSpec, During, EnvironmentSpec, FeetSpec, ForcesSpec,
    GaitSpec, GripSpec, HandholdSpec, HoldPoseSpec, HumanSpec, InitialSpec, KeyFramesSpec, MotionSpec, OutputSpec,
    ReferenceSpec, ResidualsSpec, ScenarioSpec, Side, Statistic, TrampolineSpec,
};
