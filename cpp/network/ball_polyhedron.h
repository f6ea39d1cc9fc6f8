// Exact volume of a ball intersected with a convex polyhedron.
//
// The polyhedron is the signed sum of the pyramids from the ball's centre to
// its faces; each pyramid is split at the foot of the centre on the face's
// plane and at the feet on the edges into right-angled pieces, whose
// intersection with the ball has a closed form. Exact for any position of
// the ball (inside, cut by several faces, outside), so it holds for flat
// tetrahedra whose spheres reach the opposite face.
#pragma once
#include "common/vec3.h"

namespace tetrapore {

/// A small convex polyhedron: vertices and outward-oriented face loops.
struct Polyhedron {
  static constexpr int kMaxVertices = 32;
  static constexpr int kMaxFaces = 16;
  static constexpr int kMaxFaceSize = 16;
  int n_vertices = 0;
  int n_faces = 0;
  Vec3 vertex[kMaxVertices];
  int face_size[kMaxFaces];
  int face[kMaxFaces][kMaxFaceSize];

  int add_vertex(const Vec3& p);
  void add_face(std::initializer_list<int> loop);
  /// Reverses the loops whose normal points towards the vertex centroid, so
  /// that every face is outward for a convex polyhedron.
  void orient_outward();
  double volume() const;
  Vec3 centroid() const;
  /// Outward unit normal and offset of face f: n . x <= offset inside.
  void plane(int f, Vec3& normal, double& offset) const;
  /// Twice the area vector of face f (Newell), along its outward normal.
  Vec3 face_normal(int f) const;
  /// Bounding box of the vertices.
  void bounds(double lo[3], double hi[3]) const;
};

/// Volume of ball(centre, radius) intersected with the polyhedron.
double ball_polyhedron_volume(const Vec3& centre, double radius, const Polyhedron& poly);

/// Volume of ball(centre, radius) intersected with the signed pyramid from
/// the centre over triangle (p, q, s); positive when (p, q, s) turns
/// counter-clockwise seen from outside (from the side away from the centre).
double ball_pyramid_volume(const Vec3& centre, double radius, const Vec3& p, const Vec3& q,
                           const Vec3& s);

/// The part of the polyhedron where normal . x <= offset (a convex polyhedron).
Polyhedron clip(const Polyhedron& poly, const Vec3& normal, double offset);

/// Solid angle (sr) of the trihedral cone spanned by u, v, w at their origin.
double solid_angle(const Vec3& u, const Vec3& v, const Vec3& w);

}  // namespace tetrapore
