#include "ctap/model/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include <fcl/narrowphase/distance.h>
#include <Eigen/Geometry>

namespace ctap {

struct Obstacle::Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
  std::shared_ptr<fcl::Convexd> shape;
};

namespace {

Halfspaces box_halfspaces(const Aabb& box) {
  Halfspaces h;
  h.A.resize(6, 3);
  h.b.resize(6);
  h.A.topRows<3>() = Eigen::Matrix3d::Identity();
  h.A.bottomRows<3>() = -Eigen::Matrix3d::Identity();
  h.b << box.hi, -box.lo;
  return h;
}

// distance between an FCL shape (sphere or capsule, radius r) and the mesh, plus r
double fcl_distance(const fcl::Convexd& mesh, const fcl::ShapeBase<double>& probe,
                    const fcl::Transform3d& pose, double r) {
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.distance_tolerance = 1e-9;
  fcl::DistanceResultd result;
  fcl::distance(&probe, pose, &mesh, fcl::Transform3d::Identity(), request, result);
  return std::max(0.0, result.min_distance + r);
}

constexpr double kProbeRadius = 1e-7;

}  // namespace

Obstacle Obstacle::cuboid(const Vec3& bottom_center, const Vec3& size) {
  Obstacle o;
  o.bottom_center_ = bottom_center;
  o.size_ = size;
  o.box_.lo = {bottom_center.x() - 0.5 * size.x(), bottom_center.y() - 0.5 * size.y(),
               bottom_center.z()};
  o.box_.hi = o.box_.lo + size;
  o.halfspaces_ = box_halfspaces(o.box_);
  return o;
}

Obstacle Obstacle::convex_mesh(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> faces) {
  if (vertices.size() < 4 || faces.size() < 4)
    throw std::invalid_argument("a convex mesh needs at least 4 vertices and 4 faces");
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& v : vertices) centroid += v;
  centroid /= static_cast<double>(vertices.size());

  Obstacle o;
  o.box_.lo = o.box_.hi = vertices.front();
  for (const Vec3& v : vertices) {
    o.box_.lo = o.box_.lo.cwiseMin(v);
    o.box_.hi = o.box_.hi.cwiseMax(v);
  }
  const double scale = (o.box_.hi - o.box_.lo).norm();
  std::vector<Vec3> normals;
  std::vector<double> offsets;
  for (auto& f : faces) {
    for (int idx : f)
      if (idx < 0 || idx >= static_cast<int>(vertices.size()))
        throw std::invalid_argument("face index " + std::to_string(idx) + " out of range");
    Vec3 n = (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
    if (n.norm() < 1e-12 * scale * scale)
      throw std::invalid_argument("degenerate (zero-area) face");
    n.normalize();
    if (n.dot(vertices[f[0]] - centroid) < 0) {
      n = -n;
      std::swap(f[1], f[2]);  // FCL wants outward (counter-clockwise) winding
    }
    const double off = n.dot(vertices[f[0]]);
    bool duplicate = false;
    for (size_t k = 0; k < normals.size(); ++k)
      if (normals[k].dot(n) > 1 - 1e-9 && std::abs(offsets[k] - off) < 1e-9 * scale)
        duplicate = true;
    if (!duplicate) {
      normals.push_back(n);
      offsets.push_back(off);
    }
  }
  for (const Vec3& v : vertices)
    for (size_t k = 0; k < normals.size(); ++k)
      if (normals[k].dot(v) > offsets[k] + 1e-7 * scale)
        throw std::invalid_argument("the faces do not bound a convex solid");
  // a closed surface: every edge between exactly two faces (FCL's convex shape requires it)
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : faces)
    for (int e = 0; e < 3; ++e) ++edges[std::minmax(f[e], f[(e + 1) % 3])];
  for (const auto& [edge, count] : edges)
    if (count != 2)
      throw std::invalid_argument("the faces do not close a surface: edge " +
                                  std::to_string(edge.first) + "-" + std::to_string(edge.second) +
                                  " is in " + std::to_string(count) + " faces, expected 2");
  o.halfspaces_.A.resize(static_cast<Eigen::Index>(normals.size()), 3);
  o.halfspaces_.b.resize(static_cast<Eigen::Index>(normals.size()));
  for (size_t k = 0; k < normals.size(); ++k) {
    o.halfspaces_.A.row(static_cast<Eigen::Index>(k)) = normals[k].transpose();
    o.halfspaces_.b[static_cast<Eigen::Index>(k)] = offsets[k];
  }

  auto mesh = std::make_shared<Mesh>();
  mesh->vertices = std::move(vertices);
  mesh->faces = std::move(faces);
  auto fcl_vertices = std::make_shared<std::vector<Vec3>>(mesh->vertices);
  auto fcl_faces = std::make_shared<std::vector<int>>();
  for (const auto& f : mesh->faces) fcl_faces->insert(fcl_faces->end(), {3, f[0], f[1], f[2]});
  mesh->shape = std::make_shared<fcl::Convexd>(fcl_vertices, static_cast<int>(mesh->faces.size()),
                                               fcl_faces, true);
  o.mesh_ = std::move(mesh);
  return o;
}

const std::vector<Vec3>& Obstacle::mesh_vertices() const {
  static const std::vector<Vec3> none;
  return mesh_ ? mesh_->vertices : none;
}

const std::vector<std::array<int, 3>>& Obstacle::mesh_faces() const {
  static const std::vector<std::array<int, 3>> none;
  return mesh_ ? mesh_->faces : none;
}

double Obstacle::distance(const Vec3& p) const {
  if (!mesh_) return point_box_distance(p, box_);
  // inside the polytope: distance 0
  if (((halfspaces_.A * p - halfspaces_.b).array() <= 0.0).all()) return 0.0;
  fcl::Sphered probe(kProbeRadius);
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = p;
  return fcl_distance(*mesh_->shape, probe, pose, kProbeRadius);
}

double Obstacle::distance(const Vec3& a, const Vec3& b) const {
  if (!mesh_) return segment_box_distance(a, b, box_);
  const Vec3 axis = b - a;
  const double len = axis.norm();
  if (len < 1e-12) return distance(a);
  fcl::Capsuled probe(kProbeRadius, len);
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis / len).toRotationMatrix();
  pose.translation() = 0.5 * (a + b);
  return fcl_distance(*mesh_->shape, probe, pose, kProbeRadius);
}

Obstacle Obstacle::translated(const Vec3& offset) const {
  Obstacle moved;
  if (!mesh_) {
    moved = cuboid(bottom_center() + offset, size());
  } else {
    std::vector<Vec3> vertices = mesh_->vertices;
    for (Vec3& v : vertices) v += offset;
    moved = convex_mesh(std::move(vertices), mesh_->faces);
  }
  moved.motion_ = motion_;
  return moved;
}

Obstacle Obstacle::moving(ObstacleMotion motion) const {
  motion.validate();
  Obstacle o = *this;
  o.motion_ = std::move(motion);
  return o;
}

Obstacle Obstacle::at(double t) const {
  Obstacle o = motion_.moves() ? translated(motion_.offset(t)) : *this;
  o.motion_ = ObstacleMotion{};
  return o;
}

Vec3 ObstacleMotion::offset(double t) const {
  if (times.empty()) return velocity * t;
  if (t >= times.back()) return offsets.back();
  const auto next = std::upper_bound(times.begin(), times.end(), t) - times.begin();
  const double t0 = next == 0 ? 0.0 : times[next - 1];
  const Vec3 a = next == 0 ? Vec3::Zero() : offsets[next - 1];
  return a + (offsets[next] - a) * ((t - t0) / (times[next] - t0));
}

Vec3 ObstacleMotion::velocity_at(double t) const {
  if (times.empty()) return velocity;
  if (t >= times.back()) return Vec3::Zero();
  const auto next = std::upper_bound(times.begin(), times.end(), t) - times.begin();
  const double t0 = next == 0 ? 0.0 : times[next - 1];
  const Vec3 a = next == 0 ? Vec3::Zero() : offsets[next - 1];
  return (offsets[next] - a) / (times[next] - t0);
}

void ObstacleMotion::validate() const {
  if (!velocity.allFinite()) throw std::invalid_argument("velocity: expected finite components");
  if (offsets.size() != times.size())
    throw std::invalid_argument("path: expected one offset per time");
  if (!times.empty() && !velocity.isZero())
    throw std::invalid_argument("expected a velocity or a path, not both");
  for (size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || !(times[i] > (i == 0 ? 0.0 : times[i - 1])))
      throw std::invalid_argument("path: expected times increasing from above 0");
    if (!offsets[i].allFinite()) throw std::invalid_argument("path: expected finite offsets");
  }
}

}  // namespace ctap
