//! The human body: R. L. Huston's 17 segments (paper 001), scaled to a
//! person's height and mass with de Leva's (1996) segment parameters,
//! connected as the seed notes reconcile the paper (55 dofs), with Tables
//! 2–3's joint limits, contact points, motion-capture markers, the five
//! chains of paper 000, segment ellipsoids, and a standing pose.
//!
//! ```
//! use humdyn::human::{human, HumanOptions, Sex};
//! let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
//! assert_eq!(model.nv(), 55);
//! assert_eq!(model.chains().len(), 5);
//! ```
//!
//! - `deleva`: the anthropometric tables, as data with their citation;
//! - `limits`: the joint limits of Tables 2–3 and the elbow;
//! - `body`: the segments, joints, springs, sites, shapes and pose;
//! - `lengths`: the subject's own segment lengths ([`SegmentLengths`], set
//!   in [`HumanOptions::lengths`]);
//! - [`scaling`]: those lengths taken from an OpenSim model or a marker
//!   trial.
//!
//! ```
//! use humdyn::human::{human, standing_stature, HumanOptions, SegmentLengths, Sex};
//! let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
//! o.lengths = SegmentLengths { thigh: Some(0.454), shank: Some(0.425), ..Default::default() };
//! let model = human(&o).unwrap();
//! let knee = model.joint_placements()[model.body_index("calf_r").unwrap()].trans;
//! assert!((knee.norm() - 0.454).abs() < 1e-12);
//! // the trunk and head keep their lengths: the legs, 12.7 mm shorter than
//! // de Leva's for 1.80 m, lower the vertex as much
//! assert!((standing_stature(&o).unwrap() - 1.7873).abs() < 1e-4);
//! ```

mod body;
pub mod deleva;
mod lengths;
pub mod limits;
pub mod scaling;

pub use body::{HUMAN_BODIES, human, standing_stature, table_lengths};
pub use lengths::SegmentLengths;

/// The person's sex, which selects de Leva's male or female table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(try_from = "String")]
pub enum Sex {
    /// de Leva's male parameters.
    Male,
    /// de Leva's female parameters.
    Female,
}

crate::error::named_choices!(Sex, "male or female", {
    Male => "male" | "m",
    Female => "female" | "f",
});

/// How the segments' inertias are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InertiaModel {
    /// de Leva's masses, mass-centre positions and radii of gyration
    /// (`I = m r²` about each principal axis).
    DeLeva,
    /// Uniform-density ellipsoids ("oval shapes", paper 001): de Leva's
    /// masses, each spread uniformly over the segment's ellipsoid (half the
    /// segment length along its axis, widths as the segment shapes).
    Ellipsoids,
}

/// How the three-degree-of-freedom joints are parameterised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThreeDof {
    /// Spherical joints with unit quaternions (no singularity).
    Quaternion,
    /// Euler X–Y–Z joints: flexion, ab/adduction, axial rotation — the
    /// anatomical angles of Tables 2–3, as coordinates.
    Euler,
}

/// Options of the human body builder; variants are options, not copies.
#[derive(Clone, Debug, PartialEq)]
pub struct HumanOptions {
    /// Stature, m.
    pub height: f64,
    /// Body mass, kg.
    pub mass: f64,
    /// Selects de Leva's table.
    pub sex: Sex,
    /// de Leva's parameters or uniform ellipsoids.
    pub inertia: InertiaModel,
    /// Lock the three six-dof spring joints of the spine and neck (they
    /// become rigid: 37 dofs instead of 55).
    pub rigid_spine: bool,
    /// Revolute (flexion only) elbows instead of spherical ones.
    pub revolute_elbows: bool,
    /// Quaternion or Euler-angle three-dof joints.
    pub three_dof: ThreeDof,
    /// Factor on the soft-tissue stiffnesses of the spine and neck (1: the
    /// defaults of [`human`]); the damping follows as its square root, so
    /// the damping ratio stays. Large factors make the equations stiff.
    pub tissue_stiffness: f64,
    /// The subject's own segment lengths, where known (m); each `None`
    /// keeps the table value ([`table_lengths`]). The default, all `None`,
    /// is the model scaled by height alone.
    pub lengths: SegmentLengths,
}

impl HumanOptions {
    /// The default body (de Leva inertias, spring spine, spherical
    /// elbows, quaternion joints) of a given height (m), mass (kg) and sex.
    pub fn new(height: f64, mass: f64, sex: Sex) -> Self {
        Self {
            height,
            mass,
            sex,
            inertia: InertiaModel::DeLeva,
            rigid_spine: false,
            revolute_elbows: false,
            three_dof: ThreeDof::Quaternion,
            tissue_stiffness: 1.0,
            lengths: SegmentLengths::default(),
        }
    }

    /// Applies a variant.
    pub fn apply(&mut self, variant: Variant) {
        match variant {
            Variant::RigidSpine => self.rigid_spine = true,
            Variant::RevoluteElbows => self.revolute_elbows = true,
            Variant::Euler => self.three_dof = ThreeDof::Euler,
            Variant::Ellipsoids => self.inertia = InertiaModel::Ellipsoids,
        }
    }
}

/// A variant of the human body, by name in files and on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(try_from = "String")]
pub enum Variant {
    /// `rigid-spine`: the spine and neck's six-dof spring joints locked.
    RigidSpine,
    /// `revolute-elbows`: flexion-only elbows.
    RevoluteElbows,
    /// `euler`: three-dof joints as X–Y–Z Euler angles.
    Euler,
    /// `ellipsoids`: uniform-ellipsoid inertias.
    Ellipsoids,
}

crate::error::named_choices!(Variant, "rigid-spine, revolute-elbows, euler or ellipsoids", {
    RigidSpine => "rigid-spine",
    RevoluteElbows => "revolute-elbows",
    Euler => "euler",
    Ellipsoids => "ellipsoids",
});

/// Why a human model could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HumanError {
    /// The height is not a plausible human stature.
    #[error("height must be between 0.5 and 2.6 m, got {0} m")]
    Height(f64),
    /// The mass is not a plausible human body mass.
    #[error("mass must be between 5 and 400 kg, got {0} kg")]
    Mass(f64),
    /// The soft-tissue stiffness factor is not a positive number.
    #[error("the soft-tissue stiffness factor must be a positive number, got {0}")]
    TissueStiffness(f64),
    /// A segment length of [`HumanOptions::lengths`] is not a plausible
    /// length for this stature: it must lie between 0.3 and 2 times the
    /// table value ([`table_lengths`]), and `heel_behind_ankle` at most half
    /// the foot.
    #[error(
        "lengths.{field} must be between {min:.4} and {max:.4} m for a {height} m body (0.3 to 2 times the table value {table:.4} m{extra}), got {value} m"
    )]
    Length {
        /// The field of [`SegmentLengths`].
        field: &'static str,
        /// The value given, m.
        value: f64,
        /// The accepted range, m.
        min: f64,
        /// The accepted range, m.
        max: f64,
        /// The table value for this height and sex, m.
        table: f64,
        /// The stature, m.
        height: f64,
        /// A further bound, if any (`, at most half the foot`).
        extra: &'static str,
    },
    /// The model builder refused the body (a bug if it happens).
    #[error(transparent)]
    Build(#[from] crate::model::BuildError),
}
