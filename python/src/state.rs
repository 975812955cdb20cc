//! States and inputs between numpy and the harness, in the thesis frame (e₃ down, R
//! body → inertial, Ω body frame, link q from the vehicle toward the payload, ω
//! inertial), SI units.
//!
//! A state is a `dict`. Ch. 2–3 (one vehicle with its cable of n links): `t`, `x`, `v`
//! (3,), `R` (3, 3), `Omega` (3,), `q`, `omega` (n, 3), and the links' point masses
//! `link_x`, `link_v` (n, 3). Ch. 4 (N vehicles carrying a rigid payload): `t`,
//! `payload_x`, `payload_v` (3,), `payload_R` (3, 3), `payload_Omega` (3,); the vehicles
//! `x`, `v` (N, 3), `R` (N, 3, 3), `Omega` (N, 3); per cable lists of N arrays `q`,
//! `omega`, `link_x`, `link_v` (nᵢ, 3). Reading one back (`reset`, a thesis controller's
//! `step`) takes the coordinates the plant integrates in and ignores the rest.

use nalgebra::{Matrix3, Vector3};
use numpy::ndarray::{Array2, Array3};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use slung_geometry::{Mat3, Vec3};
use slung_models::System;
use slung_plant::{
    AssemblyState, CarrierState, Input, LinkState, PointMotion, RigidBodyState, State, SystemState,
};

fn vec3<'py>(py: Python<'py>, v: &Vec3) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

fn mat3<'py>(py: Python<'py>, m: &Mat3) -> Bound<'py, PyAny> {
    let a = Array2::from_shape_fn((3, 3), |(i, j)| m[(i, j)]);
    a.into_pyarray(py).into_any()
}

fn rows<'py>(py: Python<'py>, vs: impl ExactSizeIterator<Item = Vec3>) -> Bound<'py, PyAny> {
    let n = vs.len();
    let mut a = Array2::zeros((n, 3));
    for (i, v) in vs.enumerate() {
        for j in 0..3 {
            a[(i, j)] = v[j];
        }
    }
    a.into_pyarray(py).into_any()
}

fn links<'py>(
    py: Python<'py>,
    d: &Bound<'py, PyDict>,
    l: &[LinkState],
    p: &[PointMotion],
) -> PyResult<()> {
    d.set_item("q", rows(py, l.iter().map(|l| l.q)))?;
    d.set_item("omega", rows(py, l.iter().map(|l| l.omega)))?;
    d.set_item("link_x", rows(py, p.iter().map(|p| p.x)))?;
    d.set_item("link_v", rows(py, p.iter().map(|p| p.v)))?;
    Ok(())
}

/// `s` as a dict of numpy arrays (module docs).
pub fn to_dict<'py>(
    py: Python<'py>,
    system: &System,
    s: &SystemState,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", s.t())?;
    match s {
        SystemState::Vehicle(v) => {
            let b = &v.body;
            d.set_item("x", vec3(py, &b.x))?;
            d.set_item("v", vec3(py, &b.v))?;
            d.set_item("R", mat3(py, &b.r))?;
            d.set_item("Omega", vec3(py, &b.omega))?;
            links(py, &d, &v.links, &s.link_points(system, 0))?;
        }
        SystemState::Assembly(a) => {
            let p = &a.payload;
            d.set_item("payload_x", vec3(py, &p.x))?;
            d.set_item("payload_v", vec3(py, &p.v))?;
            d.set_item("payload_R", mat3(py, &p.r))?;
            d.set_item("payload_Omega", vec3(py, &p.omega))?;
            let n = a.carriers.len();
            let bodies: Vec<RigidBodyState> = (0..n).map(|i| s.vehicle(system, i)).collect();
            d.set_item("x", rows(py, bodies.iter().map(|b| b.x)))?;
            d.set_item("v", rows(py, bodies.iter().map(|b| b.v)))?;
            let r = Array3::from_shape_fn((n, 3, 3), |(k, i, j)| bodies[k].r[(i, j)]);
            d.set_item("R", r.into_pyarray(py))?;
            d.set_item("Omega", rows(py, bodies.iter().map(|b| b.omega)))?;
            let (mut q, mut w, mut lx, mut lv) = (vec![], vec![], vec![], vec![]);
            for (i, c) in a.carriers.iter().enumerate() {
                let pts = s.link_points(system, i);
                q.push(rows(py, c.links.iter().map(|l| l.q)));
                w.push(rows(py, c.links.iter().map(|l| l.omega)));
                lx.push(rows(py, pts.iter().map(|p| p.x)));
                lv.push(rows(py, pts.iter().map(|p| p.v)));
            }
            d.set_item("q", PyList::new(py, q)?)?;
            d.set_item("omega", PyList::new(py, w)?)?;
            d.set_item("link_x", PyList::new(py, lx)?)?;
            d.set_item("link_v", PyList::new(py, lv)?)?;
        }
    }
    Ok(d)
}

/// The numbers of `obj` as an array of exactly `shape`, row-major, every one finite;
/// `what` names it in errors.
pub fn numbers(obj: &Bound<'_, PyAny>, what: &str, shape: &[usize]) -> PyResult<Vec<f64>> {
    let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj.extract().map_err(|e| {
        PyTypeError::new_err(format!(
            "{what}: expected an array of numbers of shape {shape:?}, got {} ({e})",
            obj.get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })?;
    if a.shape() != shape {
        return Err(PyValueError::new_err(format!(
            "{what}: expected shape {shape:?}, got {:?}",
            a.shape()
        )));
    }
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{what}: element {k} (row-major) is {}, not a finite number",
            v[k]
        )));
    }
    Ok(v)
}

fn item<'py>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(key)?
        .ok_or_else(|| PyValueError::new_err(format!("state: no `{key}`")))
}

fn get3(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Vec3> {
    Ok(Vec3::from_column_slice(&numbers(
        &item(d, key)?,
        &format!("state[{key:?}]"),
        &[3],
    )?))
}

fn get33(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Mat3> {
    Ok(Matrix3::from_row_slice(&numbers(
        &item(d, key)?,
        &format!("state[{key:?}]"),
        &[3, 3],
    )?))
}

fn link_states(
    q: &Bound<'_, PyAny>,
    w: &Bound<'_, PyAny>,
    n: usize,
    what: &str,
) -> PyResult<Vec<LinkState>> {
    let q = numbers(q, &format!("state[\"q\"]{what}"), &[n, 3])?;
    let w = numbers(w, &format!("state[\"omega\"]{what}"), &[n, 3])?;
    Ok((0..n)
        .map(|i| LinkState {
            q: Vector3::from_column_slice(&q[3 * i..3 * i + 3]),
            omega: Vector3::from_column_slice(&w[3 * i..3 * i + 3]),
        })
        .collect())
}

fn time(d: &Bound<'_, PyDict>) -> PyResult<f64> {
    match d.get_item("t")? {
        None => Ok(0.0),
        Some(t) => {
            let t: f64 = t
                .extract()
                .map_err(|_| PyTypeError::new_err("state[\"t\"]: expected a number"))?;
            if t.is_finite() {
                Ok(t)
            } else {
                Err(PyValueError::new_err(format!(
                    "state[\"t\"] is {t}, not a finite number"
                )))
            }
        }
    }
}

/// A state of `system` from a dict (module docs); shapes and finiteness are checked
/// here, the manifold by the plant or controller that takes it.
pub fn from_dict(system: &System, obj: &Bound<'_, PyAny>) -> PyResult<SystemState> {
    let d = obj.cast::<PyDict>().map_err(|_| {
        PyTypeError::new_err("state: expected a dict of arrays (as plant.state() gives)")
    })?;
    let t = time(d)?;
    match system {
        System::Vehicle(m) => {
            let n = m.cable.len();
            Ok(SystemState::Vehicle(State {
                t,
                body: RigidBodyState {
                    x: get3(d, "x")?,
                    v: get3(d, "v")?,
                    r: get33(d, "R")?,
                    omega: get3(d, "Omega")?,
                },
                links: link_states(&item(d, "q")?, &item(d, "omega")?, n, "")?,
            }))
        }
        System::Assembly(m) => {
            let n = m.carriers.len();
            let r = numbers(&item(d, "R")?, "state[\"R\"]", &[n, 3, 3])?;
            let w = numbers(&item(d, "Omega")?, "state[\"Omega\"]", &[n, 3])?;
            let list = |key: &str| -> PyResult<Vec<Bound<'_, PyAny>>> {
                let l: Vec<Bound<'_, PyAny>> = item(d, key)?.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "state[{key:?}]: expected a list of {n} arrays, one per cable"
                    ))
                })?;
                if l.len() != n {
                    return Err(PyValueError::new_err(format!(
                        "state[{key:?}]: {} arrays for {n} cables",
                        l.len()
                    )));
                }
                Ok(l)
            };
            let (q, om) = (list("q")?, list("omega")?);
            let mut carriers = Vec::with_capacity(n);
            for (i, c) in m.carriers.iter().enumerate() {
                carriers.push(CarrierState {
                    r: Matrix3::from_row_slice(&r[9 * i..9 * i + 9]),
                    omega: Vector3::from_column_slice(&w[3 * i..3 * i + 3]),
                    links: link_states(&q[i], &om[i], c.cable.len(), &format!("[{i}]"))?,
                });
            }
            Ok(SystemState::Assembly(AssemblyState {
                t,
                payload: RigidBodyState {
                    x: get3(d, "payload_x")?,
                    v: get3(d, "payload_v")?,
                    r: get33(d, "payload_R")?,
                    omega: get3(d, "payload_Omega")?,
                },
                carriers,
            }))
        }
    }
}

/// Inputs from `obj` into `out`: one row [f, M₁, M₂, M₃] per vehicle, shape
/// (n_vehicles, 4), or (4,) for one vehicle; every number finite.
pub fn read_inputs(obj: &Bound<'_, PyAny>, out: &mut [Input]) -> PyResult<()> {
    let n = out.len();
    let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj.extract().map_err(|e| {
        PyTypeError::new_err(format!(
            "inputs: expected an array of numbers of shape ({n}, 4), one row [f, M1, M2, M3] per vehicle ({e})"
        ))
    })?;
    let shape = a.shape();
    if !(shape == [n, 4] || (n == 1 && shape == [4])) {
        return Err(PyValueError::new_err(format!(
            "inputs: expected shape ({n}, 4), one row [f, M1, M2, M3] per vehicle, got {shape:?}"
        )));
    }
    let view = a.as_array();
    for (k, &x) in view.iter().enumerate() {
        let i = k / 4;
        if !x.is_finite() {
            return Err(PyValueError::new_err(format!(
                "inputs: vehicle {} {} is {x}, not a finite number",
                i + 1,
                ["f", "M1", "M2", "M3"][k % 4]
            )));
        }
        let u = &mut out[i];
        match k % 4 {
            0 => u.f = x,
            c => u.moment[c - 1] = x,
        }
    }
    Ok(())
}

/// `inputs` as a numpy array (n_vehicles, 4).
pub fn inputs_array<'py>(py: Python<'py>, inputs: &[Input]) -> Bound<'py, PyAny> {
    let a = Array2::from_shape_fn((inputs.len(), 4), |(i, j)| match j {
        0 => inputs[i].f,
        c => inputs[i].moment[c - 1],
    });
    a.into_pyarray(py).into_any()
}
