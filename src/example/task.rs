//! A fit as a task of small steps, so whoever runs it can report progress and hear a
//! cancellation between them: the page's worker (jobs/worker.rs), a thread on the desktop, the
//! page's frames where it has no worker, and the CLI (`gabor-lab fit`) all step the same task,
//! so they make the same table from the same bytes.
//!
//! The steps: the file decoded (its header checked first, `Exemplar::decode`), its Welch
//! spectrum, then one lattice of [`LATTICES`] a step; the last step keeps the best-scoring fit
//! (`fit::best_fit`) and makes the [`FitOutcome`]: the table, how well it fits, and what the
//! app shows beside the noise (the exemplar's centre and the two spectra).

use super::fit::{Fit, LATTICES, best_fit, fit_lattice};
use super::welch::{TILE, WelchSpectrum};
use super::{Exemplar, ExemplarError};
use crate::noise::Params;
use serde::{Deserialize, Serialize};
use web_time::Instant;

/// How many steps a fit takes: the decoding, the Welch spectrum, one per lattice.
pub const STEPS: usize = 2 + LATTICES.len();

/// The largest side of the exemplar's preview (its centre, one exemplar pixel per screen pixel).
pub const PREVIEW_SIDE: u32 = 512;

/// The exemplar's centre as 8-bit grey, row-major.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preview {
    pub width: u32,
    pub height: u32,
    pub grey: Vec<u8>,
}

/// What a fit made, as the app shows it and the worker sends it (JSON).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitOutcome {
    /// The file's name, as the user gave it.
    pub name: String,
    /// The base parameters with the fitted table (`Fit::params`).
    pub params: Params,
    /// The fit's weighted residual relative to the spectrum (`Fit::residual`).
    pub residual: f64,
    /// The table's predicted spectrum against the photograph's: the Bhattacharyya coefficient
    /// and the log-power correlation (`WelchSpectrum`).
    pub bhattacharyya: f64,
    pub log_correlation: f64,
    /// The exemplar's size in pixels and the Welch tiles averaged.
    pub size: [u32; 2],
    pub tiles: usize,
    /// The impulses lowered so the table's cells are not too crowded: from, to.
    pub impulses_lowered: Option<[f32; 2]>,
    pub preview: Preview,
    /// The photograph's Welch spectrum and the table's predicted one, `TILE` × `TILE` bins each
    /// (`WelchSpectrum::index`), each summing to 1.
    pub exemplar_spectrum: Vec<f32>,
    pub fitted_spectrum: Vec<f32>,
    /// The fit's time from the first step to the last.
    pub seconds: f64,
}

impl FitOutcome {
    /// Checks what arrived from elsewhere (the worker) as any input: the parameters in range,
    /// the arrays of their stated sizes, every number finite.
    pub fn validate(&self) -> Result<(), String> {
        self.params.validate().map_err(|e| e.to_string())?;
        let p = &self.preview;
        if !(1..=PREVIEW_SIDE).contains(&p.width) || !(1..=PREVIEW_SIDE).contains(&p.height) {
            return Err(format!(
                "a preview of {} × {} pixels (at most {PREVIEW_SIDE} a side)",
                p.width, p.height
            ));
        }
        if p.grey.len() != (p.width * p.height) as usize {
            return Err(format!(
                "a preview of {} values for {} × {}",
                p.grey.len(),
                p.width,
                p.height
            ));
        }
        for (what, spectrum) in [
            ("exemplar", &self.exemplar_spectrum),
            ("fitted", &self.fitted_spectrum),
        ] {
            if spectrum.len() != TILE * TILE || spectrum.iter().any(|v| !v.is_finite() || *v < 0.0)
            {
                return Err(format!("the {what} spectrum is not {TILE} × {TILE} powers"));
            }
        }
        let figures = [
            self.residual,
            self.bhattacharyya,
            self.log_correlation,
            self.seconds,
        ];
        if figures.iter().any(|v| !v.is_finite()) {
            return Err("a figure of the fit is not finite".into());
        }
        Ok(())
    }
}

enum Stage {
    Decode(std::sync::Arc<Vec<u8>>),
    Welch(Exemplar),
    Lattice(Exemplar, WelchSpectrum, Vec<(f64, Fit)>),
    Finished,
}

/// A fit of one image file's bytes, a step at a time.
pub struct FitTask {
    name: String,
    base: Params,
    stage: Stage,
    steps_done: usize,
    started: Option<Instant>,
}

impl FitTask {
    /// A fit of `bytes` (a PNG or JPEG called `name`), starting from `base` (the kernel's other
    /// parameters: impulses, seed, filtering, filter_width).
    /// A fit of the file `name` whose contents are `bytes` (owned, or shared with the file's
    /// holder: a dropped file is not copied), from the parameters `base`.
    pub fn new(name: String, bytes: impl Into<std::sync::Arc<Vec<u8>>>, base: Params) -> Self {
        Self {
            name,
            base,
            stage: Stage::Decode(bytes.into()),
            steps_done: 0,
            started: None,
        }
    }

    pub fn steps_done(&self) -> usize {
        self.steps_done
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// Takes the next step; the outcome after the last, or why the file was refused (the task is
    /// over then either way).
    pub fn step(&mut self) -> Result<Option<FitOutcome>, ExemplarError> {
        let started = *self.started.get_or_insert_with(Instant::now);
        self.steps_done += 1;
        self.stage = match std::mem::replace(&mut self.stage, Stage::Finished) {
            Stage::Decode(bytes) => Stage::Welch(Exemplar::decode(&bytes)?),
            Stage::Welch(exemplar) => {
                let spectrum = WelchSpectrum::of_image(
                    &exemplar.values,
                    exemplar.width as usize,
                    exemplar.height as usize,
                )
                .ok_or_else(|| {
                    ExemplarError("the image is flat: it has no spectrum to fit".into())
                })?;
                Stage::Lattice(exemplar, spectrum, Vec::with_capacity(LATTICES.len()))
            }
            Stage::Lattice(exemplar, spectrum, mut fits) => {
                fits.push(fit_lattice(&spectrum, &self.base, fits.len()));
                if fits.len() < LATTICES.len() {
                    Stage::Lattice(exemplar, spectrum, fits)
                } else {
                    let fit = best_fit(fits).expect("a lattice");
                    let seconds = started.elapsed().as_secs_f64();
                    return Ok(Some(self.outcome(&exemplar, &spectrum, fit, seconds)));
                }
            }
            Stage::Finished => return Err(ExemplarError("the fit is over".into())),
        };
        Ok(None)
    }

    /// Steps until the end (the CLI, a thread).
    pub fn run(mut self) -> Result<FitOutcome, ExemplarError> {
        loop {
            if let Some(outcome) = self.step()? {
                return Ok(outcome);
            }
        }
    }

    fn outcome(
        &self,
        exemplar: &Exemplar,
        spectrum: &WelchSpectrum,
        fit: Fit,
        seconds: f64,
    ) -> FitOutcome {
        let floats = |v: &[f64]| v.iter().map(|&p| p as f32).collect();
        FitOutcome {
            name: self.name.clone(),
            bhattacharyya: fit.bhattacharyya,
            log_correlation: fit.log_correlation,
            params: fit.params,
            residual: fit.residual,
            size: [exemplar.width, exemplar.height],
            tiles: spectrum.tiles,
            impulses_lowered: fit.impulses_lowered.map(|(from, to)| [from, to]),
            preview: preview(exemplar),
            exemplar_spectrum: floats(&spectrum.power),
            fitted_spectrum: floats(&fit.predicted),
            seconds,
        }
    }
}

/// The exemplar's centre, at most [`PREVIEW_SIDE`] a side, as 8-bit grey.
fn preview(exemplar: &Exemplar) -> Preview {
    let (width, height) = (
        exemplar.width.min(PREVIEW_SIDE),
        exemplar.height.min(PREVIEW_SIDE),
    );
    let (x0, y0) = ((exemplar.width - width) / 2, (exemplar.height - height) / 2);
    let grey = (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let v = exemplar.values[((y0 + y) * exemplar.width + x0 + x) as usize];
            (v.clamp(0.0, 1.0) * 255.0).round() as u8
        })
        .collect();
    Preview {
        width,
        height,
        grey,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::fit_exemplar;

    /// A 128² PNG of two crossed waves and a little hash noise.
    fn png() -> Vec<u8> {
        let n = 128u32;
        let image = image::GrayImage::from_fn(n, n, |x, y| {
            let (x, y) = (x as f32, y as f32);
            let hash = ((x * 12.9898 + y * 78.233).sin() * 43758.547).fract();
            let v = 0.5
                + 0.2 * (std::f32::consts::TAU * (0.1 * x + 0.05 * y)).sin()
                + 0.1 * (std::f32::consts::TAU * 0.2 * y).cos()
                + 0.05 * hash;
            image::Luma([(v.clamp(0.0, 1.0) * 255.0) as u8])
        });
        let mut bytes = Vec::new();
        image
            .write_to(
                &mut std::io::Cursor::new(&mut bytes),
                image::ImageFormat::Png,
            )
            .unwrap();
        bytes
    }

    #[test]
    fn the_steps_make_the_fit_that_fit_exemplar_makes() {
        let bytes = png();
        let base = Params::default();
        let mut task = FitTask::new("waves.png".into(), bytes.clone(), base.clone());
        let mut outcome = None;
        for step in 1..=STEPS {
            let result = task.step().unwrap();
            assert_eq!(task.steps_done(), step);
            assert_eq!(result.is_some(), step == STEPS, "step {step}");
            outcome = result;
        }
        let outcome = outcome.unwrap();
        let exemplar = Exemplar::decode(&bytes).unwrap();
        let spectrum = WelchSpectrum::of_image(&exemplar.values, 128, 128).unwrap();
        let fit = fit_exemplar(&spectrum, &base);
        assert_eq!(outcome.params, fit.params);
        assert_eq!(outcome.residual, fit.residual);
        assert_eq!(outcome.tiles, 9);
        assert_eq!((outcome.preview.width, outcome.preview.height), (128, 128));
        assert!(task.step().is_err(), "a finished task takes no more steps");
        outcome.validate().unwrap();
    }

    #[test]
    fn the_outcome_round_trips_through_json_and_bad_ones_are_refused() {
        let outcome = FitTask::new("w.png".into(), png(), Params::default())
            .run()
            .unwrap();
        let text = serde_json::to_string(&outcome).unwrap();
        let back: FitOutcome = serde_json::from_str(&text).unwrap();
        assert_eq!(back, outcome);
        let mut bad = outcome.clone();
        bad.preview.grey.pop();
        assert!(bad.validate().unwrap_err().contains("preview"));
        let mut bad = outcome.clone();
        bad.fitted_spectrum[3] = f32::NAN;
        assert!(bad.validate().unwrap_err().contains("fitted spectrum"));
        let mut bad = outcome;
        bad.params.a = -1.0;
        assert!(bad.validate().is_err());
    }

    #[test]
    fn a_file_that_is_no_image_ends_the_task_at_its_first_step() {
        let mut task = FitTask::new("notes.txt".into(), b"hello".to_vec(), Params::default());
        let error = task.step().unwrap_err();
        assert!(error.0.contains("not a PNG or JPEG"), "{error}");
    }
}
