//! Environment images: the bad files of tests/corpus/environments/ (made
//! by `corpus()` here; `cargo test --test environments -- --ignored`
//! writes them again, and studio.hdr) are each refused with an
//! error naming the file, by the library and by the command line, which
//! writes nothing; good ones load with their texels where they belong;
//! and the shipped assets/environments/studio.hdr is exactly what its
//! procedural generator (`studio`, below) makes, with its dynamic range.

use glam::DVec3;
use std::f64::consts::PI;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use umbra::scene::environment::{equirect_uv, EquirectImage, Radiance};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn corpus_dir() -> PathBuf {
    root().join("tests/corpus/environments")
}

/// Radiance HDR bytes of `width` × `height` texels from `f(x, y)`.
fn hdr(width: usize, height: usize, f: impl Fn(usize, usize) -> [f32; 3]) -> Vec<u8> {
    let texels: Vec<image::Rgb<f32>> = (0..width * height).map(|i| image::Rgb(f(i % width, i / width))).collect();
    let mut bytes = Vec::new();
    image::codecs::hdr::HdrEncoder::new(&mut bytes).encode(&texels, width, height).unwrap();
    bytes
}

/// OpenEXR bytes (f32 RGB) of `width` × `height` texels from `f(x, y)`.
fn exr(width: usize, height: usize, f: impl Fn(usize, usize) -> [f32; 3] + Sync) -> Vec<u8> {
    use exr::prelude::*;
    let channels = SpecificChannels::rgb(|Vec2(x, y)| {
        let [r, g, b] = f(x, y);
        (r, g, b)
    });
    let mut bytes = Cursor::new(Vec::new());
    Image::from_channels((width, height), channels).write().to_buffered(&mut bytes).unwrap();
    bytes.into_inner()
}

/// A header that promises `width` × `height` texels, with little after it.
fn hdr_header(width: u64, height: u64) -> Vec<u8> {
    format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n").into_bytes()
}

/// A smooth test pattern, the top row the brightest.
fn pattern(x: usize, y: usize) -> [f32; 3] {
    [1.0 + x as f32, 0.5 + 0.25 * y as f32, 8.0 / (1.0 + y as f32)]
}

/// The EXR pattern with one texel, (5, 2), replaced by `bad`.
fn one_bad(bad: f32) -> Vec<u8> {
    exr(8, 4, move |x, y| if (x, y) == (5, 2) { [0.5, bad, 0.5] } else { pattern(x, y) })
}

/// Overwrite the box2i attribute `name` of EXR `bytes` with (0, 0)..(max).
fn patch_box(bytes: &mut [u8], name: &str, max: [i32; 2]) {
    let key = format!("{name}\0box2i\0");
    let at = bytes.windows(key.len()).position(|w| w == key.as_bytes()).unwrap() + key.len() + 4;
    let values: Vec<u8> = [0, 0, max[0], max[1]].iter().flat_map(|v: &i32| v.to_le_bytes()).collect();
    bytes[at..at + 16].copy_from_slice(&values);
}

/// The bad files: name, bytes, and what the refusal must say.
fn corpus() -> Vec<(&'static str, Vec<u8>, &'static str)> {
    let good_hdr = hdr(16, 8, pattern);
    let good_exr = exr(8, 4, pattern);
    let mut absurd_exr = good_exr.clone();
    patch_box(&mut absurd_exr, "dataWindow", [999_999, 999_999]);
    patch_box(&mut absurd_exr, "displayWindow", [999_999, 999_999]);
    let mut absurd_hdr = hdr_header(2_000_000, 1_000_000);
    absurd_hdr.extend_from_slice(&[2, 2, 0, 16]);
    let mut zero = hdr_header(16, 0);
    zero.extend_from_slice(&[0; 16]);
    vec![
        ("empty.hdr", Vec::new(), "the file is empty"),
        ("truncated.hdr", good_hdr[..good_hdr.len() * 2 / 3].to_vec(), "cannot decode the Radiance HDR image"),
        ("header-only.hdr", hdr_header(16, 8), "cannot decode the Radiance HDR image"),
        ("not-hdr.hdr", b"P3\n2 2\n255\n0 0 0 255 255 255 0 0 0 255 255 255\n".to_vec(), "neither a Radiance HDR"),
        ("absurd-size.hdr", absurd_hdr, "the header says 2000000x1000000 texels, past the limit"),
        ("zero-size.hdr", zero, "the image is 16x0"),
        ("truncated.exr", good_exr[..good_exr.len() / 2].to_vec(), "cannot decode the OpenEXR image"),
        ("absurd-size.exr", absurd_exr, "the header says 1000000x1000000 texels, past the limit"),
        ("nan.exr", one_bad(f32::NAN), "texel (5, 2)"),
        ("infinite.exr", one_bad(f32::INFINITY), "texel (5, 2) (column, row from the top) is [0.5, inf, 0.5]"),
        ("negative.exr", one_bad(-1.0), "texel (5, 2) (column, row from the top) is [0.5, -1.0, 0.5]"),
    ]
}

/// The good files beside them.
fn good() -> Vec<(&'static str, Vec<u8>)> {
    vec![("pattern.hdr", hdr(16, 8, pattern)), ("pattern.exr", exr(8, 4, pattern))]
}

/// A procedural photo studio, the shipped environment: a dim grey room
/// (floor, walls, ceiling), a large warm key soft box behind the camera
/// on the right, a cool fill on the left, a narrow rim strip behind the
/// subject and a round overhead panel, every edge softened over 2°.
fn studio_radiance(d: DVec3) -> DVec3 {
    let smooth = |e0: f64, e1: f64, x: f64| {
        let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    };
    let elevation = d.y.clamp(-1.0, 1.0).asin().to_degrees();
    // From +z (behind a camera that looks along −z) toward +x.
    let azimuth = d.x.atan2(d.z).to_degrees();
    let floor = DVec3::new(0.045, 0.042, 0.040) * (1.0 + 0.5 * smooth(-90.0, 0.0, elevation));
    let wall = DVec3::new(0.16, 0.15, 0.14) * (1.0 - 0.6 * smooth(10.0, 80.0, elevation));
    let mut l = floor.lerp(wall, smooth(-3.0, 3.0, elevation));
    // A soft box: centre azimuth, half width, elevations, radiance.
    let panel = |centre: f64, half: f64, low: f64, high: f64| {
        let off = ((azimuth - centre + 540.0) % 360.0 - 180.0).abs();
        (1.0 - smooth(half - 1.0, half + 1.0, off))
            * smooth(low - 1.0, low + 1.0, elevation)
            * (1.0 - smooth(high - 1.0, high + 1.0, elevation))
    };
    l += DVec3::new(42.0, 38.0, 33.0) * panel(45.0, 15.0, 15.0, 45.0);
    l += DVec3::new(7.0, 8.0, 9.5) * panel(-70.0, 20.0, 5.0, 30.0);
    l += DVec3::splat(25.0) * panel(180.0, 4.0, 35.0, 70.0);
    l += DVec3::splat(12.0) * (1.0 - smooth(11.0, 13.0, 90.0 - elevation));
    l
}

/// studio.hdr's bytes: 512 × 256, each texel the mean of 4 × 4 samples.
fn studio() -> Vec<u8> {
    let image = EquirectImage::from_fn("studio", (512, 256), 4, studio_radiance);
    hdr(512, 256, |x, y| image.texels[y * 512 + x])
}

fn refused(path: &Path) -> String {
    let shown = path.display().to_string();
    match std::panic::catch_unwind(|| EquirectImage::load(path)) {
        Ok(Err(e)) => e.to_string(),
        Ok(Ok(_)) => panic!("{shown} loaded"),
        Err(_) => panic!("{shown} panicked"),
    }
}

#[test]
fn every_bad_environment_is_refused_by_name_without_a_panic() {
    let mut cases: Vec<(PathBuf, &str)> =
        corpus().into_iter().map(|(name, _, expect)| (corpus_dir().join(name), expect)).collect();
    cases.push((corpus_dir().join("missing.hdr"), "cannot read the environment image"));
    for (path, expect) in &cases {
        let err = refused(path);
        let shown = path.display().to_string();
        println!("{err}");
        assert!(err.starts_with(&shown), "the error does not name the file: {err}");
        assert!(err.contains(expect), "{shown}: expected `{expect}` in:\n{err}");
    }
    // As scene files and --env give them: relative to a base folder.
    let err = Radiance::parse("nan.exr", &corpus_dir()).unwrap_err().to_string();
    assert!(err.starts_with(&corpus_dir().join("nan.exr").display().to_string()), "{err}");
    for spec in ["uniform:1,1", "uniform:1,nan,1", "uniform:-1,0,0", "studio.png", "skies"] {
        let err = Radiance::parse(spec, &corpus_dir()).unwrap_err().to_string();
        assert!(err.starts_with(&format!("environment `{spec}`")), "{err}");
    }
}

#[test]
fn the_committed_corpus_is_what_its_generator_makes() {
    for (name, bytes) in corpus().into_iter().map(|(n, b, _)| (n, b)).chain(good()) {
        let on_disk = std::fs::read(corpus_dir().join(name)).unwrap_or_default();
        assert!(
            on_disk == bytes,
            "{name} differs from its generator: `cargo test --test environments -- --ignored` writes it again"
        );
    }
}

#[test]
fn good_images_load_with_their_top_row_first() {
    let hdr = EquirectImage::load(&corpus_dir().join("pattern.hdr")).unwrap();
    let exr = EquirectImage::load(&corpus_dir().join("pattern.exr")).unwrap();
    assert_eq!((hdr.width, hdr.height, exr.width, exr.height), (16, 8, 8, 4));
    for image in [&hdr, &exr] {
        for y in 0..image.height {
            for x in 0..image.width {
                let want = glam::Vec3::from_array(pattern(x as usize, y as usize)).as_dvec3();
                // RGBE keeps 8 bits of mantissa under the largest channel's exponent.
                let error = (image.texel(x, y) - want).abs().max_element() / want.max_element();
                assert!(error < 1.0 / 128.0, "{} ({x}, {y}): {} vs {want}", image.name, image.texel(x, y));
            }
        }
    }
}

#[test]
fn the_command_line_refuses_a_bad_environment_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("umbra-environments-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["truncated.hdr", "nan.exr", "missing.hdr"] {
        let path = corpus_dir().join(name);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_umbra"))
            .args(["render", "--env", path.to_str().unwrap(), "--out", "x.png"])
            .current_dir(&dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(path.to_str().unwrap()) && !err.contains("panicked"), "{err}");
        assert!(!dir.join("x.png").exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_shipped_studio_is_its_generator_s_and_spans_a_thousand_to_one() {
    let path = root().join("assets/environments/studio.hdr");
    let on_disk = std::fs::read(&path).unwrap_or_default();
    assert!(
        on_disk == studio(),
        "studio.hdr differs from its generator: `cargo test --test environments -- --ignored` writes it again"
    );
    let image = EquirectImage::load(&path).unwrap();
    let luminance = |t: &[f32; 3]| 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2];
    let (lo, hi) = image.texels.iter().map(luminance).fold((f32::MAX, 0f32), |(a, b), l| (a.min(l), b.max(l)));
    // The white Lambert sphere's brightest and dimmest: irradiance/π.
    let reflect = |n: DVec3| {
        let (nt, np) = (128, 256);
        let mut sum = DVec3::ZERO;
        for i in 0..nt {
            let theta = (i as f64 + 0.5) / nt as f64 * PI;
            for j in 0..np {
                let phi = (j as f64 + 0.5) / np as f64 * 2.0 * PI;
                let d = DVec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
                sum += image.sample(equirect_uv(d)) * d.dot(n).max(0.0) * theta.sin();
            }
        }
        sum * (PI / nt as f64) * (2.0 * PI / np as f64) / PI
    };
    let (key, floor) = (reflect(DVec3::new(0.5, 0.3, 0.5).normalize()), reflect(DVec3::NEG_Y));
    println!(
        "studio.hdr: {}x{}, luminance {lo:.3} to {hi:.1} ({:.0}:1); white Lambert facing the key {key:.3}, facing down {floor:.3}",
        image.width,
        image.height,
        hi / lo
    );
    assert!((500.0..5000.0).contains(&(hi / lo)), "dynamic range {}", hi / lo);
    assert!(key.min_element() > 0.5 && key.max_element() < 5.0 && floor.max_element() < 0.2);
}

/// Writes the corpus and studio.hdr again: `cargo test --test
/// environments -- --ignored`.
#[test]
#[ignore]
fn write_the_environment_files() {
    for (name, bytes) in corpus().into_iter().map(|(n, b, _)| (n, b)).chain(good()) {
        std::fs::write(corpus_dir().join(name), bytes).unwrap();
    }
    std::fs::write(root().join("assets/environments/studio.hdr"), studio()).unwrap();
}
