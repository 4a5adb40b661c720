//! The post chain (`render/post/`): a stage pushed onto a renderer's chain
//! declares its passes over the frame and replaces its radiance, and the
//! display stage tonemaps what the chain made, with no change to the frame
//! assembly. The stage here fills the radiance with one known colour; the
//! display must then be that colour tonemapped by the CPU reference's
//! operator (`reference/color.rs`), in every pixel.

mod common;

use ash::vk;
use umbra::graph::{Access, FrameGraph};
use umbra::render::post::{PostFrame, PostStage};
use umbra::render::HDR_FORMAT;
use umbra::scene::Scene;
use umbra::vk::ImageDesc;

/// A stage that replaces the radiance with one colour.
struct Fill([f32; 4]);

impl PostStage for Fill {
    fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, frame: &mut PostFrame<'_>) {
        let (w, h) = (frame.options.width, frame.options.height);
        let colour = self.0;
        frame.radiance = graph.add_pass("fill radiance", |p| {
            let image = p.create_image("filled radiance", ImageDesc::new(w, h, HDR_FORMAT));
            p.write(image, Access::TransferDst);
            p.transfer(move |cmd, res| {
                let range = vk::ImageSubresourceRange::default()
                    .aspect_mask(vk::ImageAspectFlags::COLOR)
                    .level_count(1)
                    .layer_count(1);
                let value = vk::ClearColorValue { float32: colour };
                let layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
                unsafe { res.device().cmd_clear_color_image(cmd, res.image(image), layout, &value, &[range]) };
            });
            image
        });
    }
}

#[test]
fn a_pushed_stage_replaces_the_radiance_that_the_display_tonemaps() {
    let settings = common::sized(32, 24);
    let colour = [0.05, 0.2, 0.8, 1.0];
    let frame = common::with_gpu(|ctx| {
        let (mut renderer, plan) = common::renderer(ctx, Scene::builtin("cornell").unwrap(), &settings);
        renderer.post_mut().push(Box::new(Fill(colour)));
        renderer.render(&plan.frame).unwrap()
    });
    assert!(frame.timings.passes.iter().any(|p| p.name == "fill radiance"), "the stage's pass ran");
    let exposure = settings.exposure.value as f64;
    let expected: Vec<u8> =
        colour[..3].iter().map(|&c| umbra::reference::color::display_u8(c as f64, exposure)).collect();
    for (i, pixel) in frame.ldr.chunks(4).enumerate() {
        let off = pixel[..3].iter().zip(&expected).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
        assert!(off <= 1, "pixel {i}: {pixel:?}, expected {expected:?}");
    }
}
