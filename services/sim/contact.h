#pragma once
// Contact between round, chamfered pins (a peg, a plug's pins) and a plate with round,
// chamfered holes, computed from the exact shapes rather than from polygons.
//
// Why by hand: MuJoCo 2.2 has no signed-distance collision, and a hole built from box facets
// needs hundreds of boxes before faceting is small next to a 0.05 mm clearance, which makes the
// cell slow; its cylinder collisions go through general convex code with one contact per pair.
// Both shapes here are solids of revolution, so each has an exact signed distance in its (r, z)
// half-plane. Contacts come from both sides: points on the pin's edge circles against the
// plate's distance, and points on the plate's edge circles against the pin's. That catches a
// face on the surface, an edge on a chamfer, and the two-point contact of a wedged pin.
//
// In the scene the plate is one ellipsoid geom and each pin a cylinder geom; their shapes are
// in the geoms' user data (layouts below). install_contact() puts the function into MuJoCo's
// collision table for the ellipsoid-cylinder pair, which the scenes use for nothing else.

#include <Eigen/Core>

namespace seek::sim::contact {

// A plate's top is its frame's z = 0; the holes go down along -z.
struct Hole {
  double x = 0, y = 0;  // m, in the plate's frame
  double radius = 0;    // m, of the bore
  double width = 0;     // m, radial extent of the chamfer (or valley) around the bore
  double drop = 0;      // m, its vertical extent: 45 degrees when equal to width
  double depth = 0;     // m, of the bore's bottom below the top
};

// A pin along its frame's +z from its tip face at z = -length / 2 (a cylinder geom's frame).
struct Pin {
  double radius = 0;   // m
  double chamfer = 0;  // m, 45-degree edge chamfer of the tip
  double length = 0;   // m
};

constexpr int kMaxHoles = 2;
// Geom user data: plate = tag, hole count, then x y radius width drop depth per hole;
// pin = tag, chamfer (radius and length are the cylinder's own size).
constexpr double kPlateTag = 7101, kPinTag = 7102;
constexpr int kUserValues = 2 + 6 * kMaxHoles;
// Points sampled on each edge circle: the chord sagitta of 64 points on a 5 mm circle is 6 um,
// small next to the clearance.
constexpr int kCirclePoints = 64;
// At most this many contacts per plate-pin pair (MuJoCo allows 50), chosen to span the patch.
constexpr int kMaxContacts = 12;

// Signed distance (negative inside the material) and its outward unit gradient.
struct Distance {
  double value = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};
Distance plate_distance(const Hole* holes, int count, const Eigen::Vector3d& point);
Distance pin_distance(const Pin& pin, const Eigen::Vector3d& point);

// Registers the collision function with MuJoCo (once per process; thread-safe).
void install_contact();

}  // namespace seek::sim::contact
