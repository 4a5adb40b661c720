//! The pipeline cache on disk: one `VkPipelineCache` per context, loaded
//! at start from the user's cache directory and written back when the
//! context drops (or at [`Context::save_pipeline_cache`]); every pipeline
//! is created through it.
//!
//! Where: `$UMBRA_PIPELINE_CACHE` (a directory; `off` keeps the cache in
//! memory only), else `$XDG_CACHE_HOME/umbra`, else `~/.cache/umbra`
//! ([`ContextOptions::from_env`]; the default options, which the tests use,
//! keep it in memory). One file per device and driver, named by the
//! device's UUID and driver version.
//!
//! Trust: the driver is handed only a file that passes [`check`]: umbra's
//! envelope (magic, payload length, FNV-1a checksum of the payload) catches
//! a truncated or corrupt file, and the Vulkan header inside
//! (`VkPipelineCacheHeaderVersionOne`: header size and version, vendor ID,
//! device ID, `pipelineCacheUUID`) one written by another device or
//! driver. A file that fails is ignored with a warning on stderr and
//! replaced at the next save. Saving writes a temporary file beside the
//! cache and renames it over, so a reader never sees half a file; it is
//! skipped when the driver's data did not change.
//!
//! Oracles: the unit tests below (no GPU: every refusal, and the file
//! round trip), `tests/pipeline_cache.rs` (a round trip through lavapipe
//! with validation on) and `tests/cli.rs` (a corrupt file is ignored with a
//! warning and rewritten).

use super::Error;
use ash::vk;
use std::path::{Path, PathBuf};

/// The first bytes of umbra's envelope.
const MAGIC: &[u8; 8] = b"umbra-pc";
/// Magic, payload length, checksum.
const ENVELOPE: usize = 24;
/// `VkPipelineCacheHeaderVersionOne`: five fields, 32 bytes, little-endian.
const VK_HEADER: usize = 32;

/// What identifies the device and driver a cache belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DeviceKey {
    pub vendor_id: u32,
    pub device_id: u32,
    pub driver_version: u32,
    /// `VkPhysicalDeviceProperties::pipelineCacheUUID`.
    pub pipeline_cache_uuid: [u8; 16],
    /// `VkPhysicalDeviceIDProperties::deviceUUID`.
    pub device_uuid: [u8; 16],
}

impl DeviceKey {
    pub fn of(instance: &ash::Instance, physical: vk::PhysicalDevice) -> DeviceKey {
        let mut id = vk::PhysicalDeviceIDProperties::default();
        let mut props = vk::PhysicalDeviceProperties2::default().push_next(&mut id);
        unsafe { instance.get_physical_device_properties2(physical, &mut props) };
        let p = props.properties;
        DeviceKey {
            vendor_id: p.vendor_id,
            device_id: p.device_id,
            driver_version: p.driver_version,
            pipeline_cache_uuid: p.pipeline_cache_uuid,
            device_uuid: id.device_uuid,
        }
    }

    /// The cache file's name in its directory.
    pub fn file_name(&self) -> String {
        let uuid: String = self.device_uuid.iter().map(|b| format!("{b:02x}")).collect();
        format!("pipelines-{uuid}-{:08x}.bin", self.driver_version)
    }
}

/// Why a cache file is not handed to the driver.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Refusal {
    #[error("not an umbra pipeline cache (no `umbra-pc` header)")]
    NotOurs,
    #[error("truncated or padded: {found} bytes of data where the header says {expected}")]
    Length { expected: u64, found: u64 },
    #[error("corrupt: the checksum does not match its data")]
    Checksum,
    #[error("the driver's header is malformed: {0}")]
    Header(&'static str),
    #[error("written for another {what} ({found}, this one is {expected})")]
    Foreign { what: &'static str, found: String, expected: String },
}

/// FNV-1a, 64-bit: the envelope's checksum.
pub(crate) fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"))
}

fn u64_at(bytes: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"))
}

/// The file that holds `payload` (what `vkGetPipelineCacheData` returned).
pub fn envelope(payload: &[u8]) -> Vec<u8> {
    let mut file = Vec::with_capacity(ENVELOPE + payload.len());
    file.extend_from_slice(MAGIC);
    file.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    file.extend_from_slice(&checksum(payload).to_le_bytes());
    file.extend_from_slice(payload);
    file
}

/// The driver data inside `file`, if it is whole and was written for the
/// device `key` names.
pub fn check<'f>(file: &'f [u8], key: &DeviceKey) -> Result<&'f [u8], Refusal> {
    if file.len() < ENVELOPE || &file[..8] != MAGIC {
        return Err(Refusal::NotOurs);
    }
    let payload = &file[ENVELOPE..];
    let expected = u64_at(file, 8);
    if expected != payload.len() as u64 {
        return Err(Refusal::Length { expected, found: payload.len() as u64 });
    }
    if checksum(payload) != u64_at(file, 16) {
        return Err(Refusal::Checksum);
    }
    if payload.len() < VK_HEADER {
        return Err(Refusal::Header("shorter than VkPipelineCacheHeaderVersionOne"));
    }
    let header_size = u32_at(payload, 0) as usize;
    if header_size < VK_HEADER || header_size > payload.len() {
        return Err(Refusal::Header("its header size is out of range"));
    }
    if u32_at(payload, 4) != vk::PipelineCacheHeaderVersion::ONE.as_raw() as u32 {
        return Err(Refusal::Header("not header version one"));
    }
    let hex = |v: u32| format!("{v:#06x}");
    for (what, found, expected) in
        [("vendor", u32_at(payload, 8), key.vendor_id), ("device", u32_at(payload, 12), key.device_id)]
    {
        if found != expected {
            return Err(Refusal::Foreign { what, found: hex(found), expected: hex(expected) });
        }
    }
    let uuid = &payload[16..32];
    if uuid != key.pipeline_cache_uuid {
        let show = |u: &[u8]| u.iter().map(|b| format!("{b:02x}")).collect::<String>();
        return Err(Refusal::Foreign {
            what: "driver build (pipelineCacheUUID)",
            found: show(uuid),
            expected: show(&key.pipeline_cache_uuid),
        });
    }
    Ok(payload)
}

/// The driver data to start from, read from `path`: empty when there is no
/// file (a cold start, silently) or when it is refused (with the warning to
/// print).
pub fn load(path: &Path, key: &DeviceKey) -> (Vec<u8>, Option<String>) {
    let warn = |why: String| Some(format!("warning: pipeline cache {}: {why}; ignoring it", path.display()));
    match std::fs::read(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => (Vec::new(), None),
        Err(e) => (Vec::new(), warn(format!("cannot read it ({e})"))),
        Ok(file) => match check(&file, key) {
            Ok(payload) => (payload.to_vec(), None),
            Err(refusal) => (Vec::new(), warn(refusal.to_string())),
        },
    }
}

/// Write `payload` to `path` atomically: a temporary file in the same
/// directory, flushed, then renamed over `path`.
pub fn store(path: &Path, payload: &[u8]) -> Result<(), Error> {
    let fail = |e: std::io::Error| Error::PipelineCache { path: path.display().to_string(), message: e.to_string() };
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(fail)?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temporary = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let written = (|| {
        use std::io::Write;
        let mut f = std::fs::File::create(&temporary)?;
        f.write_all(&envelope(payload))?;
        f.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    written.map_err(fail)
}

/// Where the cache lives when the environment does not say otherwise:
/// `$XDG_CACHE_HOME/umbra`, else `~/.cache/umbra` (None without a home).
pub fn user_dir() -> Option<PathBuf> {
    let nonempty = |v: &str| std::env::var_os(v).filter(|s| !s.is_empty()).map(PathBuf::from);
    nonempty("XDG_CACHE_HOME").or_else(|| nonempty("HOME").map(|h| h.join(".cache"))).map(|d| d.join("umbra"))
}

/// The directory `UMBRA_PIPELINE_CACHE` asks for: `off` is none, unset
/// (or empty) is [`user_dir`].
pub fn dir_from_env() -> Option<PathBuf> {
    match std::env::var_os("UMBRA_PIPELINE_CACHE") {
        Some(v) if v == "off" => None,
        Some(v) if !v.is_empty() => Some(PathBuf::from(v)),
        _ => user_dir(),
    }
}

/// The context's cache: the Vulkan object and the file it is kept in.
pub(crate) struct PipelineCache {
    pub(crate) raw: vk::PipelineCache,
    /// None: in memory only.
    pub(crate) path: Option<PathBuf>,
    /// Bytes of driver data handed to the driver at start.
    pub(crate) loaded: usize,
    /// Checksum of the data last read or written, to skip a save that
    /// would write the same bytes.
    pub(crate) last: std::sync::Mutex<u64>,
}

impl PipelineCache {
    /// Create the cache object, from the file in `dir` when there is a
    /// good one. A refused file is warned about on stderr; a driver that
    /// rejects data that passed the checks gets an empty cache instead.
    pub(crate) fn new(device: &ash::Device, key: &DeviceKey, dir: Option<&Path>) -> Result<PipelineCache, Error> {
        let path = dir.map(|d| d.join(key.file_name()));
        let (data, warning) = match &path {
            Some(p) => load(p, key),
            None => (Vec::new(), None),
        };
        if let Some(w) = warning {
            eprintln!("{w}");
        }
        let create = |data: &[u8]| {
            let info = vk::PipelineCacheCreateInfo::default().initial_data(data);
            unsafe { device.create_pipeline_cache(&info, None) }
        };
        let (raw, loaded) = match create(&data) {
            Ok(raw) => (raw, data.len()),
            Err(e) if !data.is_empty() => {
                let shown = path.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
                eprintln!("warning: pipeline cache {shown}: the driver refused it ({e}); ignoring it");
                (create(&[]).map_err(Error::vk("vkCreatePipelineCache"))?, 0)
            }
            Err(e) => return Err(Error::vk("vkCreatePipelineCache")(e)),
        };
        Ok(PipelineCache { raw, path, loaded, last: std::sync::Mutex::new(checksum(&data)) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KEY: DeviceKey = DeviceKey {
        vendor_id: 0x10005,
        device_id: 0,
        driver_version: 0x0580_0006,
        pipeline_cache_uuid: [7; 16],
        device_uuid: [9; 16],
    };

    /// What a driver with `KEY` might return: its header, then data.
    fn driver_data(vendor: u32, device: u32, uuid: [u8; 16]) -> Vec<u8> {
        let mut d = Vec::new();
        for v in [VK_HEADER as u32, 1, vendor, device] {
            d.extend_from_slice(&v.to_le_bytes());
        }
        d.extend_from_slice(&uuid);
        d.extend_from_slice(b"compiled pipelines");
        d
    }

    fn good() -> Vec<u8> {
        driver_data(KEY.vendor_id, KEY.device_id, KEY.pipeline_cache_uuid)
    }

    #[test]
    fn a_whole_file_for_this_device_is_accepted() {
        let file = envelope(&good());
        assert_eq!(check(&file, &KEY), Ok(&good()[..]));
    }

    #[test]
    fn a_truncated_or_padded_file_is_refused() {
        let file = envelope(&good());
        for cut in [0, 7, ENVELOPE - 1, ENVELOPE + 10, file.len() - 1] {
            assert!(check(&file[..cut], &KEY).is_err(), "cut at {cut}");
        }
        assert!(matches!(check(&file[..file.len() - 1], &KEY), Err(Refusal::Length { .. })));
        let mut padded = file.clone();
        padded.push(0);
        assert!(matches!(check(&padded, &KEY), Err(Refusal::Length { .. })));
    }

    #[test]
    fn a_corrupt_byte_anywhere_is_refused() {
        let file = envelope(&good());
        for at in 0..file.len() {
            let mut bad = file.clone();
            bad[at] ^= 0x40;
            assert!(check(&bad, &KEY).is_err(), "byte {at} flipped was accepted");
        }
        let mut bad = file.clone();
        bad[ENVELOPE + 40] ^= 1;
        assert_eq!(check(&bad, &KEY), Err(Refusal::Checksum));
    }

    #[test]
    fn a_file_of_another_device_or_driver_is_refused_by_name() {
        let cases = [
            (driver_data(0x8086, KEY.device_id, KEY.pipeline_cache_uuid), "vendor"),
            (driver_data(KEY.vendor_id, 0x1234, KEY.pipeline_cache_uuid), "device"),
            (driver_data(KEY.vendor_id, KEY.device_id, [8; 16]), "pipelineCacheUUID"),
        ];
        for (data, what) in cases {
            let err = check(&envelope(&data), &KEY).unwrap_err();
            assert!(matches!(err, Refusal::Foreign { .. }), "{err}");
            assert!(err.to_string().contains(what), "{err}");
        }
    }

    #[test]
    fn a_malformed_driver_header_is_refused() {
        let mut short_header = good();
        short_header[0] = 16;
        let mut long_header = good();
        long_header[..4].copy_from_slice(&1000u32.to_le_bytes());
        let mut version_two = good();
        version_two[4] = 2;
        for data in [good()[..20].to_vec(), short_header, long_header, version_two] {
            assert!(matches!(check(&envelope(&data), &KEY), Err(Refusal::Header(_))));
        }
        assert_eq!(check(b"\x20\0\0\0 raw driver data, no envelope", &KEY), Err(Refusal::NotOurs));
    }

    #[test]
    fn load_reads_what_store_wrote_and_warns_about_a_bad_file() {
        let dir = std::env::temp_dir().join(format!("umbra-pipeline-cache-test-{}", std::process::id()));
        let path = dir.join(KEY.file_name());
        assert_eq!(load(&path, &KEY), (Vec::new(), None), "no file is a cold start, silently");
        store(&path, &good()).unwrap();
        assert_eq!(load(&path, &KEY), (good(), None));
        let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(leftovers.len(), 1, "the temporary file is gone: {leftovers:?}");
        let mut file = std::fs::read(&path).unwrap();
        file.truncate(file.len() - 3);
        std::fs::write(&path, &file).unwrap();
        let (data, warning) = load(&path, &KEY);
        let warning = warning.expect("a warning");
        assert!(data.is_empty());
        assert!(warning.contains(&path.display().to_string()) && warning.contains("truncated"), "{warning}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
