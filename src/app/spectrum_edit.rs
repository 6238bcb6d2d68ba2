//! The spectrum as a control (issue 19, part 2): a lobe's centre dragged sets its F0 and ω0, its
//! edge its bandwidth a; a double click adds a lobe, a right click on a centre removes one. Pure
//! logic on frequencies (cycles per noise pixel); spectrum_view.rs maps the pointer to them. Every
//! edit goes through `AppState::set`, so a refused one (a crowded table) changes nothing and says
//! why.

use super::state::AppState;
use crate::noise::Kernel;
use crate::noise::lobes::{Lobe, Lobes, MAX_LOBES};
use crate::noise::params::range_of;

/// What a drag holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Handle {
    /// Lobe `index`'s centre (`mirror`: the one at -μ).
    Centre { index: usize, mirror: bool },
    /// Lobe `index`'s 1/e contour: its distance to the centre sets a.
    Edge { index: usize },
}

/// The lobes as the spectrum draws them: the table, or the sliders' one lobe.
pub fn lobes_of(state: &AppState) -> Vec<Lobe> {
    if state.params.lobes.is_empty() {
        vec![Lobe::of(&state.params, 1.0)]
    } else {
        state.params.lobes.0.clone()
    }
}

/// A lobe's centre μ = F0 (cos ω0, sin ω0), cycles per noise pixel.
pub fn centre(lobe: &Lobe) -> (f32, f32) {
    (lobe.f0 * lobe.omega0.cos(), lobe.f0 * lobe.omega0.sin())
}

/// The radius of a lobe's 1/e power contour: 4π² ρ² / (2π a²) = 1 for C = I / (2π a²), so
/// ρ = a / √(2π) (along ω0 for the anisotropic kernel).
pub fn contour_radius(a: f32) -> f32 {
    a / std::f32::consts::TAU.sqrt()
}

/// The handle within `reach` of frequency `f` (cycles per noise pixel), centres first.
pub fn handle_at(state: &AppState, f: (f32, f32), reach: f32) -> Option<Handle> {
    if state.params.kernel == Kernel::Cosine {
        return None;
    }
    let lobes = lobes_of(state);
    let distance = |a: (f32, f32), b: (f32, f32)| (a.0 - b.0).hypot(a.1 - b.1);
    let nearest = |candidates: Vec<(f32, Handle)>| {
        candidates
            .into_iter()
            .filter(|(d, _)| *d <= reach)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, h)| h)
    };
    let mut centres = Vec::new();
    let mut edges = Vec::new();
    for (index, lobe) in lobes.iter().enumerate() {
        let c = centre(lobe);
        let rho = contour_radius(lobe.a);
        for (mirror, c) in [(false, c), (true, (-c.0, -c.1))] {
            centres.push((distance(f, c), Handle::Centre { index, mirror }));
            edges.push(((distance(f, c) - rho).abs(), Handle::Edge { index }));
        }
    }
    nearest(centres).or_else(|| nearest(edges))
}

/// The table with lobe `index` changed by `edit` (the sliders' lobe when there is no table).
fn edited(state: &AppState, index: usize, edit: impl FnOnce(&mut Lobe)) -> Vec<Lobe> {
    let mut lobes = lobes_of(state);
    if let Some(lobe) = lobes.get_mut(index) {
        edit(lobe);
    }
    lobes
}

/// Writes `lobes` through the setters: the sliders when there is one lobe and no table, else the
/// table. On a refusal nothing changes.
fn write(state: &mut AppState, lobes: Vec<Lobe>) -> Result<(), String> {
    let mut next = state.clone();
    let result = if lobes.len() == 1 && state.params.lobes.is_empty() {
        let l = lobes[0];
        ["f0", "omega0", "a"]
            .into_iter()
            .zip([l.f0, l.omega0, l.a])
            .try_for_each(|(name, v)| next.set(name, &v.to_string()))
    } else {
        let table = if lobes.len() <= 1 {
            Lobes::default()
        } else {
            Lobes(lobes)
        };
        next.set("lobes", &table.to_string())
    };
    result.map_err(|e| e.to_string())?;
    *state = next;
    Ok(())
}

fn clamp_to(name: &str, v: f32) -> f32 {
    let (lo, hi) = range_of(name).expect("a parameter");
    v.clamp(lo, hi)
}

/// Drags `handle` to frequency `f`: a centre takes F0 = |f| and ω0 = its angle (the mirror's
/// opposite), an edge takes a from its distance to the centre; each kept within its range (the
/// lobe stops at the range's edge, where the pointer can see it).
pub fn drag(state: &mut AppState, handle: Handle, f: (f32, f32)) -> Result<(), String> {
    let lobes = match handle {
        Handle::Centre { index, mirror } => {
            let f = if mirror { (-f.0, -f.1) } else { f };
            edited(state, index, |l| {
                l.f0 = clamp_to("f0", f.0.hypot(f.1));
                l.omega0 = f.1.atan2(f.0);
            })
        }
        Handle::Edge { index } => edited(state, index, |l| {
            let c = centre(l);
            let rho = (f.0 - c.0)
                .hypot(f.1 - c.1)
                .min((f.0 + c.0).hypot(f.1 + c.1));
            l.a = clamp_to("a", rho * std::f32::consts::TAU.sqrt());
        }),
    };
    write(state, lobes)
}

/// A lobe added at frequency `f`, of weight 1 and lobe 1's bandwidth and aspect.
pub fn add(state: &mut AppState, f: (f32, f32)) -> Result<(), String> {
    let mut lobes = lobes_of(state);
    if lobes.len() >= MAX_LOBES {
        return Err(format!("lobes: at most {MAX_LOBES}"));
    }
    lobes[0].weight = lobes[0].weight.max(1e-4);
    let first = lobes[0];
    lobes.push(Lobe {
        weight: 1.0,
        f0: clamp_to("f0", f.0.hypot(f.1)),
        omega0: f.1.atan2(f.0),
        ..first
    });
    let mut next = state.clone();
    next.set("lobes", &Lobes(lobes).to_string())
        .map_err(|e| e.to_string())?;
    *state = next;
    Ok(())
}

/// Lobe `index` removed (lobe 1, the sliders', stays: the next lobe takes its place).
pub fn remove(state: &mut AppState, index: usize) -> Result<(), String> {
    let mut lobes = lobes_of(state);
    if lobes.len() <= 1 {
        return Err("the last lobe stays".into());
    }
    lobes.remove(index);
    let table = if lobes.len() == 1 {
        // One lobe left: it becomes the sliders'.
        let l = lobes[0];
        let mut next = state.clone();
        next.set("lobes", "").map_err(|e| e.to_string())?;
        for (name, v) in [
            ("f0", l.f0),
            ("omega0", l.omega0),
            ("a", l.a),
            ("aspect", l.aspect),
        ] {
            next.set(name, &v.to_string()).map_err(|e| e.to_string())?;
        }
        *state = next;
        return Ok(());
    } else {
        Lobes(lobes)
    };
    let mut next = state.clone();
    next.set("lobes", &table.to_string())
        .map_err(|e| e.to_string())?;
    *state = next;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dragging_the_sliders_lobe_sets_f0_and_omega0() {
        let mut s = AppState::default();
        let c = centre(&lobes_of(&s)[0]);
        assert_eq!(
            handle_at(&s, (c.0 + 0.001, c.1), 0.005),
            Some(Handle::Centre {
                index: 0,
                mirror: false
            })
        );
        drag(
            &mut s,
            Handle::Centre {
                index: 0,
                mirror: false,
            },
            (0.0, 0.1),
        )
        .unwrap();
        assert!((s.params.f0 - 0.1).abs() < 1e-6);
        assert!((s.params.omega0 - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
        assert!(s.params.lobes.is_empty());
        // The mirror at -μ moves the same lobe.
        drag(
            &mut s,
            Handle::Centre {
                index: 0,
                mirror: true,
            },
            (-0.2, 0.0),
        )
        .unwrap();
        assert!((s.params.f0 - 0.2).abs() < 1e-6 && s.params.omega0.abs() < 1e-6);
        // Past the range: F0 stops at 0.5.
        drag(
            &mut s,
            Handle::Centre {
                index: 0,
                mirror: false,
            },
            (0.9, 0.0),
        )
        .unwrap();
        assert_eq!(s.params.f0, 0.5);
    }

    #[test]
    fn the_edge_sets_the_bandwidth_and_lobes_are_added_and_removed() {
        let mut s = AppState::default();
        let c = centre(&lobes_of(&s)[0]);
        let rho = contour_radius(s.params.a);
        let on_edge = (c.0 + rho, c.1);
        assert_eq!(
            handle_at(&s, on_edge, 0.002),
            Some(Handle::Edge { index: 0 })
        );
        drag(&mut s, Handle::Edge { index: 0 }, (c.0 + 2.0 * rho, c.1)).unwrap();
        assert!((s.params.a - 0.1).abs() < 1e-5, "{}", s.params.a);
        add(&mut s, (0.0, -0.15)).unwrap();
        assert_eq!(s.params.lobes.len(), 2);
        let second = s.params.lobes.0[1];
        assert!((second.f0 - 0.15).abs() < 1e-6 && (second.a - 0.1).abs() < 1e-5);
        drag(
            &mut s,
            Handle::Centre {
                index: 1,
                mirror: false,
            },
            (0.05, 0.05),
        )
        .unwrap();
        assert!((s.params.lobes.0[1].f0 - 0.05f32.hypot(0.05)).abs() < 1e-6);
        // Lobe 1 still is the sliders.
        assert!(s.params.lobes.0[0].is_the_sliders(&s.params));
        remove(&mut s, 0).unwrap();
        assert!(s.params.lobes.is_empty());
        assert!((s.params.f0 - 0.05f32.hypot(0.05)).abs() < 1e-6);
        assert!(remove(&mut s, 0).is_err());
    }

    #[test]
    fn a_refused_edit_changes_nothing() {
        let mut s = AppState::default();
        s.set("lobes", "1:0.1:0:0.5;0.001:0.1:1:0.5").unwrap();
        let before = s.clone();
        // Lobe 2, of little weight, narrowed to a = 0.005 (its edge dragged onto its centre)
        // would crowd the cells with its 100 times wider support.
        let c = centre(&s.params.lobes.0[1]);
        let e = drag(&mut s, Handle::Edge { index: 1 }, c).unwrap_err();
        assert!(e.contains("more than 96"), "{e}");
        assert_eq!(s, before);
    }
}
