//! The replay page: one self-contained HTML file — the scene, the meshes and the frames
//! as one JSON block (frame values as little-endian f64, base64url), the viewer's
//! script and styles — from `template.html`, `viewer.js` and `viewer.css` beside this
//! file. Nothing in it refers to anything outside it.

use nalgebra::Vector3;
use serde_json::{json, Value};

use super::frames::Frames;
use super::meshes::meshes;
use super::runs::RunDir;
use super::scene::{PayloadScene, Scene};

const TEMPLATE: &str = include_str!("template.html");
const SCRIPT: &str = include_str!("viewer.js");
const STYLE: &str = include_str!("viewer.css");

/// The version of the page's data block.
pub const FORMAT: u32 = 1;

/// base64url (RFC 4648 §5), no padding: the data never holds a `/` or a `+`.
pub fn base64url(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (c.get(1).copied().unwrap_or(0) as u32) << 8
            | c.get(2).copied().unwrap_or(0) as u32;
        for k in 0..=c.len() {
            s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
        }
    }
    s
}

fn f64s(values: &[f64]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    base64url(&bytes)
}

fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The labels of the runs: the plant, with the directory when two runs share a plant.
pub fn labels(runs: &[RunDir]) -> Vec<String> {
    runs.iter()
        .map(|r| {
            let shared = runs.iter().filter(|o| o.plant() == r.plant()).count() > 1;
            if shared {
                format!("{} ({})", r.plant(), r.dir.display())
            } else {
                r.plant().to_string()
            }
        })
        .collect()
}

/// The lowest point any body reaches over the frames (the largest z, e₃ down), m, and
/// the bounding box of every body position.
fn extent(scene: &Scene, frames: &Frames) -> (f64, [f64; 3], [f64; 3]) {
    let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
    let mut lowest = f64::MIN;
    let width = frames.channels.len();
    let at = |name: String| frames.channels.iter().position(|c| *c == name);
    for body in scene.bodies() {
        let Some(j) = at(format!("{body}.x")) else {
            continue;
        };
        let shape = match &scene.payload {
            PayloadScene::Rigid { name, shape } if name == body => {
                at(format!("{body}.R31")).map(|r| (shape, r))
            }
            _ => None,
        };
        let radius = scene.body_radius(body);
        for run in &frames.runs {
            for row in run.values.chunks(width) {
                for a in 0..3 {
                    lo[a] = lo[a].min(row[j + a]);
                    hi[a] = hi[a].max(row[j + a]);
                }
                let depth = match shape {
                    Some((s, r)) => s.depth(&Vector3::new(row[r], row[r + 1], row[r + 2])),
                    None => radius,
                };
                lowest = lowest.max(row[j + 2] + depth);
            }
        }
    }
    (lowest, lo, hi)
}

/// The page's data block.
pub fn data(scene: &Scene, runs: &[RunDir], frames: &Frames, fps: f64) -> Value {
    let (lowest, lo, hi) = extent(scene, frames);
    let first = &runs[0];
    let scenario = first.record.get("scenario");
    let field = |k: &str| {
        scenario
            .and_then(|s| s.get(k))
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_string()
    };
    let labels = labels(runs);
    json!({
        "format": FORMAT,
        "generator": format!("slung {} replay", env!("CARGO_PKG_VERSION")),
        "title": first.scenario_name().unwrap_or(&scene.model),
        "description": field("description"),
        "fps": fps,
        "stride": frames.stride,
        "output_step": frames.output_step,
        "times": frames.times,
        "rows": frames.rows,
        "channels": frames.channels,
        "position_columns": frames.position_columns,
        "scene": scene.to_json(),
        "meshes": meshes(scene),
        "bounds": {"min": lo, "max": hi},
        "ground_z": lowest.max(0.0),
        "runs": runs.iter().zip(&frames.runs).zip(&labels).enumerate().map(|(i, ((r, f), label))| json!({
            "label": label,
            "plant": r.plant(),
            "dir": r.dir.display().to_string(),
            "style": if i == 0 { "solid" } else { "ghost" },
            "interpolated": f.interpolated,
            "closed_loop": r.control.is_some(),
            "data": f64s(&f.values),
            "diff": if i == 0 { Value::Null } else { json!({
                "now": f.diff_now,
                "column": f.diff_column,
                "max": f.diff_max.as_ref().map(|(v, c, t)| json!({"value": v, "column": c, "t": t})),
            })},
        })).collect::<Vec<_>>(),
    })
}

/// The whole page for `data`.
pub fn page(data: &Value) -> String {
    // `<` only occurs inside JSON strings, where \u003c means the same: nothing in the
    // block can close the script element.
    let json = data.to_string().replace('<', "\\u003c");
    let title = data
        .get("title")
        .and_then(Value::as_str)
        .unwrap_or("replay");
    fill(
        TEMPLATE,
        &[
            ("{{TITLE}}", &escape_html(title)),
            ("/*{{STYLE}}*/", STYLE),
            ("{{DATA}}", &json),
            ("/*{{SCRIPT}}*/", SCRIPT),
        ],
    )
}

/// `template` with each marker, in the order they appear, replaced by its text, in one
/// pass (nothing inserted is searched again).
fn fill(template: &str, parts: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + parts.iter().map(|p| p.1.len()).sum::<usize>());
    let mut rest = template;
    for (marker, text) in parts {
        let i = rest
            .find(marker)
            .unwrap_or_else(|| panic!("template.html has no {marker} after the previous marker"));
        out.push_str(&rest[..i]);
        out.push_str(text);
        rest = &rest[i + marker.len()..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64url_matches_rfc4648_without_padding() {
        assert_eq!(base64url(b""), "");
        assert_eq!(base64url(b"f"), "Zg");
        assert_eq!(base64url(b"fo"), "Zm8");
        assert_eq!(base64url(b"foo"), "Zm9v");
        assert_eq!(base64url(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64url(&[0xfb, 0xff]), "-_8");
    }
}
