//! Instancing (lecture section 7: a scene DAG draws one mesh under many
//! transforms): objects are grouped into batches of one mesh and one
//! material; each batch's instances take consecutive slots in uniform
//! blocks of `INSTANCES_PER_BLOCK` records (`Instances` in
//! shaders/common/draw.glsl: model and normal matrix, std140), uploaded
//! once. A frame draws runs: the consecutive visible instances of a batch
//! within one block, one instanced draw each.
//!
//! Uniform blocks of 16 KiB, the range every Vulkan device allows. (The
//! storage buffer an earlier version used was blamed for a leak on
//! lavapipe 22.3; the leak was the driver re-inlining uniform-only branches
//! of the fragment shader at every bind: shaders/common/material.glsl.)
//! Oracle: the tests below, and
//! tests/gltf.rs (a mesh used by N nodes is uploaded once and drawn in one
//! call).

use glam::{Mat3, Mat4};

/// `INSTANCES_PER_BLOCK` in shaders/common/draw.glsl: 128 records of 128
/// bytes, the 16 KiB every Vulkan device allows in one uniform range.
pub const INSTANCES_PER_BLOCK: usize = 128;
const RECORD_FLOATS: usize = 32;

/// A group of instances sharing a mesh and a material: slots
/// `first..first + count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Batch {
    pub mesh: usize,
    pub material: usize,
    pub first: usize,
    pub count: usize,
}

/// One instanced draw: `count` instances from slot `first_in_block` of
/// block `block`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    pub batch: usize,
    pub block: usize,
    pub first_in_block: u32,
    pub count: u32,
}

/// The records of one block's worth of (transform, object index),
/// zero-padded to a full block (the shader declares a fixed-size array).
/// The normal matrix's unused fourth column carries the object index (x),
/// which the G-buffer writes as the id.
pub fn block_records(instances: &[(Mat4, usize)]) -> Vec<f32> {
    let mut out = Vec::with_capacity(INSTANCES_PER_BLOCK * RECORD_FLOATS);
    for &(m, object) in instances {
        let mut normal = Mat4::from_mat3(Mat3::from_mat4(m).inverse().transpose());
        normal.w_axis.x = object as f32;
        out.extend_from_slice(&m.to_cols_array());
        out.extend_from_slice(&normal.to_cols_array());
    }
    out.resize(INSTANCES_PER_BLOCK * RECORD_FLOATS, 0.0);
    out
}

/// Runs of consecutive visible slots of each batch, split at block
/// boundaries. `visible` is indexed by slot.
pub fn runs(batches: &[Batch], visible: &[bool]) -> Vec<Run> {
    let mut out = Vec::new();
    for (b, batch) in batches.iter().enumerate() {
        let end = batch.first + batch.count;
        let mut slot = batch.first;
        while slot < end {
            if !visible[slot] {
                slot += 1;
                continue;
            }
            let start = slot;
            let block_end = (start / INSTANCES_PER_BLOCK + 1) * INSTANCES_PER_BLOCK;
            while slot < end.min(block_end) && visible[slot] {
                slot += 1;
            }
            out.push(Run {
                batch: b,
                block: start / INSTANCES_PER_BLOCK,
                first_in_block: (start % INSTANCES_PER_BLOCK) as u32,
                count: (slot - start) as u32,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_skip_culled_instances_and_split_at_block_boundaries() {
        let batches = [
            Batch { mesh: 0, material: 0, first: 0, count: 4 },
            Batch { mesh: 1, material: 0, first: 4, count: INSTANCES_PER_BLOCK },
        ];
        let mut visible = vec![true; 4 + INSTANCES_PER_BLOCK];
        visible[1] = false;
        let r = runs(&batches, &visible);
        assert_eq!(r[0], Run { batch: 0, block: 0, first_in_block: 0, count: 1 });
        assert_eq!(r[1], Run { batch: 0, block: 0, first_in_block: 2, count: 2 });
        assert_eq!(r[2], Run { batch: 1, block: 0, first_in_block: 4, count: INSTANCES_PER_BLOCK as u32 - 4 });
        assert_eq!(r[3], Run { batch: 1, block: 1, first_in_block: 0, count: 4 });
        assert_eq!(r.len(), 4);
        assert!(runs(&batches, &vec![false; visible.len()]).is_empty());
    }

    #[test]
    fn records_hold_the_model_and_normal_matrices_padded_to_a_block() {
        let m = Mat4::from_scale(glam::Vec3::new(2.0, 1.0, 1.0));
        let r = block_records(&[(m, 9)]);
        assert_eq!(r.len(), INSTANCES_PER_BLOCK * RECORD_FLOATS);
        assert_eq!(r[0], 2.0);
        assert_eq!(r[16], 0.5, "normal matrix: inverse transpose");
        assert_eq!(r[28], 9.0, "the object index in the normal matrix's fourth column");
        assert!(r[RECORD_FLOATS..].iter().all(|&x| x == 0.0));
    }
}
