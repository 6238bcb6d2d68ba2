//! The plane's impulses made once per frame (noise/plane_tiles.rs) against the per-pixel noise of
//! eq. 4 they replace: the same noise for every kernel, truncation, filtering and view, and the
//! impulses a pixel reads against those that contribute. CPU only; tests/it/gpu/plane_tiles.rs holds
//! the compute pass and the tiled fragments to these twins.

use gabor_lab::noise::kernel::FilteredKernel;
use gabor_lab::noise::params::Filtering;
use gabor_lab::noise::plane::PlaneSetup;
use gabor_lab::noise::plane_tiles::{ImpulseTiles, MAX_TILE_BYTES, TileWindow, slot_capacity};
use gabor_lab::noise::{Kernel, Params, PlaneNoise, Truncation, View, stats};

/// Cell coordinates of pixel (i, j), as the shader computes them.
fn pixel_frac(setup: &PlaneSetup, i: u32, j: u32) -> [f32; 2] {
    let c = &setup.cells;
    let (x, y) = (i as f32 + 0.5, j as f32 + 0.5);
    [
        c.frac[0] + (c.step[0] * x + c.step[1] * y),
        c.frac[1] + (c.step[2] * x + c.step[3] * y),
    ]
}

/// The largest |tiled - per pixel| over a width × height image of `view` (both complex parts),
/// and the impulses read and contributing per pixel.
fn compare(
    noise: &PlaneNoise,
    view: &View,
    size: (u32, u32),
    tiles: &ImpulseTiles,
) -> (f32, f64, f64) {
    let setup = noise.setup(view, size.0, false);
    let fk: &FilteredKernel = &setup.filtered;
    let (mut max, mut read, mut contributing) = (0.0f32, 0u64, 0u64);
    for j in 0..size.1 {
        for i in 0..size.0 {
            let frac = pixel_frac(&setup, i, j);
            let want = noise.plane_noise(setup.cells.base, frac, fk);
            let got = noise.plane_noise_tiled(tiles, setup.cells.base, frac, fk);
            max = max
                .max((got.sum[0] - want[0]).abs())
                .max((got.sum[1] - want[1]).abs());
            read += u64::from(got.read);
            contributing += u64::from(noise.impulses_around(setup.cells.base, frac).contributing);
        }
    }
    let pixels = f64::from(size.0 * size.1);
    (max, read as f64 / pixels, contributing as f64 / pixels)
}

fn window_for(noise: &PlaneNoise, view: &View, size: (u32, u32)) -> TileWindow {
    let cells = noise.view_cells(view);
    let capacity = slot_capacity(noise.exp_neg_mean);
    TileWindow::for_image(&cells, size.0, size.1, capacity, MAX_TILE_BYTES).unwrap()
}

#[test]
fn the_tiles_give_the_per_pixel_noise_for_every_kernel_and_view() {
    let views = [
        View::default(),
        View {
            origin: [-1234.5, 987.25],
            scale: 4.0,
        },
        View {
            origin: [999_999.875, -999_999.5],
            scale: 0.25,
        },
    ];
    let mut worst_ratio = 0.0f64;
    for kernel in Kernel::ALL {
        for truncation in Truncation::ALL {
            for (filtering, aspect) in [(Filtering::None, 0.3), (Filtering::Anisotropic, 3.0)] {
                let params = Params {
                    kernel,
                    truncation,
                    filtering,
                    aspect,
                    omega0: 0.9,
                    seed: 77,
                    ..Params::default()
                };
                let noise = PlaneNoise::new(&params);
                let three_sigma = 3.0 * stats::variance_truncated(&params).sqrt() as f32;
                for view in &views {
                    let size = (48, 40);
                    let tiles = ImpulseTiles::generate(&noise, window_for(&noise, view, size));
                    let (max, read, contributing) = compare(&noise, view, size, &tiles);
                    worst_ratio = worst_ratio.max(read / contributing);
                    assert!(
                        max <= 1e-5 * three_sigma,
                        "{kernel:?} {truncation:?} {filtering:?} {view:?}: {max:e} against 3σ {three_sigma}"
                    );
                }
            }
        }
    }
    eprintln!("impulses read over those contributing, worst image: {worst_ratio:.2}");
    assert!(worst_ratio <= 1.6, "{worst_ratio}");
}

#[test]
fn a_pixel_reads_half_of_what_it_made_and_little_more_than_it_uses() {
    for impulses in [4.0, 16.0, 64.0, 256.0] {
        let params = Params {
            impulses,
            ..Params::default()
        };
        let noise = PlaneNoise::new(&params);
        let view = View::default();
        let size = (64, 64);
        let tiles = ImpulseTiles::generate(&noise, window_for(&noise, &view, size));
        let (max, read, contributing) = compare(&noise, &view, size, &tiles);
        let setup = noise.setup(&view, size.0, false);
        let mut generated = 0u64;
        for j in 0..size.1 {
            for i in 0..size.0 {
                let frac = pixel_frac(&setup, i, j);
                generated += u64::from(noise.impulses_around(setup.cells.base, frac).generated);
            }
        }
        let generated = generated as f64 / 4096.0;
        eprintln!(
            "{impulses} impulses per kernel: made per pixel {generated:.1}, read from the tiles {read:.1}, contributing {contributing:.1} ({:.2}x), max |difference| {max:e}",
            read / contributing
        );
        // Exactly: the disk (π) of the 3×3 cells (9) within the sub-cells it reaches.
        assert!(read <= 0.5 * generated, "{read} of {generated}");
        assert!(read <= 1.5 * contributing, "{read} for {contributing}");
    }
}

#[test]
fn full_and_missing_cells_are_made_by_the_pixel() {
    let params = Params::default();
    let noise = PlaneNoise::new(&params);
    let view = View {
        origin: [40.0, -75.0],
        scale: 1.5,
    };
    let size = (40, 40);
    let three_sigma = 3.0 * stats::variance_truncated(&params).sqrt() as f32;
    let full = window_for(&noise, &view, size);
    // Slots of 12 (most cells hold more: made by the pixel), and a window a quarter the size
    // (the cells beyond it made by the pixel).
    let small = TileWindow {
        capacity: 12,
        ..full
    };
    let part = TileWindow {
        size: [full.size[0] / 2, full.size[1] / 2],
        ..full
    };
    for window in [small, part] {
        let tiles = ImpulseTiles::generate(&noise, window);
        let (max, read, _) = compare(&noise, &view, size, &tiles);
        eprintln!("{window:?}: {read:.1} read per pixel, max |difference| {max:e}");
        assert!(max <= 1e-5 * three_sigma, "{window:?}: {max}");
    }
    let tiles = ImpulseTiles::generate(&noise, small);
    let overflowing = tiles
        .bucket_ends
        .iter()
        .filter(|e| !gabor_lab::noise::plane_tiles::fits(e))
        .count();
    assert!(overflowing > tiles.bucket_ends.len() / 2, "{overflowing}");
}

#[test]
fn a_window_past_its_budget_is_refused_before_it_is_made() {
    // a = 0.2 (r = 4.9 px) zoomed out 16 times on a 2048² image: about 7000² cells.
    let params = Params {
        a: 0.2,
        ..Params::default()
    };
    let noise = PlaneNoise::new(&params);
    let view = View {
        origin: [0.0, 0.0],
        scale: 16.0,
    };
    let cells = noise.view_cells(&view);
    let capacity = slot_capacity(noise.exp_neg_mean);
    let e = TileWindow::for_image(&cells, 2048, 2048, capacity, MAX_TILE_BYTES).unwrap_err();
    assert!(e.contains("more than a window holds"), "{e}");
    // Cells that are not finite, and an empty image.
    let nan = gabor_lab::noise::plane::ViewCells {
        frac: [f32::NAN, 0.0],
        ..cells
    };
    assert!(TileWindow::for_image(&nan, 64, 64, capacity, MAX_TILE_BYTES).is_err());
    assert!(TileWindow::for_image(&cells, 0, 64, capacity, MAX_TILE_BYTES).is_err());
    // The reference demo's 1024² frame: a few thousand cells of 56 slots.
    let reference = PlaneNoise::new(&Params::default());
    let w = window_for(&reference, &View::default(), (1024, 1024));
    assert_eq!(w.capacity, 56);
    assert!(w.cell_count() < 4000, "{w:?}");
    let _: &PlaneSetup = &reference.setup(&View::default(), 8, false);
}
