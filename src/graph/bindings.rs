//! Declared-order bindings: a pass names the resources its pipeline's
//! shaders bind in the order of their reflected descriptor bindings, (set,
//! binding) ascending, each once; that order is the binding order, so a
//! resource is named once, and its access kind follows from the binding's
//! reflected kind and stage (a sampled image read in a compute shader is
//! `SampledCompute`, a storage buffer written there `StorageWriteCompute`,
//! a uniform buffer `UniformRead`, …). A declaration that does not fit the
//! binding it lands on, one past the last binding, a binding left without
//! one, or push constants of the wrong size is a [`BindingError`] naming
//! the pass, the resource and the binding; it is found while the pass is
//! declared and reported by the compile (`CompileError::Binding`).
//! At record time [`Bindings::bind`] binds the pipeline and, per set, a
//! descriptor set of the frame written with the declared resources.
//!
//! Used by every compute pass (`compute.rs`) and by raster passes whose
//! sets are all per frame (the fullscreen pass). Oracle: the unit tests
//! below, on real shaders' reflection, without a GPU; the GPU tests of
//! every pass that binds this way (tests/radiosity.rs, shadows.rs,
//! color.rs).

use super::{Access, BufferHandle, ImageHandle, ResourceId, Resources};
use crate::vk::descriptors::Descriptor;
use crate::vk::pipeline::{LayoutBinding, Pipeline};
use crate::vk::reflect::DescriptorKind;
use ash::vk;

/// What a binding receives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    Buffer(BufferHandle),
    Image(ImageHandle),
    Sampler(vk::Sampler),
}

impl From<BufferHandle> for Bound {
    fn from(h: BufferHandle) -> Bound {
        Bound::Buffer(h)
    }
}

impl From<ImageHandle> for Bound {
    fn from(h: ImageHandle) -> Bound {
        Bound::Image(h)
    }
}

impl Bound {
    fn resource(self) -> Option<ResourceId> {
        match self {
            Bound::Buffer(h) => Some(h.0),
            Bound::Image(h) => Some(h.0),
            Bound::Sampler(_) => None,
        }
    }

    fn what(self) -> &'static str {
        match self {
            Bound::Buffer(_) => "a buffer",
            Bound::Image(_) => "an image",
            Bound::Sampler(_) => "a sampler",
        }
    }
}

/// How the shader uses what it is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Use {
    Read,
    /// Written, not read: the previous contents do not matter.
    Write,
    ReadWrite,
}

/// One declaration: what goes into the next binding and how it is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bind {
    pub bound: Bound,
    pub used: Use,
}

impl Bind {
    pub fn read(h: impl Into<Bound>) -> Bind {
        Bind { bound: h.into(), used: Use::Read }
    }

    pub fn write(h: impl Into<Bound>) -> Bind {
        Bind { bound: h.into(), used: Use::Write }
    }

    pub fn read_write(h: impl Into<Bound>) -> Bind {
        Bind { bound: h.into(), used: Use::ReadWrite }
    }

    pub fn sampler(s: vk::Sampler) -> Bind {
        Bind { bound: Bound::Sampler(s), used: Use::Read }
    }
}

const HINT: &str = "declare the pass's resources in the order of its shaders' bindings";

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BindingError {
    #[error(
        "pass `{pass}` binds `{resource}` ({what}, {used:?}) at set {set} binding {binding}, where the shaders \
         declare `{name}`, {kind}; {HINT}"
    )]
    Mismatch {
        pass: String,
        resource: String,
        what: &'static str,
        used: Use,
        set: u32,
        binding: u32,
        name: &'static str,
        kind: String,
    },
    #[error("pass `{pass}` binds `{resource}` after the last of its shaders' {count} bindings; {HINT}")]
    Extra { pass: String, resource: String, count: usize },
    #[error("pass `{pass}` leaves set {set} binding {binding} (`{name}`) unbound; {HINT}")]
    Missing { pass: String, set: u32, binding: u32, name: &'static str },
    #[error("pass `{pass}` pushes {given} bytes of constants, and pipeline `{pipeline}` takes {expected}")]
    Constants { pass: String, pipeline: String, given: usize, expected: u32 },
}

/// The access kind `bind` gets at `reflected`; `None` for a sampler (no
/// resource), `Err` when it does not fit.
fn access_at(reflected: &LayoutBinding, bind: Bind) -> Result<Option<Access>, ()> {
    let stages = reflected.stages;
    let compute = stages == vk::ShaderStageFlags::COMPUTE;
    let fragment = stages == vk::ShaderStageFlags::FRAGMENT;
    if reflected.binding.count != 1 {
        return Err(());
    }
    let access = match (reflected.binding.kind, bind.bound, bind.used) {
        (DescriptorKind::Sampler, Bound::Sampler(_), Use::Read) => return Ok(None),
        (DescriptorKind::UniformBuffer, Bound::Buffer(_), Use::Read) => Access::UniformRead,
        (DescriptorKind::SampledImage, Bound::Image(_), Use::Read) if compute => Access::SampledCompute,
        (DescriptorKind::SampledImage, Bound::Image(_), Use::Read) if fragment => Access::SampledFragment,
        (DescriptorKind::StorageBuffer, Bound::Buffer(_), used)
        | (DescriptorKind::StorageImage, Bound::Image(_), used) => match used {
            Use::Read if compute => Access::StorageReadCompute,
            Use::Read if fragment => Access::StorageReadFragment,
            Use::Write if compute => Access::StorageWriteCompute,
            Use::ReadWrite if compute => Access::StorageReadWriteCompute,
            _ => return Err(()),
        },
        _ => return Err(()),
    };
    Ok(Some(access))
}

fn describe(b: &LayoutBinding) -> String {
    let count = if b.binding.count == 1 { String::new() } else { format!("an array of {}, ", b.binding.count) };
    format!("{count}a {:?} in stages {:?}", b.binding.kind, b.stages)
}

/// Match `declared` (each with its resource's name) against `reflected`,
/// the pipeline's bindings in (set, binding) order: per declaration its
/// access kind (`None` for a sampler), or the first mismatch.
pub fn match_bindings(
    pass: &str,
    reflected: &[&LayoutBinding],
    declared: &[(Bind, String)],
) -> Result<Vec<Option<Access>>, BindingError> {
    let mut accesses = Vec::with_capacity(declared.len());
    for (k, (bind, resource)) in declared.iter().enumerate() {
        let Some(&r) = reflected.get(k) else {
            return Err(BindingError::Extra { pass: pass.into(), resource: resource.clone(), count: reflected.len() });
        };
        let access = access_at(r, *bind).map_err(|()| BindingError::Mismatch {
            pass: pass.into(),
            resource: resource.clone(),
            what: bind.bound.what(),
            used: bind.used,
            set: r.binding.set,
            binding: r.binding.binding,
            name: r.binding.name,
            kind: describe(r),
        })?;
        accesses.push(access);
    }
    if let Some(r) = reflected.get(declared.len()) {
        let (set, binding, name) = (r.binding.set, r.binding.binding, r.binding.name);
        return Err(BindingError::Missing { pass: pass.into(), set, binding, name });
    }
    Ok(accesses)
}

/// The declared resources of a pass, for recording.
pub struct Bindings<'a> {
    pipeline: &'a Pipeline,
    name: String,
    /// (set, binding, what, its access; None for a sampler).
    slots: Vec<(u32, u32, Bound, Option<Access>)>,
}

impl<'a> Bindings<'a> {
    /// `declared` matched to `pipeline`'s bindings with `accesses`
    /// (from [`match_bindings`]).
    pub(crate) fn new(pipeline: &'a Pipeline, name: &str, declared: &[Bind], accesses: &[Option<Access>]) -> Self {
        let slots = (pipeline.layout.bindings.keys().zip(declared).zip(accesses))
            .map(|((&(set, binding), d), &a)| (set, binding, d.bound, a))
            .collect();
        Bindings { pipeline, name: name.into(), slots }
    }

    /// Bind the pipeline and, per set, a descriptor set of this frame
    /// holding the declared resources.
    pub fn bind(&self, cmd: vk::CommandBuffer, res: &Resources) {
        self.pipeline.bind(cmd);
        let mut sets: Vec<u32> = self.slots.iter().map(|s| s.0).collect();
        sets.dedup();
        for set in sets {
            // The bindings were checked against the reflection when the
            // pass was declared: failures here are bugs.
            let descriptors =
                res.descriptor_set(&self.name, &self.pipeline.layout, set).expect("a descriptor set of the frame");
            for &(_, binding, bound, access) in self.slots.iter().filter(|s| s.0 == set) {
                let layout = access.map_or(vk::ImageLayout::UNDEFINED, |a| a.info().layout);
                let what = match bound {
                    Bound::Buffer(h) => Descriptor::Buffer(res.buffer(h)),
                    Bound::Image(h) if matches!(access, Some(Access::SampledCompute | Access::SampledFragment)) => {
                        Descriptor::Image(res.sampled_view(h), layout)
                    }
                    Bound::Image(h) => Descriptor::Image(res.view(h), layout),
                    Bound::Sampler(s) => Descriptor::Sampler(s),
                };
                descriptors.write(binding, what).expect("a binding checked against the reflection");
            }
            self.pipeline.bind_set(cmd, set, &descriptors);
        }
    }
}

impl<'a> super::PassBuilder<'_, 'a> {
    /// Declare the resources `pipeline`'s shaders bind, in the order of
    /// their bindings (see the module docs); a mismatch fails the compile
    /// with a [`BindingError`]. Returns what the recording binds.
    pub fn bind(&mut self, pipeline: &'a Pipeline, declared: &[Bind]) -> Bindings<'a> {
        let name = self.graph.passes[self.index].name.clone();
        let named: Vec<(Bind, String)> = (declared.iter())
            .map(|d| {
                let resource = match d.bound.resource() {
                    Some(r) => self.graph.resources[r.0].name.clone(),
                    None => "sampler".into(),
                };
                (*d, resource)
            })
            .collect();
        let reflected: Vec<&LayoutBinding> = pipeline.layout.bindings.values().collect();
        match match_bindings(&name, &reflected, &named) {
            Ok(accesses) => {
                for (d, a) in declared.iter().zip(&accesses) {
                    if let (Some(r), Some(a)) = (d.bound.resource(), a) {
                        self.access(r, *a);
                    }
                }
                Bindings::new(pipeline, &name, declared, &accesses)
            }
            Err(e) => {
                self.fail(e);
                Bindings { pipeline, name, slots: Vec::new() }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vk::pipeline::merge_bindings;
    use crate::vk::reflect::{shaders, Shader};

    fn reflected(shader: &Shader) -> Vec<LayoutBinding> {
        merge_bindings(&[shader]).unwrap().into_values().collect()
    }

    fn image(k: usize) -> Bound {
        Bound::Image(ImageHandle(ResourceId(k)))
    }

    fn buffer(k: usize) -> Bound {
        Bound::Buffer(BufferHandle(ResourceId(k)))
    }

    fn check(shader: &Shader, declared: &[(Bind, &str)]) -> Result<Vec<Option<Access>>, BindingError> {
        let r = reflected(shader);
        let refs: Vec<&LayoutBinding> = r.iter().collect();
        let named: Vec<(Bind, String)> = declared.iter().map(|(b, n)| (*b, n.to_string())).collect();
        match_bindings("gamut", &refs, &named)
    }

    #[test]
    fn the_declared_order_gives_each_resource_its_bindings_access() {
        let sampler = Bind::sampler(vk::Sampler::null());
        let ok = check(
            &shaders::POST_GAMUT_COMP,
            &[(Bind::read(image(0)), "hdr"), (sampler, "sampler"), (Bind::read_write(buffer(1)), "factor")],
        );
        assert_eq!(ok, Ok(vec![Some(Access::SampledCompute), None, Some(Access::StorageReadWriteCompute)]));
        // A fragment shader's: the same kinds at the fragment stage.
        let r = reflected(&shaders::POST_TONEMAP_DESATURATE_FRAG);
        let refs: Vec<&LayoutBinding> = r.iter().collect();
        let named = [(Bind::read(image(0)), "hdr".into()), (sampler, "s".into()), (Bind::read(buffer(1)), "f".into())];
        let accesses = match_bindings("tonemap", &refs, &named).unwrap();
        assert_eq!(accesses, vec![Some(Access::SampledFragment), None, Some(Access::StorageReadFragment)]);
    }

    #[test]
    fn a_resource_out_of_order_is_named_with_the_binding_it_landed_on() {
        let sampler = Bind::sampler(vk::Sampler::null());
        let e = check(
            &shaders::POST_GAMUT_COMP,
            &[
                (Bind::read_write(buffer(1)), "desaturation factor"),
                (sampler, "sampler"),
                (Bind::read(image(0)), "hdr"),
            ],
        )
        .unwrap_err();
        let BindingError::Mismatch { resource, set, binding, name, .. } = &e else { panic!("{e}") };
        assert_eq!((resource.as_str(), *set, *binding, *name), ("desaturation factor", 0, 0, "hdr"));
        let text = e.to_string();
        assert!(text.contains("pass `gamut`") && text.contains("SampledImage"), "{text}");
    }

    #[test]
    fn a_write_to_a_read_only_binding_a_missing_and_an_extra_binding_are_refused() {
        let sampler = Bind::sampler(vk::Sampler::null());
        let e = check(&shaders::POST_GAMUT_COMP, &[(Bind::write(image(0)), "hdr")]).unwrap_err();
        assert!(matches!(e, BindingError::Mismatch { binding: 0, used: Use::Write, .. }), "{e}");
        let e = check(&shaders::POST_GAMUT_COMP, &[(Bind::read(image(0)), "hdr"), (sampler, "sampler")]).unwrap_err();
        assert_eq!(e, BindingError::Missing { pass: "gamut".into(), set: 0, binding: 2, name: "factor" });
        let mut all = vec![(Bind::read(image(0)), "hdr"), (sampler, "sampler"), (Bind::read_write(buffer(1)), "f")];
        all.push((Bind::read(buffer(2)), "one too many"));
        let e = check(&shaders::POST_GAMUT_COMP, &all).unwrap_err();
        assert!(matches!(&e, BindingError::Extra { resource, count: 3, .. } if resource == "one too many"), "{e}");
    }

    #[test]
    fn bindings_of_several_sets_follow_set_then_binding() {
        // emission_average.comp: the lights' uniform block and the BVH's
        // nodes, triangles and instances in set 0, the samples, their
        // sampler, the elements and L_e in set 1.
        let r = reflected(&shaders::RADIOSITY_EMISSION_AVERAGE_COMP);
        let order: Vec<(u32, u32)> = r.iter().map(|b| (b.binding.set, b.binding.binding)).collect();
        assert_eq!(order, [(0, 0), (0, 1), (0, 2), (0, 3), (1, 0), (1, 1), (1, 2), (1, 3)]);
        let refs: Vec<&LayoutBinding> = r.iter().collect();
        let named = [
            (Bind::read(buffer(0)), "lights".to_string()),
            (Bind::read(buffer(1)), "BVH nodes".into()),
            (Bind::read(buffer(2)), "BVH triangles".into()),
            (Bind::read(buffer(3)), "BVH instances".into()),
            (Bind::read(image(4)), "samples".into()),
            (Bind::sampler(vk::Sampler::null()), "sampler".into()),
            (Bind::read(buffer(5)), "elements".into()),
            (Bind::write(buffer(6)), "L_e".into()),
        ];
        let accesses = match_bindings("emission", &refs, &named).unwrap();
        assert_eq!(accesses[0], Some(Access::UniformRead));
        assert_eq!(accesses[1], Some(Access::StorageReadCompute));
        assert_eq!(accesses[7], Some(Access::StorageWriteCompute));
    }
}
