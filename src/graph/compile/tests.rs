use super::*;
use crate::graph::{Attachment, Imported, Load, PassKind, RawResource};
use crate::vk::ImageDesc;
use vk::ImageLayout as L;
use vk::PipelineStageFlags2 as S;

struct G {
    resources: Vec<ResourceDecl>,
    passes: Vec<PassDecl>,
}

impl G {
    fn new() -> Self {
        G { resources: Vec::new(), passes: Vec::new() }
    }
    fn image(&mut self, name: &str) -> ResourceId {
        self.resources.push(ResourceDecl {
            name: name.into(),
            kind: ResourceKind::Image(ImageDesc::new(64, 64, vk::Format::R8G8B8A8_UNORM)),
            imported: None,
        });
        ResourceId(self.resources.len() - 1)
    }
    fn buffer(&mut self, name: &str, size: u64) -> ResourceId {
        self.resources.push(ResourceDecl { name: name.into(), kind: ResourceKind::Buffer { size }, imported: None });
        ResourceId(self.resources.len() - 1)
    }
    fn output_buffer(&mut self, name: &str) -> ResourceId {
        let r = self.buffer(name, 256);
        self.resources[r.0].imported = Some(Imported {
            initial: None,
            final_access: Some(Access::HostRead),
            wait_stage: S::NONE,
            raw: RawResource::Buffer(vk::Buffer::null()),
        });
        r
    }
    fn output_image(&mut self, name: &str, initial: Option<Access>) -> ResourceId {
        let r = self.image(name);
        self.resources[r.0].imported = Some(Imported {
            initial,
            final_access: None,
            wait_stage: S::ALL_COMMANDS,
            raw: RawResource::Image { image: vk::Image::null(), view: vk::ImageView::null() },
        });
        r
    }
    fn pass(&mut self, name: &str, accesses: &[(ResourceId, Access)]) -> usize {
        self.passes.push(PassDecl {
            name: name.into(),
            kind: PassKind::Transfer,
            accesses: accesses.to_vec(),
            attachments: Vec::new(),
            resolves: Vec::new(),
            binding_error: None,
        });
        self.passes.len() - 1
    }
    fn compile(&self) -> Result<Compiled, CompileError> {
        compile(&self.resources, &self.passes, &mut |_, d, _| MemoryNeeds {
            size: match &d.kind {
                ResourceKind::Image(desc) => desc.width as u64 * desc.height as u64 * 4,
                ResourceKind::Buffer { size } => *size,
            },
            alignment: 256,
            type_bits: 0b11,
        })
    }
}

fn only(b: &[Barrier]) -> Barrier {
    assert_eq!(b.len(), 1, "{b:#?}");
    b[0]
}

#[test]
fn a_pass_whose_bindings_did_not_match_fails_the_compile_with_its_error() {
    let mut g = G::new();
    let out = g.output_buffer("out");
    let p = g.pass("kernel", &[(out, Access::StorageWriteCompute)]);
    let e = super::super::BindingError::Missing { pass: "kernel".into(), set: 0, binding: 1, name: "rows" };
    g.passes[p].binding_error = Some(e.clone());
    assert_eq!(g.compile().unwrap_err(), CompileError::Binding(e));
}

#[test]
fn read_after_write_on_an_image_transitions_and_waits_for_the_write() {
    let mut g = G::new();
    let img = g.image("hdr");
    let out = g.output_image("ldr", None);
    g.pass("draw", &[(img, Access::ColorAttachment)]);
    g.pass("post", &[(img, Access::SampledFragment), (out, Access::ColorAttachment)]);
    let c = g.compile().unwrap();
    assert_eq!(c.order, vec![0, 1]);
    // First use of a transient: UNDEFINED -> attachment, waiting on nothing.
    let first = c.barriers[0].iter().find(|b| b.resource == img).unwrap();
    assert_eq!((first.old_layout, first.new_layout), (L::UNDEFINED, L::COLOR_ATTACHMENT_OPTIMAL));
    assert_eq!(first.src_stage, S::NONE);
    let raw = c.barriers[1].iter().find(|b| b.resource == img).unwrap();
    assert_eq!(raw.src_stage, S::COLOR_ATTACHMENT_OUTPUT);
    assert!(raw.src_access.contains(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE));
    assert_eq!(raw.dst_stage, S::FRAGMENT_SHADER);
    assert_eq!(raw.dst_access, vk::AccessFlags2::SHADER_SAMPLED_READ);
    assert_eq!((raw.old_layout, raw.new_layout), (L::COLOR_ATTACHMENT_OPTIMAL, L::SHADER_READ_ONLY_OPTIMAL));
}

#[test]
fn read_after_write_on_a_buffer_is_a_memory_dependency_once_per_stage() {
    let mut g = G::new();
    let buf = g.buffer("counts", 1024);
    let out = g.output_buffer("readback");
    let out2 = g.output_buffer("readback2");
    g.pass("produce", &[(buf, Access::StorageWriteCompute)]);
    g.pass("consume", &[(buf, Access::StorageReadCompute), (out, Access::StorageWriteCompute)]);
    g.pass("consume again", &[(buf, Access::StorageReadCompute), (out2, Access::StorageWriteCompute)]);
    let c = g.compile().unwrap();
    assert!(c.barriers[0].iter().all(|b| b.resource != buf), "a buffer's first write needs no barrier");
    let b = c.barriers[1].iter().find(|b| b.resource == buf).unwrap();
    assert_eq!((b.src_stage, b.src_access), (S::COMPUTE_SHADER, vk::AccessFlags2::SHADER_STORAGE_WRITE));
    assert_eq!((b.dst_stage, b.dst_access), (S::COMPUTE_SHADER, vk::AccessFlags2::SHADER_STORAGE_READ));
    assert!(c.barriers[2].iter().all(|b| b.resource != buf), "the write is already visible to that stage");
}

#[test]
fn write_after_read_waits_for_the_readers_execution() {
    let mut g = G::new();
    let buf = g.buffer("data", 64);
    let out = g.output_buffer("out");
    g.pass("init", &[(buf, Access::TransferDst)]);
    g.pass("copy out", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
    g.pass("overwrite", &[(buf, Access::StorageWriteCompute)]);
    g.pass("copy again", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    assert_eq!(c.order, vec![0, 1, 2, 3]);
    let war = c.barriers[2].iter().find(|b| b.resource == buf).unwrap();
    assert!(war.src_stage.contains(S::ALL_TRANSFER), "waits for the copy that read");
    assert_eq!(war.dst_access, vk::AccessFlags2::SHADER_STORAGE_WRITE);
}

#[test]
fn write_after_write_orders_and_makes_the_first_write_available() {
    let mut g = G::new();
    let buf = g.buffer("data", 64);
    let out = g.output_buffer("out");
    g.pass("clear", &[(buf, Access::TransferDst)]);
    g.pass("accumulate", &[(buf, Access::StorageReadWriteCompute)]);
    g.pass("copy", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    assert_eq!(c.order, vec![0, 1, 2]);
    let waw = only(&c.barriers[1]);
    assert_eq!((waw.src_stage, waw.src_access), (S::ALL_TRANSFER, vk::AccessFlags2::TRANSFER_WRITE));
    assert!(waw.dst_access.contains(vk::AccessFlags2::SHADER_STORAGE_WRITE));
    // And the output buffer ends ready for the host.
    let fin = only(&c.final_barriers);
    assert_eq!((fin.resource, fin.dst_stage, fin.dst_access), (out, S::HOST, vk::AccessFlags2::HOST_READ));
}

#[test]
fn image_layout_transitions_follow_each_access_kind() {
    let mut g = G::new();
    let img = g.image("target");
    let out = g.output_buffer("readback");
    g.pass("clear", &[(img, Access::TransferDst)]);
    let draw = g.pass("draw", &[(img, Access::ColorAttachment)]);
    g.passes[draw].attachments.push(Attachment { resource: img, load: Load::Keep });
    g.pass("sample", &[(img, Access::SampledCompute), (out, Access::StorageWriteCompute)]);
    g.pass("copy", &[(img, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    let layouts: Vec<_> = c
        .barriers
        .iter()
        .map(|batch| batch.iter().find(|b| b.resource == img).map(|b| (b.old_layout, b.new_layout)))
        .collect();
    assert_eq!(
        layouts,
        vec![
            Some((L::UNDEFINED, L::TRANSFER_DST_OPTIMAL)),
            Some((L::TRANSFER_DST_OPTIMAL, L::COLOR_ATTACHMENT_OPTIMAL)),
            Some((L::COLOR_ATTACHMENT_OPTIMAL, L::SHADER_READ_ONLY_OPTIMAL)),
            Some((L::SHADER_READ_ONLY_OPTIMAL, L::TRANSFER_SRC_OPTIMAL)),
        ]
    );
    // A read-to-read transition still waits for the earlier read.
    let last = c.barriers[3].iter().find(|b| b.resource == img).unwrap();
    assert!(last.src_stage.contains(S::COMPUTE_SHADER));
}

#[test]
fn a_read_after_another_reads_layout_transition_waits_for_that_read() {
    let mut g = G::new();
    let img = g.image("hdr");
    let out = g.output_buffer("out");
    let out2 = g.output_buffer("out2");
    g.pass("draw", &[(img, Access::ColorAttachment)]);
    g.pass("compute reads", &[(img, Access::SampledCompute), (out, Access::StorageWriteCompute)]);
    g.pass("fragment reads", &[(img, Access::SampledFragment), (out2, Access::StorageWriteCompute)]);
    let c = g.compile().unwrap();
    let b = c.barriers[2].iter().find(|b| b.resource == img).unwrap();
    assert_eq!(b.old_layout, b.new_layout, "same layout: no transition");
    assert!(b.src_stage.contains(S::COMPUTE_SHADER), "chains after the transition to the compute read");
    assert!(b.src_stage.contains(S::COLOR_ATTACHMENT_OUTPUT));
}

#[test]
fn imported_images_start_in_their_initial_layout() {
    let mut g = G::new();
    let lightmap = g.output_image("lightmap", Some(Access::SampledFragment));
    let out = g.output_buffer("readback");
    g.pass("copy", &[(lightmap, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    let b = c.barriers[0].iter().find(|b| b.resource == lightmap).unwrap();
    assert_eq!((b.old_layout, b.new_layout), (L::SHADER_READ_ONLY_OPTIMAL, L::TRANSFER_SRC_OPTIMAL));
    assert_eq!(b.src_stage, S::ALL_COMMANDS, "the transition chains after the timeline semaphore's wait");
}

#[test]
fn a_swapchain_image_waits_for_its_acquire_stage_and_ends_ready_to_present() {
    let mut g = G::new();
    let ldr = g.image("display");
    let swap = g.output_image("swapchain", None);
    {
        let imp = g.resources[swap.0].imported.as_mut().unwrap();
        imp.final_access = Some(Access::Present);
        imp.wait_stage = S::ALL_TRANSFER;
    }
    g.pass("draw", &[(ldr, Access::TransferDst)]);
    g.pass("blit", &[(ldr, Access::TransferSrc), (swap, Access::TransferDst)]);
    let c = g.compile().unwrap();
    let first = c.barriers[1].iter().find(|b| b.resource == swap).unwrap();
    assert!(first.src_stage.contains(S::ALL_TRANSFER), "chains after the acquire semaphore's wait");
    assert_eq!((first.old_layout, first.new_layout), (L::UNDEFINED, L::TRANSFER_DST_OPTIMAL));
    let fin = only(&c.final_barriers);
    assert_eq!((fin.old_layout, fin.new_layout), (L::TRANSFER_DST_OPTIMAL, L::PRESENT_SRC_KHR));
    assert_eq!(fin.src_access, vk::AccessFlags2::TRANSFER_WRITE);
}

#[test]
fn passes_that_reach_no_output_are_culled() {
    let mut g = G::new();
    let a = g.image("a");
    let unused = g.image("debug view");
    let out = g.output_buffer("out");
    g.pass("make a", &[(a, Access::ColorAttachment)]);
    g.pass("debug", &[(a, Access::SampledFragment), (unused, Access::ColorAttachment)]);
    g.pass("copy", &[(a, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    assert_eq!(c.order, vec![0, 2]);
    assert_eq!(c.culled, vec![1]);
    assert_eq!(c.lifetimes[unused.0], None, "a culled pass's transient is never created");
}

#[test]
fn a_write_that_is_overwritten_unread_is_culled() {
    let mut g = G::new();
    let buf = g.buffer("data", 64);
    let out = g.output_buffer("out");
    g.pass("clear", &[(buf, Access::TransferDst)]);
    g.pass("fill", &[(buf, Access::StorageWriteCompute)]);
    g.pass("copy", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    assert_eq!((c.order.clone(), c.culled.clone()), (vec![1, 2], vec![0]));
}

#[test]
fn a_consumer_declared_before_its_producer_is_ordered_after_it() {
    let mut g = G::new();
    let shadow = g.image("shadow map");
    let out = g.output_buffer("out");
    g.pass("lighting", &[(shadow, Access::TransferSrc), (out, Access::TransferDst)]);
    g.pass("shadow", &[(shadow, Access::TransferDst)]);
    let c = g.compile().unwrap();
    assert_eq!(c.order, vec![1, 0]);
}

#[test]
fn reading_what_nothing_wrote_is_a_hazard_naming_pass_and_resource() {
    let mut g = G::new();
    let never = g.image("gbuffer albedo");
    let out = g.output_buffer("out");
    g.pass("lighting", &[(never, Access::TransferSrc), (out, Access::TransferDst)]);
    let e = g.compile().unwrap_err();
    assert_eq!(e, CompileError::Hazard { pass: "lighting".into(), resource: "gbuffer albedo".into() });
    assert!(e.to_string().contains("`lighting`") && e.to_string().contains("`gbuffer albedo`"));
}

#[test]
fn imported_contents_are_not_a_hazard() {
    let mut g = G::new();
    let lm = g.output_image("lightmap", Some(Access::SampledFragment));
    let out = g.output_buffer("out");
    g.pass("copy", &[(lm, Access::TransferSrc), (out, Access::TransferDst)]);
    assert!(g.compile().is_ok());
    // Undefined contents are.
    let mut g = G::new();
    let lm = g.output_image("fresh", None);
    let out = g.output_buffer("out");
    g.pass("copy", &[(lm, Access::TransferSrc), (out, Access::TransferDst)]);
    assert!(matches!(g.compile(), Err(CompileError::Hazard { .. })));
}

#[test]
fn declaring_one_resource_twice_in_a_pass_is_an_error() {
    let mut g = G::new();
    let b = g.buffer("b", 16);
    let out = g.output_buffer("out");
    g.pass("p", &[(b, Access::StorageReadCompute), (b, Access::StorageWriteCompute), (out, Access::TransferDst)]);
    assert!(matches!(g.compile(), Err(CompileError::DoubleAccess { .. })));
}

#[test]
fn an_image_access_on_a_buffer_is_an_error() {
    let mut g = G::new();
    let b = g.buffer("b", 16);
    g.pass("p", &[(b, Access::ColorAttachment)]);
    assert!(matches!(g.compile(), Err(CompileError::WrongKind { .. })));
}

#[test]
fn transients_with_disjoint_lifetimes_share_memory_and_overlapping_ones_do_not() {
    let mut g = G::new();
    let a = g.image("a");
    let b = g.image("b");
    let c_ = g.image("c");
    let buf = g.buffer("buf", 64 * 64 * 4);
    let out = g.output_buffer("out");
    g.pass("make a", &[(a, Access::ColorAttachment)]);
    g.pass("a to b", &[(a, Access::SampledFragment), (b, Access::ColorAttachment)]);
    g.pass("b to c", &[(b, Access::SampledFragment), (c_, Access::ColorAttachment)]);
    g.pass("c to buf", &[(c_, Access::TransferSrc), (buf, Access::TransferDst)]);
    g.pass("buf out", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    // a: [0,1], b: [1,2], c: [2,3]: a and c may share; b overlaps both.
    assert_eq!(c.slot_of[a.0], c.slot_of[c_.0]);
    assert_ne!(c.slot_of[a.0], c.slot_of[b.0]);
    // The buffer never shares with images, even with a disjoint lifetime.
    assert_ne!(c.slot_of[buf.0], c.slot_of[a.0]);
    assert_eq!(c.slots.len(), 3);
    // c's first use waits for a's last use, from UNDEFINED.
    let ab = c.barriers[2].iter().find(|x| x.resource == c_).unwrap();
    assert!(ab.aliased);
    assert!(ab.src_stage.contains(S::FRAGMENT_SHADER), "a was last sampled in a fragment shader");
    assert_eq!(ab.old_layout, L::UNDEFINED);
    assert!(c.barriers[0].iter().all(|x| !x.aliased), "the first occupant waits for nothing");
}

#[test]
fn an_aliased_resource_waits_for_every_earlier_occupant_of_its_memory() {
    let mut g = G::new();
    let big = g.buffer("big", 4096);
    let small = g.buffer("small", 64);
    let last = g.buffer("last", 1024);
    let out = g.output_buffer("out");
    g.pass("make big", &[(big, Access::TransferDst)]);
    g.pass("draw big", &[(big, Access::VertexRead), (out, Access::TransferDst)]);
    g.pass("make small", &[(small, Access::TransferDst)]);
    g.pass("read small", &[(small, Access::StorageReadCompute), (out, Access::TransferDst)]);
    g.pass("make last", &[(last, Access::TransferDst)]);
    g.pass("last out", &[(last, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    assert_eq!(c.slot_of[big.0], c.slot_of[small.0]);
    assert_eq!(c.slot_of[big.0], c.slot_of[last.0]);
    // `small`'s barrier covered only its 64 bytes of what `big` was
    // drawn from: `last` waits for that vertex read itself.
    let b = c.barriers[4].iter().find(|x| x.resource == last).unwrap();
    assert!(b.aliased && b.src_stage.contains(S::VERTEX_ATTRIBUTE_INPUT | S::COMPUTE_SHADER), "{:?}", b.src_stage);
}

#[test]
fn aliasing_needs_compatible_memory_types() {
    let mut g = G::new();
    let a = g.buffer("a", 100);
    let b = g.buffer("b", 100);
    let out = g.output_buffer("out");
    g.pass("a", &[(a, Access::TransferDst)]);
    g.pass("a out", &[(a, Access::TransferSrc), (out, Access::TransferDst)]);
    g.pass("b", &[(b, Access::TransferDst)]);
    g.pass("b out", &[(b, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = compile(&g.resources, &g.passes, &mut |r, _, _| MemoryNeeds {
        size: 100,
        alignment: 4,
        type_bits: if r == a { 0b01 } else { 0b10 },
    })
    .unwrap();
    assert_ne!(c.slot_of[a.0], c.slot_of[b.0]);
    let c = g.compile().unwrap();
    assert_eq!(c.slot_of[a.0], c.slot_of[b.0]);
    assert_eq!(c.slots[c.slot_of[a.0].unwrap()].needs.size, 100);
}

#[test]
fn usage_flags_are_the_union_of_the_accesses() {
    let mut g = G::new();
    let img = g.image("hdr");
    let out = g.output_buffer("out");
    g.pass("draw", &[(img, Access::ColorAttachment)]);
    g.pass("copy", &[(img, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    assert_eq!(c.usage[img.0].image, vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC);
}

#[test]
fn a_kept_attachment_reads_the_previous_version() {
    let mut g = G::new();
    let img = g.image("hdr");
    let out = g.output_buffer("out");
    g.pass("opaque", &[(img, Access::ColorAttachment)]);
    let blend = g.pass("blend", &[(img, Access::ColorAttachment)]);
    g.passes[blend].attachments.push(Attachment { resource: img, load: Load::Keep });
    g.pass("copy", &[(img, Access::TransferSrc), (out, Access::TransferDst)]);
    let c = g.compile().unwrap();
    assert_eq!(c.order, vec![0, 1, 2], "the opaque pass is kept alive by the load");
    let b = only(&c.barriers[1]);
    assert_eq!(b.old_layout, b.new_layout);
    assert!(b.src_access.contains(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE));
}
