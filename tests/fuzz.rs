//! Mutation fuzzing on stable Rust, for the doors that take untrusted bytes: the glTF/GLB loader,
//! the URL query, and the CLI's `--params` JSON.
//!
//! Each harness mutates real inputs (byte flips, truncation, splicing, and JSON-aware changes:
//! numbers made huge, negative or fractional, counts inflated, uris made hostile, arrays
//! duplicated) with the crate's own SplitMix64, and asserts for every input: no panic
//! (`catch_unwind`), an answer within a time bound, and a valid result (`Mesh::validate`, a query
//! that round-trips, parameters that validate). A run is bounded for CI; more cases on demand:
//!
//! ```text
//! GABOR_FUZZ_CASES=200000 cargo test --test fuzz -- --nocapture
//! GABOR_FUZZ_SEED=7 cargo test --test fuzz -- --nocapture     # another sequence of inputs
//! ```
//!
//! `GABOR_FUZZ_CASES` is the number of inputs per harness. A failing input is written to
//! target/tmp/fuzz-failures/ and named in the failure message; each harness's slowest input is
//! kept there too.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use gabor_lab::app::state::{AppState, DISPLAY_NAMES};
use gabor_lab::mesh::gltf_load::load_gltf;
use gabor_lab::noise::params::NAMES;
use gabor_lab::sampling::rng::SplitMix64;
use serde_json::Value;

/// The harnesses run one at a time, so that each one's time and peak memory are its own.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Inputs per harness: `GABOR_FUZZ_CASES`, else `default` (sized for about a minute in all on two
/// cores in the dev profile: 200 000 models, 400 000 queries, 1 000 000 parameter files).
fn cases(default: usize) -> usize {
    std::env::var("GABOR_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The generator's seed: `GABOR_FUZZ_SEED`, else a fixed one, so CI sees the same inputs.
fn seed() -> u64 {
    std::env::var("GABOR_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x0067_6162_6f72)
}

/// Random choices on top of SplitMix64.
struct Rng(SplitMix64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { self.0.below(n) }
    }

    fn chance(&mut self, p: f64) -> bool {
        self.0.next_f64() < p
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

// ---------------------------------------------------------------------------------------------
// The engine

/// What a harness made of one input that is not a failure.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Verdict {
    /// Accepted, and the result checked out (a valid mesh, a round trip, valid parameters).
    Accepted,
    /// Refused with a message.
    Refused,
}

/// What a harness checks about one input: Err(why) is a failure (a panic is one too).
type Check<'a> = dyn Fn(&[u8]) -> Result<Verdict, String> + 'a;

/// How a harness makes one input from its seeds.
type Mutate<'a> = dyn Fn(&mut Rng, &[Vec<u8>]) -> Vec<u8> + 'a;

/// Runs `count` mutated inputs through `check`; fails on a panic, an Err or a slow answer, after
/// saving the input. Prints executions, verdicts, the slowest input and the peak memory.
fn run(
    name: &str,
    seeds: &[Vec<u8>],
    count: usize,
    bound: Duration,
    mutate: &Mutate,
    check: &Check,
) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    reset_peak_memory();
    let mut rng = Rng(SplitMix64::new(seed() ^ name.len() as u64));
    let started = Instant::now();
    let mut slowest = (Duration::ZERO, Vec::new());
    let mut verdicts = std::collections::BTreeMap::new();
    // The seeds themselves first, then mutants.
    for i in 0..seeds.len() + count {
        let input = match seeds.get(i) {
            Some(seed) => seed.clone(),
            None => mutate(&mut rng, seeds),
        };
        let began = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| check(&input)));
        let time = began.elapsed();
        if time > slowest.0 {
            slowest = (time, input.clone());
        }
        let failure = match outcome {
            Err(_) => Some("panicked".to_string()),
            Ok(Err(why)) => Some(why),
            Ok(Ok(_)) if time > bound => Some(format!("took {time:?}, over {bound:?}")),
            Ok(Ok(verdict)) => {
                *verdicts.entry(verdict).or_insert(0usize) += 1;
                None
            }
        };
        if let Some(why) = failure {
            let saved = save_failure(name, i, &input);
            panic!("{name} input {i} ({}): {why}", saved.display());
        }
    }
    let total = started.elapsed().as_secs_f64();
    let kept = save_input(&format!("{name}-slowest.bin"), &slowest.1);
    println!(
        "fuzz {name}: {} executions in {total:.1} s ({:.0}/s), slowest {:.1} ms ({} bytes, kept in \
         {}), peak memory {}; {verdicts:?}",
        seeds.len() + count,
        (seeds.len() + count) as f64 / total,
        slowest.0.as_secs_f64() * 1e3,
        slowest.1.len(),
        kept.display(),
        peak_memory().map_or("unknown".to_string(), |kb| format!("{} MB", kb / 1000)),
    );
    // A harness whose inputs are all refused tests nothing past the parser.
    assert!(
        verdicts
            .get(&Verdict::Accepted)
            .is_some_and(|&n| n > count / 100),
        "{name}: too few inputs accepted: {verdicts:?}"
    );
}

/// Where a failing input is kept, to replay it.
fn save_failure(name: &str, i: usize, input: &[u8]) -> PathBuf {
    save_input(&format!("{name}-{}-{i}.bin", seed()), input)
}

/// Writes an input to target/tmp/fuzz-failures/ (best effort: the run's verdict matters more).
fn save_input(file: &str, input: &[u8]) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(file);
    let _ = std::fs::write(&path, input);
    path
}

/// Resets the process's peak resident memory (Linux: writing 5 to clear_refs).
fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The process's peak resident memory in kB (VmHWM), where the system says.
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

// ---------------------------------------------------------------------------------------------
// Mutations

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
fn mutate_bytes(rng: &mut Rng, input: &[u8], seeds: &[Vec<u8>]) -> Vec<u8> {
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

/// Every path to a value in `value` (object keys and array positions).
fn paths(value: &Value, path: &mut Vec<Key>, out: &mut Vec<Vec<Key>>) {
    match value {
        Value::Object(map) => {
            for (key, child) in map {
                path.push(Key::Name(key.clone()));
                out.push(path.clone());
                paths(child, path, out);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                path.push(Key::Index(i));
                out.push(path.clone());
                paths(child, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone)]
enum Key {
    Name(String),
    Index(usize),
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
    let mut all = Vec::new();
    paths(value, &mut Vec::new(), &mut all);
    if all.is_empty() {
        return;
    }
    let name_of = |p: &[Key]| match p.last() {
        Some(Key::Name(n)) => n.clone(),
        _ => String::new(),
    };
    match rng.below(8) {
        // Issue 17: a primitive drawn as a fan or a strip (one vertex of high valence when a
        // sparse accessor leaves the rest at 0), or a node placed, scaled or flattened to
        // extremes (far from the origin as geo-referenced models are, 1e-37 across, ±3e38).
        6 => {
            let slots: Vec<&Vec<Key>> = all
                .iter()
                .filter(|p| matches!(name_of(p).as_str(), "primitives" | "nodes"))
                .collect();
            if let Some(&path) = slots.get(rng.below(slots.len()))
                && let Some(Value::Array(items)) = at(value, path)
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
            let numbers: Vec<&Vec<Key>> = all
                .iter()
                .filter(|p| at(value, p).is_some_and(|v| v.is_number()))
                .collect();
            if let Some(&path) = numbers.get(rng.below(numbers.len())) {
                let text = rng.pick(HOSTILE_NUMBERS);
                if let Some(slot) = at(value, path) {
                    *slot = parse_value(text);
                }
            }
        }
        // A count, length or offset inflated.
        2 => {
            let sizes: Vec<&Vec<Key>> = all
                .iter()
                .filter(|p| {
                    matches!(
                        name_of(p).as_str(),
                        "count" | "byteLength" | "byteOffset" | "byteStride" | "indices" | "mode"
                    )
                })
                .collect();
            if let Some(&path) = sizes.get(rng.below(sizes.len())) {
                let factor = *rng.pick(&[2u64, 3, 1000, 1 << 20, 1 << 31]);
                if let Some(slot) = at(value, path) {
                    let n = slot.as_u64().unwrap_or(1).saturating_mul(factor);
                    *slot = Value::from(n);
                }
            }
        }
        // A uri made hostile.
        3 => {
            let uris: Vec<&Vec<Key>> = all.iter().filter(|p| name_of(p) == "uri").collect();
            if let Some(&path) = uris.get(rng.below(uris.len())) {
                let uri = rng.pick(HOSTILE_URIS);
                if let Some(slot) = at(value, path) {
                    *slot = Value::from(*uri);
                }
            }
        }
        // An array duplicated (nodes, primitives, scene roots, accessors...).
        4 => {
            let arrays: Vec<&Vec<Key>> = all
                .iter()
                .filter(|p| {
                    at(value, p).is_some_and(|v| v.as_array().is_some_and(|a| !a.is_empty()))
                })
                .collect();
            if let Some(&path) = arrays.get(rng.below(arrays.len()))
                && let Some(Value::Array(items)) = at(value, path)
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
            let path = rng.pick(&all).clone();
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
fn mutate_text(rng: &mut Rng, seeds: &[Vec<u8>]) -> Vec<u8> {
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

// ---------------------------------------------------------------------------------------------
// glTF and GLB

const SAMPLES_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/gltf");
const BUNNY_GLB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/bunny.glb");

/// The real models: every .gltf of the samples, the bunny, and GLB packings of three samples.
fn model_seeds() -> Vec<Vec<u8>> {
    let mut names: Vec<PathBuf> = std::fs::read_dir(SAMPLES_DIR)
        .expect("the sample models in shared/data/gltf")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "gltf"))
        .collect();
    names.sort();
    let mut seeds: Vec<Vec<u8>> = names.iter().map(|p| std::fs::read(p).unwrap()).collect();
    assert!(seeds.len() >= 10, "{} sample models", seeds.len());
    seeds.push(std::fs::read(BUNNY_GLB).unwrap());
    for name in ["Triangle.gltf", "Box.gltf", "SimpleSparseAccessor.gltf"] {
        let json: Value =
            serde_json::from_slice(&std::fs::read(Path::new(SAMPLES_DIR).join(name)).unwrap())
                .unwrap();
        seeds.push(glb_from_gltf(json));
    }
    seeds
}

/// A GLB holding `gltf` with its first (embedded) buffer moved to the BIN chunk.
fn glb_from_gltf(mut gltf: Value) -> Vec<u8> {
    use base64::Engine as _;
    let uri = gltf["buffers"][0]["uri"].as_str().unwrap_or("").to_string();
    let bin = uri
        .split_once(',')
        .and_then(|(_, data)| base64::engine::general_purpose::STANDARD.decode(data).ok())
        .unwrap_or_default();
    if let Some(buffer) = gltf["buffers"][0].as_object_mut() {
        buffer.remove("uri");
    }
    pack_glb(&serde_json::to_vec(&gltf).unwrap(), &bin)
}

/// A GLB file from a JSON chunk and a BIN chunk, both padded to 4 bytes.
fn pack_glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |bytes: &[u8], with: u8| {
        let mut v = bytes.to_vec();
        while !v.len().is_multiple_of(4) {
            v.push(with);
        }
        v
    };
    let (json, bin) = (pad(json, b' '), pad(bin, 0));
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut glb = Vec::with_capacity(total);
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&(total as u32).to_le_bytes());
    glb.extend_from_slice(&(json.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&json);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    glb
}

/// A GLB's JSON and BIN chunks, when it is a well-formed GLB.
fn split_glb(bytes: &[u8]) -> Option<(Vec<u8>, Vec<u8>)> {
    let u32_at =
        |at: usize| Some(u32::from_le_bytes(bytes.get(at..at + 4)?.try_into().ok()?) as usize);
    if !bytes.starts_with(b"glTF") {
        return None;
    }
    let json_len = u32_at(12)?;
    let json = bytes.get(20..20 + json_len)?.to_vec();
    let bin_at = 20 + json_len;
    let bin = u32_at(bin_at)
        .and_then(|n| bytes.get(bin_at + 8..bin_at + 8 + n))
        .map(<[u8]>::to_vec)
        .unwrap_or_default();
    Some((json, bin))
}

/// A model mutated: a GLB's JSON chunk as JSON (then repacked), else the text or bytes.
fn mutate_model(rng: &mut Rng, seeds: &[Vec<u8>]) -> Vec<u8> {
    let seed = rng.pick(seeds);
    match split_glb(seed) {
        Some((json, bin)) if rng.chance(0.6) => {
            let json = mutate_text(rng, &[json]);
            let bin = if rng.chance(0.2) {
                mutate_bytes(rng, &bin, seeds)
            } else {
                bin
            };
            pack_glb(&json, &bin)
        }
        _ if rng.chance(0.15) => mutate_bytes(rng, seed, seeds),
        _ => mutate_text(rng, std::slice::from_ref(seed)),
    }
}

/// The folder external buffers are looked up in: a valid buffer, one in a subfolder, a link
/// out of the folder, a link to /dev/zero and a socket; `outside.bin` lies beside it.
fn buffer_folder() -> (PathBuf, std::os::unix::net::UnixListener) {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let dir = root.join("model");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let triangle: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    std::fs::write(root.join("outside.bin"), &triangle).unwrap();
    std::fs::write(dir.join("x.bin"), &triangle).unwrap();
    std::fs::write(dir.join("sub").join("y.bin"), &triangle).unwrap();
    std::os::unix::fs::symlink(root.join("outside.bin"), dir.join("out.bin")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.bin")).unwrap();
    let socket = std::os::unix::net::UnixListener::bind(dir.join("socket.bin")).unwrap();
    (dir, socket)
}

#[test]
fn fuzz_gltf_and_glb_loader() {
    let seeds = model_seeds();
    let (dir, _socket) = buffer_folder();
    // Errors are expected for most mutants; whatever loads must be a mesh the renderer accepts.
    let check = |bytes: &[u8]| -> Result<Verdict, String> {
        match load_gltf(bytes, Some(&dir)) {
            Ok(mesh) => match mesh.validate() {
                // The per-vertex passes a loaded model goes through (issue 17: they were
                // quadratic in the valence), within the same time bound.
                Ok(()) => {
                    let field = gabor_lab::mesh::orientation::principal_directions(&mesh);
                    if field.iter().flatten().all(|x| x.is_finite()) {
                        Ok(Verdict::Accepted)
                    } else {
                        Err("a curvature field that is not finite".to_string())
                    }
                }
                Err(e) => Err(format!("loaded an invalid mesh: {e}")),
            },
            Err(e) if e.0.is_empty() => Err("an error without a message".to_string()),
            Err(_) => Ok(Verdict::Refused),
        }
    };
    run(
        "gltf",
        &seeds,
        cases(200_000),
        // Hang detectors far from what any machine measures (the slowest case: 445 ms for a
        // model of 367 400 triangles through the curvature field, 1.2 ms for a query; 11.8 s for
        // that model with the machine's two cores busy elsewhere), so a loaded machine's stall
        // does not fail the run; the quadratic one-rings took over 60 s.
        Duration::from_secs(40),
        &mutate_model,
        &check,
    );
}

// ---------------------------------------------------------------------------------------------
// The URL query

/// Values for any setting: good ones of every kind, and hostile ones.
const QUERY_VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "0.5",
    "2",
    "64",
    "256",
    "1e6",
    "1e-7",
    "1e39",
    "-0",
    "NaN",
    "inf",
    "-inf",
    "3.4028236e38",
    "4294967296",
    "",
    "true",
    "false",
    "gabor",
    "cosine",
    "anisotropic",
    "smooth",
    "hard",
    "phasor",
    "viridis",
    "surface",
    "samples",
    "plane",
    "bunny",
    "cube",
    "1,2,3",
    "0,0,0",
    "1,NaN,2",
    "0.5,-0.25,300",
    "2,3,4",
    "%",
    "%2",
    "%zz",
    "%00",
    "%E2%82%AC",
    "+",
    "a+b",
    "=",
    "&",
    "\u{2028}",
    "é",
    "annulus",
    "sphere",
    "linear",
    "compact",
    "none",
];

/// Good queries: every preset, the app's tests, and settings of every kind.
fn query_seeds() -> Vec<Vec<u8>> {
    let mut seeds: Vec<String> = gabor_lab::app::presets::all()
        .into_iter()
        .map(|p| p.query)
        .collect();
    seeds.extend(
        [
            "kernel=cosine&omega0=1.5&seed=7&colormap=coolwarm&pan_x=10.0",
            "mode=samples&radius=0.5&strategy=annulus&candidates=30&box=2,3,4",
            "kernel=anisotropic&truncation=smooth&aspect=3.5&filtering=isotropic&filter_width=1.25&output=phasor&pan_x=999999.875&pan_y=-0.0625&compare=true",
            "mode=surface&camera=0.5,-0.25,300&direction=1,2,3&box=2,3,4&radius=0.25&controls=compact&spectrum=false&omega0=-1.2",
            "?a=0.03&f0=0.1&impulses=32&magnitude=2&zoom=0.25&falloff=linear&show_samples=true",
        ]
        .map(String::from),
    );
    seeds.into_iter().map(String::into_bytes).collect()
}

/// A query mutated: pairs added, replaced, duplicated or percent-encoded, or its bytes.
fn mutate_query(rng: &mut Rng, seeds: &[Vec<u8>]) -> Vec<u8> {
    let text = String::from_utf8_lossy(rng.pick::<Vec<u8>>(seeds)).into_owned();
    let mut pairs: Vec<String> = text.split('&').map(String::from).collect();
    let names: Vec<&str> = NAMES.iter().chain(DISPLAY_NAMES.iter()).copied().collect();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(pairs.len() + 1);
        match rng.below(6) {
            0 | 1 => pairs.insert(
                at,
                format!("{}={}", rng.pick(&names), rng.pick(QUERY_VALUES)),
            ),
            2 if at < pairs.len() => {
                let key = pairs[at].split('=').next().unwrap_or("").to_string();
                pairs[at] = format!("{key}={}", rng.pick(QUERY_VALUES));
            }
            3 if at < pairs.len() => {
                let copy = pairs[at].clone();
                pairs.insert(at, copy);
            }
            4 if at < pairs.len() => {
                let encoded: String = pairs[at]
                    .bytes()
                    .map(|b| {
                        if rng.chance(0.3) {
                            format!("%{b:02X}")
                        } else {
                            (b as char).to_string()
                        }
                    })
                    .collect();
                pairs[at] = encoded;
            }
            _ => {
                let bytes = mutate_bytes(rng, pairs.join("&").as_bytes(), seeds);
                pairs = vec![String::from_utf8_lossy(&bytes).into_owned()];
            }
        }
    }
    pairs.join("&").into_bytes()
}

/// Applying any query must not panic, and the state it gives must survive `to_query` and
/// `apply_query` as its link's view (what a shared link promises: what the view uses, exactly;
/// the settings it does not use at their defaults).
fn check_query(bytes: &[u8]) -> Result<Verdict, String> {
    let query = String::from_utf8_lossy(bytes);
    let mut state = AppState::default();
    let refused = state.apply_query(&query);
    let link = state.to_query();
    let mut back = AppState::default();
    let errors = back.apply_query(&link);
    if !errors.is_empty() {
        return Err(format!(
            "the link '{link}' from '{query}' is refused: {errors:?}"
        ));
    }
    if back != state.link_view() {
        return Err(format!(
            "the link '{link}' from '{query}' gives another state: {} against {}",
            back.to_json(),
            state.link_view().to_json()
        ));
    }
    if back.to_query() != link {
        return Err(format!("the link '{link}' from '{query}' is not stable"));
    }
    Ok(if refused.is_empty() {
        Verdict::Accepted
    } else {
        Verdict::Refused
    })
}

#[test]
fn fuzz_url_query() {
    run(
        "query",
        &query_seeds(),
        cases(400_000),
        Duration::from_secs(2),
        &mutate_query,
        &check_query,
    );
}

// ---------------------------------------------------------------------------------------------
// The CLI's --params JSON

/// Good parameter files: the defaults, each kernel, and every key set.
fn params_seeds() -> Vec<Vec<u8>> {
    let mut seeds = vec![
        serde_json::to_vec(&gabor_lab::noise::Params::default()).unwrap(),
        br#"{"kernel": "cosine", "a": 0.1}"#.to_vec(),
        br#"{"kernel": "anisotropic", "aspect": 4, "filtering": "isotropic", "filter_width": 2}"#
            .to_vec(),
        br#"{"output": "phasor", "truncation": "smooth", "seed": 4294967295, "impulses": 256}"#
            .to_vec(),
        b"{}".to_vec(),
    ];
    let mut all = AppState::default().to_json();
    if let Some(map) = all.as_object_mut() {
        map.retain(|key, _| NAMES.contains(&key.as_str()));
    }
    seeds.push(serde_json::to_vec(&all).unwrap());
    seeds
}

/// Whatever the bytes, `parse_params` answers; what it accepts validates, reads back the same
/// from its own JSON, and sets up a plane noise without panicking.
fn check_params(bytes: &[u8]) -> Result<Verdict, String> {
    let params = match gabor_lab::cli::parse_params(bytes) {
        Ok(params) => params,
        Err(message) if message.is_empty() => return Err("an error without a message".into()),
        Err(_) => return Ok(Verdict::Refused),
    };
    params
        .validate()
        .map_err(|e| format!("accepted invalid parameters: {e}"))?;
    let again = serde_json::to_vec(&params).unwrap();
    match gabor_lab::cli::parse_params(&again) {
        Ok(back) if back == params => {}
        other => return Err(format!("{params:?} does not read back: {other:?}")),
    }
    let noise = gabor_lab::noise::PlaneNoise::new(&params);
    let view = gabor_lab::noise::View::default();
    let kernel = noise.shape.filter(noise.footprint(&view));
    let value = noise.value_at(10.5, 20.5, &kernel);
    if !value.iter().all(|v| v.is_finite()) {
        return Err(format!("{params:?} gives the noise value {value:?}"));
    }
    Ok(Verdict::Accepted)
}

#[test]
fn fuzz_params_json() {
    run(
        "params",
        &params_seeds(),
        cases(1_000_000),
        Duration::from_secs(2),
        &mutate_text,
        &check_params,
    );
}
