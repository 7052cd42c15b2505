//! Scaling the human model to a subject: given segment lengths change the
//! joint centres and nothing else; without them the model is unchanged; the
//! lengths of an OpenSim model and of marker trials (the shared walking
//! trial, and markers of the model itself, static and moving).

use humdyn::algorithms::forward_kinematics;
use humdyn::human::scaling::{
    HipRegression, compare_with_tables, lengths_from_markers, lengths_from_markers_with, lengths_from_osim,
};
use humdyn::human::{
    HumanError, HumanOptions, InertiaModel, SegmentLengths, Sex, ThreeDof, human, standing_stature, table_lengths,
};
use humdyn::io::trc::Trc;
use humdyn::model::Model;
use humdyn::motion::Markers;
use nalgebra::Vector3;
use std::path::PathBuf;

mod common;

fn spec_text(m: &Model) -> String {
    humdyn::io::model_file::spec_to_string(m.spec()).unwrap()
}

fn body(m: &Model, name: &str) -> usize {
    m.body_index(name).unwrap_or_else(|| panic!("no body {name}"))
}

/// The joint placement's translation of body `name` (its proximal joint
/// centre in the parent's frame).
fn joint_offset(m: &Model, name: &str) -> Vector3<f64> {
    m.joint_placements()[body(m, name)].trans
}

/// World positions of every frame (bodies, sites) at `q`.
fn frame_positions(m: &Model, q: &[f64]) -> impl Fn(&str) -> Vector3<f64> {
    let mut data = m.data();
    forward_kinematics(m, &mut data, q).unwrap();
    let placed: Vec<(String, Vector3<f64>)> =
        m.frames().iter().map(|f| (f.name.clone(), (*data.placement(f.body) * f.placement).trans)).collect();
    move |name: &str| placed.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no frame {name}")).1
}

fn some_lengths() -> SegmentLengths {
    SegmentLengths {
        thigh: Some(0.47),
        shank: Some(0.41),
        foot: Some(0.29),
        ankle_height: Some(0.082),
        hip_separation: Some(0.19),
        heel_behind_ankle: Some(0.071),
        trunk: Some(0.55),
        upper_arm: Some(0.31),
        forearm: Some(0.255),
    }
}

#[test]
fn default_lengths_leave_the_model_unchanged() {
    // the shipped model file was written before the lengths existed
    let shipped = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/human.toml");
    let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
    assert!(o.lengths.is_empty());
    o.lengths = SegmentLengths::default();
    let m = human(&o).unwrap();
    assert_eq!(spec_text(&m), std::fs::read_to_string(shipped).unwrap(), "bit for bit the shipped model");
    assert_eq!(m.spec().name, "human_male_1.75m_70kg");
    // every length given at its table value: the same body to rounding
    for (h, mass, sex, variant) in
        [(1.75, 70.0, Sex::Male, 0), (1.62, 55.0, Sex::Female, 1), (1.95, 102.0, Sex::Male, 2)]
    {
        let mut o = HumanOptions::new(h, mass, sex);
        if variant == 1 {
            o.three_dof = ThreeDof::Euler;
            o.rigid_spine = true;
        }
        if variant == 2 {
            o.inertia = InertiaModel::Ellipsoids;
        }
        let plain = human(&o).unwrap();
        o.lengths = table_lengths(h, sex);
        let same = human(&o).unwrap();
        assert_eq!(same.spec().name, format!("{}_scaled", plain.spec().name));
        for (a, b) in plain.joint_placements().iter().zip(same.joint_placements()) {
            assert!((a.trans - b.trans).norm() < 1e-12 && (a.rot - b.rot).norm() < 1e-12);
        }
        for (a, b) in plain.inertias().iter().zip(same.inertias()) {
            assert!((a.mass() - b.mass()).abs() < 1e-12 * mass);
            assert!((a.com() - b.com()).norm() < 1e-12);
            assert!((a.inertia_about_com() - b.inertia_about_com()).norm() < 1e-12);
        }
        for (a, b) in plain.frames().iter().zip(same.frames()) {
            assert_eq!(a.name, b.name);
            assert!((a.placement.trans - b.placement.trans).norm() < 1e-12, "{}", a.name);
        }
        assert!((standing_stature(&o).unwrap() - h).abs() < 1e-12);
    }
}

#[test]
fn given_lengths_are_the_joint_centre_distances() {
    let (h, sex) = (1.80, Sex::Male);
    let mut o = HumanOptions::new(h, 72.6, sex);
    let table = table_lengths(h, sex);
    let default = human(&o).unwrap();
    let l = some_lengths();
    o.lengths = l;
    let m = human(&o).unwrap();
    let close = |a: f64, b: f64, what: &str| assert!((a - b).abs() < 1e-12, "{what}: {a} vs {b}");
    for s in ["r", "l"] {
        close(joint_offset(&m, &format!("calf_{s}")).norm(), l.thigh.unwrap(), "thigh");
        close(joint_offset(&m, &format!("foot_{s}")).norm(), l.shank.unwrap(), "shank");
        close(joint_offset(&m, &format!("forearm_{s}")).norm(), l.upper_arm.unwrap(), "upper arm");
        close(joint_offset(&m, &format!("hand_{s}")).norm(), l.forearm.unwrap(), "forearm");
    }
    close((joint_offset(&m, "thigh_r") - joint_offset(&m, "thigh_l")).norm(), l.hip_separation.unwrap(), "hips");
    // the standing pose
    let q = m.pose("standing").unwrap();
    let at = frame_positions(&m, q);
    for s in ["r", "l"] {
        let (ankle, heel, toe) = (at(&format!("foot_{s}")), at(&format!("heel_{s}")), at(&format!("toe_{s}")));
        close(ankle.z, l.ankle_height.unwrap(), "ankle height");
        close(heel.z, 0.0, "heel on the floor");
        close(toe.z, 0.0, "toe on the floor");
        close(at(&format!("met1_{s}")).z, 0.0, "first metatarsal head on the floor");
        close(ankle.x - heel.x, l.heel_behind_ankle.unwrap(), "heel behind the ankle");
        close(toe.x - heel.x, l.foot.unwrap(), "foot");
        close((at(&format!("calf_{s}")) - at(&format!("thigh_{s}"))).norm(), l.thigh.unwrap(), "thigh, standing");
        close((ankle - at(&format!("calf_{s}"))).norm(), l.shank.unwrap(), "shank, standing");
    }
    // trunk: mid-hip (the pelvis origin) to C7 (the neck's origin)
    close(at("neck").z - at("pelvis").z, l.trunk.unwrap(), "trunk");
    // the head is unchanged, and rests on the new trunk
    let head_top = |m: &Model, q: &[f64]| {
        let hi = body(m, "head");
        let shape = m.shapes().iter().find(|s| s.body == hi).unwrap();
        frame_positions(m, q)("head").z + shape.placement.trans.z + shape.geometry.extents().z
    };
    let stature = standing_stature(&o).unwrap();
    let legs = |t: &SegmentLengths| t.ankle_height.unwrap() + t.shank.unwrap() + t.thigh.unwrap();
    let expected = h + (legs(&l) - legs(&table)) + (l.trunk.unwrap() - table.trunk.unwrap());
    close(stature, expected, "stature");
    close(head_top(&m, q), stature, "the vertex at the stature");
    let q0 = default.pose("standing").unwrap();
    let head_length = |m: &Model, q: &[f64]| head_top(m, q) - frame_positions(m, q)("neck").z;
    close(head_length(&m, q), head_length(&default, q0), "head and neck length");
    // the shoulders keep their fraction of the trunk above the mid-hip point
    let at0 = frame_positions(&default, q0);
    let frac = |f: &dyn Fn(&str) -> Vector3<f64>| (f("upper_arm_r").z - f("pelvis").z) / (f("neck").z - f("pelvis").z);
    close(frac(&at), frac(&at0), "shoulder height in the trunk");
    println!("stature with the given lengths: {stature:.4} m (table {h} m)");
}

#[test]
fn masses_stay_and_inertias_follow_the_lengths() {
    for sex in [Sex::Male, Sex::Female] {
        let mut o = HumanOptions::new(1.80, 72.6, sex);
        let default = human(&o).unwrap();
        let t = table_lengths(1.80, sex);
        o.lengths = some_lengths();
        let m = human(&o).unwrap();
        assert_eq!(m.total_mass(), 72.6, "the masses sum to the body mass exactly");
        for (k, (a, b)) in default.inertias().iter().zip(m.inertias()).enumerate() {
            assert_eq!(a.mass(), b.mass(), "{}: de Leva's fraction of the body mass", m.body_names()[k]);
        }
        let tab = if sex == Sex::Male { humdyn::human::deleva::MALE } else { humdyn::human::deleva::FEMALE };
        for (name, p, l, l0) in [
            ("thigh_r", tab.thigh, o.lengths.thigh, t.thigh),
            ("calf_l", tab.shank, o.lengths.shank, t.shank),
            ("upper_arm_r", tab.upper_arm, o.lengths.upper_arm, t.upper_arm),
            ("forearm_l", tab.forearm, o.lengths.forearm, t.forearm),
        ] {
            let (l, l0) = (l.unwrap(), l0.unwrap());
            let (i, i0) = (&m.inertias()[body(&m, name)], &default.inertias()[body(&default, name)]);
            assert!((i.com().z + l * p.com_percent / 100.0).abs() < 1e-12, "{name}: mass centre at de Leva's percent");
            let ic = i.inertia_about_com();
            let r = |pc: f64| i.mass() * (pc / 100.0 * l).powi(2);
            assert!((ic[(0, 0)] - r(p.r_trans)).abs() < 1e-12, "{name}: flexion radius of gyration");
            assert!((ic[(1, 1)] - r(p.r_sag)).abs() < 1e-12);
            assert!((ic[(2, 2)] - r(p.r_long)).abs() < 1e-12);
            let ratio = ic[(0, 0)] / i0.inertia_about_com()[(0, 0)];
            assert!((ratio - (l / l0).powi(2)).abs() < 1e-12, "{name}: inertia ∝ length²");
        }
        // the foot: mass centre at de Leva's percent of the heel–toe line
        let foot = &m.inertias()[body(&m, "foot_r")];
        let at = frame_positions(&m, m.pose("standing").unwrap());
        let heel_local = m.frames()[m.frame_index("heel_r").unwrap()].placement.trans;
        let along = foot.com().z - heel_local.z;
        assert!((along - 0.29 * tab.foot.com_percent / 100.0).abs() < 1e-12, "foot mass centre {along}");
        assert!(at("heel_r").z.abs() < 1e-12);
    }
}

#[test]
fn implausible_lengths_are_errors_naming_the_field() {
    let t = table_lengths(1.80, Sex::Male);
    for (field, table) in t.entries() {
        let table = table.unwrap();
        for bad in [-0.1, 0.0, f64::NAN, f64::INFINITY, 0.25 * table, 2.5 * table] {
            let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
            *o.lengths.field_mut(field).unwrap() = Some(bad);
            let e = human(&o).unwrap_err();
            match &e {
                HumanError::Length { field: f, value, min, max, .. } => {
                    assert_eq!(*f, field);
                    assert!(value.to_bits() == bad.to_bits());
                    assert!((min - 0.3 * table).abs() < 1e-15 && *max <= 2.0 * table + 1e-15);
                }
                other => panic!("{field} = {bad}: {other:?}"),
            }
            let text = e.to_string();
            assert!(text.contains(&format!("lengths.{field}")) && text.contains(&format!("{bad}")), "{text}");
            assert_eq!(standing_stature(&o).unwrap_err().to_string(), text);
        }
        // the range's ends are accepted
        let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
        *o.lengths.field_mut(field).unwrap() =
            Some(if field == "heel_behind_ankle" { 0.3 * table } else { 2.0 * table });
        assert!(human(&o).is_ok(), "{field}");
    }
    // the ankle stays within the foot's rear half
    let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
    o.lengths.foot = Some(0.2);
    o.lengths.heel_behind_ankle = Some(0.101);
    let e = human(&o).unwrap_err();
    assert!(matches!(e, HumanError::Length { field: "heel_behind_ankle", max, .. } if max == 0.1), "{e}");
    println!("{e}");
}

/// A file of the shared walking trial, `None` (skipped) when the trial is
/// absent outside CI; see `common::data_dir`.
fn shared(file: &str) -> Option<PathBuf> {
    common::data_dir().map(|d| d.join(file))
}

/// The knee's spline translation of subject01.osim at knee angle 0: the
/// SimmSpline (Forsythe–Malcolm–Moler) through the file's knots, evaluated
/// outside humdyn (Python, the algorithm of FMM's `SPLINE`/`SEVAL`), times
/// the MultiplierFunction's scale 1.14724. Linear interpolation between the
/// knots either side of 0 gives −0.0040983 and −0.3959000: within 0.5 mm.
const KNEE_X0: f64 = -0.004499856517536013;
const KNEE_Y0: f64 = -0.39582069644835033;
const KNEE_SCALE: f64 = 1.14724;

fn subject01_lengths() -> Option<SegmentLengths> {
    let osim = humdyn::io::osim::parse_file(&shared("subject01.osim")?).unwrap();
    Some(lengths_from_osim(&osim.model).unwrap().0)
}

#[test]
fn lengths_of_the_subject01_opensim_model() {
    let Some(path) = shared("subject01.osim") else { return };
    let osim = humdyn::io::osim::parse_file(&path).unwrap();
    let (l, notes) = lengths_from_osim(&osim.model).unwrap();
    println!("subject01.osim:");
    for n in &notes {
        println!("  {n}");
    }
    println!("{}", compare_with_tables(&l, 1.80, Sex::Male));
    let close = |a: Option<f64>, b: f64, what: &str| {
        let a = a.unwrap_or_else(|| panic!("{what} not derived"));
        assert!((a - b).abs() < 1e-12, "{what}: {a} vs {b} from the file");
    };
    // by hand from the file: the knee's translation at 0; the ankle's
    // <translation>0 -0.425065 0</translation> in tibia; the hips at
    // z = ±0.0855524 in pelvis; pelvis_ty's default 1.015 above the ground
    let (kx, ky) = (KNEE_X0 * KNEE_SCALE, KNEE_Y0 * KNEE_SCALE);
    assert!((KNEE_X0 - -0.0040983).abs() < 5e-4 && (KNEE_Y0 - -0.3959).abs() < 5e-4);
    close(l.thigh, kx.hypot(ky), "thigh");
    close(l.shank, 0.425065, "shank");
    close(l.hip_separation, 2.0 * 0.0855524, "hip separation");
    close(l.ankle_height, 1.015 - 0.0677247 + ky - 0.425065, "ankle height");
    // heel and toe-tip markers on calcn; the ankle (talus origin) is at
    // minus the subtalar offset in calcn
    let foot = |heel: Vector3<f64>, toe: Vector3<f64>, ankle: Vector3<f64>| {
        let d = toe - heel;
        (d.norm(), (ankle - heel).dot(&d.normalize()))
    };
    let (fr, hr) = foot(
        Vector3::new(-0.0204819, 0.0172884, -0.00503735),
        Vector3::new(0.270734, 0.00315005, -0.000612297),
        -Vector3::new(-0.0543288, -0.0467315, 0.00882272),
    );
    let (fl, hl) = foot(
        Vector3::new(-0.0226192, 0.0268643, 0.00786188),
        Vector3::new(0.260978, 0.00906907, 0.00201318),
        -Vector3::new(-0.0543288, -0.0467315, -0.00882272),
    );
    close(l.foot, (fr + fl) / 2.0, "foot");
    close(l.heel_behind_ankle, (hr + hl) / 2.0, "heel behind the ankle");
    assert_eq!((l.trunk, l.upper_arm, l.forearm), (None, None, None), "gait10dof has no C7 marker and no arms");
    assert!(notes.iter().any(|n| n.contains("no arms")));
    assert!(notes.iter().any(|n| n.starts_with("trunk: not derived")));
    // the subject's model, built
    let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
    o.lengths = l;
    let m = human(&o).unwrap();
    assert!((joint_offset(&m, "calf_r").norm() - l.thigh.unwrap()).abs() < 1e-12);
    println!("the human model with these lengths stands {:.4} m tall", standing_stature(&o).unwrap());
}

fn walk_trial() -> Option<Trc> {
    Some(humdyn::io::trc::read_file(&shared("subject01_walk.trc")?).unwrap())
}

#[test]
fn lengths_of_the_subject01_walking_trial() {
    let Some(trc) = walk_trial() else { return };
    let Some(osim) = subject01_lengths() else { return };
    let (l, notes) = lengths_from_markers(&trc.markers).unwrap();
    println!("subject01_walk.trc (a walking trial, not a static one):");
    for n in &notes {
        println!("  {n}");
    }
    println!("{}", compare_with_tables(&l, 1.80, Sex::Male));
    println!("next to subject01.osim:\n{}", compare_side_by_side(&l, &osim, ["markers", "osim"]));
    assert!(notes.iter().any(|n| n.starts_with("movement trial")));
    assert!(notes.iter().any(|n| n.starts_with("vertical: +y")));
    // the pelvis is rigid: its width from the mean positions is the mean width
    let mean = |n: &str| trc.markers.mean_position(n).unwrap();
    let width = (mean("R.ASIS") - mean("L.ASIS")).norm();
    assert!((width - 0.2611).abs() < 1e-3, "ASIS width {width}");
    // ... and the subject's: the .osim's ASIS markers are 0.2622 m apart
    let osim_width: f64 =
        (Vector3::new(0.0228989, 0.0358624, 0.130116) - Vector3::new(0.0291329, 0.0276591, -0.131894)).norm();
    assert!((width - osim_width).abs() < 2e-3);
    let within = |a: Option<f64>, b: Option<f64>, tol: f64, what: &str| {
        let (a, b) = (a.unwrap_or_else(|| panic!("{what}: not from the markers")), b.unwrap());
        assert!((a - b).abs() < tol, "{what}: markers {a:.4}, osim {b:.4} (tolerance {tol})");
    };
    // Harrington's hips are wider than the generic model's scaled pelvis
    // (0.187 vs 0.171 m); the functional knee axis gives the thigh to 5 mm;
    // heel to toe tip on the shoe to 6 mm (the toes bend in push-off)
    within(l.hip_separation, osim.hip_separation, 0.020, "hip separation");
    within(l.thigh, osim.thigh, 0.008, "thigh");
    within(l.foot, osim.foot, 0.010, "foot");
    // walking moves the ankle too little for a functional axis, and the
    // trial has no malleolus markers: no shank, heel position nor ankle height
    assert_eq!((l.shank, l.heel_behind_ankle, l.ankle_height, l.trunk), (None, None, None, None));
    assert!(notes.iter().any(|n| n.contains("ankle_r: no functional axis: too little rotation")));
    // arms (gait10dof has none): within 0.8–1.2 of de Leva's for 1.80 m
    let t = table_lengths(1.80, Sex::Male);
    for (v, t, what) in [(l.upper_arm, t.upper_arm, "upper arm"), (l.forearm, t.forearm, "forearm")] {
        let r = v.unwrap() / t.unwrap();
        assert!((0.8..1.2).contains(&r), "{what}: {r} of the table");
    }
    // the model built from both sources
    let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
    o.lengths = l.or(osim);
    assert_eq!(o.lengths.thigh, l.thigh);
    assert_eq!(o.lengths.shank, osim.shank);
    human(&o).unwrap();
}

fn compare_side_by_side(a: &SegmentLengths, b: &SegmentLengths, [ha, hb]: [&str; 2]) -> String {
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4}"));
    let mut out = format!("{:<18} {:>9} {:>9}\n", "length (m)", ha, hb);
    for ((n, x), (_, y)) in a.entries().into_iter().zip(b.entries()) {
        out += &format!("{n:<18} {:>9} {:>9}\n", f(x), f(y));
    }
    out
}

/// A trial made of the model's own sites (renamed by `rename`) and of
/// extra points fixed in its bodies, over poses `qs`.
fn synthetic_trial(
    m: &Model,
    qs: &[Vec<f64>],
    sites: &[(&str, &str)],
    extra: &[(&str, &str, Vector3<f64>)],
) -> Markers {
    let mut names = vec![];
    let mut frames = vec![];
    for (k, q) in qs.iter().enumerate() {
        let mut data = m.data();
        forward_kinematics(m, &mut data, q).unwrap();
        let mut row = vec![];
        for (site, rename) in sites {
            let f = &m.frames()[m.frame_index(site).unwrap_or_else(|| panic!("no site {site}"))];
            row.push((*data.placement(f.body) * f.placement).trans);
            if k == 0 {
                names.push(rename.to_string());
            }
        }
        for (body_name, marker, local) in extra {
            row.push(data.placement(body(m, body_name)).act_point(local));
            if k == 0 {
                names.push(marker.to_string());
            }
        }
        frames.push(row);
    }
    let n = frames.len();
    Markers { names, times: (0..n).map(|f| f as f64 / 100.0).collect(), frames }
}

#[test]
fn the_models_own_markers_give_back_its_lengths() {
    let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
    o.lengths = some_lengths();
    let l = o.lengths;
    let m = human(&o).unwrap();
    let q = m.pose("standing").unwrap().to_vec();
    // Plug-in Gait's names, OpenSim's and ISB's mixed, in any case
    let sites = [
        ("RASI", "R.ASIS"),
        ("LASI", "lasi"),
        ("SACR", "V.Sacral"),
        ("RKNE", "RKNE"),
        ("FME_r", "R_Knee_Med"),
        ("LKNE", "L.Knee.Lat"),
        ("FME_l", "l.knee.med"),
        ("RANK", "R.Ankle.Lat"),
        ("TAM_r", "RMED"),
        ("LANK", "LANK"),
        ("TAM_l", "Left_Ankle_Med"),
        ("heel_r", "R.Heel"),
        ("toe_r", "R.Toe.Tip"),
        ("LHEE", "LHEE"),
        ("LTOE", "LTOE"),
        ("C7", "C7"),
        ("RSHO", "R.Acromium"),
        ("RELB", "R.Elbow"),
        ("HME_r", "R.Elbow.Med"),
        ("RWRA", "RWRA"),
        ("RWRB", "RWRB"),
        ("LSHO", "LSHO"),
        ("LELB", "LELB"),
        ("HME_l", "HME_l"),
        ("LWRA", "L.Wrist.Lat"),
        ("LWRB", "L.Wrist.Med"),
    ];
    let trc = synthetic_trial(&m, &[q.clone(), q.clone()], &sites, &[]);
    let (b, notes) = lengths_from_markers_with(&trc, HipRegression::Bell1990).unwrap();
    for n in &notes {
        println!("  {n}");
    }
    println!("{}", compare_side_by_side(&b, &l, ["markers", "given"]));
    assert!(notes.iter().any(|n| n.starts_with("static trial")));
    let within = |a: Option<f64>, b: Option<f64>, tol: f64, what: &str| {
        let (a, b) = (a.unwrap_or_else(|| panic!("{what} not derived")), b.unwrap());
        assert!((a - b).abs() < tol, "{what}: from the markers {a}, given {b}");
    };
    // the model places its ASIS and sacrum by Bell's ratios: the hip
    // centres come back laterally exact, and within 2 mm vertically (the
    // ASIS–sacrum plane is tilted 1.7° in the model)
    within(b.hip_separation, l.hip_separation, 1e-12, "hip separation");
    within(b.thigh, l.thigh, 2e-3, "thigh");
    within(b.trunk, l.trunk, 2e-3, "trunk");
    within(b.shank, l.shank, 1e-5, "shank (malleoli 1 mm off centre)");
    within(b.ankle_height, l.ankle_height, 1e-12, "ankle height");
    // right: heel and toe tip on the floor; left: Plug-in Gait's LTOE at
    // 70 % of the foot, 2 % of stature up like LHEE, 1 cm medial
    within(b.foot, l.foot, 1e-3, "foot");
    within(b.heel_behind_ankle, l.heel_behind_ankle, 2e-4, "heel behind the ankle");
    within(b.forearm, l.forearm, 1e-12, "forearm");
    // Rab's shoulder centre (17 % of the acromion–elbow distance down) is
    // 9 mm higher than the model's (0.0295 H below the acromion)
    within(b.upper_arm, l.upper_arm, 0.01, "upper arm");
    // Harrington's hips: 1 mm wider, 11 mm lower than Bell's here
    let (hz, _) = lengths_from_markers(&trc).unwrap();
    within(hz.hip_separation, l.hip_separation, 2e-3, "hip separation, Harrington");
    within(hz.thigh, l.thigh, 0.015, "thigh, Harrington");
    // and the lengths build the model back
    let mut back = HumanOptions::new(1.80, 72.6, Sex::Male);
    back.lengths = b;
    let mb = human(&back).unwrap();
    assert!((joint_offset(&mb, "foot_r").norm() - l.shank.unwrap()).abs() < 1e-5);
    // no usable markers: an error listing the trial's
    let none = synthetic_trial(&m, &[q], &[("RFHD", "RFHD"), ("STRN", "STRN")], &[]);
    let e = lengths_from_markers(&none).unwrap_err();
    assert!(e.to_string().contains("RFHD"), "{e}");
}

#[test]
fn functional_knee_and_ankle_axes_of_a_moving_model() {
    let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
    o.three_dof = ThreeDof::Euler;
    o.lengths = SegmentLengths { thigh: Some(0.45), shank: Some(0.43), ..Default::default() };
    let m = human(&o).unwrap();
    let standing = m.pose("standing").unwrap().to_vec();
    // hip flexion ±30°, knee 0–60°, ankle ±25°, out of phase
    let qs: Vec<Vec<f64>> = (0..80)
        .map(|k| {
            let t = k as f64 / 80.0 * 2.0 * std::f64::consts::PI;
            let mut q = standing.clone();
            for (s, phase) in [("r", 0.0), ("l", 1.3)] {
                q[m.idx_q(body(&m, &format!("thigh_{s}")))] = -0.5 * (t + phase).sin();
                q[m.idx_q(body(&m, &format!("calf_{s}")))] = 0.5 * (1.0 - (t + phase + 0.7).cos());
                q[m.idx_q(body(&m, &format!("foot_{s}")))] = 0.45 * (2.0 * t + phase).sin();
            }
            q
        })
        .collect();
    let mut extra = vec![];
    let names: Vec<(String, String, Vector3<f64>)> = ["R", "L"]
        .iter()
        .flat_map(|side| {
            let x = if *side == "R" { -1.0 } else { 1.0 };
            let s = side.to_lowercase();
            [
                (format!("thigh_{s}"), format!("{side}.Thigh.Upper"), Vector3::new(0.07 * x, 0.0, -0.18)),
                (format!("thigh_{s}"), format!("{side}.Thigh.Front"), Vector3::new(0.02 * x, -0.07, -0.27)),
                (format!("thigh_{s}"), format!("{side}.Thigh.Rear"), Vector3::new(0.06 * x, 0.05, -0.33)),
                (format!("calf_{s}"), format!("{side}.Shank.Upper"), Vector3::new(0.06 * x, 0.0, -0.08)),
                (format!("calf_{s}"), format!("{side}.Shank.Front"), Vector3::new(0.01 * x, -0.05, -0.14)),
                (format!("calf_{s}"), format!("{side}.Shank.Rear"), Vector3::new(0.05 * x, 0.04, -0.24)),
                (format!("foot_{s}"), format!("{side}.Midfoot.Sup"), Vector3::new(0.0, 0.05, 0.06)),
                (format!("foot_{s}"), format!("{side}.Midfoot.Lat"), Vector3::new(0.04 * x, 0.02, 0.05)),
            ]
        })
        .collect();
    for (b, n, p) in &names {
        extra.push((b.as_str(), n.as_str(), *p));
    }
    let base = [
        ("RASI", "RASI"),
        ("LASI", "LASI"),
        ("SACR", "SACR"),
        ("RHEE", "RHEE"),
        ("LHEE", "LHEE"),
        ("toe_r", "RTT"),
        ("toe_l", "LTT"),
    ];
    let with_markers: Vec<(&str, &str)> = base
        .iter()
        .copied()
        .chain([("RKNE", "RKNE"), ("FME_r", "RKNEMED"), ("LKNE", "LKNE"), ("FME_l", "LKNEMED")])
        .chain([("RANK", "RANK"), ("TAM_r", "RMED"), ("LANK", "LANK"), ("TAM_l", "LMED")])
        .collect();
    let functional = synthetic_trial(&m, &qs, &base, &extra);
    let marked = synthetic_trial(&m, &qs, &with_markers, &extra);
    let (f, notes) = lengths_from_markers_with(&functional, HipRegression::Bell1990).unwrap();
    for n in &notes {
        println!("  {n}");
    }
    let (k, _) = lengths_from_markers_with(&marked, HipRegression::Bell1990).unwrap();
    println!("{}", compare_side_by_side(&f, &k, ["axes", "markers"]));
    assert!(notes.iter().any(|n| n.starts_with("movement trial")));
    assert!(notes.iter().any(|n| n.starts_with("knee_r: functional axis")));
    assert!(notes.iter().any(|n| n.starts_with("ankle_l: functional axis")));
    // the axes pass through the model's knee and ankle centres: the same
    // lengths as from the epicondyle and malleolus markers
    let within = |a: Option<f64>, b: Option<f64>, tol: f64, what: &str| {
        let (a, b) = (a.unwrap(), b.unwrap());
        assert!((a - b).abs() < tol, "{what}: {a} vs {b}");
    };
    within(f.thigh, k.thigh, 1e-6, "thigh, functional vs markers");
    within(f.shank, k.shank, 1e-5, "shank, functional vs markers");
    within(f.heel_behind_ankle, k.heel_behind_ankle, 1e-4, "heel, functional vs markers (malleoli 2 mm lateral)");
    within(f.shank, o.lengths.shank, 2e-5, "shank");
    within(f.thigh, o.lengths.thigh, 2e-3, "thigh (Bell's hip centre)");
    // a movement trial gives no ankle height
    assert_eq!(k.ankle_height, None);
}

/// (kind, name, parent, child, offset in the parent, coordinate).
type OsimJoint<'a> = (&'a str, &'a str, &'a str, &'a str, [f64; 3], Option<&'a str>);

/// A small OpenSim document: `(kind, name, parent, child, offset in parent,
/// coordinate)` joints and markers on bodies.
fn osim_text(joints: &[OsimJoint], markers: &[(&str, &str, [f64; 3])]) -> String {
    let v = |p: [f64; 3]| format!("{} {} {}", p[0], p[1], p[2]);
    let mut bodies = String::new();
    let mut js = String::new();
    for (kind, name, parent, child, at, coordinate) in joints {
        bodies += &format!(
            "<Body name=\"{child}\"><mass>1</mass><mass_center>0 0 0</mass_center><inertia>0.01 0.01 0.01 0 0 0</inertia></Body>\n"
        );
        let parent_path = if *parent == "ground" { "/ground".to_string() } else { format!("/bodyset/{parent}") };
        let coords = coordinate.map_or(String::new(), |c| {
            format!("<coordinates><Coordinate name=\"{c}\"><default_value>0</default_value></Coordinate></coordinates>")
        });
        js += &format!(
            "<{kind} name=\"{name}\"><socket_parent_frame>{parent}_offset</socket_parent_frame><socket_child_frame>{child}_offset</socket_child_frame>{coords}<frames>\
             <PhysicalOffsetFrame name=\"{parent}_offset\"><socket_parent>{parent_path}</socket_parent><translation>{}</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>\
             <PhysicalOffsetFrame name=\"{child}_offset\"><socket_parent>/bodyset/{child}</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>\
             </frames></{kind}>\n",
            v(*at)
        );
    }
    let ms: String = markers
        .iter()
        .map(|(name, b, p)| {
            format!(
                "<Marker name=\"{name}\"><socket_parent_frame>/bodyset/{b}</socket_parent_frame><location>{}</location></Marker>\n",
                v(*p)
            )
        })
        .collect();
    format!(
        "<OpenSimDocument Version=\"40000\"><Model name=\"small\"><gravity>0 -9.80665 0</gravity>\
         <BodySet><objects>{bodies}</objects></BodySet><JointSet><objects>{js}</objects></JointSet>\
         <MarkerSet><objects>{ms}</objects></MarkerSet></Model></OpenSimDocument>"
    )
}

#[test]
fn lengths_of_an_opensim_model_with_arms_and_c7() {
    let mut joints = vec![("WeldJoint", "ground_pelvis", "ground", "pelvis", [0.0, 0.93, 0.0], None)];
    let mut markers = vec![("C7", "torso", [-0.09, 0.53, 0.0])];
    let legs: Vec<(String, [String; 8])> = ["r", "l"]
        .iter()
        .map(|s| {
            (
                s.to_string(),
                ["hip", "femur", "knee", "tibia", "ankle", "talus", "subtalar", "calcn"].map(|n| format!("{n}_{s}")),
            )
        })
        .collect();
    let arms: Vec<[String; 6]> = ["r", "l"]
        .iter()
        .map(|s| ["shoulder", "humerus", "elbow", "ulna", "wrist", "hand"].map(|n| format!("{n}_{s}")))
        .collect();
    for (s, n) in &legs {
        let z = if s == "r" { 0.085 } else { -0.085 };
        joints.push(("PinJoint", &n[0], "pelvis", &n[1], [-0.07, -0.07, z], Some(n[0].as_str())));
        joints.push(("PinJoint", &n[2], &n[1], &n[3], [-0.005, -0.44, 0.0], Some(n[2].as_str())));
        joints.push(("PinJoint", &n[4], &n[3], &n[5], [0.0, -0.42, 0.0], Some(n[4].as_str())));
        joints.push(("WeldJoint", &n[6], &n[5], &n[7], [-0.05, -0.045, 0.0], None));
    }
    joints.push(("WeldJoint", "back", "pelvis", "torso", [-0.1, 0.08, 0.0], None));
    for (k, n) in arms.iter().enumerate() {
        let z = if k == 0 { 0.17 } else { -0.17 };
        joints.push(("PinJoint", &n[0], "torso", &n[1], [-0.01, 0.43, z], Some(n[0].as_str())));
        joints.push(("PinJoint", &n[2], &n[1], &n[3], [0.0, -0.29, 0.0], Some(n[2].as_str())));
        joints.push(("PinJoint", &n[4], &n[3], &n[5], [0.01, -0.26, 0.0], Some(n[4].as_str())));
    }
    let osim = humdyn::io::osim::parse_str(&osim_text(&joints, &markers)).unwrap();
    let (l, notes) = lengths_from_osim(&osim.model).unwrap();
    for n in &notes {
        println!("  {n}");
    }
    let close = |a: Option<f64>, b: f64, what: &str| assert!((a.unwrap() - b).abs() < 1e-12, "{what}: {a:?} vs {b}");
    close(l.thigh, (0.005f64).hypot(0.44), "thigh");
    close(l.shank, 0.42, "shank");
    close(l.hip_separation, 0.17, "hips");
    close(l.upper_arm, 0.29, "upper arm");
    close(l.forearm, (0.01f64).hypot(0.26), "forearm");
    // C7: pelvis origin 0.93 up; mid-hip 0.07 below it; torso 0.08 above, C7 0.53 above that
    close(l.trunk, 0.07 + 0.08 + 0.53, "trunk");
    // no foot markers, no toes: no foot length; the ankle above the
    // calcaneus origin (the default pose does not stand on the ground)
    assert_eq!(l.foot, None);
    close(l.ankle_height, 0.045, "ankle above the lowest foot point");
    assert!(notes.iter().any(|n| n.contains("a lower bound")));
    markers.clear();
    // no legs at all: an error naming the bodies looked for
    let torso_only = osim_text(&[("WeldJoint", "back", "ground", "torso", [0.0, 1.0, 0.0], None)], &markers);
    let e = lengths_from_osim(&humdyn::io::osim::parse_str(&torso_only).unwrap().model).unwrap_err();
    assert!(e.to_string().contains("femur_r/l"), "{e}");
}
