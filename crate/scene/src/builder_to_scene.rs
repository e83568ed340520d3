//! [`GlbBuilder::scene`]: a builder's document as a [`Scene`] without writing the `.glb` and
//! reading it back. The viewer makes its default scene this way at start, because writing the JSON,
//! parsing it again and compiling the reader's code on first use would all sit on the first frame's
//! path in wasm. The reader is the reference: a test checks that both give the same scene.

use std::collections::HashMap;

use glam::Mat4;

use crate::builder::GlbBuilder;
use crate::load::{finish, viewpoint, world_mesh};
use crate::{ImageDecoder, Material, Mesh, Scene, SceneError};

impl GlbBuilder {
    /// The scene that loading [`GlbBuilder::finish`]`(roots)` gives, its images decoded by
    /// `decode(index, encoded)`, made from what the builder was given.
    ///
    /// # Errors
    /// As the reader's: no triangles, or a mesh whose arrays disagree.
    pub fn scene(&self, roots: &[usize], decode: &mut ImageDecoder<'_>) -> Result<Scene, SceneError> {
        let mut scene = Scene::default();
        let mut slots = HashMap::new();
        for (index, encoded) in self.encoded.iter().enumerate() {
            match decode(index, encoded) {
                Ok(texture) => {
                    slots.insert(index, scene.textures.len());
                    scene.textures.push(texture);
                }
                Err(e) => scene.warnings.push(format!("image {index} skipped (drawn untextured): {e}")),
            }
        }
        scene.materials.push(Material::default());
        scene.materials.extend(crate::material::read_all(&self.materials_json(), &slots, &mut scene.warnings));
        // The reader's walk: depth first, a stack of (node, parent's world transform).
        let mut stack: Vec<(usize, Mat4)> = roots.iter().map(|&n| (n, Mat4::IDENTITY)).collect();
        let mut viewpoints = Vec::new();
        while let Some((index, parent)) = stack.pop() {
            let node = &self.records[index];
            let world = parent * Mat4::from_scale_rotation_translation(node.place.scale, node.place.rotation, node.place.at);
            if node.camera {
                viewpoints.extend(viewpoint(node.name.clone(), world).map(|v| (index, v)));
            }
            if let Some(m) = node.mesh {
                let (shape, material) = (&self.meshes[m].shape, self.meshes[m].material);
                let mesh =
                    world_mesh(shape.positions.clone(), Some(shape.normals.clone()), shape.uvs.clone(), shape.indices.clone(), world)
                        .map_err(|e| SceneError(format!("mesh {m} primitive 0: {e}")))?;
                scene.meshes.push(Mesh { material: material + 1, ..mesh });
            }
            stack.extend(node.children.iter().map(|&c| (c, world)));
        }
        finish(scene, viewpoints)
    }
}
