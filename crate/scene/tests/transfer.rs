//! The worker's transfer buffer (a parsed scene sent to the page) and the splitting of big meshes.
#![allow(missing_docs, clippy::unwrap_used)]

use glam::Vec3;
use physcam_scene::{GlbBuilder, MAX_MESH_TRIANGLES, Mesh, Place, Scene, Shape, default_scene_glb, load, materials_glb};

fn same(a: &Scene, b: &Scene) {
    assert_eq!(a.meshes, b.meshes);
    assert_eq!(a.materials, b.materials);
    assert_eq!(a.textures, b.textures);
    assert_eq!(a.viewpoints, b.viewpoints);
    assert_eq!(a.warnings, b.warnings);
    assert_eq!(a.bounds, b.bounds);
}

#[test]
fn a_scene_survives_the_transfer_unchanged() {
    // The materials showcase has every map, texture transforms, samplers and a viewpoint; the
    // default scene has many meshes. Bit-exact: floats go through as their bytes.
    for glb in [materials_glb(), default_scene_glb()] {
        let scene = load(&glb).unwrap();
        let back = Scene::from_transfer(&scene.to_transfer()).unwrap();
        same(&scene, &back);
        assert_eq!(back.triangle_count(), scene.triangle_count());
    }
}

#[test]
fn a_damaged_transfer_is_refused_with_a_reason() {
    let bytes = load(&materials_glb()).unwrap().to_transfer();
    // Every cut is refused (never a panic, never a partial scene).
    for end in (0..bytes.len()).step_by(997) {
        let e = Scene::from_transfer(&bytes[..end]).unwrap_err().to_string();
        assert!(e.starts_with("the parsed scene cannot be read: "), "{e}");
    }
    let mut wrong = bytes.clone();
    wrong[0] = b'X';
    assert!(Scene::from_transfer(&wrong).unwrap_err().to_string().contains("does not start with PCS1"));
    // An index past the mesh's vertices: the first mesh's first index sits right after its vertices.
    let mut scene = load(&materials_glb()).unwrap();
    let n = scene.meshes[0].positions.len() as u32;
    scene.meshes[0].indices[0] = n;
    let e = Scene::from_transfer(&scene.to_transfer()).unwrap_err().to_string();
    assert!(e.contains("mesh 0's indices do not fit"), "{e}");
    scene.meshes[0].indices[0] = 0;
    scene.meshes[0].material = scene.materials.len();
    assert!(Scene::from_transfer(&scene.to_transfer()).unwrap_err().to_string().contains("which it does not hold"));
}

/// The triangles of `meshes` as position triples, in order.
fn triangles(meshes: &[Mesh]) -> Vec<[[f32; 3]; 3]> {
    meshes.iter().flat_map(|m| m.indices.chunks_exact(3).map(|t| [0, 1, 2].map(|k| m.positions[t[k] as usize]))).collect()
}

#[test]
fn splitting_keeps_every_triangle_in_order_and_only_the_vertices_used() {
    let mesh = load(&{
        let mut b = GlbBuilder::new();
        let m = b.material("grey", [0.5; 4], None);
        let knot = b.mesh("knot", &Shape::torus_knot(1.0, 0.2, 2.0, 3.0, 120, 9), m);
        let n = b.node("knot", Some(knot), Place::at(Vec3::ZERO), &[]);
        b.finish(&[n])
    })
    .unwrap()
    .meshes
    .remove(0);
    let whole = triangles(std::slice::from_ref(&mesh));
    for max in [1, 7, 100, 1000, whole.len() - 1, whole.len(), whole.len() + 5] {
        let pieces = mesh.clone().split(max);
        // ⌈T / max⌉ pieces, each full but the last; the same triangles in the same order (so the
        // same picture), and no vertex a piece does not use.
        assert_eq!(pieces.len(), whole.len().div_ceil(max), "max {max}");
        assert!(pieces.iter().all(|p| p.indices.len() / 3 <= max && p.material == mesh.material));
        assert_eq!(triangles(&pieces), whole, "max {max}");
        for p in &pieces {
            let mut used = vec![false; p.positions.len()];
            p.indices.iter().for_each(|&i| used[i as usize] = true);
            assert!(used.iter().all(|&u| u), "max {max}: a piece keeps a vertex it does not use");
            assert_eq!((p.normals.len(), p.uvs.len()), (p.positions.len(), p.positions.len()));
        }
    }
}

#[test]
fn a_loaded_mesh_is_never_larger_than_the_upload_piece() {
    // 2 × 400 × 200 = 160 000 triangles in one glTF mesh: loaded as two pieces.
    let mut b = GlbBuilder::new();
    let m = b.material("grey", [0.5; 4], None);
    let knot = b.mesh("knot", &Shape::torus_knot(1.0, 0.2, 2.0, 3.0, 400, 200), m);
    let n = b.node("knot", Some(knot), Place::at(Vec3::ZERO), &[]);
    let scene = load(&b.finish(&[n])).unwrap();
    assert_eq!(scene.triangle_count(), 160_000);
    assert_eq!(scene.meshes.len(), 160_000usize.div_ceil(MAX_MESH_TRIANGLES));
    assert!(scene.meshes.iter().all(|m| m.indices.len() / 3 <= MAX_MESH_TRIANGLES));
}
