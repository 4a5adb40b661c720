//! The Vulkan context: instance, validation layer and debug messenger, the
//! physical device `adapter.rs` chooses, the logical device with its one graphics+compute
//! queue, the memory allocator and the timeline semaphore every submission
//! signals. Shared by `Arc`; every RAII object holds one, so the device is
//! destroyed only after the last object, and the validation layer's report
//! of objects left alive comes through the messenger before the summary.

use super::adapter::{choose_device, enumerate, version_string, DeviceInfo};
use super::counters::{Counters, Counts};
use super::debug::{messenger_info, ValidationCounts};
use super::pipeline_cache::{self, DeviceKey, PipelineCache};
use super::Error;
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};
use std::ffi::{c_char, CStr, CString};
use std::mem::ManuallyDrop;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// The raw handles of a window to present to.
#[derive(Debug, Clone, Copy)]
pub struct WindowHandles {
    pub display: RawDisplayHandle,
    pub window: RawWindowHandle,
}

/// How to create a context.
#[derive(Debug, Clone, Default)]
pub struct ContextOptions {
    /// Enable `VK_LAYER_KHRONOS_validation` with synchronization validation.
    pub validation: bool,
    /// Pick the first device whose name contains this (case-insensitive).
    pub device: Option<String>,
    /// Make a surface for this window, and require presentation to it.
    pub window: Option<WindowHandles>,
    /// The directory the pipeline cache is loaded from and saved to
    /// (`pipeline_cache.rs`); None keeps it in memory only.
    pub pipeline_cache: Option<PathBuf>,
}

impl ContextOptions {
    /// Validation as the environment asks (on when `UMBRA_VALIDATION=1`),
    /// and the pipeline cache where `UMBRA_PIPELINE_CACHE` says (a
    /// directory, or `off`), by default in the user's cache directory.
    pub fn from_env() -> Self {
        ContextOptions {
            validation: std::env::var("UMBRA_VALIDATION").is_ok_and(|v| v == "1"),
            device: None,
            window: None,
            pipeline_cache: pipeline_cache::dir_from_env(),
        }
    }
}

pub struct Context {
    pub entry: ash::Entry,
    pub instance: ash::Instance,
    pub physical: vk::PhysicalDevice,
    pub device: ash::Device,
    pub info: DeviceInfo,
    pub queue_family: u32,
    queue: Mutex<vk::Queue>,
    debug_instance: Option<ash::ext::debug_utils::Instance>,
    messenger: vk::DebugUtilsMessengerEXT,
    pub(crate) debug_device: Option<ash::ext::debug_utils::Device>,
    /// The window surface and its loader, when made for a window.
    pub(crate) surface: Option<(ash::khr::surface::Instance, vk::SurfaceKHR)>,
    pub(crate) swapchain_fn: Option<ash::khr::swapchain::Device>,
    allocator: ManuallyDrop<Mutex<Allocator>>,
    timeline: vk::Semaphore,
    last_submitted: AtomicU64,
    validation: Option<Arc<ValidationCounts>>,
    /// Replacement SPIR-V for shaders reloaded at run time.
    pub shader_overrides: super::hot_reload::ShaderOverrides,
    counters: Counters,
    pipeline_cache: PipelineCache,
}

fn load_entry() -> Result<ash::Entry, Error> {
    // SAFETY: loading the system Vulkan loader; nothing else is assumed.
    unsafe { ash::Entry::load() }.map_err(|e| Error::NoDriver(format!("the Vulkan loader could not be loaded ({e})")))
}

/// Every physical device the loader reports, for `umbra info`.
pub fn list_devices() -> Result<Vec<DeviceInfo>, Error> {
    let entry = load_entry()?;
    let instance = create_instance(&entry, false, None, &[])?;
    let result = enumerate(&instance).map(|v| v.into_iter().map(|(_, i)| i).collect());
    unsafe { instance.destroy_instance(None) };
    result
}

fn create_instance(
    entry: &ash::Entry,
    validation: bool,
    counts: Option<&Arc<ValidationCounts>>,
    window_extensions: &[*const c_char],
) -> Result<ash::Instance, Error> {
    let version = unsafe { entry.try_enumerate_instance_version() }
        .map_err(Error::vk("vkEnumerateInstanceVersion"))?
        .unwrap_or(vk::API_VERSION_1_0);
    if version < vk::API_VERSION_1_3 {
        return Err(Error::NoDriver(format!(
            "the Vulkan loader supports only {}; umbra needs 1.3",
            version_string(version)
        )));
    }
    let app = vk::ApplicationInfo::default()
        .application_name(c"umbra")
        .engine_name(c"umbra")
        .api_version(vk::API_VERSION_1_3);
    let available = unsafe { entry.enumerate_instance_extension_properties(None) }
        .map_err(Error::vk("vkEnumerateInstanceExtensionProperties"))?;
    let has = |name: &CStr| available.iter().any(|e| e.extension_name_as_c_str() == Ok(name));
    let mut extensions = window_extensions.to_vec();
    if has(ash::ext::debug_utils::NAME) {
        extensions.push(ash::ext::debug_utils::NAME.as_ptr());
    }
    let mut layers = Vec::new();
    if validation {
        let layer_props = unsafe { entry.enumerate_instance_layer_properties() }
            .map_err(Error::vk("vkEnumerateInstanceLayerProperties"))?;
        if !layer_props.iter().any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER)) {
            return Err(Error::NoValidationLayer);
        }
        if !has(ash::ext::debug_utils::NAME) {
            return Err(Error::NoValidationLayer);
        }
        layers.push(VALIDATION_LAYER.as_ptr());
        extensions.push(ash::ext::validation_features::NAME.as_ptr());
    }
    let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
    let mut messenger = counts.map(messenger_info);
    let mut info = vk::InstanceCreateInfo::default()
        .application_info(&app)
        .enabled_layer_names(&layers)
        .enabled_extension_names(&extensions);
    if validation {
        info = info.push_next(&mut features);
        if let Some(m) = messenger.as_mut() {
            info = info.push_next(m);
        }
    }
    unsafe { entry.create_instance(&info, None) }.map_err(|e| match e {
        vk::Result::ERROR_INCOMPATIBLE_DRIVER => Error::NoDriver("no Vulkan driver (ICD) is installed".into()),
        e => Error::Vk { call: "vkCreateInstance", result: e },
    })
}

/// What a half-built context must destroy if a later step fails.
struct Partial {
    _entry: ash::Entry,
    instance: ash::Instance,
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    surface: Option<(ash::khr::surface::Instance, vk::SurfaceKHR)>,
    device: Option<ash::Device>,
    pipeline_cache: vk::PipelineCache,
    /// Cleared once the context owns everything.
    armed: bool,
}

impl Drop for Partial {
    fn drop(&mut self) {
        if !self.armed {
            return;
        }
        unsafe {
            if let Some(d) = self.device.take() {
                d.destroy_pipeline_cache(self.pipeline_cache, None);
                d.destroy_device(None);
            }
            if let Some((loader, s)) = self.surface.take() {
                loader.destroy_surface(s, None);
            }
            if let Some((loader, m)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(m, None);
            }
            self.instance.destroy_instance(None);
        }
        // `entry` (the loader) is dropped after this, once the instance is gone.
    }
}

impl Context {
    pub fn new(options: &ContextOptions) -> Result<Arc<Context>, Error> {
        let entry = load_entry()?;
        let counts = options.validation.then(|| Arc::new(ValidationCounts::default()));
        let window_extensions = match &options.window {
            Some(w) => ash_window::enumerate_required_extensions(w.display)
                .map_err(Error::vk("vkEnumerateInstanceExtensionProperties (surface)"))?
                .to_vec(),
            None => Vec::new(),
        };
        let instance = create_instance(&entry, options.validation, counts.as_ref(), &window_extensions)?;
        let mut partial = Partial {
            _entry: entry.clone(),
            instance,
            debug: None,
            surface: None,
            device: None,
            pipeline_cache: vk::PipelineCache::null(),
            armed: true,
        };
        let instance = partial.instance.clone();
        if let Some(c) = &counts {
            let loader = ash::ext::debug_utils::Instance::new(&entry, &instance);
            let m = unsafe { loader.create_debug_utils_messenger(&messenger_info(c), None) }
                .map_err(Error::vk("vkCreateDebugUtilsMessengerEXT"))?;
            partial.debug = Some((loader, m));
        }
        if let Some(w) = &options.window {
            let loader = ash::khr::surface::Instance::new(&entry, &instance);
            let surface = unsafe { ash_window::create_surface(&entry, &instance, w.display, w.window, None) }
                .map_err(Error::vk("vkCreate*SurfaceKHR"))?;
            partial.surface = Some((loader, surface));
        }

        let (physical, info, queue_family) =
            choose_device(&instance, options.device.as_deref(), partial.surface.as_ref())?;
        let priorities = [1.0];
        let queue_info =
            [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
        let mut f12 = vk::PhysicalDeviceVulkan12Features::default().timeline_semaphore(true);
        // Full subgroups (which Vulkan 1.3 requires devices to offer) for
        // kernels whose lanes are rows of a block (radiosity/blocks.rs).
        let mut f13 = vk::PhysicalDeviceVulkan13Features::default()
            .dynamic_rendering(true)
            .synchronization2(true)
            .subgroup_size_control(true)
            .compute_full_subgroups(true);
        let extensions: Vec<*const c_char> =
            if partial.surface.is_some() { vec![ash::khr::swapchain::NAME.as_ptr()] } else { Vec::new() };
        let core = vk::PhysicalDeviceFeatures::default()
            .shader_clip_distance(true)
            .sampler_anisotropy(info.max_anisotropy.is_some())
            .sample_rate_shading(info.sample_rate_shading);
        let device_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .enabled_features(&core)
            .enabled_extension_names(&extensions)
            .push_next(&mut f12)
            .push_next(&mut f13);
        let device =
            unsafe { instance.create_device(physical, &device_info, None) }.map_err(Error::vk("vkCreateDevice"))?;
        partial.device = Some(device.clone());
        let pipeline_cache =
            PipelineCache::new(&device, &DeviceKey::of(&instance, physical), options.pipeline_cache.as_deref())?;
        partial.pipeline_cache = pipeline_cache.raw;
        let queue = unsafe { device.get_device_queue(queue_family, 0) };
        let debug_device = counts.as_ref().map(|_| ash::ext::debug_utils::Device::new(&instance, &device));
        let swapchain_fn = partial.surface.as_ref().map(|_| ash::khr::swapchain::Device::new(&instance, &device));

        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.clone(),
            device: device.clone(),
            physical_device: physical,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        })?;
        let mut type_info =
            vk::SemaphoreTypeCreateInfo::default().semaphore_type(vk::SemaphoreType::TIMELINE).initial_value(0);
        let timeline =
            unsafe { device.create_semaphore(&vk::SemaphoreCreateInfo::default().push_next(&mut type_info), None) }
                .map_err(Error::vk("vkCreateSemaphore"))?;

        // Everything is made: the context takes ownership from here.
        partial.armed = false;
        let debug = partial.debug.take();
        let surface = partial.surface.take();
        drop(partial);
        let (debug_instance, messenger) = match debug {
            Some((d, m)) => (Some(d), m),
            None => (None, vk::DebugUtilsMessengerEXT::null()),
        };
        let ctx = Context {
            entry,
            instance,
            physical,
            device,
            info,
            queue_family,
            queue: Mutex::new(queue),
            debug_instance,
            messenger,
            debug_device,
            surface,
            swapchain_fn,
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            timeline,
            last_submitted: AtomicU64::new(0),
            validation: counts,
            shader_overrides: Default::default(),
            counters: Counters::default(),
            pipeline_cache,
        };
        ctx.created(ctx.timeline, "timeline");
        ctx.created(ctx.pipeline_cache.raw, "pipeline cache");
        ctx.name(queue, "queue");
        Ok(Arc::new(ctx))
    }

    /// The validation counters, when validation is on.
    pub fn validation(&self) -> Option<Arc<ValidationCounts>> {
        self.validation.clone()
    }

    /// The pipeline cache every pipeline is created through.
    pub(crate) fn pipeline_cache(&self) -> vk::PipelineCache {
        self.pipeline_cache.raw
    }

    /// The file the pipeline cache is kept in (None: in memory only), and
    /// how many bytes of driver data it held at start (0: a cold start).
    pub fn pipeline_cache_file(&self) -> (Option<&Path>, usize) {
        (self.pipeline_cache.path.as_deref(), self.pipeline_cache.loaded)
    }

    /// Write the pipeline cache to its file now (also done when the
    /// context drops). Returns whether it wrote: not when it is kept in
    /// memory only, nor when the driver's data is what the file holds.
    pub fn save_pipeline_cache(&self) -> Result<bool, Error> {
        let Some(path) = &self.pipeline_cache.path else { return Ok(false) };
        let data = unsafe { self.device.get_pipeline_cache_data(self.pipeline_cache.raw) }
            .map_err(Error::vk("vkGetPipelineCacheData"))?;
        let mut last = self.pipeline_cache.last.lock().unwrap_or_else(|p| p.into_inner());
        let sum = pipeline_cache::checksum(&data);
        if sum == *last {
            return Ok(false);
        }
        pipeline_cache::store(path, &data)?;
        *last = sum;
        Ok(true)
    }

    /// Objects created and allocations made on this context so far; diff
    /// two snapshots with [`Counts::since`].
    pub fn counters(&self) -> Counts {
        self.counters.snapshot()
    }

    /// Count a Vulkan object just created and give it its debug name: every
    /// creation site in `vk/` calls this once per object.
    pub(crate) fn created<H: vk::Handle>(&self, handle: H, name: &str) {
        self.counters.object();
        self.name(handle, name);
    }

    /// Count an allocation made through the allocator.
    pub(crate) fn allocated(&self) {
        self.counters.allocation();
    }

    /// Give a Vulkan object a debug name (when debug utils are loaded).
    pub fn name<H: vk::Handle>(&self, handle: H, name: &str) {
        if let Some(d) = &self.debug_device {
            let cname = CString::new(name.replace('\0', " ")).unwrap_or_default();
            let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&cname);
            // Naming is diagnostics only; a failure to name is not an error.
            let _ = unsafe { d.set_debug_utils_object_name(&info) };
        }
    }

    pub(crate) fn allocator(&self) -> std::sync::MutexGuard<'_, Allocator> {
        self.allocator.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Submit command buffers. Each submission waits for the previous one on
    /// the timeline semaphore (so everything submitted earlier is complete
    /// and visible to it) and signals the next value, which it returns.
    pub fn submit(&self, commands: &[vk::CommandBuffer]) -> Result<u64, Error> {
        self.submit_with(commands, &[], &[])
    }

    /// [`Context::submit`], also waiting for binary semaphores (each at its
    /// stage) and signalling others after all the commands.
    pub fn submit_with(
        &self,
        commands: &[vk::CommandBuffer],
        wait: &[(vk::Semaphore, vk::PipelineStageFlags2)],
        signal: &[vk::Semaphore],
    ) -> Result<u64, Error> {
        let queue = self.queue();
        let previous = self.last_submitted.load(Ordering::SeqCst);
        let value = previous + 1;
        let all = vk::PipelineStageFlags2::ALL_COMMANDS;
        let mut waits =
            vec![vk::SemaphoreSubmitInfo::default().semaphore(self.timeline).value(previous).stage_mask(all)];
        waits.extend(wait.iter().map(|&(s, stage)| vk::SemaphoreSubmitInfo::default().semaphore(s).stage_mask(stage)));
        let mut signals =
            vec![vk::SemaphoreSubmitInfo::default().semaphore(self.timeline).value(value).stage_mask(all)];
        signals.extend(signal.iter().map(|&s| vk::SemaphoreSubmitInfo::default().semaphore(s).stage_mask(all)));
        let cmds: Vec<_> = commands.iter().map(|&c| vk::CommandBufferSubmitInfo::default().command_buffer(c)).collect();
        let submit = vk::SubmitInfo2::default()
            .wait_semaphore_infos(&waits)
            .command_buffer_infos(&cmds)
            .signal_semaphore_infos(&signals);
        unsafe { self.device.queue_submit2(*queue, &[submit], vk::Fence::null()) }
            .map_err(Error::vk("vkQueueSubmit2"))?;
        self.last_submitted.store(value, Ordering::SeqCst);
        Ok(value)
    }

    /// The queue, locked for a submission or a present.
    pub(crate) fn queue(&self) -> std::sync::MutexGuard<'_, vk::Queue> {
        self.queue.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Wait until the device is idle: before replacing what frames in
    /// flight may still use.
    pub fn wait_idle(&self) -> Result<(), Error> {
        unsafe { self.device.device_wait_idle() }.map_err(|result| Error::Vk { call: "vkDeviceWaitIdle", result })
    }

    /// Block until the submission that returned `value` has completed.
    pub fn wait(&self, value: u64) -> Result<(), Error> {
        let semaphores = [self.timeline];
        let values = [value];
        let info = vk::SemaphoreWaitInfo::default().semaphores(&semaphores).values(&values);
        unsafe { self.device.wait_semaphores(&info, u64::MAX) }.map_err(Error::vk("vkWaitSemaphores"))
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        if let Err(e) = self.save_pipeline_cache() {
            eprintln!("warning: {e}; the next start compiles its pipelines afresh");
        }
        unsafe {
            let _ = self.device.device_wait_idle();
            self.device.destroy_pipeline_cache(self.pipeline_cache.raw, None);
            self.device.destroy_semaphore(self.timeline, None);
            ManuallyDrop::drop(&mut self.allocator);
            self.device.destroy_device(None);
            if let Some((loader, surface)) = &self.surface {
                loader.destroy_surface(*surface, None);
            }
            if let Some(d) = &self.debug_instance {
                d.destroy_debug_utils_messenger(self.messenger, None);
            }
            self.instance.destroy_instance(None);
        }
        if let Some(c) = &self.validation {
            eprintln!("{}", c.summary());
        }
    }
}
