// Obstacles: cuboids (buildings) and convex meshes, with exact distance queries.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "ctap/model/geometry.hpp"

namespace ctap {

// Half-space form {y : A y <= b} of a convex obstacle, rows of A of unit length.
struct Halfspaces {
  Eigen::Matrix<double, Eigen::Dynamic, 3> A;
  Eigen::VectorXd b;
};

// How an obstacle moves from where it is given (its place at t = 0): at a constant velocity, or
// along waypoints (offsets from that place at increasing times: linear between them, from no
// offset at t = 0, and still after the last).
struct ObstacleMotion {
  Vec3 velocity = Vec3::Zero();  // [m/s], when there are no waypoints
  std::vector<double> times;     // [s], increasing, > 0
  std::vector<Vec3> offsets;     // [m], one per time

  bool moves() const { return !times.empty() || !velocity.isZero(); }
  Vec3 offset(double t) const;       // at time t >= 0
  Vec3 velocity_at(double t) const;  // of the segment t is in (after a waypoint: the next one's)
  // Throws std::invalid_argument unless the times increase from > 0, one offset each, all finite.
  void validate() const;
};

class Obstacle {
 public:
  // A cuboid from the centre of its bottom face and its extent along x, y, z [m].
  static Obstacle cuboid(const Vec3& bottom_center, const Vec3& size);
  // A convex polyhedron from its vertices and triangular faces (any winding). Throws
  // std::invalid_argument when the faces do not bound a convex solid.
  static Obstacle convex_mesh(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> faces);

  bool is_cuboid() const { return mesh_ == nullptr; }
  // cuboid parameters, as given (so that a scenario writes back exactly as it was read); for a
  // mesh, its bounding box's
  Vec3 bottom_center() const {
    if (is_cuboid()) return bottom_center_;
    return {0.5 * (box_.lo.x() + box_.hi.x()), 0.5 * (box_.lo.y() + box_.hi.y()), box_.lo.z()};
  }
  Vec3 size() const { return is_cuboid() ? size_ : Vec3(box_.hi - box_.lo); }
  const Aabb& bounds() const { return box_; }
  const Halfspaces& halfspaces() const { return halfspaces_; }
  const std::vector<Vec3>& mesh_vertices() const;
  const std::vector<std::array<int, 3>>& mesh_faces() const;

  // Euclidean distance from a point / a segment to the solid (0 when touching or inside).
  double distance(const Vec3& p) const;
  double distance(const Vec3& a, const Vec3& b) const;

  // The same obstacle moved by `offset` (its motion kept).
  Obstacle translated(const Vec3& offset) const;

  // Its motion (none by default), and the same obstacle with another.
  const ObstacleMotion& motion() const { return motion_; }
  Obstacle moving(ObstacleMotion motion) const;
  // Where its motion has it at time t, as an obstacle that stays there.
  Obstacle at(double t) const;

 private:
  struct Mesh;
  Aabb box_;
  Vec3 bottom_center_ = Vec3::Zero(), size_ = Vec3::Zero();  // a cuboid's
  Halfspaces halfspaces_;
  std::shared_ptr<const Mesh> mesh_;
  ObstacleMotion motion_;
};

}  // namespace ctap
