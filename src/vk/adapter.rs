//! Physical devices (wgpu-hal's adapter): what each offers (`DeviceInfo`),
//! the features umbra cannot run without, and the choice of one: a
//! discrete, integrated, virtual, then CPU device, or the one `--device`
//! names, with a queue family for graphics, compute, timestamps and (for a
//! window) presentation; a refusal says what each candidate lacked.
//! Oracle: every GPU test runs on the device chosen here (lavapipe), and
//! tests/cli.rs's `umbra info`.

use super::Error;
use ash::vk;

/// What a physical device is and offers.
#[derive(Debug, Clone)]
pub struct DeviceInfo {
    pub name: String,
    pub kind: vk::PhysicalDeviceType,
    pub api_version: u32,
    pub timestamp_period_ns: f32,
    /// The most bytes one storage-buffer descriptor may reach
    /// (`maxStorageBufferRange`: 128 MiB on lavapipe).
    pub max_storage_buffer_range: u32,
    /// The most bytes one uniform-buffer descriptor may reach
    /// (`maxUniformBufferRange`).
    pub max_uniform_buffer_range: u32,
    /// The sample counts a frame's attachments may have: those every
    /// colour, depth and stencil attachment supports and the deferred
    /// lighting samples per sample (1 and 4 on lavapipe), ascending. The one list MSAA settings are checked against.
    pub msaa_counts: Vec<u32>,
    /// `samplerAnisotropy`'s largest ratio (`maxSamplerAnisotropy`: 16 on
    /// lavapipe); None without the feature.
    pub max_anisotropy: Option<f32>,
    /// `sampleRateShading`: the deferred path's MSAA lights each sample.
    pub sample_rate_shading: bool,
}

/// The features umbra cannot run without: three of Vulkan 1.3, and user
/// clip distances (at least MAX_CLIP_PLANES of them), which every geometry
/// pass writes.
struct RequiredFeatures {
    dynamic_rendering: bool,
    synchronization2: bool,
    timeline_semaphore: bool,
    clip_distances: bool,
}

/// User clip planes a scene may have (shaders/common/draw.glsl).
pub const MAX_CLIP_PLANES: u32 = 8;

impl RequiredFeatures {
    fn query(instance: &ash::Instance, pd: vk::PhysicalDevice) -> Self {
        let mut f12 = vk::PhysicalDeviceVulkan12Features::default();
        let mut f13 = vk::PhysicalDeviceVulkan13Features::default();
        {
            let mut f2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut f12).push_next(&mut f13);
            unsafe { instance.get_physical_device_features2(pd, &mut f2) };
        }
        let core = unsafe { instance.get_physical_device_features(pd) };
        let limits = unsafe { instance.get_physical_device_properties(pd) }.limits;
        RequiredFeatures {
            dynamic_rendering: f13.dynamic_rendering == vk::TRUE,
            synchronization2: f13.synchronization2 == vk::TRUE,
            timeline_semaphore: f12.timeline_semaphore == vk::TRUE,
            clip_distances: core.shader_clip_distance == vk::TRUE && limits.max_clip_distances >= MAX_CLIP_PLANES,
        }
    }

    fn missing(&self) -> Vec<&'static str> {
        let mut m = Vec::new();
        if !self.dynamic_rendering {
            m.push("dynamicRendering");
        }
        if !self.synchronization2 {
            m.push("synchronization2");
        }
        if !self.timeline_semaphore {
            m.push("timelineSemaphore");
        }
        if !self.clip_distances {
            m.push("shaderClipDistance (with maxClipDistances >= 8)");
        }
        m
    }
}

fn type_rank(kind: vk::PhysicalDeviceType) -> u32 {
    match kind {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

pub(super) fn version_string(v: u32) -> String {
    format!("{}.{}.{}", vk::api_version_major(v), vk::api_version_minor(v), vk::api_version_patch(v))
}

pub(super) fn enumerate(instance: &ash::Instance) -> Result<Vec<(vk::PhysicalDevice, DeviceInfo)>, Error> {
    let devices = unsafe { instance.enumerate_physical_devices() }.map_err(Error::vk("vkEnumeratePhysicalDevices"))?;
    Ok(devices
        .into_iter()
        .map(|pd| {
            let p = unsafe { instance.get_physical_device_properties(pd) };
            let name = p.device_name_as_c_str().map(|c| c.to_string_lossy().into_owned()).unwrap_or_default();
            let l = &p.limits;
            // Drawn into, and (the deferred path's G-buffer, colour, integer
            // and depth) sampled per sample by the lighting pass.
            let counts = l.framebuffer_color_sample_counts
                & l.framebuffer_depth_sample_counts
                & l.framebuffer_stencil_sample_counts
                & l.sampled_image_color_sample_counts
                & l.sampled_image_integer_sample_counts
                & l.sampled_image_depth_sample_counts;
            let msaa_counts = (0..7).map(|k| 1u32 << k).filter(|&n| counts.contains(vk::SampleCountFlags::from_raw(n)));
            let features = unsafe { instance.get_physical_device_features(pd) };
            let anisotropic = features.sampler_anisotropy == vk::TRUE;
            let info = DeviceInfo {
                name,
                kind: p.device_type,
                api_version: p.api_version,
                timestamp_period_ns: p.limits.timestamp_period,
                max_storage_buffer_range: p.limits.max_storage_buffer_range,
                max_uniform_buffer_range: p.limits.max_uniform_buffer_range,
                msaa_counts: msaa_counts.collect(),
                max_anisotropy: anisotropic.then_some(l.max_sampler_anisotropy),
                sample_rate_shading: features.sample_rate_shading == vk::TRUE,
            };
            (pd, info)
        })
        .collect())
}

/// The queue family with graphics, compute, timestamps and (for a window)
/// presentation to `surface`.
fn queue_family(
    instance: &ash::Instance,
    pd: vk::PhysicalDevice,
    surface: Option<&(ash::khr::surface::Instance, vk::SurfaceKHR)>,
) -> Option<u32> {
    let families = unsafe { instance.get_physical_device_queue_family_properties(pd) };
    (0..families.len() as u32).find(|&i| {
        let f = &families[i as usize];
        let presents = surface.is_none_or(|(loader, s)| unsafe {
            loader.get_physical_device_surface_support(pd, i, *s).unwrap_or(false)
        });
        f.queue_flags.contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE)
            && f.timestamp_valid_bits > 0
            && presents
    })
}

fn has_swapchain(instance: &ash::Instance, pd: vk::PhysicalDevice) -> bool {
    let exts = unsafe { instance.enumerate_device_extension_properties(pd) }.unwrap_or_default();
    exts.iter().any(|e| e.extension_name_as_c_str() == Ok(ash::khr::swapchain::NAME))
}

pub(super) fn choose_device(
    instance: &ash::Instance,
    wanted: Option<&str>,
    surface: Option<&(ash::khr::surface::Instance, vk::SurfaceKHR)>,
) -> Result<(vk::PhysicalDevice, DeviceInfo, u32), Error> {
    let devices = enumerate(instance)?;
    if devices.is_empty() {
        return Err(Error::NoDriver("the Vulkan loader found no device".into()));
    }
    let mut candidates: Vec<_> = match wanted {
        Some(w) => {
            let lower = w.to_lowercase();
            let found: Vec<_> =
                devices.iter().filter(|(_, i)| i.name.to_lowercase().contains(&lower)).cloned().collect();
            if found.is_empty() {
                let names: Vec<_> = devices.iter().map(|(_, i)| i.name.clone()).collect();
                return Err(Error::Unsupported(format!(
                    "no Vulkan device matches --device {w:?}; devices: {}",
                    names.join(", ")
                )));
            }
            found
        }
        None => devices,
    };
    candidates.sort_by_key(|(_, i)| type_rank(i.kind));
    let mut reasons = Vec::new();
    for (pd, info) in candidates {
        if info.api_version < vk::API_VERSION_1_3 {
            reasons.push(format!("{}: Vulkan {} (needs 1.3)", info.name, version_string(info.api_version)));
            continue;
        }
        let missing = RequiredFeatures::query(instance, pd).missing();
        if !missing.is_empty() {
            reasons.push(format!("{}: lacks {}", info.name, missing.join(", ")));
            continue;
        }
        if surface.is_some() && !has_swapchain(instance, pd) {
            reasons.push(format!("{}: lacks VK_KHR_swapchain", info.name));
            continue;
        }
        let Some(family) = queue_family(instance, pd, surface) else {
            let what = if surface.is_some() {
                "graphics, compute, timestamps and presentation"
            } else {
                "graphics, compute and timestamps"
            };
            reasons.push(format!("{}: no queue family with {what}", info.name));
            continue;
        };
        return Ok((pd, info, family));
    }
    Err(Error::Unsupported(format!("no usable Vulkan device: {}", reasons.join("; "))))
}
