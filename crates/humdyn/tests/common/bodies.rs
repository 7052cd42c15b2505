//! Bodies for the contact tests: a free ball on the ground and a block on
//! four corner contacts.

use humdyn::contact::{ContactLaw, ContactShape, Contacts, Environment, add_ball};
use humdyn::model::Model;
use humdyn::model::{ModelBuilder, ModelSpec};
use humdyn::sim::JointForces;
use humdyn::spatial::Transform;
use nalgebra::Vector3;

/// A solid ball of mass `m` and radius `r`, its centre at `z`.
pub fn ball_model(m: f64, r: f64, z: f64, gravity: f64) -> Model {
    let mut spec = ModelSpec::new("ball");
    spec.gravity = Vector3::new(0.0, 0.0, -gravity);
    add_ball(&mut spec, "ball", m, r, Vector3::new(0.0, 0.0, z));
    spec.poses.clear();
    ModelBuilder::from_spec(spec).build().expect("ball model")
}

/// The joint forces of a ball model (body 1, radius `r`) whose sphere
/// touches the ground plane through the origin with normal `normal`, under
/// `law`, without joint damping.
pub fn ball_on_ground(model: &Model, r: f64, law: impl Into<ContactLaw>, normal: Vector3<f64>) -> JointForces {
    let mut env = Environment::new();
    let ground = env.add_ground(0.0, normal);
    env.add_contact(humdyn::contact::Contact {
        name: "ball".into(),
        body: 1,
        placement: Transform::identity(),
        shape: ContactShape::Sphere { radius: r },
        surface: ground,
        law: law.into(),
        group: Some("ball".into()),
    });
    let mut forces = JointForces::new(model);
    forces.damping = false;
    forces.contacts = Some(Contacts::new(model, env).expect("environment"));
    forces
}

/// A block of mass `m` with half extents `(a, b, h)` on four corner point
/// contacts, gravity `g` (world).
pub fn block_on_ground(
    m: f64,
    half: Vector3<f64>,
    g: Vector3<f64>,
    law: impl Into<ContactLaw>,
) -> (Model, JointForces) {
    let law = law.into();
    use humdyn::model::{BodySpec, JointType};
    let mut spec = ModelSpec::new("block");
    spec.gravity = g;
    let inertia = nalgebra::Matrix3::from_diagonal(&Vector3::new(
        half.y * half.y + half.z * half.z,
        half.x * half.x + half.z * half.z,
        half.x * half.x + half.y * half.y,
    )) * (m / 3.0);
    spec.bodies.push(BodySpec::new(
        "block",
        "world",
        "block",
        JointType::Free,
        Transform::identity(),
        m,
        Vector3::zeros(),
        inertia,
    ));
    let model = ModelBuilder::from_spec(spec).build().expect("block");
    let mut env = Environment::new();
    let ground = env.add_ground(0.0, Vector3::z());
    for (k, (sx, sy)) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)].into_iter().enumerate() {
        env.add_contact(humdyn::contact::Contact {
            name: format!("corner_{k}"),
            body: 1,
            placement: Transform::from_translation(Vector3::new(sx * half.x, sy * half.y, -half.z)),
            shape: ContactShape::Point,
            surface: ground,
            law,
            group: Some("block".into()),
        });
    }
    let mut forces = JointForces::new(&model);
    forces.damping = false;
    forces.contacts = Some(Contacts::new(&model, env).expect("environment"));
    (model, forces)
}
