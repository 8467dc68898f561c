// Lit, vertex-coloured meshes: a directional light plus a sky/ground hemisphere ambient.
// Colours are linear (gamma 2); the fragment shaders encode with sqrt into an Rgba8Unorm
// target (cheaper on CPU rasterizers than an sRGB target).

struct Globals {
    view_proj: mat4x4<f32>,
    // Unit direction towards the light (world), w: the diffuse strength.
    light_dir: vec4<f32>,
    // Hemisphere ambient: sky colour (normals up) and ground colour (normals down), w unused.
    sky: vec4<f32>,
    ground: vec4<f32>,
    // Ground checker colours (lit and encoded, as stored) and tile side (m, in x).
    ground_a: vec4<f32>,
    ground_b: vec4<f32>,
    ground_tile: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) model0: vec4<f32>,
    @location(4) model1: vec4<f32>,
    @location(5) model2: vec4<f32>,
    @location(6) model3: vec4<f32>,
    @location(7) tint: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
    @location(2) world: vec3<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let model = mat4x4<f32>(v.model0, v.model1, v.model2, v.model3);
    let world = model * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = globals.view_proj * world;
    out.normal = (model * vec4<f32>(v.normal, 0.0)).xyz;
    out.color = v.color * v.tint;
    out.world = world.xyz;
    return out;
}

fn shade(n: vec3<f32>, albedo: vec3<f32>) -> vec3<f32> {
    let diffuse = max(dot(n, globals.light_dir.xyz), 0.0);
    let ambient = mix(globals.ground.xyz, globals.sky.xyz, 0.5 + 0.5 * n.z);
    return albedo * (ambient + vec3<f32>(globals.light_dir.w) * diffuse);
}

@fragment
fn fs_main(f: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var n = normalize(f.normal);
    if (!front) {
        n = -n;
    }
    return vec4<f32>(sqrt(shade(n, f.color.rgb)), f.color.a);
}

// Box-filtered checker (0 or 1 per tile, blended to 0.5 where tiles get smaller than a
// pixel), so the far ground does not alias.
fn checker(p: vec2<f32>) -> f32 {
    let w = max(fwidth(p), vec2<f32>(1e-4));
    let a = abs(fract((p - 0.5 * w) * 0.5) - 0.5);
    let b = abs(fract((p + 0.5 * w) * 0.5) - 0.5);
    let i = 2.0 * (a - b) / w;
    return 0.5 - 0.5 * i.x * i.y;
}

struct GroundOut {
    @builtin(position) clip: vec4<f32>,
    // World xy in tiles.
    @location(0) tiles: vec2<f32>,
};

@vertex
fn vs_ground(v: VertexIn) -> GroundOut {
    var out: GroundOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    out.tiles = v.position.xy / globals.ground_tile.x;
    return out;
}

// The ground is flat, so its two lit, encoded colours come precomputed (ground_a, ground_b).
@fragment
fn fs_ground(f: GroundOut) -> @location(0) vec4<f32> {
    return vec4<f32>(mix(globals.ground_a.rgb, globals.ground_b.rgb, checker(f.tiles)), 1.0);
}
