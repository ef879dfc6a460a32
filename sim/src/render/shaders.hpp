#pragma once
/// @file
/// Private to the renderer: the GLSL 3.30 sources of its two programs.

namespace mrqp::render {

/// Shared by the colour and the shadow passes: world position and normal.
inline constexpr const char* kSceneVertexShader = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uModel;
uniform mat3 uNormalMatrix;
uniform mat4 uViewProjection;
out vec3 vWorld;
out vec3 vNormal;
void main() {
  vec4 world = uModel * vec4(aPosition, 1.0);
  vWorld = world.xyz;
  vNormal = uNormalMatrix * aNormal;
  gl_Position = uViewProjection * world;
}
)";

/// The lit fragment shader, compiled in variants by prefixing defines (llvmpipe runs both
/// sides of every branch, so unused features must be compiled out, not skipped):
/// GROUND (checker, grid and fade into the background), SHADOWS (key light shadow map).
/// Lighting: hemispheric ambient, a key light with a little Blinn-Phong specular and an
/// unshadowed fill light, all per pixel.
inline constexpr const char* kLitFragmentShader = R"(
in vec3 vWorld;
in vec3 vNormal;
uniform vec4 uColor;
uniform vec3 uEye;
uniform vec3 uKeyDirection;
uniform vec3 uFillDirection;
uniform vec4 uBackground;
uniform vec2 uGroundCentre;
uniform vec2 uGroundFade;
uniform float uGridSpacing;
uniform mat4 uLightViewProjection;
uniform sampler2DShadow uShadowMap;
uniform float uShadowTexel;
out vec4 fragColor;

float keyVisibility(vec3 n) {
#ifdef SHADOWS
  // Offsetting along the normal keeps lit surfaces from shadowing themselves (acne).
  vec4 p = uLightViewProjection * vec4(vWorld + n * 0.006, 1.0);
  vec3 c = p.xyz / p.w * 0.5 + 0.5;
  // Receivers beyond the casters' far plane compare as being on it.
  c.z = min(c.z - 0.0005, 1.0);
  // 3 x 3 bilinear comparisons: a soft edge about three texels wide.
  float sum = 0.0;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      sum += texture(uShadowMap, vec3(c.xy + vec2(i, j) * uShadowTexel, c.z));
    }
  }
  return sum / 9.0;
#else
  return 1.0;
#endif
}

void main() {
  vec3 n = normalize(vNormal);
  if (!gl_FrontFacing) n = -n;
  vec3 base = uColor.rgb;
#ifdef GROUND
  vec2 cell = vWorld.xy / uGridSpacing;
  vec2 w = max(fwidth(cell), vec2(1e-6));
  float checker = mod(floor(cell.x) + floor(cell.y), 2.0);
  // The checker fades out where a cell is under a few pixels, so it never shimmers.
  float checkerWeight = clamp(2.0 - 8.0 * max(w.x, w.y), 0.0, 1.0);
  base *= 1.0 - 0.035 * checker * checkerWeight;
  // Distance to the nearest grid line in pixels gives an antialiased line 1.5 px wide.
  vec2 d = abs(fract(cell + 0.5) - 0.5) / w;
  float line = 1.0 - clamp(min(d.x, d.y) - 0.25, 0.0, 1.0);
  line *= clamp(1.6 - 3.0 * max(w.x, w.y), 0.0, 1.0);
  base = mix(base, base * 0.80, line);
  float fade = smoothstep(uGroundFade.x, uGroundFade.y, distance(vWorld.xy, uGroundCentre));
#else
  const float fade = 0.0;
#endif
  vec3 v = normalize(uEye - vWorld);
  float nk = dot(n, uKeyDirection);
  float visible = keyVisibility(n);
#ifdef GROUND
  // The floor is lit evenly; only the shadows shade it.
  vec3 colour = base * mix(0.68, 1.0, visible);
#else
  float ambient = mix(0.18, 0.36, 0.5 + 0.5 * n.z);
  float key = max(nk, 0.0) * visible;
  float fill = max(dot(n, uFillDirection), 0.0);
  vec3 h = normalize(uKeyDirection + v);
  float spec = 0.2 * pow(max(dot(n, h), 0.0), 40.0) * visible * step(0.0, nk);
  // Lit in linear light: model colours are sRGB-like, and shading them directly would
  // darken the half-lit faces into mud.
  vec3 linear = pow(base, vec3(2.2)) * (ambient + 0.66 * key + 0.16 * fill) + vec3(spec);
  vec3 colour = pow(linear, vec3(1.0 / 2.2));
#endif
  colour = mix(colour, uBackground.rgb, fade);
  fragColor = vec4(colour, mix(uColor.a, uBackground.a, fade));
}
)";

/// Flat colour (overlays on the ground).
inline constexpr const char* kFlatFragmentShader = R"(#version 330 core
uniform vec4 uColor;
out vec4 fragColor;
void main() { fragColor = uColor; }
)";

/// Depth only, for the shadow map.
inline constexpr const char* kDepthFragmentShader = R"(#version 330 core
void main() {}
)";

}  // namespace mrqp::render
