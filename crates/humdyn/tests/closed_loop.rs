//! Closing the loop: a prescribed motion (periodic key frames) sampled,
//! differentiated by splines, turned into joint torques by inverse
//! dynamics and fed back through forward dynamics reproduces the motion to
//! integration tolerance — on an OpenSim model whose knee slides along
//! splines of its angle and whose pelvis is a planar function-based joint.

#![allow(clippy::needless_range_loop)]

use humdyn::algorithms::{aba, rnea};
use humdyn::integrate::{Dopri5, Dopri5Options, Integrator, IntegratorState, OdeSystem, SystemError, Tolerances};
use humdyn::inverse::{Filter, differentiate};
use humdyn::io::osim;
use humdyn::motion::{KeyFrameMotion, KeyFrames, QuinticSpline};

/// A planar two-legged model in OpenSim's 4.x layout: a pelvis on a
/// tilt/tx/ty custom joint, pin hips, knees that translate along SimmSpline
/// functions of the knee angle, pin ankles.
fn model_text() -> String {
    let body = |name: &str, mass: f64, com: &str, i: &str| {
        format!(
            "<Body name=\"{name}\"><mass>{mass}</mass><mass_center>{com}</mass_center><inertia>{i}</inertia></Body>"
        )
    };
    let frame = |name: &str, parent: &str, t: &str| {
        format!(
            "<PhysicalOffsetFrame name=\"{name}\"><socket_parent>{parent}</socket_parent><translation>{t}</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>"
        )
    };
    let coord = |name: &str, lo: f64, hi: f64| {
        format!("<Coordinate name=\"{name}\"><default_value>0</default_value><range>{lo} {hi}</range></Coordinate>")
    };
    let axis = |name: &str, coords: &str, ax: &str, f: &str| {
        format!(
            "<TransformAxis name=\"{name}\"><coordinates>{coords}</coordinates><axis>{ax}</axis>{f}</TransformAxis>"
        )
    };
    let linear = "<LinearFunction name=\"function\"><coefficients>1 0</coefficients></LinearFunction>";
    let zero = "<Constant name=\"function\"><value>0</value></Constant>";
    let spline = |x: &str, y: &str| {
        format!(
            "<MultiplierFunction name=\"function\"><function><SimmSpline><x>{x}</x><y>{y}</y></SimmSpline></function><scale>1.1</scale></MultiplierFunction>"
        )
    };
    let mut joints = String::new();
    joints += &format!(
        "<CustomJoint name=\"ground_pelvis\"><socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>pelvis_offset</socket_child_frame><coordinates>{}{}{}</coordinates><frames>{}{}</frames><SpatialTransform>{}{}{}{}{}{}</SpatialTransform></CustomJoint>",
        coord("pelvis_tilt", -1.57, 1.57),
        coord("pelvis_tx", -5.0, 5.0),
        coord("pelvis_ty", -1.0, 2.0),
        frame("ground_offset", "/ground", "0 0 0"),
        frame("pelvis_offset", "/bodyset/pelvis", "0 0 0"),
        axis("rotation1", "pelvis_tilt", "0 0 1", linear),
        axis("rotation2", "", "1 0 0", zero),
        axis("rotation3", "", "0 1 0", zero),
        axis("translation1", "pelvis_tx", "1 0 0", linear),
        axis("translation2", "pelvis_ty", "0 1 0", linear),
        axis("translation3", "", "0 0 1", zero),
    );
    for (s, z) in [("r", "0.08"), ("l", "-0.08")] {
        joints += &format!(
            "<PinJoint name=\"hip_{s}\"><socket_parent_frame>pelvis_hip_{s}</socket_parent_frame><socket_child_frame>femur_{s}_offset</socket_child_frame><coordinates>{}</coordinates><frames>{}{}</frames></PinJoint>",
            coord(&format!("hip_flexion_{s}"), -2.0, 2.0),
            frame(&format!("pelvis_hip_{s}"), "/bodyset/pelvis", &format!("-0.07 -0.07 {z}")),
            frame(&format!("femur_{s}_offset"), &format!("/bodyset/femur_{s}"), "0 0 0"),
        );
        joints += &format!(
            "<CustomJoint name=\"knee_{s}\"><socket_parent_frame>femur_{s}_offset</socket_parent_frame><socket_child_frame>tibia_{s}_offset</socket_child_frame><coordinates>{}</coordinates><frames>{}{}</frames><SpatialTransform>{}{}{}{}{}{}</SpatialTransform></CustomJoint>",
            coord(&format!("knee_angle_{s}"), -2.0, 0.2),
            frame(&format!("femur_{s}_offset"), &format!("/bodyset/femur_{s}"), "0 0 0"),
            frame(&format!("tibia_{s}_offset"), &format!("/bodyset/tibia_{s}"), "0 0 0"),
            axis("rotation1", &format!("knee_angle_{s}"), "0 0 1", linear),
            axis("rotation2", "", "0 1 0", zero),
            axis("rotation3", "", "1 0 0", zero),
            axis(
                "translation1",
                &format!("knee_angle_{s}"),
                "1 0 0",
                &spline(
                    "-2.0944 -1.74533 -1.39626 -1.0472 -0.698132 -0.349066 -0.174533 0.197344 0.337395 0.490178 1.52146 2.0944",
                    "-0.0032 0.00179 0.00411 0.0041 0.00212 -0.001 -0.0031 -0.005227 -0.005435 -0.005574 -0.005435 -0.00525"
                )
            ),
            axis(
                "translation2",
                &format!("knee_angle_{s}"),
                "0 1 0",
                &spline(
                    "-2.0944 -1.22173 -0.523599 -0.349066 -0.174533 0.159149 2.0944",
                    "-0.4226 -0.4082 -0.399 -0.3976 -0.3966 -0.395264 -0.396"
                )
            ),
            axis("translation3", "", "0 0 1", zero),
        );
        joints += &format!(
            "<PinJoint name=\"ankle_{s}\"><socket_parent_frame>tibia_{s}_ankle</socket_parent_frame><socket_child_frame>foot_{s}_offset</socket_child_frame><coordinates>{}</coordinates><frames>{}{}</frames></PinJoint>",
            coord(&format!("ankle_angle_{s}"), -1.0, 1.0),
            frame(&format!("tibia_{s}_ankle"), &format!("/bodyset/tibia_{s}"), "0 -0.43 0"),
            frame(&format!("foot_{s}_offset"), &format!("/bodyset/foot_{s}"), "0.01 0.02 0"),
        );
    }
    let mut bodies = body("pelvis", 11.0, "-0.07 0 0", "0.1 0.09 0.05 0 0 0");
    for s in ["r", "l"] {
        bodies += &body(&format!("femur_{s}"), 9.0, "0 -0.17 0", "0.13 0.034 0.14 0 0 0");
        bodies += &body(&format!("tibia_{s}"), 3.6, "0 -0.19 0", "0.05 0.005 0.05 0 0 0");
        bodies += &body(&format!("foot_{s}"), 1.2, "0.1 0.03 0", "0.001 0.004 0.004 0 0 0");
    }
    format!(
        "<?xml version=\"1.0\"?><OpenSimDocument Version=\"40000\"><Model name=\"planar_legs\"><gravity>0 -9.80665 0</gravity><BodySet><objects>{bodies}</objects></BodySet><JointSet><objects>{joints}</objects></JointSet></Model></OpenSimDocument>"
    )
}

/// The forward dynamics of the model under the torques that inverse
/// dynamics computes from the reference splines at each time.
struct Tracking<'a> {
    model: &'a humdyn::model::Model,
    data: humdyn::Data,
    reference: &'a [QuinticSpline],
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
}

impl OdeSystem for Tracking<'_> {
    fn dim(&self) -> usize {
        2 * self.model.nv()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SystemError> {
        let n = self.model.nv();
        for (k, s) in self.reference.iter().enumerate() {
            let [q, v, a] = s.eval(t);
            self.q[k] = q;
            self.v[k] = v;
            self.a[k] = a;
        }
        let tau = rnea(self.model, &mut self.data, &self.q, &self.v, &self.a).expect("rnea").clone();
        let acc = aba(self.model, &mut self.data, &y[..n], &y[n..], tau.as_slice()).expect("aba");
        dy[..n].copy_from_slice(&y[n..]);
        dy[n..].copy_from_slice(acc.as_slice());
        Ok(())
    }
}

#[test]
fn torques_from_inverse_dynamics_reproduce_the_prescribed_motion() {
    let imp = osim::parse_str(&model_text()).expect("model");
    let model = &imp.model;
    assert!(model.joints().iter().any(|j| j.kind().type_name() == "custom"), "the knees are custom joints");
    let names = model.q_names();
    assert_eq!(names.len(), 9);
    // one stride of key frames (rad, m), periodic
    let times = [0.0, 0.25, 0.5, 0.75, 1.0];
    let frame = |k: usize| -> Vec<f64> {
        let p = std::f64::consts::TAU * times[k];
        names
            .iter()
            .enumerate()
            .map(|(c, n)| match n.as_str() {
                "pelvis_tx" => 0.0 + 0.05 * p.sin(),
                "pelvis_ty" => 0.95 + 0.02 * (2.0 * p).cos(),
                n if n.starts_with("knee") => -0.6 + 0.5 * (p + c as f64).sin(),
                _ => 0.3 * (p + c as f64).sin(),
            })
            .collect()
    };
    let mut values: Vec<Vec<f64>> = (0..4).map(frame).collect();
    values.push(values[0].clone());
    let motion =
        KeyFrameMotion::new(&KeyFrames { names: names.clone(), times: times.to_vec(), values, periodic: true })
            .expect("key frames");
    // sampled at 100 Hz, differentiated by the quintic spline
    let samples: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
    let nq = model.nq();
    let (mut q, mut v, mut a) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
    let mut columns = vec![vec![]; nq];
    let mut worst_rate = 0.0f64;
    for &t in &samples {
        motion.eval(t, &mut q, &mut v, &mut a).expect("eval");
        for c in 0..nq {
            columns[c].push(q[c]);
        }
    }
    let diff = differentiate(&samples, &columns, Filter::None, 0.0, 1.0).expect("splines");
    for (k, &t) in diff.times.iter().enumerate().skip(10).take(80) {
        motion.eval(t, &mut q, &mut v, &mut a).expect("eval");
        for c in 0..nq {
            worst_rate = worst_rate.max((diff.qd[c][k] - v[c]).abs());
        }
    }
    println!("quintic-spline rates vs the key-frame splines' analytic rates (interior): {worst_rate:.2e}");
    assert!(worst_rate < 2e-3);
    let reference: Vec<QuinticSpline> =
        columns.iter().map(|c| QuinticSpline::new(&samples, c).expect("spline")).collect();
    let mut y0 = vec![0.0; 2 * nq];
    for (c, s) in reference.iter().enumerate() {
        let [q0, v0, _] = s.eval(0.0);
        y0[c] = q0;
        y0[nq + c] = v0;
    }
    let mut sys = Tracking {
        model,
        data: model.data(),
        reference: &reference,
        q: vec![0.0; nq],
        v: vec![0.0; nq],
        a: vec![0.0; nq],
    };
    let mut ode = Dopri5::new(Dopri5Options { tolerances: Tolerances::new(1e-11, 1e-12), ..Default::default() });
    ode.init(&mut sys, 0.0, &y0).expect("init");
    let mut worst = 0.0f64;
    let mut y = vec![0.0; 2 * nq];
    for k in 1..=100 {
        let t = k as f64 * 0.01;
        while ode.t() < t {
            ode.step(&mut sys, t).expect("step");
        }
        y.copy_from_slice(ode.y());
        for (c, s) in reference.iter().enumerate() {
            worst = worst.max((y[c] - s.eval(t)[0]).abs());
        }
    }
    println!(
        "forward dynamics under the inverse-dynamics torques: max |q − q_ref| over 1 s = {worst:.2e} ({} steps)",
        ode.stats().steps
    );
    assert!(worst < 1e-7, "the closed loop drifts by {worst}");
}
