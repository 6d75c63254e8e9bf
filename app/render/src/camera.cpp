#include "blendmetric/render/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace blendmetric::render {

glm::vec3 Camera::eye() const {
  const glm::vec3 dir(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                      std::cos(pitch) * std::cos(yaw));
  return target + distance * dir;
}

glm::mat4 Camera::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }

glm::mat4 Camera::projection(float aspect) const {
  const float near_plane = std::max(distance - 2.0f * scene_radius, 0.02f * distance);
  const float far_plane = distance + 2.0f * scene_radius;
  if (orthographic) {
    const float half_h = distance * std::tan(0.5f * fov_y), half_w = half_h * aspect;
    return glm::ortho(-half_w, half_w, -half_h, half_h, near_plane, far_plane);
  }
  return glm::perspective(fov_y, aspect, near_plane, far_plane);
}

void expression_bounds(const Rig& rig, glm::vec3& lo, glm::vec3& hi) {
  const std::vector<int> region = feature_vertices(rig);
  lo = glm::vec3(INFINITY);
  hi = glm::vec3(-INFINITY);
  const bool box = rig.constraint == WeightConstraint::kBox;
  for (int v : region) {
    for (int c = 0; c < 3; ++c) {
      double up = 0, down = 0;
      const Eigen::Index row = 3 * static_cast<Eigen::Index>(v) + c;
      for (Eigen::Index k = 0; k < rig.deltas.cols(); ++k) {
        const double d = rig.deltas(row, k);
        if (box) {
          up += std::max(d, 0.0);
          down += std::min(d, 0.0);
        } else {
          up = std::max(up, d);
          down = std::min(down, d);
        }
      }
      const double p = rig.neutral.vertices(v, c);
      lo[c] = std::min(lo[c], static_cast<float>(p + down));
      hi[c] = std::max(hi[c], static_cast<float>(p + up));
    }
  }
  if (region.empty()) lo = hi = glm::vec3(0.0f);
}

Camera front_view(const glm::vec3& lo, const glm::vec3& hi, float aspect) {
  Camera cam;
  cam.target = 0.5f * (lo + hi);
  const glm::vec3 half = 0.5f * (hi - lo);
  cam.scene_radius = std::max(glm::length(half), 1e-6f);
  const float t = std::tan(0.5f * cam.fov_y);
  const float fit = std::max(half.y / t, half.x / (t * std::max(aspect, 1e-3f)));
  cam.distance = 1.06f * std::max(fit, 1e-6f) + half.z;
  return cam;
}

Camera side_view(const glm::vec3& lo, const glm::vec3& hi, float aspect) {
  // The front view of the bounds turned a quarter about y, then looked at from +x.
  Camera cam = front_view(glm::vec3(lo.z, lo.y, lo.x), glm::vec3(hi.z, hi.y, hi.x), aspect);
  cam.target = 0.5f * (lo + hi);
  cam.yaw = 1.5707963f;
  return cam;
}

void widen_to_head(const Mesh& mesh, glm::vec3& lo, glm::vec3& hi) {
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    const float y = static_cast<float>(mesh.vertices(v, 1));
    if (y < lo.y || y > hi.y) continue;
    for (int c : {0, 2}) {
      const float p = static_cast<float>(mesh.vertices(v, c));
      lo[c] = std::min(lo[c], p);
      hi[c] = std::max(hi[c], p);
    }
  }
}

Camera front_view(const Rig& rig, float aspect) {
  glm::vec3 lo, hi;
  expression_bounds(rig, lo, hi);
  return front_view(lo, hi, aspect);
}

void orbit(Camera& camera, float dx, float dy) {
  camera.yaw -= dx;
  camera.pitch = std::clamp(camera.pitch + dy, -1.45f, 1.45f);
}

void pan(Camera& camera, float fx, float fy) {
  const glm::mat4 v = camera.view();
  const glm::vec3 right(v[0][0], v[1][0], v[2][0]);
  const glm::vec3 up(v[0][1], v[1][1], v[2][1]);
  const float height = 2.0f * camera.distance * std::tan(0.5f * camera.fov_y);
  camera.target += (-fx * right + fy * up) * height;
}

void zoom(Camera& camera, float factor) {
  camera.distance = std::clamp(camera.distance * factor, 1e-3f * camera.scene_radius,
                               50.0f * camera.scene_radius);
}

}  // namespace blendmetric::render
