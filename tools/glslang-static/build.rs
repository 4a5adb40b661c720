//! Debian's libshaderc_combined.a leaves glslang's and SPIRV-Tools' symbols
//! undefined. This crate, a dependency of umbra's build.rs and of its
//! library (both through `src/vk/glsl.rs`, which names it), links those
//! archives whole (`+whole-archive`), so their order on
//! the linker's command line does not matter and no linker flags need to be
//! set in a cargo config (which `--target` or `RUSTFLAGS` would override).
//! The folder is the multiarch one, or `SHADERC_LIB_DIR` when set.

fn main() {
    println!("cargo:rerun-if-env-changed=SHADERC_LIB_DIR");
    let dir = std::env::var("SHADERC_LIB_DIR").unwrap_or_else(|_| {
        let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_else(|_| "x86_64".into());
        let multiarch = match arch.as_str() {
            "x86" => "i386-linux-gnu".to_string(),
            "arm" => "arm-linux-gnueabihf".to_string(),
            other => format!("{other}-linux-gnu"),
        };
        format!("/usr/lib/{multiarch}")
    });
    println!("cargo:rustc-link-search=native={dir}");
    let libs = [
        "glslang",
        "MachineIndependent",
        "GenericCodeGen",
        "OSDependent",
        "OGLCompiler",
        "SPIRV",
        "SPIRV-Tools-opt",
        "SPIRV-Tools",
    ];
    for lib in libs {
        println!("cargo:rustc-link-lib=static:+whole-archive,-bundle={lib}");
    }
    println!("cargo:rustc-link-lib=dylib=stdc++");
}
