/* cmake/Multilib.cmake: does gcc -m32 link what the 32-bit shim and its test programs need? */
#include <EGL/egl.h>
#include <GL/osmesa.h>
#include <X11/Xlib.h>

int main(void) {
  return eglGetDisplay(EGL_DEFAULT_DISPLAY) == 0 && OSMesaGetCurrentContext() == 0 &&
         XOpenDisplay(0) == 0;
}
