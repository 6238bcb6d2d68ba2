//! The URL query: the presets' links and hand-made ones, mutated; any query applies without a
//! panic, and the state it gives survives its own link.

use super::mutate::mutate_bytes;
use super::*;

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
