//! The 17 segments of the human body: geometry from stature, masses and
//! inertias from de Leva, the joints of the seed notes, springs, limits,
//! contact points and markers, ellipsoids, chains, and the standing pose.
//!
//! Positions are first laid out in the standing anatomical frame S (x
//! forward, y to the body's left, z up, origin on the floor below the
//! mid-hip point), then expressed in each segment's frame. Segment frames
//! (Tables 2–3's axes): X to the body's left (medio-lateral, the flexion
//! axis), Y backwards (antero-posterior), Z up along the segment (proximal)
//! in the standing pose; for the feet Z runs from heel to toe, X to the
//! left and Y up. Each segment's origin is its proximal joint centre.
//!
//! What no table gives, and what was chosen (all scale with stature H):
//!
//! - **Leg and trunk heights.** The ankle joint centre is 0.039 H above the
//!   floor (Drillis & Contini); shank and thigh have de Leva's lengths.
//!   de Leva's trunk and head lengths are measured between landmarks on an
//!   inclined line; stacked vertically they overshoot the stature (by 4.2 %
//!   for the male reference), so the lower, middle and upper trunk and the
//!   head are shortened by one common factor that puts the vertex at H.
//! - **Neck.** de Leva's head row includes the neck (vertex to C7). The
//!   head–neck joint is placed at the gonion level, which de Leva's two head
//!   rows place 39.6 mm (male) / 43.5 mm (female) above C7 for the reference
//!   subjects. The neck is a uniform cylinder between C7 and that level,
//!   0.21 H in circumference (about 37 cm at 1.75 m), of density
//!   1050 kg/m³; the head takes the rest of de Leva's head mass, with the
//!   mass centre and inertia that give head and neck together exactly de
//!   Leva's VERT–CERV mass, mass centre and radii of gyration.
//! - **Widths.** Hip joint centres 0.0478 H either side of the midline (a
//!   quarter of Drillis & Contini's 0.191 H hip breadth; 0.167 m apart at
//!   1.75 m, as OpenSim's gait2392); shoulder joint centres 0.0295 H below
//!   the acromion height 0.818 H and 0.020 H inside the half biacromial
//!   width 0.1295 H; arms hanging, palms forward.
//! - **Feet.** The ankle joint centre lies above the heel–toe line at
//!   19.5 % of the foot length from the heel (gait2392's calcaneus, 48.8 mm
//!   behind the ankle, on a 250 mm foot); that line runs 0.35 × the ankle
//!   height above the floor; first and fifth metatarsal heads at 72 % and
//!   63.5 % of the foot length from the heel, 0.4 × the foot width (0.055 H)
//!   medial and lateral of the foot's axis.
//! - **Segment shapes.** Ellipsoids centred between each segment's
//!   endpoints, half the segment length along its axis, and across it the
//!   semi-axes of the uniform ellipsoid that has de Leva's radii of
//!   gyration (so the widths are de Leva's subjects', in proportion).
//! - **Soft tissue (paper 001 gives no values, nor do the sources at
//!   hand).** Each spine and neck joint (and the waist's rotation) gets a
//!   rotational stiffness of 10 m g h — ten times the gravitational
//!   toppling stiffness of the mass m above it, whose centre is h above the
//!   joint —, a translational stiffness m g / 0.5 mm (the supported weight
//!   compresses it by half a millimetre), and damping at half the critical
//!   value for that mass and its inertia about the joint.
//! - **Markers.** Plug-in Gait's names, and ISB landmarks that Plug-in Gait
//!   lacks (medial epicondyles and malleoli), placed from the segment
//!   dimensions: starting points for registration to a static trial, not
//!   measured anatomy.
//!
//! **The subject's own lengths** ([`HumanOptions::lengths`], see
//! [`super::scaling`]) replace the values above where given: the thigh,
//! shank, ankle height, foot, heel position, hip and trunk lengths, upper
//! arm and forearm. The segment masses stay de Leva's fractions of the body
//! mass; each segment's mass centre (percent of its length) and radii of
//! gyration (fractions of its length) follow its new length, so inertias
//! scale with the length squared. The upper body rests on the hips: longer
//! legs raise the trunk, head and arms unchanged. The trunk (mid-hip to C7)
//! keeps its length unless given; given, its three segments are scaled by
//! one factor, and the shoulder joint centres keep their place as a
//! fraction of it. The head (C7 to vertex), neck and hands never change.
//! The stature is then no longer exactly H: [`standing_stature`] gives it.
//! A foot length given without `heel_behind_ankle` keeps the ankle at 19.5 %
//! of it from the heel.

use super::deleva::{self, DeLeva, SegmentParameters, drillis_contini as dc};
use super::limits::{LimitedJoint, bounds};
use super::{HumanError, HumanOptions, InertiaModel, SegmentLengths, Sex, ThreeDof};
use crate::model::{BodySpec, ChainSpec, Geometry, JointSpring, JointType, Model, ModelBuilder, RotationLimits};
use crate::spatial::Transform;
use crate::spatial::rotation::EulerSequence;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// The 17 segments, in tree order.
pub const HUMAN_BODIES: [&str; 17] = [
    "pelvis",
    "lower_torso",
    "upper_torso",
    "neck",
    "head",
    "upper_arm_r",
    "forearm_r",
    "hand_r",
    "upper_arm_l",
    "forearm_l",
    "hand_l",
    "thigh_r",
    "calf_r",
    "foot_r",
    "thigh_l",
    "calf_l",
    "foot_l",
];

const G: f64 = 9.81;
const TISSUE_DENSITY: f64 = 1050.0;
const NECK_CIRCUMFERENCE: f64 = 0.21;
const HIP_HALF_SEPARATION: f64 = dc::HIP_WIDTH / 4.0;
const SHOULDER_BELOW_ACROMION: f64 = 0.0295;
const SHOULDER_INSIDE_ACROMION: f64 = 0.020;
const HEEL_BEHIND_ANKLE: f64 = 0.195;
const FOOT_AXIS_HEIGHT: f64 = 0.35;
pub(super) const MET1_FROM_HEEL: f64 = 0.72;
const MET5_FROM_HEEL: f64 = 0.635;
const MET_OFFSET: f64 = 0.4;
const TOPPLING_MARGIN: f64 = 10.0;
const SPRING_COMPRESSION: f64 = 0.0005;
const DAMPING_RATIO: f64 = 0.5;

/// Frame orientations: the body's axes in S.
#[derive(Clone, Copy, PartialEq)]
enum Orientation {
    /// X left, Y back, Z up.
    Upright,
    /// X left, Y up, Z forward.
    Foot,
}

impl Orientation {
    /// Rotation S ← body (columns: the body's axes in S).
    fn matrix(self) -> Matrix3<f64> {
        match self {
            Orientation::Upright => Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            Orientation::Foot => Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
        }
    }
}

/// One segment laid out in S.
struct Segment {
    name: String,
    parent: String,
    joint: String,
    /// Proximal joint centre (the segment's origin) in S.
    origin: Vector3<f64>,
    orientation: Orientation,
    mass: f64,
    /// Mass centre in S.
    com: Vector3<f64>,
    /// Principal moments about the mass centre, body axes X, Y, Z.
    moments: Vector3<f64>,
    /// Centre of the segment's ellipsoid in S, and its semi-axes (body
    /// axes).
    shape_centre: Vector3<f64>,
    semi_axes: Vector3<f64>,
}

impl Segment {
    /// A point given in S, in this segment's frame.
    fn local(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.orientation.matrix().transpose() * (p - self.origin)
    }
}

/// The semi-axes across a segment (body X and Y) of the uniform ellipsoid
/// with the segment's radii of gyration about X, Y, Z (fractions of L).
fn equivalent_widths(r: [f64; 3], length: f64) -> (f64, f64) {
    let sq = |x: f64| x * x;
    let a = (2.5 * (sq(r[1]) + sq(r[2]) - sq(r[0]))).max(1e-4).sqrt() * length;
    let b = (2.5 * (sq(r[0]) + sq(r[2]) - sq(r[1]))).max(1e-4).sqrt() * length;
    (a, b)
}

/// A segment of de Leva's table whose first and second endpoints are
/// `first`, `second` (S; the mass centre is measured from `first`) and
/// whose origin is `origin`; names are (segment, parent, joint).
fn table_segment(
    [name, parent, joint]: [String; 3],
    p: &SegmentParameters,
    mass: f64,
    first: Vector3<f64>,
    second: Vector3<f64>,
    origin: Vector3<f64>,
    orientation: Orientation,
) -> Segment {
    let length = (second - first).norm();
    let r = radii(p);
    let (a, b) = equivalent_widths(r, length);
    Segment {
        name,
        parent,
        joint,
        origin,
        orientation,
        mass,
        com: first + (second - first) * (p.com_percent / 100.0),
        moments: Vector3::new(r[0] * r[0], r[1] * r[1], r[2] * r[2]) * (mass * length * length),
        shape_centre: (first + second) / 2.0,
        semi_axes: Vector3::new(a, b, length / 2.0),
    }
}

/// Radii of gyration (fractions of the length) about the body axes X, Y, Z:
/// X is medio-lateral (de Leva's transverse), Y antero-posterior for the
/// upright segments and vertical for the feet (de Leva's sagittal, the axis
/// across the long axis in the frontal plane), Z the long axis.
fn radii(p: &SegmentParameters) -> [f64; 3] {
    [p.r_trans / 100.0, p.r_sag / 100.0, p.r_long / 100.0]
}

struct Layout {
    segments: Vec<Segment>,
    /// Named points in S: (name, segment, position).
    sites: Vec<(String, String, Vector3<f64>)>,
    pelvis_height: f64,
    /// The vertex's height in S.
    stature: f64,
}

fn table_of(sex: Sex) -> &'static DeLeva {
    match sex {
        Sex::Male => &deleva::MALE,
        Sex::Female => &deleva::FEMALE,
    }
}

/// The segment lengths of the body of stature `height` (m) scaled by height
/// alone, all `Some` (m): de Leva's thigh, shank, foot, upper arm and
/// forearm; Drillis & Contini's ankle height; the hip joint centres 0.0955 H
/// apart; the heel 19.5 % of the foot behind the ankle; the trunk (mid-hip
/// to C7) of de Leva's three trunk segments after the common factor that
/// puts the vertex at the stature (see the module notes). These are the
/// values [`HumanOptions::lengths`] overrides, and the centres of the
/// ranges it accepts.
pub fn table_lengths(height: f64, sex: Sex) -> SegmentLengths {
    let t = table_of(sex);
    let h = height;
    let scale = h / (t.stature_mm / 1000.0);
    let len = |p: &SegmentParameters| p.length_mm / 1000.0 * scale;
    let ankle_h = dc::ANKLE_HEIGHT * h;
    let hip_h = ankle_h + len(&t.shank) + len(&t.thigh);
    let axial_raw = len(&t.lower_trunk) + len(&t.middle_trunk) + len(&t.upper_trunk) + len(&t.head);
    let k_axial = (h - hip_h) / axial_raw;
    let foot = len(&t.foot);
    SegmentLengths {
        thigh: Some(len(&t.thigh)),
        shank: Some(len(&t.shank)),
        foot: Some(foot),
        ankle_height: Some(ankle_h),
        hip_separation: Some(2.0 * HIP_HALF_SEPARATION * h),
        heel_behind_ankle: Some(HEEL_BEHIND_ANKLE * foot),
        trunk: Some((len(&t.lower_trunk) + len(&t.middle_trunk) + len(&t.upper_trunk)) * k_axial),
        upper_arm: Some(len(&t.upper_arm)),
        forearm: Some(len(&t.forearm)),
    }
}

/// Checks each given length against 0.3–2 × its table value (and the heel
/// against half the foot).
fn check_lengths(o: &HumanOptions) -> Result<(), HumanError> {
    let table = table_lengths(o.height, o.sex);
    let foot = o.lengths.foot.or(table.foot).unwrap_or(0.0);
    for ((field, given), (_, t)) in o.lengths.entries().into_iter().zip(table.entries()) {
        let (Some(value), Some(t)) = (given, t) else { continue };
        let (min, mut max) = (0.3 * t, 2.0 * t);
        let mut extra = "";
        if field == "heel_behind_ankle" && foot / 2.0 < max {
            max = foot / 2.0;
            extra = ", and at most half the foot";
        }
        if !(value.is_finite() && value >= min && value <= max) {
            return Err(HumanError::Length { field, value, min, max, table: t, height: o.height, extra });
        }
    }
    Ok(())
}

/// The stature (m) of the body `o` describes: its vertex's height in the
/// standing pose. It is `o.height` for the table lengths, and differs by
/// what the given leg and trunk lengths add or take away (see the module
/// notes).
pub fn standing_stature(o: &HumanOptions) -> Result<f64, HumanError> {
    check_options(o)?;
    Ok(layout(o).stature)
}

fn check_options(o: &HumanOptions) -> Result<(), HumanError> {
    if !(o.height >= 0.5 && o.height <= 2.6) {
        return Err(HumanError::Height(o.height));
    }
    if !(o.mass >= 5.0 && o.mass <= 400.0) {
        return Err(HumanError::Mass(o.mass));
    }
    if !(o.tissue_stiffness.is_finite() && o.tissue_stiffness > 0.0) {
        return Err(HumanError::TissueStiffness(o.tissue_stiffness));
    }
    check_lengths(o)
}

/// Lays out the body in S.
fn layout(o: &HumanOptions) -> Layout {
    let t: &DeLeva = table_of(o.sex);
    let table = Scaled { t, scale: o.height / (t.stature_mm / 1000.0), mass: o.mass };
    let axis = axis(o, &table);
    let mut segments = trunk(&table, &axis);
    segments.extend(head_and_neck(o.height, &table, &axis));
    let (l_hand, shoulder_shift) = arms(o, &table, &axis, &mut segments);
    let feet = legs(o, &table, &axis, &mut segments);
    balance_masses(&mut segments, o.mass);
    let sites = landmarks(o.height, &segments, feet, [axis.cerv, axis.xyph, axis.vert], l_hand, shoulder_shift);
    Layout { segments, sites, pelvis_height: axis.hip_h, stature: axis.vert.z }
}

/// de Leva's table for the subject: lengths scaled by the stature, masses
/// by the body mass.
struct Scaled<'a> {
    t: &'a DeLeva,
    /// The stature over the table's.
    scale: f64,
    /// The body mass, kg.
    mass: f64,
}

impl Scaled<'_> {
    /// A segment's length, m.
    fn len(&self, p: &SegmentParameters) -> f64 {
        p.length_mm / 1000.0 * self.scale
    }

    /// A segment's mass, kg.
    fn mass_of(&self, p: &SegmentParameters) -> f64 {
        self.mass * p.mass_percent / self.t.total_mass_percent()
    }
}

/// `v` m up (along S's z).
fn up(v: f64) -> Vector3<f64> {
    Vector3::z() * v
}

/// A name on one side: `base_side`.
fn sided(base: &str, side: &str) -> String {
    format!("{base}_{side}")
}

/// The sides: name and the sign of S's y.
const SIDES: [(&str, f64); 2] = [("r", -1.0), ("l", 1.0)];

/// Heights and lengths on the axis through the mid-hip point (the table's
/// `…0`, and those the given lengths make).
struct Axis {
    /// The ankle joint centre's height, m.
    ankle_h: f64,
    l_shank: f64,
    l_thigh: f64,
    /// The hip joint centres' height as the table has it, and as built.
    hip_h0: f64,
    hip_h: f64,
    /// The trunk's length over the table's.
    k_trunk: f64,
    /// C7 to the gonion level, and C7 to the vertex.
    l_neck: f64,
    l_head_neck: f64,
    /// Mid-hip, omphalion, xiphion, C7, gonion level and vertex, in S.
    midh: Vector3<f64>,
    omph: Vector3<f64>,
    xyph: Vector3<f64>,
    cerv: Vector3<f64>,
    gonion: Vector3<f64>,
    vert: Vector3<f64>,
}

/// The heights on the axis through the mid-hip point: the table's (…0)
/// fix the trunk and head, the given lengths replace the legs' and trunk's
/// (every shift they make is exactly zero when nothing is given).
fn axis(o: &HumanOptions, table: &Scaled) -> Axis {
    let (t, h, given) = (table.t, o.height, &o.lengths);
    let len = |p: &SegmentParameters| table.len(p);
    let ankle_h0 = dc::ANKLE_HEIGHT * h;
    let (l_shank0, l_thigh0) = (len(&t.shank), len(&t.thigh));
    let hip_h0 = ankle_h0 + l_shank0 + l_thigh0;
    let ankle_h = given.ankle_height.unwrap_or(ankle_h0);
    let l_shank = given.shank.unwrap_or(l_shank0);
    let l_thigh = given.thigh.unwrap_or(l_thigh0);
    let hip_h = ankle_h + l_shank + l_thigh;
    let axial_raw = len(&t.lower_trunk) + len(&t.middle_trunk) + len(&t.upper_trunk) + len(&t.head);
    let k_axial = (h - hip_h0) / axial_raw;
    let (l_lpt0, l_mpt0, l_upt0, l_head_neck) = (
        len(&t.lower_trunk) * k_axial,
        len(&t.middle_trunk) * k_axial,
        len(&t.upper_trunk) * k_axial,
        len(&t.head) * k_axial,
    );
    let k_trunk = given.trunk.map_or(1.0, |l| l / (l_lpt0 + l_mpt0 + l_upt0));
    let (l_lpt, l_mpt, l_upt) = (l_lpt0 * k_trunk, l_mpt0 * k_trunk, l_upt0 * k_trunk);
    let l_neck = (t.head.length_mm - t.head_to_gonion.length_mm) / 1000.0 * table.scale * k_axial;
    let midh = up(hip_h);
    let omph = midh + up(l_lpt);
    let xyph = omph + up(l_mpt);
    let cerv = xyph + up(l_upt);
    let gonion = cerv + up(l_neck);
    let vert = cerv + up(l_head_neck);
    Axis {
        ankle_h,
        l_shank,
        l_thigh,
        hip_h0,
        hip_h,
        k_trunk,
        l_neck,
        l_head_neck,
        midh,
        omph,
        xyph,
        cerv,
        gonion,
        vert,
    }
}

/// The pelvis, lower and upper torso: de Leva's trunk rows, which run top
/// to bottom; each origin is the bottom.
fn trunk(table: &Scaled, axis: &Axis) -> Vec<Segment> {
    let t = table.t;
    let (midh, omph, xyph, cerv) = (axis.midh, axis.omph, axis.xyph, axis.cerv);
    let mut segments = vec![];
    for (name, parent, joint, p, top, bottom) in [
        ("pelvis", "world", "root", &t.lower_trunk, omph, midh),
        ("lower_torso", "pelvis", "waist", &t.middle_trunk, xyph, omph),
        ("upper_torso", "lower_torso", "upper_lower_torso", &t.upper_trunk, cerv, xyph),
    ] {
        let names = [name, parent, joint].map(String::from);
        segments.push(table_segment(names, p, table.mass_of(p), top, bottom, bottom, Orientation::Upright));
    }
    segments
}

/// The neck and the head: de Leva's VERT–CERV segment split at the gonion
/// level, the neck a uniform cylinder, the head the rest (see the module
/// notes); `h` is the stature.
fn head_and_neck(h: f64, table: &Scaled, axis: &Axis) -> [Segment; 2] {
    let t = table.t;
    let (cerv, gonion, vert) = (axis.cerv, axis.gonion, axis.vert);
    let (l_neck, l_head_neck) = (axis.l_neck, axis.l_head_neck);
    let m_hn = table.mass_of(&t.head);
    let r_hn = radii(&t.head);
    let com_hn = vert - up(l_head_neck * t.head.com_percent / 100.0);
    let moments_hn =
        Vector3::new(r_hn[0] * r_hn[0], r_hn[1] * r_hn[1], r_hn[2] * r_hn[2]) * (m_hn * l_head_neck * l_head_neck);
    let r_neck = NECK_CIRCUMFERENCE * h / (2.0 * PI);
    let m_neck = TISSUE_DENSITY * PI * r_neck * r_neck * l_neck;
    let com_neck = (cerv + gonion) / 2.0;
    let i_neck_t = m_neck * (3.0 * r_neck * r_neck + l_neck * l_neck) / 12.0;
    let i_neck_l = m_neck * r_neck * r_neck / 2.0;
    let m_head = m_hn - m_neck;
    let com_head = (com_hn * m_hn - com_neck * m_neck) / m_head;
    let d_neck = (com_neck - com_hn).z;
    let d_head = (com_head - com_hn).z;
    let transverse = |i: f64| i - (i_neck_t + m_neck * d_neck * d_neck) - m_head * d_head * d_head;
    let head_moments = Vector3::new(transverse(moments_hn.x), transverse(moments_hn.y), moments_hn.z - i_neck_l);
    let (a_hn, b_hn) = equivalent_widths(r_hn, l_head_neck);
    let neck = Segment {
        name: "neck".into(),
        parent: "upper_torso".into(),
        joint: "neck_upper_torso".into(),
        origin: cerv,
        orientation: Orientation::Upright,
        mass: m_neck,
        com: com_neck,
        moments: Vector3::new(i_neck_t, i_neck_t, i_neck_l),
        shape_centre: com_neck,
        semi_axes: Vector3::new(r_neck, r_neck, l_neck / 2.0),
    };
    let head = Segment {
        name: "head".into(),
        parent: "neck".into(),
        joint: "head_neck".into(),
        origin: gonion,
        orientation: Orientation::Upright,
        mass: m_head,
        com: com_head,
        moments: head_moments,
        shape_centre: (gonion + vert) / 2.0,
        semi_axes: Vector3::new(a_hn, b_hn, (vert - gonion).norm() / 2.0),
    };
    [neck, head]
}

/// The arms, hanging, palms forward, into `segments`; the shoulders ride
/// on the trunk, at their table height's fraction of it above the mid-hip
/// point. Returns the hand's length and how far the shoulders moved up
/// from their table height.
fn arms(o: &HumanOptions, table: &Scaled, axis: &Axis, segments: &mut Vec<Segment>) -> (f64, f64) {
    let (t, h, given) = (table.t, o.height, &o.lengths);
    let shoulder_y = (dc::SHOULDER_WIDTH / 2.0 - SHOULDER_INSIDE_ACROMION) * h;
    let shoulder_z0 = (dc::SHOULDER_HEIGHT - SHOULDER_BELOW_ACROMION) * h;
    let shoulder_shift = (axis.hip_h - axis.hip_h0) + (shoulder_z0 - axis.hip_h0) * (axis.k_trunk - 1.0);
    let shoulder_z = shoulder_z0 + shoulder_shift;
    let (l_ua, l_fa, l_hand) = (
        given.upper_arm.unwrap_or_else(|| table.len(&t.upper_arm)),
        given.forearm.unwrap_or_else(|| table.len(&t.forearm)),
        table.len(&t.hand),
    );
    for (side, sign) in SIDES {
        let sjc = Vector3::new(0.0, sign * shoulder_y, shoulder_z);
        let ejc = sjc - up(l_ua);
        let wjc = ejc - up(l_fa);
        let dac3 = wjc - up(l_hand);
        for (names, p, proximal, distal) in [
            ([sided("upper_arm", side), "upper_torso".into(), sided("shoulder", side)], &t.upper_arm, sjc, ejc),
            ([sided("forearm", side), sided("upper_arm", side), sided("elbow", side)], &t.forearm, ejc, wjc),
            ([sided("hand", side), sided("forearm", side), sided("wrist", side)], &t.hand, wjc, dac3),
        ] {
            segments.push(table_segment(names, p, table.mass_of(p), proximal, distal, proximal, Orientation::Upright));
        }
    }
    (l_hand, shoulder_shift)
}

/// The legs and feet into `segments`: the hip joint centres either side of
/// the mid-hip point, each foot's origin at the ankle, its long axis heel
/// → toe. Returns the feet's dimensions.
fn legs(o: &HumanOptions, table: &Scaled, axis: &Axis, segments: &mut Vec<Segment>) -> Feet {
    let (t, h, given) = (table.t, o.height, &o.lengths);
    let hip_y = given.hip_separation.map_or(HIP_HALF_SEPARATION * h, |s| s / 2.0);
    let l_foot = given.foot.unwrap_or_else(|| table.len(&t.foot));
    let heel_behind = given.heel_behind_ankle.unwrap_or(HEEL_BEHIND_ANKLE * l_foot);
    let foot_axis = FOOT_AXIS_HEIGHT * axis.ankle_h;
    for (side, sign) in SIDES {
        let hjc = Vector3::new(0.0, sign * hip_y, axis.hip_h);
        let kjc = hjc - up(axis.l_thigh);
        let ajc = kjc - up(axis.l_shank);
        let heel = Vector3::new(-heel_behind, sign * hip_y, foot_axis);
        let toe = heel + Vector3::x() * l_foot;
        for (names, p, proximal, distal) in [
            ([sided("thigh", side), "pelvis".into(), sided("hip", side)], &t.thigh, hjc, kjc),
            ([sided("calf", side), sided("thigh", side), sided("knee", side)], &t.shank, kjc, ajc),
        ] {
            segments.push(table_segment(names, p, table.mass_of(p), proximal, distal, proximal, Orientation::Upright));
        }
        let names = [sided("foot", side), sided("calf", side), sided("ankle", side)];
        segments.push(table_segment(names, &t.foot, table.mass_of(&t.foot), heel, toe, ajc, Orientation::Foot));
    }
    Feet { length: l_foot, heel_behind }
}

/// Gives the last segment the remainder of the body mass `mass`, so that
/// the masses, summed in tree order, give it exactly (the difference is
/// exact: the rest is within a factor two of the whole); its moments
/// follow its mass.
fn balance_masses(segments: &mut [Segment], mass: f64) {
    let n = segments.len();
    let rest = segments[..n - 1].iter().fold(0.0, |m, s| m + s.mass);
    let last = &mut segments[n - 1];
    let ratio = (mass - rest) / last.mass;
    last.mass *= ratio;
    last.moments *= ratio;
}

/// The foot's length and the heel's distance behind the ankle, m.
#[derive(Clone, Copy)]
struct Feet {
    length: f64,
    heel_behind: f64,
}

/// Contact points and markers, in S; `shoulder_shift` is how far the
/// shoulders moved up from their table height.
fn landmarks(
    h: f64,
    segments: &[Segment],
    feet: Feet,
    [cerv, xyph, vert]: [Vector3<f64>; 3],
    l_hand: f64,
    shoulder_shift: f64,
) -> Vec<(String, String, Vector3<f64>)> {
    let l_foot = feet.length;
    let seg = |n: &str| segments.iter().find(|s| s.name == n);
    let mut out: Vec<(String, String, Vector3<f64>)> = vec![];
    let v = Vector3::new;
    let foot_w = dc::FOOT_WIDTH * h;
    // inter-ASIS distance from the hip joint centres (Bell et al. 1990:
    // HJC separation 0.72 of it; HJC 0.19 of it behind and 0.30 below ASIS)
    let hip_y = segments.iter().find(|s| s.name == "thigh_l").map_or(0.0, |s| s.origin.y);
    let pw = 2.0 * hip_y / 0.72;
    // de Leva's trunk rows: CERV–MIDH 603.3 mm, SUPR–MIDH 531.9 mm (male)
    let suprasternale_below_c7 = (603.3 - 531.9) / 1741.0 * h;
    let mut add = |name: String, body: &str, p: Vector3<f64>| out.push((name, body.to_string(), p));
    // pelvis
    let midh = seg("pelvis").map_or(Vector3::zeros(), |s| s.origin);
    for (side, sign) in [("R", -1.0), ("L", 1.0)] {
        add(format!("{side}ASI"), "pelvis", midh + v(0.19 * pw, sign * pw / 2.0, 0.30 * pw));
        add(format!("{side}PSI"), "pelvis", midh + v(-0.46 * pw, sign * 0.20 * pw, 0.32 * pw));
    }
    add("SACR".into(), "pelvis", midh + v(-0.48 * pw, 0.0, 0.32 * pw));
    // trunk and head (sagittal plane)
    add("C7".into(), "upper_torso", cerv + v(-0.045 * h, 0.0, 0.0));
    add("T10".into(), "lower_torso", xyph + v(-0.06 * h, 0.0, 0.0));
    add("CLAV".into(), "upper_torso", cerv + v(0.035 * h, 0.0, -suprasternale_below_c7));
    add("STRN".into(), "upper_torso", xyph + v(0.06 * h, 0.0, 0.0));
    add("RBAK".into(), "upper_torso", (cerv + xyph) / 2.0 + v(-0.065 * h, -0.08 * h, 0.04 * h));
    for (side, sign) in [("R", -1.0), ("L", 1.0)] {
        add(format!("{side}FHD"), "head", vert + v(0.055 * h, sign * 0.035 * h, -0.06 * h));
        add(format!("{side}BHD"), "head", vert + v(-0.055 * h, sign * 0.035 * h, -0.07 * h));
    }
    for (s, side, sign) in [("r", "R", -1.0), ("l", "L", 1.0)] {
        let [ua, fa, hand, thigh, calf, foot] =
            ["upper_arm", "forearm", "hand", "thigh", "calf", "foot"].map(|n| format!("{n}_{s}"));
        let (ua, fa, hand, thigh, calf, foot) = (&ua[..], &fa[..], &hand[..], &thigh[..], &calf[..], &foot[..]);
        let (Some(sua), Some(sfa), Some(sh), Some(sth), Some(sca), Some(sfo)) =
            (seg(ua), seg(fa), seg(hand), seg(thigh), seg(calf), seg(foot))
        else {
            continue;
        };
        let lat = |d: f64| v(0.0, sign * d, 0.0);
        // arm
        let acromion_z = dc::SHOULDER_HEIGHT * h + shoulder_shift;
        add(format!("{side}SHO"), "upper_torso", v(0.0, sign * dc::SHOULDER_WIDTH / 2.0 * h, acromion_z));
        let ejc = sfa.origin;
        let wjc = sh.origin;
        add(format!("{side}UPA"), ua, sua.origin + (ejc - sua.origin) * 0.33 + lat(sua.semi_axes.x));
        add(format!("{side}ELB"), ua, ejc + lat(0.020 * h));
        add(format!("HME_{s}"), ua, ejc - lat(0.020 * h));
        add(format!("{side}FRM"), fa, ejc + (wjc - ejc) * 0.66 + lat(sfa.semi_axes.x));
        add(format!("{side}WRA"), fa, wjc + lat(0.015 * h));
        add(format!("{side}WRB"), fa, wjc - lat(0.015 * h));
        // the second metacarpal head (dorsum) and the palm's centre, at 45 %
        // and 25 % of the wrist–fingertip length
        add(format!("{side}FIN"), hand, wjc - v(0.0, 0.0, 0.45 * l_hand) + v(-0.01 * h, 0.0, 0.0) + lat(0.01 * h));
        add(format!("palm_{s}"), hand, wjc - v(0.0, 0.0, 0.25 * l_hand) + v(0.012 * h, 0.0, 0.0));
        // leg
        let kjc = sca.origin;
        let ajc = sfo.origin;
        add(format!("{side}THI"), thigh, sth.origin + (kjc - sth.origin) * 0.66 + lat(sth.semi_axes.x));
        add(format!("{side}KNE"), thigh, kjc + lat(0.028 * h));
        add(format!("FME_{s}"), thigh, kjc - lat(0.028 * h));
        add(format!("{side}TIB"), calf, kjc + (ajc - kjc) * 0.66 + lat(sca.semi_axes.x));
        add(format!("{side}ANK"), calf, ajc + lat(0.020 * h));
        add(format!("TAM_{s}"), calf, ajc - lat(0.018 * h));
        // foot: the axis passes below the ankle; medial is towards the midline
        let heel_x = ajc.x - feet.heel_behind;
        let y = ajc.y;
        let medial = -sign;
        let marker_h = 0.02 * h;
        add(format!("{side}HEE"), foot, v(heel_x, y, marker_h));
        add(format!("{side}TOE"), foot, v(heel_x + 0.70 * l_foot, y + medial * 0.1 * foot_w, marker_h));
        add(format!("heel_{s}"), foot, v(heel_x, y, 0.0));
        add(format!("met1_{s}"), foot, v(heel_x + MET1_FROM_HEEL * l_foot, y + medial * MET_OFFSET * foot_w, 0.0));
        add(format!("met5_{s}"), foot, v(heel_x + MET5_FROM_HEEL * l_foot, y - medial * MET_OFFSET * foot_w, 0.0));
        add(format!("toe_{s}"), foot, v(heel_x + l_foot, y + medial * 0.1 * foot_w, 0.0));
    }
    out
}

/// The mass, mass centre (S) and rotational inertia about the medio-lateral
/// axis through `pivot` of a set of segments.
fn subtree(segments: &[Segment], names: &[&str], pivot: &Vector3<f64>) -> (f64, Vector3<f64>, f64) {
    let mut m = 0.0;
    let mut c = Vector3::zeros();
    let mut i = 0.0;
    for s in segments.iter().filter(|s| names.contains(&s.name.as_str())) {
        m += s.mass;
        c += s.com * s.mass;
        let d = s.com - pivot;
        i += s.moments.x + s.mass * (d.x * d.x + d.z * d.z);
    }
    (m, if m > 0.0 { c / m } else { *pivot }, i)
}

/// Builds the human model: scaled by `o.height` and `o.mass`, with the
/// subject's own segment lengths where `o.lengths` gives them (see the
/// module notes). Errors name the implausible height, mass, stiffness or
/// length.
pub fn human(o: &HumanOptions) -> Result<Model, HumanError> {
    check_options(o)?;
    let lay = layout(o);
    let segs = &lay.segments;
    let mut b = ModelBuilder::new(model_name(o));
    for s in segs {
        b.add_body(body_spec(o, segs, s));
        b.add_shape(
            &s.name,
            Transform::from_translation(s.local(&s.shape_centre)),
            Geometry::Ellipsoid { semi_axes: s.semi_axes },
        );
    }
    for (name, body, p) in &lay.sites {
        if let Some(s) = segment(segs, body) {
            b.add_site(name, body, Transform::from_translation(s.local(p)));
        }
    }
    b.chains(chains(o));
    add_standing_pose(&mut b, lay.pelvis_height)?;
    Ok(b.build()?)
}

/// The segment named `n`.
fn segment<'a>(segs: &'a [Segment], n: &str) -> Option<&'a Segment> {
    segs.iter().find(|s| s.name == n)
}

/// The model's name: sex, height, mass, and `_scaled` when lengths are
/// given.
fn model_name(o: &HumanOptions) -> String {
    format!(
        "human_{}_{}m_{}kg{}",
        match o.sex {
            Sex::Male => "male",
            Sex::Female => "female",
        },
        o.height,
        o.mass,
        if o.lengths.is_empty() { "" } else { "_scaled" }
    )
}

/// The body of segment `s`: its joint, its mass properties, the limits of
/// its joint and its soft tissue.
fn body_spec(o: &HumanOptions, segs: &[Segment], s: &Segment) -> BodySpec {
    let (joint_placement, kind) = joint(o, segs, s);
    let (mass, com, inertia) = mass_properties(o, s);
    let spec = BodySpec::new(&s.name, &s.parent, &s.joint, kind.clone(), joint_placement, mass, com, inertia);
    let spec = with_limits(spec, &s.joint, &kind);
    with_soft_tissue(spec, o, segs, s, &kind)
}

/// The joint of segment `s`: its placement on its parent and its type
/// (free on the world).
fn joint(o: &HumanOptions, segs: &[Segment], s: &Segment) -> (Transform<f64>, JointType<f64>) {
    match segment(segs, &s.parent) {
        None => (Transform::identity(), JointType::Free),
        Some(p) => {
            let rot = p.orientation.matrix().transpose() * s.orientation.matrix();
            let placement = Transform::new(rot, p.local(&s.origin));
            (placement, joint_type(o, &s.joint))
        }
    }
}

/// The type of the joint named `joint` (not the root's): the spine's six
/// dofs on springs (fixed with a rigid spine), revolute knees and ankles
/// (and elbows when asked), three rotations for the rest.
fn joint_type(o: &HumanOptions, joint: &str) -> JointType<f64> {
    match joint {
        "waist" => three_dof(o),
        "upper_lower_torso" | "neck_upper_torso" | "head_neck" => {
            if o.rigid_spine {
                JointType::Fixed
            } else {
                JointType::Spring6
            }
        }
        j if j.starts_with("elbow") && o.revolute_elbows => JointType::Revolute { axis: Vector3::x() },
        j if j.starts_with("knee") || j.starts_with("ankle") => JointType::Revolute { axis: Vector3::x() },
        _ => three_dof(o),
    }
}

/// A joint of three rotations, in the coordinates the options choose.
fn three_dof(o: &HumanOptions) -> JointType<f64> {
    match o.three_dof {
        ThreeDof::Quaternion => JointType::Spherical,
        ThreeDof::Euler => JointType::Euler { sequence: EulerSequence::XYZ },
    }
}

/// Segment `s`'s mass, mass centre and inertia about it (its frame): de
/// Leva's, or its uniform ellipsoid's.
fn mass_properties(o: &HumanOptions, s: &Segment) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let com = s.local(&s.com);
    let inertia_com = Matrix3::from_diagonal(&s.moments);
    match o.inertia {
        InertiaModel::DeLeva => (s.mass, com, inertia_com),
        InertiaModel::Ellipsoids => {
            let a = s.semi_axes;
            let f = s.mass / 5.0;
            let ic = Matrix3::from_diagonal(&Vector3::new(
                f * (a.y * a.y + a.z * a.z),
                f * (a.x * a.x + a.z * a.z),
                f * (a.x * a.x + a.y * a.y),
            ));
            (s.mass, s.local(&s.shape_centre), ic)
        }
    }
}

/// `spec` with the range of motion of its joint `joint` of type `kind`
/// (see [`super::limits`]), when it has one.
fn with_limits(spec: BodySpec, joint: &str, kind: &JointType<f64>) -> BodySpec {
    let side_left = joint.ends_with("_l");
    let limited = match joint {
        j if j.starts_with("hip") => Some(LimitedJoint::Hip),
        j if j.starts_with("knee") => Some(LimitedJoint::Knee),
        j if j.starts_with("ankle") => Some(LimitedJoint::Ankle),
        j if j.starts_with("shoulder") => Some(LimitedJoint::Shoulder),
        j if j.starts_with("elbow") => Some(LimitedJoint::Elbow),
        j if j.starts_with("wrist") => Some(LimitedJoint::Wrist),
        "head_neck" => Some(LimitedJoint::HeadNeck),
        "upper_lower_torso" => Some(LimitedJoint::UpperLowerTorso),
        _ => None,
    };
    let Some(lj) = limited else { return spec };
    let (lo, hi) = bounds(lj, side_left);
    match kind {
        JointType::Revolute { .. } => spec.with_limits(vec![lo[0]], vec![hi[0]]),
        JointType::Euler { .. } => spec.with_limits(lo.to_vec(), hi.to_vec()),
        JointType::Spherical | JointType::Spring6 => {
            spec.with_rotation_limits(RotationLimits { sequence: EulerSequence::XYZ, lower: lo, upper: hi })
        }
        _ => spec,
    }
}

/// The segments a spine or neck joint carries (for its soft tissue), for
/// the joints that have soft tissue.
fn carried(joint: &str) -> Option<Vec<&'static str>> {
    let above_waist = || {
        ["lower_torso", "upper_torso", "neck", "head"]
            .into_iter()
            .chain(HUMAN_BODIES.iter().copied().filter(|n| n.contains("arm") || n.starts_with("hand")))
    };
    match joint {
        "waist" => Some(above_waist().collect()),
        "upper_lower_torso" => Some(above_waist().filter(|&n| n != "lower_torso").collect()),
        "neck_upper_torso" => Some(vec!["neck", "head"]),
        "head_neck" => Some(vec!["head"]),
        _ => None,
    }
}

/// `spec` with the soft tissue of segment `s`'s joint (of type `kind`),
/// when it has some and moves: springs about its neutral position and
/// dampers.
fn with_soft_tissue(
    spec: BodySpec,
    o: &HumanOptions,
    segs: &[Segment],
    s: &Segment,
    kind: &JointType<f64>,
) -> BodySpec {
    let Some(names) = carried(&s.joint) else { return spec };
    if matches!(kind, JointType::Fixed) {
        return spec;
    }
    let (stiffness, damping) = soft_tissue(o, segs, &s.origin, &names, matches!(kind, JointType::Spring6));
    let mut rest = vec![0.0; kind.nq()];
    kind.neutral(&mut rest);
    spec.with_damping(damping).with_spring(JointSpring { stiffness, rest })
}

/// The stiffness and damping of the soft tissue of a joint at
/// `joint_origin` carrying the segments `names` (see the module notes):
/// rotational, and translational too with `translation`.
fn soft_tissue(
    o: &HumanOptions,
    segs: &[Segment],
    joint_origin: &Vector3<f64>,
    names: &[&str],
    translation: bool,
) -> (Vec<f64>, Vec<f64>) {
    let (m, c, i) = subtree(segs, names, joint_origin);
    let h = (c.z - joint_origin.z).max(0.01);
    let k_rot = o.tissue_stiffness * TOPPLING_MARGIN * m * G * h;
    let c_rot = 2.0 * DAMPING_RATIO * (k_rot * i).sqrt();
    let k_t = o.tissue_stiffness * m * G / SPRING_COMPRESSION;
    let c_t = 2.0 * DAMPING_RATIO * (k_t * m).sqrt();
    if translation {
        ([k_rot, k_rot, k_rot, k_t, k_t, k_t].to_vec(), [c_rot, c_rot, c_rot, c_t, c_t, c_t].to_vec())
    } else {
        (vec![k_rot; 3], vec![c_rot; 3])
    }
}

/// The chains: trunk (to the lower torso with the spine locked: the upper
/// torso, neck and head are then welded to it and remain as frames), legs
/// and arms.
fn chains(o: &HumanOptions) -> Vec<ChainSpec> {
    let trunk: Vec<String> = if o.rigid_spine {
        vec!["pelvis".into(), "lower_torso".into()]
    } else {
        ["pelvis", "lower_torso", "upper_torso", "neck", "head"].iter().map(|s| s.to_string()).collect()
    };
    let chain = |name: &str, bodies: &[&str]| ChainSpec {
        name: name.into(),
        bodies: bodies.iter().map(|s| s.to_string()).collect(),
    };
    vec![
        ChainSpec { name: "trunk".into(), bodies: trunk },
        chain("leg_r", &["thigh_r", "calf_r", "foot_r"]),
        chain("leg_l", &["thigh_l", "calf_l", "foot_l"]),
        chain("arm_r", &["upper_arm_r", "forearm_r", "hand_r"]),
        chain("arm_l", &["upper_arm_l", "forearm_l", "hand_l"]),
    ]
}

/// Adds the standing pose: pelvis at its height `pelvis_height`, facing
/// the world's +x. Builds a probe model for it and checks its mass matrix
/// (the final build adds only the pose).
fn add_standing_pose(b: &mut ModelBuilder, pelvis_height: f64) -> Result<(), HumanError> {
    let probe = b.build()?;
    crate::algorithms::check_mass_matrix(&probe)?;
    let mut q = probe.neutral();
    let half = std::f64::consts::FRAC_1_SQRT_2;
    q.as_mut_slice()[..7].copy_from_slice(&[0.0, 0.0, pelvis_height, half, 0.0, 0.0, half]);
    b.add_pose("standing", q.as_slice().to_vec());
    Ok(())
}
