//! The 17-segment human body: de Leva's table reproduced, masses, inertias,
//! standing posture, the joint limits of Tables 2–3, sites, chains,
//! variants, and the URDF export.

mod common;

use common::{random_state, rel_err, rng};
use humdyn::algorithms::{aba, center_of_mass, crba, forward_kinematics, frame_placement, gravity_torques, rnea};
use humdyn::human::deleva::{DeLeva, FEMALE, MALE};
use humdyn::human::limits::{LimitedJoint, table};
use humdyn::human::{HUMAN_BODIES, HumanOptions, InertiaModel, Sex, ThreeDof, human};
use humdyn::io::urdf::{UrdfOptions, export_string, parse_str};
use humdyn::model::JointType;
use humdyn::spatial::Inertia;
use nalgebra::Vector3;

fn options() -> Vec<HumanOptions> {
    let mut out = vec![];
    for (h, m, sex) in
        [(1.75, 70.0, Sex::Male), (1.62, 55.0, Sex::Female), (1.95, 102.0, Sex::Male), (1.80, 72.6, Sex::Female)]
    {
        out.push(HumanOptions::new(h, m, sex));
    }
    let mut v = HumanOptions::new(1.70, 65.0, Sex::Male);
    v.rigid_spine = true;
    v.revolute_elbows = true;
    v.three_dof = ThreeDof::Euler;
    v.inertia = InertiaModel::Ellipsoids;
    out.push(v);
    out
}

#[test]
fn topology_and_sizes() {
    let m = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    assert_eq!(m.nv(), 55, "paper 001's 55 degrees of freedom");
    assert_eq!(m.nbodies(), 18);
    assert_eq!(&m.body_names()[1..], &HUMAN_BODIES[..]);
    let kinds: Vec<&str> = m.joints()[1..].iter().map(|j| j.kind().type_name()).collect();
    assert_eq!(kinds.iter().filter(|&&k| k == "spring6").count(), 3);
    assert_eq!(kinds.iter().filter(|&&k| k == "spherical").count(), 9, "waist + shoulders, elbows, wrists, hips");
    assert_eq!(kinds.iter().filter(|&&k| k == "revolute").count(), 4, "knees and ankles");
    assert_eq!(m.joint(1).kind().type_name(), "free");
    assert!(m.joint_index("knee_r").is_some());
    // the waist's rotational spring-damper, the spine's six-dof springs
    let waist = m.joint(m.joint_index("waist").unwrap());
    assert_eq!(waist.spring().unwrap().stiffness.len(), 3);
    assert!(waist.damping().iter().all(|&d| d > 0.0));
    // variants
    let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
    o.rigid_spine = true;
    assert_eq!(human(&o).unwrap().nv(), 37);
    o.revolute_elbows = true;
    assert_eq!(human(&o).unwrap().nv(), 33);
    o.three_dof = ThreeDof::Euler;
    let e = human(&o).unwrap();
    assert_eq!(e.nv(), 33);
    assert!(e.joints()[1..].iter().all(|j| !matches!(j.kind(), JointType::Spherical)));
    // bad input
    assert!(human(&HumanOptions::new(0.2, 70.0, Sex::Male)).is_err());
    assert!(human(&HumanOptions::new(1.7, f64::NAN, Sex::Male)).is_err());
}

#[test]
fn de_leva_table_is_reproduced() {
    for (sex, t) in [(Sex::Male, &MALE), (Sex::Female, &FEMALE)] {
        // the reference subject: lengths and masses as printed
        let h = t.stature_mm / 1000.0;
        let m = human(&HumanOptions::new(h, t.mass_kg, sex)).unwrap();
        let total = t.total_mass_percent();
        let mass = |name: &str| m.inertias()[m.body_index(name).unwrap()].mass();
        let check = |name: &str, percent: f64| {
            let expected = t.mass_kg * percent / total;
            assert!((mass(name) - expected).abs() < 1e-12, "{sex:?} {name}: {} kg, table {expected}", mass(name));
        };
        check("thigh_r", t.thigh.mass_percent);
        check("calf_l", t.shank.mass_percent);
        check("foot_r", t.foot.mass_percent);
        check("upper_arm_l", t.upper_arm.mass_percent);
        check("forearm_r", t.forearm.mass_percent);
        check("hand_l", t.hand.mass_percent);
        check("pelvis", t.lower_trunk.mass_percent);
        check("lower_torso", t.middle_trunk.mass_percent);
        check("upper_torso", t.upper_trunk.mass_percent);
        assert!((mass("head") + mass("neck") - t.mass_kg * t.head.mass_percent / total).abs() < 1e-12);
        // a limb: length, mass centre and radii exactly as printed
        let thigh = &m.inertias()[m.body_index("thigh_r").unwrap()];
        let l = t.thigh.length_mm / 1000.0;
        let knee = m.joint_placements()[m.body_index("calf_r").unwrap()].trans;
        assert!((knee.norm() - l).abs() < 1e-12, "thigh length");
        assert!((thigh.com().z + l * t.thigh.com_percent / 100.0).abs() < 1e-12, "thigh mass centre");
        let ic = thigh.inertia_about_com();
        let r = |frac: f64| thigh.mass() * (frac / 100.0 * l).powi(2);
        assert!((ic[(0, 0)] - r(t.thigh.r_trans)).abs() < 1e-12, "flexion axis uses r_trans");
        assert!((ic[(1, 1)] - r(t.thigh.r_sag)).abs() < 1e-12, "ab/adduction axis uses r_sag");
        assert!((ic[(2, 2)] - r(t.thigh.r_long)).abs() < 1e-12);
        // head and neck together: de Leva's VERT–CERV mass centre and moments
        head_and_neck_match(&m, t);
    }
}

fn head_and_neck_match(m: &humdyn::model::Model, t: &DeLeva) {
    let (hi, ni) = (m.body_index("head").unwrap(), m.body_index("neck").unwrap());
    let head = m.inertias()[hi].transformed(&m.joint_placements()[hi]);
    let both = head + m.inertias()[ni];
    // in the neck frame: the segment runs from C7 (origin) up to the vertex
    // the model's head-and-neck length: from C7 up to the vertex
    let head_shape = m.shapes().iter().find(|s| s.body == hi).unwrap();
    let l = m.joint_placements()[hi].trans.z + head_shape.placement.trans.z + head_shape.geometry.extents().z;
    let com = both.com();
    assert!((com.z - (l - l * t.head.com_percent / 100.0)).abs() < 1e-12, "head+neck mass centre {}", com.z);
    let ic = both.inertia_about_com();
    let mm = both.mass();
    assert!((ic[(0, 0)] - mm * (t.head.r_trans / 100.0 * l).powi(2)).abs() < 1e-12);
    assert!((ic[(1, 1)] - mm * (t.head.r_sag / 100.0 * l).powi(2)).abs() < 1e-12);
    assert!((ic[(2, 2)] - mm * (t.head.r_long / 100.0 * l).powi(2)).abs() < 1e-12);
}

#[test]
fn masses_inertias_and_standing_posture() {
    for o in options() {
        let m = human(&o).unwrap();
        let total = m.total_mass();
        if o.rigid_spine {
            // welded segments are summed into their host first
            assert!((total - o.mass).abs() < 1e-12 * o.mass, "{o:?}: masses sum to {total}");
        } else {
            assert_eq!(total, o.mass, "{o:?}: the masses sum to the body mass exactly");
        }
        for (k, i) in m.inertias().iter().enumerate().skip(1) {
            let ok: Inertia = *i;
            assert!(ok.check_physical().is_ok(), "{}: {:?}", m.body_names()[k], ok.check_physical());
            assert!(i.inertia_about_com().symmetric_eigenvalues().min() > 0.0, "positive definite");
        }
        // standing: mass centre between 0.54 and 0.58 of stature, feet flat on the floor
        let q = m.pose("standing").unwrap();
        let mut data = m.data();
        let c = center_of_mass(&m, &mut data, q).unwrap();
        let ratio = c.z / o.height;
        assert!((0.54..=0.58).contains(&ratio), "{o:?}: CoM at {ratio} of stature");
        assert!(c.x.abs() < 0.05 && c.y.abs() < 1e-12, "CoM over the feet: {c:?}");
        for site in ["heel_r", "toe_r", "met1_l", "met5_l"] {
            let f = m.frame_index(site).unwrap();
            let p = frame_placement(&m, &mut data, q, f).unwrap().trans;
            assert!(p.z.abs() < 1e-12, "{site} on the floor: {p:?}");
        }
        let heel = frame_placement(&m, &mut data, q, m.frame_index("heel_r").unwrap()).unwrap().trans;
        let toe = frame_placement(&m, &mut data, q, m.frame_index("toe_r").unwrap()).unwrap().trans;
        assert!(toe.x > heel.x + 0.1, "the person faces +x");
        let lasi = frame_placement(&m, &mut data, q, m.frame_index("LASI").unwrap()).unwrap().trans;
        assert!(lasi.y > 0.0 && lasi.x > 0.0, "left is +y, front is +x");
        // segment lengths: the limbs are de Leva's stature fractions
        let t = if o.sex == Sex::Male { &MALE } else { &FEMALE };
        for (body, p) in
            [("calf_r", &t.thigh), ("foot_r", &t.shank), ("forearm_l", &t.upper_arm), ("hand_r", &t.forearm)]
        {
            let l = m.joint_placements()[m.body_index(body).unwrap()].trans.norm();
            let expected = p.length_mm / t.stature_mm * o.height;
            assert!((l - expected).abs() < 1e-12, "{body}'s parent: {l} vs {expected}");
        }
        // the vertex at the stature: the highest point of the segment ellipsoids
        forward_kinematics(&m, &mut data, q).unwrap();
        let top = m
            .shapes()
            .iter()
            .map(|s| {
                let x = data.placement(s.body) * &s.placement;
                let e = s.geometry.extents();
                x.trans.z + (0..3).map(|k| (x.rot[(2, k)] * e[k]).powi(2)).sum::<f64>().sqrt()
            })
            .fold(f64::MIN, f64::max);
        assert!((top - o.height).abs() < 1e-9, "vertex at {top} for stature {}", o.height);
    }
}

#[test]
fn every_table_limit_is_present_with_its_axis_and_sign() {
    let m = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let joints = [
        (LimitedJoint::Hip, "hip"),
        (LimitedJoint::Knee, "knee"),
        (LimitedJoint::Ankle, "ankle"),
        (LimitedJoint::Shoulder, "shoulder"),
        (LimitedJoint::Elbow, "elbow"),
        (LimitedJoint::Wrist, "wrist"),
    ];
    let deg = |x: f64| x.to_radians();
    for (lj, base) in joints {
        for (side, mirror) in [("r", false), ("l", true)] {
            let j = m.joint(m.joint_index(&format!("{base}_{side}")).unwrap());
            let limits = j.axis_limits();
            for t in table(lj) {
                let axis = humdyn::spatial::rotation::Axis::from_index(t.axis).unit::<f64>();
                let l = limits
                    .iter()
                    .find(|l| l.axis == axis)
                    .unwrap_or_else(|| panic!("{base}_{side}: no limit about {}", t.axis));
                let (min, max) = if mirror && t.axis > 0 { (-t.max_deg, -t.min_deg) } else { (t.min_deg, t.max_deg) };
                assert!(
                    (l.min - deg(min)).abs() < 1e-12 && (l.max - deg(max)).abs() < 1e-12,
                    "{base}_{side} {}",
                    t.symbol
                );
            }
            assert_eq!(limits.len(), table(lj).len(), "{base}_{side}: no other limits");
        }
    }
    for (lj, name) in [(LimitedJoint::HeadNeck, "head_neck"), (LimitedJoint::UpperLowerTorso, "upper_lower_torso")] {
        let j = m.joint(m.joint_index(name).unwrap());
        assert_eq!(j.axis_limits().len(), table(lj).len(), "{name}");
    }
    // the readings of the seed notes
    let sh = table(LimitedJoint::Shoulder);
    assert_eq!((sh[0].symbol, sh[0].min_deg, sh[0].max_deg), ("φ_H", -100.0, 50.0));
    assert_eq!(table(LimitedJoint::Elbow)[0].min_deg, -145.0);
    // hip flexion is negative: a flexed hip moves the knee forward
    let q = m.pose("standing").unwrap().to_vec();
    let mut data = m.data();
    let hip = m.joint_index("hip_r").unwrap();
    let mut flexed = q.clone();
    let iq = m.idx_q(hip);
    let rot = humdyn::spatial::rotation::exp_so3(&Vector3::new(-0.5, 0.0, 0.0));
    flexed[iq..iq + 4].copy_from_slice(&[rot.w, rot.i, rot.j, rot.k]);
    let knee_f = m.frame_index("calf_r").unwrap();
    let before = frame_placement(&m, &mut data, &q, knee_f).unwrap().trans;
    let after = frame_placement(&m, &mut data, &flexed, knee_f).unwrap().trans;
    assert!(after.x > before.x + 0.1, "hip flexion (negative about X) moves the knee forward");
    assert!((j_angles(&m, hip, &flexed)[0] + 0.5).abs() < 1e-12);
}

fn j_angles(m: &humdyn::model::Model, body: usize, q: &[f64]) -> [f64; 3] {
    let iq = m.idx_q(body);
    m.joint(body).rotation_angles(&q[iq..iq + 4]).unwrap()
}

#[test]
fn chains_sites_and_shapes() {
    let m = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let names: Vec<&str> = m.chains().iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["trunk", "leg_r", "leg_l", "arm_r", "arm_l"]);
    let n: Vec<usize> = m.chains().iter().map(|c| c.ndof()).collect();
    assert_eq!(n, [27, 5, 5, 9, 9]);
    assert_eq!(m.body_names()[m.chains()[3].base], "upper_torso", "the arms start on the upper torso");
    for site in [
        "heel_r", "met1_r", "met5_r", "toe_r", "palm_r", "heel_l", "palm_l", "LASI", "RPSI", "C7", "CLAV", "RKNE",
        "LANK", "RHEE", "LTOE", "RSHO", "LELB", "RWRA", "LFIN", "RFHD", "FME_r", "TAM_l",
    ] {
        assert!(m.frame_index(site).is_some(), "no site {site}");
    }
    assert_eq!(m.shapes().len(), 17, "one ellipsoid per segment");
}

#[test]
fn euler_rigid_variant_exports_to_urdf_exactly() {
    for three_dof in [ThreeDof::Euler] {
        let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
        o.rigid_spine = true;
        o.three_dof = three_dof;
        let m = human(&o).unwrap();
        let (text, _) = export_string(&m);
        assert!(text.contains("unit_sphere.stl"), "ellipsoid visuals");
        let back = parse_str(&text, &UrdfOptions { floating: true, ..Default::default() }).unwrap().model;
        assert_eq!((back.nq(), back.nv()), (m.nq(), m.nv()));
        let (mut da, mut db) = (m.data(), back.data());
        let mut r = rng(51);
        for _ in 0..5 {
            let (q, v, a) = random_state(&m, &mut r);
            let (q, v, a) = (q.as_slice(), v.as_slice(), a.as_slice());
            let e = rel_err(
                rnea(&m, &mut da, q, v, a).unwrap().as_slice(),
                rnea(&back, &mut db, q, v, a).unwrap().as_slice(),
            );
            assert!(e < 1e-12, "rnea {e:e}");
            let e = rel_err(crba(&m, &mut da, q).unwrap().as_slice(), crba(&back, &mut db, q).unwrap().as_slice());
            assert!(e < 1e-12, "crba {e:e}");
            let e = rel_err(
                aba(&m, &mut da, q, v, a).unwrap().as_slice(),
                aba(&back, &mut db, q, v, a).unwrap().as_slice(),
            );
            assert!(e < 1e-9, "aba {e:e}");
        }
    }
    // the default body: at the neutral pose the revolute chains have the
    // quaternion joints' motion subspaces, so H and g agree there
    let m = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let (text, _) = export_string(&m);
    let back = parse_str(&text, &UrdfOptions { floating: true, ..Default::default() }).unwrap().model;
    assert_eq!(back.nv(), m.nv());
    let (mut da, mut db) = (m.data(), back.data());
    let g1 = gravity_torques(&m, &mut da, m.neutral().as_slice()).unwrap().clone();
    let g2 = gravity_torques(&back, &mut db, back.neutral().as_slice()).unwrap().clone();
    assert!((g1.norm() - g2.norm()).abs() < 1e-9 * g1.norm(), "gravity torques");
}

#[test]
fn shipped_human_files_are_current() {
    let root = common::repo_root().join("models");
    let read = |f: &str| std::fs::read_to_string(root.join(f)).unwrap();
    let m = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    assert_eq!(
        humdyn::io::model_file::spec_to_string(m.spec()).unwrap(),
        read("human.toml"),
        "regenerate models/human.toml"
    );
    assert_eq!(export_string(&m).0, read("human.urdf"), "regenerate models/human.urdf");
    let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
    o.three_dof = ThreeDof::Euler;
    o.rigid_spine = true;
    assert_eq!(
        export_string(&human(&o).unwrap()).0,
        read("human_euler_rigid.urdf"),
        "regenerate models/human_euler_rigid.urdf"
    );
    assert_eq!(std::fs::read(root.join("unit_sphere.stl")).unwrap(), humdyn::io::stl::unit_sphere_stl(3));
}
