//! Ground reactions estimated from the motion when no force plates were
//! recorded (labelled "estimated" in every output).
//!
//! 1. The total ground wrench is what the motion needs from outside: the
//!    root residual of inverse dynamics without external loads
//!    (`F = Σ m_i (c̈_i − g)`, and its moment), at every frame.
//! 2. Each foot touches the ground through its sole points. A point's
//!    *strength* `s ∈ (0, 1]` says how much it may carry: full while it is
//!    slow relative to the ground (`speed_full`) and near it
//!    (`height_full`), none once it is fast (`speed_none`) or high
//!    (`height_none`), a smooth step between — the contact elements of
//!    Fluit et al. (J Biomech 47, 2014) and Skals et al. (Multibody Syst Dyn
//!    39, 2017), whose strengths depend on the point's height and velocity,
//!    with smooth ramps so that every quantity stays continuous.
//! 3. At every frame one convex problem shares the wrench: a normal force
//!    `n_k ≥ 0` at each sole point, a horizontal force `h_f` and a free
//!    moment `τ_f` per foot, such that the forces and moments add up to the
//!    total (a slack `σ`, heavily penalised, takes what the feet cannot:
//!    the root residual), each foot's horizontal force stays in its
//!    friction cone `|h_f| ≤ μ Σ n`, and
//!    `Σ (n_k / s_k)² + c_h Σ |h_f|² / S_f² + c_τ Σ τ_f² + c_v Σ |h_f − N_f d_f|² + c_e Σ τ_j² + c_σ |σ|²`
//!    is least (`S_f` the foot's strength, `N_f` its normal force). The
//!    term in `d_f` asks each foot's force to point at a virtual pivot
//!    point `pivot_height` above the centre of mass, as the ground
//!    reactions of walking do (Maus et al., Nat Commun 1, 2010; Gruben &
//!    Boehm, J R Soc Interface 9, 2012): it is what tells the trailing
//!    foot's push from the leading foot's braking in double support. The
//!    term in `τ_j`, the torques of the legs' joints that these loads
//!    leave (`τ_j = τ₀_j − J_fᵀ w_f`, linear in the unknowns), is the
//!    least-effort criterion by which Fluit et al. and Skals et al. share
//!    the load, with joint torques in place of their muscle activations.
//!    The problem is strictly convex, so its solution is unique and moves
//!    continuously with the motion; Clarabel solves it.
//! 4. With `smoothing`, each foot's unknowns are smoothed in time to the
//!    motion's own bandwidth (the solution has corners where a point's
//!    strength starts to change); a kernel that is never negative keeps
//!    every constraint but the balance, whose remainder is root residual.
//! 5. A foot's centre of pressure is where its normal forces balance (in
//!    its sole points' hull, on the ground), its free moment what is left
//!    of its moment about the vertical there; it is in contact while it
//!    carries more than 2 % of the body weight.
//!
//! Forces are solved in body weights and moments in body weights × m.

use super::loads::{LoadSample, LoadSource, Loads};
use super::{CoordinateMap, Differentiated, InverseError};
use crate::Data;
use crate::algorithms::{
    Reference, center_of_mass, forward_kinematics_vel, point_jacobian, rnea, root_residual_wrench,
};
use crate::model::Model;
use crate::spatial::{Force, Transform};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::Vector3;

/// A foot for the estimate: its body and sole points (frame indices).
#[derive(Clone, Debug)]
pub struct Foot {
    /// The force's name in the outputs (`right`, `left`).
    pub name: String,
    /// The body.
    pub body: usize,
    /// Frames on the sole (heel first, toe last).
    pub sole: Vec<usize>,
}

/// Settings of the estimate.
#[derive(Clone, Debug)]
pub struct EstimateSettings {
    /// The feet.
    pub feet: Vec<Foot>,
    /// Ground height along the vertical, m (`None`: the lowest sole point
    /// over the trial).
    pub ground_height: Option<f64>,
    /// A sole point's speed relative to the ground up to which it has its
    /// full strength, m/s.
    pub speed_full: f64,
    /// ... and from which it has none, m/s.
    pub speed_none: f64,
    /// A sole point's height above the ground up to which it has its full
    /// strength, m.
    pub height_full: f64,
    /// ... and from which it has none, m.
    pub height_none: f64,
    /// The friction coefficient of the feet's cones.
    pub friction: f64,
    /// The height of the point the feet's forces point at above the centre
    /// of mass, m.
    pub pivot_height: f64,
    /// The ground's velocity (a treadmill belt's), m/s; `None`: estimated
    /// as the median velocity of the lower foot's slowest sole point
    /// (zero overground).
    pub ground_velocity: Option<Vector3<f64>>,
    /// Smooth each foot's unknowns in time to this bandwidth, Hz (the
    /// motion's own cutoff: the estimate then holds no faster changes than
    /// the motion it comes from); `None`: as solved.
    pub smoothing: Option<f64>,
}

/// The weights of the problem's terms (see the module notes): horizontal
/// forces, free moments, the forces' direction, the legs' effort, the
/// slack.
const C_H: f64 = 0.1;
const C_TAU: f64 = 1.0;
const C_V: f64 = 1.0;
const C_EFFORT: f64 = 1.0;
const C_SIGMA: f64 = 1e3;

/// The least strength a point keeps (its force is then nearly zero, and
/// the problem stays well posed).
const S_MIN: f64 = 1e-2;

/// A foot carrying more than this share of the body weight is in contact.
const CONTACT_SHARE: f64 = 0.02;

impl EstimateSettings {
    /// The human model's feet (`foot_r`, `foot_l` with the `heel_s`,
    /// `met1_s`, `met5_s`, `toe_s` sole points); points at full strength
    /// below 0.1 m/s and 4 cm, none above 0.4 m/s or 8 cm; friction 0.6; the
    /// pivot 0.15 m above the centre of mass; the ground's velocity
    /// estimated; no smoothing (a trial's filter sets its own).
    pub fn human(model: &Model) -> Result<Self, InverseError> {
        let mut feet = vec![];
        for (name, s) in [("right", "r"), ("left", "l")] {
            let body = model
                .body_index(&format!("foot_{s}"))
                .ok_or_else(|| InverseError::Motion(format!("no body foot_{s} to estimate ground reactions on")))?;
            let sole: Vec<usize> = ["heel", "met1", "met5", "toe"]
                .iter()
                .map(|p| {
                    model.frame_index(&format!("{p}_{s}")).ok_or_else(|| {
                        InverseError::Motion(format!("no sole point {p}_{s} to estimate ground reactions with"))
                    })
                })
                .collect::<Result<_, _>>()?;
            feet.push(Foot { name: name.into(), body, sole });
        }
        Ok(Self {
            feet,
            ground_height: None,
            speed_full: 0.1,
            speed_none: 0.4,
            height_full: 0.04,
            height_none: 0.08,
            friction: 0.6,
            pivot_height: 0.15,
            ground_velocity: None,
            smoothing: None,
        })
    }
}

/// Per frame, per foot: whether it is in contact.
pub type Contacts = Vec<Vec<bool>>;

/// Estimates the ground reactions of a motion: loads sampled at every
/// output frame, and the contact timeline.
pub fn estimate(
    model: &Model,
    motion: &Differentiated,
    map: &dyn CoordinateMap,
    settings: &EstimateSettings,
) -> Result<(Loads, Contacts), InverseError> {
    let up = -model.gravity().normalize();
    let weight = model.total_mass() * model.gravity().norm();
    let kin = kinematics(model, motion, map, &settings.feet)?;
    let ground = settings
        .ground_height
        .unwrap_or_else(|| kin.soles.iter().flatten().flatten().map(|p| p.dot(&up)).fold(f64::INFINITY, f64::min));
    let belt = ground_velocity(&kin, &up, settings.ground_velocity);
    let plane = Ground::new(up, ground);
    let mut solved = vec![];
    let mut refs = vec![];
    for fr in 0..motion.times.len() {
        let strength = strengths(settings, &kin.soles[fr], &kin.velocities[fr], &belt, &plane);
        let pivot = kin.com[fr] + up * settings.pivot_height;
        let points: Vec<Vec<Vector3<f64>>> =
            kin.soles[fr].iter().map(|ps| ps.iter().map(|p| plane.onto(p)).collect()).collect();
        let centres = reference_points(&points, &strength);
        let frame = Frame {
            points: &points,
            centres: &centres,
            strength: &strength,
            wrench: kin.wrench[fr],
            pivot,
            legs: &kin.legs[fr],
        };
        let share = solve_share(settings, &plane, &frame, weight)
            .map_err(|status| InverseError::Estimate { t: motion.times[fr], status: format!("{status:?}") })?;
        solved.push(share);
        refs.push((points, centres));
    }
    if let Some(cutoff) = settings.smoothing {
        solved = smooth(&solved, &motion.times, cutoff);
    }
    let per_frame: Vec<Vec<LoadSample>> = solved
        .iter()
        .zip(&refs)
        .map(|(feet, (points, centres))| {
            feet.iter().enumerate().map(|(f, s)| s.load(&plane, &points[f], &centres[f], weight)).collect()
        })
        .collect();
    let contacts =
        per_frame.iter().map(|feet| feet.iter().map(|f| f.force.dot(&up) > CONTACT_SHARE * weight).collect()).collect();
    Ok((estimated_loads(settings, per_frame), contacts))
}

/// What the motion gives at every frame.
struct Kinematics {
    /// The total ground wrench it needs: the force, and the moment about
    /// the world origin.
    wrench: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// The centre of mass.
    com: Vec<Vector3<f64>>,
    /// Per foot, its sole points' velocities.
    velocities: Vec<Vec<Vec<Vector3<f64>>>>,
    /// Per foot, its sole points' positions.
    soles: Vec<Vec<Vec<Vector3<f64>>>>,
    /// Per foot, the joints between it and the root: each dof's torque
    /// without ground reactions (N·m or N) and its column of the foot's
    /// Jacobian (world axes at the origin, angular then linear).
    legs: Vec<Vec<Vec<LegDof>>>,
}

/// One leg dof: its torque without ground reactions, and its column of
/// the foot's Jacobian (world axes at the origin, angular then linear).
type LegDof = (f64, [f64; 6]);

/// The ground wrench the motion needs (the root residual of inverse
/// dynamics without external loads, its moment about the world origin),
/// the centre of mass and the feet's sole points, at every frame.
fn kinematics(
    model: &Model,
    motion: &Differentiated,
    map: &dyn CoordinateMap,
    feet: &[Foot],
) -> Result<Kinematics, InverseError> {
    let (nq, nv) = (model.nq(), model.nv());
    let mut data = model.data();
    let (mut q, mut v, mut a) = (vec![0.0; nq], vec![0.0; nv], vec![0.0; nv]);
    let ncols = motion.q.len();
    let (mut qm, mut qdm, mut qddm) = (vec![0.0; ncols], vec![0.0; ncols], vec![0.0; ncols]);
    let mut out = Kinematics { wrench: vec![], com: vec![], velocities: vec![], soles: vec![], legs: vec![] };
    let root_dofs = if model.nbodies() > 1 { model.idx_v(1) + model.nv_of(1) } else { 0 };
    for fr in 0..motion.times.len() {
        motion.frame(fr, &mut qm, &mut qdm, &mut qddm);
        map.map(&qm, &qdm, &qddm, &mut q, &mut v, &mut a);
        rnea(model, &mut data, &q, &v, &a)?;
        let w = root_residual_wrench(model, &data).unwrap_or_else(Force::zero);
        let c = data.placement(1).trans;
        out.wrench.push((w.lin, w.ang + c.cross(&w.lin)));
        let tau0: Vec<f64> = data.tau().iter().copied().collect();
        let mut legs = vec![];
        for f in feet {
            let jac = point_jacobian(model, &mut data, &q, f.body, &Vector3::zeros(), Reference::World)?;
            legs.push(
                (root_dofs..nv)
                    .filter(|&d| jac.column(d).iter().any(|x| *x != 0.0))
                    .map(|d| (tau0[d], std::array::from_fn(|r| jac[(r, d)])))
                    .collect(),
            );
        }
        out.legs.push(legs);
        out.com.push(center_of_mass(model, &mut data, &q)?);
        forward_kinematics_vel(model, &mut data, &q, &v)?;
        let (mut s, mut pts) = (vec![], vec![]);
        for f in feet {
            let (vel, p) = sole_points(model, &data, f);
            s.push(vel);
            pts.push(p);
        }
        out.velocities.push(s);
        out.soles.push(pts);
    }
    Ok(out)
}

/// Foot `f`'s sole points' velocities and positions, from the kinematics
/// in `data`.
fn sole_points(model: &Model, data: &Data, f: &Foot) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let (mut p, mut vel) = (vec![], vec![]);
    for &k in &f.sole {
        let fr_ = &model.frames()[k];
        let x: Transform<f64> = data.placement(fr_.body) * &fr_.placement;
        vel.push(data.velocity(fr_.body).linear_at(&x.trans));
        p.push(x.trans);
    }
    (vel, p)
}

/// The ground's own velocity (zero overground, the belt's on a treadmill):
/// the one `given`, else the median of the lower foot's slowest sole
/// point's velocity, made horizontal.
fn ground_velocity(kin: &Kinematics, up: &Vector3<f64>, given: Option<Vector3<f64>>) -> Vector3<f64> {
    if let Some(v) = given {
        return v;
    }
    let lowest = |ps: &[Vector3<f64>]| ps.iter().map(|p| p.dot(up)).fold(f64::INFINITY, f64::min);
    let mut lower: Vec<Vector3<f64>> = (0..kin.soles.len())
        .map(|fr| {
            let feet = &kin.soles[fr];
            let k = (0..feet.len()).min_by(|&a, &b| lowest(&feet[a]).total_cmp(&lowest(&feet[b]))).unwrap_or(0);
            let vs = &kin.velocities[fr][k];
            *vs.iter().min_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap_or(&Vector3::zeros())
        })
        .collect();
    let mut med = Vector3::zeros();
    for c in 0..3 {
        lower.sort_by(|a, b| a[c].total_cmp(&b[c]));
        med[c] = lower.get(lower.len() / 2).map_or(0.0, |v| v[c]);
    }
    med - up * med.dot(up)
}

/// The ground plane: its normal, its height along it, and two horizontal
/// directions completing a right-handed basis.
struct Ground {
    up: Vector3<f64>,
    height: f64,
    e1: Vector3<f64>,
    e2: Vector3<f64>,
}

impl Ground {
    fn new(up: Vector3<f64>, height: f64) -> Self {
        let seed = if up.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let e1 = (seed - up * seed.dot(&up)).normalize();
        let e2 = up.cross(&e1);
        Ground { up, height, e1, e2 }
    }

    /// `p` projected onto the plane.
    fn onto(&self, p: &Vector3<f64>) -> Vector3<f64> {
        p - self.up * (p.dot(&self.up) - self.height)
    }
}

/// The smooth step from 0 at `none` to 1 at `full` (either order).
fn ramp(x: f64, full: f64, none: f64) -> f64 {
    let t = ((none - x) / (none - full)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Every sole point's strength (per foot, per point): by its speed
/// relative to the ground and its height above it.
fn strengths(
    settings: &EstimateSettings,
    soles: &[Vec<Vector3<f64>>],
    velocities: &[Vec<Vector3<f64>>],
    belt: &Vector3<f64>,
    ground: &Ground,
) -> Vec<Vec<f64>> {
    soles
        .iter()
        .zip(velocities)
        .map(|(ps, vs)| {
            ps.iter()
                .zip(vs)
                .map(|(p, v)| {
                    let speed = ramp((v - belt).norm(), settings.speed_full, settings.speed_none);
                    let height = ramp(p.dot(&ground.up) - ground.height, settings.height_full, settings.height_none);
                    (speed * height).max(S_MIN)
                })
                .collect()
        })
        .collect()
}

/// One foot's part of a frame's solution: the normal force at each sole
/// point, the horizontal force (along the ground's `e1`, `e2`) acting at
/// the foot's reference point, and the free moment about the vertical, in
/// body weights (and metres).
#[derive(Clone, Debug)]
struct FootShare {
    normals: Vec<f64>,
    horizontal: [f64; 2],
    free: f64,
}

impl FootShare {
    /// The foot's load in newtons: the force, its centre of pressure
    /// (where the normal forces at the sole `points` balance, on the
    /// ground) and the vertical moment left about it; `centre` is where
    /// the horizontal force acts.
    fn load(&self, ground: &Ground, points: &[Vector3<f64>], centre: &Vector3<f64>, weight: f64) -> LoadSample {
        let total: f64 = self.normals.iter().sum();
        let horizontal = ground.e1 * self.horizontal[0] + ground.e2 * self.horizontal[1];
        let force = (ground.up * total + horizontal) * weight;
        let point = if total > 1e-9 {
            points.iter().zip(&self.normals).map(|(pt, nk)| pt * *nk).sum::<Vector3<f64>>() / total
        } else {
            *centre
        };
        let free = ((centre - point).cross(&horizontal).dot(&ground.up) + self.free) * weight;
        LoadSample { force, point, torque: ground.up * free }
    }
}

/// Each foot's reference point: its sole points (on the ground) weighted
/// by their strengths.
fn reference_points(points: &[Vec<Vector3<f64>>], strength: &[Vec<f64>]) -> Vec<Vector3<f64>> {
    points
        .iter()
        .zip(strength)
        .map(|(ps, s)| ps.iter().zip(s).map(|(p, w)| p * *w).sum::<Vector3<f64>>() / s.iter().sum::<f64>())
        .collect()
}

/// Where the variables of one foot stand in the problem's vector.
struct Layout {
    /// Its first normal force.
    n: usize,
    /// Its horizontal force (2).
    h: usize,
    /// Its free moment.
    tau: usize,
}

/// What one frame's problem is made of.
struct Frame<'a> {
    /// Per foot, its sole points on the ground.
    points: &'a [Vec<Vector3<f64>>],
    /// Per foot, its reference point (where its horizontal force acts).
    centres: &'a [Vector3<f64>],
    /// Per foot, its sole points' strengths.
    strength: &'a [Vec<f64>],
    /// The total ground wrench needed: force (N) and moment about the
    /// origin (N·m).
    wrench: (Vector3<f64>, Vector3<f64>),
    /// The point the feet's forces point at.
    pivot: Vector3<f64>,
    /// Per foot, its leg's dofs (see [`Kinematics::legs`]).
    legs: &'a [Vec<LegDof>],
}

/// One frame's share of the ground wrench among the feet: the convex
/// problem of the module notes.
fn solve_share(
    settings: &EstimateSettings,
    ground: &Ground,
    frame: &Frame,
    weight: f64,
) -> Result<Vec<FootShare>, SolverStatus> {
    let mut layout = vec![];
    let mut at = 0;
    for sole in frame.points {
        layout.push(Layout { n: at, h: at + sole.len(), tau: at + sole.len() + 2 });
        at += sole.len() + 3;
    }
    let sigma = at;
    let nx = at + 6;
    // every variable's unit wrench: its moment about the origin, its force
    let mut unit = vec![(Vector3::zeros(), Vector3::zeros()); nx];
    for (f, l) in layout.iter().enumerate() {
        for (k, pt) in frame.points[f].iter().enumerate() {
            unit[l.n + k] = (pt.cross(&ground.up), ground.up);
        }
        for (c, e) in [ground.e1, ground.e2].iter().enumerate() {
            unit[l.h + c] = (frame.centres[f].cross(e), *e);
        }
        unit[l.tau] = (ground.up, Vector3::zeros());
    }
    for c in 0..3 {
        unit[sigma + c].1[c] = 1.0;
        unit[sigma + 3 + c].0[c] = 1.0;
    }
    let mut p = vec![vec![0.0; nx]; nx];
    let mut q = vec![0.0; nx];
    // c (a·x − t)²: P += 2c a aᵀ, q −= 2c t a
    let mut square = |a: &[(usize, f64)], t: f64, c: f64| {
        for &(i, ai) in a {
            q[i] -= 2.0 * c * t * ai;
            for &(j, aj) in a {
                p[i][j] += 2.0 * c * ai * aj;
            }
        }
    };
    for (f, l) in layout.iter().enumerate() {
        let s = &frame.strength[f];
        for (k, sk) in s.iter().enumerate() {
            square(&[(l.n + k, 1.0)], 0.0, 1.0 / (sk * sk));
        }
        let total: f64 = s.iter().sum();
        for c in 0..2 {
            square(&[(l.h + c, 1.0)], 0.0, C_H / (total * total));
        }
        square(&[(l.tau, 1.0)], 0.0, C_TAU);
        // the force's direction: (h_c − d_c Σ n)², d the slope to the pivot
        let to = frame.pivot - frame.centres[f];
        let rise = to.dot(&ground.up).max(1e-3);
        for (c, e) in [ground.e1, ground.e2].iter().enumerate() {
            let d = to.dot(e) / rise;
            let mut a = vec![(l.h + c, 1.0)];
            a.extend((0..s.len()).map(|k| (l.n + k, -d)));
            square(&a, 0.0, C_V);
        }
        // the leg's effort: each dof's torque τ₀ − Jᵀ w, in body weights × m
        for (tau0, column) in &frame.legs[f] {
            let a: Vec<(usize, f64)> = (l.n..=l.tau)
                .map(|j| {
                    let (m, force) = &unit[j];
                    (j, (0..3).map(|r| column[r] * m[r] + column[3 + r] * force[r]).sum::<f64>())
                })
                .collect();
            square(&a, tau0 / weight, C_EFFORT);
        }
    }
    for k in 0..6 {
        square(&[(sigma + k, 1.0)], 0.0, C_SIGMA);
    }
    // equalities: the feet's forces and moments (about the origin) and
    // the slack add up to the wrench, in body weights (and metres)
    let mut rows: Vec<Vec<f64>> =
        (0..6).map(|r| unit.iter().map(|(m, f)| if r < 3 { f[r] } else { m[r - 3] }).collect()).collect();
    let (force, moment) = frame.wrench;
    let mut b: Vec<f64> = (force / weight).iter().chain((moment / weight).iter()).copied().collect();
    // normal forces non-negative
    let normals: usize = frame.points.iter().map(Vec::len).sum();
    for l in &layout {
        for k in 0..(l.h - l.n) {
            let mut r = vec![0.0; nx];
            r[l.n + k] = -1.0;
            rows.push(r);
            b.push(0.0);
        }
    }
    // friction cones: (μ Σ n, h1, h2) in the second-order cone
    for l in &layout {
        let mut r = vec![0.0; nx];
        for k in 0..(l.h - l.n) {
            r[l.n + k] = -settings.friction;
        }
        rows.push(r);
        for c in 0..2 {
            let mut r = vec![0.0; nx];
            r[l.h + c] = -1.0;
            rows.push(r);
        }
        b.extend([0.0; 3]);
    }
    let mut cones = vec![SupportedConeT::ZeroConeT(6), SupportedConeT::NonnegativeConeT(normals)];
    cones.extend(layout.iter().map(|_| SupportedConeT::SecondOrderConeT(3)));
    let options =
        DefaultSettingsBuilder::default().verbose(false).max_iter(1000).build().expect("valid solver settings");
    let mut solver = DefaultSolver::new(&CscMatrix::from(&p), &q, &CscMatrix::from(&rows), &b, &cones, options)
        .map_err(|_| SolverStatus::NumericalError)?;
    solver.solve();
    let status = solver.solution.status;
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(status);
    }
    let x = &solver.solution.x;
    Ok(layout
        .iter()
        .map(|l| FootShare { normals: x[l.n..l.h].to_vec(), horizontal: [x[l.h], x[l.h + 1]], free: x[l.tau] })
        .collect())
}

/// Smooths every foot's variables — each normal force, the horizontal
/// force, the free moment — with a Gaussian kernel whose −3 dB bandwidth is
/// `cutoff` (σ = 0.1325 / cutoff), narrowed near the ends. The kernel is
/// never negative, so the smoothed normal forces stay non-negative, the
/// centres of pressure on the soles and the horizontal forces in their
/// friction cones (the cones are convex); what the smoothed loads leave of
/// the wrench goes to the root residual.
fn smooth(solved: &[Vec<FootShare>], times: &[f64], cutoff: f64) -> Vec<Vec<FootShare>> {
    let (first, last) = (times.first().copied().unwrap_or(0.0), times.last().copied().unwrap_or(0.0));
    (0..times.len())
        .map(|fr| {
            // the kernel narrows near the ends so that it stays symmetric
            // (a one-sided one would drag the ends towards their inside)
            let sigma = (0.1325 / cutoff).min((times[fr] - first).min(last - times[fr]) / 4.0);
            if sigma <= 0.0 {
                return solved[fr].clone();
            }
            let mut out: Vec<FootShare> = solved[fr]
                .iter()
                .map(|f| FootShare { normals: vec![0.0; f.normals.len()], horizontal: [0.0; 2], free: 0.0 })
                .collect();
            let mut total = 0.0;
            for (k, feet) in solved.iter().enumerate() {
                let x = (times[k] - times[fr]) / sigma;
                if x.abs() > 4.0 {
                    continue;
                }
                let g = (-0.5 * x * x).exp();
                total += g;
                for (o, f) in out.iter_mut().zip(feet) {
                    o.normals.iter_mut().zip(&f.normals).for_each(|(a, b)| *a += g * b);
                    o.horizontal[0] += g * f.horizontal[0];
                    o.horizontal[1] += g * f.horizontal[1];
                    o.free += g * f.free;
                }
            }
            for o in &mut out {
                o.normals.iter_mut().for_each(|a| *a /= total);
                o.horizontal.iter_mut().for_each(|a| *a /= total);
                o.free /= total;
            }
            out
        })
        .collect()
}

/// The estimated loads, sampled at every frame (`per_frame`, per foot).
fn estimated_loads(settings: &EstimateSettings, per_frame: Vec<Vec<LoadSample>>) -> Loads {
    Loads {
        names: settings.feet.iter().map(|f| f.name.clone()).collect(),
        bodies: settings.feet.iter().map(|f| f.body).collect(),
        source: LoadSource::Sampled(per_frame),
        ground: Transform::identity(),
        description: format!(
            "estimated from the motion (no force plates): sole points at full strength below {} m/s and {} m, none above {} m/s or {} m; friction {}; forces towards a pivot {} m above the centre of mass; least leg-joint effort{}",
            settings.speed_full,
            settings.height_full,
            settings.speed_none,
            settings.height_none,
            settings.friction,
            settings.pivot_height,
            settings.smoothing.map_or(String::new(), |c| format!("; smoothed to {c} Hz"))
        ),
    }
}
