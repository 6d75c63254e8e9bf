// A perspective orbit camera. front_view() frames every expression of a rig the same
// way (stimuli must differ only by expression); the Studio orbits, pans and zooms it.
#pragma once

#include <glm/glm.hpp>

#include "blendmetric/rig/rig.h"

namespace blendmetric::render {

struct Camera {
  glm::vec3 target{0.0f};     // the point looked at (rig units)
  float distance = 1.0f;      // eye to target (rig units)
  float yaw = 0.0f;           // radians about +y; 0 looks at the face from +z
  float pitch = 0.0f;         // radians, positive looks from above
  float fov_y = 0.38f;        // vertical field of view, radians (~22 degrees, a portrait lens)
  float scene_radius = 1.0f;  // bounds the clip planes
  // Orthographic: parallel projection showing, at any distance, the height the
  // perspective view shows at the target (2 * distance * tan(fov_y / 2)).
  bool orthographic = false;

  bool operator==(const Camera&) const = default;

  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
};

// Bounds of every face the rig can make over its feature region (all vertices when it
// has none): per coordinate, the neutral plus the extreme sum of target deltas the
// weight constraint allows (single targets for simplex, all same-signed deltas for box).
void expression_bounds(const Rig& rig, glm::vec3& lo, glm::vec3& hi);

// The front view of a rig: looks along -z at the centre of expression_bounds(), far
// enough that the bounds' front face fits a viewport of `aspect` (width/height) with a
// 6% margin. Depends on the rig and aspect only, never on the weights.
Camera front_view(const Rig& rig, float aspect);
Camera front_view(const glm::vec3& lo, const glm::vec3& hi, float aspect);
// The side view of the same bounds: looks along -x (from the face's +x side) at their
// centre, framing their y-z extent at `aspect` with the same margin.
Camera side_view(const glm::vec3& lo, const glm::vec3& hi, float aspect);

// Widens bounds (lo, hi) in x and z to every vertex of `mesh` whose y lies within
// [lo.y, hi.y]: the ears and the side of the head beside a face's feature region, which
// the Studio's views keep in frame.
void widen_to_head(const Mesh& mesh, glm::vec3& lo, glm::vec3& hi);

// Interaction: orbit by (dx, dy) radians (pitch clamped short of the poles), pan by a
// fraction (fx, fy) of the viewport height, zoom by `factor` (< 1 moves closer).
void orbit(Camera& camera, float dx, float dy);
void pan(Camera& camera, float fx, float fy);
void zoom(Camera& camera, float factor);

}  // namespace blendmetric::render
