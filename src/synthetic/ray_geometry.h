#pragma once
// Internal: exact ray casting of the analytic and implicit solids the
// synthetic scans are made of. World frame: the supporting plane is z = 0,
// z points up. Every solid is closed, so the nearest hit over a union of
// solids is the visible surface of the union.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Ray
{
  Ray (const Vec3& origin, const Vec3& direction)
      : o (origin), d (direction), inv_d (1.0 / direction.x (), 1.0 / direction.y (), 1.0 / direction.z ())
  {}
  Vec3 o;
  Vec3 d;     // unit length
  Vec3 inv_d; // for slab tests
};

struct Hit
{
  double t = 0.0;
  Vec3 n = Vec3::UnitZ (); // outward unit normal
};

struct Aabb
{
  Vec3 lo = Vec3::Constant (1e30);
  Vec3 hi = Vec3::Constant (-1e30);

  void
  extend (const Vec3& p)
  {
    lo = lo.cwiseMin (p);
    hi = hi.cwiseMax (p);
  }
  void
  extend (const Aabb& b)
  {
    lo = lo.cwiseMin (b.lo);
    hi = hi.cwiseMax (b.hi);
  }
  bool
  valid () const
  {
    return (lo.array () <= hi.array ()).all ();
  }
  /// Slab test: the ray's parameter interval inside the box, clipped to [tmin, tmax].
  bool
  clip (const Ray& r, double tmin, double tmax, double& t0, double& t1) const;
};

class Solid
{
public:
  virtual ~Solid () = default;
  /// Nearest hit with t in (tmin, tmax); writes it to \a hit.
  virtual bool
  intersect (const Ray& r, double tmin, double tmax, Hit& hit) const = 0;
  virtual Aabb
  bounds () const = 0;
  /// The same solid moved by \a offset.
  virtual std::shared_ptr<const Solid>
  translated (const Vec3& offset) const = 0;
};
using SolidPtr = std::shared_ptr<const Solid>;

/// Ellipsoid x^T R diag(1/r^2) R^T x = 1 around \a center (a sphere when the radii are equal).
SolidPtr
makeEllipsoid (const Vec3& center, const Mat3& rotation, const Vec3& radii);

/// Oriented box: local axes = columns of \a rotation, half extents \a half.
SolidPtr
makeBox (const Vec3& center, const Mat3& rotation, const Vec3& half);

/// Capsule: segment a-b swept by a sphere of \a radius.
SolidPtr
makeCapsule (const Vec3& a, const Vec3& b, double radius);

/// Solid of revolution about the vertical line through \a base (axis = world
/// z). \a profile is its closed cross-section in (r, z) relative to \a base,
/// listed from a point on the axis at the top, outward and down, back to a
/// point on the axis at the bottom (the outward normal of an edge with
/// direction (dr, dz) is then (-dz, dr)). Every edge sweeps an exact cone,
/// cylinder or annulus, so the hit is exact for the polygonal profile.
SolidPtr
makeRevolution (const Vec3& base, const std::vector<Eigen::Vector2d>& profile);

/// \a solid moved rigidly: world point = \a rotation * local point + \a offset
/// (e.g. a solid of revolution laid on its side).
SolidPtr
makePlaced (const SolidPtr& solid, const Mat3& rotation, const Vec3& offset);

/// Parameters of a soft sack: a superellipsoid |x/a|^n + |y/b|^n + |z/c|^n = 1
/// (bulging, box-like for n > 2) that slumps (wider at the bottom), carries
/// sinusoidal wrinkles and is cut flat by the supporting plane z = 0.
struct SackShape
{
  Vec3 center = Vec3::Zero ();
  double yaw = 0.0;
  Vec3 semi_axes = Vec3::Constant (0.1);
  double exponent = 3.0;
  double slump = 0.0; // relative widening at the bottom
  struct Wrinkle
  {
    Vec3 k;           // wave vector (rad/m)
    double phase;     // rad
    double amplitude; // m
  };
  std::vector<Wrinkle> wrinkles;
};

/// Sphere traced implicit sack (the only shape that is not intersected in closed form).
SolidPtr
makeSack (const SackShape& shape);

/// A union of solids with a bounding box per member.
class SolidUnion
{
public:
  void
  add (const SolidPtr& solid);
  bool
  intersect (const Ray& r, double tmin, double tmax, Hit& hit) const;
  /// True when anything is hit in (tmin, tmax) (shadow and occlusion tests).
  bool
  occludes (const Ray& r, double tmin, double tmax) const;
  const Aabb&
  bounds () const
  {
    return bounds_;
  }
  bool
  empty () const
  {
    return members_.empty ();
  }
  /// The union moved by \a offset (used to stand a composed object on the plane).
  SolidUnion
  translated (const Vec3& offset) const;

private:
  struct Member
  {
    SolidPtr solid;
    Aabb box;
  };
  std::vector<Member> members_;
  Aabb bounds_;
};

} // namespace internal
} // namespace shape_motif
} // namespace pcl
