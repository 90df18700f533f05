// The yardstick of `hdrtm bench`: a plain full-screen copy of an RGBA16F texture into an
// RGBA8 framebuffer.
uniform sampler2D u_source;
layout(location = 0) out vec4 o_color;

void main() { o_color = texelFetch(u_source, ivec2(gl_FragCoord.xy), 0); }
