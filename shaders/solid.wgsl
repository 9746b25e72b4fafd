// Instanced solids (cylinders, spheres, boxes) with directional + ambient lighting.
// Colours arrive linear and are encoded for the target here (globals.wgsl).

// `Globals`, `globals` and the colour helpers come from globals.wgsl.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

struct InstanceIn {
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) n0: vec4<f32>,
    @location(7) n1: vec4<f32>,
    @location(8) n2: vec4<f32>,
    @location(9) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn, i: InstanceIn) -> VertexOut {
    let model = mat4x4<f32>(i.m0, i.m1, i.m2, i.m3);
    let nmat = mat3x3<f32>(i.n0.xyz, i.n1.xyz, i.n2.xyz);
    let world = model * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = globals.view_proj * world;
    out.world = world.xyz;
    out.normal = normalize(nmat * v.normal);
    out.color = i.color;
    return out;
}

fn shade(world: vec3<f32>, normal: vec3<f32>, base: vec3<f32>) -> vec3<f32> {
    let n = normalize(normal);
    let l = normalize(globals.light_dir.xyz);
    let v = normalize(globals.eye.xyz - world);
    let h = normalize(l + v);
    // Back faces are culled: the normal faces the viewer.
    let diffuse = max(dot(n, l), 0.0);
    let fill = 0.25 * max(-dot(n, l), 0.0);
    // x^48 by squaring (a pow is costly on a software rasteriser).
    let s1 = max(dot(n, h), 0.0);
    let s2 = s1 * s1;
    let s4 = s2 * s2;
    let s8 = s4 * s4;
    let s16 = s8 * s8;
    let spec = s16 * s16 * s16 * 0.25;
    let ambient = globals.params.y;
    return base * (ambient + (1.0 - ambient) * (diffuse + fill)) + vec3<f32>(spec);
}

fn lit(in: VertexOut) -> vec4<f32> {
    let c = shade(in.world, in.normal, in.color.rgb);
    return vec4<f32>(linear_to_target(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0))), in.color.a);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return lit(in);
}

// An open mesh, drawn without culling: a back face is lit as seen from its side.
fn two_sided(in: VertexOut, front: bool) -> vec4<f32> {
    let n = select(-in.normal, in.normal, front);
    let c = shade(in.world, n, in.color.rgb);
    return vec4<f32>(linear_to_target(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0))), in.color.a);
}

@fragment
fn fs_two_sided(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return two_sided(in, front);
}

// With a section cut: the removed side discarded, and a back face seen through the cut
// (the inside of a solid) drawn as the cap, lit as the cutting plane facing the viewer.
@fragment
fn fs_section(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    if (clipped(in.world)) {
        discard;
    }
    if (front) {
        return lit(in);
    }
    let c = shade(in.world, globals.clip.xyz, 0.72 * in.color.rgb);
    return vec4<f32>(linear_to_target(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0))), in.color.a);
}

// An open mesh with a section cut: the removed side discarded, both sides lit as
// fs_two_sided (an open surface has no inside to cap).
@fragment
fn fs_section_open(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    if (clipped(in.world)) {
        discard;
    }
    return two_sided(in, front);
}

// Translucent solids with a section cut (their removed side discarded; no caps).
@fragment
fn fs_ghost_section(in: VertexOut) -> @location(0) vec4<f32> {
    if (clipped(in.world)) {
        discard;
    }
    return lit(in);
}

// Identification colours with a section cut (caps in the part's colour).
@fragment
fn fs_flat_section(in: VertexOut) -> @location(0) vec4<f32> {
    if (clipped(in.world)) {
        discard;
    }
    return vec4<f32>(srgb_to_target(in.color.rgb), 1.0);
}

// Unlit identification colours (sRGB-encoded already), for tests that segment a render.
@fragment
fn fs_flat(in: VertexOut) -> @location(0) vec4<f32> {
    return vec4<f32>(srgb_to_target(in.color.rgb), 1.0);
}
