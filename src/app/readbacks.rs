//! The read-backs the app runs (the spectrum's raw target, `readPixels`, Save PNG): started when
//! wanted and not in flight, refused at once where the mode cannot answer, finished when the GPU
//! has copied.

use super::*;

/// What a read-back in flight is for.
pub(super) enum Purpose {
    // Boxed: a frame holds its lobe table (a few kilobytes).
    Spectrum { frame: Box<PlaneFrame>, side: u32 },
    Pixels,
    SavePng,
}

impl GaborApp {
    pub(super) fn busy(&self, f: impl Fn(&Purpose) -> bool) -> bool {
        self.readbacks.iter().any(|(p, _)| f(p))
    }

    /// Why `readPixels` cannot be answered in this mode now, if it cannot (it is then refused at
    /// once rather than left pending). A view that will draw (the first frame, a sampling run in
    /// progress) keeps the request until it has.
    pub(super) fn unreadable(&self, mode: Mode) -> Option<String> {
        match mode {
            Mode::Samples => Some(
                "readPixels reads the raw noise of the plane and surface views; the samples view has none"
                    .into(),
            ),
            Mode::Surface => match &self.surface {
                None => Some("the surface view has no GPU renderer".into()),
                Some(s) if !s.has_drawn() && s.running_job().is_none() => Some(
                    "the surface view has nothing to show (its samples were refused; see the messages)"
                        .into(),
                ),
                Some(_) => None,
            },
            Mode::Plane => None,
        }
    }

    /// Starts the read-backs that are wanted and not yet in flight.
    pub(super) fn start_readbacks(&mut self, rs: &RenderState, save_png: bool, mode: Mode) {
        if let Some(reason) = self.unreadable(mode) {
            let requests = std::mem::take(&mut self.shared.borrow_mut().pixel_requests);
            for request in requests {
                request(Err(reason.clone()));
            }
        }
        let Some(plane) = &self.plane else { return };
        let target = &plane.target;
        if let Some(frame) = self.spectrum_wanted
            && plane.has_drawn()
            && !self.busy(|p| matches!(p, Purpose::Spectrum { .. }))
        {
            // The centre of the view, or with `compare` of its right (filtered) half.
            let (left, width) = if frame.compare {
                (target.width / 2, target.width - target.width / 2)
            } else {
                (0, target.width)
            };
            let side = width.min(target.height).min(spectrum::MAX_SIZE as u32);
            let origin = [left + (width - side) / 2, (target.height - side) / 2];
            let readback =
                Readback::start_region(&rs.device, &rs.queue, &target.raw, origin, [side, side]);
            self.readbacks.push((
                Purpose::Spectrum {
                    frame: Box::new(frame),
                    side,
                },
                readback,
            ));
            self.spectrum_wanted = None;
        }
        // readPixels and Save PNG read what the view shows: the plane, or the surface.
        let shown = match (mode, &self.surface) {
            (Mode::Surface, Some(surface)) if surface.has_drawn() => &surface.target.noise,
            (Mode::Plane, _) if plane.has_drawn() => target,
            _ => {
                if save_png {
                    self.shared
                        .borrow_mut()
                        .report("Save PNG saves the plane and surface views (once drawn)");
                }
                return;
            }
        };
        if !self.shared.borrow().pixel_requests.is_empty()
            && !self.busy(|p| matches!(p, Purpose::Pixels))
        {
            self.readbacks.push((
                Purpose::Pixels,
                Readback::start(&rs.device, &rs.queue, &shown.raw),
            ));
        }
        if save_png && !self.busy(|p| matches!(p, Purpose::SavePng)) {
            self.readbacks.push((
                Purpose::SavePng,
                Readback::start(&rs.device, &rs.queue, &shown.colour),
            ));
        }
    }

    /// Hands finished read-backs to whoever wanted them.
    pub(super) fn finish_readbacks(&mut self, ctx: &egui::Context) {
        let mut pending = Vec::new();
        for (purpose, readback) in std::mem::take(&mut self.readbacks) {
            let Some(result) = readback.try_take() else {
                pending.push((purpose, readback));
                continue;
            };
            let (width, height) = (readback.width, readback.height);
            match (purpose, result) {
                (Purpose::Spectrum { frame, side }, Ok(bytes)) => {
                    self.spectrum.update(
                        ctx,
                        &to_f32(&bytes),
                        side as usize,
                        side as usize,
                        *frame,
                    );
                }
                (Purpose::Pixels, result) => {
                    let requests = std::mem::take(&mut self.shared.borrow_mut().pixel_requests);
                    for request in requests {
                        request(result.clone().map(|bytes| Pixels {
                            width,
                            height,
                            values: to_f32(&bytes),
                        }));
                    }
                }
                (Purpose::SavePng, Ok(rgba)) => {
                    let name = format!("gabor-lab-{}.png", self.shared.borrow().state.params.seed);
                    let outcome = save::encode_png(&rgba, width, height)
                        .and_then(|png| save::save_file(&name, &png));
                    let message = outcome.map_or_else(
                        |e| format!("Save PNG failed: {e}"),
                        |w| format!("Saved {w}"),
                    );
                    self.shared.borrow_mut().report(message);
                }
                (_, Err(e)) => self
                    .shared
                    .borrow_mut()
                    .report(format!("GPU read-back failed: {e}")),
            }
        }
        self.readbacks = pending;
    }
}
