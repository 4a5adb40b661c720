//! One glTF mesh primitive read into a `Mesh` (part of `gltf.rs`'s
//! loader): each accessor checked against what the specification allows
//! before the `gltf` crate's readers touch it (`readable`), strips and
//! fans turned into lists, normals made when absent (with a crease angle)
//! and MikkTSpace tangents when a normal map needs them.
//!
//! Oracle: tests/gltf.rs's corpus of malformed files (each refused naming
//! the primitive and accessor), tests/conformance.rs, the fuzz target
//! `gltf_bytes`, and the unit test below.

use super::attributes::{crease_normals, mikktspace_tangents};
use super::gltf::{label, MAX_TRIANGLES};
use super::Mesh;
use glam::{Vec2, Vec3, Vec4};
use gltf::accessor::{DataType as T, Dimensions as D};
use gltf::mesh::Mode;

/// The primitive `p` as a triangle-list mesh, its data from `buffers`,
/// its triangles taken from the file's `budget`.
pub(super) fn read(
    p: &gltf::Primitive,
    buffers: &[Vec<u8>],
    normal_mapped: bool,
    crease_deg: f32,
    budget: &mut usize,
) -> Result<Mesh, String> {
    for (name, accessor, kinds) in [
        ("POSITION", p.get(&gltf::Semantic::Positions), &[(D::Vec3, T::F32)][..]),
        ("NORMAL", p.get(&gltf::Semantic::Normals), &[(D::Vec3, T::F32)]),
        ("TANGENT", p.get(&gltf::Semantic::Tangents), &[(D::Vec4, T::F32)]),
        ("TEXCOORD_0", p.get(&gltf::Semantic::TexCoords(0)), &UV_KINDS),
        ("TEXCOORD_1", p.get(&gltf::Semantic::TexCoords(1)), &UV_KINDS),
        ("COLOR_0", p.get(&gltf::Semantic::Colors(0)), &COLOR_KINDS),
        ("its indices", p.indices(), &[(D::Scalar, T::U8), (D::Scalar, T::U16), (D::Scalar, T::U32)]),
    ] {
        if let Some(a) = accessor {
            readable(&a, kinds).map_err(|m| format!("{name}: {m}"))?;
        }
    }
    let reader = p.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let count = p.get(&gltf::Semantic::Positions).map_or(0, |a| a.count());
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or_else(|| "has no POSITION accessor, or its data lies outside its buffer".to_string())?
        .map(Vec3::from_array)
        .collect();
    if positions.len() != count {
        return Err(format!("POSITION holds {} of its {count} vertices: its buffer is short", positions.len()));
    }
    if !positions.iter().all(|p| p.is_finite()) {
        return Err("has non-finite positions".into());
    }
    let attribute = |name: &str, got: Option<usize>| -> Result<(), String> {
        match got {
            Some(n) if n != count => {
                Err(format!("{name} has {n} values for {count} vertices (a short buffer or a wrong count)"))
            }
            _ => Ok(()),
        }
    };
    let normals: Option<Vec<Vec3>> = reader.read_normals().map(|i| i.map(Vec3::from_array).collect());
    attribute("NORMAL", normals.as_ref().map(Vec::len))?;
    let tangents: Option<Vec<Vec4>> = reader.read_tangents().map(|i| i.map(Vec4::from_array).collect());
    attribute("TANGENT", tangents.as_ref().map(Vec::len))?;
    let uvs: Option<Vec<Vec2>> = reader.read_tex_coords(0).map(|i| i.into_f32().map(Vec2::from_array).collect());
    attribute("TEXCOORD_0", uvs.as_ref().map(Vec::len))?;
    let uvs1: Option<Vec<Vec2>> = reader.read_tex_coords(1).map(|i| i.into_f32().map(Vec2::from_array).collect());
    attribute("TEXCOORD_1", uvs1.as_ref().map(Vec::len))?;
    let colors: Option<Vec<Vec4>> = reader.read_colors(0).map(|i| i.into_rgba_f32().map(Vec4::from_array).collect());
    attribute("COLOR_0", colors.as_ref().map(Vec::len))?;
    let finite = normals.iter().flatten().all(|v| v.is_finite())
        && tangents.iter().flatten().all(|v| v.is_finite())
        && uvs.iter().chain(&uvs1).flatten().all(|v| v.is_finite())
        && colors.iter().flatten().all(|v| v.is_finite());
    if !finite {
        return Err("has non-finite normals, tangents, UVs or colours".into());
    }
    let indices: Vec<u32> = match reader.read_indices() {
        Some(i) => {
            let expected = p.indices().map_or(0, |a| a.count());
            let indices: Vec<u32> = i.into_u32().collect();
            if indices.len() != expected {
                return Err(format!("its indices hold {} of {expected} values: the buffer is short", indices.len()));
            }
            if let Some(bad) = indices.iter().find(|&&i| i as usize >= count) {
                return Err(format!("index {bad} is out of range: the primitive has {count} vertices"));
            }
            indices
        }
        None if p.indices().is_some() => return Err("its index data lies outside its buffer".into()),
        None => (0..count as u32).collect(),
    };
    let corners = triangle_corners(p.mode(), &indices).ok_or_else(|| {
        format!(
            "mode {:?} is not supported: umbra draws triangles, triangle strips and fans; convert points and lines to triangles",
            p.mode()
        )
    })?;
    let triangles = corners.len() / 3;
    if triangles > *budget {
        return Err(format!("the file has more than {MAX_TRIANGLES} triangles: simplify it"));
    }
    *budget -= triangles;
    let pick = |c: &u32| *c as usize;
    let mut mesh = Mesh { positions: corners.iter().map(|c| positions[pick(c)]).collect(), ..Default::default() };
    mesh.normals = match &normals {
        Some(n) => corners.iter().map(|c| n[pick(c)].normalize_or(Vec3::Y)).collect(),
        None => crease_normals(&mesh.positions, crease_deg),
    };
    if let Some(uv) = &uvs {
        mesh.uvs = corners.iter().map(|c| uv[pick(c)]).collect();
    }
    if let Some(uv) = &uvs1 {
        mesh.uvs1 = corners.iter().map(|c| uv[pick(c)]).collect();
    }
    if let Some(c) = &colors {
        mesh.colors = corners.iter().map(|i| c[pick(i)]).collect();
    }
    mesh.tangents = match &tangents {
        Some(t) => corners.iter().map(|c| t[pick(c)]).collect(),
        None if normal_mapped => mikktspace_tangents(&mesh).unwrap_or_default(),
        None => Vec::new(),
    };
    Ok(mesh)
}

type AccessorKind = (gltf::accessor::Dimensions, gltf::accessor::DataType);

const UV_KINDS: [AccessorKind; 3] = [(D::Vec2, T::F32), (D::Vec2, T::U8), (D::Vec2, T::U16)];

const COLOR_KINDS: [AccessorKind; 6] =
    [(D::Vec3, T::F32), (D::Vec3, T::U8), (D::Vec3, T::U16), (D::Vec4, T::F32), (D::Vec4, T::U8), (D::Vec4, T::U16)];

/// What gltf 1.4's readers assume of an accessor and do not check (they
/// assert, or compute its byte span unchecked, which overflows on hostile
/// counts and offsets): a type they read, at least one element, a stride
/// no smaller than an element, and a byte span that fits in `usize`; the
/// same for a sparse accessor's indices and values. Whether the span lies
/// inside its buffer the readers check themselves (and `primitive` reports).
pub(super) fn readable(a: &gltf::Accessor, kinds: &[AccessorKind]) -> Result<(), String> {
    let what = label("accessor", a.index(), a.name());
    if !kinds.contains(&(a.dimensions(), a.data_type())) {
        let kind = |(d, t): &AccessorKind| format!("{d:?} of {t:?}");
        let allowed: Vec<String> = kinds.iter().map(kind).collect();
        return Err(format!(
            "{what} holds {}; it must hold {}",
            kind(&(a.dimensions(), a.data_type())),
            allowed.join(" or ")
        ));
    }
    let span = |view: Option<gltf::buffer::View>, offset: usize, count: usize, size: usize| -> Result<(), String> {
        if count == 0 || count > 3 * MAX_TRIANGLES {
            return Err(format!("{what} has count {count}; it must be 1..={}", 3 * MAX_TRIANGLES));
        }
        let Some(view) = view else { return Ok(()) };
        let stride = view.stride().unwrap_or(size);
        if stride < size {
            return Err(format!("{what}: its buffer view's byteStride {stride} is less than its {size}-byte elements"));
        }
        let end = stride.checked_mul(count - 1).and_then(|b| b.checked_add(size)).and_then(|b| b.checked_add(offset));
        match (end, view.offset().checked_add(view.length())) {
            (Some(_), Some(_)) => Ok(()),
            _ => Err(format!("{what}: its byte offsets and lengths overflow")),
        }
    };
    span(a.view(), a.offset(), a.count(), a.size())?;
    if let Some(s) = a.sparse() {
        span(Some(s.indices().view()), s.indices().offset(), s.count(), s.indices().index_type().size())?;
        span(Some(s.values().view()), s.values().offset(), s.count(), a.size())?;
    }
    Ok(())
}

/// Corner indices of a triangle list from a primitive's indices, or None
/// for points and lines. Strips alternate winding so every triangle keeps
/// the first one's orientation; fans pivot on the first vertex (the
/// Vulkan and glTF orders).
fn triangle_corners(mode: Mode, indices: &[u32]) -> Option<Vec<u32>> {
    let n = indices.len();
    match mode {
        Mode::Triangles => Some(indices[..n / 3 * 3].to_vec()),
        Mode::TriangleStrip => Some(
            (0..n.saturating_sub(2))
                .flat_map(|i| {
                    let odd = i % 2;
                    [indices[i], indices[i + 1 + odd], indices[i + 2 - odd]]
                })
                .collect(),
        ),
        Mode::TriangleFan => {
            Some((1..n.saturating_sub(1)).flat_map(|i| [indices[0], indices[i], indices[i + 1]]).collect())
        }
        Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_become_lists_with_one_orientation() {
        assert_eq!(triangle_corners(Mode::TriangleStrip, &[0, 1, 2, 3]).unwrap(), vec![0, 1, 2, 1, 3, 2]);
        assert_eq!(triangle_corners(Mode::TriangleFan, &[0, 1, 2, 3]).unwrap(), vec![0, 1, 2, 0, 2, 3]);
        assert!(triangle_corners(Mode::Lines, &[0, 1]).is_none());
        assert!(triangle_corners(Mode::TriangleStrip, &[0]).unwrap().is_empty());
    }
}
