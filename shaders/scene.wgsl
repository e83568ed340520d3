// Scene meshes (after common.wgsl): base colour (factor × texture), ambient + one directional light, distance fog,
// and a tint where the viscosity field acts (surfaces within the field's reach of the camera).

struct Material {
    base_color: vec4<f32>,
    // x: 1 when a base colour texture is bound.
    flags: vec4<f32>,
};

@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var base_texture: texture_2d<f32>;
@group(1) @binding(2) var base_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.uv = v.uv;
    return out;
}

fn finish(color: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(to_target(color), 1.0);
}

fn shade(world: vec3<f32>, albedo: vec3<f32>, normal_in: vec3<f32>) -> vec3<f32> {
    var n = normalize(normal_in);
    let to_eye = globals.eye.xyz - world;
    // Light both faces: thin walls and open meshes are common in glTF files.
    if (dot(n, to_eye) < 0.0) {
        n = -n;
    }
    let diffuse = max(dot(n, normalize(globals.light.xyz)), 0.0);
    var color = albedo * (globals.light.w + (1.0 - globals.light.w) * diffuse);
    let d = length(to_eye);
    if (globals.field.z > 0.0) {
        let near = globals.field.x;
        let far = globals.field.y;
        let s = clamp((log(far) - log(max(d, 1e-6))) / (log(far) - log(near)), 0.0, 1.0);
        let w = s * s * (3.0 - 2.0 * s);
        color = mix(color, vec3<f32>(0.25, 0.55, 1.0), w * globals.field.z * 0.5);
    }
    let fog = 1.0 - exp(-d / max(globals.field.w, 1e-6));
    return mix(color, sky_color(normalize(-to_eye)), clamp(fog, 0.0, 0.85));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var albedo = material.base_color;
    if (material.flags.x > 0.5) {
        albedo = albedo * textureSample(base_texture, base_sampler, in.uv);
    }
    return finish(shade(in.world, albedo.rgb, in.normal));
}
