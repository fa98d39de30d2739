#pragma once
// Internal: the VIEWPOINT of a PCD header as the loaders keep it.

#include <Eigen/Geometry>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// Makes a PCD VIEWPOINT usable as a cloud's sensor pose (the front end
/// describes a candidate in that frame): w = 0 for the position (as PCDReader
/// gives it), a unit rotation (identity when the header's is zero or not
/// finite).
/// \return false when the position is not finite
inline bool
usableViewpoint (Eigen::Vector4f& origin, Eigen::Quaternionf& orientation)
{
  if (!origin.head<3> ().allFinite ())
    return false;
  origin.w () = 0.f;
  if (!orientation.coeffs ().allFinite () || orientation.norm () < 1e-6f)
    orientation = Eigen::Quaternionf::Identity ();
  orientation.normalize ();
  return true;
}
} // namespace internal
} // namespace shape_motif
} // namespace pcl
