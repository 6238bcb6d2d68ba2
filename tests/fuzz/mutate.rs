//! The mutations: byte flips, truncation, splicing, and JSON-aware changes (numbers made huge,
//! negative or fractional, counts inflated, uris made hostile, arrays duplicated).

use super::*;

/// Numbers that have broken parsers: zero, negatives, the edges of u8/u16/u32/u64 and f32/f64,
/// fractions, and values past every integer type.
const HOSTILE_NUMBERS: &[&str] = &[
    "0",
    "-1",
    "1",
    "2",
    "3",
    "255",
    "256",
    "65535",
    "65536",
    "2147483647",
    "2147483648",
    "4294967295",
    "4294967296",
    "9007199254740993",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "1e308",
    "-1e308",
    "1e309",
    "3.4028236e38",
    "1e-300",
    "-0",
    "0.5",
    "1.5e3",
    "15000000",
    "5000001",
    "11184811",
    "1e-37",
    "3e38",
    "-3e38",
    "6.4e6",
    "1e-45",
];

/// Values that are not numbers, for slots that want one.
const HOSTILE_VALUES: &[&str] = &[
    "null",
    "true",
    "\"NaN\"",
    "\"inf\"",
    "\"\"",
    "[]",
    "{}",
    "[1e308, -1e308, 0]",
    "\"SCALAR\"",
];

/// Buffer uris that must be refused (or, for the last few, that are fine) in the fuzz folder.
const HOSTILE_URIS: &[&str] = &[
    "/dev/zero",
    "/etc/passwd",
    "../outside.bin",
    "%2e%2e/outside.bin",
    "%2E%2E%2Foutside.bin",
    "sub/../../outside.bin",
    "..\\outside.bin",
    "C:/outside.bin",
    "c:outside.bin",
    "\\\\server\\share\\x.bin",
    "file:///etc/passwd",
    "http://localhost/x.bin",
    "x.bin%00.png",
    "",
    ".",
    "sub",
    "zero.bin",
    "out.bin",
    "socket.bin",
    "data:application/octet-stream;base64,",
    "data:;base64,AAAA",
    "data:text/plain,abc",
    "x.bin",
    "sub/y.bin",
];

/// One byte-level mutation: flip, overwrite, delete, duplicate, truncate, splice or insert.
pub fn mutate_bytes(rng: &mut Rng, input: &[u8], seeds: &[Vec<u8>]) -> Vec<u8> {
    let mut out = input.to_vec();
    let len = out.len();
    match rng.below(8) {
        0 if len > 0 => {
            for _ in 0..1 + rng.below(8) {
                let at = rng.below(len);
                out[at] ^= 1 << rng.below(8);
            }
        }
        1 if len > 0 => {
            let at = rng.below(len);
            out[at] = *rng.pick(b"\x00\xff\x7f\x80{}[],:\"0123456789-e.");
        }
        2 if len > 0 => {
            let at = rng.below(len);
            let n = 1 + rng.below((len - at).min(64));
            out.drain(at..at + n);
        }
        3 if len > 0 => {
            let at = rng.below(len);
            let n = 1 + rng.below((len - at).min(256));
            let copy = out[at..at + n].to_vec();
            let to = rng.below(len + 1);
            out.splice(to..to, copy);
        }
        4 => out.truncate(rng.below(len + 1)),
        5 => {
            let other = rng.pick(seeds);
            let cut = rng.below(len + 1);
            let from = rng.below(other.len() + 1);
            out.truncate(cut);
            out.extend_from_slice(&other[from..]);
        }
        6 => {
            let at = rng.below(len + 1);
            let digits: Vec<u8> = (0..1 + rng.below(12))
                .map(|_| b'0' + rng.below(10) as u8)
                .collect();
            out.splice(at..at, digits);
        }
        _ => {
            let at = rng.below(len + 1);
            let text = rng.pick(HOSTILE_NUMBERS).as_bytes().to_vec();
            out.splice(at..at, text);
        }
    }
    out
}

/// One step of a path into a JSON value, borrowed from it while it is walked.
#[derive(Clone, Copy)]
enum Step<'v> {
    Name(&'v str),
    Index(usize),
}

/// Calls `visit` with every path to a value in `value` (object keys and array positions, in
/// pre-order), the last key's name ("" for an array position) and the value there.
fn each_path<'v>(
    value: &'v Value,
    path: &mut Vec<Step<'v>>,
    visit: &mut impl FnMut(&[Step<'v>], &str, &'v Value),
) {
    match value {
        Value::Object(map) => {
            for (key, child) in map {
                path.push(Step::Name(key));
                visit(path, key, child);
                each_path(child, path, visit);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                path.push(Step::Index(i));
                visit(path, "", child);
                each_path(child, path, visit);
                path.pop();
            }
        }
        _ => {}
    }
}

/// How many paths of `value` `keep` (given the last key's name and the value) takes.
fn count_paths(value: &Value, keep: impl Fn(&str, &Value) -> bool) -> usize {
    let mut count = 0;
    each_path(value, &mut Vec::new(), &mut |_, name, v| {
        count += usize::from(keep(name, v))
    });
    count
}

/// The `n`-th path of `value` that `keep` takes (in the order of [`each_path`]), owned.
fn nth_path(value: &Value, keep: impl Fn(&str, &Value) -> bool, n: usize) -> Option<Vec<Key>> {
    let mut seen = 0;
    let mut found = None;
    each_path(value, &mut Vec::new(), &mut |path, name, v| {
        if found.is_none() && keep(name, v) {
            if seen == n {
                found = Some(path.iter().map(Key::from).collect());
            }
            seen += 1;
        }
    });
    found
}

/// A path chosen at random among those `keep` takes (as a list of them indexed by `below`).
fn pick_path(
    rng: &mut Rng,
    value: &Value,
    keep: impl Fn(&str, &Value) -> bool,
) -> Option<Vec<Key>> {
    let n = rng.below(count_paths(value, &keep));
    nth_path(value, keep, n)
}

enum Key {
    Name(String),
    Index(usize),
}

impl From<&Step<'_>> for Key {
    fn from(step: &Step) -> Self {
        match *step {
            Step::Name(name) => Key::Name(name.to_string()),
            Step::Index(i) => Key::Index(i),
        }
    }
}

fn at<'a>(value: &'a mut Value, path: &[Key]) -> Option<&'a mut Value> {
    path.iter().try_fold(value, |v, key| match key {
        Key::Name(name) => v.get_mut(name.as_str()),
        Key::Index(i) => v.get_mut(*i),
    })
}

/// A value from text, or null where the text is not JSON (a bare "1e309" overflows).
fn parse_value(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or(Value::Null)
}

/// One JSON-aware mutation of `value`: a number made hostile, a count inflated, a uri made
/// hostile, an array duplicated, a key removed, a value of the wrong type.
fn mutate_json(rng: &mut Rng, value: &mut Value) {
    // Paths are counted and the one chosen found again rather than listed (a list of every
    // path of a model, each cloned, took most of the fuzzer's time).
    let all = count_paths(value, |_, _| true);
    if all == 0 {
        return;
    }
    match rng.below(8) {
        // Issue 17: a primitive drawn as a fan or a strip (one vertex of high valence when a
        // sparse accessor leaves the rest at 0), or a node placed, scaled or flattened to
        // extremes (far from the origin as geo-referenced models are, 1e-37 across, ±3e38).
        6 => {
            let slot = pick_path(rng, value, |name, _| matches!(name, "primitives" | "nodes"));
            if let Some(path) = slot
                && let Some(Value::Array(items)) = at(value, &path)
                && let Some(Value::Object(item)) = items.first_mut()
            {
                if item.contains_key("attributes") {
                    item.insert("mode".into(), Value::from(*rng.pick(&[5u64, 6])));
                } else {
                    let x: f64 = *rng.pick(&[6.4e6, 1e-37, 3e38, 0.0, 1e30, -1e-30]);
                    let key = *rng.pick(&["translation", "scale"]);
                    item.remove("matrix");
                    item.insert(key.into(), serde_json::json!([x, x, x]));
                }
            }
        }
        // Issue 17: a top-level array of many empty objects, or a node with many children:
        // JSON whose parse costs far more than its text.
        7 => {
            if let Value::Object(root) = value {
                // Past the loader's counts only now and then: each such input is megabytes.
                let n = if rng.chance(0.01) {
                    *rng.pick(&[140_000usize, 300_000])
                } else {
                    *rng.pick(&[100usize, 1000, 5000])
                };
                let key = *rng.pick(&["materials", "nodes", "children"]);
                let items = if key == "children" {
                    vec![Value::from(0); n * 8]
                } else {
                    vec![serde_json::json!({}); n]
                };
                if key == "children" {
                    if let Some(Value::Array(nodes)) = root.get_mut("nodes")
                        && let Some(Value::Object(node)) = nodes.first_mut()
                    {
                        node.insert("children".into(), Value::Array(items));
                    }
                } else {
                    root.insert(key.into(), Value::Array(items));
                }
            }
        }
        // A number replaced (raw text, so values past f64 or u64 are tried too).
        0 | 1 => {
            if let Some(path) = pick_path(rng, value, |_, v| v.is_number()) {
                let text = rng.pick(HOSTILE_NUMBERS);
                if let Some(slot) = at(value, &path) {
                    *slot = parse_value(text);
                }
            }
        }
        // A count, length or offset inflated.
        2 => {
            let size = pick_path(rng, value, |name, _| {
                matches!(
                    name,
                    "count" | "byteLength" | "byteOffset" | "byteStride" | "indices" | "mode"
                )
            });
            if let Some(path) = size {
                let factor = *rng.pick(&[2u64, 3, 1000, 1 << 20, 1 << 31]);
                if let Some(slot) = at(value, &path) {
                    let n = slot.as_u64().unwrap_or(1).saturating_mul(factor);
                    *slot = Value::from(n);
                }
            }
        }
        // A uri made hostile.
        3 => {
            if let Some(path) = pick_path(rng, value, |name, _| name == "uri") {
                let uri = rng.pick(HOSTILE_URIS);
                if let Some(slot) = at(value, &path) {
                    *slot = Value::from(*uri);
                }
            }
        }
        // An array duplicated (nodes, primitives, scene roots, accessors...).
        4 => {
            let array = pick_path(rng, value, |_, v| {
                v.as_array().is_some_and(|a| !a.is_empty())
            });
            if let Some(path) = array
                && let Some(Value::Array(items)) = at(value, &path)
            {
                let times = *rng.pick(&[2usize, 3, 10, 100]);
                let copy = items.clone();
                for _ in 1..times {
                    items.extend(copy.iter().cloned());
                    if items.len() > 20_000 {
                        break;
                    }
                }
            }
        }
        // A key removed, or a value of the wrong type.
        _ => {
            let n = rng.below(all);
            let path = nth_path(value, |_, _| true, n).expect("n is below the count");
            if rng.chance(0.5)
                && let Some((Key::Name(last), parent)) = path.split_last()
                && let Some(Value::Object(map)) = at(value, parent)
            {
                map.remove(last);
            } else if let Some(slot) = at(value, &path) {
                *slot = parse_value(rng.pick::<&str>(HOSTILE_VALUES));
            }
        }
    }
}

/// A JSON input mutated as JSON (when it is JSON) or as bytes, one to three times.
pub fn mutate_text(rng: &mut Rng, seeds: &[Vec<u8>]) -> Vec<u8> {
    let mut input = rng.pick(seeds).clone();
    for _ in 0..1 + rng.below(3) {
        let next = match serde_json::from_slice::<Value>(&input) {
            Ok(mut value) if rng.chance(0.7) => {
                mutate_json(rng, &mut value);
                serde_json::to_vec(&value).unwrap_or_default()
            }
            _ => mutate_bytes(rng, &input, seeds),
        };
        // Duplicated arrays of big elements grow fast: keep inputs to a size a run can afford.
        if next.len() <= MAX_INPUT_BYTES {
            input = next;
        }
    }
    input
}

/// The largest input a mutation may make (the models are at most 250 KB).
const MAX_INPUT_BYTES: usize = 4 << 20;
