//! A glTF file's animations (glTF 2.0, section 3.11 "Animations") read into
//! a [`SceneAnimation`] over the loaded scene's node entries (lecture
//! section 34: the scene tree whose local transforms change with time).
//!
//! Every animation's translation, rotation and scale channels are read
//! with the `gltf` crate's readers after the loader's accessor checks
//! (`gltf_primitive::readable`: the types the specification allows, counts and
//! spans); each channel is then checked (`animation::Channel::new`: key
//! times finite and strictly increasing, as many finite values as its
//! interpolation needs). A bad channel is an error naming the file, the
//! animation and the channel. `weights` channels (morph targets) are not
//! played and not read. A node reached along two paths is two entries,
//! and a channel moves both. An animated node's rest TRS is its `matrix`
//! decomposed where it has one (the specification forbids a matrix on an
//! animated node; files that break the rule still play). Cameras and
//! lights stay where the rest pose puts them, and an object the rest pose
//! scales to nothing is not loaded (`gltf.rs`), so it never appears.
//!
//! Oracle: tests/animation.rs (the project's animated cube: its channels
//! against the generator's keys, a pose against the composed matrices;
//! the animation corpus cases of tests/corpus/gltf refused by name) and the
//! unit test below (skins and morph targets load in their bind pose).

use super::animation::{Channel, Interpolation, Parent, PoseNode, Property, SceneAnimation, Trs};
use super::gltf::{label, GltfScene};
use super::gltf_primitive::readable;
use glam::{Mat4, Quat, Vec3, Vec4};
use gltf::accessor::{DataType as T, Dimensions as D};

/// The animations of `doc` over `scene`'s walked node entries (None when
/// nothing is animated); an error is (what, message), as the loader reports
/// it.
pub(super) fn read(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    scene: &GltfScene,
) -> Result<Option<SceneAnimation>, (String, String)> {
    let mut channels = Vec::new();
    for animation in doc.animations() {
        for c in animation.channels() {
            let what = format!("{} channel {}", label("animation", animation.index(), animation.name()), c.index());
            if let Some(channel) = channel(&c, buffers).map_err(|m| (what, m))? {
                channels.push(channel);
            }
        }
    }
    if channels.is_empty() {
        return Ok(None);
    }
    Ok(Some(SceneAnimation { nodes: entries(doc, scene, &channels), channels, ids: doc.nodes().len() }))
}

/// One channel read and checked; None for a `weights` channel.
fn channel(c: &gltf::animation::Channel, buffers: &[Vec<u8>]) -> Result<Option<Channel>, String> {
    use gltf::animation::util::ReadOutputs;
    let property = match c.target().property() {
        gltf::animation::Property::Translation => Property::Translation,
        gltf::animation::Property::Rotation => Property::Rotation,
        gltf::animation::Property::Scale => Property::Scale,
        gltf::animation::Property::MorphTargetWeights => return Ok(None),
    };
    let sampler = c.sampler();
    let interpolation = match sampler.interpolation() {
        gltf::animation::Interpolation::Step => Interpolation::Step,
        gltf::animation::Interpolation::Linear => Interpolation::Linear,
        gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
    };
    let (input, output) = (sampler.input(), sampler.output());
    readable(&input, &[(D::Scalar, T::F32)]).map_err(|m| format!("its input (key times): {m}"))?;
    let kinds: &[_] = match property {
        Property::Rotation => {
            &[(D::Vec4, T::F32), (D::Vec4, T::I8), (D::Vec4, T::U8), (D::Vec4, T::I16), (D::Vec4, T::U16)]
        }
        _ => &[(D::Vec3, T::F32)],
    };
    readable(&output, kinds).map_err(|m| format!("its output: {m}"))?;
    let reader = c.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let outside = |which: &str| format!("its {which} data lies outside its buffer");
    let times: Vec<f32> = reader.read_inputs().ok_or_else(|| outside("input"))?.collect();
    let values: Vec<Vec4> = match reader.read_outputs().ok_or_else(|| outside("output"))? {
        ReadOutputs::Translations(i) | ReadOutputs::Scales(i) => i.map(|v| Vec3::from_array(v).extend(0.0)).collect(),
        ReadOutputs::Rotations(r) => r.into_f32().map(Vec4::from_array).collect(),
        ReadOutputs::MorphTargetWeights(_) => return Ok(None),
    };
    for (which, got, declared) in [("input", times.len(), input.count()), ("output", values.len(), output.count())] {
        if got != declared {
            return Err(format!("its {which} holds {got} of {declared} values: the buffer is short"));
        }
    }
    let node = c.target().node().index();
    Channel::new(node, property, interpolation, times, values).map(Some)
}

/// The pose entries of `scene`'s walked nodes (`GltfScene::node_indices`),
/// in walk order: each one's parent entry, rest transform, and the objects
/// it places itself (those before its first child's: the loader places a
/// node's meshes before walking its children), but for a mirroring node,
/// whose objects have their meshes baked.
fn entries(doc: &gltf::Document, scene: &GltfScene, channels: &[Channel]) -> Vec<PoseNode> {
    let targeted: std::collections::HashSet<usize> = channels.iter().map(|c| c.node).collect();
    let gltf_nodes: Vec<gltf::Node> = doc.nodes().collect();
    let mut out = Vec::with_capacity(scene.nodes.len());
    let mut world: Vec<Mat4> = Vec::with_capacity(scene.nodes.len());
    // The entries whose subtrees hold the current one.
    let mut open: Vec<usize> = Vec::new();
    for (i, (entry, &id)) in scene.nodes.iter().zip(&scene.node_indices).enumerate() {
        while open.last().is_some_and(|&p| scene.nodes[p].subtree_end <= i) {
            open.pop();
        }
        let node = &gltf_nodes[id];
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let parent = open.last().map_or(Parent::Fixed(Mat4::IDENTITY), |&p| Parent::Entry(p));
        let w = open.last().map_or(Mat4::IDENTITY, |&p| world[p]) * local;
        let rest = targeted.contains(&id).then(|| {
            let (t, r, s) = node.transform().decomposed();
            Trs { translation: Vec3::from_array(t), rotation: Quat::from_array(r), scale: Vec3::from_array(s) }
        });
        let own_end = if entry.subtree_end > i + 1 { scene.nodes[i + 1].objects.start } else { entry.objects.end };
        let objects = if w.determinant() < 0.0 { Vec::new() } else { (entry.objects.start..own_end).collect() };
        out.push(PoseNode { id, parent, local, rest, objects });
        world.push(w);
        open.push(i);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::gltf::{parse, LoadOptions};

    /// A triangle with a skin (one joint) and a morph target, and an
    /// animation of the joint's rotation and the mesh's weights: it loads,
    /// in its bind pose, and only the rotation channel is read.
    #[test]
    fn skins_and_morph_targets_load_in_their_bind_pose_and_weights_are_not_played() {
        // Positions (3 × vec3), a morph target's (3 × vec3), joints (3 ×
        // u8 vec4), weights (3 × vec4), inverse bind matrix, key times
        // (2), rotations (2 × vec4), weights (2).
        let mut bytes: Vec<u8> = Vec::new();
        let mut put = |floats: &[f32]| floats.iter().for_each(|f| bytes.extend(f.to_le_bytes()));
        put(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]); // 0..36
        put(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]); // 36..72
        put(&[0.0; 3]); // joints as 12 zero bytes: 72..84
        put(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]); // 84..132
        put(&glam::Mat4::IDENTITY.to_cols_array()); // 132..196
        put(&[0.0, 1.0]); // 196..204
        let h = std::f32::consts::FRAC_1_SQRT_2;
        put(&[0.0, 0.0, 0.0, 1.0, 0.0, h, 0.0, h]); // 204..236
        put(&[0.0, 1.0]); // 236..244
        let data = base64::Engine::encode(&base64::engine::general_purpose::STANDARD, &bytes);
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0,1]}}],
            "nodes":[{{"name":"skinned","mesh":0,"skin":0}},{{"name":"joint"}}],
            "skins":[{{"joints":[1],"inverseBindMatrices":4}}],
            "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"JOINTS_0":2,"WEIGHTS_0":3}},"targets":[{{"POSITION":1}}]}}],"weights":[0.5]}}],
            "animations":[{{"channels":[{{"sampler":0,"target":{{"node":1,"path":"rotation"}}}},{{"sampler":1,"target":{{"node":0,"path":"weights"}}}}],
              "samplers":[{{"input":5,"output":6}},{{"input":5,"output":7}}]}}],
            "buffers":[{{"byteLength":{len},"uri":"data:application/octet-stream;base64,{data}"}}],
            "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":36}},
              {{"buffer":0,"byteOffset":72,"byteLength":12}},{{"buffer":0,"byteOffset":84,"byteLength":48}},
              {{"buffer":0,"byteOffset":132,"byteLength":64}},{{"buffer":0,"byteOffset":196,"byteLength":8}},
              {{"buffer":0,"byteOffset":204,"byteLength":32}},{{"buffer":0,"byteOffset":236,"byteLength":8}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
              {{"bufferView":1,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,1],"max":[0,0,1]}},
              {{"bufferView":2,"componentType":5121,"count":3,"type":"VEC4"}},
              {{"bufferView":3,"componentType":5126,"count":3,"type":"VEC4"}},
              {{"bufferView":4,"componentType":5126,"count":1,"type":"MAT4"}},
              {{"bufferView":5,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]}},
              {{"bufferView":6,"componentType":5126,"count":2,"type":"VEC4"}},
              {{"bufferView":7,"componentType":5126,"count":2,"type":"SCALAR"}}]}}"#,
            len = bytes.len()
        );
        let loaded = parse("skinned.gltf", json.as_bytes(), &LoadOptions::default(), &|_| Err("no files".into()))
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(loaded.objects.len(), 1);
        // The bind pose: the positions as written, the morph target unapplied.
        let z: Vec<f32> = loaded.objects[0].world_positions().map(|p| p.z).collect();
        assert_eq!(z, vec![0.0; 3]);
        let animation = loaded.animation.expect("the rotation channel");
        assert_eq!(animation.channels.len(), 1, "the weights channel is not read");
        assert_eq!(animation.channels[0].node, 1);
        // The joint places nothing, so nothing moves.
        assert!(animation.pose(0.5).is_empty());
    }
}
