//! The quantities compared between two samples of one system, each as a distance in its
//! own unit. A sample is a list of bodies — rigid (payload, vehicles: x, v, R, Ω) and
//! links (point mass x, v; direction q, ω) — and the inputs of every vehicle, so that a
//! single vehicle with its cable (Ch. 2–3) and an assembly (Ch. 4) are compared by the
//! same code.

use slung_geometry::{log_so3, Mat3, Vec3};
use slung_models::{PayloadAssembly, System, VehicleModel};
use slung_plant::{AssemblyState, Input, State, SystemState};

/// What a compared quantity is, which fixes its unit and default tolerance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A body position, m.
    Position,
    /// An attitude or link-direction angle, rad.
    Angle,
    /// A body velocity, m/s.
    Velocity,
    /// A body rate or link angular velocity, rad/s.
    Rate,
    /// The control input (|Δf| N + ‖ΔM‖ N m), for closed loops.
    Input,
}

impl Kind {
    /// The unit, for reports.
    pub fn unit(self) -> &'static str {
        match self {
            Kind::Position => "m",
            Kind::Angle => "rad",
            Kind::Velocity => "m/s",
            Kind::Rate => "rad/s",
            Kind::Input => "N, N m",
        }
    }
}

/// How a body turns: a rigid body's attitude or a link's direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Orientation {
    /// R (body → inertial) and Ω (body frame).
    Rigid { r: Mat3, omega: Vec3 },
    /// q ∈ S² and ω (inertial, q·ω = 0).
    Link { q: Vec3, omega: Vec3 },
}

/// One body of a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodySample {
    /// Position of its centre of mass (a link: its point mass), m, thesis frame.
    pub x: Vec3,
    /// Its velocity, m/s.
    pub v: Vec3,
    /// Its attitude or direction.
    pub orientation: Orientation,
}

/// One sample of a run: the bodies at an output time and the inputs held from it.
#[derive(Clone, Debug)]
pub struct Sample {
    /// t, s.
    pub t: f64,
    /// The bodies, in the order of the system's [`Layout`].
    pub bodies: Vec<BodySample>,
    /// The input of every vehicle, held over the step starting there.
    pub inputs: Vec<Input>,
    /// The controller's diagnostics row there (the `control.csv` columns); empty for an
    /// open loop.
    pub control: Vec<f64>,
}

/// Whether a body is rigid or a cable link.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    /// A rigid body on SE(3).
    Rigid,
    /// A cable link on S².
    Link,
}

/// The names of a system's bodies and vehicles, in sample order.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Every body with its kind.
    pub bodies: Vec<(String, BodyKind)>,
    /// Every vehicle (one input each).
    pub vehicles: Vec<String>,
}

impl Layout {
    /// The layout of a system of either kind.
    pub fn of(model: &System) -> Self {
        match model {
            System::Vehicle(m) => Self::vehicle(m),
            System::Assembly(m) => Self::assembly(m),
        }
    }

    /// A quadrotor with its cable: the vehicle, then links vehicle to payload.
    pub fn vehicle(model: &VehicleModel) -> Self {
        let mut bodies = vec![(model.quadrotor.name.clone(), BodyKind::Rigid)];
        bodies.extend(model.cable.iter().map(|l| (l.name.clone(), BodyKind::Link)));
        Self {
            bodies,
            vehicles: vec![model.quadrotor.name.clone()],
        }
    }

    /// An assembly: the payload, then per vehicle its links (vehicle to payload) and the
    /// vehicle.
    pub fn assembly(model: &PayloadAssembly) -> Self {
        let mut bodies = vec![(model.payload.name.clone(), BodyKind::Rigid)];
        for c in &model.carriers {
            bodies.extend(c.cable.iter().map(|l| (l.name.clone(), BodyKind::Link)));
            bodies.push((c.quadrotor.name.clone(), BodyKind::Rigid));
        }
        Self {
            bodies,
            vehicles: model
                .carriers
                .iter()
                .map(|c| c.quadrotor.name.clone())
                .collect(),
        }
    }
}

/// How the components of a quantity are measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A vector: Euclidean distance.
    Vector,
    /// The nine entries of R: ‖R − R_ref‖_F/√2 (the angle to first order).
    Rotation,
    /// A direction q: the angle after normalising.
    Direction,
    /// (f, M): |Δf| + ‖ΔM‖.
    Input,
}

/// One compared quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// Name, e.g. "payload position".
    pub name: String,
    /// Kind (unit, tolerance).
    pub kind: Kind,
    /// How its components are measured.
    pub shape: Shape,
}

/// The compared quantities of a layout, in order: per body position, attitude or
/// direction, velocity, rate; then per vehicle its input.
pub fn quantities(layout: &Layout) -> Vec<Quantity> {
    let q = |name: String, kind, shape| Quantity { name, kind, shape };
    let mut v = Vec::new();
    for (b, k) in &layout.bodies {
        v.push(q(format!("{b} position"), Kind::Position, Shape::Vector));
        match k {
            BodyKind::Rigid => {
                v.push(q(format!("{b} attitude"), Kind::Angle, Shape::Rotation));
                v.push(q(format!("{b} velocity"), Kind::Velocity, Shape::Vector));
                v.push(q(format!("{b} body rate"), Kind::Rate, Shape::Vector));
            }
            BodyKind::Link => {
                v.push(q(format!("{b} direction"), Kind::Angle, Shape::Direction));
                v.push(q(format!("{b} velocity"), Kind::Velocity, Shape::Vector));
                v.push(q(
                    format!("{b} angular velocity"),
                    Kind::Rate,
                    Shape::Vector,
                ));
            }
        }
    }
    for name in &layout.vehicles {
        v.push(q(format!("{name} input"), Kind::Input, Shape::Input));
    }
    v
}

/// The names and kinds of the quantities of a single-vehicle model.
pub fn quantity_names(model: &VehicleModel) -> Vec<(String, Kind)> {
    quantities(&Layout::vehicle(model))
        .into_iter()
        .map(|q| (q.name, q.kind))
        .collect()
}

fn angle_between(a: &Vec3, b: &Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The sample of a single vehicle's state.
fn vehicle_sample(model: &VehicleModel, s: &State, input: &Input, control: &[f64]) -> Sample {
    let mut bodies = vec![BodySample {
        x: s.body.x,
        v: s.body.v,
        orientation: Orientation::Rigid {
            r: s.body.r,
            omega: s.body.omega,
        },
    }];
    let (p, v) = (s.link_positions(model), s.link_velocities(model));
    for (i, l) in s.links.iter().enumerate() {
        bodies.push(BodySample {
            x: p[i],
            v: v[i],
            orientation: Orientation::Link {
                q: l.q,
                omega: l.omega,
            },
        });
    }
    Sample {
        t: s.t,
        bodies,
        inputs: vec![*input],
        control: control.to_vec(),
    }
}

/// The sample of an assembly's state, in the order of [`Layout::assembly`].
fn assembly_sample(
    model: &PayloadAssembly,
    s: &AssemblyState,
    inputs: &[Input],
    control: &[f64],
) -> Sample {
    let p = &s.payload;
    let mut bodies = vec![BodySample {
        x: p.x,
        v: p.v,
        orientation: Orientation::Rigid {
            r: p.r,
            omega: p.omega,
        },
    }];
    for (i, c) in s.carriers.iter().enumerate() {
        for (pt, l) in s.link_points(model, i).iter().zip(&c.links) {
            bodies.push(BodySample {
                x: pt.x,
                v: pt.v,
                orientation: Orientation::Link {
                    q: l.q,
                    omega: l.omega,
                },
            });
        }
        let vb = s.vehicle(model, i);
        bodies.push(BodySample {
            x: vb.x,
            v: vb.v,
            orientation: Orientation::Rigid {
                r: vb.r,
                omega: vb.omega,
            },
        });
    }
    Sample {
        t: s.t,
        bodies,
        inputs: inputs.to_vec(),
        control: control.to_vec(),
    }
}

/// The sample of a state of either kind, in the order of [`Layout::of`] its model.
pub fn sample(model: &System, s: &SystemState, inputs: &[Input], control: &[f64]) -> Sample {
    match (model, s) {
        (System::Vehicle(m), SystemState::Vehicle(s)) => vehicle_sample(
            m,
            s,
            &inputs.first().copied().unwrap_or_else(Input::zero),
            control,
        ),
        (System::Assembly(m), SystemState::Assembly(s)) => assembly_sample(m, s, inputs, control),
        // A state of another kind than its model has no bodies to compare.
        _ => Sample {
            t: s.t(),
            bodies: Vec::new(),
            inputs: inputs.to_vec(),
            control: control.to_vec(),
        },
    }
}

/// The distances between `a` and `b` for each quantity of [`quantities`].
pub fn compare(a: &Sample, b: &Sample, out: &mut Vec<f64>) {
    out.clear();
    for (x, y) in a.bodies.iter().zip(&b.bodies) {
        out.push((x.x - y.x).norm());
        match (&x.orientation, &y.orientation) {
            (Orientation::Rigid { r: ra, omega: wa }, Orientation::Rigid { r: rb, omega: wb }) => {
                out.push(log_so3(&(ra.transpose() * rb)).norm());
                out.push((x.v - y.v).norm());
                out.push((wa - wb).norm());
            }
            (Orientation::Link { q: qa, omega: wa }, Orientation::Link { q: qb, omega: wb }) => {
                out.push(angle_between(qa, qb));
                out.push((x.v - y.v).norm());
                out.push((wa - wb).norm());
            }
            _ => {
                out.extend([f64::INFINITY; 3]);
            }
        }
    }
    for (u, w) in a.inputs.iter().zip(&b.inputs) {
        out.push((u.f - w.f).abs() + (u.moment - w.moment).norm());
    }
}

/// The quantities of one sample as vectors (for Richardson extrapolation), in the order
/// of [`quantities`]: position / velocity / rate vectors as they are, attitudes as the
/// nine entries of R, link directions as q, the input as (f, M).
pub fn components(s: &Sample) -> Vec<Vec<f64>> {
    let v3 = |v: &Vec3| vec![v.x, v.y, v.z];
    let mut out = Vec::new();
    for b in &s.bodies {
        out.push(v3(&b.x));
        match &b.orientation {
            Orientation::Rigid { r, omega } => {
                out.push(r.iter().copied().collect());
                out.push(v3(&b.v));
                out.push(v3(omega));
            }
            Orientation::Link { q, omega } => {
                out.push(v3(q));
                out.push(v3(&b.v));
                out.push(v3(omega));
            }
        }
    }
    for u in &s.inputs {
        out.push(vec![u.f, u.moment.x, u.moment.y, u.moment.z]);
    }
    out
}

/// The distance between an extrapolated component vector and the reference's, in the
/// quantity's unit (see [`Shape`]; the extrapolated R is not exactly a rotation).
pub fn component_distance(shape: Shape, x: &[f64], r: &[f64]) -> f64 {
    let d = || -> f64 {
        x.iter()
            .zip(r)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    match shape {
        Shape::Vector => d(),
        Shape::Rotation => d() / std::f64::consts::SQRT_2,
        Shape::Direction => {
            let a = Vec3::new(x[0], x[1], x[2]).normalize();
            let b = Vec3::new(r[0], r[1], r[2]);
            angle_between(&a, &b)
        }
        Shape::Input => {
            (x[0] - r[0]).abs()
                + ((x[1] - r[1]).powi(2) + (x[2] - r[2]).powi(2) + (x[3] - r[3]).powi(2)).sqrt()
        }
    }
}
