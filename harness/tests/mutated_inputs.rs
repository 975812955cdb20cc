//! The mutated-input corpus (docs/reliability.md): every key of every shipped scenario
//! with its value replaced by a wrong type, NaN, ±inf, a negative, zero, 1e300, an empty
//! array (and i64::MAX for a count), and the first component of every numeric array
//! by NaN, ±inf, 1e300 and a string; every element and attribute of the Ch. 4 box
//! (models/ch4-box.urdf) removed, duplicated and given a bad value. Each case goes
//! through the `slung` binary — `slung run` on a copy cut to two control steps for a
//! scenario, `slung check-model` for a URDF — and must be rejected with exit 2 and a
//! message that names the key or the element, or, where the value is legal, run (exit
//! 0). Nothing may panic. The legal cases are counted and printed (`--nocapture`), and
//! the counts are checked, so that the test cannot pass by accepting everything.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use toml::{Table, Value};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// One case: a file to give the binary, what was done to it, and the names a message
/// about it may use (any one will do).
struct Case {
    label: String,
    text: String,
    names: Vec<String>,
}

/// How the cases of one corpus came out.
#[derive(Default)]
struct Tally {
    /// The cases rejected with a message naming the key or element (labels).
    rejected: Vec<String>,
    /// The cases that were legal and ran (labels).
    accepted: Vec<String>,
    /// What went wrong: a panic, another exit status, a message naming nothing.
    failures: Vec<String>,
}

fn slung(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .output()
        .expect("the slung binary runs")
}

/// Runs every case through `command(file, dir)` on two threads and judges the result:
/// exit 2 naming one of the case's names, or exit 0 (legal; `accepted_ok` checks what
/// it wrote).
fn run_cases(
    cases: Vec<Case>,
    ext: &str,
    command: &(dyn Fn(&Path, &Path) -> Output + Sync),
    accepted_ok: &(dyn Fn(&Path) -> bool + Sync),
) -> Tally {
    let tmp = tempfile::tempdir().expect("a temporary directory");
    let next = AtomicUsize::new(0);
    let tally = Mutex::new(Tally::default());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(case) = cases.get(k) else { break };
                let file = tmp.path().join(format!("case{k}.{ext}"));
                std::fs::write(&file, &case.text).expect("a case file");
                let dir = tmp.path().join(format!("out{k}"));
                let out = command(&file, &dir);
                let stderr = String::from_utf8_lossy(&out.stderr);
                let verdict = if stderr.contains("panicked") || stderr.contains("RUST_BACKTRACE") {
                    Err(format!("panicked: {stderr}"))
                } else {
                    match out.status.code() {
                        Some(0) if accepted_ok(&dir) => Ok(true),
                        Some(0) => Err("exit 0 but its outputs are missing".into()),
                        Some(2) if !stderr.starts_with("error: ") => {
                            Err(format!("exit 2 without an error line: {stderr}"))
                        }
                        Some(2) if case.names.iter().any(|n| stderr.contains(n.as_str())) => {
                            Ok(false)
                        }
                        Some(2) => Err(format!(
                            "the message names none of {:?}: {}",
                            case.names,
                            stderr.trim_end()
                        )),
                        other => Err(format!("exit {other:?}: {}", stderr.trim_end())),
                    }
                };
                let mut t = tally.lock().expect("the tally");
                match verdict {
                    Ok(true) => t.accepted.push(case.label.clone()),
                    Ok(false) => t.rejected.push(case.label.clone()),
                    Err(e) => t.failures.push(format!("{}: {e}", case.label)),
                }
                let _ = std::fs::remove_dir_all(&dir);
                let _ = std::fs::remove_file(&file);
            });
        }
    });
    tally.into_inner().expect("the tally")
}

/// The file a case label is about (`ch4-box.urdf: …`).
fn file_of(label: &str) -> &str {
    label.split(": ").next().unwrap_or(label)
}

fn report(what: &str, t: &Tally) {
    println!(
        "{what}: {} cases, {} rejected naming the key or element, {} legal and accepted",
        t.rejected.len() + t.accepted.len() + t.failures.len(),
        t.rejected.len(),
        t.accepted.len()
    );
    let mut per_file = std::collections::BTreeMap::<&str, (usize, usize)>::new();
    for r in &t.rejected {
        per_file.entry(file_of(r)).or_default().0 += 1;
    }
    for a in &t.accepted {
        per_file.entry(file_of(a)).or_default().1 += 1;
    }
    for (file, (rejected, accepted)) in &per_file {
        println!("  {file}: {rejected} rejected, {accepted} accepted");
    }
    for a in &t.accepted {
        println!("  accepted: {a}");
    }
    assert!(
        t.failures.is_empty(),
        "{} of the {what} cases failed:\n{}",
        t.failures.len(),
        t.failures.join("\n")
    );
}

/// Asserts that no accepted case is one of the kinds that no key or element takes.
fn never_legal(t: &Tally, kinds: &[&str]) {
    let wrong: Vec<&String> = t
        .accepted
        .iter()
        .filter(|a| kinds.iter().any(|k| a.contains(k)))
        .collect();
    assert!(wrong.is_empty(), "accepted, but never legal: {wrong:#?}");
}

// ---------------------------------------------------------------------------------
// Scenarios.

/// A part of a key's path: a table key or an index into an array.
#[derive(Clone, Debug)]
enum Seg {
    Key(String),
    Index(usize),
}

/// `initial.vehicles[1].links[0]`, the way the loaders name a key.
fn dotted(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) if s.is_empty() => s.push_str(k),
            Seg::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Every key of `table` below `prefix` (tables and arrays of tables too, and their
/// keys), with its value.
fn keys(table: &Table, prefix: &[Seg], out: &mut Vec<(Vec<Seg>, Value)>) {
    for (k, v) in table {
        let mut p = prefix.to_vec();
        p.push(Seg::Key(k.clone()));
        out.push((p.clone(), v.clone()));
        match v {
            Value::Table(t) => keys(t, &p, out),
            Value::Array(a) if !a.is_empty() && a.iter().all(Value::is_table) => {
                for (i, e) in a.iter().enumerate() {
                    let mut q = p.clone();
                    q.push(Seg::Index(i));
                    if let Value::Table(t) = e {
                        keys(t, &q, out);
                    }
                }
            }
            _ => {}
        }
    }
}

fn value_at<'a>(table: &'a mut Table, path: &[Seg]) -> &'a mut Value {
    let (Seg::Key(first), rest) = path.split_first().expect("a path") else {
        panic!("a path starts with a key")
    };
    let mut v = table.get_mut(first).expect("the key");
    for seg in rest {
        v = match (seg, v) {
            (Seg::Key(k), Value::Table(t)) => t.get_mut(k).expect("the key"),
            (Seg::Index(i), Value::Array(a)) => &mut a[*i],
            _ => panic!("no such path"),
        };
    }
    v
}

fn is_number(v: &Value) -> bool {
    matches!(v, Value::Integer(_) | Value::Float(_))
}

fn negative(v: &Value) -> Value {
    match v {
        Value::Integer(i) => Value::Integer(-i.abs().max(1)),
        Value::Float(f) => Value::Float(if *f == 0.0 { -1.0 } else { -f.abs() }),
        Value::Array(a) if !a.is_empty() && a.iter().all(is_number) => {
            Value::Array(a.iter().map(negative).collect())
        }
        _ => Value::Integer(-1),
    }
}

fn zero(v: &Value) -> Value {
    match v {
        Value::Integer(_) => Value::Integer(0),
        Value::Array(a) if !a.is_empty() && a.iter().all(is_number) => {
            Value::Array(a.iter().map(zero).collect())
        }
        _ => Value::Float(0.0),
    }
}

/// The replacements of a value: (what, value).
fn replacements(v: &Value) -> Vec<(&'static str, Value)> {
    let wrong = if v.is_str() {
        Value::Boolean(true)
    } else {
        Value::String("wrong".into())
    };
    let mut r = vec![
        ("a wrong type", wrong),
        ("NaN", Value::Float(f64::NAN)),
        ("+inf", Value::Float(f64::INFINITY)),
        ("-inf", Value::Float(f64::NEG_INFINITY)),
        ("a negative", negative(v)),
        ("zero", zero(v)),
        ("1e300", Value::Float(1e300)),
        ("an empty array", Value::Array(Vec::new())),
    ];
    if v.is_integer() {
        r.push(("i64::MAX", Value::Integer(i64::MAX)));
    }
    r
}

/// The replacements of the first component of a numeric array.
fn component_replacements() -> Vec<(&'static str, Value)> {
    vec![
        ("NaN", Value::Float(f64::NAN)),
        ("+inf", Value::Float(f64::INFINITY)),
        ("-inf", Value::Float(f64::NEG_INFINITY)),
        ("1e300", Value::Float(1e300)),
        ("a string", Value::String("wrong".into())),
    ]
}

/// The names a message about the key at `path` may use: the key as the loaders write
/// it (`initial.vehicles[1].links[0]`, or without the component index), the table and
/// key (`[model] file`), or the key as TOML's own message quotes the line (`links = `,
/// `[controller]`).
fn key_names(path: &[Seg]) -> Vec<String> {
    let mut names = vec![dotted(path)];
    let mut trimmed = path.to_vec();
    while matches!(trimmed.last(), Some(Seg::Index(_))) {
        trimmed.pop();
    }
    names.push(dotted(&trimmed));
    let (Some(Seg::Key(leaf)), parent) = (trimmed.last(), &trimmed[..trimmed.len() - 1]) else {
        unreachable!("a path ends with a key once its indices are off")
    };
    if !parent.is_empty() {
        names.push(format!("[{}] {leaf}", dotted(parent)));
    }
    // TOML's message shows the offending line: `leaf = …` or the table's header.
    let no_index: Vec<Seg> = trimmed
        .iter()
        .filter(|s| matches!(s, Seg::Key(_)))
        .cloned()
        .collect();
    names.push(format!("| {leaf} = "));
    names.push(format!("[{}]", dotted(&no_index)));
    // A message about the table the key is in, when that is deeper than a top-level
    // table: `controller.phases[0].position is not used …`, `[[initial.links]] has 3
    // entries …`.
    for end in 1..path.len() {
        let prefix = &path[..end];
        if prefix.iter().filter(|s| matches!(s, Seg::Key(_))).count() >= 2 {
            names.push(dotted(prefix));
        }
    }
    names
}

fn number(v: &Value) -> f64 {
    match v {
        Value::Integer(i) => *i as f64,
        Value::Float(f) => *f,
        _ => panic!("not a number: {v}"),
    }
}

/// The cases of one shipped scenario.
fn scenario_cases(path: &Path) -> Vec<Case> {
    let text = std::fs::read_to_string(path).expect("a shipped scenario");
    let mut base: Table = toml::from_str(&text).expect("a shipped scenario is TOML");
    // Two control steps, and the model at an absolute path (the copies are elsewhere).
    let control_step = number(&base["control_step"]);
    base.insert("duration".into(), Value::Float(2.0 * control_step));
    if let Some(Value::Table(m)) = base.get_mut("model") {
        if let Some(Value::String(f)) = m.get_mut("file") {
            *f = path
                .parent()
                .expect("in scenarios/")
                .join(&*f)
                .display()
                .to_string();
        }
    }
    let name = path.file_name().expect("a name").to_string_lossy();
    let mut all = Vec::new();
    keys(&base, &[], &mut all);
    let mut cases = Vec::new();
    for (key, value) in all {
        let mut edits: Vec<(Vec<Seg>, &str, Value)> = replacements(&value)
            .into_iter()
            .map(|(what, v)| (key.clone(), what, v))
            .collect();
        if let Value::Array(a) = &value {
            if a.first().is_some_and(is_number) {
                let mut first = key.clone();
                first.push(Seg::Index(0));
                edits.extend(
                    component_replacements()
                        .into_iter()
                        .map(|(what, v)| (first.clone(), what, v)),
                );
            }
        }
        for (at, what, v) in edits {
            let mut t = base.clone();
            *value_at(&mut t, &at) = v;
            cases.push(Case {
                label: format!("{name}: {} = {what}", dotted(&at)),
                text: toml::to_string(&t).expect("TOML text"),
                names: key_names(&at),
            });
        }
    }
    cases
}

fn shipped_scenarios() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("scenarios"))
        .expect("scenarios/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_key_of_every_shipped_scenario_mutated() {
    let scenarios = shipped_scenarios();
    assert_eq!(scenarios.len(), 18, "the shipped scenarios");
    let mut cases = Vec::new();
    for s in &scenarios {
        cases.extend(scenario_cases(s));
    }
    let n = cases.len();
    let run = |file: &Path, dir: &Path| {
        slung(&[
            "run".as_ref(),
            file.as_os_str(),
            "--out".as_ref(),
            dir.as_os_str(),
            "--quiet".as_ref(),
        ])
    };
    let wrote_trace =
        |dir: &Path| dir.join("trace.csv").is_file() && dir.join("run.json").is_file();
    let t = run_cases(cases, "toml", &run, &wrote_trace);
    report("scenario", &t);
    // Most replacements are wrong by type or range; a few are legal (a negative
    // position, a zero disturbance) and those must have run.
    assert!(
        t.rejected.len() > n / 2,
        "only {} of {n} rejected",
        t.rejected.len()
    );
    assert!(!t.accepted.is_empty(), "no legal replacement ran");
    // No key takes these, whatever its type.
    never_legal(
        &t,
        &[
            "= NaN",
            "= +inf",
            "= -inf",
            "= 1e300",
            "= i64::MAX",
            "= a string",
        ],
    );
}

// ---------------------------------------------------------------------------------
// The assembly URDF.

/// The attributes of the start tag at `text[start..]`: (name, value, byte range of
/// ` name="value"` including the space before it).
fn attributes(text: &str, start: usize) -> Vec<(String, String, std::ops::Range<usize>)> {
    let end = start + text[start..].find('>').expect("a start tag");
    let tag = &text[start..end];
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(eq) = tag[at..].find("=\"") {
        let eq = at + eq;
        let name_start = tag[..eq].rfind(char::is_whitespace).expect("a space");
        let value_end = eq + 2 + tag[eq + 2..].find('"').expect("a closing quote");
        out.push((
            tag[name_start + 1..eq].to_string(),
            tag[eq + 2..value_end].to_string(),
            start + name_start..start + value_end + 1,
        ));
        at = value_end + 1;
    }
    out
}

/// A bad value for an attribute of this name.
fn bad_values(attr: &str) -> Vec<&'static str> {
    match attr {
        "xyz" | "rpy" => vec!["1 2", "0 0 nan"],
        "name" | "link" | "payload" => vec!["", "nosuch"],
        "type" => vec!["revolute"],
        "xmlns:slung" => vec!["urn:slung:vehicle:9"],
        _ => vec!["bad", "nan", "-1", "1e300"],
    }
}

/// The names a message about an element may use: its own (`link "x"`, `joint "j"`,
/// `<slung:vehicle>`), that of the link or joint it is in, and the links a joint holds.
fn element_names(node: roxmltree::Node<'_, '_>) -> Vec<String> {
    let mut names = Vec::new();
    let mut at = Some(node);
    while let Some(n) = at {
        let tag = n.tag_name().name();
        match (n.tag_name().namespace(), tag) {
            (None, "link") => names.push(format!("link \"{}\"", n.attribute("name").unwrap_or(""))),
            (None, "joint") => {
                names.push(format!("joint \"{}\"", n.attribute("name").unwrap_or("")));
                for c in n.children().filter(|c| c.is_element()) {
                    if let Some(l) = c.attribute("link") {
                        names.push(format!("link \"{l}\""));
                    }
                }
            }
            // `<slung:vehicle link="q1">`; `<assembly>` when the prefix maps to another
            // namespace.
            (Some(_), _) => {
                names.push(format!("<slung:{tag}"));
                names.push(format!("<{tag}>"));
            }
            (None, "robot") => {}
            (None, other) => names.push(format!("<{other}>")),
        }
        at = n.parent_element();
    }
    names
}

fn urdf_cases(path: &Path) -> Vec<Case> {
    let text = std::fs::read_to_string(path).expect("the box URDF");
    let doc = roxmltree::Document::parse(&text).expect("it is XML");
    let mut cases = Vec::new();
    let mut push = |label: String, mutated: String, names: Vec<String>| {
        cases.push(Case {
            label: format!("ch4-box.urdf: {label}"),
            text: mutated,
            names,
        });
    };
    for node in doc.root_element().descendants().filter(|n| n.is_element()) {
        if node == doc.root_element() {
            continue;
        }
        let r = node.range();
        let line = doc.text_pos_at(r.start).row;
        let tag = if node.tag_name().namespace().is_some() {
            format!("slung:{}", node.tag_name().name())
        } else {
            node.tag_name().name().to_string()
        };
        let what = format!("<{tag}> on line {line}");
        let names = element_names(node);
        let element = &text[r.clone()];
        push(
            format!("{what} removed"),
            format!("{}{}", &text[..r.start], &text[r.end..]),
            names.clone(),
        );
        push(
            format!("{what} duplicated"),
            format!("{}{element}{}", &text[..r.end], &text[r.end..]),
            names.clone(),
        );
        // A bad value of the element: an unknown element in its place (same namespace).
        let renamed = element
            .replacen(&format!("<{tag}"), &format!("<{tag}x"), 1)
            .replacen(&format!("</{tag}>"), &format!("</{tag}x>"), 1);
        let mut renamed_names = names.clone();
        renamed_names.push(format!("<{tag}x>"));
        renamed_names.push(format!("<{tag}>"));
        push(
            format!("<{tag}> on line {line} renamed <{tag}x>"),
            format!("{}{renamed}{}", &text[..r.start], &text[r.end..]),
            renamed_names,
        );
        for (attr, value, ar) in attributes(&text, r.start) {
            let mut names = names.clone();
            names.push(attr.clone());
            if let Some(prefix) = attr.strip_prefix("xmlns:") {
                // The XML parser's messages quote the prefix: "namespace 'slung'".
                names.push(format!("'{prefix}'"));
            }
            let a = &text[ar.clone()];
            push(
                format!("{attr}=\"{value}\" of {what} removed"),
                format!("{}{}", &text[..ar.start], &text[ar.end..]),
                names.clone(),
            );
            push(
                format!("{attr}=\"{value}\" of {what} duplicated"),
                format!("{}{a}{}", &text[..ar.end], &text[ar.end..]),
                names.clone(),
            );
            for bad in bad_values(&attr) {
                push(
                    format!("{attr}=\"{value}\" of {what} set to \"{bad}\""),
                    format!("{} {attr}=\"{bad}\"{}", &text[..ar.start], &text[ar.end..]),
                    names.clone(),
                );
            }
        }
    }
    cases
}

#[test]
fn every_element_and_attribute_of_the_box_assembly_mutated() {
    let path = Path::new(ROOT).join("models/ch4-box.urdf");
    let cases = urdf_cases(&path);
    let n = cases.len();
    let check = |file: &Path, _: &Path| slung(&["check-model".as_ref(), file.as_os_str()]);
    let t = run_cases(cases, "urdf", &check, &|_| true);
    report("ch4-box.urdf", &t);
    assert!(
        t.rejected.len() > n / 2,
        "only {} of {n} rejected",
        t.rejected.len()
    );
    assert!(!t.accepted.is_empty(), "no legal change was accepted");
    // A second element or attribute is always an error, and so is a number that is not one.
    never_legal(
        &t,
        &[
            "duplicated",
            "to \"bad\"",
            "to \"nan\"",
            "to \"1e300\"",
            "to \"1 2\"",
        ],
    );
}
