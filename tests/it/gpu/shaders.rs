//! Every WGSL module, as the app composes it, parses and validates through naga; and the
//! shader's constants agree with their CPU twins.

use gabor_lab::gpu::shaders;
use gabor_lab::noise::prng;

#[test]
fn every_module_validates() {
    let modules = shaders::all_modules();
    assert!(!modules.is_empty());
    for (name, source) in modules {
        let module = shaders::validate(&source).unwrap_or_else(|e| panic!("{name}: {e}"));
        let has = |stage| module.entry_points.iter().any(|e| e.stage == stage);
        assert!(
            (has(naga::ShaderStage::Vertex) && has(naga::ShaderStage::Fragment))
                || has(naga::ShaderStage::Compute),
            "{name} has its vertex and fragment entry points, or its compute one"
        );
    }
}

#[test]
fn a_broken_module_is_refused() {
    assert!(shaders::validate("fn f() -> f32 { return undefined_name; }").is_err());
}

#[test]
fn shader_constants_match_the_cpu_twins() {
    let noise = shaders::NOISE_WGSL;
    assert!(noise.contains(&format!(
        "const LCG_MULTIPLIER: u32 = {}u;",
        prng::LCG_MULTIPLIER
    )));
    assert!(noise.contains(&format!(
        "const MAX_IMPULSES_PER_CELL: u32 = {}u;",
        prng::MAX_IMPULSES_PER_CELL
    )));
    assert!(shaders::LOBES_WGSL.contains(&format!(
        "const MAX_LOBES: u32 = {}u;",
        gabor_lab::noise::lobes::MAX_LOBES
    )));
    assert!(shaders::SURFACE_LOBES_WGSL.contains(&format!(
        "const SURFACE_MAX_LOBES: u32 = {}u;",
        gabor_lab::noise::lobes::MAX_LOBES
    )));
    use gabor_lab::noise::params::{Filtering, Kernel, Output};
    let ids = [
        ("KERNEL_GABOR", Kernel::Gabor.id()),
        ("KERNEL_ISOTROPIC", Kernel::Isotropic.id()),
        ("KERNEL_COSINE", Kernel::Cosine.id()),
        ("KERNEL_ANISOTROPIC", Kernel::Anisotropic.id()),
        ("FILTERING_NONE", Filtering::None.id()),
        ("FILTERING_ISOTROPIC", Filtering::Isotropic.id()),
        ("OUTPUT_PHASE", Output::Phase.id()),
        ("OUTPUT_INTENSITY", Output::Intensity.id()),
        ("OUTPUT_PHASOR", Output::Phasor.id()),
        ("OUTPUT_DISTORTION", Output::Distortion.id()),
        ("OUTPUT_SHADING", Output::Shading.id()),
    ];
    for (name, id) in ids {
        assert!(
            noise.contains(&format!("const {name}: u32 = {id}u;")),
            "{name}"
        );
    }
    // colormap.wgsl's display_output repeats the output ids.
    for output in [
        Output::Phase,
        Output::Intensity,
        Output::Phasor,
        Output::Distortion,
        Output::Shading,
    ] {
        assert!(shaders::COLORMAP_WGSL.contains(&format!("output == {}u", output.id())));
    }
    let constant = |name: &str| -> f32 {
        let line = noise
            .lines()
            .find(|l| l.starts_with(&format!("const {name}: f32 = ")))
            .unwrap_or_else(|| panic!("{name}"));
        line.split('=')
            .nth(1)
            .unwrap()
            .trim()
            .trim_end_matches(';')
            .parse()
            .unwrap()
    };
    use gabor_lab::noise::kernel;
    assert_eq!(constant("FADED_FOOTPRINT"), kernel::FADED_FOOTPRINT);
    assert_eq!(constant("AMBIENT"), gabor_lab::noise::bump::AMBIENT);
    // The impulse tiles' constants (noise/plane_tiles.rs).
    use gabor_lab::noise::plane_tiles;
    let tiles = shaders::IMPULSE_TILES_WGSL;
    assert!(tiles.contains(&format!(
        "const SUBCELLS: u32 = {}u;",
        plane_tiles::SUBCELLS
    )));
    assert!(tiles.contains(&format!(
        "const OVERFLOW: u32 = {}u;",
        plane_tiles::OVERFLOW
    )));
    assert!(tiles.contains(&format!("const REACH: f32 = {};", plane_tiles::REACH)));
    assert!((constant("COSINE_SECOND_MOMENT") - kernel::cosine_second_moment()).abs() < 1e-7);
    // The surface frame's fallback weight and orientation id.
    let frame = shaders::SURFACE_FRAME_WGSL;
    let line = frame
        .lines()
        .find(|l| l.starts_with("const DIRECTION_FALLBACK: f32 = "))
        .expect("DIRECTION_FALLBACK");
    let value: f32 = line
        .split('=')
        .nth(1)
        .unwrap()
        .trim()
        .trim_end_matches(';')
        .parse()
        .unwrap();
    assert_eq!(value, gabor_lab::noise::surface::DIRECTION_FALLBACK);
    use gabor_lab::noise::surface::Orientation;
    assert!(frame.contains(&format!(
        "const ORIENTATION_DIRECTION: u32 = {}u;",
        Orientation::Direction.id()
    )));
    // The methods' ids, and each method's functions named as their CPU twins.
    use gabor_lab::noise::params::Method;
    for (name, method) in [
        ("METHOD_SETUP_FREE", Method::SetupFree),
        ("METHOD_SOLID", Method::Solid),
        ("METHOD_UV", Method::Uv),
    ] {
        let line = format!("const {name}: u32 = {}u;", method.id());
        assert!(shaders::SURFACE_WGSL.contains(&line), "{line}");
    }
    for (file, names) in [
        (
            frame,
            &[
                "guided_axis",
                "guide_times",
                "tangent_jacobian",
                "tangent_footprint",
            ][..],
        ),
        (
            shaders::SURFACE_SETUP_FREE_WGSL,
            &[
                "sample_contribution",
                "falloff_weight",
                "setup_free_cell_in_reach",
                "setup_free_value",
            ][..],
        ),
        (
            shaders::SURFACE_SOLID_WGSL,
            &[
                "solid_kernel",
                "solid_contribution",
                "solid_cell_in_reach",
                "solid_distortion",
                "sample_direction",
                "solid_value",
                "solid_term",
            ][..],
        ),
        (
            shaders::SURFACE_UV_WGSL,
            &[
                "texture_cell",
                "texture_stretch",
                "texture_gradient",
                "uv_value",
            ][..],
        ),
        (
            shaders::SURFACE_LOBES_WGSL,
            &[
                "sample_lobe_uniform",
                "setup_free_lobes_contribution",
                "setup_free_lobes_cell_in_reach",
                "setup_free_lobes_extent",
                "setup_free_lobes_row_span",
                "setup_free_lobes_value",
                "uv_lobes_value",
            ][..],
        ),
        (
            shaders::SURFACE_WGSL,
            &["method_value", "view_light_to_world", "surface_shading"][..],
        ),
    ] {
        for name in names {
            assert!(file.contains(&format!("fn {name}(")), "{name}");
        }
    }
    let solid = shaders::SURFACE_SOLID_WGSL;
    let moment = solid
        .lines()
        .find_map(|l| l.strip_prefix("const SOLID_COSINE_SECOND_MOMENT: f32 = "))
        .expect("SOLID_COSINE_SECOND_MOMENT");
    let moment: f32 = moment.trim_end_matches(';').parse().unwrap();
    let cpu = gabor_lab::noise::surface::solid_cosine_second_moment();
    assert!((moment - cpu).abs() < 1e-7, "{moment} vs {cpu}");
    assert!(solid.contains(&format!(
        "const MAX_SOLID_VISITS: u32 = {}u;",
        gabor_lab::noise::surface::MAX_SOLID_VISITS
    )));
    let cap = shaders::SURFACE_UV_WGSL
        .lines()
        .find_map(|l| l.strip_prefix("const DISTORTION_MAX: f32 = "))
        .expect("DISTORTION_MAX");
    let cap: f32 = cap.trim_end_matches(';').parse().unwrap();
    assert_eq!(cap, gabor_lab::noise::surface::DISTORTION_MAX);
    // Every noise function named in the shader has a CPU twin of the same name.
    for name in [
        "fmix32",
        "cell_seed",
        "cosine_kernel",
        "truncation_window",
        "to_kernel_frame",
        "stretched",
        "oriented",
        "kernel_value",
        "output_value",
        "cell_contribution",
        "plane_noise",
        "kernel_gradient",
        "plane_noise_gradient",
        "cell_sum",
        "impulse_term",
    ] {
        assert!(noise.contains(&format!("fn {name}(")), "{name}");
    }
}

/// A WGSL struct's size and (member, offset) list, as naga lays it out.
fn wgsl_layout(module: &naga::Module, name: &str) -> (u32, Vec<(String, u32)>) {
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no struct {name}"));
    match &ty.inner {
        naga::TypeInner::Struct { members, span } => (
            *span,
            members
                .iter()
                .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                .collect(),
        ),
        other => panic!("{name} is {other:?}"),
    }
}

/// (size, [(field, offset)]) of a Rust struct, its padding fields left out.
macro_rules! rust_layout {
    ($ty:ty, $($field:ident),+) => {
        (
            std::mem::size_of::<$ty>() as u32,
            vec![$((stringify!($field).to_string(), std::mem::offset_of!($ty, $field) as u32)),+],
        )
    };
}

#[test]
fn uniform_structs_have_the_layout_of_their_wgsl_twins() {
    use gabor_lab::gpu::kernel_uniform::KernelShapeUniform;
    use gabor_lab::gpu::plane_pass::{PlaneNoiseUniform, PlaneViewUniform};
    use gabor_lab::gpu::sample_buffers::GridUniform;
    use gabor_lab::gpu::surface_pass::SurfaceUniform;
    use gabor_lab::noise::kernel::FilteredKernel;
    let plane = shaders::validate(&shaders::plane_module()).unwrap();
    let surface = shaders::validate(&shaders::surface_module()).unwrap();
    let tiles = shaders::validate(&shaders::impulse_tiles_generate_module()).unwrap();
    let cases = [
        (
            &tiles,
            "TileWindow",
            rust_layout!(
                gabor_lab::gpu::impulse_tiles::TileUniform,
                origin,
                size,
                capacity,
                seed,
                exp_neg_mean
            ),
        ),
        (
            &plane,
            "KernelShape",
            rust_layout!(
                KernelShapeUniform,
                magnitude,
                pi_a2,
                f0,
                cos_omega0,
                sin_omega0,
                radius,
                aspect,
                filter_width,
                kernel,
                truncation,
                filtering
            ),
        ),
        (
            &plane,
            "FilteredKernel",
            rust_layout!(
                FilteredKernel,
                envelope,
                magnitude,
                frequency_map,
                damping,
                amplitude,
                frequency,
                f0,
                contrast
            ),
        ),
        (
            &plane,
            "PlaneNoise",
            rust_layout!(
                PlaneNoiseUniform,
                shape,
                filtered,
                unfiltered,
                exp_neg_mean,
                seed,
                output
            ),
        ),
        (
            &plane,
            "Lobe",
            rust_layout!(
                gabor_lab::gpu::plane_pass::LobeUniform,
                shape,
                filtered,
                unfiltered,
                keep,
                alias_lobe
            ),
        ),
        (
            &plane,
            "LobeTable",
            rust_layout!(gabor_lab::gpu::plane_pass::LobeTableUniform, count, lobes),
        ),
        (
            &plane,
            "PlaneView",
            rust_layout!(
                PlaneViewUniform,
                base,
                frac,
                step,
                three_sigma,
                colormap,
                split,
                slope,
                light
            ),
        ),
        (
            &surface,
            "SurfaceUniform",
            rust_layout!(
                SurfaceUniform,
                view_proj,
                eye,
                direction,
                direction_guide_diag,
                direction_guide_off,
                shape,
                three_sigma,
                dot_radius,
                reach,
                falloff,
                colormap,
                max_visits,
                show_samples,
                output,
                split,
                orientation,
                method,
                versus,
                versus_split,
                versus_three_sigma,
                uv_scale,
                exp_neg_mean,
                seed,
                solid_reach,
                slope,
                versus_slope,
                light
            ),
        ),
        (
            &surface,
            "SurfaceLobe",
            rust_layout!(
                gabor_lab::gpu::surface_pass::SurfaceLobeUniform,
                shape,
                gain,
                variance_share,
                keep,
                alias_lobe
            ),
        ),
        (
            &surface,
            "SurfaceLobeTable",
            rust_layout!(
                gabor_lab::gpu::surface_pass::SurfaceLobeTableUniform,
                count,
                slab,
                circle,
                exp_neg_mean,
                lobes
            ),
        ),
        (
            &surface,
            "GridInfo",
            rust_layout!(
                GridUniform,
                origin,
                cell_size,
                dims,
                sample_count,
                texture_width
            ),
        ),
    ];
    for (module, name, (size, fields)) in cases {
        let (span, members) = wgsl_layout(module, name);
        assert_eq!(span, size, "{name}: WGSL size {span}, Rust size {size}");
        let members: Vec<_> = members
            .into_iter()
            .filter(|(n, _)| !n.starts_with('_'))
            .collect();
        assert_eq!(members, fields, "{name}");
    }
}
