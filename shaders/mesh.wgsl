// Per-vertex coloured meshes: the workspace ring (semi-transparent), the section plane and
// the ground grid. A vertex with a zero normal is unlit.

// `Globals` and `globals` come from globals.wgsl.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.color = v.color;
    return out;
}

// params.z = 1: the target is an sRGB format and encodes by itself.
fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    if (globals.params.z > 0.5) {
        return c;
    }
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var c = in.color.rgb;
    if (dot(in.normal, in.normal) > 0.25) {
        let n = normalize(in.normal);
        let l = normalize(globals.light_dir.xyz);
        let v = normalize(globals.eye.xyz - in.world);
        let nv = select(-n, n, dot(n, v) >= 0.0);
        let diffuse = max(dot(nv, l), 0.0);
        c = c * (0.55 + 0.45 * diffuse);
    }
    return vec4<f32>(linear_to_srgb(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0))), in.color.a);
}
