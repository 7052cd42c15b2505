//! Identities that hold for any tree and any state, checked with proptest
//! over generated trees (the library's `random_tree`, drawing from every
//! joint type and function-based joints of 1–3 coordinates) and generated
//! states. `consistency.rs` checks the same algorithms on a fixed set of
//! models and seeds; here proptest varies the tree's size, its joint types,
//! whether it floats and every state entry, and on a failure shrinks the
//! case towards a small tree of simple joints and a simple state.
//!
//! Every run draws the same cases (a fixed RNG seed per property) and
//! writes no regression files (`failure_persistence: None`); a failure
//! prints the case, which `build` and `State` reproduce.

mod common;

use humdyn::algorithms::{aba, center_of_mass, centroidal_momentum, crba, kinetic_energy, rnea, root_residual_wrench};
use humdyn::model::Model;
use humdyn::model::ModelBuilder;
use humdyn::model::random::{all_joint_types, random_custom_joint, random_tree};
use humdyn::sim::{Formulation, IntegratorKind, JointForces, Settings, simulate};
use nalgebra::{DMatrix, DVector, Vector3};
use num_dual::Dual64;
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{RngAlgorithm, RngSeed};
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// The joint types a generated tree draws from: `all_joint_types` (revolute
/// about x, z and a random axis, prismatic along y and a random axis,
/// universal about x–y and random axes, a random Euler sequence,
/// spherical, free, 6-dof spring), then function-based joints of 1, 2 and
/// 3 coordinates. Index 0 (revolute about x) is where shrinking goes.
const KINDS: usize = 14;

/// Every kind.
const ALL_KINDS: [usize; KINDS] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13];

/// The kinds without coordinate singularities, for simulation: Euler
/// angles (7) lose a degree of freedom at gimbal lock and a function-based
/// joint (11–13) wherever its functions' slopes vanish together; there H
/// is singular, and a run that comes near one needs steps below the
/// integrator's minimum.
const REGULAR_KINDS: [usize; 10] = [0, 1, 2, 3, 4, 5, 6, 8, 9, 10];

/// What `random_tree` is given: the seed of its placements, inertias,
/// axes, parents, damping and springs; the number of bodies; a free root
/// or not; and the joint types (indices below [`KINDS`]) its bodies take
/// in turn (the first one also for a root that does not float).
#[derive(Clone, Debug)]
struct Tree {
    seed: u64,
    bodies: usize,
    floating: bool,
    kinds: Vec<usize>,
}

/// The model of a [`Tree`].
fn build(t: &Tree) -> Model {
    let mut rng = Pcg64::seed_from_u64(t.seed);
    let mut catalogue = all_joint_types(&mut rng);
    for n in 1..=3 {
        catalogue.push(random_custom_joint(&mut rng, n, &format!("custom{n}_")));
    }
    assert_eq!(catalogue.len(), KINDS);
    let types: Vec<_> = t.kinds.iter().map(|&k| catalogue[k].clone()).collect();
    random_tree(&mut rng, t.bodies, t.floating, &types).expect("random tree")
}

/// Trees of 1 to `max_bodies` bodies, floating as `floating` draws, with 1
/// to 6 joint types from `kinds`.
fn tree(max_bodies: usize, floating: BoxedStrategy<bool>, kinds: &'static [usize]) -> impl Strategy<Value = Tree> {
    (any::<u64>(), 1..=max_bodies, floating, vec(prop::sample::select(kinds), 1..=6))
        .prop_map(|(seed, bodies, floating, kinds)| Tree { seed, bodies, floating, kinds })
}

/// The most bodies a generated tree has.
const MAX_BODIES: usize = 12;

/// The most velocity coordinates a generated tree has (6 a body).
const MAX_NV: usize = 6 * MAX_BODIES;

/// Fixed and floating trees of up to [`MAX_BODIES`] bodies, every kind of
/// joint.
fn any_tree() -> impl Strategy<Value = Tree> {
    tree(MAX_BODIES, any::<bool>().boxed(), &ALL_KINDS)
}

/// Trees of up to `max_bodies` bodies hanging from the world by a free
/// joint, with joints of `kinds`.
fn floating_tree(max_bodies: usize, kinds: &'static [usize]) -> impl Strategy<Value = Tree> {
    tree(max_bodies, Just(true).boxed(), kinds)
}

/// A state: `q` from `Model::random_configuration` seeded by `q_seed`
/// (angles over their whole range, quaternions uniform, free positions in
/// [−1, 1]³ m), `v` in [−2, 2], `a` in [−5, 5], `tau` in [−20, 20] (SI
/// units). Generated with [`MAX_NV`] entries, of which a tree takes the
/// first `nv` ([`State::sized`]): the state does not depend on the tree,
/// so proptest shrinks the tree first and keeps the state it failed with.
#[derive(Clone, Debug)]
struct State {
    q_seed: u64,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
}

impl State {
    /// The state of a tree of `nv` velocity coordinates.
    fn sized(mut self, nv: usize) -> State {
        self.v.truncate(nv);
        self.a.truncate(nv);
        self.tau.truncate(nv);
        self
    }
}

/// A tree and a state (to be [`State::sized`] to it).
fn case(trees: impl Strategy<Value = Tree>) -> impl Strategy<Value = (Tree, State)> {
    let state = (any::<u64>(), vec(-2.0..2.0, MAX_NV), vec(-5.0..5.0, MAX_NV), vec(-20.0..20.0, MAX_NV))
        .prop_map(|(q_seed, v, a, tau)| State { q_seed, v, a, tau });
    (trees, state)
}

fn configuration(model: &Model, s: &State) -> Vec<f64> {
    model.random_configuration(&mut Pcg64::seed_from_u64(s.q_seed)).as_slice().to_vec()
}

/// A fixed seed per property: every run checks the same cases.
fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
        ..ProptestConfig::default()
    }
}

fn norm_inf(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, y| m.max(y.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// The mass matrix at `q`.
fn mass_matrix(model: &Model, q: &[f64]) -> DMatrix<f64> {
    crba(model, &mut model.data(), q).unwrap().clone()
}

/// The 2-norm condition number of a symmetric positive definite matrix
/// (1 for an empty one).
fn condition_number(h: &DMatrix<f64>) -> f64 {
    if h.is_empty() {
        return 1.0;
    }
    let ev = h.clone().symmetric_eigenvalues();
    ev.max() / ev.min()
}

/// `[ang; lin]` of the centroidal momentum's time derivative along
/// `q(t) = q ⊕ t v`, `v(t) = v + t a`, at t = 0: exact, with dual numbers.
fn momentum_rate(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> [f64; 6] {
    let dm: Model<Dual64> = model.cast();
    let mut data = dm.data();
    let t = Dual64::new(0.0, 1.0);
    let qd: Vec<Dual64> = q.iter().map(|&x| Dual64::from_re(x)).collect();
    let vd: Vec<Dual64> = v.iter().map(|&x| Dual64::from_re(x)).collect();
    let qt = dm.integrate(&qd, &vd, t).unwrap();
    let vt: Vec<Dual64> = v.iter().zip(a).map(|(&x, &y)| Dual64::from_re(x) + t * y).collect();
    let h = centroidal_momentum(&dm, &mut data, qt.as_slice(), &vt).unwrap();
    [h.ang.x.eps, h.ang.y.eps, h.ang.z.eps, h.lin.x.eps, h.lin.y.eps, h.lin.z.eps]
}

/// `[ang; lin]` of the centroidal momentum.
fn momentum(model: &Model, q: &[f64], v: &[f64]) -> [f64; 6] {
    let h = centroidal_momentum(model, &mut model.data(), q, v).unwrap();
    [h.ang.x, h.ang.y, h.ang.z, h.lin.x, h.lin.y, h.lin.z]
}

/// The gravity wrench on the whole body about its mass centre, `[ang; lin]`.
fn gravity_wrench(model: &Model) -> [f64; 6] {
    let f = model.total_mass() * model.gravity();
    [0.0, 0.0, 0.0, f.x, f.y, f.z]
}

proptest! {
    #![proptest_config(config(128, 1))]

    /// `aba(q, v, rnea(q, v, a)) = a`, within `(1e-8 + 1e-14 cond H)
    /// max(1, |a|∞)` (the forward error of solving with H grows with its
    /// conditioning, and generated states come near gimbal locks and the
    /// singular points of function-based joints); and `rnea(q, v, aba(q,
    /// v, τ)) = τ` within `1e-11 max(1, |τ|∞, |rnea(q, v, 0)|∞, |H|∞ |q̈|∞)`,
    /// the size of RNEA's terms (a backward error: near a singular H, q̈ is
    /// huge, and so are the terms that cancel to τ).
    #[test]
    fn aba_inverts_rnea((t, s) in case(any_tree())) {
        let model = build(&t);
        let s = s.sized(model.nv());
        let mut data = model.data();
        let q = configuration(&model, &s);
        let tau = rnea(&model, &mut data, &q, &s.v, &s.a).unwrap().clone();
        let a = aba(&model, &mut data, &q, &s.v, tau.as_slice()).unwrap().clone();
        let cond = condition_number(&mass_matrix(&model, &q));
        let (err, tol) = (max_diff(a.as_slice(), &s.a), (1e-8 + 1e-14 * cond) * norm_inf(&s.a).max(1.0));
        prop_assert!(err <= tol, "|aba(rnea(a)) − a| = {err:e} > {tol:e} (cond H = {cond:e})");

        let a = aba(&model, &mut data, &q, &s.v, &s.tau).unwrap().clone();
        let bias = norm_inf(rnea(&model, &mut data, &q, &s.v, &vec![0.0; model.nv()]).unwrap().as_slice());
        let back = rnea(&model, &mut data, &q, &s.v, a.as_slice()).unwrap();
        let scale = norm_inf(&s.tau).max(bias).max(mass_matrix(&model, &q).amax() * a.amax()).max(1.0);
        let (err, tol) = (max_diff(back.as_slice(), &s.tau), 1e-11 * scale);
        prop_assert!(err <= tol, "|rnea(aba(τ)) − τ| = {err:e} > {tol:e}");
    }
}

proptest! {
    #![proptest_config(config(128, 2))]

    /// H(q) from CRBA is symmetric (`|H − Hᵀ|∞ ≤ 1e-14 |H|∞`), positive
    /// definite (Cholesky succeeds, smallest eigenvalue > 0), and its
    /// columns are RNEA's: `H e_k = rnea(q, v, e_k) − rnea(q, v, 0)` under
    /// gravity at the generated `v` (any `v` gives H: RNEA is affine in
    /// `a`), within `1e-11 max(1, |H|∞, |rnea(q, v, 0)|∞)`.
    #[test]
    fn the_mass_matrix_is_symmetric_positive_definite_and_rneas_columns((t, s) in case(any_tree())) {
        let model = build(&t);
        let s = s.sized(model.nv());
        let nv = model.nv();
        let mut data = model.data();
        let q = configuration(&model, &s);
        let h = mass_matrix(&model, &q);
        let size = h.amax();
        let asym = (&h - h.transpose()).amax();
        prop_assert!(asym <= 1e-14 * size, "|H − Hᵀ| = {asym:e}, |H| = {size:e}");
        prop_assert!(h.clone().cholesky().is_some(), "no Cholesky factor of H");
        if nv > 0 {
            let min = h.clone().symmetric_eigenvalues().min();
            prop_assert!(min > 0.0, "smallest eigenvalue of H {min:e}");
        }
        let bias = rnea(&model, &mut data, &q, &s.v, &vec![0.0; nv]).unwrap().clone();
        let tol = 1e-11 * size.max(bias.amax()).max(1.0);
        for k in 0..nv {
            let mut e = vec![0.0; nv];
            e[k] = 1.0;
            let col = rnea(&model, &mut data, &q, &s.v, &e).unwrap() - &bias;
            let err = max_diff(col.as_slice(), h.column(k).as_slice());
            prop_assert!(err <= tol, "column {k}: |H e_k − (rnea(e_k) − rnea(0))| = {err:e} > {tol:e}");
        }
    }
}

proptest! {
    #![proptest_config(config(128, 3))]

    /// `kinetic_energy(q, v) = ½ vᵀ H v`, within `1e-12 · ½ |v|ᵀ |H| |v|`
    /// (entrywise absolute values: the size of the sum's terms).
    #[test]
    fn kinetic_energy_is_half_v_h_v((t, s) in case(any_tree())) {
        let model = build(&t);
        let s = s.sized(model.nv());
        let q = configuration(&model, &s);
        let h = mass_matrix(&model, &q);
        let v = DVector::from_column_slice(&s.v);
        let energy = kinetic_energy(&model, &mut model.data(), &q, &s.v).unwrap();
        let expected = 0.5 * v.dot(&(&h * &v));
        let terms = 0.5 * v.abs().dot(&(h.abs() * v.abs()));
        prop_assert!(energy >= 0.0, "T = {energy}");
        let err = (energy - expected).abs();
        prop_assert!(err <= 1e-12 * terms, "T = {energy}, ½ vᵀHv = {expected}: {err:e} (terms {terms:e})");
    }
}

proptest! {
    #![proptest_config(config(128, 4))]

    /// Newton–Euler for the whole tree at any `(q, v, a)`: the rate of the
    /// centroidal momentum (exact, dual numbers along `q ⊕ t v`, `v + t a`)
    /// equals the external wrench about the mass centre, gravity's `(0,
    /// m g)` plus what the world applies through the root joint (RNEA's
    /// root residual, moved from the root body's origin to the mass
    /// centre); within `1e-11 max(1, m |g|, |residual|∞, |ḣ|∞, |H|∞ |a|∞)`.
    #[test]
    fn momentum_changes_by_the_external_wrench((t, s) in case(any_tree())) {
        let model = build(&t);
        let s = s.sized(model.nv());
        let mut data = model.data();
        let q = configuration(&model, &s);
        let rate = momentum_rate(&model, &q, &s.v, &s.a);
        let c = center_of_mass(&model, &mut data, &q).unwrap();
        rnea(&model, &mut data, &q, &s.v, &s.a).unwrap();
        let r = root_residual_wrench(&model, &data).expect("a root body");
        let origin = data.placement(1).trans;
        let about_c = r.ang - (c - origin).cross(&r.lin);
        let g = gravity_wrench(&model);
        let external: Vec<f64> = about_c.iter().chain(r.lin.iter()).zip(g).map(|(x, y)| x + y).collect();
        let terms = mass_matrix(&model, &q).amax() * norm_inf(&s.a);
        let scale = [norm_inf(&g), r.ang.amax(), r.lin.amax(), norm_inf(&rate), terms].into_iter().fold(1.0, f64::max);
        let (err, tol) = (max_diff(&rate, &external), 1e-11 * scale);
        prop_assert!(err <= tol, "ḣ = {rate:?}, external wrench {external:?}: {err:e} > {tol:e}");
    }
}

proptest! {
    #![proptest_config(config(128, 5))]

    /// A free-floating tree moved by its internal joints alone (random τ,
    /// zero on the free root) under `aba`: its centroidal momentum changes
    /// by gravity alone, `ḣ = (0, m g)` (exact rate, dual numbers), within
    /// `(1e-11 + 1e-14 cond H) max(1, m |g|, |τ|∞, |rnea(q, v, 0)|∞, |H|∞
    /// |q̈|∞)`. Near a singular H the computed q̈ carries a forward error
    /// along H's near-null directions that the momentum's rate does not
    /// entirely cancel (RNEA's residual does, above): the error was seen to
    /// reach 0.4 ε cond H over 8 × 128 cases, at cond H ≈ 2e11.
    #[test]
    fn internal_joint_forces_leave_a_free_trees_momentum_to_gravity(
        (t, s) in case(floating_tree(MAX_BODIES, &ALL_KINDS))
    ) {
        let model = build(&t);
        let s = s.sized(model.nv());
        let mut data = model.data();
        let q = configuration(&model, &s);
        let mut tau = s.tau.clone();
        let root = model.idx_v(1);
        tau[root..root + 6].fill(0.0);
        let a = aba(&model, &mut data, &q, &s.v, &tau).unwrap().clone();
        let rate = momentum_rate(&model, &q, &s.v, a.as_slice());
        let g = gravity_wrench(&model);
        let bias = norm_inf(rnea(&model, &mut data, &q, &s.v, &vec![0.0; model.nv()]).unwrap().as_slice());
        let h = mass_matrix(&model, &q);
        let cond = condition_number(&h);
        let scale = [norm_inf(&g), norm_inf(&tau), bias, h.amax() * a.amax()].into_iter().fold(1.0, f64::max);
        let (err, tol) = (max_diff(&rate, &g), (1e-11 + 1e-14 * cond) * scale);
        prop_assert!(err <= tol, "ḣ = {rate:?}, gravity {g:?}: {err:e} > {tol:e} (cond H = {cond:e})");
    }
}

proptest! {
    #![proptest_config(config(64, 6))]

    /// Without gravity, a free-floating tree of up to 6 bodies (joints of
    /// [`REGULAR_KINDS`]) under its conservative joint forces (springs, no
    /// damping, nothing applied) keeps its centroidal momentum over 0.25 s
    /// of simulation (`sim::simulate`, reduced coordinates, RK45 at rtol =
    /// atol = 1e-10, 40 samples/s): every sample within `1e-7 max(1,
    /// |h(0)|∞)` of the first (the integration error, not roundoff: the
    /// worst case seen over 8 × 64 cases was 0.12 of it).
    #[test]
    fn a_weightless_free_tree_keeps_its_momentum_in_simulation((t, s) in case(floating_tree(6, &REGULAR_KINDS))) {
        let mut spec = build(&t).spec().clone();
        spec.gravity = Vector3::zeros();
        let model = ModelBuilder::from_spec(spec).build().unwrap();
        let s = s.sized(model.nv());
        let q = configuration(&model, &s);
        let settings = Settings {
            duration: 0.25,
            rate: 40.0,
            formulation: Formulation::Reduced,
            integrator: IntegratorKind::Rk45,
            rtol: 1e-10,
            atol: 1e-10,
            step: 1e-5,
        };
        let forces = JointForces::new(&model).conservative();
        let out = simulate(&model, forces, &settings, &q, &s.v, &mut |_| {}).expect("simulates");
        prop_assert!(out.recording.len() >= 10, "{} samples", out.recording.len());
        let h0 = momentum(&model, &q, &s.v);
        let tol = 1e-7 * norm_inf(&h0).max(1.0);
        for i in 0..out.recording.len() {
            let (qi, vi) = common::recorded_state(&model, &out, i);
            let h = momentum(&model, &qi, &vi);
            let err = max_diff(&h, &h0);
            prop_assert!(err <= tol, "sample {i}: momentum {h:?}, initially {h0:?}: {err:e} > {tol:e}");
        }
    }
}
