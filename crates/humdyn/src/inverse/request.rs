//! One orchestration of a recorded trial's inverse dynamics, for every
//! front end: a [`TrialRequest`] names the files and options (every option
//! of `humdyn inverse`), [`TrialRequest::run`] reads them through `io`,
//! builds or scales the body, retargets a BVH motion, and returns a
//! [`Trial`]: the [`Solution`] and what to report about it.

use super::compare::{Comparison, NoCommonColumn, compare};
use super::error::InverseError;
use super::human::{HumanMapError, human_motion_table};
use super::signal::Filter;
use super::solve::Solution;
use super::trial::{Ground, HumanFit, Plates, human_trial, osim_trial};
use crate::Table;
use crate::human::scaling::{ScalingError, lengths_from_markers, lengths_from_osim};
use crate::human::{HumanError, HumanOptions, Sex, ThreeDof, human};
use crate::io::bvh::{BvhError, BvhUnits};
use crate::io::loads::{ExternalLoads, default_two_plates};
use crate::io::trc::TrcError;
use crate::io::{ImportError, Note, bvh, loads, model_file, osim, sto, trc};
use crate::model::Model;
use crate::motion::retarget::{RetargetError, RetargetOptions, retarget};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// Whose body the trial is computed on.
#[derive(Clone, Debug, PartialEq)]
pub enum Subject {
    /// A model file: an OpenSim model (`.osim`, whose coordinates are the
    /// motion's) or a humdyn human model (`.toml`).
    Model(PathBuf),
    /// The generic human (Euler-angle joints, rigid spine) of a stature
    /// (m) and mass (kg), scaled to a subject's segment lengths when
    /// `scale_to` names the subject's OpenSim model (`.osim`) or a static
    /// marker trial (`.trc`).
    Human {
        /// Stature, m.
        height: f64,
        /// Body mass, kg.
        mass: f64,
        /// de Leva's table.
        sex: Sex,
        /// The subject's model or marker trial to take segment lengths from.
        scale_to: Option<PathBuf>,
    },
}

/// A recorded trial and how to compute its inverse dynamics.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialRequest {
    /// The motion: OpenSim coordinates (`.mot`/`.sto`, degrees or radians
    /// as its header says), or a BVH file retargeted onto the human body.
    pub motion: PathBuf,
    /// Force plates in OpenSim's `.mot` layout.
    pub grf: Option<PathBuf>,
    /// The ExternalLoads `.xml` saying which plate columns act on which
    /// body (default: the `.xml` beside the plates with the same name,
    /// else two plates on `calcn_r` and `calcn_l`, in ground).
    pub loads: Option<PathBuf>,
    /// The body.
    pub subject: Subject,
    /// The coordinates' signal path.
    pub filter: Filter,
    /// Low-pass the force plates too, Hz (OpenSim does not).
    pub grf_cutoff: Option<f64>,
    /// Another tool's generalized forces to compare with (e.g. OpenSim's
    /// inverse-dynamics `.sto`).
    pub compare: Option<PathBuf>,
}

/// Where the ground reactions came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GroundKind {
    /// Force plates.
    Measured,
    /// Estimated from the motion (the human body without plates).
    Estimated,
    /// None: the root residual carries the whole ground reaction.
    None,
}

/// A trial's inverse dynamics and what to report about it.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// The results.
    pub solution: Solution,
    /// The body, in words (`OpenSim model subject01.osim`, `humdyn human,
    /// 1.8 m, 72.6 kg, male (de Leva)` ...).
    pub model: String,
    /// Its mass, kg.
    pub mass: f64,
    /// Where the ground reactions came from.
    pub ground: GroundKind,
    /// What was assumed, converted or ignored on the way, in order.
    pub notes: Vec<String>,
    /// What the OpenSim importer ignored or converted in the model file.
    pub import_notes: Vec<Note>,
    /// The comparison with [`TrialRequest::compare`]'s file.
    pub comparison: Option<Comparison>,
}

/// A request that cannot be run as given; [`RequestError::field`] names
/// the request's field at fault, for the front ends to name their option.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RequestError {
    /// Force plates with a BVH motion.
    #[error(
        "force plates with a BVH motion: the plates' lab frame is not the BVH's; give the motion as OpenSim coordinates (.mot) to use force plates"
    )]
    PlatesWithBvh,
    /// A BVH motion without the human body.
    #[error("a BVH motion is retargeted onto the human body: give a height and mass (or a human model file)")]
    BvhNeedsHuman,
    /// A `scale_to` file that is neither `.osim` nor `.trc`.
    #[error("{0}: expected an OpenSim model (.osim) or a marker trial (.trc)")]
    ScaleToKind(PathBuf),
    /// A subject model whose hips cannot be placed.
    #[error("{0}: no femur_r/femur_l joints on the pelvis to place the hips")]
    NoHips(PathBuf),
    /// A model file that is not a humdyn human model.
    #[error("{0}: not a humdyn human model (no standing pose with a free root)")]
    NotHuman(PathBuf),
}

impl RequestError {
    /// The [`TrialRequest`] field at fault (`grf`, `motion`, `scale_to`,
    /// `model`).
    pub fn field(&self) -> &'static str {
        match self {
            RequestError::PlatesWithBvh => "grf",
            RequestError::BvhNeedsHuman => "motion",
            RequestError::ScaleToKind(_) | RequestError::NoHips(_) => "scale_to",
            RequestError::NotHuman(_) => "model",
        }
    }
}

/// Why a trial could not be computed: each error keeps its cause.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrialError {
    /// The request does not hold together.
    #[error(transparent)]
    Request(#[from] RequestError),
    /// A file cannot be read or parsed.
    #[error(transparent)]
    File(#[from] ImportError),
    /// The BVH file cannot be read.
    #[error(transparent)]
    Bvh(#[from] BvhError),
    /// The TRC file cannot be read.
    #[error(transparent)]
    Trc(#[from] TrcError),
    /// The human body cannot be built.
    #[error(transparent)]
    Human(#[from] HumanError),
    /// No segment lengths could be taken from the `scale_to` file.
    #[error("segment lengths from {file}")]
    Scaling {
        /// The file.
        file: PathBuf,
        /// Why.
        #[source]
        source: ScalingError,
    },
    /// The BVH motion cannot be retargeted.
    #[error("retargeting {file} onto the human body")]
    Retarget {
        /// The BVH file.
        file: PathBuf,
        /// Why.
        #[source]
        source: RetargetError,
    },
    /// The retargeted motion cannot be tabulated for the human body.
    #[error("the retargeted motion")]
    Replay(#[from] HumanMapError),
    /// Inverse dynamics refused the trial.
    #[error("inverse dynamics of {motion}")]
    Inverse {
        /// The motion file.
        motion: PathBuf,
        /// Why.
        #[source]
        source: InverseError,
    },
    /// The comparison file has none of the results' columns.
    #[error("{file}")]
    Compare {
        /// The comparison file.
        file: PathBuf,
        /// Why.
        #[source]
        source: NoCommonColumn,
    },
}

/// The body a trial runs on, before the motion is read.
enum Body {
    /// An OpenSim model file (imported after the motion).
    Osim(PathBuf),
    /// The human body, how it is fitted to OpenSim's coordinates, and its
    /// description.
    Human(Box<Model>, HumanFit, String),
}

/// The force plates of a request: their data and external loads.
type PlateData = (Table, ExternalLoads);

impl TrialRequest {
    /// Reads the request's files and computes the trial; `progress` is
    /// called after each frame with (frames done, total).
    pub fn run(&self, progress: Option<&dyn Fn(usize, usize)>) -> Result<Trial, TrialError> {
        let bvh = self.motion.extension().is_some_and(|e| e.eq_ignore_ascii_case("bvh"));
        let mut notes = vec![];
        let plate_data = self.plates(bvh, &mut notes)?;
        let plates = plate_data.as_ref().map(|(table, loads)| Plates { table, loads, lowpass: self.grf_cutoff });
        let mut header = vec![format!("humdyn_motion={}", self.motion.display())];
        if let Some(g) = &self.grf {
            header.push(format!("humdyn_grf={}", g.display()));
        }
        let body = self.body(&mut notes, &mut header)?;
        let motion = match (&body, bvh) {
            (Body::Human(model, _, _), true) => self.retargeted(model, &mut notes)?,
            (Body::Osim(_), true) => return Err(RequestError::BvhNeedsHuman.into()),
            (_, false) => sto::parse_file(&self.motion)?,
        };
        let inverse = |source| TrialError::Inverse { motion: self.motion.clone(), source };
        let (solution, model, mass, ground, import_notes) = match body {
            Body::Osim(path) => {
                let imp = osim::parse_file(&path)?;
                header.push(format!("humdyn_model={}", path.display()));
                let (sol, trial_notes) =
                    osim_trial(&imp, &motion, plates.as_ref(), self.filter, header, progress).map_err(inverse)?;
                notes.extend(trial_notes);
                let ground = if plates.is_some() { GroundKind::Measured } else { GroundKind::None };
                (sol, format!("OpenSim model {}", path.display()), imp.model.total_mass(), ground, imp.notes)
            }
            Body::Human(model, fit, desc) => {
                // a BVH table places the root itself (no hip offset, no angle offsets)
                let fit = if bvh { HumanFit { hip_offset: Vector3::zeros(), angle_offsets: vec![] } } else { fit };
                let reactions = match &plates {
                    Some(p) => Ground::Plates(p),
                    None => Ground::Estimated(None),
                };
                let (sol, ignored) =
                    human_trial(&model, &fit, &motion, reactions, self.filter, header, progress).map_err(inverse)?;
                if !ignored.is_empty() {
                    notes
                        .push(format!("motion columns the human model does not have, ignored: {}", ignored.join(", ")));
                }
                let ground = if plates.is_some() {
                    GroundKind::Measured
                } else {
                    notes.push(
                        "no force plates: ground reactions estimated from the motion (see docs/inverse.md)".into(),
                    );
                    GroundKind::Estimated
                };
                (sol, desc, model.total_mass(), ground, vec![])
            }
        };
        let comparison = match &self.compare {
            Some(file) => Some(
                compare(&solution.generalized, &sto::parse_file(file)?)
                    .map_err(|source| TrialError::Compare { file: file.clone(), source })?,
            ),
            None => None,
        };
        Ok(Trial { solution, model, mass, ground, notes, import_notes, comparison })
    }

    /// The force plates' data and what acts where: [`Self::loads`], else
    /// the `.xml` beside the plates with the same name, else two plates.
    fn plates(&self, bvh: bool, notes: &mut Vec<String>) -> Result<Option<PlateData>, TrialError> {
        let Some(grf) = &self.grf else { return Ok(None) };
        if bvh {
            return Err(RequestError::PlatesWithBvh.into());
        }
        let table = sto::parse_file(grf)?;
        let xml = self.loads.clone().or_else(|| Some(grf.with_extension("xml")).filter(|p| p.exists()));
        let external = match xml {
            Some(x) => {
                notes.push(format!("external loads from {}", x.display()));
                loads::parse_file(&x)?
            }
            None => {
                notes.push(
                    "no ExternalLoads .xml: plate columns without prefix act on calcn_r, `1_` columns on calcn_l, all in ground"
                        .into(),
                );
                default_two_plates("calcn_r", "calcn_l")
            }
        };
        Ok(Some((table, external)))
    }

    /// The body: an OpenSim model (read later), a humdyn human model file
    /// with its stature from its hips, or the generic human, scaled.
    fn body(&self, notes: &mut Vec<String>, header: &mut Vec<String>) -> Result<Body, TrialError> {
        match &self.subject {
            Subject::Model(m) if m.extension().is_some_and(|e| e.eq_ignore_ascii_case("osim")) => {
                Ok(Body::Osim(m.clone()))
            }
            Subject::Model(m) => {
                let model = model_file::model_from_file(m)?;
                header.push(format!("humdyn_model={}", m.display()));
                // its stature, from the standing height of its hips against the 1.80 m body's
                let hips = |m: &Model| m.pose("standing").map_or(f64::NAN, |q| q[2]);
                let reference = human(&HumanOptions::new(1.80, 70.0, Sex::Male))?;
                let height = 1.80 * hips(&model) / hips(&reference);
                if !height.is_finite() {
                    return Err(RequestError::NotHuman(m.clone()).into());
                }
                Ok(Body::Human(Box::new(model), HumanFit::generic(height), format!("human model {}", m.display())))
            }
            &Subject::Human { height, mass, sex, ref scale_to } => {
                let (model, fit, desc) = scaled_human(height, mass, sex, scale_to.as_deref(), notes, header)?;
                header.push(format!("humdyn_model={desc}"));
                Ok(Body::Human(Box::new(model), fit, desc))
            }
        }
    }

    /// The BVH motion retargeted onto the human `model`, as a table of its
    /// coordinates.
    fn retargeted(&self, model: &Model, notes: &mut Vec<String>) -> Result<Table, TrialError> {
        let b = bvh::read_file(&self.motion, BvhUnits::Auto)?;
        let r = retarget(&b.motion, model, &RetargetOptions::default())
            .map_err(|source| TrialError::Retarget { file: self.motion.clone(), source })?;
        notes.push(format!(
            "BVH retargeted ({} frames, positions scaled by {:.4}): {}",
            r.times.len(),
            r.scale,
            r.used.iter().map(|m| format!("{} → {}", m.bvh, m.model)).collect::<Vec<_>>().join(", ")
        ));
        if !r.ignored.is_empty() {
            notes.push(format!("BVH joints not used: {}", r.ignored.join(", ")));
        }
        Ok(human_motion_table(model, &r.times, &r.q)?)
    }
}

/// The generic human for inverse dynamics (Euler-angle joints, rigid
/// spine), scaled to a subject when `scale_to` names an `.osim` model or
/// a `.trc` trial; with how it is fitted to OpenSim's coordinates and its
/// description.
fn scaled_human(
    height: f64,
    mass: f64,
    sex: Sex,
    scale_to: Option<&Path>,
    notes: &mut Vec<String>,
    header: &mut Vec<String>,
) -> Result<(Model, HumanFit, String), TrialError> {
    let mut o = HumanOptions::new(height, mass, sex);
    o.three_dof = ThreeDof::Euler;
    o.rigid_spine = true;
    let mut fit = HumanFit::generic(height);
    let mut desc = format!("humdyn human, {height} m, {mass} kg, {sex} (de Leva)");
    if let Some(s) = scale_to {
        let ext = s.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        let lengths = match ext.as_str() {
            "osim" => {
                let imp = osim::parse_file(s)?;
                fit = HumanFit::subject(&imp).ok_or_else(|| RequestError::NoHips(s.to_path_buf()))?;
                lengths_from_osim(&imp.model)
            }
            "trc" => lengths_from_markers(&trc::read_file(s)?.markers),
            _ => return Err(RequestError::ScaleToKind(s.to_path_buf()).into()),
        };
        let (lengths, scale_notes) = lengths.map_err(|source| TrialError::Scaling { file: s.to_path_buf(), source })?;
        o.lengths = lengths;
        notes.extend(scale_notes);
        desc.push_str(&format!(", segment lengths of {}", s.display()));
        header.push(format!("humdyn_scale_to={}", s.display()));
    }
    Ok((human(&o)?, fit, desc))
}
