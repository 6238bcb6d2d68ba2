//! Every setting at its extremes: extreme floats taken or refused, huge values refused without
//! being echoed, and cameras at the edge.

use super::*;
use gabor_lab::app::state::AppState;

/// Every numeric setting of the one setter every door goes through (the URL query, `--set`,
/// JSON, `gaborLab.set`) with every extreme: refused with a message, or accepted into a state
/// whose every number is finite and that reads back identically.
#[test]
fn every_setting_takes_extreme_floats_or_refuses_them() {
    let extremes = [
        "0", "-0", "5e-324", "1e-45", "1e-300", "1e300", "3.5e38", "NaN", "inf", "-inf", "1e-6",
        "1e6",
    ];
    let names: Vec<&str> = gabor_lab::noise::params::NAMES
        .iter()
        .chain(gabor_lab::app::state::DISPLAY_NAMES.iter())
        .copied()
        .collect();
    let (mut accepted, mut refused) = (0, 0);
    for name in &names {
        for x in extremes {
            for text in [x.to_string(), format!("{x},{x},{x}"), format!("1,{x},1")] {
                let mut state = AppState::default();
                let before = state.to_json();
                match state.set(name, &text) {
                    Err(e) => {
                        assert!(!e.message.is_empty());
                        assert_eq!(state.to_json(), before, "{name}={text} refused but changed");
                        refused += 1;
                    }
                    Ok(()) => {
                        // A non-finite number would be written as null: only the settings
                        // that are null by default (off) may be.
                        let json = state.to_json();
                        for (key, value) in json.as_object().unwrap() {
                            assert!(
                                !value.is_null() || before[key].is_null(),
                                "{name}={text}: {key} null"
                            );
                        }
                        let mut again = AppState::default();
                        let warnings = again.apply_query(&state.to_query());
                        assert!(
                            warnings.is_empty(),
                            "{name}={text}: its own query: {warnings:?}"
                        );
                        // Every value through JSON (the --params file, `get`/`set`) comes
                        // back as it was; a link carries what its view uses (the rest at
                        // their defaults).
                        let mut through_json = AppState::default();
                        for (key, value) in json.as_object().unwrap() {
                            through_json.set_json(key, value).unwrap();
                        }
                        assert_eq!(through_json.to_json(), json, "{name}={text} through JSON");
                        assert_eq!(
                            again.to_json(),
                            state.link_view().to_json(),
                            "{name}={text} does not round-trip"
                        );
                        accepted += 1;
                    }
                }
            }
        }
    }
    println!("{accepted} accepted, {refused} refused");
    assert!(accepted > 0 && refused > 0);
    // The stated bound is accepted as the user writes it, in the type it is given in.
    let mut state = AppState::default();
    state.set("direction", "1e-6,0,0").unwrap();
    state.set("direction", "1e6,0,0").unwrap();
    assert!(state.set("direction", "9e-7,0,0").is_err());
}

#[test]
fn a_huge_value_is_refused_without_being_echoed() {
    let mut state = AppState::default();
    let huge = "9".repeat(500_000);
    for name in ["radius", "mesh", "kernel", "no_such_setting"] {
        let e = state.set(name, &huge).unwrap_err();
        assert!(
            e.to_string().len() < 300,
            "{name}: {} bytes",
            e.to_string().len()
        );
    }
    let e = state.set(&huge, "1").unwrap_err();
    assert!(e.to_string().len() < 300);
}

#[test]
fn a_near_camera_draws_and_a_degenerate_one_is_refused() {
    // The far plane was 10 × the distance: a camera nearer than about 13 units drew nothing.
    let dir = temp_dir("camera");
    let raw = dir.join("near.f32");
    for distance in ["1", "5", "12"] {
        let camera = format!("0.6,0.35,{distance}");
        let line = json_line(&[
            "render",
            "--mode",
            "surface",
            "--size",
            "32",
            "--camera",
            &camera,
            "--raw",
            raw.to_str().unwrap(),
        ]);
        let covered = line["covered_pixels"].as_u64().unwrap();
        println!("camera at {distance}: {covered} of 1024 pixels covered");
        assert!(covered > 0, "{line}");
    }
    for camera in ["0.6,0.35,1e-45", "0.6,0.35,0.5", "0.6,0.35,0"] {
        assert_refused(
            &[
                "render",
                "--mode",
                "surface",
                "--size",
                "32",
                "--camera",
                camera,
                "--raw",
                raw.to_str().unwrap(),
            ],
            "DISTANCE from 1",
        );
    }
}
