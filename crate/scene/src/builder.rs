//! A small `.glb` writer, used to make the embedded default scene and test files.

use glam::{Quat, Vec3};
use serde_json::{Value, json};

use crate::shape::{Place, Shape};

/// Builds a `.glb`: meshes, materials (with optional PNG textures) and a node tree.
///
/// It keeps what it is given and writes the document ([`GlbBuilder::json`], [`GlbBuilder::bin`])
/// only when asked: the viewer makes its default scene from the builder directly
/// (`builder_to_scene.rs`) and never reads a JSON or binary chunk written for it.
#[derive(Debug, Default)]
pub struct GlbBuilder {
    materials: Vec<Value>,
    used: Vec<(String, bool)>,
    /// Per image (= texture): its sampler's index, if any.
    texture_samplers: Vec<Option<usize>>,
    samplers: Vec<Value>,
    /// The binary chunk's parts in the order they were added.
    blobs: Vec<Blob>,
    /// What the document says, as it was given (also read by [`GlbBuilder::scene`]): each mesh,
    /// each node, each image's encoded bytes.
    pub(crate) meshes: Vec<MeshRecord>,
    pub(crate) records: Vec<NodeRecord>,
    pub(crate) encoded: Vec<Vec<u8>>,
}

/// A part of the binary chunk: an image's bytes, or a mesh's four arrays.
#[derive(Clone, Copy, Debug)]
enum Blob {
    Image(usize),
    Mesh(usize),
}

/// A mesh as [`GlbBuilder::mesh`] was given it.
#[derive(Clone, Debug)]
pub(crate) struct MeshRecord {
    pub name: String,
    pub shape: Shape,
    pub material: usize,
}

/// A node as [`GlbBuilder::node`] was given it.
#[derive(Clone, Debug)]
pub(crate) struct NodeRecord {
    pub name: String,
    pub mesh: Option<usize>,
    pub place: Place,
    pub children: Vec<usize>,
    pub camera: bool,
}

/// The binary chunk and the JSON arrays that point into it.
#[derive(Default)]
struct Layout {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
    meshes: Vec<Value>,
    images: Vec<Value>,
}

impl Layout {
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut v = json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() });
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    fn accessor_f32<const N: usize>(&mut self, data: &[[f32; N]], kind: &str, with_bounds: bool) -> usize {
        let bytes: Vec<u8> = data.iter().flatten().flat_map(|f| f.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(34962));
        let mut a = json!({ "bufferView": view, "componentType": 5126, "count": data.len(), "type": kind });
        if with_bounds {
            let mut min = [f32::INFINITY; N];
            let mut max = [f32::NEG_INFINITY; N];
            for v in data {
                for k in 0..N {
                    min[k] = min[k].min(v[k]);
                    max[k] = max[k].max(v[k]);
                }
            }
            a["min"] = json!(min.to_vec());
            a["max"] = json!(max.to_vec());
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    fn mesh(&mut self, m: &MeshRecord) {
        let pos = self.accessor_f32(&m.shape.positions, "VEC3", true);
        let nor = self.accessor_f32(&m.shape.normals, "VEC3", false);
        let uv = self.accessor_f32(&m.shape.uvs, "VEC2", false);
        let bytes: Vec<u8> = m.shape.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(34963));
        self.accessors.push(json!({ "bufferView": view, "componentType": 5125, "count": m.shape.indices.len(), "type": "SCALAR" }));
        let idx = self.accessors.len() - 1;
        self.meshes.push(json!({ "name": m.name, "primitives": [{
            "attributes": { "POSITION": pos, "NORMAL": nor, "TEXCOORD_0": uv }, "indices": idx, "material": m.material }] }));
    }
}

impl GlbBuilder {
    /// An empty document.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a material with a linear RGBA base colour and an optional PNG base-colour texture.
    pub fn material(&mut self, name: &str, rgba: [f32; 4], texture_png: Option<&[u8]>) -> usize {
        let mut pbr = json!({ "baseColorFactor": rgba, "metallicFactor": 0.0, "roughnessFactor": 0.8 });
        if let Some(png) = texture_png {
            pbr["baseColorTexture"] = json!({ "index": self.texture(png) });
        }
        self.material_json(json!({ "name": name, "pbrMetallicRoughness": pbr }))
    }

    /// Adds a PNG image and a texture showing it; returns the texture index (as materials name it).
    pub fn texture(&mut self, png: &[u8]) -> usize {
        self.encoded.push(png.to_vec());
        self.blobs.push(Blob::Image(self.encoded.len() - 1));
        self.encoded.len() - 1
    }

    /// Gives texture `texture` a glTF sampler (`wrapS`, `wrapT`, `magFilter`, `minFilter`).
    pub fn sample_with(&mut self, texture: usize, sampler: Value) {
        self.samplers.push(sampler);
        self.texture_samplers.resize(self.encoded.len(), None);
        self.texture_samplers[texture] = Some(self.samplers.len() - 1);
    }

    /// Adds a material written out in full (any glTF material JSON); returns its index.
    pub fn material_json(&mut self, material: Value) -> usize {
        self.materials.push(material);
        self.materials.len() - 1
    }

    /// Declares an extension the document uses (and, with `required`, needs).
    pub fn use_extension(&mut self, name: &str, required: bool) {
        if !self.used.iter().any(|(n, _)| n == name) {
            self.used.push((name.to_owned(), required));
        }
    }

    /// Adds a mesh of one shape with one material; returns the mesh index.
    pub fn mesh(&mut self, name: &str, shape: &Shape, material: usize) -> usize {
        self.meshes.push(MeshRecord { name: name.to_owned(), shape: shape.clone(), material });
        self.blobs.push(Blob::Mesh(self.meshes.len() - 1));
        self.meshes.len() - 1
    }

    /// Adds a node; returns its index. Children must already exist.
    pub fn node(&mut self, name: &str, mesh: Option<usize>, place: Place, children: &[usize]) -> usize {
        self.records.push(NodeRecord { name: name.to_owned(), mesh, place, children: children.to_vec(), camera: false });
        self.records.len() - 1
    }

    /// Adds a camera node named `name` at `eye` looking at `target` (+y up); returns the node.
    pub fn camera(&mut self, name: &str, eye: Vec3, target: Vec3) -> usize {
        let forward = (target - eye).normalize();
        let right = forward.cross(Vec3::Y).normalize();
        let up = right.cross(forward);
        let rotation = Quat::from_mat3(&glam::Mat3::from_cols(right, up, -forward)).normalize();
        let index = self.node(name, None, Place { at: eye, rotation, scale: Vec3::ONE }, &[]);
        self.records[index].camera = true;
        index
    }

    /// The binary chunk and the arrays that point into it, in the order their parts were added.
    fn layout(&self) -> Layout {
        let mut l = Layout::default();
        for blob in &self.blobs {
            match *blob {
                Blob::Image(i) => {
                    let view = l.view(&self.encoded[i], None);
                    l.images.push(json!({ "bufferView": view, "mimeType": "image/png" }));
                }
                Blob::Mesh(m) => l.mesh(&self.meshes[m]),
            }
        }
        l
    }

    /// The document's `textures` and `samplers` (each image is one texture).
    fn textures(&self) -> (Value, Option<Value>) {
        let texture = |i: usize| match self.texture_samplers.get(i).copied().flatten() {
            Some(s) => json!({ "source": i, "sampler": s }),
            None => json!({ "source": i }),
        };
        let samplers = (!self.samplers.is_empty()).then(|| json!(self.samplers));
        (json!((0..self.encoded.len()).map(texture).collect::<Vec<_>>()), samplers)
    }

    /// What the document says of its materials: `materials`, `textures` and `samplers` (read by
    /// [`GlbBuilder::scene`] as the reader reads them from the file).
    pub(crate) fn materials_json(&self) -> Value {
        let mut doc = json!({ "materials": self.materials });
        if !self.encoded.is_empty() {
            let (textures, samplers) = self.textures();
            doc["textures"] = textures;
            if let Some(s) = samplers {
                doc["samplers"] = s;
            }
        }
        doc
    }

    /// The glTF JSON (without the binary chunk).
    #[must_use]
    pub fn json(&self, roots: &[usize]) -> Value {
        self.document(roots, &self.layout())
    }

    fn document(&self, roots: &[usize], layout: &Layout) -> Value {
        let mut cameras = Vec::new();
        let nodes: Vec<Value> = self
            .records
            .iter()
            .map(|node| {
                let (p, r) = (node.place, node.place.rotation);
                let mut n =
                    json!({ "name": node.name, "translation": p.at.to_array(), "rotation": [r.x, r.y, r.z, r.w], "scale": p.scale.to_array() });
                if let Some(m) = node.mesh {
                    n["mesh"] = json!(m);
                }
                if !node.children.is_empty() {
                    n["children"] = json!(node.children);
                }
                if node.camera {
                    n["camera"] = json!(cameras.len());
                    cameras.push(json!({ "name": node.name, "type": "perspective", "perspective": { "yfov": 1.0, "znear": 0.05 } }));
                }
                n
            })
            .collect();
        let mut doc = json!({
            "asset": { "version": "2.0", "generator": "physcam GlbBuilder" },
            "scene": 0,
            "scenes": [{ "nodes": roots }],
            "nodes": nodes, "meshes": layout.meshes, "materials": self.materials,
            "accessors": layout.accessors, "bufferViews": layout.views,
            "buffers": [{ "byteLength": layout.bin.len() }],
        });
        if !cameras.is_empty() {
            doc["cameras"] = json!(cameras);
        }
        if !self.used.is_empty() {
            doc["extensionsUsed"] = json!(self.used.iter().map(|(n, _)| n).collect::<Vec<_>>());
            let required: Vec<&String> = self.used.iter().filter(|(_, r)| *r).map(|(n, _)| n).collect();
            if !required.is_empty() {
                doc["extensionsRequired"] = json!(required);
            }
        }
        if !self.encoded.is_empty() {
            doc["images"] = json!(layout.images);
            let (textures, samplers) = self.textures();
            doc["textures"] = textures;
            if let Some(s) = samplers {
                doc["samplers"] = s;
            }
        }
        doc
    }

    /// The binary chunk's bytes.
    #[must_use]
    pub fn bin(&self) -> Vec<u8> {
        self.layout().bin
    }

    /// The finished `.glb` with `roots` as the scene's root nodes.
    #[must_use]
    pub fn finish(self, roots: &[usize]) -> Vec<u8> {
        let layout = self.layout();
        crate::glb(&self.document(roots, &layout), &layout.bin)
    }
}

/// A PNG checkerboard, `cells × cells` squares of `cell` pixels, two sRGB colours (native builds:
/// the viewer's wasm links no image codecs).
#[cfg(not(target_arch = "wasm32"))]
#[must_use]
pub fn checker_png(cells: u32, cell: u32, a: [u8; 3], b: [u8; 3]) -> Vec<u8> {
    let size = cells * cell;
    png(image::RgbImage::from_fn(size, size, |x, y| image::Rgb(if (x / cell + y / cell).is_multiple_of(2) { a } else { b })).into())
}

/// An image as PNG bytes.
#[cfg(not(target_arch = "wasm32"))]
pub(crate) fn png(img: image::DynamicImage) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    // Writing a PNG to memory cannot fail for a valid image; an empty result would only drop the texture.
    let _ = img.write_to(&mut out, image::ImageFormat::Png);
    out.into_inner()
}
