//! The quantities compared between two states of one model, each as a distance in its
//! own unit.

use slung_geometry::{log_so3, Vec3};
use slung_models::VehicleModel;
use slung_plant::{Input, State};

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

/// One sample of a run: the state at an output time and the input held from it.
#[derive(Clone, Debug)]
pub struct Sample {
    /// The state.
    pub state: State,
    /// The input held over the step starting there.
    pub input: Input,
    /// The controller's diagnostics row there (the `control.csv` columns); empty for an
    /// open loop.
    pub control: Vec<f64>,
}

/// The compared quantities of `model`, in order, with their kinds.
pub fn quantity_names(model: &VehicleModel) -> Vec<(String, Kind)> {
    let q = &model.quadrotor.name;
    let mut v = vec![
        (format!("{q} position"), Kind::Position),
        (format!("{q} attitude"), Kind::Angle),
        (format!("{q} velocity"), Kind::Velocity),
        (format!("{q} body rate"), Kind::Rate),
    ];
    for l in &model.cable {
        v.push((format!("{} position", l.name), Kind::Position));
        v.push((format!("{} direction", l.name), Kind::Angle));
        v.push((format!("{} velocity", l.name), Kind::Velocity));
        v.push((format!("{} angular velocity", l.name), Kind::Rate));
    }
    v.push((format!("{q} input"), Kind::Input));
    v
}

fn angle_between(a: &Vec3, b: &Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The distances between `a` and `b` for each quantity of [`quantity_names`].
pub fn compare(model: &VehicleModel, a: &Sample, b: &Sample, out: &mut Vec<f64>) {
    out.clear();
    let (sa, sb) = (&a.state, &b.state);
    out.push((sa.body.x - sb.body.x).norm());
    out.push(log_so3(&(sa.body.r.transpose() * sb.body.r)).norm());
    out.push((sa.body.v - sb.body.v).norm());
    out.push((sa.body.omega - sb.body.omega).norm());
    let (pa, pb) = (sa.link_positions(model), sb.link_positions(model));
    let (va, vb) = (sa.link_velocities(model), sb.link_velocities(model));
    for i in 0..model.link_count() {
        out.push((pa[i] - pb[i]).norm());
        out.push(angle_between(&sa.links[i].q, &sb.links[i].q));
        out.push((va[i] - vb[i]).norm());
        out.push((sa.links[i].omega - sb.links[i].omega).norm());
    }
    out.push((a.input.f - b.input.f).abs() + (a.input.moment - b.input.moment).norm());
}

/// The quantities of one sample as vectors (for Richardson extrapolation), in the order
/// of [`quantity_names`]: position / velocity / rate vectors as they are, attitudes as the
/// nine entries of R, link directions as q, the input as (f, M).
pub fn components(model: &VehicleModel, s: &Sample) -> Vec<Vec<f64>> {
    let st = &s.state;
    let v3 = |v: &Vec3| vec![v.x, v.y, v.z];
    let mut out = vec![
        v3(&st.body.x),
        st.body.r.iter().copied().collect(),
        v3(&st.body.v),
        v3(&st.body.omega),
    ];
    let (p, v) = (st.link_positions(model), st.link_velocities(model));
    for i in 0..model.link_count() {
        out.push(v3(&p[i]));
        out.push(v3(&st.links[i].q));
        out.push(v3(&v[i]));
        out.push(v3(&st.links[i].omega));
    }
    out.push(vec![
        s.input.f,
        s.input.moment.x,
        s.input.moment.y,
        s.input.moment.z,
    ]);
    out
}

/// The distance between an extrapolated component vector and the reference's, in the
/// quantity's unit: Euclidean for vectors; for an attitude ‖R − R_ref‖_F/√2 (equal to the
/// angle to first order; the extrapolated R is not exactly a rotation); for a direction
/// the angle after normalising.
pub fn component_distance(kind_is_attitude: bool, kind: Kind, x: &[f64], r: &[f64]) -> f64 {
    let d: f64 = x
        .iter()
        .zip(r)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    match kind {
        Kind::Angle if kind_is_attitude => d / std::f64::consts::SQRT_2,
        Kind::Angle => {
            let a = Vec3::new(x[0], x[1], x[2]).normalize();
            let b = Vec3::new(r[0], r[1], r[2]);
            angle_between(&a, &b)
        }
        Kind::Input => {
            x.iter()
                .zip(r)
                .enumerate()
                .map(|(i, (a, b))| if i == 0 { (a - b).abs() } else { 0.0 })
                .sum::<f64>()
                + ((x[1] - r[1]).powi(2) + (x[2] - r[2]).powi(2) + (x[3] - r[3]).powi(2)).sqrt()
        }
        _ => d,
    }
}
