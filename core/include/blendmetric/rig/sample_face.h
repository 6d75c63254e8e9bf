// A built-in sample rig: a procedurally generated human head with five emotional
// morph targets, so the library can be tried and tested without any data files.
#pragma once

#include "blendmetric/rig/rig.h"

namespace blendmetric {

// MAKE_SAMPLE_FACE Builds a deterministic, procedurally generated head rig.
//
// The head is one triangle mesh (about 3,500 vertices) built from a parametric grid of
// rings around a vertical axis, deformed by smooth analytic functions: skull and jaw,
// brow ridges, eye sockets with upper and lower lids around an eye opening, nose, lips
// with a mouth slit between them, chin and a neck stump. The eye openings and the
// mouth are cuts along grid lines, so lids and lips have free edges and can close or
// open; with the neck opening the mesh has four boundary loops and is otherwise closed
// and manifold, with triangles counter-clockwise seen from outside.
//
// Conventions: the face looks along +z, y is up and x is to the viewer's right; units
// are decimetres (the head is about 2.4 units from crown to chin, 1.5 wide). The neutral
// and every target are mirror symmetric about x = 0 (vertex i of the right half and
// its mirror are exact mirrors of each other).
//
// Outputs:
//   return  rig named "sample-face" with constraint kSimplex and the targets, in order,
//     "happy"     mouth corners up and back, cheeks raised, lower lids up;
//     "angry"     brows down and together, lids tightened, lips pressed;
//     "sad"       inner brows up, mouth corners down, upper lids drooping;
//     "surprised" brows up, lids wide open, jaw dropped (the mouth opens);
//     "bored"     upper lids half closed, mouth slack, cheeks and brows sagging.
//   The result is bit-for-bit identical on every call (no randomness) and takes a few
//   milliseconds to build. feature_region and landmarks are left empty.
Rig make_sample_face();

}  // namespace blendmetric
