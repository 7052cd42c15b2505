//! Measured external loads over time: each external force's force, point
//! and free-moment columns interpolated by natural cubic splines (not
//! filtered, as OpenSim's tool does; an explicit low-pass is an option),
//! turned into world wrenches on the model's bodies at any time.

use super::InverseError;
use crate::Table;
use crate::algorithms::ExternalWrench;
use crate::io::loads::{ExternalForce, ExternalLoads};
use crate::motion::{CubicEnd, CubicSpline, butterworth_zero_phase, filtfilt};
use crate::spatial::Transform;
use nalgebra::Vector3;

/// Where an OpenSim body (or `ground`) is in the model: the body index and
/// the placement of the OpenSim body frame in that body's frame.
pub type BodyLookup<'a> = dyn Fn(&str) -> Option<(usize, Transform<f64>)> + 'a;

/// One external force, splined.
#[derive(Clone, Debug)]
pub struct AppliedForce {
    /// Its name (e.g. `right`).
    pub name: String,
    /// The body it acts on (model index) and the OpenSim body frame in it.
    pub body: (usize, Transform<f64>),
    /// The body the force and torque are expressed in (`None`: ground).
    pub force_frame: Option<(usize, Transform<f64>)>,
    /// The body the point is expressed in (`None`: ground).
    pub point_frame: Option<(usize, Transform<f64>)>,
    force: [CubicSpline; 3],
    point: Option<[CubicSpline; 3]>,
    torque: Option<[CubicSpline; 3]>,
}

/// Where the loads' values come from.
#[derive(Clone, Debug)]
pub enum LoadSource {
    /// Measured data, splined.
    Splined(Vec<AppliedForce>),
    /// Values at each output frame (estimated loads): per frame, per force.
    Sampled(Vec<Vec<LoadSample>>),
}

/// The loads of a trial, ready to evaluate.
#[derive(Clone, Debug)]
pub struct Loads {
    /// The forces' names (e.g. `right`, `left`).
    pub names: Vec<String>,
    /// The body each force acts on.
    pub bodies: Vec<usize>,
    /// The values.
    pub source: LoadSource,
    /// The ground frame's placement in the model's world (identity for an
    /// OpenSim model; the Y-up to Z-up rotation for the human model).
    pub ground: Transform<f64>,
    /// A description of the interpolation (and filter) for headers.
    pub description: String,
}

/// One force's value at a time, in the model's world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadSample {
    /// Force, N.
    pub force: Vector3<f64>,
    /// Point of application, m.
    pub point: Vector3<f64>,
    /// Free moment, N·m.
    pub torque: Vector3<f64>,
}

impl Loads {
    /// Splines `table`'s columns as `loads` says. `lookup` finds the bodies;
    /// `ground` places OpenSim's ground in the model's world; `lowpass`
    /// (Hz, order 4 zero-lag) filters the columns first when given.
    pub fn new(
        loads: &ExternalLoads,
        table: &Table,
        lookup: &BodyLookup,
        ground: Transform<f64>,
        lowpass: Option<f64>,
    ) -> Result<Self, InverseError> {
        let times = table.times();
        if times.len() < 2 {
            return Err(InverseError::Loads(format!(
                "the force-plate data have {} row; at least 2 are needed to interpolate them",
                times.len()
            )));
        }
        let spline = |f: &ExternalForce, prefix: &str| -> Result<[CubicSpline; 3], InverseError> {
            let cols = f.columns(table, prefix)?;
            let mk = |k: usize| -> Result<CubicSpline, InverseError> {
                let label = &table.labels[cols[k]];
                let plate_error =
                    |source: crate::motion::MotionError| InverseError::PlateColumn { column: label.clone(), source };
                let mut y: Vec<f64> = table.rows.iter().map(|r| r[cols[k]]).collect();
                if let Some(fc) = lowpass {
                    let dt = crate::motion::min_step(&times).map_err(plate_error)?;
                    let filt = butterworth_zero_phase(4, fc, 1.0 / dt, false)
                        .map_err(|source| InverseError::LowPass { cutoff: fc, step: dt, source })?;
                    y = filtfilt(&filt, &y).map_err(plate_error)?;
                }
                CubicSpline::new(&times, &y, CubicEnd::Natural).map_err(plate_error)
            };
            Ok([mk(0)?, mk(1)?, mk(2)?])
        };
        let find = |f: &ExternalForce, body: &str, what: &str| {
            lookup(body).ok_or_else(|| {
                InverseError::Loads(format!(
                    "external force \"{}\" (line {}): its {what} \"{body}\" is not a body of the model",
                    f.name, f.line
                ))
            })
        };
        let frame =
            |f: &ExternalForce, body: &str, what: &str| -> Result<Option<(usize, Transform<f64>)>, InverseError> {
                if body == "ground" { Ok(None) } else { find(f, body, what).map(Some) }
            };
        let mut forces = vec![];
        for f in &loads.forces {
            if lookup(&f.body).is_some_and(|(b, _)| b == 0) {
                return Err(InverseError::Loads(format!(
                    "external force \"{}\" (line {}) acts on the ground: it must act on a body of the model",
                    f.name, f.line
                )));
            }
            forces.push(AppliedForce {
                name: f.name.clone(),
                body: find(f, &f.body, "body")?,
                force_frame: frame(f, &f.force_frame, "force frame")?,
                point_frame: frame(f, &f.point_frame, "point frame")?,
                force: spline(f, &f.force)?,
                point: f.point.as_deref().map(|p| spline(f, p)).transpose()?,
                torque: f.torque.as_deref().map(|p| spline(f, p)).transpose()?,
            });
        }
        let description = match lowpass {
            None => "natural cubic spline interpolation, not filtered".into(),
            Some(fc) => format!("zero-lag 4th-order Butterworth at {fc} Hz, then natural cubic spline interpolation"),
        };
        Ok(Self {
            names: forces.iter().map(|f| f.name.clone()).collect(),
            bodies: forces.iter().map(|f| f.body.0).collect(),
            source: LoadSource::Splined(forces),
            ground,
            description,
        })
    }

    /// The time span the loads' data cover, s (`None` for estimated loads).
    pub fn span(&self) -> Option<(f64, f64)> {
        match &self.source {
            LoadSource::Splined(f) => f.first().map(|f| {
                let t = f.force[0].times();
                (t[0], t[t.len() - 1])
            }),
            LoadSource::Sampled(_) => None,
        }
    }

    /// Every force at output frame `frame` (time `t`), in world
    /// coordinates, given the bodies' world placements
    /// (`placement(body)`), into `samples` and `wrenches` (cleared first).
    pub fn evaluate(
        &self,
        frame: usize,
        t: f64,
        placement: &dyn Fn(usize) -> Transform<f64>,
        samples: &mut Vec<LoadSample>,
        wrenches: &mut Vec<ExternalWrench>,
    ) {
        samples.clear();
        wrenches.clear();
        let forces = match &self.source {
            LoadSource::Splined(f) => f,
            LoadSource::Sampled(per_frame) => {
                for (s, &b) in per_frame[frame].iter().zip(&self.bodies) {
                    samples.push(*s);
                    wrenches.push(ExternalWrench::world(b, s.point, s.force, s.torque));
                }
                return;
            }
        };
        let v = |s: &[CubicSpline; 3]| Vector3::new(s[0].value(t), s[1].value(t), s[2].value(t));
        let world_of = |frame: &Option<(usize, Transform<f64>)>| match frame {
            None => self.ground,
            Some((b, x)) => placement(*b) * *x,
        };
        for f in forces {
            let xf = world_of(&f.force_frame);
            let force = xf.rot * v(&f.force);
            let torque = f.torque.as_ref().map_or(Vector3::zeros(), |s| xf.rot * v(s));
            let point = match &f.point {
                Some(p) => world_of(&f.point_frame).act_point(&v(p)),
                None => (placement(f.body.0) * f.body.1).trans,
            };
            samples.push(LoadSample { force, point, torque });
            wrenches.push(ExternalWrench::world(f.body.0, point, force, torque));
        }
    }
}
