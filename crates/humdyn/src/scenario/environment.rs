//! `[environment]` resolved: the bodies it adds to the model (a
//! trampoline's bed, balls), then the surfaces and contacts on the model at
//! its start — the ground, the feet, sites and segment shapes, the balls'
//! contacts with the ground and the feet, and the handholds.

use super::error::{ResolveError, SpecError, bad};
use super::spec::{BallSpec, EnvironmentSpec, FeetSpec, GripSpec, HandholdSpec, Side, TrampolineSpec};
use crate::algorithms::check_mass_matrix;
use crate::contact::{
    CompliantLaw, Contact, ContactLaw, ContactShape, Contacts, Environment, Grip, SurfaceShape, TrampolineBed,
    add_ball, add_trampoline_bed,
};
use crate::model::{Geometry, Model, ModelBuilder};
use crate::spatial::Transform;
use nalgebra::Vector3;

/// A ball's name: its own, else `ball`, `ball_2` ...
pub(super) fn ball_name(b: &BallSpec, k: usize) -> String {
    b.name.clone().unwrap_or_else(|| if k == 0 { "ball".into() } else { format!("ball_{}", k + 1) })
}

impl TrampolineSpec {
    /// The bed, checked: positive mass and stiffness, non-negative damping,
    /// finite height.
    fn bed(&self) -> Result<TrampolineBed, SpecError> {
        let d = TrampolineBed::default();
        let bed = TrampolineBed {
            mass: self.mass.unwrap_or(d.mass),
            stiffness: self.stiffness.unwrap_or(d.stiffness),
            damping: self.damping.unwrap_or(d.damping),
            height: self.height.unwrap_or(d.height),
            ..d
        };
        for (key, x, ok) in [
            ("environment.trampoline.mass", bed.mass, bed.mass > 0.0),
            ("environment.trampoline.stiffness", bed.stiffness, bed.stiffness > 0.0),
            ("environment.trampoline.damping", bed.damping, bed.damping >= 0.0),
            ("environment.trampoline.height", bed.height, true),
        ] {
            if !(x.is_finite() && ok) {
                return Err(bad(key, format!("{x}, expected a finite{} number", if ok { "" } else { " positive" })));
            }
        }
        Ok(bed)
    }
}

impl BallSpec {
    /// The ball's contact law, checked: its own or the default ball law
    /// (2e5 N/m^1.5), its dissipation set by `restitution` when given.
    fn law(&self, k: usize) -> Result<CompliantLaw, SpecError> {
        let key = |f: &str| format!("environment.ball[{k}].{f}");
        let law = self.contact.unwrap_or(CompliantLaw { stiffness: 2e5, ..CompliantLaw::default() });
        if let Err((field, value)) = law.check() {
            return Err(bad(&key(&format!("contact.{field}")), format!("{value} is out of range")));
        }
        let Some(e) = self.restitution else {
            if self.impact_speed.is_some() {
                return Err(bad(&key("impact_speed"), "is the speed `restitution` holds at: give restitution too"));
            }
            return Ok(law);
        };
        if self.contact.is_some_and(|c| c.dissipation != CompliantLaw::default().dissipation) {
            return Err(bad(&key("restitution"), "sets the contact's dissipation: leave contact.dissipation out"));
        }
        let speed = self.impact_speed.unwrap_or(10.0);
        law.with_restitution(e, speed).ok_or_else(|| {
            bad(
                &key("restitution"),
                format!("{e} at {speed} m/s, expected a coefficient in (0, 1] at a positive speed"),
            )
        })
    }

    /// Checks the mass, radius, position and velocity.
    fn check(&self, k: usize) -> Result<(), SpecError> {
        let key = |f: &str| format!("environment.ball[{k}].{f}");
        for (f, x) in [("mass", self.mass), ("radius", self.radius)] {
            if !(x.is_finite() && x > 0.0) {
                return Err(bad(&key(f), format!("{x}, expected a positive number")));
            }
        }
        for (f, x) in [("position", Some(self.position)), ("velocity", self.velocity)] {
            if let Some(x) = x.filter(|x| !x.iter().all(|c| c.is_finite())) {
                return Err(bad(&key(f), format!("{x:?}, expected finite coordinates")));
            }
        }
        Ok(())
    }
}

/// `model` with the bodies the environment adds: a trampoline's bed and
/// the balls (each a free body where the file puts it).
pub(super) fn with_bodies(mut model: Model, e: Option<&EnvironmentSpec>) -> Result<Model, ResolveError> {
    if let Some(t) = e.and_then(|e| e.trampoline.as_ref()) {
        let mut m = model.spec().clone();
        add_trampoline_bed(&mut m, "bed", &t.bed()?);
        model = ModelBuilder::from_spec(m)
            .build()
            .and_then(|model| check_mass_matrix(&model).map(|()| model))
            .map_err(|e| bad("environment.trampoline", format!("the bed cannot join the model: {e}")))?;
    }
    let balls = e.map_or(&[][..], |e| &e.ball[..]);
    if !balls.is_empty() {
        let mut m = model.spec().clone();
        for (k, b) in balls.iter().enumerate() {
            b.check(k)?;
            let name = ball_name(b, k);
            if m.bodies.iter().any(|x| x.name == name) {
                return Err(
                    bad(&format!("environment.ball[{k}].name"), format!("the model has a body `{name}`")).into()
                );
            }
            add_ball(&mut m, &name, b.mass, b.radius, Vector3::from(b.position));
        }
        model = ModelBuilder::from_spec(m)
            .build()
            .and_then(|model| check_mass_matrix(&model).map(|()| model))
            .map_err(|e| bad("environment.ball", format!("the ball cannot join the model: {e}")))?;
    }
    Ok(model)
}

/// The environment a spec describes, on `model` at the start `q0`.
pub(super) fn environment(model: &Model, e: &EnvironmentSpec, q0: &[f64]) -> Result<Contacts, SpecError> {
    let law = contact_law(e)?;
    let n = Vector3::from(e.ground_normal);
    if !(n.iter().all(|x| x.is_finite()) && n.norm() > 0.0) {
        return Err(bad("environment.ground_normal", format!("{:?}, expected a non-zero vector", e.ground_normal)));
    }
    if !e.ground_height.is_finite() {
        return Err(bad("environment.ground_height", format!("{}, expected a height in m", e.ground_height)));
    }
    let mut env = Environment { penetration_bound: e.penetration_bound, ..Environment::default() };
    let ground = env.add_ground(e.ground_height, n);
    feet(model, e, &mut env, ground, law)?;
    let sites: Vec<&str> = e.sites.iter().map(String::as_str).collect();
    env.add_site_contacts(model, &sites, ground, law, None).map_err(|err| bad("environment.sites", err.to_string()))?;
    if e.segments {
        // the segments' shapes (a ball's and a bed's surfaces have their own contacts)
        let carried: Vec<usize> = (0..e.ball.len())
            .filter_map(|k| model.body_index(&ball_name(&e.ball[k], k)))
            .chain(e.trampoline.as_ref().and_then(|_| model.body_index("bed")))
            .collect();
        env.add_shape_contacts(model, ground, law, &carried);
    }
    for (k, b) in e.ball.iter().enumerate() {
        ball_contacts(model, &mut env, ground, b, k)?;
    }
    for (k, h) in e.handhold.iter().enumerate() {
        handhold(model, &mut env, q0, h, k)?;
    }
    Contacts::new(model, env).map_err(|err| bad("environment", err.to_string()))
}

/// The contact law of the feet, sites and segments: compliant (the
/// default) or rigid, checked.
fn contact_law(e: &EnvironmentSpec) -> Result<ContactLaw, SpecError> {
    let law: ContactLaw = match (e.contact, e.rigid) {
        (Some(_), Some(_)) => {
            return Err(bad("environment.rigid", "give either contact (compliant) or rigid, not both"));
        }
        (_, Some(r)) => r.into(),
        (c, None) => c.unwrap_or_default().into(),
    };
    if let Err((field, value)) = law.check() {
        let table = if law.rigid().is_some() { "rigid" } else { "contact" };
        return Err(bad(&format!("environment.{table}.{field}"), format!("{value} is out of range")));
    }
    if law.rigid().is_some() && e.segments {
        return Err(bad(
            "environment.segments",
            "segment ellipsoids touch through the compliant law only (leave out rigid, or set segments = false)",
        ));
    }
    Ok(law)
}

/// The human's foot contacts (both, one or none), on the trampoline's bed
/// when there is one, else on the ground.
fn feet(
    model: &Model,
    e: &EnvironmentSpec,
    env: &mut Environment,
    ground: usize,
    law: ContactLaw,
) -> Result<(), SpecError> {
    let surface = match (&e.trampoline, model.body_index("bed")) {
        (Some(_), Some(b)) => env.add_surface("bed", b, Transform::identity(), SurfaceShape::Plane),
        _ => ground,
    };
    let sides: &[&str] = match e.feet {
        FeetSpec::Both(true) => &["r", "l"],
        FeetSpec::Both(false) => &[],
        FeetSpec::One(Side::Right) => &["r"],
        FeetSpec::One(Side::Left) => &["l"],
    };
    for side in sides {
        env.add_human_foot(model, side, surface, law).map_err(|err| {
            bad("environment.feet", format!("{err}: the foot contacts are the human model's (set feet = false)"))
        })?;
    }
    Ok(())
}

/// Ball `k` on the ground, and the feet's shapes on the ball.
fn ball_contacts(model: &Model, env: &mut Environment, ground: usize, b: &BallSpec, k: usize) -> Result<(), SpecError> {
    let name = ball_name(b, k);
    let law = b.law(k)?;
    let body = model.body_index(&name).ok_or_else(|| bad(&format!("environment.ball[{k}]"), "not in the model"))?;
    let surface = env.add_surface(name.clone(), body, Transform::identity(), SurfaceShape::Sphere { radius: b.radius });
    env.add_contact(Contact {
        name: name.clone(),
        body,
        placement: Transform::identity(),
        shape: ContactShape::Sphere { radius: b.radius },
        surface: ground,
        law: law.into(),
        group: Some(name.clone()),
    });
    for foot in ["foot_r", "foot_l"] {
        let Some(fb) = model.body_index(foot) else { continue };
        for (n, s) in model.shapes().iter().filter(|s| s.body == fb).enumerate() {
            let shape = match s.geometry {
                Geometry::Ellipsoid { semi_axes } => ContactShape::Ellipsoid { semi_axes },
                Geometry::Sphere { radius } => ContactShape::Sphere { radius },
                Geometry::Box { .. } => continue,
            };
            env.add_contact(Contact {
                // one contact per shape of the foot (the human's foot has one)
                name: if n == 0 { format!("{name}_{foot}") } else { format!("{name}_{foot}_{n}") },
                body: fb,
                placement: s.placement,
                shape,
                surface,
                law: law.into(),
                group: Some(format!("{name}_{foot}")),
            });
        }
    }
    Ok(())
}

/// Handhold `k`: its site held where it is at `q0`, by a spherical or a
/// revolute grip.
fn handhold(model: &Model, env: &mut Environment, q0: &[f64], h: &HandholdSpec, k: usize) -> Result<(), SpecError> {
    let key = |f: &str| format!("environment.handhold[{k}].{f}");
    let frame = model
        .frame_index(&h.site)
        .map(|i| &model.frames()[i])
        .ok_or_else(|| bad(&key("site"), format!("\"{}\" is not a site of the model", h.site)))?;
    let grip = match h.grip.unwrap_or(GripSpec::Spherical) {
        GripSpec::Spherical => Grip::Spherical,
        GripSpec::Revolute => {
            let axis = Vector3::from(h.axis.unwrap_or([0.0, 1.0, 0.0]));
            match axis.try_normalize(0.0).filter(|a| a.iter().all(|x| x.is_finite())) {
                Some(axis) => Grip::Revolute { axis },
                None => return Err(bad(&key("axis"), format!("{:?}, expected a non-zero vector", h.axis))),
            }
        }
    };
    if h.axis.is_some() && grip == Grip::Spherical {
        return Err(bad(&key("axis"), "an axis is for revolute grips (set grip = \"revolute\")"));
    }
    let mut data = model.data();
    crate::algorithms::forward_kinematics(model, &mut data, q0).map_err(|err| bad(&key("site"), err.to_string()))?;
    let anchor = data.placement(frame.body).act_point(&frame.placement.trans);
    let name = h.name.clone().unwrap_or_else(|| format!("bar_{}", h.site));
    env.add_handhold(model, q0, name, frame.body, anchor, grip).map_err(|err| bad(&key("site"), err.to_string()))?;
    Ok(())
}
