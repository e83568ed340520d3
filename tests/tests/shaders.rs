//! Every shader in `shaders/` parses and validates with naga, so CI needs no GPU. `common.wgsl` is
//! prepended to each, as the renderer does.
#![allow(missing_docs, clippy::unwrap_used)]

use naga::valid::{Capabilities, ValidationFlags, Validator};

#[test]
fn every_shader_validates() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../shaders");
    let common = std::fs::read_to_string(format!("{dir}/common.wgsl")).unwrap();
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "wgsl") || path.ends_with("common.wgsl") {
            continue;
        }
        let source = common.clone() + &std::fs::read_to_string(&path).unwrap();
        let module = naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        // WebGL2 is the weakest target: validate without extra capabilities.
        Validator::new(ValidationFlags::all(), Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        let also: &[&str] = match path.file_name().and_then(|n| n.to_str()) {
            Some("scene.wgsl") => &["fs_opaque"],
            Some("sky.wgsl") => &["fs_behind"],
            _ => &[],
        };
        for ep in ["vs_main", "fs_main"].iter().chain(also) {
            assert!(module.entry_points.iter().any(|e| e.name == *ep), "{}: no {ep}", path.display());
        }
        count += 1;
    }
    assert!(count >= 2, "found {count} shaders");
}

#[path = "../../crate/viewer/webgl2_glsl.rs"]
#[allow(dead_code)]
mod webgl2_glsl;

/// The WebGL2 build hands wgpu these shaders as GLSL written by `crate/viewer/build.rs`
/// (`webgl2_glsl.rs`), one passthrough module per entry point, instead of WGSL. The reference is
/// what wgpu's GL backend makes of the WGSL on WebGL2: the module parsed from the WGSL, validated,
/// cut to the pipeline stage's entry point by `naga::back::pipeline_constants::process_overrides`,
/// and written with the options `wgpu-hal`'s `create_pipeline_layout` gives naga — spelled out here
/// rather than taken from `webgl2_glsl.rs`, and with the flags that depend on the context's
/// extensions both ways. The prebuilt source must be that GLSL after its header, and the header
/// must name every uniform block and texture the entry point uses at the WGSL's group and
/// binding, each texture with its sampler's, and every vertex input's location.
#[test]
fn prebuilt_glsl_is_wgpus_glsl_for_the_wgsl() {
    use naga::back::{glsl, pipeline_constants};
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let read = |p: &str| std::fs::read_to_string(format!("{root}/{p}")).unwrap();
    let shaders = [
        ("scene", read("shaders/common.wgsl") + &read("shaders/scene.wgsl")),
        ("sky", read("shaders/common.wgsl") + &read("shaders/sky.wgsl")),
        ("egui", read("patches/egui-wgpu/src/egui.wgsl")),
    ];
    let unchecked = naga::proc::BoundsCheckPolicy::Unchecked;
    let policies = naga::proc::BoundsCheckPolicies { index: unchecked, buffer: unchecked, image_load: unchecked, binding_array: unchecked };
    // wgpu-hal's GL backend for one pipeline stage of `module`, with `extra` writer flags.
    let wgpu_glsl = |module: &naga::Module, stage: naga::ShaderStage, entry: &str, extra: glsl::WriterFlags| -> String {
        let info = Validator::new(ValidationFlags::all(), Capabilities::empty()).validate(module).unwrap();
        let (module, info) = pipeline_constants::process_overrides(module, &info, Some((stage, entry)), &Default::default()).unwrap();
        let options = glsl::Options {
            version: glsl::Version::Embedded { version: 300, is_webgl: true },
            writer_flags: glsl::WriterFlags::ADJUST_COORDINATE_SPACE | glsl::WriterFlags::FORCE_POINT_SIZE | extra,
            binding_map: Default::default(),
            zero_initialize_workgroup_memory: true,
        };
        let pipeline = glsl::PipelineOptions { shader_stage: stage, entry_point: entry.to_owned(), multiview: None };
        let mut out = String::new();
        glsl::Writer::new(&mut out, &module, &info, &options, &pipeline, policies).unwrap().write().unwrap();
        out
    };
    let mut textures = 0;
    for (name, source) in &shaders {
        let parsed = naga::front::wgsl::parse_str(source).unwrap();
        let info = Validator::new(ValidationFlags::all(), Capabilities::empty()).validate(&parsed).unwrap();
        assert!(parsed.entry_points.len() > 1, "{name}: the cut is only worth testing with several entry points");
        for (index, ep) in parsed.entry_points.iter().enumerate() {
            // As build.rs makes it.
            let prebuilt = webgl2_glsl::passthrough_source(&webgl2_glsl::entry_point_module(&parsed, ep)).unwrap();
            let at = prebuilt.find("#version").unwrap();
            let (header, body) = prebuilt.split_at(at);
            let reference = wgpu_glsl(&parsed, ep.stage, &ep.name, glsl::WriterFlags::empty());
            assert_eq!(body, reference, "{name}: {} differs from wgpu's GLSL", ep.name);
            for extra in [glsl::WriterFlags::TEXTURE_SHADOW_LOD, glsl::WriterFlags::DRAW_PARAMETERS] {
                assert_eq!(wgpu_glsl(&parsed, ep.stage, &ep.name, extra), reference, "{name}: {} depends on {extra:?}", ep.name);
            }
            let lines: Vec<Vec<&str>> =
                header.lines().filter_map(|l| l.strip_prefix("// reflection ")).map(|l| l.split_whitespace().collect()).collect();
            let used = info.get_entry_point(index);
            let has = |kind: &str, group: u32, binding: u32, at: usize| {
                lines.iter().any(|w| {
                    w[0] == kind && w.get(at) == Some(&group.to_string().as_str()) && w.get(at + 1) == Some(&binding.to_string().as_str())
                })
            };
            for (handle, var) in parsed.global_variables.iter() {
                let Some(b) = var.binding.as_ref().filter(|_| !used[handle].is_empty()) else { continue };
                match parsed.types[var.ty].inner {
                    naga::TypeInner::Image { .. } => {
                        assert!(has("texture", b.group, b.binding, 2), "{name}: {}: no texture line for {:?}", ep.name, var.name);
                        textures += 1;
                    }
                    naga::TypeInner::Sampler { .. } => {
                        assert!(has("texture", b.group, b.binding, 4), "{name}: {}: no texture has sampler {:?}", ep.name, var.name);
                    }
                    _ if var.space == naga::AddressSpace::Uniform => {
                        assert!(has("uniform", b.group, b.binding, 2), "{name}: {}: no uniform line for {:?}", ep.name, var.name);
                    }
                    _ => panic!("{name}: {}: {:?} cannot be bound on WebGL2", ep.name, var.name),
                }
            }
            // The vertex inputs' locations, from the entry point's arguments (structs flattened).
            let mut inputs = Vec::new();
            for arg in &ep.function.arguments {
                let mut push = |binding: &Option<naga::Binding>| {
                    if let Some(naga::Binding::Location { location, .. }) = binding {
                        inputs.push(location.to_string());
                    }
                };
                push(&arg.binding);
                if let naga::TypeInner::Struct { members, .. } = &parsed.types[arg.ty].inner {
                    members.iter().for_each(|m| push(&m.binding));
                }
            }
            // Each is in the GLSL (`layout(location = N) in`, which GLSL ES 3.00 has for vertex
            // inputs) or bound by name from the header.
            let mut bound: Vec<String> = lines.iter().filter(|w| w[0] == "varying").map(|w| w[2].to_owned()).collect();
            if ep.stage == naga::ShaderStage::Vertex {
                bound.extend(
                    body.lines().filter_map(|l| l.strip_prefix("layout(location = ")?.split_once(") in ").map(|(n, _)| n.to_owned())),
                );
                bound.sort();
                inputs.sort();
                assert_eq!(bound, inputs, "{name}: {}: the vertex inputs' locations", ep.name);
            } else {
                assert!(bound.is_empty(), "{name}: {}: WebGL2 binds no fragment outputs by name", ep.name);
            }
        }
    }
    assert!(textures >= 6, "the scene's maps and egui's texture: {textures}");
}
