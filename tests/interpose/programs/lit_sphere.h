/* The scene of lit_sphere.c, shared with the test that computes its fixed-function lighting on
 * the CPU: a sphere of one material under two directional lights whose diffuse colours (50 and
 * 3) sum far above 1, drawn as one point per pixel so that every pixel is the lighting equation
 * at its own vertex, with no interpolation between vertices. */
#ifndef HDRSHIM_TEST_LIT_SPHERE_H
#define HDRSHIM_TEST_LIT_SPHERE_H

enum { kLitSphereSize = 96 };                                   /* the window, square */
static const double kLitSphereRadius = 40.0;                    /* in pixels, centred */
static const float kSceneAmbient[4] = {0.2f, 0.2f, 0.2f, 1.0f}; /* GL's default */
static const float kMaterialAmbient[4] = {0.3f, 0.3f, 0.3f, 1.0f};
static const float kMaterialDiffuse[4] = {0.8f, 0.6f, 0.4f, 1.0f};
static const float kMaterialSpecular[4] = {0.5f, 0.5f, 0.5f, 1.0f};
static const float kMaterialEmission[4] = {0.01f, 0.02f, 0.03f, 1.0f};
static const float kShininess = 20.0f;
/* Directional lights (w = 0): light 0 from the upper right, light 1 from the left. */
static const float kLightPosition[2][4] = {{1.0f, 1.0f, 2.0f, 0.0f}, {-2.0f, -0.5f, 1.0f, 0.0f}};
static const float kLightAmbient[2][4] = {{0.5f, 0.5f, 0.5f, 1.0f}, {0.0f, 0.0f, 0.0f, 1.0f}};
static const float kLightDiffuse[2][4] = {{50.0f, 50.0f, 50.0f, 1.0f}, {3.0f, 3.0f, 3.0f, 1.0f}};
static const float kLightSpecular[2][4] = {{20.0f, 20.0f, 20.0f, 1.0f}, {0.0f, 0.0f, 0.0f, 1.0f}};

#endif
