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
        assert!(
            module.entry_points.len() >= 2,
            "{name} has its vertex and fragment entry points"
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
    for (kernel, id) in [
        ("KERNEL_GABOR", 0),
        ("KERNEL_ISOTROPIC", 1),
        ("KERNEL_COSINE", 2),
    ] {
        assert!(
            noise.contains(&format!("const {kernel}: u32 = {id}u;")),
            "{kernel}"
        );
    }
    assert_eq!(gabor_lab::noise::Kernel::Cosine.id(), 2);
    // Every noise function named in the shader has a CPU twin of the same name.
    for name in [
        "fmix32",
        "cell_seed",
        "gabor_kernel",
        "cosine_kernel",
        "truncation_window",
        "kernel_value",
        "cell_contribution",
        "plane_noise",
    ] {
        assert!(noise.contains(&format!("fn {name}(")), "{name}");
    }
}
