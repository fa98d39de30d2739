#pragma once
// Shared by the evaluation sources: one-line failures into an optional error
// string, and the check every cloud-based method makes before its prepare().

#include <pcl_shape_motif/evaluation/baselines.h>

#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
namespace detail
{
/// Puts \a message into \a error (when given) and returns false.
inline bool
fail (std::string* error, const std::string& message)
{
  if (error)
    *error = message;
  return false;
}

/// True when \a clouds is set and holds a cloud for every object of
/// \a objects; false with "<method>: <problem>" otherwise.
inline bool
checkCloudPool (const std::shared_ptr<const CloudPool>& clouds, const std::vector<std::size_t>& objects,
                const std::string& method, std::string* error)
{
  if (!clouds)
    return fail (error, method + ": no cloud pool");
  for (std::size_t o : objects)
    if (o >= clouds->size () || !(*clouds)[o])
      return fail (error, method + ": object " + std::to_string (o) + " has no cloud");
  return true;
}
} // namespace detail
} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
