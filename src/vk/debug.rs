//! The debug messenger: every validation warning or error is printed to
//! stderr as a line starting `validation:` and counted, so tests can fail on
//! any message (including the objects-left-alive report the layer makes at
//! `vkDestroyDevice`).

use ash::vk;
use std::ffi::{c_void, CStr};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Arc;

/// Counts of validation messages, shared between the messenger and whoever
/// wants to check them after the context is gone.
#[derive(Debug, Default)]
pub struct ValidationCounts {
    warnings: AtomicU32,
    errors: AtomicU32,
}

impl ValidationCounts {
    pub fn warnings(&self) -> u32 {
        self.warnings.load(Ordering::SeqCst)
    }
    pub fn errors(&self) -> u32 {
        self.errors.load(Ordering::SeqCst)
    }
    pub fn total(&self) -> u32 {
        self.warnings() + self.errors()
    }
    pub fn summary(&self) -> String {
        format!("validation: {} warnings, {} errors", self.warnings(), self.errors())
    }
}

pub(crate) fn messenger_info(counts: &Arc<ValidationCounts>) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(on_message))
        .user_data(Arc::as_ptr(counts) as *mut c_void)
}

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: `user` is the `ValidationCounts` the context keeps alive for as
    // long as the messenger (and the instance) exist.
    let counts = unsafe { &*(user as *const ValidationCounts) };
    let level = if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        counts.errors.fetch_add(1, Ordering::SeqCst);
        "error"
    } else {
        counts.warnings.fetch_add(1, Ordering::SeqCst);
        "warning"
    };
    let message = unsafe {
        data.as_ref()
            .filter(|d| !d.p_message.is_null())
            .map(|d| CStr::from_ptr(d.p_message).to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    eprintln!("validation: {level}: {message}");
    vk::FALSE
}
