// A built-in sample rig: a procedurally generated human head with five emotional
// morph targets, so the library can be tried and tested without any data files.
#pragma once

#include "blendmetric/rig/rig.h"

namespace blendmetric {

// MAKE_SAMPLE_FACE Builds a deterministic, procedurally generated head rig.
//
// The head is one triangle mesh (3,807 vertices, 7,542 triangles; quads and triangles
// in the polygon lists) built from a parametric grid of rings around a vertical axis,
// deformed by smooth analytic functions: skull, ears, jaw, brow ridges, eye sockets with
// upper and lower lids around an eye opening, nose, lips with a mouth slit between
// them, chin and a neck stump. The eye openings and the mouth are cuts along grid rows,
// so lids and lips have free edges and can close or open; with the neck opening the
// mesh has four boundary loops and is otherwise closed and manifold, with triangles
// counter-clockwise seen from outside. Triangles stay well shaped and free of
// self-intersections for all weights on the simplex.
//
// Conventions: the face looks along +z, y is up and x is to the viewer's right; units
// are decimetres (crown to chin about 2.3, 1.5 wide at the cheekbones). The neutral
// and every target are mirror symmetric about x = 0 (vertex i of the right half and
// its mirror are exact mirrors of each other).
//
// Outputs:
//   return  rig named "sample-face" with constraint kSimplex and the targets, in order,
//     "happy"     mouth corners up, out and back, cheeks raised, lower lids up,
//                 nasolabial folds deepened;
//     "angry"     brows down (inner ends most) and together, lids tightened, lips
//                 pressed and thinned;
//     "sad"       inner brows up, mouth corners down, upper lids drooping, lower lip out;
//     "surprised" brows up, lids wide open, jaw dropped about 10 degrees (the mouth
//                 opens about 2 cm);
//     "bored"     upper lids half closed, lower lip slack, mouth corners, cheeks and
//                 outer brows sagging.
//   Each target moves the face by a few millimetres to 2.4 cm and leaves the back of
//   the head and the neck stump in place.
//   The result is bit-for-bit identical on every call (no randomness) and takes about
//   10 ms to build in an optimised build. feature_region and landmarks are left empty.
Rig make_sample_face();

}  // namespace blendmetric
