//! Presets that reproduce the paper's figures: each changes one parameter of the 2009 reference
//! demo (K = 1, a = 0.05, F0 = 0.0625, ω0 = π/4, 64 impulses per kernel).

use crate::noise::Params;
use std::f32::consts::{FRAC_PI_2, FRAC_PI_4};

pub struct Preset {
    pub name: String,
    pub params: Params,
}

pub fn all() -> Vec<Preset> {
    let base = Params::default;
    let mut presets = vec![Preset {
        name: "Reference demo (2009)".into(),
        params: base(),
    }];
    for (label, a) in [("2a", 0.01), ("2b", 0.05), ("2c", 0.1)] {
        presets.push(Preset {
            name: format!("Fig. {label}: a = {a}"),
            params: Params { a, ..base() },
        });
    }
    for (label, f0) in [("3a", 0.0325), ("3b", 0.0625), ("3c", 0.1)] {
        presets.push(Preset {
            name: format!("Fig. {label}: F0 = {f0}"),
            params: Params { f0, ..base() },
        });
    }
    for (label, text, omega0) in [
        ("4a", "-π/4", -FRAC_PI_4),
        ("4b", "π/2", FRAC_PI_2),
        ("4c", "π/4", FRAC_PI_4),
    ] {
        presets.push(Preset {
            name: format!("Fig. {label}: ω0 = {text}"),
            params: Params { omega0, ..base() },
        });
    }
    presets
}

#[cfg(test)]
mod tests {
    #[test]
    fn presets_are_valid_and_match_the_figures() {
        let presets = super::all();
        assert_eq!(presets.len(), 10);
        for p in &presets {
            p.params.validate().unwrap();
        }
        assert_eq!(presets[1].params.a, 0.01);
        assert_eq!(presets[6].params.f0, 0.1);
        assert_eq!(presets[8].params.omega0, std::f32::consts::FRAC_PI_2);
    }
}
