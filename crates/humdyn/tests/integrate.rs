//! The integrators against closed-form solutions, published reference
//! values of stiff test problems, each other, and bad settings.

#![allow(clippy::excessive_precision)] // reference values are quoted as published

use humdyn::integrate::problems::{Pendulum, Robertson, VanDerPol};
use humdyn::integrate::{
    AlgebraicErrors, Bdf, BdfOptions, DaeSystem, Dopri5, Dopri5Options, Explicit, IntegrateError, Integrator,
    IntegratorState, JacobianSource, Mechanical, MechanicalSystem, OdeSystem, SemiImplicitEuler, Sparsity, SystemError,
    Tolerances,
};

fn bdf(rtol: f64, atol: f64) -> Bdf {
    Bdf::new(BdfOptions { tolerances: Tolerances::new(rtol, atol), ..Default::default() })
}

fn rk(rtol: f64, atol: f64) -> Dopri5 {
    Dopri5::new(Dopri5Options { tolerances: Tolerances::new(rtol, atol), ..Default::default() })
}

/// Steps `int` to `t_end`; returns the number of calls.
fn run<S: ?Sized, I: Integrator<S>>(int: &mut I, sys: &mut S, t_end: f64) -> usize {
    let mut n = 0;
    while int.t() < t_end {
        int.step(sys, t_end).unwrap();
        n += 1;
    }
    assert_eq!(int.t(), t_end, "the last step lands on the stop time");
    n
}

/// The harmonic oscillator `x'' = −ω² x` as a mechanical system (and,
/// through the adapters, as an ODE and a DAE).
#[derive(Clone, Copy)]
struct Oscillator {
    omega: f64,
}

impl MechanicalSystem for Oscillator {
    fn nq(&self) -> usize {
        1
    }
    fn nv(&self) -> usize {
        1
    }
    fn position_rate(&self, _q: &[f64], v: &[f64], qdot: &mut [f64]) {
        qdot[0] = v[0];
    }
    fn integrate_position(&self, q: &[f64], v: &[f64], h: f64, out: &mut [f64]) {
        out[0] = q[0] + h * v[0];
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) -> Result<(), SystemError> {
        a[0] = -self.omega * self.omega * q[0];
        Ok(())
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&mut self, _t: f64, q: &[f64], _v: &[f64], g: &mut [f64]) {
        g[0] = q[0];
    }
}

#[test]
fn oscillator_matches_its_closed_form() {
    let omega = 2.0;
    let exact = |t: f64| [(omega * t).cos(), -omega * (omega * t).sin()];
    for tol in [1e-6, 1e-9] {
        let mut sys = Explicit::new(Mechanical(Oscillator { omega }));
        let mut b = bdf(tol, tol);
        b.init(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
        run(&mut b, &mut sys, 10.0);
        let e = exact(10.0);
        let err = (b.y()[0] - e[0]).abs().max((b.y()[1] - e[1]).abs() / omega);
        // global error of a few hundred local tolerances over ~3 periods
        assert!(err < 2e3 * tol, "bdf tol {tol}: error {err}");

        let mut sys = Mechanical(Oscillator { omega });
        let mut r = rk(tol, tol);
        r.init(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
        run(&mut r, &mut sys, 10.0);
        let err = (r.y()[0] - e[0]).abs().max((r.y()[1] - e[1]).abs() / omega);
        assert!(err < 100.0 * tol, "rk45 tol {tol}: error {err}");
    }
}

#[test]
fn dense_output_is_accurate_inside_steps() {
    let omega = 2.0;
    let mut sys = Mechanical(Oscillator { omega });
    let mut r = rk(1e-10, 1e-10);
    r.init(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
    let mut dsys = Explicit::new(Mechanical(Oscillator { omega }));
    let mut b = bdf(1e-10, 1e-10);
    b.init(&mut dsys, 0.0, &[1.0, 0.0]).unwrap();
    let mut y = [0.0; 2];
    let mut worst: [f64; 2] = [0.0; 2];
    while r.t() < 3.0 {
        let t0 = r.t();
        r.step(&mut sys, 3.0).unwrap();
        for k in 1..4 {
            let t = t0 + (r.t() - t0) * k as f64 / 4.0;
            r.interpolate(t, &mut y).unwrap();
            worst[0] = worst[0].max((y[0] - (omega * t).cos()).abs());
        }
    }
    while b.t() < 3.0 {
        let t0 = b.t();
        b.step(&mut dsys, 3.0).unwrap();
        for k in 1..4 {
            let t = t0 + (b.t() - t0) * k as f64 / 4.0;
            b.interpolate(t, &mut y).unwrap();
            worst[1] = worst[1].max((y[0] - (omega * t).cos()).abs());
        }
    }
    assert!(worst[0] < 1e-8 && worst[1] < 1e-7, "dense output errors {worst:?}");
    assert!(matches!(r.interpolate(r.t() + 1.0, &mut y), Err(IntegrateError::OutsideStep { .. })));
}

#[test]
fn events_are_located_at_the_root() {
    // x = cos(2t) crosses zero at t = π/4, going down
    let omega = 2.0;
    let root = std::f64::consts::FRAC_PI_4;
    let mut sys = Mechanical(Oscillator { omega });
    let mut r = rk(1e-10, 1e-10);
    r.init(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
    let hit = loop {
        if let Some(hit) = r.step(&mut sys, 2.0).unwrap().event {
            break hit;
        }
    };
    assert_eq!((hit.index, hit.direction), (0, -1));
    assert!((hit.t - root).abs() < 1e-9, "rk45 root {}", hit.t);

    let mut dsys = Explicit::new(Mechanical(Oscillator { omega }));
    let mut b = bdf(1e-10, 1e-10);
    b.init(&mut dsys, 0.0, &[1.0, 0.0]).unwrap();
    let hit = loop {
        if let Some(hit) = b.step(&mut dsys, 2.0).unwrap().event {
            break hit;
        }
    };
    assert!((hit.t - root).abs() < 1e-8, "bdf root {}", hit.t);
    // restart from the event: the next root is at 3π/4, going up
    let mut y = [0.0; 2];
    b.interpolate(hit.t, &mut y).unwrap();
    b.init(&mut dsys, hit.t, &y).unwrap();
    let hit = loop {
        if let Some(hit) = b.step(&mut dsys, 3.0).unwrap().event {
            break hit;
        }
    };
    assert_eq!(hit.direction, 1);
    assert!((hit.t - 3.0 * root).abs() < 1e-8, "bdf second root {}", hit.t);
    assert_eq!(b.stats().restarts, 1);
    assert_eq!(b.stats().events, 2);

    let mut sys = Oscillator { omega };
    let mut e = SemiImplicitEuler::new(1e-4);
    e.init(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
    let hit = loop {
        if let Some(hit) = e.step(&mut sys, 2.0).unwrap().event {
            break hit;
        }
    };
    assert!((hit.t - root).abs() < 1e-3, "euler root {}", hit.t);
}

#[test]
fn semi_implicit_euler_is_first_order_and_keeps_energy_bounded() {
    let omega = 1.0;
    let err_at = |h: f64| {
        let mut sys = Oscillator { omega };
        let mut e = SemiImplicitEuler::new(h);
        e.init(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
        run(&mut e, &mut sys, 1.0);
        (e.y()[0] - 1f64.cos()).abs()
    };
    let (e1, e2) = (err_at(1e-3), err_at(5e-4));
    let order = (e1 / e2).log2();
    assert!((order - 1.0).abs() < 0.05, "observed order {order}");
    // symplectic: the energy oscillates but does not drift over 1000 periods
    let mut sys = Oscillator { omega };
    let h = 0.05;
    let mut e = SemiImplicitEuler::new(h);
    e.init(&mut sys, 0.0, &[1.0, 0.0]).unwrap();
    let mut worst: f64 = 0.0;
    while e.t() < 6283.0 {
        e.step(&mut sys, 6283.0).unwrap();
        let y = e.y();
        worst = worst.max((0.5 * (y[0] * y[0] + y[1] * y[1]) - 0.5).abs());
    }
    assert!(worst < h, "energy error {worst}");
}

#[test]
fn robertson_matches_reference_values() {
    // t = 1e11: Test Set for IVP Solvers (Mazzia & Magherini, Univ. Bari),
    // problem ROBER, reference from RADAU in extended precision:
    // (0.2083340149701255e-07, 0.8333360770334713e-13, 0.9999999791665050)
    // (its y3 is good to about 1e-14 absolute).
    // t = 1e5: no published value; computed with an independent 3-stage
    // Radau IIA code in 80-bit extended precision at rtol 1e-18 (runs at
    // 1e-17 and 1e-18 agree to 3e-16; the same code reproduces the t = 1e11
    // values above to 2e-14).
    let cases = [
        (1e5, [1.7865921142099464e-02, 7.2747514684363185e-08, 9.8213400611038585e-01]),
        (1e11, [0.2083340149701255e-07, 0.8333360770334713e-13, 0.9999999791665050]),
    ];
    for (t_end, reference) in cases {
        for rtol in [1e-6, 1e-8, 1e-10] {
            let mut sys = Explicit::new(Robertson);
            // atol = 1e-8 rtol keeps y2 (~1e-7 .. 1e-13) under relative control
            let atol = 1e-8 * rtol * if t_end > 1e6 { 1e-6 } else { 1.0 };
            let mut b = bdf(rtol, atol);
            b.init(&mut sys, 0.0, &Robertson::Y0).unwrap();
            run(&mut b, &mut sys, t_end);
            let y = b.y();
            for i in 0..3 {
                let rel = (y[i] - reference[i]).abs() / reference[i];
                // global error within a few hundred local tolerances
                assert!(rel < 300.0 * rtol, "t = {t_end}, rtol {rtol}: y{} relative error {rel:e}", i + 1);
            }
            assert!((y[0] + y[1] + y[2] - 1.0).abs() < 1e-12, "mass conservation");
        }
    }
}

#[test]
fn van_der_pol_mu_1000_matches_the_test_set() {
    // Hairer & Wanner's VDPOL (Test Set for IVP Solvers, Mazzia & Magherini,
    // Univ. Bari): y1' = y2, y2' = ((1 − y1²) y2 − y1)/ε, ε = 1e-6, y(0) =
    // (2, 0), at t = 2: y1 = 1.706167732170483, y2 = −0.8928097010247975.
    // With t = μ τ and y2 = μ y2_scaled that is μ = 1000 at t = 2000.
    let mu = 1000.0;
    let reference = [1.706167732170483, -0.8928097010247975 / mu];
    let mut sys = Explicit::new(VanDerPol { mu });
    let mut b = bdf(1e-8, 1e-10);
    b.init(&mut sys, 0.0, &[2.0, 0.0]).unwrap();
    run(&mut b, &mut sys, 2000.0);
    let rel =
        [(b.y()[0] - reference[0]).abs() / reference[0].abs(), (b.y()[1] - reference[1]).abs() / reference[1].abs()];
    assert!(rel[0] < 1e-6 && rel[1] < 1e-6, "relative errors {rel:?}");
    // stiff: BDF takes a few thousand steps where an explicit method needs
    // hundreds of thousands
    assert!(b.stats().steps < 5000, "{} steps", b.stats().steps);
    assert!(b.stats().factorizations < b.stats().steps / 5, "the iteration matrix is reused");
}

/// The pendulum's angle at `t_end` from rest at `theta0`: the angle form
/// `θ'' = −(g/l) sin θ` (g = 9.81 m/s², l = 1 m) by Dormand–Prince at 1e-13.
fn pendulum_angle(theta0: f64, t_end: f64) -> f64 {
    struct Angle;
    impl OdeSystem for Angle {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), SystemError> {
            d[0] = y[1];
            d[1] = -9.81 * y[0].sin();
            Ok(())
        }
    }
    let mut a = Angle;
    let mut r = rk(1e-13, 1e-13);
    r.init(&mut a, 0.0, &[theta0, 0.0]).unwrap();
    run(&mut r, &mut a, t_end);
    r.y()[0]
}

#[test]
fn pendulum_dae_matches_the_reduced_ode() {
    let p = Pendulum { m: 1.0, l: 1.0, g: 9.81 };
    let theta = pendulum_angle(2.0, 10.0);

    for (alg, jac) in [
        (AlgebraicErrors::ScaledByStep, JacobianSource::Auto),
        (AlgebraicErrors::Excluded, JacobianSource::FiniteDifference),
    ] {
        let mut sys = p;
        let mut b = Bdf::new(BdfOptions {
            tolerances: Tolerances::new(1e-11, 1e-11),
            algebraic: alg,
            jacobian: jac,
            ..Default::default()
        });
        b.init(&mut sys, 0.0, &p.state(2.0, 0.0)).unwrap();
        let e0 = p.energy(b.y());
        let mut drift: f64 = 0.0;
        while b.t() < 10.0 {
            b.step(&mut sys, 10.0).unwrap();
            let y = b.y();
            drift = drift.max((y[0] * y[0] + y[1] * y[1] - 1.0).abs()).max((y[0] * y[2] + y[1] * y[3]).abs());
        }
        let y = b.y();
        let err = (y[0] - theta.sin()).abs().max((y[1] + theta.cos()).abs());
        assert!(err < 1e-7, "{alg:?}: position error {err}");
        assert!(drift < 1e-10, "{alg:?}: constraint drift {drift}");
        assert!((p.energy(y) - e0).abs() < 1e-7 * e0.abs(), "{alg:?}: energy error {}", p.energy(y) - e0);
    }
}

/// The pendulum with only its structure known: finite differences grouped
/// by the sparsity pattern give the same solution as the closed-form matrix.
struct SparsePendulum(Pendulum);

impl DaeSystem for SparsePendulum {
    fn dim(&self) -> usize {
        6
    }
    fn residual(&mut self, t: f64, y: &[f64], yp: &[f64], r: &mut [f64]) -> Result<(), SystemError> {
        self.0.residual(t, y, yp, r)
    }
    fn consistent_initial(&mut self, t: f64, y: &mut [f64], yp: &mut [f64]) -> Result<(), SystemError> {
        self.0.consistent_initial(t, y, yp)
    }
    fn algebraic(&self, mask: &mut [bool]) {
        self.0.algebraic(mask)
    }
    fn sparsity(&self) -> Option<Sparsity> {
        let rows = vec![vec![0, 2, 3, 4, 5], vec![1, 2, 3, 4, 5], vec![0, 2, 5], vec![1, 3, 5], vec![2, 3], vec![0, 1]];
        Some(Sparsity::from_rows(rows, 6))
    }
}

#[test]
fn grouped_finite_differences_match_the_closed_form_matrix() {
    let p = Pendulum { m: 1.0, l: 1.0, g: 9.81 };
    let sp = SparsePendulum(p).sparsity().unwrap();
    assert!(sp.groups.len() < 6, "columns share evaluations: {:?}", sp.groups);
    let mut a = p;
    let mut b1 = bdf(1e-9, 1e-9);
    b1.init(&mut a, 0.0, &p.state(1.0, 0.5)).unwrap();
    run(&mut b1, &mut a, 2.0);
    let mut s = SparsePendulum(p);
    let mut b2 = bdf(1e-9, 1e-9);
    b2.init(&mut s, 0.0, &p.state(1.0, 0.5)).unwrap();
    run(&mut b2, &mut s, 2.0);
    for i in 0..4 {
        assert!((b1.y()[i] - b2.y()[i]).abs() < 1e-7, "component {i}: {} vs {}", b1.y()[i], b2.y()[i]);
    }
}

/// An ODE whose right-hand side turns NaN after t = 1.
struct Blowup;
impl OdeSystem for Blowup {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _y: &[f64], d: &mut [f64]) -> Result<(), SystemError> {
        if t > 1.0 {
            return Err(SystemError::Illegal(format!("no value at t = {t}")));
        }
        d[0] = 1.0;
        Ok(())
    }
}

#[test]
fn bad_settings_and_failing_systems_are_errors() {
    let mut sys = Explicit::new(Blowup);
    for (rtol, atol) in [(0.0, 1e-6), (f64::NAN, 1e-6), (1e-6, -1.0), (1e-20, 1e-6)] {
        let mut b = bdf(rtol, atol);
        let e = b.init(&mut sys, 0.0, &[0.0]).unwrap_err();
        assert!(matches!(e, IntegrateError::Setting { .. }), "{e}");
    }
    let mut b = bdf(1e-6, 1e-6);
    assert_eq!(b.step(&mut sys, 1.0).unwrap_err(), IntegrateError::NotInitialised);
    assert!(matches!(b.init(&mut sys, 0.0, &[f64::NAN]), Err(IntegrateError::Setting { .. })));
    assert!(matches!(b.init(&mut sys, 0.0, &[0.0, 1.0]), Err(IntegrateError::Setting { .. })));
    b.init(&mut sys, 0.0, &[0.0]).unwrap();
    assert!(matches!(b.step(&mut sys, 0.0), Err(IntegrateError::Setting { name: "stop time", .. })));
    // the system refuses every state past t = 1: BDF shrinks the step and
    // gives up with the system's reason
    let e = loop {
        match b.step(&mut sys, 5.0) {
            Ok(_) => continue,
            Err(e) => break e,
        }
    };
    assert!(b.t() <= 1.0);
    let text = e.to_string();
    assert!(text.contains("no value at t"), "{text}");

    let mut sys = Blowup;
    let mut r = rk(1e-6, 1e-6);
    r.init(&mut sys, 0.0, &[0.0]).unwrap();
    let e = loop {
        match r.step(&mut sys, 5.0) {
            Ok(_) => continue,
            Err(e) => break e,
        }
    };
    // RK45 retries shorter steps too, and gives up with the system's reason
    assert!(matches!(e, IntegrateError::StepTooSmall { reason: Some(_), .. }), "{e}");
    assert!(r.t() <= 1.0);
    let mut e = SemiImplicitEuler::new(0.0);
    assert!(e.init(&mut Oscillator { omega: 1.0 }, 0.0, &[1.0, 0.0]).is_err());
}

/// An independent solver: Radau IIA of order 5 from the
/// `differential-equations` crate, on the pendulum as an index-3 DAE
/// (`ẍ = −λ x`, `z̈ = −λ z − g`, `x² + z² = l²`), against humdyn's BDF on
/// its stabilised index-2 form.
#[test]
fn radau5_of_another_crate_agrees_on_the_pendulum_dae() {
    use differential_equations::prelude::{DAE, IVP, ImplicitRungeKutta, Matrix};
    struct Index3;
    impl DAE<f64, [f64; 5]> for Index3 {
        fn diff(&self, _t: f64, y: &[f64; 5], f: &mut [f64; 5]) {
            f[0] = y[2];
            f[1] = y[3];
            f[2] = -y[4] * y[0];
            f[3] = -y[4] * y[1] - 9.81;
            f[4] = y[0] * y[0] + y[1] * y[1] - 1.0;
        }
        fn mass(&self, m: &mut Matrix<f64>) {
            for k in 0..4 {
                m[(k, k)] = 1.0;
            }
            m[(4, 4)] = 0.0;
        }
    }
    let p = Pendulum { m: 1.0, l: 1.0, g: 9.81 };
    // from 45°, the crate's own example (from a high swing, where the rod's
    // tension nearly vanishes, its Radau5 stops with too small a step)
    let y0 = p.state(std::f64::consts::FRAC_PI_4, 0.0);
    // the crate's multiplier is 2λ/m of humdyn's (force −2λ x)
    let start = [y0[0], y0[1], y0[2], y0[3], 2.0 * y0[4] / p.m];
    let radau = IVP::dae(&Index3, 0.0, 10.0, start)
        .method(ImplicitRungeKutta::radau5().rtol(1e-8).atol([1e-10, 1e-10, 1e-10, 1e-10, 1e-12]).index2_equations([4]))
        .solve()
        .expect("Radau5 solves the pendulum");
    let (t_end, y_radau) = radau.iter().next_back().map(|(t, y)| (*t, *y)).unwrap();
    assert!((t_end - 10.0).abs() < 1e-12, "Radau5 ended at {t_end}");
    let mut sys = p;
    let mut b = bdf(1e-11, 1e-11);
    b.init(&mut sys, 0.0, &y0).unwrap();
    run(&mut b, &mut sys, 10.0);
    let y = b.y();
    let theta = pendulum_angle(std::f64::consts::FRAC_PI_4, 10.0);
    let exact = [theta.sin(), -theta.cos()];
    let error = |y: &[f64]| (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs());
    let between = (0..4).map(|k| (y[k] - y_radau[k]).abs()).fold(0.0, f64::max);
    println!(
        "pendulum at t = 10 s: humdyn BDF (rtol 1e-11) position error {:.1e} m, Radau5 (rtol 1e-8) {:.1e} m, apart {between:.1e}; Radau5 {} steps",
        error(y),
        error(&y_radau),
        radau.steps.accepted
    );
    // each within its tolerance's reach of the angle-form reference, and of each other
    assert!(error(y) < 1e-7 && error(&y_radau) < 1e-4, "{:e}, {:e}", error(y), error(&y_radau));
    assert!(between < 1e-4, "humdyn {:?} vs Radau5 {:?}", &y[..4], &y_radau[..4]);
}

/// `ẏ₀ = y₁`, and an algebraic `y₁` asked to make `e^{y₁} = 1 − t/3`,
/// which has no solution from t = 3 on.
struct Unreachable;

impl DaeSystem for Unreachable {
    fn dim(&self) -> usize {
        2
    }
    fn residual(&mut self, t: f64, y: &[f64], yp: &[f64], r: &mut [f64]) -> Result<(), SystemError> {
        r[0] = yp[0] - y[1];
        r[1] = y[1].exp() - (1.0 - t / 3.0);
        Ok(())
    }
    fn consistent_initial(&mut self, t: f64, y: &mut [f64], yp: &mut [f64]) -> Result<(), SystemError> {
        y[1] = (1.0 - t / 3.0).max(1e-300).ln();
        yp[0] = y[1];
        yp[1] = 0.0;
        Ok(())
    }
    fn algebraic(&self, mask: &mut [bool]) {
        mask[1] = true;
    }
    fn component_name(&self, i: usize) -> String {
        ["the position", "the unreachable multiplier"][i].into()
    }
}

#[test]
fn a_newton_failure_names_the_component_that_did_not_converge_and_what_was_tried() {
    let mut sys = Unreachable;
    let mut int = bdf(1e-6, 1e-8);
    int.init(&mut sys, 0.0, &[0.0, 0.0]).unwrap();
    let err = loop {
        match int.step(&mut sys, 10.0) {
            Ok(_) => assert!(int.t() < 10.0, "the run cannot reach its end"),
            Err(e) => break e,
        }
    };
    let text = err.to_string();
    println!("{text}");
    // past t = 3 the iterations either stop converging or drive the
    // multiplier so far that the matrix loses its row: either way the
    // error says where and names it
    match err {
        IntegrateError::Convergence { t, first_h, h, failures, .. } => {
            assert!(t > 2.9 && t < 3.01, "failed at {t}");
            assert_eq!(failures, 10);
            assert!(h < first_h * 1e-5, "the steps were cut: {first_h} to {h}");
            assert!(text.contains("steps tried from") && text.contains("freshly formed iteration matrix"), "{text}");
        }
        IntegrateError::Singular { t, .. } => assert!(t > 2.9 && t < 3.01, "failed at {t}"),
        e => panic!("expected a convergence failure, got {e}"),
    }
    assert!(text.contains("the unreachable multiplier"), "{text}");
}

#[test]
fn an_odes_jacobian_serves_every_step_size_and_outlives_a_restart() {
    // an explicit ODE (∂F/∂ẏ = I): the iteration matrix c_j I − ∂f/∂y is
    // formed again for each new c_j from the saved ∂f/∂y, a new Jacobian
    // only every 50 steps or where Newton diverges; the answer is the test
    // set's as before. By differences and in closed form alike.
    let mu = 1000.0;
    let reference = [1.706167732170483, -0.8928097010247975 / mu];
    for source in [JacobianSource::FiniteDifference, JacobianSource::Auto] {
        let mut sys = Explicit::new(VanDerPol { mu });
        let mut b =
            Bdf::new(BdfOptions { tolerances: Tolerances::new(1e-8, 1e-10), jacobian: source, ..Default::default() });
        b.init(&mut sys, 0.0, &[2.0, 0.0]).unwrap();
        run(&mut b, &mut sys, 1000.0);
        // a restart half way: its first matrices come from the saved Jacobian
        let (t, y) = (b.t(), b.y().to_vec());
        let before = b.stats().jacobian_evals;
        b.init(&mut sys, t, &y).unwrap();
        for _ in 0..5 {
            b.step(&mut sys, 2000.0).unwrap();
        }
        let after_restart = b.stats().jacobian_evals;
        run(&mut b, &mut sys, 2000.0);
        let s = b.stats();
        let rel = [
            (b.y()[0] - reference[0]).abs() / reference[0].abs(),
            (b.y()[1] - reference[1]).abs() / reference[1].abs(),
        ];
        println!(
            "{source:?}: {} steps, {} factorizations, {} Jacobians ({} in the 5 steps after the restart), errors {rel:?}",
            s.steps,
            s.factorizations,
            s.jacobian_evals,
            after_restart - before
        );
        assert!(rel[0] < 1e-6 && rel[1] < 1e-6, "relative errors {rel:?}");
        assert_eq!(after_restart, before, "the restart keeps the saved Jacobian");
        assert!(
            s.jacobian_evals * 3 < s.factorizations,
            "{} Jacobians for {} matrices",
            s.jacobian_evals,
            s.factorizations
        );
        assert!(s.jacobian_evals <= s.steps / 50 + s.convergence_failures + 2, "{s:?}");
    }
}
