//! Access kinds and the one table that maps each to synchronization2 stages,
//! access masks, an image layout and the usage flags a resource needs for it.
//! Every barrier the graph places is derived from this table.

use ash::vk;

/// How a pass touches a resource.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Access {
    /// Colour attachment of a raster pass (cleared, loaded or written).
    ColorAttachment,
    /// Depth(-stencil) attachment with depth writes.
    DepthStencilWrite,
    /// Depth(-stencil) attachment, tested but not written.
    DepthStencilRead,
    /// The single-sample target a raster pass resolves a multisampled
    /// colour attachment into at its end (the average of the samples).
    ColorResolve,
    /// The single-sample target a raster pass resolves a multisampled
    /// depth(-stencil) attachment into at its end (sample 0). Resolves run
    /// in the colour-output stage with colour-attachment writes, whatever
    /// the aspect (the spec's "Render Pass Load/Store/Resolve" rules).
    DepthResolve,
    /// Sampled image or read in a fragment shader.
    SampledFragment,
    /// Sampled image read in a compute shader.
    SampledCompute,
    /// Uniform buffer read in vertex, fragment or compute shaders.
    UniformRead,
    /// Storage buffer or image read in a compute shader.
    StorageReadCompute,
    /// Storage buffer read in a fragment shader.
    StorageReadFragment,
    /// Storage buffer or image written (not read) in a compute shader.
    StorageWriteCompute,
    /// Storage buffer or image read and written in a compute shader.
    StorageReadWriteCompute,
    /// Vertex buffer.
    VertexRead,
    /// Index buffer.
    IndexRead,
    /// Indirect draw or dispatch arguments.
    IndirectRead,
    /// Source of a copy or blit.
    TransferSrc,
    /// Destination of a copy, blit, clear or fill.
    TransferDst,
    /// Read by the host after the frame (readback buffers): the final
    /// access of an imported buffer, never a pass's.
    HostRead,
    /// Written by the host before the frame (uniforms filled through a
    /// mapping): the initial access of an imported buffer, never a pass's.
    HostWrite,
    /// Handed to the presentation engine: the final access of a swapchain
    /// image, never a pass's.
    Present,
}

/// One row of the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AccessInfo {
    pub stage: vk::PipelineStageFlags2,
    pub access: vk::AccessFlags2,
    pub layout: vk::ImageLayout,
    pub reads: bool,
    pub writes: bool,
    pub image_usage: vk::ImageUsageFlags,
    pub buffer_usage: vk::BufferUsageFlags,
}

impl Access {
    pub const ALL: [Access; 20] = [
        Access::ColorAttachment,
        Access::DepthStencilWrite,
        Access::DepthStencilRead,
        Access::ColorResolve,
        Access::DepthResolve,
        Access::SampledFragment,
        Access::SampledCompute,
        Access::UniformRead,
        Access::StorageReadCompute,
        Access::StorageReadFragment,
        Access::StorageWriteCompute,
        Access::StorageReadWriteCompute,
        Access::VertexRead,
        Access::IndexRead,
        Access::IndirectRead,
        Access::TransferSrc,
        Access::TransferDst,
        Access::HostRead,
        Access::HostWrite,
        Access::Present,
    ];

    /// The table.
    pub fn info(self) -> AccessInfo {
        use vk::AccessFlags2 as A;
        use vk::BufferUsageFlags as B;
        use vk::ImageLayout as L;
        use vk::ImageUsageFlags as U;
        use vk::PipelineStageFlags2 as S;
        let fragment_tests = S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS;
        let (stage, access, layout, reads, writes, image_usage, buffer_usage) = match self {
            Access::ColorAttachment => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
                L::COLOR_ATTACHMENT_OPTIMAL,
                false,
                true,
                U::COLOR_ATTACHMENT,
                B::empty(),
            ),
            Access::DepthStencilWrite => (
                fragment_tests,
                A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
                L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                false,
                true,
                U::DEPTH_STENCIL_ATTACHMENT,
                B::empty(),
            ),
            Access::DepthStencilRead => (
                fragment_tests,
                A::DEPTH_STENCIL_ATTACHMENT_READ,
                L::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
                true,
                false,
                U::DEPTH_STENCIL_ATTACHMENT,
                B::empty(),
            ),
            Access::ColorResolve => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_WRITE,
                L::COLOR_ATTACHMENT_OPTIMAL,
                false,
                true,
                U::COLOR_ATTACHMENT,
                B::empty(),
            ),
            Access::DepthResolve => (
                S::COLOR_ATTACHMENT_OUTPUT | fragment_tests,
                A::COLOR_ATTACHMENT_WRITE | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
                L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                false,
                true,
                U::DEPTH_STENCIL_ATTACHMENT,
                B::empty(),
            ),
            Access::SampledFragment => (
                S::FRAGMENT_SHADER,
                A::SHADER_SAMPLED_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
                true,
                false,
                U::SAMPLED,
                B::empty(),
            ),
            Access::SampledCompute => (
                S::COMPUTE_SHADER,
                A::SHADER_SAMPLED_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
                true,
                false,
                U::SAMPLED,
                B::empty(),
            ),
            Access::UniformRead => (
                S::VERTEX_SHADER | S::FRAGMENT_SHADER | S::COMPUTE_SHADER,
                A::UNIFORM_READ,
                L::UNDEFINED,
                true,
                false,
                U::empty(),
                B::UNIFORM_BUFFER,
            ),
            Access::StorageReadCompute => {
                (S::COMPUTE_SHADER, A::SHADER_STORAGE_READ, L::GENERAL, true, false, U::STORAGE, B::STORAGE_BUFFER)
            }
            Access::StorageReadFragment => {
                (S::FRAGMENT_SHADER, A::SHADER_STORAGE_READ, L::GENERAL, true, false, U::STORAGE, B::STORAGE_BUFFER)
            }
            Access::StorageWriteCompute => {
                (S::COMPUTE_SHADER, A::SHADER_STORAGE_WRITE, L::GENERAL, false, true, U::STORAGE, B::STORAGE_BUFFER)
            }
            Access::StorageReadWriteCompute => (
                S::COMPUTE_SHADER,
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
                L::GENERAL,
                true,
                true,
                U::STORAGE,
                B::STORAGE_BUFFER,
            ),
            Access::VertexRead => (
                S::VERTEX_ATTRIBUTE_INPUT,
                A::VERTEX_ATTRIBUTE_READ,
                L::UNDEFINED,
                true,
                false,
                U::empty(),
                B::VERTEX_BUFFER,
            ),
            Access::IndexRead => {
                (S::INDEX_INPUT, A::INDEX_READ, L::UNDEFINED, true, false, U::empty(), B::INDEX_BUFFER)
            }
            Access::IndirectRead => {
                (S::DRAW_INDIRECT, A::INDIRECT_COMMAND_READ, L::UNDEFINED, true, false, U::empty(), B::INDIRECT_BUFFER)
            }
            Access::TransferSrc => (
                S::ALL_TRANSFER,
                A::TRANSFER_READ,
                L::TRANSFER_SRC_OPTIMAL,
                true,
                false,
                U::TRANSFER_SRC,
                B::TRANSFER_SRC,
            ),
            Access::TransferDst => (
                S::ALL_TRANSFER,
                A::TRANSFER_WRITE,
                L::TRANSFER_DST_OPTIMAL,
                false,
                true,
                U::TRANSFER_DST,
                B::TRANSFER_DST,
            ),
            Access::HostRead => (S::HOST, A::HOST_READ, L::GENERAL, true, false, U::empty(), B::empty()),
            Access::HostWrite => (S::HOST, A::HOST_WRITE, L::GENERAL, false, true, U::empty(), B::empty()),
            // The present waits on a semaphore the submission signals after
            // all its commands, so nothing later in the queue must wait.
            Access::Present => (S::NONE, A::NONE, L::PRESENT_SRC_KHR, true, false, U::empty(), B::empty()),
        };
        AccessInfo { stage, access, layout, reads, writes, image_usage, buffer_usage }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_reads_or_writes_and_writers_have_write_access_bits() {
        for a in Access::ALL {
            let i = a.info();
            assert!(i.reads || i.writes, "{a:?}");
            let write_bits = vk::AccessFlags2::COLOR_ATTACHMENT_WRITE
                | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE
                | vk::AccessFlags2::SHADER_STORAGE_WRITE
                | vk::AccessFlags2::TRANSFER_WRITE
                | vk::AccessFlags2::HOST_WRITE;
            assert_eq!(i.writes, i.access.intersects(write_bits), "{a:?}");
        }
    }
}
