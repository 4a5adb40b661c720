//! The harness itself can fail: a real validation error and a leaked object
//! are both counted. Without these, "zero messages" would prove nothing.

mod common;

use ash::vk;

#[test]
fn a_validation_error_is_counted() {
    let ctx = common::gpu();
    // Size 0 is invalid (VUID-VkBufferCreateInfo-size-00912).
    let info = vk::BufferCreateInfo::default().size(0).usage(vk::BufferUsageFlags::TRANSFER_DST);
    if let Ok(b) = unsafe { ctx.device.create_buffer(&info, None) } {
        unsafe { ctx.device.destroy_buffer(b, None) };
    }
    let counts = common::finish(ctx);
    assert!(counts.errors() >= 1, "the layer reported nothing: {}", counts.summary());
}

#[test]
fn an_object_left_alive_at_device_destruction_is_counted() {
    let ctx = common::gpu();
    let info = vk::SamplerCreateInfo::default();
    let leaked = unsafe { ctx.device.create_sampler(&info, None) }.unwrap();
    let _ = leaked;
    let counts = common::finish(ctx);
    assert!(counts.errors() >= 1, "the leak went unreported: {}", counts.summary());
}

#[test]
fn a_clean_context_reports_nothing() {
    common::with_gpu(|ctx| {
        assert!(ctx.info.api_version >= vk::API_VERSION_1_3);
    });
}
