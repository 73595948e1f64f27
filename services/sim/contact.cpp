#include "services/sim/contact.h"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <mutex>
#include <numbers>

namespace seek::sim::contact {
namespace {

using Point2 = Eigen::Vector2d;  // (r, z) in a solid of revolution's half-plane

// The closest point to p on the segment a-b.
Point2 closest_on_segment(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 <= 0) return a;
  const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return a + t * ab;
}

// The signed distance of p to a boundary polyline, negative when `inside`, and its outward
// gradient in the half-plane. `edge_normals[i]` is segment i's outward normal, used where p is
// on the boundary.
template <std::size_t N>
std::pair<double, Point2> polyline_distance(const Point2& p, const std::array<Point2, N>& line,
                                            const std::array<Point2, N - 1>& edge_normals,
                                            bool inside) {
  double best = 1e300;
  Point2 best_point = line[0];
  std::size_t best_edge = 0;
  for (std::size_t i = 0; i + 1 < N; ++i) {
    const Point2 q = closest_on_segment(p, line[i], line[i + 1]);
    const double d2 = (p - q).squaredNorm();
    if (d2 < best) {
      best = d2;
      best_point = q;
      best_edge = i;
    }
  }
  const double distance = std::sqrt(best);
  Point2 normal = edge_normals[best_edge];
  if (distance > 1e-12) normal = (inside ? best_point - p : p - best_point) / distance;
  return {inside ? -distance : distance, normal};
}

// (r, z) of a point about a vertical axis through (x, y), and the radial unit vector.
Point2 radial(const Eigen::Vector3d& point, double x, double y, Eigen::Vector3d& radial_unit) {
  const Eigen::Vector2d planar(point.x() - x, point.y() - y);
  const double r = planar.norm();
  radial_unit =
      r > 1e-12 ? Eigen::Vector3d(planar.x() / r, planar.y() / r, 0) : Eigen::Vector3d::UnitX();
  return {r, point.z()};
}

Distance hole_distance(const Hole& h, const Eigen::Vector3d& point) {
  Eigen::Vector3d unit;
  const Point2 p = radial(point, h.x, h.y, unit);
  const bool chamfered = h.width > 0 && h.drop > 0;
  const double top_radius = h.radius + (chamfered ? h.width : 0);
  const double lip = chamfered ? -h.drop : 0.0;
  // The bore's outline, from far out on the top surface to its bottom on the axis.
  const std::array<Point2, 5> line{Point2(1.0, 0), Point2(top_radius, 0), Point2(h.radius, lip),
                                   Point2(h.radius, -h.depth), Point2(0, -h.depth)};
  const double slope = chamfered ? std::hypot(h.width, h.drop) : 1.0;
  const std::array<Point2, 4> normals{
      Point2(0, 1), chamfered ? Point2(-h.drop / slope, h.width / slope) : Point2(-1, 0),
      Point2(-1, 0), Point2(0, 1)};
  double bore = h.radius;
  if (chamfered && p.y() > -h.drop) bore += h.width * (p.y() + h.drop) / h.drop;
  const bool in_bore = p.y() > -h.depth && p.x() < bore;
  const bool inside = p.y() <= 0 && !in_bore;
  const auto [value, n] = polyline_distance(p, line, normals, inside);
  return {value, n.x() * unit + n.y() * Eigen::Vector3d::UnitZ()};
}

// cos and sin of the sample angles around a circle, k / kCirclePoints of a turn (odd slots: the
// half steps between them).
struct CircleTable {
  std::array<double, 2 * kCirclePoints> cos, sin;
  CircleTable() {
    for (int k = 0; k < 2 * kCirclePoints; ++k) {
      const double a = std::numbers::pi * k / kCirclePoints;
      cos[static_cast<std::size_t>(k)] = std::cos(a);
      sin[static_cast<std::size_t>(k)] = std::sin(a);
    }
  }
};
const CircleTable kCircle;

struct Candidate {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;  // from the plate to the pin
  double distance;
};

// Keeps at most kMaxContacts: the deepest, then each time the one farthest from those kept
// (position, and normal direction weighted at 5 mm per unit), so that the kept set spans the
// contact patch and every distinct feature.
int reduce(Candidate* candidates, int count) {
  if (count <= kMaxContacts) return count;
  int deepest = 0;
  for (int i = 1; i < count; ++i) {
    if (candidates[i].distance < candidates[deepest].distance) deepest = i;
  }
  std::swap(candidates[0], candidates[deepest]);
  std::array<double, 4 * kCirclePoints*(1 + kMaxHoles)> nearest{};
  for (int i = 1; i < count; ++i) nearest[static_cast<std::size_t>(i)] = 1e300;
  for (int kept = 1; kept < kMaxContacts; ++kept) {
    const Candidate& last = candidates[kept - 1];
    int farthest = kept;
    for (int i = kept; i < count; ++i) {
      const double d = (candidates[i].position - last.position).norm() +
                       0.005 * (candidates[i].normal - last.normal).norm();
      auto& n = nearest[static_cast<std::size_t>(i)];
      n = std::min(n, d);
      if (n > nearest[static_cast<std::size_t>(farthest)]) farthest = i;
    }
    std::swap(candidates[kept], candidates[farthest]);
    std::swap(nearest[static_cast<std::size_t>(kept)], nearest[static_cast<std::size_t>(farthest)]);
  }
  return kMaxContacts;
}

void write_contact(const Candidate& c, mjContact* out) {
  out->dist = c.distance;
  for (int i = 0; i < 3; ++i) out->pos[i] = c.position[i];
  // The contact frame: the normal, then two tangents.
  const Eigen::Vector3d& n = c.normal;
  const Eigen::Vector3d helper =
      std::abs(n.x()) < 0.5 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d t1 = n.cross(helper).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  for (int i = 0; i < 3; ++i) {
    out->frame[i] = n[i];
    out->frame[3 + i] = t1[i];
    out->frame[6 + i] = t2[i];
  }
}

using Rotation = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>;
using Translation = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 1>>;

int collide_plate_pin(const mjModel* m, const mjData* d, mjContact* con, int plate, int pin,
                      mjtNum margin) {
  const int nu = m->nuser_geom;
  if (nu < kUserValues) return 0;
  const mjtNum* plate_user = m->geom_user + plate * nu;
  const mjtNum* pin_user = m->geom_user + pin * nu;
  if (plate_user[0] != kPlateTag || pin_user[0] != kPinTag) return 0;

  const int hole_count = std::clamp(static_cast<int>(plate_user[1]), 0, kMaxHoles);
  std::array<Hole, kMaxHoles> holes;
  for (int i = 0; i < hole_count; ++i) {
    const mjtNum* h = plate_user + 2 + 6 * i;
    holes[static_cast<std::size_t>(i)] = {h[0], h[1], h[2], h[3], h[4], h[5]};
  }
  const Pin shape{m->geom_size[3 * pin], pin_user[1], 2 * m->geom_size[3 * pin + 1]};

  const Rotation plate_rotation(d->geom_xmat + 9 * plate);
  const Translation plate_origin(d->geom_xpos + 3 * plate);
  const Rotation pin_rotation(d->geom_xmat + 9 * pin);
  const Translation pin_origin(d->geom_xpos + 3 * pin);

  std::array<Candidate, 4 * kCirclePoints*(1 + kMaxHoles)> candidates;
  int count = 0;
  const double tip = -shape.length / 2;

  // The pin's tip edges against the plate.
  const double pin_circles[2][2] = {{shape.radius - shape.chamfer, tip},
                                    {shape.radius, tip + shape.chamfer}};
  for (const auto& circle : pin_circles) {
    for (std::size_t k = 0; k < 2 * kCirclePoints; k += 2) {
      const Eigen::Vector3d world =
          pin_rotation *
              Eigen::Vector3d(circle[0] * kCircle.cos[k], circle[0] * kCircle.sin[k], circle[1]) +
          pin_origin;
      const Eigen::Vector3d local = plate_rotation.transpose() * (world - plate_origin);
      if (local.z() > margin) continue;  // above the top: nothing to touch
      const Distance distance = plate_distance(holes.data(), hole_count, local);
      if (distance.value >= margin) continue;
      const Eigen::Vector3d normal = plate_rotation * distance.normal;
      candidates[static_cast<std::size_t>(count++)] = {world - normal * distance.value / 2, normal,
                                                       distance.value};
    }
  }

  // The plate's edges (each bore's chamfer rim and lip) against the pin.
  for (int i = 0; i < hole_count; ++i) {
    const Hole& h = holes[static_cast<std::size_t>(i)];
    const bool chamfered = h.width > 0 && h.drop > 0;
    const double edges[2][2] = {{h.radius + (chamfered ? h.width : 0), 0.0},
                                {h.radius, chamfered ? -h.drop : 0.0}};
    for (int e = 0; e < (chamfered ? 2 : 1); ++e) {
      for (std::size_t k = 1; k < 2 * kCirclePoints; k += 2) {
        const Eigen::Vector3d world =
            plate_rotation * Eigen::Vector3d(h.x + edges[e][0] * kCircle.cos[k],
                                             h.y + edges[e][0] * kCircle.sin[k], edges[e][1]) +
            plate_origin;
        const Eigen::Vector3d local = pin_rotation.transpose() * (world - pin_origin);
        if (local.head<2>().norm() > shape.radius + margin) continue;
        const Distance distance = pin_distance(shape, local);
        if (distance.value >= margin) continue;
        const Eigen::Vector3d outward = pin_rotation * distance.normal;
        candidates[static_cast<std::size_t>(count++)] = {world - outward * distance.value / 2,
                                                         -outward, distance.value};
      }
    }
  }

  count = reduce(candidates.data(), count);
  for (int i = 0; i < count; ++i) write_contact(candidates[static_cast<std::size_t>(i)], con + i);
  return count;
}

}  // namespace

Distance plate_distance(const Hole* holes, int count, const Eigen::Vector3d& point) {
  if (count == 0) return {point.z(), Eigen::Vector3d::UnitZ()};
  // The plate's material is the intersection over the holes of "the plate with this hole".
  Distance best = hole_distance(holes[0], point);
  for (int i = 1; i < count; ++i) {
    const Distance d = hole_distance(holes[i], point);
    if (d.value > best.value) best = d;
  }
  return best;
}

Distance pin_distance(const Pin& pin, const Eigen::Vector3d& point) {
  Eigen::Vector3d unit;
  Point2 p = radial(point, 0, 0, unit);
  p.y() += pin.length / 2;  // height above the tip face
  const double c = pin.chamfer, r = pin.radius, l = pin.length;
  const std::array<Point2, 5> line{Point2(0, 0), Point2(r - c, 0), Point2(r, c), Point2(r, l),
                                   Point2(0, l)};
  const std::array<Point2, 4> normals{Point2(0, -1), Point2(std::sqrt(0.5), -std::sqrt(0.5)),
                                      Point2(1, 0), Point2(0, 1)};
  const bool inside = p.y() >= 0 && p.y() <= l && p.x() <= r && p.x() <= r - c + p.y();
  const auto [value, n] = polyline_distance(p, line, normals, inside);
  return {value, n.x() * unit + n.y() * Eigen::Vector3d::UnitZ()};
}

void install_contact() {
  static std::once_flag once;
  std::call_once(once, [] {
    // MuJoCo calls the table entry [lower type][higher type] with the geoms in that order.
    static_assert(mjGEOM_ELLIPSOID < mjGEOM_CYLINDER);
    mjCOLLISIONFUNC[mjGEOM_ELLIPSOID][mjGEOM_CYLINDER] = collide_plate_pin;
  });
}

}  // namespace seek::sim::contact
