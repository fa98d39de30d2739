#include "synthetic/ray_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
bool
Aabb::clip (const Ray& r, double tmin, double tmax, double& t0, double& t1) const
{
  t0 = tmin;
  t1 = tmax;
  for (int i = 0; i < 3; ++i)
  {
    double a = (lo[i] - r.o[i]) * r.inv_d[i];
    double b = (hi[i] - r.o[i]) * r.inv_d[i];
    if (a > b)
      std::swap (a, b);
    // NaN (0 * inf) when the ray lies in a slab face: treat as inside.
    if (a > t0)
      t0 = a;
    if (b < t1)
      t1 = b;
    if (t0 > t1)
      return false;
  }
  return true;
}

namespace
{
/// Roots of A t^2 + B t + C = 0 in ascending order; returns their number.
int
solveQuadratic (double A, double B, double C, double& r0, double& r1)
{
  if (std::abs (A) < 1e-14)
  {
    if (std::abs (B) < 1e-14)
      return 0;
    r0 = r1 = -C / B;
    return 1;
  }
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0)
    return 0;
  // Numerically stable form (no cancellation between B and sqrt(disc)).
  const double q = -0.5 * (B + std::copysign (std::sqrt (disc), B));
  r0 = q / A;
  r1 = (q != 0.0) ? C / q : r0;
  if (r0 > r1)
    std::swap (r0, r1);
  return 2;
}

class Ellipsoid : public Solid
{
public:
  Ellipsoid (const Vec3& c, const Mat3& R, const Vec3& radii) : c_ (c), R_ (R), r_ (radii) {}

  bool
  intersect (const Ray& ray, double tmin, double tmax, Hit& hit) const override
  {
    const Vec3 o = (R_.transpose () * (ray.o - c_)).cwiseQuotient (r_);
    const Vec3 d = (R_.transpose () * ray.d).cwiseQuotient (r_);
    double t0, t1;
    if (solveQuadratic (d.squaredNorm (), 2.0 * o.dot (d), o.squaredNorm () - 1.0, t0, t1) == 0)
      return false;
    double t = t0 > tmin ? t0 : t1;
    if (t <= tmin || t >= tmax)
      return false;
    const Vec3 p = o + t * d; // on the unit sphere
    hit.t = t;
    hit.n = (R_ * p.cwiseQuotient (r_)).normalized ();
    return true;
  }

  Aabb
  bounds () const override
  {
    Vec3 half;
    for (int i = 0; i < 3; ++i)
      half[i] = (R_.row (i).transpose ().cwiseProduct (r_)).norm ();
    Aabb b;
    b.extend (c_ - half);
    b.extend (c_ + half);
    return b;
  }

  SolidPtr
  translated (const Vec3& offset) const override
  {
    return std::make_shared<Ellipsoid> (c_ + offset, R_, r_);
  }

private:
  Vec3 c_;
  Mat3 R_;
  Vec3 r_;
};

class Box : public Solid
{
public:
  Box (const Vec3& c, const Mat3& R, const Vec3& half) : c_ (c), R_ (R), h_ (half) {}

  bool
  intersect (const Ray& ray, double tmin, double tmax, Hit& hit) const override
  {
    const Vec3 o = R_.transpose () * (ray.o - c_);
    const Vec3 d = R_.transpose () * ray.d;
    double t_in = -std::numeric_limits<double>::infinity (), t_out = std::numeric_limits<double>::infinity ();
    int axis_in = 0, axis_out = 0;
    double sign_in = 1.0, sign_out = 1.0;
    for (int i = 0; i < 3; ++i)
    {
      if (std::abs (d[i]) < 1e-15)
      {
        if (std::abs (o[i]) > h_[i])
          return false;
        continue;
      }
      double a = (-h_[i] - o[i]) / d[i];
      double b = (h_[i] - o[i]) / d[i];
      double sa = -1.0, sb = 1.0;
      if (a > b)
      {
        std::swap (a, b);
        std::swap (sa, sb);
      }
      if (a > t_in)
      {
        t_in = a;
        axis_in = i;
        sign_in = sa;
      }
      if (b < t_out)
      {
        t_out = b;
        axis_out = i;
        sign_out = sb;
      }
    }
    if (t_in > t_out)
      return false;
    double t;
    Vec3 n = Vec3::Zero ();
    if (t_in > tmin)
    {
      t = t_in;
      n[axis_in] = sign_in;
    }
    else
    {
      t = t_out;
      n[axis_out] = sign_out;
    }
    if (t <= tmin || t >= tmax)
      return false;
    hit.t = t;
    hit.n = R_ * n;
    return true;
  }

  Aabb
  bounds () const override
  {
    const Vec3 half = R_.cwiseAbs () * h_;
    Aabb b;
    b.extend (c_ - half);
    b.extend (c_ + half);
    return b;
  }

  SolidPtr
  translated (const Vec3& offset) const override
  {
    return std::make_shared<Box> (c_ + offset, R_, h_);
  }

private:
  Vec3 c_;
  Mat3 R_;
  Vec3 h_;
};

class Capsule : public Solid
{
public:
  Capsule (const Vec3& a, const Vec3& b, double r) : a_ (a), b_ (b), r_ (r) {}

  bool
  intersect (const Ray& ray, double tmin, double tmax, Hit& hit) const override
  {
    const Vec3 ba = b_ - a_;
    const double baba = ba.squaredNorm ();
    double best = tmax;
    bool found = false;
    // Cylinder body: |(p - a) x ba|^2 = r^2 |ba|^2 with 0 < (p - a).ba < |ba|^2.
    {
      const Vec3 oa = ray.o - a_;
      const double bard = ba.dot (ray.d), baoa = ba.dot (oa);
      const double A = baba - bard * bard;
      const double B = 2.0 * (baba * ray.d.dot (oa) - baoa * bard);
      const double C = baba * oa.squaredNorm () - baoa * baoa - r_ * r_ * baba;
      double t[2];
      const int n = solveQuadratic (A, B, C, t[0], t[1]);
      for (int i = 0; i < n; ++i)
      {
        const double y = baoa + t[i] * bard;
        if (t[i] > tmin && t[i] < best && y > 0.0 && y < baba)
        {
          best = t[i];
          found = true;
        }
      }
    }
    // Spherical caps, each valid only on its own side of the body.
    for (int e = 0; e < 2; ++e)
    {
      const Vec3& c = e == 0 ? a_ : b_;
      const Vec3 oc = ray.o - c;
      double t[2];
      const int n = solveQuadratic (1.0, 2.0 * ray.d.dot (oc), oc.squaredNorm () - r_ * r_, t[0], t[1]);
      for (int i = 0; i < n; ++i)
      {
        if (t[i] <= tmin || t[i] >= best)
          continue;
        const double y = (ray.o + t[i] * ray.d - a_).dot (ba);
        if ((e == 0 && y <= 0.0) || (e == 1 && y >= baba))
        {
          best = t[i];
          found = true;
        }
      }
    }
    if (!found)
      return false;
    const Vec3 p = ray.o + best * ray.d;
    const double s = std::clamp ((p - a_).dot (ba) / baba, 0.0, 1.0);
    hit.t = best;
    hit.n = (p - (a_ + s * ba)).normalized ();
    return true;
  }

  Aabb
  bounds () const override
  {
    Aabb b;
    b.extend (a_.cwiseMin (b_) - Vec3::Constant (r_));
    b.extend (a_.cwiseMax (b_) + Vec3::Constant (r_));
    return b;
  }

  SolidPtr
  translated (const Vec3& offset) const override
  {
    return std::make_shared<Capsule> (a_ + offset, b_ + offset, r_);
  }

private:
  Vec3 a_, b_;
  double r_;
};

class Revolution : public Solid
{
public:
  Revolution (const Vec3& base, const std::vector<Eigen::Vector2d>& profile) : base_ (base), profile_ (profile)
  {
    for (std::size_t i = 0; i + 1 < profile_.size (); ++i)
    {
      const Eigen::Vector2d& p = profile_[i];
      const Eigen::Vector2d& q = profile_[i + 1];
      Edge e;
      e.r0 = p.x ();
      e.z0 = p.y ();
      e.r1 = q.x ();
      e.z1 = q.y ();
      const Eigen::Vector2d dir = q - p;
      if (dir.norm () < 1e-12)
        continue;
      const Eigen::Vector2d n = Eigen::Vector2d (-dir.y (), dir.x ()).normalized ();
      e.nr = n.x ();
      e.nz = n.y ();
      e.flat = std::abs (dir.y ()) < 1e-12;
      if (!e.flat)
      {
        e.slope = dir.x () / dir.y ();
        e.offset = e.r0 - e.slope * e.z0;
      }
      e.zlo = std::min (e.z0, e.z1);
      e.zhi = std::max (e.z0, e.z1);
      e.rlo = std::min (e.r0, e.r1);
      e.rhi = std::max (e.r0, e.r1);
      edges_.push_back (e);
      r_max_ = std::max (r_max_, e.rhi);
      z_lo_ = std::min (z_lo_, e.zlo);
      z_hi_ = std::max (z_hi_, e.zhi);
    }
  }

  bool
  intersect (const Ray& ray, double tmin, double tmax, Hit& hit) const override
  {
    const double X0 = ray.o.x () - base_.x (), Y0 = ray.o.y () - base_.y (), Z0 = ray.o.z () - base_.z ();
    const double dx = ray.d.x (), dy = ray.d.y (), dz = ray.d.z ();
    // Bounding cylinder first: most edges are skipped for rays that miss it.
    const double a_xy = dx * dx + dy * dy;
    double best = tmax;
    const Edge* best_edge = nullptr;
    {
      double c0, c1;
      const int n = solveQuadratic (a_xy, 2.0 * (X0 * dx + Y0 * dy), X0 * X0 + Y0 * Y0 - r_max_ * r_max_, c0, c1);
      if (n == 0 && X0 * X0 + Y0 * Y0 > r_max_ * r_max_)
        return false;
      if (n > 0 && (c1 <= tmin || c0 >= tmax))
        return false;
    }
    for (const Edge& e : edges_)
    {
      if (e.flat)
      {
        if (std::abs (dz) < 1e-15)
          continue;
        const double t = (e.z0 - Z0) / dz;
        if (t <= tmin || t >= best)
          continue;
        const double X = X0 + t * dx, Y = Y0 + t * dy;
        const double rr = X * X + Y * Y;
        if (rr >= e.rlo * e.rlo && rr <= e.rhi * e.rhi)
        {
          best = t;
          best_edge = &e;
        }
        continue;
      }
      // Cone r = offset + slope z: X^2 + Y^2 = (offset + slope Z)^2.
      const double w0 = e.offset + e.slope * Z0, wd = e.slope * dz;
      double t[2];
      const int n =
          solveQuadratic (a_xy - wd * wd, 2.0 * (X0 * dx + Y0 * dy - w0 * wd), X0 * X0 + Y0 * Y0 - w0 * w0, t[0], t[1]);
      for (int i = 0; i < n; ++i)
      {
        if (t[i] <= tmin || t[i] >= best)
          continue;
        const double Z = Z0 + t[i] * dz;
        if (Z < e.zlo || Z > e.zhi || w0 + t[i] * wd < 0.0)
          continue;
        best = t[i];
        best_edge = &e;
      }
    }
    if (!best_edge)
      return false;
    const double X = X0 + best * dx, Y = Y0 + best * dy;
    const double rho = std::sqrt (X * X + Y * Y);
    Vec3 n (0.0, 0.0, best_edge->nz);
    if (rho > 1e-9)
    {
      n.x () = best_edge->nr * X / rho;
      n.y () = best_edge->nr * Y / rho;
    }
    hit.t = best;
    hit.n = n.normalized ();
    return true;
  }

  Aabb
  bounds () const override
  {
    Aabb b;
    b.extend (base_ + Vec3 (-r_max_, -r_max_, z_lo_));
    b.extend (base_ + Vec3 (r_max_, r_max_, z_hi_));
    return b;
  }

  SolidPtr
  translated (const Vec3& offset) const override
  {
    return std::make_shared<Revolution> (base_ + offset, profile_);
  }

private:
  struct Edge
  {
    double r0, z0, r1, z1;
    double nr, nz;
    bool flat;
    double slope = 0.0, offset = 0.0;
    double zlo, zhi, rlo, rhi;
  };
  Vec3 base_;
  std::vector<Eigen::Vector2d> profile_;
  std::vector<Edge> edges_;
  double r_max_ = 0.0;
  double z_lo_ = 1e30, z_hi_ = -1e30;
};

class Sack : public Solid
{
public:
  explicit Sack (const SackShape& s) : s_ (s)
  {
    cos_ = std::cos (s_.yaw);
    sin_ = std::sin (s_.yaw);
    min_axis_ = s_.semi_axes.minCoeff ();
    // Lipschitz bound of the field: the scaled p-norm (p >= 2) contributes at
    // most 1 (plus the slump's shear), each wrinkle A |k|.
    base_lipschitz_ = 1.0 + 0.5 * s_.slump * s_.semi_axes.head<2> ().maxCoeff () / s_.semi_axes.z ();
    lipschitz_ = base_lipschitz_;
    for (const auto& w : s_.wrinkles)
    {
      lipschitz_ += w.amplitude * w.k.norm ();
      wrinkle_sum_ += w.amplitude;
    }
  }

  /// The sack's field; \a base receives its smooth part (without wrinkles).
  double
  field (const Vec3& p, double* base = nullptr) const
  {
    const Vec3 q = p - s_.center;
    const double lx = cos_ * q.x () + sin_ * q.y ();
    const double ly = -sin_ * q.x () + cos_ * q.y ();
    const double zn = std::clamp (q.z () / s_.semi_axes.z (), -1.5, 1.5);
    const double widen = 1.0 + 0.5 * s_.slump * (1.0 - zn);
    const double x = std::abs (lx) / (s_.semi_axes.x () * widen);
    const double y = std::abs (ly) / (s_.semi_axes.y () * widen);
    const double z = std::abs (q.z ()) / s_.semi_axes.z ();
    const double e = s_.exponent;
    const double m = std::pow (std::pow (x, e) + std::pow (y, e) + std::pow (z, e), 1.0 / e);
    const double smooth = std::max ((m - 1.0) * min_axis_, -p.z ());
    if (base)
      *base = smooth;
    double f = (m - 1.0) * min_axis_;
    for (const auto& w : s_.wrinkles)
      f -= w.amplitude * std::sin (w.k.dot (q) + w.phase);
    return std::max (f, -p.z ());
  }

  /// Safe step: the smooth part (Lipschitz ~1) bounds the distance to the
  /// wrinkled surface once it exceeds the wrinkles' total amplitude, which
  /// gives long steps far from the sack; near it the full bound applies.
  double
  step (double f, double base) const
  {
    return std::max (f / lipschitz_, (base - wrinkle_sum_) / base_lipschitz_);
  }

  bool
  intersect (const Ray& ray, double tmin, double tmax, Hit& hit) const override
  {
    double t0, t1;
    if (!box_.clip (ray, tmin, tmax, t0, t1))
      return false;
    double t = t0;
    // 0.2 mm: far below the sensor noise (>= 1.3 mm), and the march stops early.
    const double eps = 2e-4;
    double base = 0.0;
    double f = field (ray.o + t * ray.d, &base);
    // A ray starting on the surface (a shadow ray from a point of the sack):
    // blocked if it heads into the sack, else it first steps off the surface.
    if (f < 2.0 * eps)
    {
      const double dt = 1e-3;
      const double f2 = field (ray.o + (t + dt) * ray.d, &base);
      if (f2 <= f)
      {
        hit.t = t;
        hit.n = gradient (ray.o + t * ray.d);
        return true;
      }
      t += dt;
      f = f2;
      for (int guard = 0; f < 2.0 * eps && t < t1 && guard < 64; ++guard)
      {
        t += dt;
        f = field (ray.o + t * ray.d, &base);
      }
      if (f < 2.0 * eps)
      {
        // Still grazing the surface after the guard: count it as blocked.
        hit.t = t;
        hit.n = gradient (ray.o + t * ray.d);
        return t < t1;
      }
    }
    for (int it = 0; it < 256 && t < t1; ++it)
    {
      if (f < eps)
      {
        hit.t = t;
        hit.n = gradient (ray.o + t * ray.d);
        return true;
      }
      t += step (f, base);
      f = field (ray.o + t * ray.d, &base);
    }
    return false;
  }

  Aabb
  bounds () const override
  {
    return box_;
  }

  void
  setBounds ()
  {
    const double grow = 1.0 + s_.slump * (1.0 + 0.75);
    const double a = s_.semi_axes.x () * grow + wrinkle_sum_, b = s_.semi_axes.y () * grow + wrinkle_sum_;
    const double hx = std::abs (cos_) * a + std::abs (sin_) * b;
    const double hy = std::abs (sin_) * a + std::abs (cos_) * b;
    const double hz = s_.semi_axes.z () + wrinkle_sum_;
    box_ = Aabb ();
    box_.extend (s_.center + Vec3 (-hx, -hy, -hz));
    box_.extend (s_.center + Vec3 (hx, hy, hz));
    box_.lo.z () = std::max (box_.lo.z (), 0.0);
  }

  SolidPtr
  translated (const Vec3& offset) const override
  {
    SackShape s = s_;
    s.center += offset;
    auto moved = std::make_shared<Sack> (s);
    moved->setBounds ();
    return moved;
  }

private:
  /// Normal from a tetrahedral finite difference (4 field evaluations).
  Vec3
  gradient (const Vec3& p) const
  {
    const double h = 1e-4;
    const Vec3 k0 (1, -1, -1), k1 (-1, -1, 1), k2 (-1, 1, -1), k3 (1, 1, 1);
    const Vec3 g =
        k0 * field (p + h * k0) + k1 * field (p + h * k1) + k2 * field (p + h * k2) + k3 * field (p + h * k3);
    const double n = g.norm ();
    return n > 0.0 ? Vec3 (g / n) : Vec3 (Vec3::UnitZ ());
  }

  SackShape s_;
  double cos_ = 1.0, sin_ = 0.0, min_axis_ = 0.1, lipschitz_ = 1.0, base_lipschitz_ = 1.0, wrinkle_sum_ = 0.0;
  Aabb box_;
};
} // namespace

SolidPtr
makeEllipsoid (const Vec3& center, const Mat3& rotation, const Vec3& radii)
{
  return std::make_shared<Ellipsoid> (center, rotation, radii);
}

SolidPtr
makeBox (const Vec3& center, const Mat3& rotation, const Vec3& half)
{
  return std::make_shared<Box> (center, rotation, half);
}

SolidPtr
makeCapsule (const Vec3& a, const Vec3& b, double radius)
{
  return std::make_shared<Capsule> (a, b, radius);
}

SolidPtr
makeRevolution (const Vec3& base, const std::vector<Eigen::Vector2d>& profile)
{
  return std::make_shared<Revolution> (base, profile);
}

namespace
{
/// A solid placed by a rigid motion: world = rotation * local + offset.
class Placed : public Solid
{
public:
  Placed (SolidPtr solid, const Mat3& rotation, const Vec3& offset)
      : solid_ (std::move (solid)), R_ (rotation), offset_ (offset)
  {
    const Aabb b = solid_->bounds ();
    for (int k = 0; k < 8; ++k)
    {
      const Vec3 c ((k & 1) ? b.hi.x () : b.lo.x (), (k & 2) ? b.hi.y () : b.lo.y (), (k & 4) ? b.hi.z () : b.lo.z ());
      bounds_.extend (R_ * c + offset_);
    }
  }

  bool
  intersect (const Ray& ray, double tmin, double tmax, Hit& hit) const override
  {
    // A rotation keeps lengths, so the ray parameter t is the same in both frames.
    const Ray local (R_.transpose () * (ray.o - offset_), R_.transpose () * ray.d);
    if (!solid_->intersect (local, tmin, tmax, hit))
      return false;
    hit.n = R_ * hit.n;
    return true;
  }
  Aabb
  bounds () const override
  {
    return bounds_;
  }
  std::shared_ptr<const Solid>
  translated (const Vec3& offset) const override
  {
    return std::make_shared<Placed> (solid_, R_, offset_ + offset);
  }

private:
  SolidPtr solid_;
  Mat3 R_;
  Vec3 offset_;
  Aabb bounds_;
};
} // namespace

SolidPtr
makePlaced (const SolidPtr& solid, const Mat3& rotation, const Vec3& offset)
{
  return std::make_shared<Placed> (solid, rotation, offset);
}

SolidPtr
makeSack (const SackShape& shape)
{
  auto s = std::make_shared<Sack> (shape);
  s->setBounds ();
  return s;
}

void
SolidUnion::add (const SolidPtr& solid)
{
  Member m{solid, solid->bounds ()};
  bounds_.extend (m.box);
  members_.push_back (std::move (m));
}

bool
SolidUnion::intersect (const Ray& r, double tmin, double tmax, Hit& hit) const
{
  double t0, t1;
  if (!bounds_.clip (r, tmin, tmax, t0, t1))
    return false;
  double best = tmax;
  bool found = false;
  for (const Member& m : members_)
  {
    if (!m.box.clip (r, tmin, best, t0, t1))
      continue;
    Hit h;
    if (m.solid->intersect (r, tmin, best, h))
    {
      best = h.t;
      hit = h;
      found = true;
    }
  }
  return found;
}

bool
SolidUnion::occludes (const Ray& r, double tmin, double tmax) const
{
  double t0, t1;
  if (!bounds_.clip (r, tmin, tmax, t0, t1))
    return false;
  for (const Member& m : members_)
  {
    if (!m.box.clip (r, tmin, tmax, t0, t1))
      continue;
    Hit h;
    if (m.solid->intersect (r, tmin, tmax, h))
      return true;
  }
  return false;
}

SolidUnion
SolidUnion::translated (const Vec3& offset) const
{
  SolidUnion out;
  for (const Member& m : members_)
    out.add (m.solid->translated (offset));
  return out;
}

} // namespace internal
} // namespace shape_motif
} // namespace pcl
