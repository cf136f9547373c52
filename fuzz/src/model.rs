//! The model's load-time checks on mutated MJCF: the shipped `models/stationarm.xml` edited as
//! the input says (bytes replaced, text inserted or removed, attribute values replaced, scaled,
//! copied or swapped, elements dropped or repeated), written to a file and loaded as a walk
//! loads its model (`Sim::load_with`: the files the model reads opened first, MuJoCo's
//! compiler, the arm read by the naming conventions, servo reach, `home` within the ranges,
//! the latch sites, one latch at start, the D-H check when the input asks for it, the `home`
//! posture for foot B, `home` clear of the station): a simulation or an error, never a panic,
//! a hang, unbounded memory or MuJoCo ending the process.
//!
//! MuJoCo's compiler reports its errors to the loader, which returns them; the library's log
//! handler (`model::install_log_handler`) only prints an error MuJoCo raises outside the
//! compiler, after which mujoco-rs ends the process: libFuzzer reports that as a crash ("fuzz
//! target exited").

use std::ops::Range;
use std::path::Path;

use arbitrary::{Result, Unstructured};
use stationarm::model::{ArmSpec, ArmTask};
use stationarm::sim::Sim;

const MODEL: &str = include_str!("../../models/stationarm.xml");
const DH_TABLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/stationarm.dh.toml");

/// Values an attribute may be given: edges of numbers, names the conventions use, lists.
#[rustfmt::skip]
const VALUES: &[&str] = &[
    "", " ", "0", "-0", "1", "-1", "0.5", "1e-9", "1e9", "1e308", "-1e308", "1e-320", "nan",
    "inf", "-inf", "0 0 0", "1 0 0", "0 0 1", "0 0 0 0", "1 0 0 0", "-180 180", "0 0", "1 1",
    "-1e9 1e9", "true", "false", "a", "b", "foot_a", "foot_b", "foot_a_latch", "socket_s0",
    "socket_s0_latch", "weld_a_s0", "weld_b_s1", "home", "root", "shoulder_roll", "hinge",
    "slide", "ball", "free", "box", "sphere", "radian", "degree",
];

/// Factors a value's numbers are multiplied by.
#[rustfmt::skip]
const FACTORS: &[f64] = &[0.0, -1.0, 0.5, 2.0, 10.0, 1e-3, 1e3, 1e9, f64::NAN, f64::INFINITY];

#[derive(Debug)]
enum Value {
    Listed(u8),
    Number(f64),
    Text(String),
}

#[derive(Debug)]
enum Edit {
    /// One byte replaced.
    Byte { at: u16, value: u8 },
    /// Text inserted.
    Insert { at: u16, text: String },
    /// Up to 255 bytes removed.
    Remove { at: u16, len: u8 },
    /// An attribute's value replaced (attributes counted in the text as it is then).
    Set { attr: u16, value: Value },
    /// Every number in an attribute's value multiplied.
    Scale { attr: u16, factor: u8 },
    /// One attribute's value copied over another's.
    Copy { from: u16, to: u16 },
    /// Two attributes' values swapped.
    Swap { a: u16, b: u16 },
    /// A self-closing element (`<... />`) removed.
    Drop { element: u16 },
    /// A self-closing element written twice.
    Repeat { element: u16 },
}

/// What the input asks: the IK task, whether to check the D-H table, the edits (at most 16).
#[derive(Debug)]
struct Input {
    task: ArmTask,
    check_dh: bool,
    edits: Vec<Edit>,
}

// Decoded by hand (no `derive(Arbitrary)`: its `syn` features would differ between the
// workspace's builds and the root package's, so each would build its own copy of most crates).
fn value(u: &mut Unstructured) -> Result<Value> {
    Ok(match u.int_in_range(0..=2u8)? {
        0 => Value::Listed(u.arbitrary()?),
        1 => Value::Number(u.arbitrary()?),
        _ => Value::Text(u.arbitrary()?),
    })
}

fn edit(u: &mut Unstructured) -> Result<Edit> {
    Ok(match u.int_in_range(0..=8u8)? {
        0 => Edit::Byte {
            at: u.arbitrary()?,
            value: u.arbitrary()?,
        },
        1 => Edit::Insert {
            at: u.arbitrary()?,
            text: u.arbitrary()?,
        },
        2 => Edit::Remove {
            at: u.arbitrary()?,
            len: u.arbitrary()?,
        },
        3 => Edit::Set {
            attr: u.arbitrary()?,
            value: value(u)?,
        },
        4 => Edit::Scale {
            attr: u.arbitrary()?,
            factor: u.arbitrary()?,
        },
        5 => Edit::Copy {
            from: u.arbitrary()?,
            to: u.arbitrary()?,
        },
        6 => Edit::Swap {
            a: u.arbitrary()?,
            b: u.arbitrary()?,
        },
        7 => Edit::Drop {
            element: u.arbitrary()?,
        },
        _ => Edit::Repeat {
            element: u.arbitrary()?,
        },
    })
}

fn input(data: &[u8]) -> Result<Input> {
    let mut u = Unstructured::new(data);
    let task = match u.int_in_range(0..=2u8)? {
        0 => ArmTask::Pose,
        1 => ArmTask::Position,
        _ => ArmTask::PositionAxis,
    };
    let check_dh = u.arbitrary()?;
    let mut edits = Vec::new();
    while !u.is_empty() && edits.len() < 16 {
        edits.push(edit(&mut u)?);
    }
    Ok(Input {
        task,
        check_dh,
        edits,
    })
}

/// The spans of every attribute value (between the quotes of `="..."`).
fn attributes(text: &[u8]) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < text.len() {
        if text[i] == b'=' && text[i + 1] == b'"' {
            let start = i + 2;
            match text[start..].iter().position(|&b| b == b'"') {
                Some(n) => {
                    out.push(start..start + n);
                    i = start + n + 1;
                }
                None => break,
            }
        } else {
            i += 1;
        }
    }
    out
}

/// The spans of every self-closing element, `<` to `/>`, with no `<` or `>` inside.
fn elements(text: &[u8]) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut open = None;
    for (i, &b) in text.iter().enumerate() {
        match b {
            b'<' => open = Some(i),
            b'>' => {
                if let Some(start) = open.take() {
                    if i > start && text[i - 1] == b'/' {
                        out.push(start..i + 1);
                    }
                }
            }
            _ => {}
        }
    }
    out
}

fn pick<T: Clone>(items: &[T], k: u16) -> Option<T> {
    (!items.is_empty()).then(|| items[k as usize % items.len()].clone())
}

fn scaled(value: &[u8], factor: f64) -> Vec<u8> {
    let text = String::from_utf8_lossy(value);
    let words: Vec<String> = text
        .split_whitespace()
        .map(|w| match w.parse::<f64>() {
            Ok(x) => format!("{}", x * factor),
            Err(_) => w.to_string(),
        })
        .collect();
    words.join(" ").into_bytes()
}

fn apply(text: &mut Vec<u8>, edit: &Edit) {
    let at = |k: u16, len: usize| k as usize % (len + 1);
    match edit {
        Edit::Byte { at: k, value } => {
            if !text.is_empty() {
                let i = *k as usize % text.len();
                text[i] = *value;
            }
        }
        Edit::Insert { at: k, text: t } => {
            let i = at(*k, text.len());
            text.splice(i..i, t.bytes());
        }
        Edit::Remove { at: k, len } => {
            let i = at(*k, text.len());
            let end = (i + *len as usize).min(text.len());
            text.drain(i..end);
        }
        Edit::Set { attr, value } => set(text, *attr, value),
        Edit::Scale { attr, factor } => scale(text, *attr, *factor),
        Edit::Copy { from, to } => copy(text, *from, *to),
        Edit::Swap { a, b } => swap(text, *a, *b),
        Edit::Drop { element } => {
            if let Some(span) = pick(&elements(text), *element) {
                text.drain(span);
            }
        }
        Edit::Repeat { element } => {
            if let Some(span) = pick(&elements(text), *element) {
                let copy = text[span.clone()].to_vec();
                text.splice(span.end..span.end, copy);
            }
        }
    }
}

/// Attribute `attr`'s value replaced by `value`.
fn set(text: &mut Vec<u8>, attr: u16, value: &Value) {
    if let Some(span) = pick(&attributes(text), attr) {
        let v = match value {
            Value::Listed(k) => VALUES[*k as usize % VALUES.len()].to_string(),
            Value::Number(x) => format!("{x}"),
            Value::Text(t) => t.clone(),
        };
        text.splice(span, v.into_bytes());
    }
}

/// Every number in attribute `attr`'s value multiplied by factor `factor`.
fn scale(text: &mut Vec<u8>, attr: u16, factor: u8) {
    if let Some(span) = pick(&attributes(text), attr) {
        let v = scaled(
            &text[span.clone()],
            FACTORS[factor as usize % FACTORS.len()],
        );
        text.splice(span, v);
    }
}

/// Attribute `from`'s value copied over attribute `to`'s.
fn copy(text: &mut Vec<u8>, from: u16, to: u16) {
    let spans = attributes(text);
    if let (Some(a), Some(b)) = (pick(&spans, from), pick(&spans, to)) {
        let v = text[a].to_vec();
        text.splice(b, v);
    }
}

/// Attributes `a`'s and `b`'s values swapped (when they do not overlap).
fn swap(text: &mut Vec<u8>, a: u16, b: u16) {
    let spans = attributes(text);
    if let (Some(x), Some(y)) = (pick(&spans, a), pick(&spans, b)) {
        let (first, second) = if x.start <= y.start { (x, y) } else { (y, x) };
        if first.end <= second.start {
            let (u, v) = (text[first.clone()].to_vec(), text[second.clone()].to_vec());
            text.splice(second, u);
            text.splice(first, v);
        }
    }
}

/// One input: a result or an error, never a panic (the target's contract above).
pub fn run(data: &[u8]) {
    let _ = load(data);
}

/// The model the input describes, loaded: `None` where the input does not decode, else the
/// load's outcome (an error as its message).
pub fn load(data: &[u8]) -> Option<std::result::Result<(), String>> {
    let input = input(data).ok()?;
    let mut text = MODEL.as_bytes().to_vec();
    for edit in &input.edits {
        apply(&mut text, edit);
    }
    let spec = ArmSpec {
        task: input.task,
        dh: input.check_dh.then(|| Path::new(DH_TABLE).to_path_buf()),
        ..ArmSpec::default()
    };
    // Written elsewhere, the model finds its textures (the sockets' tags) where they are.
    let models = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/");
    let compiler = b"<compiler ";
    if let Some(at) = text.windows(compiler.len()).position(|w| w == compiler) {
        let attr = format!("texturedir=\"{models}\" ");
        let end = at + compiler.len();
        text.splice(end..end, attr.bytes());
    }
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("model.xml");
    std::fs::write(&path, &text).expect("the model written");
    Some(match Sim::load_with(&path, &spec) {
        Ok(sim) => {
            assert!(!sim.sockets().is_empty() && sim.arm().dof() > 0);
            Ok(())
        }
        Err(e) => Err(e.to_string()),
    })
}
