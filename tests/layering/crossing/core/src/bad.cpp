// A deliberate crossing for the layering check's own test: core including the renderer.
#include "render/camera.h"
