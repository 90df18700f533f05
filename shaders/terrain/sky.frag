// The background: sky and sun disc in linear radiance (cd/m², RGB), per pixel from the
// camera's rotation and projection. Drawn first, or last with depth test LEQUAL at the far
// plane, into a float or the default framebuffer.
#include "sky.glsl"
uniform mat4 u_inverse_view_projection;  // inverse(projection × view without translation)
uniform vec4 u_viewport;                 // x, y, width, height in pixels
uniform float u_near_ndc_z;              // -1 (GL's default depth range), 1 for reversed Z
layout(location = 0) out vec4 o_radiance;

void main() {
  // The pixel centre's point on the near plane; the camera is at the origin of this frame.
  vec2 ndc = 2.0 * (gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw - 1.0;
  vec4 p = u_inverse_view_projection * vec4(ndc, u_near_ndc_z, 1.0);
  vec3 d = normalize(p.xyz / p.w);
  o_radiance = vec4(sky_and_sun_radiance(d), 1.0);
}
