//! glTF and GLB bytes must load or give an error, never panic. External
//! URIs cannot be read (the fuzzer mutates the file, not a directory), so
//! every external buffer or image is refused; data URIs and the GLB binary
//! chunk are parsed as they come.
#![no_main]

use libfuzzer_sys::fuzz_target;
use umbra::scene::gltf::{parse, LoadOptions};

fuzz_target!(|data: &[u8]| {
    let no_files = |uri: &str| Err(format!("the fuzzer has no file `{uri}`"));
    let _ = parse("fuzz.gltf", data, &LoadOptions::default(), &no_files);
});
