//! # physcam-scene
//!
//! glTF 2.0 (`.glb`, and `.gltf` with embedded, data-URI or caller-supplied external buffers and
//! images) flattened into owned CPU meshes in world space, with the scene's bounds and a distance
//! query ([`Scene::distance`]) that drives the viscosity field (§4 of the paper).
//!
//! Loading never panics: a malformed or unsupported file is a [`SceneError`] naming what is wrong.

#[cfg(feature = "writer")]
mod builder;
#[cfg(feature = "writer")]
mod builder_to_scene;
mod bvh;
#[cfg(feature = "writer")]
mod default_scene;
mod load;
mod material;
#[cfg(feature = "writer")]
mod shape;
mod transfer;

// The materials scene and the PNG checkerboard encode PNGs: native only (no codecs in the wasm).
#[cfg(all(feature = "writer", not(target_arch = "wasm32")))]
mod materials_scene;

#[cfg(feature = "writer")]
pub use builder::GlbBuilder;
#[cfg(all(feature = "writer", not(target_arch = "wasm32")))]
pub use builder::checker_png;
pub use bvh::Bvh;
#[cfg(feature = "writer")]
pub use default_scene::{GRASS_PNG, default_scene, default_scene_glb, grass_decoder, grass_texture};
pub use load::{EncodedImage, ImageDecoder, encoded_images, external_uris, image_skipped, load, load_decoded, load_with};
pub use material::{AlphaMode, Material, Sampler, TextureRef, Wrap};
#[cfg(all(feature = "writer", not(target_arch = "wasm32")))]
pub use materials_scene::{materials_glb, rgba_png};
#[cfg(feature = "writer")]
pub use shape::{Place, Shape};
pub use transfer::TransferSource;

/// The name the viewer gives its default scene (a take records it; camsim replays such a take
/// against the built-in scene without being given the file).
pub const DEFAULT_SCENE_NAME: &str = "default scene";

use glam::{DVec3, Vec3};
use std::fmt;

/// The farthest a vertex may lie from the origin along any axis, m. Beyond it a scene's diagonal
/// (and the squares the renderer and the camera's home need) would overflow in f32.
pub const MAX_EXTENT_M: f32 = 1e9;

/// An axis-aligned box, metres, world frame.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bounds {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Default for Bounds {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Bounds {
    /// The empty box (min > max), which any point extends.
    pub const EMPTY: Self = Self { min: Vec3::splat(f32::INFINITY), max: Vec3::splat(f32::NEG_INFINITY) };

    /// Extends the box to hold `p`.
    pub fn add(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// Whether nothing was added.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    /// Centre point.
    #[must_use]
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Length of the diagonal, m (0 when empty).
    #[must_use]
    pub fn diagonal(&self) -> f32 {
        if self.is_empty() { 0.0 } else { (self.max - self.min).length() }
    }
}

/// An RGBA8 image as stored (sRGB for colour, linear for data maps), row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 4` bytes.
    pub rgba: Vec<u8>,
}

impl Texture {
    /// The full mipmap chain (this image, then halvings down to 1×1), 2×2 box-filtered, all levels
    /// concatenated: the layout `wgpu`'s `create_texture_with_data` takes. Returns the level count.
    #[must_use]
    pub fn mip_chain(&self) -> (u32, Vec<u8>) {
        let mut out = self.rgba.clone();
        let (mut w, mut h) = (self.width as usize, self.height as usize);
        let mut level = self.rgba.clone();
        let mut levels = 1;
        while w > 1 || h > 1 {
            let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
            let mut next = vec![0u8; nw * nh * 4];
            for y in 0..nh {
                for x in 0..nw {
                    for c in 0..4 {
                        let mut sum = 0u32;
                        for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                            let (sx, sy) = ((2 * x + dx).min(w - 1), (2 * y + dy).min(h - 1));
                            sum += u32::from(level[(sy * w + sx) * 4 + c]);
                        }
                        next[(y * nw + x) * 4 + c] = ((sum + 2) / 4) as u8;
                    }
                }
            }
            out.extend_from_slice(&next);
            level = next;
            (w, h) = (nw, nh);
            levels += 1;
        }
        (levels, out)
    }
}

/// The most triangles one mesh keeps after loading: larger ones are cut into pieces of at most this
/// many, so that the viewer can upload a big scene a piece per frame.
pub const MAX_MESH_TRIANGLES: usize = 1 << 17;

/// One triangle list in world space with one material.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions, m, world frame (node transforms applied).
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals, world frame.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates (zero when the file has none).
    pub uvs: Vec<[f32; 2]>,
    /// Triangle indices into the vertex arrays.
    pub indices: Vec<u32>,
    /// Index into [`Scene::materials`].
    pub material: usize,
}

impl Mesh {
    /// The mesh cut into pieces of at most `max_triangles` triangles, in order, each with only the
    /// vertices its triangles use (the whole mesh when it is small enough).
    #[must_use]
    pub fn split(self, max_triangles: usize) -> Vec<Mesh> {
        let max_triangles = max_triangles.max(1);
        if self.indices.len() / 3 <= max_triangles {
            return vec![self];
        }
        // Where each old vertex went in the current piece (u32::MAX: not in it yet).
        let mut slot = vec![u32::MAX; self.positions.len()];
        let mut pieces = Vec::new();
        for chunk in self.indices.chunks(max_triangles * 3) {
            let mut piece = Mesh { material: self.material, ..Mesh::default() };
            for &old in chunk {
                let o = old as usize;
                if slot[o] == u32::MAX {
                    slot[o] = piece.positions.len() as u32;
                    piece.positions.push(self.positions[o]);
                    piece.normals.push(self.normals[o]);
                    piece.uvs.push(self.uvs[o]);
                }
                piece.indices.push(slot[o]);
            }
            chunk.iter().for_each(|&old| slot[old as usize] = u32::MAX);
            pieces.push(piece);
        }
        pieces
    }
}

/// A named place to look from: a glTF camera node (the file's author chose it).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Viewpoint {
    /// The node's or camera's name (`viewpoint N` when it has none).
    pub name: String,
    /// Where it is, world m.
    pub position: Vec3,
    /// Its orientation (body → world; it looks along body −z, as glTF cameras do).
    pub rotation: glam::Quat,
}

/// A loaded scene.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// The file's camera nodes, in document order: the first is where the view starts.
    pub viewpoints: Vec<Viewpoint>,
    /// Meshes in world space.
    pub meshes: Vec<Mesh>,
    /// Materials; index 0 always exists (the default material).
    pub materials: Vec<Material>,
    /// Decoded textures.
    pub textures: Vec<Texture>,
    /// Bounds of all vertices.
    pub bounds: Bounds,
    /// Triangles for distance queries, built on the first query: most loads never need it (the
    /// viscosity field is off in most presets), and it is a large part of a big file's load.
    bvh: std::sync::OnceLock<Bvh>,
    /// Problems that did not stop the load (an image that failed to decode, a skipped primitive).
    pub warnings: Vec<String>,
}

impl Scene {
    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.meshes.iter().map(|m| m.indices.len() / 3).sum()
    }

    /// Bytes the scene's meshes and textures hold (the BVH's, once built, too).
    #[must_use]
    pub fn memory_bytes(&self) -> usize {
        let meshes: usize = self.meshes.iter().map(|m| m.positions.len() * 32 + m.indices.len() * 4).sum();
        let textures: usize = self.textures.iter().map(|t| t.rgba.len()).sum();
        meshes + textures + self.bvh.get().map_or(0, Bvh::memory_bytes)
    }

    /// Distance in metres from `point` to the nearest triangle (infinity for an empty scene).
    #[must_use]
    pub fn distance(&self, point: Vec3) -> f32 {
        self.bvh().distance(point)
    }

    /// The triangles' BVH, built now if no query has built it yet.
    pub fn bvh(&self) -> &Bvh {
        self.bvh.get_or_init(|| {
            let mut tris = Vec::with_capacity(self.triangle_count());
            for m in &self.meshes {
                for t in m.indices.chunks_exact(3) {
                    tris.push([0, 1, 2].map(|k| Vec3::from(m.positions[t[k] as usize])));
                }
            }
            Bvh::build(tris)
        })
    }

    /// A viewpoint that sees the whole scene: position and the point to look at. From the front
    /// (+z side), raised, at a distance that fits the bounding sphere in a `fov_y` (radians) view.
    #[must_use]
    pub fn overview(&self, fov_y: f32) -> (Vec3, Vec3) {
        if self.bounds.is_empty() {
            return (Vec3::new(0.0, 1.6, 5.0), Vec3::ZERO);
        }
        let c = self.bounds.center();
        let r = (self.bounds.diagonal() * 0.5).max(1e-3);
        let d = r / (fov_y * 0.5).sin().max(0.05);
        (c + Vec3::new(0.0, 0.35, 1.0).normalize() * d, c)
    }
}

impl physcam_dynamics::DistanceField for Scene {
    fn distance(&self, point: DVec3) -> f64 {
        f64::from(self.bvh().distance(point.as_vec3()))
    }

    /// The lowest point of the scene, where the renderer draws the ground grid.
    fn ground(&self) -> Option<f64> {
        (!self.bounds.is_empty()).then(|| f64::from(self.bounds.min.y))
    }
}

/// Why a scene could not be loaded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError(pub String);

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SceneError {}

/// A `.glb` of a glTF document and its binary chunk (both padded to 4 bytes).
#[must_use]
pub fn glb(doc: &serde_json::Value, bin: &[u8]) -> Vec<u8> {
    let mut json = doc.to_string().into_bytes();
    json.resize(json.len().next_multiple_of(4), b' ');
    let mut bin = bin.to_vec();
    bin.resize(bin.len().next_multiple_of(4), 0);
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
