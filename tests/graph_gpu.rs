//! The frame graph on the GPU: two transients whose lifetimes do not
//! overlap share one memory block, and both still give the right result,
//! with zero validation messages (synchronization validation included);
//! with a transient cache, the viewer's steady frame creates no Vulkan
//! object and makes no allocation, and still gives the uncached image.

mod common;

use ash::vk;
use gpu_allocator::MemoryLocation;
use umbra::graph::{Access, FrameGraph, Recording, TransientCache};
use umbra::render::Readbacks;
use umbra::scene::Scene;
use umbra::vk::commands::copy_image_to_buffer;
use umbra::vk::commands::Commands;
use umbra::vk::timestamps::Timestamps;
const COLOR: ash::vk::ImageAspectFlags = ash::vk::ImageAspectFlags::COLOR;
use umbra::vk::{Buffer, ImageDesc};

const W: u32 = 64;
const H: u32 = 32;

fn clear(device: &ash::Device, cmd: vk::CommandBuffer, image: vk::Image, color: [f32; 4]) {
    let range = umbra::vk::memory::subresource_range(vk::ImageAspectFlags::COLOR);
    let value = vk::ClearColorValue { float32: color };
    unsafe { device.cmd_clear_color_image(cmd, image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &value, &[range]) };
}

fn clear_then_copy<'a>(
    graph: &mut FrameGraph<'a>,
    name: &str,
    color: [f32; 4],
    out: umbra::graph::BufferHandle,
) -> umbra::graph::ImageHandle {
    let image = graph.add_pass(&format!("clear {name}"), |p| {
        let image = p.create_image(name, ImageDesc::new(W, H, vk::Format::R8G8B8A8_UNORM));
        p.write(image, Access::TransferDst);
        p.transfer(move |cmd, res| clear(res.device(), cmd, res.image(image), color));
        image
    });
    graph.add_pass(&format!("copy {name}"), |p| {
        p.read(image, Access::TransferSrc);
        p.write(out, Access::TransferDst);
        p.transfer(move |cmd, res| {
            copy_image_to_buffer(res.device(), cmd, res.image(image), COLOR, res.extent(image), res.buffer(out))
        });
    });
    image
}

#[test]
fn two_aliased_transients_give_the_right_results() {
    common::with_gpu(|ctx| {
        let size = (W * H * 4) as u64;
        let new =
            |name| Buffer::new(ctx, name, size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu).unwrap();
        let (mut first, mut second) = (new("first out"), new("second out"));
        let timings = {
            let mut graph = FrameGraph::new();
            let out1 = graph.import_buffer(&first, None, Some(Access::HostRead));
            let out2 = graph.import_buffer(&second, None, Some(Access::HostRead));
            let a = clear_then_copy(&mut graph, "red", [1.0, 0.0, 0.0, 1.0], out1);
            let b = clear_then_copy(&mut graph, "blue", [0.0, 0.0, 1.0, 1.0], out2);
            let compiled = graph.compile_for(ctx).unwrap();
            assert_eq!(compiled.slot_of[a.0 .0], compiled.slot_of[b.0 .0], "the two images should alias");
            assert_eq!(compiled.slots.len(), 1);
            graph.execute(ctx).unwrap()
        };
        assert_eq!((timings.memory_blocks, timings.transients), (1, 2));
        let red = first.read().unwrap();
        let blue = second.read().unwrap();
        assert!(red.chunks(4).all(|p| p == [255, 0, 0, 255]), "first: {:?}", &red[..8]);
        assert!(blue.chunks(4).all(|p| p == [0, 0, 255, 255]), "second: {:?}", &blue[..8]);
    });
}

#[test]
fn an_imported_image_keeps_its_contents_and_layout_across_graphs() {
    common::with_gpu(|ctx| {
        let usage = vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC;
        let persistent =
            umbra::vk::Image::new(ctx, "persistent", &ImageDesc::new(W, H, vk::Format::R8G8B8A8_UNORM), usage).unwrap();
        let size = (W * H * 4) as u64;
        let mut out =
            Buffer::new(ctx, "out", size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu).unwrap();
        // Frame 1: clear it green; leave it ready to be copied from.
        {
            let mut graph = FrameGraph::new();
            let img = graph.import_image(&persistent, None, Some(Access::TransferSrc));
            graph.add_pass("clear persistent", |p| {
                p.write(img, Access::TransferDst);
                p.transfer(move |cmd, res| clear(res.device(), cmd, res.image(img), [0.0, 1.0, 0.0, 1.0]));
            });
            graph.execute(ctx).unwrap();
        }
        // Frame 2: only read it; nothing in this graph writes it.
        {
            let mut graph = FrameGraph::new();
            let img = graph.import_image(&persistent, Some(Access::TransferSrc), None);
            let target = graph.import_buffer(&out, None, Some(Access::HostRead));
            graph.add_pass("copy persistent", |p| {
                p.read(img, Access::TransferSrc);
                p.write(target, Access::TransferDst);
                p.transfer(move |cmd, res| {
                    copy_image_to_buffer(res.device(), cmd, res.image(img), COLOR, res.extent(img), res.buffer(target))
                });
            });
            graph.execute(ctx).unwrap();
        }
        assert!(out.read().unwrap().chunks(4).all(|p| p == [0, 255, 0, 255]));
    });
}

/// One frame in flight: what the viewer keeps per slot.
struct Slot {
    commands: Commands,
    timestamps: Option<Timestamps>,
    ldr: Buffer,
    submitted: u64,
    recording: Option<Recording>,
}

/// The viewer's frame loop without a window: the default Cornell frame,
/// two frames in flight (a slot is reused once its timeline value is
/// reached, and only then is its recording dropped), one cache. The first
/// frame of each slot fills the cache; every later frame must create
/// nothing and give the image an uncached render gives, byte for byte.
#[test]
fn a_steady_frame_with_a_warm_cache_creates_no_vulkan_object_and_allocates_nothing() {
    common::with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, Scene::builtin("cornell").unwrap(), &Default::default());
        let options = plan.frame;
        let uncached = renderer.render(&options).unwrap();
        let size = options.width as u64 * options.height as u64 * 4;
        let usage = vk::BufferUsageFlags::TRANSFER_DST;
        let mut slots: Vec<Slot> = (0..2)
            .map(|i| Slot {
                commands: Commands::new(ctx, &format!("slot {i}")).unwrap(),
                timestamps: None,
                ldr: Buffer::new(ctx, &format!("readback {i}"), size, usage, MemoryLocation::GpuToCpu).unwrap(),
                submitted: 0,
                recording: None,
            })
            .collect();
        let cache = TransientCache::new(ctx);
        let frames = 6;
        let mut made = Vec::new();
        for frame in 0..frames + 2 {
            let slot = &mut slots[frame % 2];
            ctx.wait(slot.submitted).unwrap();
            if let Some(done) = slot.recording.take() {
                let timings = done.timings(slot.timestamps.as_ref().unwrap()).unwrap();
                let (objects, allocations) = made[frame - 2];
                assert_eq!((timings.objects_created, timings.allocations), (objects, allocations));
                drop(done);
                let ldr = slot.ldr.read().unwrap();
                assert!(ldr == uncached.ldr, "frame {} differs from the uncached render", frame - 2);
            }
            if frame >= frames {
                continue;
            }
            let before = ctx.counters();
            let mut graph = FrameGraph::new();
            renderer.declare(&mut graph, &options, &Readbacks { ldr: &slot.ldr, hdr: None });
            let cmd = slot.commands.begin().unwrap();
            slot.recording = Some(graph.record(ctx, &cache, cmd, &mut slot.timestamps).unwrap());
            slot.commands.end().unwrap();
            slot.submitted = ctx.submit(&[cmd]).unwrap();
            let counts = ctx.counters().since(before);
            made.push((counts.objects_created, counts.allocations));
        }
        println!("Cornell default frame, objects created and allocations per frame, two in flight: {made:?}");
        println!("uncached (FrameGraph::execute): {}", uncached.timings);
        assert!(made[0].0 > 0 && made[0].1 > 0, "the first frame filled the cache: {:?}", made[0]);
        assert!(made[1].0 > 0, "frame 1 ran while frame 0 held its transients: {:?}", made[1]);
        assert!(made[2..].iter().all(|&m| m == (0, 0)), "a steady frame created objects: {made:?}");
        let (blocks, arenas) = cache.idle();
        assert_eq!(arenas, 2, "one descriptor arena per frame in flight");
        assert_eq!(blocks, 2 * uncached.timings.memory_blocks, "one set of memory blocks per frame in flight");
    });
}
