#include <pcl_shape_motif/synthetic_scan.h>

#include "synthetic/ray_geometry.h"
#include "synthetic/synthetic_random.h"

#include <pcl/console/print.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pcl
{
namespace shape_motif
{
using internal::Aabb;
using internal::Hit;
using internal::Mat3;
using internal::Random;
using internal::Ray;
using internal::SolidPtr;
using internal::SolidUnion;
using internal::Vec3;

namespace
{
constexpr double kPi = 3.14159265358979323846;
// Stream identifiers of hashIds: the instance's shape, the view, the sensor noise.
constexpr std::uint64_t kInstanceStream = 1, kViewStream = 2, kNoiseStream = 3, kPlaneStream = 4, kUnknownStream = 5;
// Height above the supporting plane below which a (noisy) point counts as
// plane and is removed, as a RANSAC plane segmentation with 5 mm would.
constexpr double kPlaneRemovalThreshold = 0.005;
/// A scan with fewer points is drawn again from another view (at most kMaxViewAttempts times).
constexpr std::size_t kMinScanPoints = 50;
constexpr std::uint64_t kMaxViewAttempts = 16;
// Working range of the Kinect v1 depth camera (m).
constexpr double kMinRange = 0.4, kMaxRange = 4.5;

const char* const kNames[kNumShapeCategories] = {"sack", "can", "box", "teddy", "ball", "amphora", "plate"};

Mat3
rotZ (double a)
{
  return Eigen::AngleAxisd (a, Vec3::UnitZ ()).toRotationMatrix ();
}
Mat3
rotY (double a)
{
  return Eigen::AngleAxisd (a, Vec3::UnitY ()).toRotationMatrix ();
}
Mat3
rotX (double a)
{
  return Eigen::AngleAxisd (a, Vec3::UnitX ()).toRotationMatrix ();
}
/// Rotation taking the local z axis onto \a dir (limbs are ellipsoids long in z).
Mat3
alongZ (const Vec3& dir)
{
  return Eigen::Quaterniond::FromTwoVectors (Vec3::UnitZ (), dir.normalized ()).toRotationMatrix ();
}

/// Monotone cubic (Fritsch-Carlson) interpolation through (x_i, y_i): no
/// overshoot, so an amphora's profile never pinches or bulges between knots.
double
monotoneCubic (const std::vector<double>& x, const std::vector<double>& y, double t)
{
  const std::size_t n = x.size ();
  if (t <= x.front ())
    return y.front ();
  if (t >= x.back ())
    return y.back ();
  std::vector<double> d (n - 1), m (n);
  for (std::size_t i = 0; i + 1 < n; ++i)
    d[i] = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  m[0] = d[0];
  m[n - 1] = d[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i)
    m[i] = (d[i - 1] * d[i] <= 0.0) ? 0.0 : 2.0 / (1.0 / d[i - 1] + 1.0 / d[i]);
  std::size_t k = 0;
  while (k + 2 < n && t > x[k + 1])
    ++k;
  const double h = x[k + 1] - x[k], s = (t - x[k]) / h;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s), h01 = s * s * (3 - 2 * s),
               h11 = s * s * (s - 1);
  return h00 * y[k] + h10 * h * m[k] + h01 * y[k + 1] + h11 * h * m[k + 1];
}

/// Everything that defines an instance's shape (drawn once per instance).
struct InstanceShape
{
  SyntheticInstance info;
  // ball, can, plate, amphora
  double radius = 0.0, height = 0.0;
  // can
  double bulge = 0.0, lip = 0.0, lip_height = 0.0, recess = 0.0, rim_width = 0.0;
  bool open_top = false, lying = false; // open container (pot, pail, cup); a can on its side
  double wall = 0.0, floor_height = 0.0;
  // box
  Vec3 box_half = Vec3::Zero ();
  double lid_overhang = 0.0, lid_height = 0.0;
  // plate
  double well_radius = 0.0, thickness = 0.0;
  // amphora
  std::vector<double> knot_z, knot_r;
  double lip_radius = 0.0, mouth_depth = 0.0, handle_radius = 0.0, handle_reach = 0.0;
  double handle_low = 0.0, handle_high = 0.0;
  // sack
  internal::SackShape sack;
  // teddy (lengths in units of scale)
  double scale = 0.0;
  int pose = 0; // 0 sitting, 1 standing, 2 lying on its back
  double lean = 0.0, head_scale = 1.0, head_yaw = 0.0, head_pitch = 0.0, ear_scale = 1.0;
  double arm_pitch[2] = {0.0, 0.0}, arm_spread[2] = {0.0, 0.0}, leg_spread = 0.0, limb_scale = 1.0;
  Vec3 body_radii = Vec3::Zero ();
};

/// The description of an instance, written by the draw of its category.
using Description = char[256];

/// A ball: half small ones, half large ones.
void
drawBall (Random& rng, InstanceShape& s, Description& text)
{
  // Half small balls (golf, tennis, toy balls: r 2-4.5 cm), half large ones
  // (up to footballs and basketballs, r 11-12 cm, and a bit beyond).
  const bool small = rng.chance (0.5);
  s.radius = small ? rng.logUniform (0.02, 0.045) : rng.logUniform (0.045, 0.15);
  s.info.radius = s.radius;
  std::snprintf (text, sizeof text, "ball r=%.3f", s.radius);
}

/// A can: size, bulge, rim, open top, lying, then the slip-over lid (drawn last).
void
drawCan (Random& rng, InstanceShape& s, Description& text)
{
  // From tuna cans (r 3 cm) to paint pails and cooking pots (r 15 cm).
  s.radius = rng.logUniform (0.03, 0.15);
  // Squat (cookie tins, tuna) to tall (chips) cans: height over diameter
  // 0.25 .. 2.8, and at most 40 cm tall. The aspect is drawn within what
  // the height limit allows (a clamp would pile wide cans up at 40 cm:
  // bins, where wide cans are mostly pots, pails and tins).
  const double max_aspect = std::max (0.25, std::min (2.8, 0.40 / (2.0 * s.radius)));
  s.height = std::clamp (2.0 * s.radius * rng.logUniform (0.25, max_aspect), 0.03, 0.40);
  s.bulge = rng.chance (0.35) ? rng.uniform (0.02, 0.06) : 0.0; // barrels
  if (rng.chance (0.7))
  {
    s.lip = rng.uniform (0.001, 0.003);
    s.lip_height = rng.uniform (0.003, 0.006);
    s.recess = rng.uniform (0.002, 0.006);
    s.rim_width = rng.uniform (0.002, 0.005);
  }
  // Open containers (pots, pails, cups) show their inside; closed cans
  // also lie on their side.
  s.open_top = rng.chance (0.3);
  s.wall = rng.uniform (0.002, 0.006);
  s.floor_height = rng.uniform (0.004, 0.012);
  s.lying = rng.chance (0.25) && !s.open_top && s.radius < 0.06;
  // Slip-over lids (cookie tins, pots, paint pails), as on boxes: a lid a
  // little wider than the body over its top. Drawn last, so that the other
  // parameters of an instance do not depend on it.
  if (rng.chance (0.35) && !s.open_top)
  {
    s.lid_overhang = rng.uniform (0.002, 0.008);
    s.lid_height = std::max (0.008, s.height * rng.uniform (0.1, 0.3));
  }
  s.info.radius = s.radius * (1.0 + s.bulge * 2.0 / kPi);
  std::snprintf (text, sizeof text, "can r=%.3f h=%.3f bulge=%.3f lip=%.4f lid=%.3f%s%s", s.radius, s.height, s.bulge,
                 s.lip, s.lid_height, s.open_top ? " open" : "", s.lying ? " lying" : "");
}

/// A box: flat or not, with a lid or not.
void
drawBox (Random& rng, InstanceShape& s, Description& text)
{
  if (rng.chance (0.3))
  {
    // Flat boxes (pizza boxes, books): the hard pair with plates.
    s.box_half = 0.5 * Vec3 (rng.uniform (0.12, 0.40), rng.uniform (0.10, 0.32), rng.uniform (0.015, 0.05));
  }
  else
  {
    s.box_half = 0.5 * Vec3 (rng.logUniform (0.05, 0.35), rng.logUniform (0.05, 0.30), rng.logUniform (0.05, 0.30));
  }
  if (rng.chance (0.35))
  {
    s.lid_overhang = rng.uniform (0.002, 0.004);
    s.lid_height = std::max (0.008, 2.0 * s.box_half.z () * rng.uniform (0.15, 0.3));
  }
  std::snprintf (text, sizeof text, "box %.3fx%.3fx%.3f lid=%.3f", 2 * s.box_half.x (), 2 * s.box_half.y (),
                 2 * s.box_half.z (), s.lid_height);
}

/// A plate (a quarter of them deep): radius, height, thickness, well.
void
drawPlate (Random& rng, InstanceShape& s, Description& text)
{
  s.radius = rng.uniform (0.08, 0.16);
  s.height = rng.chance (0.25) ? rng.uniform (0.03, 0.05) : rng.uniform (0.012, 0.03);
  s.thickness = rng.uniform (0.003, 0.006);
  s.well_radius = s.radius * rng.uniform (0.5, 0.75);
  s.info.radius = s.radius;
  std::snprintf (text, sizeof text, "plate r=%.3f h=%.3f well=%.3f", s.radius, s.height, s.well_radius);
}

/// An amphora: the knots of its profile (foot, belly, shoulder, neck, lip), then its handles.
void
drawAmphora (Random& rng, InstanceShape& s, Description& text)
{
  const double H = rng.uniform (0.15, 0.45);
  const double rb = H * rng.uniform (0.2, 0.34);
  const double zb = H * rng.uniform (0.3, 0.5);
  const double rf = rb * rng.uniform (0.35, 0.6);
  const double rn = rb * rng.uniform (0.25, 0.45);
  const double zn = H * rng.uniform (0.72, 0.85);
  const double zs = zb + (zn - zb) * rng.uniform (0.45, 0.65);
  const double rs = rn + (rb - rn) * rng.uniform (0.35, 0.65);
  s.height = H;
  s.radius = rb;
  s.lip_radius = rn * rng.uniform (1.1, 1.5);
  s.knot_z = {0.0, 0.06 * H, zb, zs, zn, 0.97 * H, H};
  s.knot_r = {rf, rf * 0.9, rb, rs, rn, rn * 1.04, s.lip_radius};
  s.mouth_depth = std::min (0.06, 0.3 * H);
  s.info.handles = rng.chance (0.5) ? 2 : 1;
  s.handle_radius = rng.uniform (0.006, 0.012) * H / 0.3;
  s.handle_reach = H * rng.uniform (0.06, 0.14);
  s.handle_low = zs - (zs - zb) * rng.uniform (0.0, 0.3);
  s.handle_high = zn + (H - zn) * rng.uniform (0.3, 0.7);
  s.info.radius = rb;
  std::snprintf (text, sizeof text, "amphora h=%.3f body r=%.3f neck r=%.3f handles=%d", H, rb, rn, s.info.handles);
}

/// A sack: a slumped superellipsoid with folds of cloth.
void
drawSack (Random& rng, InstanceShape& s, Description& text)
{
  internal::SackShape& k = s.sack;
  const double a = rng.uniform (0.08, 0.22);
  k.semi_axes = Vec3 (a, a * rng.uniform (0.5, 1.0), rng.uniform (0.05, 0.18));
  k.exponent = rng.uniform (2.3, 4.0);
  k.slump = rng.uniform (0.0, 0.3);
  // The centre sits below the top of a half axis: the sack slumps onto the plane.
  k.center = Vec3 (0.0, 0.0, k.semi_axes.z () * rng.uniform (0.75, 0.92));
  // Folds of cloth: a few long, shallow waves, mostly running around the
  // sack (wave vectors near the vertical), plus finer creases.
  const int n = 3 + rng.index (4);
  for (int i = 0; i < n; ++i)
  {
    Vec3 dir (0.6 * rng.normal (), 0.6 * rng.normal (), rng.normal ());
    dir.normalize ();
    const bool crease = i >= 2;
    const double wavelength = crease ? rng.uniform (0.03, 0.06) : rng.uniform (0.06, 0.14);
    const double amplitude = crease ? rng.uniform (0.0005, 0.0015) : rng.uniform (0.0015, 0.004);
    k.wrinkles.push_back ({dir * (2 * kPi / wavelength), rng.uniform (0, 2 * kPi), amplitude});
  }
  std::snprintf (text, sizeof text, "sack %.3fx%.3fx%.3f n=%.2f slump=%.2f wrinkles=%d", 2 * k.semi_axes.x (),
                 2 * k.semi_axes.y (), 2 * k.semi_axes.z (), k.exponent, k.slump, n);
}

/// A teddy: scale, pose, lean, body, head, ears and limbs.
void
drawTeddy (Random& rng, InstanceShape& s, Description& text)
{
  s.scale = rng.uniform (0.15, 0.40);
  const double p = rng.uniform ();
  s.pose = p < 0.6 ? 0 : (p < 0.8 ? 1 : 2);
  s.lean = rng.uniform (-0.35, 0.15);
  s.body_radii = Vec3 (0.20, 0.22, 0.28)
                     .cwiseProduct (Vec3 (rng.uniform (0.9, 1.15), rng.uniform (0.9, 1.15), rng.uniform (0.9, 1.1)));
  s.head_scale = rng.uniform (0.85, 1.2);
  s.head_yaw = rng.uniform (-0.5, 0.5);
  s.head_pitch = rng.uniform (-0.3, 0.3);
  s.ear_scale = rng.uniform (0.7, 1.3);
  for (int i = 0; i < 2; ++i)
  {
    s.arm_pitch[i] = rng.uniform (-0.1, 1.6);
    s.arm_spread[i] = rng.uniform (0.1, 0.8);
  }
  s.leg_spread = rng.uniform (0.1, 0.5);
  s.limb_scale = rng.uniform (0.85, 1.2);
  const char* poses[3] = {"sitting", "standing", "lying"};
  std::snprintf (text, sizeof text, "teddy scale=%.3f %s lean=%.2f head=%.2f", s.scale, poses[s.pose], s.lean,
                 s.head_scale);
}

InstanceShape
drawInstance (std::uint64_t seed, ShapeCategory category, int instance)
{
  Random rng (internal::hashIds (
      {seed, kInstanceStream, static_cast<std::uint64_t> (category), static_cast<std::uint64_t> (instance)}));
  InstanceShape s;
  s.info.category = category;
  s.info.instance = instance;
  Description text;
  switch (category)
  {
  case ShapeCategory::BALL:
    drawBall (rng, s, text);
    break;
  case ShapeCategory::CAN:
    drawCan (rng, s, text);
    break;
  case ShapeCategory::BOX:
    drawBox (rng, s, text);
    break;
  case ShapeCategory::PLATE:
    drawPlate (rng, s, text);
    break;
  case ShapeCategory::AMPHORA:
    drawAmphora (rng, s, text);
    break;
  case ShapeCategory::SACK:
    drawSack (rng, s, text);
    break;
  case ShapeCategory::TEDDY:
    drawTeddy (rng, s, text);
    break;
  }
  s.info.description = text;
  return s;
}

/// The radius of a can's body at height \a z (a barrel bulges at mid-height).
double
canBody (const InstanceShape& s, double z)
{
  return s.radius * (1.0 + s.bulge * std::sin (kPi * z / s.height));
}

/// An open container's profile: floor, inner wall up to the rim, outer wall down.
std::vector<Eigen::Vector2d>
openCanProfile (const InstanceShape& s)
{
  const double h = s.height;
  std::vector<Eigen::Vector2d> prof;
  const int n = s.bulge > 0.0 ? 12 : 1;
  prof.emplace_back (0.0, s.floor_height);
  for (int i = 0; i <= n; ++i)
  {
    const double z = s.floor_height + (h - s.floor_height) * i / n;
    prof.emplace_back (std::max (0.002, canBody (s, z) - s.wall), z);
  }
  for (int i = 0; i <= n; ++i)
  {
    const double z = h * (1.0 - static_cast<double> (i) / n);
    prof.emplace_back (canBody (s, z), z);
  }
  prof.emplace_back (0.0, 0.0);
  return prof;
}

/// A closed can's profile: the top (with lips: a recessed lid inside a rolled rim), the body, the bottom.
std::vector<Eigen::Vector2d>
closedCanProfile (const InstanceShape& s)
{
  const double r = s.radius, h = s.height;
  std::vector<Eigen::Vector2d> prof;
  const bool lips = s.lip > 0.0;
  const double body_top = lips ? h - s.lip_height : h, body_bottom = lips ? s.lip_height : 0.0;
  if (lips)
  {
    // Recessed lid inside a rolled rim.
    prof.emplace_back (0.0, h - s.recess);
    prof.emplace_back (r - s.rim_width, h - s.recess);
    prof.emplace_back (r - s.rim_width, h);
    prof.emplace_back (r + s.lip, h);
    prof.emplace_back (r + s.lip, body_top);
  }
  else
  {
    prof.emplace_back (0.0, h);
  }
  const int n = s.bulge > 0.0 ? 12 : 1;
  for (int i = 0; i <= n; ++i)
  {
    const double z = body_top + (body_bottom - body_top) * i / n;
    prof.emplace_back (canBody (s, z), z);
  }
  if (lips)
  {
    prof.emplace_back (r + s.lip, body_bottom);
    prof.emplace_back (r + s.lip, 0.0);
  }
  prof.emplace_back (0.0, 0.0);
  return prof;
}

/// A can: an open container, or a closed can with an optional slip-over lid, standing or lying.
std::vector<SolidPtr>
canParts (const InstanceShape& s)
{
  if (s.open_top)
    return {internal::makeRevolution (Vec3::Zero (), openCanProfile (s))};
  const double h = s.height;
  std::vector<SolidPtr> pieces{internal::makeRevolution (Vec3::Zero (), closedCanProfile (s))};
  if (s.lid_height > 0.0)
  {
    // A lid slipped over the top: a slightly wider, flat cylinder whose
    // top is the can's (the height stays within its limit).
    const double lid_radius = canBody (s, h - s.lid_height) + s.lip + s.lid_overhang, lid_bottom = h - s.lid_height;
    pieces.push_back (internal::makeRevolution (
        Vec3::Zero (), {{0.0, h}, {lid_radius, h}, {lid_radius, lid_bottom}, {0.0, lid_bottom}}));
  }
  std::vector<SolidPtr> parts;
  for (const SolidPtr& piece : pieces)
    parts.push_back (s.lying ? internal::makePlaced (piece,
                                                     Eigen::AngleAxisd (0.5 * kPi, Vec3::UnitX ()).toRotationMatrix (),
                                                     Vec3::Zero ())
                             : piece);
  return parts;
}

/// A box standing on the plane, with an optional slip-over lid.
std::vector<SolidPtr>
boxParts (const InstanceShape& s)
{
  std::vector<SolidPtr> parts;
  const Vec3 h = s.box_half;
  parts.push_back (internal::makeBox (Vec3 (0, 0, h.z ()), Mat3::Identity (), h));
  if (s.lid_height > 0.0)
  {
    // A lid slipped over the top: a slightly larger box.
    const Vec3 lid (h.x () + s.lid_overhang, h.y () + s.lid_overhang, 0.5 * s.lid_height);
    parts.push_back (internal::makeBox (Vec3 (0, 0, 2 * h.z () + s.lid_overhang - lid.z ()), Mat3::Identity (), lid));
  }
  return parts;
}

/// A plate: a surface of revolution, well and rim on top, the same curve below.
SolidPtr
plateSolid (const InstanceShape& s)
{
  const double R = s.radius, h = s.height, th = s.thickness, rw = s.well_radius;
  // Top: flat well, then the rim rising smoothly to the lip; underside: the
  // same curve offset down by the thickness, down to the foot.
  const int n = 8;
  std::vector<Eigen::Vector2d> curve;
  for (int i = 0; i <= n; ++i)
  {
    const double t = static_cast<double> (i) / n;
    curve.emplace_back (rw + (R - rw) * t, th + (h - th) * 0.5 * (1.0 - std::cos (kPi * t)));
  }
  std::vector<Eigen::Vector2d> prof;
  prof.emplace_back (0.0, th);
  for (const auto& c : curve)
    prof.push_back (c);
  prof.emplace_back (R, h - 0.6 * th);
  for (int i = n; i >= 0; --i)
    prof.emplace_back (curve[i].x (), curve[i].y () - th);
  prof.emplace_back (0.0, 0.0);
  return internal::makeRevolution (Vec3::Zero (), prof);
}

/// The outer radius of an amphora at height \a z (monotone through its knots).
double
amphoraRadius (const InstanceShape& s, double z)
{
  return monotoneCubic (s.knot_z, s.knot_r, z);
}

/// An amphora's body: the mouth (floor at the mouth depth, inner wall up to the lip), then the outside down.
SolidPtr
amphoraBody (const InstanceShape& s)
{
  const double H = s.height, wall = 0.004;
  std::vector<Eigen::Vector2d> prof;
  // Mouth: floor at the mouth depth, inner wall up to the lip.
  const double z_floor = H - s.mouth_depth;
  const int ni = 6;
  prof.emplace_back (0.0, z_floor);
  for (int i = 0; i <= ni; ++i)
  {
    const double z = z_floor + (H - z_floor) * i / ni;
    prof.emplace_back (std::max (0.002, amphoraRadius (s, z) - wall), z);
  }
  const int no = 40;
  for (int i = 0; i <= no; ++i)
  {
    const double z = H * (1.0 - static_cast<double> (i) / no);
    prof.emplace_back (amphoraRadius (s, z), z);
  }
  prof.emplace_back (0.0, 0.0);
  return internal::makeRevolution (Vec3::Zero (), prof);
}

/// An amphora: its body, then its handles.
std::vector<SolidPtr>
amphoraParts (const InstanceShape& s)
{
  std::vector<SolidPtr> parts{amphoraBody (s)};
  // Handles: quadratic Bezier loops from the shoulder up to the neck, each a
  // chain of capsules in a vertical plane through the axis.
  const double az0 = 0.0;
  for (int k = 0; k < s.info.handles; ++k)
  {
    const double az = az0 + k * kPi;
    const Vec3 radial (std::cos (az), std::sin (az), 0.0);
    const Eigen::Vector2d A (amphoraRadius (s, s.handle_low) - 0.5 * s.handle_radius, s.handle_low);
    const Eigen::Vector2d B (amphoraRadius (s, s.handle_high) - 0.5 * s.handle_radius, s.handle_high);
    const Eigen::Vector2d C (std::max (A.x (), B.x ()) + 2.0 * s.handle_reach, B.y () + 0.3 * (B.y () - A.y ()));
    const int m = 10;
    Vec3 prev;
    for (int i = 0; i <= m; ++i)
    {
      const double t = static_cast<double> (i) / m;
      const Eigen::Vector2d q = (1 - t) * (1 - t) * A + 2 * (1 - t) * t * C + t * t * B;
      const Vec3 p = radial * q.x () + Vec3::UnitZ () * q.y ();
      if (i > 0)
        parts.push_back (internal::makeCapsule (prev, p, s.handle_radius));
      prev = p;
    }
  }
  return parts;
}

/// An ellipsoid of a teddy before it is posed (in units of its scale).
struct TeddyPart
{
  Vec3 c; // centre
  Mat3 R; // orientation
  Vec3 r; // radii
};

/// A teddy's upper body: the body, the head with its snout and ears, the arms (with this view's jitter).
std::vector<TeddyPart>
teddyUpperBody (const InstanceShape& s, double head_yaw, const double (&arm_jitter)[2])
{
  std::vector<TeddyPart> upper;
  const Vec3 br = s.body_radii;
  upper.push_back ({Vec3 (0, 0, 0.32), Mat3::Identity (), br});
  const Vec3 neck (0, 0, 0.32 + 0.9 * br.z ());
  const double hs = s.head_scale;
  const Mat3 Rh = rotZ (head_yaw) * rotY (s.head_pitch);
  const Vec3 head_c = neck + Vec3 (0, 0, 0.15 * hs);
  upper.push_back ({head_c, Rh, Vec3 (0.17, 0.18, 0.16) * hs});
  upper.push_back ({head_c + Rh * Vec3 (0.15, 0, -0.04) * hs, Rh, Vec3 (0.07, 0.08, 0.06) * hs});
  for (int side = -1; side <= 1; side += 2)
    upper.push_back ({head_c + Rh * Vec3 (-0.02, side * 0.12, 0.12) * hs, Rh * rotX (-side * 0.5),
                      Vec3 (0.035, 0.065, 0.065) * hs * s.ear_scale});
  const double ls = s.limb_scale;
  for (int i = 0; i < 2; ++i)
  {
    const double side = i == 0 ? -1.0 : 1.0;
    const double pitch = s.arm_pitch[i] + arm_jitter[i], spread = s.arm_spread[i];
    // pitch 0: hanging down along the body; pi/2: pointing forward.
    const Vec3 dir (std::sin (pitch), side * std::sin (spread), -std::cos (pitch));
    const Vec3 shoulder (0, side * 0.85 * br.y (), 0.32 + 0.55 * br.z ());
    upper.push_back ({shoulder + dir.normalized () * 0.11 * ls, alongZ (dir), Vec3 (0.065, 0.065, 0.15) * ls});
  }
  return upper;
}

/// A teddy's legs: down when standing, forward otherwise.
std::vector<TeddyPart>
teddyLegs (const InstanceShape& s)
{
  std::vector<TeddyPart> lower;
  const Vec3 br = s.body_radii;
  const double ls = s.limb_scale;
  for (int i = 0; i < 2; ++i)
  {
    const double side = i == 0 ? -1.0 : 1.0;
    const Vec3 dir = s.pose == 1 ? Vec3 (0.1, side * 0.3 * s.leg_spread, -1.0) : Vec3 (1.0, side * s.leg_spread, -0.15);
    const Vec3 hip (0.04, side * 0.5 * br.y (), 0.32 - 0.55 * br.z ());
    lower.push_back ({hip + dir.normalized () * 0.12 * ls, alongZ (dir), Vec3 (0.08, 0.08, 0.16) * ls});
  }
  return lower;
}

/// A teddy re-posed for this view, leaning, and lying on its back in pose 2.
std::vector<SolidPtr>
teddyParts (const InstanceShape& s, Random& view_rng)
{
  const double S = s.scale;
  // A soft toy is re-posed between views: small per-view changes of head and arms.
  const double head_yaw = s.head_yaw + view_rng.uniform (-0.2, 0.2);
  const double arm_jitter[2] = {view_rng.uniform (-0.15, 0.15), view_rng.uniform (-0.15, 0.15)};
  const std::vector<TeddyPart> upper = teddyUpperBody (s, head_yaw, arm_jitter), lower = teddyLegs (s);
  // Lean the upper body about the hips; lay the whole toy on its back for pose 2.
  const Vec3 pivot (0, 0, 0.32 - 0.6 * s.body_radii.z ());
  const Mat3 Rl = rotY (s.lean);
  const Mat3 Rg = s.pose == 2 ? rotY (-0.5 * kPi + 0.15) : Mat3::Identity ();
  std::vector<SolidPtr> parts;
  for (const TeddyPart& p : upper)
    parts.push_back (internal::makeEllipsoid (S * (Rg * (pivot + Rl * (p.c - pivot))), Rg * Rl * p.R, S * p.r));
  for (const TeddyPart& p : lower)
    parts.push_back (internal::makeEllipsoid (S * (Rg * p.c), Rg * p.R, S * p.r));
  return parts;
}

/// The solids of an instance, by category (a teddy is re-posed for the view by \a view_rng).
std::vector<SolidPtr>
buildParts (const InstanceShape& s, Random& view_rng)
{
  switch (s.info.category)
  {
  case ShapeCategory::BALL:
    return {internal::makeEllipsoid (Vec3 (0, 0, s.radius), Mat3::Identity (), Vec3::Constant (s.radius))};
  case ShapeCategory::CAN:
    return canParts (s);
  case ShapeCategory::BOX:
    return boxParts (s);
  case ShapeCategory::PLATE:
    return {plateSolid (s)};
  case ShapeCategory::AMPHORA:
    return amphoraParts (s);
  case ShapeCategory::SACK:
    return {internal::makeSack (s.sack)};
  case ShapeCategory::TEDDY:
    return teddyParts (s, view_rng);
  }
  return {};
}
/// The object standing on the plane z = 0, centred on the origin in x and y.
SolidUnion
buildObject (const InstanceShape& s, Random& view_rng)
{
  SolidUnion u;
  for (const SolidPtr& p : buildParts (s, view_rng))
    u.add (p);
  const Aabb& b = u.bounds ();
  const Vec3 offset (-0.5 * (b.lo.x () + b.hi.x ()), -0.5 * (b.lo.y () + b.hi.y ()), -b.lo.z ());
  return u.translated (offset);
}

struct Camera
{
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity (); // camera to world
  Vec3
  ray (const KinectIntrinsics& k, double u, double v) const
  {
    return pose.linear () * Vec3 ((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).normalized ();
  }
  bool
  project (const KinectIntrinsics& k, const Vec3& world, double& u, double& v) const
  {
    const Vec3 c = pose.inverse () * world;
    if (c.z () <= 1e-6)
      return false;
    u = k.fx * c.x () / c.z () + k.cx;
    v = k.fy * c.y () / c.z () + k.cy;
    return true;
  }
};

Camera
lookAt (const Vec3& eye, const Vec3& target, double roll)
{
  const Vec3 f = (target - eye).normalized ();
  Vec3 right = f.cross (Vec3::UnitZ ());
  if (right.norm () < 1e-9)
    right = Vec3::UnitX ();
  right.normalize ();
  const Vec3 down = f.cross (right);
  Mat3 R;
  R.col (0) = right;
  R.col (1) = down;
  R.col (2) = f;
  Camera cam;
  cam.pose.linear () = R * Eigen::AngleAxisd (roll, Vec3::UnitZ ()).toRotationMatrix ();
  cam.pose.translation () = eye;
  return cam;
}

/// Pixel rectangle [u0, u1) x [v0, v1) containing the projection of \a box, or false if it is not fully in view.
bool
projectBox (const KinectIntrinsics& k, const Camera& cam, const Aabb& box, int margin, int& u0, int& u1, int& v0,
            int& v1)
{
  double umin = 1e30, umax = -1e30, vmin = 1e30, vmax = -1e30;
  for (int i = 0; i < 8; ++i)
  {
    const Vec3 c ((i & 1) ? box.hi.x () : box.lo.x (), (i & 2) ? box.hi.y () : box.lo.y (),
                  (i & 4) ? box.hi.z () : box.lo.z ());
    double u, v;
    if (!cam.project (k, c, u, v))
      return false;
    umin = std::min (umin, u);
    umax = std::max (umax, u);
    vmin = std::min (vmin, v);
    vmax = std::max (vmax, v);
  }
  const bool inside = umin >= margin && vmin >= margin && umax <= k.width - 1 - margin && vmax <= k.height - 1 - margin;
  u0 = std::max (0, static_cast<int> (std::floor (umin)) - margin);
  v0 = std::max (0, static_cast<int> (std::floor (vmin)) - margin);
  u1 = std::min (k.width, static_cast<int> (std::ceil (umax)) + margin + 1);
  v1 = std::min (k.height, static_cast<int> (std::ceil (vmax)) + margin + 1);
  return inside;
}

/// What a pixel of the noise-free render sees.
enum PixelState : std::uint8_t
{
  EMPTY = 0,    // background (table or nothing): removed
  OBJECT = 1,   // measured object surface
  OCCLUDED = 2, // the occluder is in front: segmented away
  SHADOWED = 3  // projector cannot illuminate it: no depth
};

struct RenderInput
{
  const SolidUnion* object = nullptr;
  const SolidUnion* occluder = nullptr;
  Camera camera;
  int u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  bool remove_plane = true;
  double occlusion_target = 0.0;
  // Occluder placement (world): a box standing on the plane, slid sideways
  // until the target fraction of the object's pixels is hidden.
  bool has_occluder = false;
  Vec3 occluder_base = Vec3::Zero ();
  Vec3 occluder_side = Vec3::UnitX ();
  Vec3 occluder_half = Vec3::Zero ();
  double occluder_yaw = 0.0;
  double occluder_slide = 0.0;
};

struct RenderOutput
{
  std::size_t object_pixels = 0;
  std::size_t occluded_pixels = 0;
};

/// Mixes unit-variance white noise \a g (W x H, row-major) with its
/// Gaussian-smoothed version (std \a sigma_px pixels, separable, truncated at
/// 3 sigma): the result has unit variance per pixel, a white share
/// \a white_fraction of it, the rest correlated over about sigma_px pixels.
void
correlateNoise (std::vector<double>& g, int W, int H, double sigma_px, double white_fraction)
{
  const int r = std::max (1, static_cast<int> (std::ceil (3.0 * sigma_px)));
  std::vector<double> w (2 * r + 1);
  for (int k = -r; k <= r; ++k)
    w[static_cast<std::size_t> (k + r)] = std::exp (-0.5 * k * k / (sigma_px * sigma_px));
  // Horizontal then vertical pass, each normalized by the root of the sum of
  // the squared weights it used, so every pass keeps unit variance.
  auto pass = [&] (const std::vector<double>& in, std::vector<double>& out, bool horizontal) {
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
      {
        double acc = 0.0, w2 = 0.0;
        for (int k = -r; k <= r; ++k)
        {
          const int xx = horizontal ? x + k : x, yy = horizontal ? y : y + k;
          if (xx < 0 || xx >= W || yy < 0 || yy >= H)
            continue;
          const double wk = w[static_cast<std::size_t> (k + r)];
          acc += wk * in[static_cast<std::size_t> (yy) * W + xx];
          w2 += wk * wk;
        }
        out[static_cast<std::size_t> (y) * W + x] = acc / std::sqrt (w2);
      }
  };
  std::vector<double> tmp (g.size ()), smooth (g.size ());
  pass (g, tmp, true);
  pass (tmp, smooth, false);
  const double a = std::sqrt (1.0 - white_fraction), b = std::sqrt (white_fraction);
  for (std::size_t i = 0; i < g.size (); ++i)
    g[i] = a * smooth[i] + b * g[i];
}

/// The noise-free buffers of a render rectangle: per pixel what it sees, its depth, incidence angle and point.
struct RenderBuffers
{
  explicit RenderBuffers (const RenderInput& in)
      : u0 (in.u0), u1 (in.u1), v0 (in.v0), v1 (in.v1), W (in.u1 - in.u0), H (in.v1 - in.v0),
        n (static_cast<std::size_t> (W) * H), state (n, EMPTY), depth (n, 0.f), theta (n, 0.f), point (n, Vec3::Zero ())
  {}
  /// Index of pixel (u, v); n outside the rectangle.
  std::size_t
  at (int u, int v) const
  {
    if (u < u0 || u >= u1 || v < v0 || v >= v1)
      return n;
    return static_cast<std::size_t> (v - v0) * W + (u - u0);
  }
  int u0, u1, v0, v1, W, H;
  std::size_t n;
  std::vector<std::uint8_t> state; // PixelState
  std::vector<float> depth, theta; // along the optical axis; incidence angle
  std::vector<Vec3> point;         // world point seen
};

/// Casts every pixel's ray at the object: what it sees, its depth along the optical axis, incidence angle, point.
void
castObjectRays (const KinectIntrinsics& K, const RenderInput& in, RenderBuffers& buf, RenderOutput& out)
{
  const Vec3 eye = in.camera.pose.translation ();
  const Vec3 optical = in.camera.pose.linear ().col (2);
  for (int v = in.v0; v < in.v1; ++v)
    for (int u = in.u0; u < in.u1; ++u)
    {
      const std::size_t i = buf.at (u, v);
      const Ray ray (eye, in.camera.ray (K, u, v));
      Hit hit;
      if (!in.object->intersect (ray, 1e-6, 1e3, hit))
        continue;
      buf.state[i] = OBJECT;
      buf.point[i] = ray.o + hit.t * ray.d;
      buf.depth[i] = static_cast<float> (hit.t * ray.d.dot (optical));
      const double c = std::min (1.0, std::abs (hit.n.dot (ray.d)));
      buf.theta[i] = static_cast<float> (std::acos (c));
      ++out.object_pixels;
    }
}

/// The occluder box slid sideways by \a slide from its base.
SolidPtr
occluderBox (const RenderInput& in, double slide)
{
  return internal::makeBox (in.occluder_base + in.occluder_side * slide, rotZ (in.occluder_yaw), in.occluder_half);
}

/// The fraction of the object's pixels the occluder slid by \a slide hides (marked in \a mark if given).
double
hiddenFraction (const RenderInput& in, const RenderBuffers& buf, std::size_t object_pixels, double slide,
                std::vector<std::uint8_t>* mark)
{
  const Vec3 eye = in.camera.pose.translation ();
  internal::SolidUnion occ;
  occ.add (occluderBox (in, slide));
  std::size_t hidden = 0;
  for (std::size_t i = 0; i < buf.n; ++i)
  {
    if (buf.state[i] != OBJECT)
      continue;
    const Vec3 to = buf.point[i] - eye;
    const double len = to.norm ();
    if (occ.occludes (Ray (eye, to / len), 1e-6, len - 1e-6))
    {
      ++hidden;
      if (mark)
        (*mark)[i] = 1;
    }
  }
  return static_cast<double> (hidden) / static_cast<double> (object_pixels);
}

/// Slides the occluder sideways (bisection on its offset) until it hides the target fraction (which grows
/// monotonically with the offset), marks the hidden pixels, and keeps the placed occluder in \a storage.
void
placeOccluder (RenderInput& in, RenderBuffers& buf, RenderOutput& out, internal::SolidUnion& storage)
{
  // Start far to the side (nothing hidden) and move towards the centre.
  double lo = in.occluder_slide, hi = 0.0;
  if (hiddenFraction (in, buf, out.object_pixels, hi, nullptr) > in.occlusion_target)
    for (int it = 0; it < 22; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      (hiddenFraction (in, buf, out.object_pixels, mid, nullptr) >= in.occlusion_target ? hi : lo) = mid;
    }
  std::vector<std::uint8_t> mark (buf.n, 0);
  hiddenFraction (in, buf, out.object_pixels, hi, &mark);
  for (std::size_t i = 0; i < buf.n; ++i)
    if (mark[i])
    {
      buf.state[i] = OCCLUDED;
      ++out.occluded_pixels;
    }
  // Keep the placed occluder for the projector shadows.
  storage.add (occluderBox (in, hi));
  in.occluder = &storage;
}

/// Projector shadows: the IR projector sits one baseline to the camera's
/// right; surfaces it cannot see carry no speckle and get no depth.
void
markProjectorShadows (const KinectNoiseModel& noise, const RenderInput& in, RenderBuffers& buf)
{
  const Vec3 eye = in.camera.pose.translation ();
  const Vec3 projector = eye + in.camera.pose.linear ().col (0) * noise.baseline;
  for (std::size_t i = 0; i < buf.n; ++i)
  {
    if (buf.state[i] != OBJECT)
      continue;
    const Vec3 to = projector - buf.point[i];
    const double len = to.norm ();
    const Ray ray (buf.point[i], to / len);
    if (in.object->occludes (ray, 1e-4, len) || (in.occluder && in.occluder->occludes (ray, 1e-4, len)))
      buf.state[i] = SHADOWED;
  }
}

/// Adds the camera-frame point of a pixel's depth (within the working range, off the plane if asked) and its pixel.
struct PointEmitter
{
  void
  operator() (int u, int v, double z) const
  {
    if (z < kMinRange || z > kMaxRange)
      return;
    const Vec3 pc ((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z);
    if (remove_plane && (Rwc * pc + eye).z () < kPlaneRemovalThreshold)
      return;
    cloud.push_back (
        pcl::PointXYZ (static_cast<float> (pc.x ()), static_cast<float> (pc.y ()), static_cast<float> (pc.z ())));
    pixels.emplace_back (static_cast<std::uint16_t> (u), static_cast<std::uint16_t> (v));
  }
  const KinectIntrinsics& K;
  Vec3 eye;
  Mat3 Rwc; // camera to world
  bool remove_plane;
  pcl::PointCloud<pcl::PointXYZ>& cloud;
  std::vector<std::pair<std::uint16_t, std::uint16_t>>& pixels;
};

/// Without noise: every object pixel's exact depth.
void
emitNoiseFree (const RenderBuffers& buf, const PointEmitter& emit)
{
  for (int v = buf.v0; v < buf.v1; ++v)
    for (int u = buf.u0; u < buf.u1; ++u)
    {
      const std::size_t i = buf.at (u, v);
      if (buf.state[i] == OBJECT)
        emit (u, v, buf.depth[i]);
    }
}

/// The noise draws of every pixel: lateral (u, v), dropout and axial (z).
struct PixelDraws
{
  std::vector<double> u, v, drop, z;
};

/// Four draws per pixel, always, in pixel order, so the streams of
/// neighbouring pixels never shift; then the correlated part (if any).
PixelDraws
drawPixelNoise (Random& rng, const KinectNoiseModel& noise, const RenderBuffers& buf)
{
  const std::size_t n = buf.n;
  PixelDraws d{std::vector<double> (n), std::vector<double> (n), std::vector<double> (n), std::vector<double> (n)};
  for (std::size_t i = 0; i < n; ++i)
  {
    d.u[i] = rng.normal ();
    d.v[i] = rng.normal ();
    d.drop[i] = rng.uniform ();
    d.z[i] = rng.normal ();
  }
  if (noise.correlation_pixels > 0.0)
  {
    correlateNoise (d.u, buf.W, buf.H, noise.correlation_pixels, noise.white_fraction);
    correlateNoise (d.v, buf.W, buf.H, noise.correlation_pixels, noise.white_fraction);
    correlateNoise (d.z, buf.W, buf.H, noise.correlation_pixels, noise.white_fraction);
  }
  return d;
}

/// The depth and incidence angle pixel (u, v) measures at its laterally jittered position (draws \a gu, \a gv);
/// false if it measures nothing.
bool
measureSurface (const RenderBuffers& buf, int u, int v, double gu, double gv, double& z, double& th)
{
  const std::size_t n = buf.n, self = buf.at (u, v);
  const std::vector<std::uint8_t>& state = buf.state;
  const std::vector<float>&depth = buf.depth, &theta = buf.theta;
  const double th0 = state[self] == OBJECT ? theta[self] : 0.0;
  // Lateral noise: the pixel measures the surface at a jittered position.
  const double sl = KinectNoiseModel::lateralSigmaPixels (th0);
  const double fu = u + sl * gu, fv = v + sl * gv;
  const int iu = static_cast<int> (std::floor (fu)), iv = static_cast<int> (std::floor (fv));
  const std::size_t c00 = buf.at (iu, iv), c10 = buf.at (iu + 1, iv), c01 = buf.at (iu, iv + 1),
                    c11 = buf.at (iu + 1, iv + 1);
  const bool all = c00 < n && c10 < n && c01 < n && c11 < n && state[c00] == OBJECT && state[c10] == OBJECT &&
                   state[c01] == OBJECT && state[c11] == OBJECT;
  if (all && std::max ({depth[c00], depth[c10], depth[c01], depth[c11]}) -
                     std::min ({depth[c00], depth[c10], depth[c01], depth[c11]}) <
                 0.02f)
  {
    // On one surface: interpolate.
    const double a = fu - iu, b = fv - iv;
    z = (1 - a) * (1 - b) * depth[c00] + a * (1 - b) * depth[c10] + (1 - a) * b * depth[c01] + a * b * depth[c11];
    th = (1 - a) * (1 - b) * theta[c00] + a * (1 - b) * theta[c10] + (1 - a) * b * theta[c01] + a * b * theta[c11];
    return true;
  }
  // At a depth edge the nearest sample wins: silhouettes fray by a pixel or so.
  const std::size_t c = buf.at (static_cast<int> (std::lround (fu)), static_cast<int> (std::lround (fv)));
  if (c >= n || state[c] != OBJECT)
    return false;
  z = depth[c];
  th = theta[c];
  return true;
}

/// Dropout at grazing angles (draw \a drop), axial noise (draw \a gz) and disparity quantization of the
/// measured depth \a z; false if the pixel gets no depth.
bool
noisyDepth (const KinectNoiseModel& noise, double focal, double z, double th, double drop, double gz, double& zq)
{
  // Dropout at grazing angles.
  if (th >= noise.dropout_end)
    return false;
  if (th > noise.dropout_begin && drop < (th - noise.dropout_begin) / (noise.dropout_end - noise.dropout_begin))
    return false;
  // Axial noise. The model's sigma was fit to real (quantized) Kinect
  // depth, so the Gaussian part is reduced by the quantization's own
  // variance (dz^2 / 12): the total then follows the model.
  const double sigma = noise.sigmaAt (z, th, focal);
  const double step = noise.depthStep (z, focal);
  const double sg = std::sqrt (std::max (sigma * sigma - step * step / 12.0, 0.25 * sigma * sigma));
  const double zn = z + sg * gz;
  if (zn <= 0.0)
    return false;
  zq = zn;
  if (noise.disparity_step > 0.0)
  {
    const double fb = focal * noise.baseline;
    const double d = std::round (fb / zn / noise.disparity_step) * noise.disparity_step;
    if (d <= 0.0)
      return false;
    zq = fb / d;
  }
  return true;
}

/// With noise: every pixel's measurement, in pixel order.
void
emitNoisy (const KinectNoiseModel& noise, double focal, const PixelDraws& draws, const RenderBuffers& buf,
           const PointEmitter& emit)
{
  for (int v = buf.v0; v < buf.v1; ++v)
    for (int u = buf.u0; u < buf.u1; ++u)
    {
      const std::size_t self = buf.at (u, v);
      double z, th, zq;
      if (measureSurface (buf, u, v, draws.u[self], draws.v[self], z, th) &&
          noisyDepth (noise, focal, z, th, draws.drop[self], draws.z[self], zq))
        emit (u, v, zq);
    }
}

/// Noise-free buffers of the render rectangle, then the Kinect noise model.
void
render (const KinectIntrinsics& K, const KinectNoiseModel& noise, RenderInput in, Random& rng,
        pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<std::pair<std::uint16_t, std::uint16_t>>& pixels,
        RenderOutput& out)
{
  cloud.clear ();
  pixels.clear ();
  if (in.u1 - in.u0 <= 0 || in.v1 - in.v0 <= 0)
    return;
  RenderBuffers buf (in);
  castObjectRays (K, in, buf, out);
  // The occluder hides its target fraction of the object's pixels.
  internal::SolidUnion occluder_storage;
  if (in.has_occluder && out.object_pixels > 0)
    placeOccluder (in, buf, out, occluder_storage);
  if (noise.enabled && noise.projector_shadow)
    markProjectorShadows (noise, in, buf);
  const PointEmitter emit{K, in.camera.pose.translation (), in.camera.pose.linear (), in.remove_plane, cloud, pixels};
  if (!noise.enabled)
    emitNoiseFree (buf, emit);
  else
    emitNoisy (noise, K.fx, drawPixelNoise (rng, noise, buf), buf, emit);
}
} // namespace

// ---------------------------------------------------------------------------

const std::vector<ShapeCategory>&
allShapeCategories ()
{
  static const std::vector<ShapeCategory> all = {ShapeCategory::SACK,  ShapeCategory::CAN,  ShapeCategory::BOX,
                                                 ShapeCategory::TEDDY, ShapeCategory::BALL, ShapeCategory::AMPHORA,
                                                 ShapeCategory::PLATE};
  return all;
}

std::string
shapeCategoryName (ShapeCategory category)
{
  const auto i = static_cast<std::size_t> (category);
  return i < kNumShapeCategories ? kNames[i] : "unknown";
}

bool
parseShapeCategory (const std::string& name, ShapeCategory& category)
{
  for (std::size_t i = 0; i < kNumShapeCategories; ++i)
    if (name == kNames[i])
    {
      category = static_cast<ShapeCategory> (i);
      return true;
    }
  return false;
}

namespace
{
/// theta / (pi/2 - theta), the incidence term of Nguyen et al. (theta clamped short of 90 deg).
double
grazingRatio (double theta)
{
  const double t = std::min (std::abs (theta), 0.5 * kPi - 1e-3);
  return t / (0.5 * kPi - t);
}

/// The incidence-angle part of the axial sigma (m).
double
incidenceSigma (double z, double theta)
{
  const double g = grazingRatio (theta);
  return 0.0001 / std::sqrt (std::max (z, 1e-3)) * g * g;
}
} // namespace

double
KinectNoiseModel::axialSigma (double z, double theta)
{
  return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4) + incidenceSigma (z, theta);
}

double
KinectNoiseModel::sigmaAt (double z, double theta, double focal) const
{
  if (!(stereo_disparity_sigma > 0.0))
    return axialSigma (z, theta);
  return z * z / (focal * baseline) * stereo_disparity_sigma + incidenceSigma (z, theta);
}

DepthSensor
kinectV1Sensor ()
{
  DepthSensor s;
  s.name = "kinect_v1";
  return s;
}

DepthSensor
activeStereoSensor ()
{
  DepthSensor s;
  s.name = "active_stereo";
  s.intrinsics.width = 848;
  s.intrinsics.height = 480;
  s.intrinsics.fx = s.intrinsics.fy = 427.0;
  s.intrinsics.cx = 423.5;
  s.intrinsics.cy = 239.5;
  s.noise.baseline = 0.05;
  s.noise.disparity_step = 1.0 / 32.0;
  s.noise.stereo_disparity_sigma = 0.08;
  s.noise.correlation_pixels = 2.5;
  s.noise.white_fraction = 0.1;
  return s;
}

const std::vector<DepthSensor>&
allDepthSensors ()
{
  static const std::vector<DepthSensor> all = {kinectV1Sensor (), activeStereoSensor ()};
  return all;
}

bool
depthSensorByName (const std::string& name, DepthSensor& sensor)
{
  for (const DepthSensor& s : allDepthSensors ())
    if (s.name == name)
    {
      sensor = s;
      return true;
    }
  return false;
}

double
KinectNoiseModel::lateralSigmaPixels (double theta)
{
  // 0.035 theta / (pi/2 - theta), in the order the dataset bytes were made with.
  const double t = std::min (std::abs (theta), 0.5 * kPi - 1e-3);
  return 0.8 + 0.035 * t / (0.5 * kPi - t);
}

double
KinectNoiseModel::depthStep (double z, double focal) const
{
  return z * z / (focal * baseline) * disparity_step;
}

namespace
{
/// The image border at one side of the object (0 left, 1 right, 2 top, 3
/// bottom): the points whose pixel lies beyond \a share of the visible
/// pixels' extent from that side are dropped, as pixels outside the image
/// (the others keep their depth and noise). Returns the share applied.
double
cutAtImageBorder (double share, int side, pcl::PointCloud<pcl::PointXYZ>& cloud,
                  std::vector<std::pair<std::uint16_t, std::uint16_t>>& pixels)
{
  if (pixels.empty ())
    return 0.0;
  int lo = 1 << 30, hi = -1;
  const bool along_u = side < 2;
  for (const auto& p : pixels)
  {
    const int c = along_u ? p.first : p.second;
    lo = std::min (lo, c);
    hi = std::max (hi, c);
  }
  const double edge = (side % 2 == 0) ? lo + share * (hi - lo) : hi - share * (hi - lo);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < pixels.size (); ++i)
  {
    const int c = along_u ? pixels[i].first : pixels[i].second;
    if ((side % 2 == 0) ? c < edge : c > edge)
      continue;
    cloud.points[kept] = cloud.points[i];
    pixels[kept] = pixels[i];
    ++kept;
  }
  cloud.resize (kept);
  pixels.resize (kept);
  return share;
}
} // namespace

bool
SyntheticScanGenerator::checkSettings (const std::string& method) const
{
  const char* problem = nullptr;
  if (!(min_distance_ > 0.0 && max_distance_ >= min_distance_))
    problem = "the distance range must satisfy 0 < min <= max";
  else if (!(min_elevation_ > 0.0 && max_elevation_ >= min_elevation_ && max_elevation_ < 0.5 * kPi))
    problem = "the elevation range must satisfy 0 < min <= max < pi/2";
  else if (!(max_occlusion_ >= 0.0 && max_occlusion_ < 1.0))
    problem = "the maximum occlusion must be in [0, 1)";
  else if (!(max_border_cut_ >= 0.0 && max_border_cut_ <= 0.9))
    problem = "the maximum border cut must be in [0, 0.9]";
  else if (intrinsics_.width <= 0 || intrinsics_.height <= 0 || intrinsics_.width > 65535 ||
           intrinsics_.height > 65535 || !(intrinsics_.fx > 0.0) || !(intrinsics_.fy > 0.0))
    problem = "invalid intrinsics";
  else if (noise_.enabled &&
           !(noise_.baseline > 0.0 && noise_.disparity_step >= 0.0 && noise_.dropout_begin < noise_.dropout_end))
    problem = "invalid noise model";
  if (problem)
  {
    PCL_ERROR ("[pcl::shape_motif::%s::%s] %s\n", getClassName ().c_str (), method.c_str (), problem);
    return false;
  }
  return true;
}

namespace
{
/// The generator's camera ranges and maxima that the draws of a view use.
struct ViewRanges
{
  double min_distance, max_distance, min_elevation, max_elevation, max_occlusion, max_border_cut;
};

/// The draws of one view, in stream order: the viewpoint, the occluder, the image border.
struct ViewDraws
{
  double azimuth = 0.0, elevation = 0.0, distance = 0.0, roll = 0.0;
  Vec3 jitter = Vec3::Zero (); // of the camera's target
  bool occ_wanted = false;
  double occ_target = 0.0, occ_rel_height = 0.0, occ_thick = 0.0, occ_gap = 0.0, occ_side = 0.0;
  bool cut_wanted = false;
  double cut_share = 0.0;
  int cut_side = 0;
};

/// Draws a view around an object \a height tall, then its occluder and image border (all always made).
ViewDraws
drawView (Random& view_rng, double height, const ViewRanges& r)
{
  ViewDraws d;
  // Viewpoint on the upper hemisphere around the object.
  d.azimuth = view_rng.uniform (0.0, 2.0 * kPi);
  d.elevation = view_rng.uniform (r.min_elevation, r.max_elevation);
  d.distance = view_rng.uniform (r.min_distance, r.max_distance);
  d.roll = std::clamp (view_rng.normal () * 0.05, -0.15, 0.15);
  d.jitter =
      Vec3 (view_rng.uniform (-0.03, 0.03), view_rng.uniform (-0.03, 0.03), view_rng.uniform (-0.25, 0.25) * height);
  // Occluder draws (always made, so the stream does not depend on the outcome).
  d.occ_wanted = view_rng.chance (0.5);
  d.occ_target = view_rng.uniform () * r.max_occlusion;
  // Relative occluder height: > 1 blocks the line of sight to the object's top.
  d.occ_rel_height = view_rng.chance (0.5) ? view_rng.uniform (1.0, 1.3) : view_rng.uniform (0.4, 0.9);
  d.occ_thick = view_rng.uniform (0.02, 0.05);
  d.occ_gap = view_rng.uniform (0.02, 0.08);
  d.occ_side = view_rng.chance (0.5) ? 1.0 : -1.0;
  // Image-border draws: the last of the view stream, so that views without
  // a cut are the views of before.
  d.cut_wanted = view_rng.chance (0.5);
  d.cut_share = view_rng.uniform () * r.max_border_cut;
  d.cut_side = std::min (3, static_cast<int> (view_rng.uniform () * 4.0));
  return d;
}

/// Keeps the whole object in view: backs the camera off (beyond the range if need be) until its box fits;
/// sets the camera and the render rectangle of \a in.
void
fitCamera (const KinectIntrinsics& K, const Aabb& box, const Vec3& centre, const Vec3& dir, ViewDraws& d,
           RenderInput& in)
{
  Camera cam;
  int u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  for (int attempt = 0; attempt < 40; ++attempt)
  {
    const Vec3 target = centre + (attempt == 0 ? d.jitter : Vec3 (0, 0, 0));
    cam = lookAt (target + dir * d.distance, target, d.roll);
    if (projectBox (K, cam, box, 3, u0, u1, v0, v1))
      break;
    if (attempt > 0)
      d.distance *= 1.05;
  }
  in.camera = cam;
  in.u0 = u0;
  in.u1 = u1;
  in.v0 = v0;
  in.v1 = v1;
}

/// The occluder (if the view wants one) stands on the table between camera and object, facing the camera.
void
setOccluder (const ViewDraws& d, const Aabb& box, const Vec3& centre, const Vec3& dir, double max_occlusion,
             RenderInput& in)
{
  const double height = box.hi.z ();
  const Vec3 horiz = Vec3 (dir.x (), dir.y (), 0.0).normalized ();
  const double obj_radius = 0.5 * std::hypot (box.hi.x () - box.lo.x (), box.hi.y () - box.lo.y ());
  const double gap = obj_radius + d.occ_gap + d.occ_thick;
  const double cam_horizontal = d.distance * std::cos (d.elevation);
  // It stays in the object's half of the way to the camera and at most 2.5
  // object heights tall (a wall next to the camera would cast a projector
  // shadow over the whole object); the fraction it hides is what is reported.
  if (!(max_occlusion > 0.0 && d.occ_wanted && d.occ_target > 0.0 && gap + d.occ_thick < 0.5 * cam_horizontal))
    return;
  // Height at which the line of sight to the object's top crosses the occluder.
  const double sight = height + (gap + 0.5 * d.occ_thick) * std::tan (d.elevation);
  const double occ_height = std::min (d.occ_rel_height * sight, std::max (2.5 * height, 0.15));
  in.has_occluder = true;
  in.occlusion_target = d.occ_target;
  const double width = 0.5;
  in.occluder_half = Vec3 (0.5 * d.occ_thick, 0.5 * width, 0.5 * occ_height);
  in.occluder_yaw = std::atan2 (horiz.y (), horiz.x ());
  in.occluder_side = Vec3 (-horiz.y (), horiz.x (), 0.0) * d.occ_side;
  in.occluder_base = Vec3 (centre.x (), centre.y (), 0.0) + horiz * gap + Vec3 (0, 0, 0.5 * occ_height);
  in.occluder_slide = -(0.5 * width + 2.0 * obj_radius + 0.1);
}
} // namespace

SyntheticInstance
SyntheticScanGenerator::getInstance (ShapeCategory category, int instance) const
{
  const InstanceShape shape = drawInstance (seed_, category, instance);
  SyntheticInstance info = shape.info;
  // The extent of the built object (a teddy's pose varies a little per view: view 0's).
  Random view_rng (internal::hashIds (
      {seed_, kViewStream, static_cast<std::uint64_t> (category), static_cast<std::uint64_t> (instance), 0}));
  const Aabb box = buildObject (shape, view_rng).bounds ();
  info.extent = box.hi - box.lo;
  return info;
}

bool
SyntheticScanGenerator::generate (const SyntheticScanId& id, SyntheticScan& scan) const
{
  scan = SyntheticScan ();
  scan.id = id;
  scan.cloud.reset (new pcl::PointCloud<pcl::PointXYZ>);
  if (!checkSettings ("generate"))
    return false;
  if (id.instance < 0 || id.view < 0 || static_cast<std::size_t> (id.category) >= kNumShapeCategories)
  {
    PCL_ERROR ("[pcl::shape_motif::%s::generate] invalid scan id (instance %d, view %d)\n", getClassName ().c_str (),
               id.instance, id.view);
    return false;
  }
  const InstanceShape shape = drawInstance (seed_, id.category, id.instance);
  scan.instance = shape.info;
  const auto cat = static_cast<std::uint64_t> (id.category), inst = static_cast<std::uint64_t> (id.instance),
             view = static_cast<std::uint64_t> (id.view);
  const ViewRanges ranges{min_distance_,  max_distance_,  min_elevation_,
                          max_elevation_, max_occlusion_, max_border_cut_};
  // A view that shows (almost) nothing -- the object hidden by the occluder
  // or in its projector shadow -- is drawn again from the next sub-stream
  // (attempt 0 is the plain (seed, category, instance, view) stream).
  for (std::uint64_t attempt = 0;; ++attempt)
  {
    Random view_rng (attempt == 0 ? internal::hashIds ({seed_, kViewStream, cat, inst, view})
                                  : internal::hashIds ({seed_, kViewStream, cat, inst, view, attempt}));
    Random noise_rng (attempt == 0 ? internal::hashIds ({seed_, kNoiseStream, cat, inst, view})
                                   : internal::hashIds ({seed_, kNoiseStream, cat, inst, view, attempt}));

    const SolidUnion object = buildObject (shape, view_rng);
    const Aabb& box = object.bounds ();
    scan.instance.extent = box.hi - box.lo;
    const Vec3 centre = 0.5 * (box.lo + box.hi);
    ViewDraws d = drawView (view_rng, box.hi.z (), ranges);
    const Vec3 dir (std::cos (d.elevation) * std::cos (d.azimuth), std::cos (d.elevation) * std::sin (d.azimuth),
                    std::sin (d.elevation));
    RenderInput in;
    in.object = &object;
    in.remove_plane = true;
    fitCamera (intrinsics_, box, centre, dir, d, in);
    scan.camera_pose = in.camera.pose;
    setOccluder (d, box, centre, dir, max_occlusion_, in);
    RenderOutput out;
    render (intrinsics_, noise_, in, noise_rng, *scan.cloud, scan.pixels, out);
    scan.border_cut = 0.0;
    if (max_border_cut_ > 0.0 && d.cut_wanted && d.cut_share > 0.0)
      scan.border_cut = cutAtImageBorder (d.cut_share, d.cut_side, *scan.cloud, scan.pixels);
    scan.occluded_fraction = out.object_pixels > 0
                                 ? static_cast<double> (out.occluded_pixels) / static_cast<double> (out.object_pixels)
                                 : 0.0;
    if (scan.cloud->size () >= kMinScanPoints || attempt + 1 >= kMaxViewAttempts)
      return true;
  }
}

bool
SyntheticScanGenerator::generatePlane (double distance, double tilt, std::uint64_t seed,
                                       pcl::PointCloud<pcl::PointXYZ>& cloud) const
{
  cloud.clear ();
  if (!checkSettings ("generatePlane"))
    return false;
  if (!(distance > 0.0) || !(std::abs (tilt) < 0.5 * kPi))
  {
    PCL_ERROR ("[pcl::shape_motif::%s::generatePlane] need distance > 0 and |tilt| < pi/2\n", getClassName ().c_str ());
    return false;
  }
  SolidUnion plane;
  const Mat3 R = rotY (tilt);
  plane.add (internal::makeBox (Vec3 (0, 0, distance) + R * Vec3 (0, 0, 0.05), R, Vec3 (20.0, 20.0, 0.05)));
  RenderInput in;
  in.object = &plane;
  in.u1 = intrinsics_.width;
  in.v1 = intrinsics_.height;
  in.remove_plane = false;
  Random rng (internal::hashIds ({seed, kPlaneStream}));
  std::vector<std::pair<std::uint16_t, std::uint16_t>> pixels;
  RenderOutput out;
  render (intrinsics_, noise_, in, rng, cloud, pixels, out);
  return true;
}

const std::vector<UnknownKind>&
allUnknownKinds ()
{
  static const std::vector<UnknownKind> kinds{UnknownKind::WALL,   UnknownKind::TABLE_EDGE, UnknownKind::ROOM_CORNER,
                                              UnknownKind::ROD,    UnknownKind::DOME,       UnknownKind::NOISE_BLOB,
                                              UnknownKind::CLUTTER};
  return kinds;
}

std::string
unknownKindName (UnknownKind kind)
{
  static const char* names[] = {"wall", "table_edge", "room_corner", "rod", "dome", "noise_blob", "clutter"};
  const auto i = static_cast<std::size_t> (kind);
  return i < sizeof (names) / sizeof (names[0]) ? names[i] : "invalid";
}

namespace
{
/// The description of an unknown candidate, written by its draw.
using UnknownText = char[160];

/// A candidate of no category before rendering: the solid, where the camera looks from, what is kept.
struct UnknownScene
{
  // World: support plane z = 0; the candidate around the origin.
  SolidUnion solid;
  Vec3 target = Vec3::Zero ();
  double distance = 0.0, elevation = 0.0, view_azimuth = 0.0;
  bool remove_plane = true;
  Eigen::Vector2d wall_half = Eigen::Vector2d::Zero (); // > 0: only this piece of a wall is kept
  Vec3 wall_axis = Vec3::UnitY ();
};

/// Not a surface: points scattered around a centre in front of the camera.
void
drawNoiseBlob (Random& rng, pcl::PointCloud<pcl::PointXYZ>& cloud, UnknownText& text)
{
  const double sd = rng.uniform (0.02, 0.08), range = rng.uniform (0.6, 1.5);
  const int n = static_cast<int> (rng.uniform (1000.0, 5000.0));
  const Vec3 c (rng.uniform (-0.2, 0.2) * range, rng.uniform (-0.15, 0.15) * range, range);
  cloud.reserve (n);
  for (int i = 0; i < n; ++i)
  {
    const Vec3 p = c + sd * Vec3 (rng.normal (), rng.normal (), rng.normal ());
    cloud.push_back (
        pcl::PointXYZ (static_cast<float> (p.x ()), static_cast<float> (p.y ()), static_cast<float> (p.z ())));
  }
  std::snprintf (text, sizeof (text), "noise blob: %d points, std %.3f m, at %.2f m", n, sd, range);
}

/// A piece w x h of a large wall: only the face, cut out of it the way a
/// clustering step cuts a patch out of a scene.
void
wallScene (Random& rng, double azimuth, UnknownScene& sc, UnknownText& text)
{
  const double w = rng.logUniform (0.1, 2.0), h = rng.logUniform (0.1, 1.5);
  const double yaw = azimuth + rng.uniform (-1.0, 1.0);
  const Mat3 R = rotZ (yaw);
  sc.target = Vec3 (0, 0, 1.0);
  sc.solid.add (internal::makeBox (sc.target - R * Vec3 (0.05, 0, 0), R, Vec3 (0.05, 5.0, 5.0)));
  sc.elevation = rng.uniform (0.0, 0.7);
  sc.distance = std::max (sc.distance, 0.8 * std::max (w, h) + 0.5);
  // Crop below: half extents along the wall and up.
  sc.wall_half = Eigen::Vector2d (0.5 * w, 0.5 * h);
  sc.wall_axis = R * Vec3::UnitY ();
  sc.remove_plane = false;
  std::snprintf (text, sizeof (text), "wall: %.2f x %.2f m", w, h);
}

/// A slab raised above the support plane: its top strip and front face.
void
tableEdgeScene (Random& rng, double azimuth, UnknownScene& sc, UnknownText& text)
{
  const double length = rng.uniform (0.6, 1.5), top = rng.uniform (0.05, 0.3), face = rng.uniform (0.03, 0.3);
  const double yaw = azimuth + rng.uniform (-0.6, 0.6);
  const Mat3 R = rotZ (yaw);
  const double z = face + 0.3;
  sc.solid.add (internal::makeBox (Vec3 (0, 0, z) + R * Vec3 (-0.5 * top, 0, -0.5 * face), R,
                                   Vec3 (0.5 * top, 0.5 * length, 0.5 * face)));
  sc.target = Vec3 (0, 0, z - 0.5 * face);
  std::snprintf (text, sizeof (text), "table edge: %.2f m long, top %.2f m, face %.2f m", length, top, face);
}

/// Two walls meeting at the origin and the floor between them, seen from inside the corner.
void
roomCornerScene (Random& rng, double azimuth, UnknownScene& sc, UnknownText& text)
{
  const double a = rng.uniform (0.3, 1.0), b = rng.uniform (0.3, 1.0), h = rng.uniform (0.3, 1.0);
  const double yaw = azimuth;
  const Mat3 R = rotZ (yaw);
  sc.solid.add (internal::makeBox (R * Vec3 (0.5 * a, -0.01, 0.5 * h), R, Vec3 (0.5 * a, 0.01, 0.5 * h)));
  sc.solid.add (internal::makeBox (R * Vec3 (-0.01, 0.5 * b, 0.5 * h), R, Vec3 (0.01, 0.5 * b, 0.5 * h)));
  sc.solid.add (internal::makeBox (R * Vec3 (0.5 * a, 0.5 * b, -0.01), R, Vec3 (0.5 * a, 0.5 * b, 0.01)));
  sc.remove_plane = false;
  sc.target = R * Vec3 (0.3 * a, 0.3 * b, 0.3 * h);
  // Seen from inside the corner: towards its open side.
  sc.view_azimuth = yaw + 0.25 * kPi + rng.uniform (-0.4, 0.4);
  std::snprintf (text, sizeof (text), "room corner: walls %.2f and %.2f m, %.2f m high", a, b, h);
}

/// A thin rod (a capsule) lying or leaning, lifted onto the plane.
void
rodScene (Random& rng, UnknownScene& sc, UnknownText& text)
{
  const double r = rng.uniform (0.005, 0.025), length = rng.uniform (0.4, 1.2);
  const double yaw = rng.uniform (0.0, kPi), tilt = rng.chance (0.5) ? 0.0 : rng.uniform (0.2, 1.4);
  const Vec3 axis (std::cos (tilt) * std::cos (yaw), std::cos (tilt) * std::sin (yaw), std::sin (tilt));
  const Vec3 a = Vec3 (0, 0, r + 0.002) - 0.5 * length * axis, b = a + length * axis;
  const Vec3 lift (0, 0, std::max (0.0, -std::min (a.z (), b.z ()) + r + 0.002));
  sc.solid.add (internal::makeCapsule (a + lift, b + lift, r));
  sc.target = 0.5 * (a + b) + lift;
  std::snprintf (text, sizeof (text), "rod: radius %.3f m, %.2f m long, tilt %.2f rad", r, length, tilt);
}

/// A large dome: a sphere half sunk into the plane.
void
domeScene (Random& rng, UnknownScene& sc, UnknownText& text)
{
  const double r = rng.uniform (0.4, 0.6);
  sc.solid.add (internal::makeEllipsoid (Vec3::Zero (), Mat3::Identity (), Vec3 (r, r, r)));
  sc.target = Vec3 (0, 0, 0.4 * r);
  sc.distance = std::max (sc.distance, 2.2 * r + 0.4);
  std::snprintf (text, sizeof (text), "dome: radius %.2f m", r);
}

/// Clutter: small boxes and ellipsoids scattered over and above the plane.
void
clutterScene (Random& rng, UnknownScene& sc, UnknownText& text)
{
  const int pieces = 5 + rng.index (16);
  const double spread = rng.uniform (0.2, 0.5);
  for (int i = 0; i < pieces; ++i)
  {
    const Vec3 c (rng.uniform (-0.5, 0.5) * spread, rng.uniform (-0.5, 0.5) * spread, rng.uniform (0.01, 0.3));
    const Vec3 half (rng.uniform (0.005, 0.02), rng.uniform (0.005, 0.02), rng.uniform (0.005, 0.02));
    if (rng.chance (0.5))
      sc.solid.add (internal::makeBox (c, rotZ (rng.uniform (0.0, kPi)) * rotX (rng.uniform (0.0, kPi)), half));
    else
      sc.solid.add (internal::makeEllipsoid (c, rotZ (rng.uniform (0.0, kPi)), half));
  }
  sc.target = Vec3 (0, 0, 0.15);
  std::snprintf (text, sizeof (text), "clutter: %d fragments over %.2f m", pieces, spread);
}

/// The camera's distance, elevation and azimuth, then the solid of the kind (a surface, not a noise blob).
void
drawUnknownScene (UnknownKind kind, Random& rng, UnknownScene& sc, UnknownText& text)
{
  sc.distance = rng.uniform (0.8, 1.8);
  sc.elevation = rng.uniform (0.26, 1.05);
  const double azimuth = rng.uniform (0.0, 2.0 * kPi);
  sc.view_azimuth = azimuth;
  switch (kind)
  {
  case UnknownKind::WALL:
    wallScene (rng, azimuth, sc, text);
    break;
  case UnknownKind::TABLE_EDGE:
    tableEdgeScene (rng, azimuth, sc, text);
    break;
  case UnknownKind::ROOM_CORNER:
    roomCornerScene (rng, azimuth, sc, text);
    break;
  case UnknownKind::ROD:
    rodScene (rng, sc, text);
    break;
  case UnknownKind::DOME:
    domeScene (rng, sc, text);
    break;
  case UnknownKind::CLUTTER:
  default:
    clutterScene (rng, sc, text);
    break;
  }
}

/// Keeps the w x h piece of the wall around the target (world frame).
void
keepWallPiece (const UnknownScene& sc, const Camera& camera, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  pcl::PointCloud<pcl::PointXYZ> kept;
  for (const auto& p : cloud)
  {
    const Vec3 d = camera.pose * p.getVector3fMap ().cast<double> () - sc.target;
    if (std::abs (d.dot (sc.wall_axis)) <= sc.wall_half.x () && std::abs (d.z ()) <= sc.wall_half.y ())
      kept.push_back (p);
  }
  cloud.swap (kept);
}

/// Renders the scene through the whole image, looking at its target (a wall cropped to its piece).
void
renderUnknownScene (const KinectIntrinsics& K, const KinectNoiseModel& noise, const UnknownScene& sc, Random& noise_rng,
                    pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  const Vec3 dir (std::cos (sc.elevation) * std::cos (sc.view_azimuth),
                  std::cos (sc.elevation) * std::sin (sc.view_azimuth), std::sin (sc.elevation));
  RenderInput in;
  in.object = &sc.solid;
  in.camera = lookAt (sc.target + dir * sc.distance, sc.target, 0.0);
  in.u1 = K.width;
  in.v1 = K.height;
  in.remove_plane = sc.remove_plane;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> pixels;
  RenderOutput out;
  render (K, noise, in, noise_rng, cloud, pixels, out);
  if (sc.wall_half.x () > 0.0)
    keepWallPiece (sc, in.camera, cloud);
}
} // namespace

bool
SyntheticScanGenerator::generateUnknown (UnknownKind kind, int instance, pcl::PointCloud<pcl::PointXYZ>& cloud,
                                         std::string* description) const
{
  cloud.clear ();
  if (description)
    description->clear ();
  if (!checkSettings ("generateUnknown"))
    return false;
  if (instance < 0 || static_cast<std::size_t> (kind) >= allUnknownKinds ().size ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::generateUnknown] invalid candidate (instance %d)\n", getClassName ().c_str (),
               instance);
    return false;
  }
  const auto k = static_cast<std::uint64_t> (kind), inst = static_cast<std::uint64_t> (instance);
  Random rng (internal::hashIds ({seed_, kUnknownStream, k, inst}));
  Random noise_rng (internal::hashIds ({seed_, kUnknownStream, k, inst, 1}));
  UnknownText text = "";
  if (kind == UnknownKind::NOISE_BLOB)
    drawNoiseBlob (rng, cloud, text);
  else
  {
    UnknownScene scene;
    drawUnknownScene (kind, rng, scene, text);
    renderUnknownScene (intrinsics_, noise_, scene, noise_rng, cloud);
  }
  cloud.width = static_cast<std::uint32_t> (cloud.size ());
  cloud.height = 1;
  cloud.is_dense = true;
  if (description)
    *description = text;
  return true;
}

} // namespace shape_motif
} // namespace pcl
