// The deep baselines in the evaluation protocol.
#include <pcl_shape_motif/deep/deep_method.h>

#include <algorithm>

namespace pcl
{
namespace shape_motif
{
namespace deep
{
DeepMethod::DeepMethod (std::shared_ptr<const evaluation::CloudPool> clouds, std::vector<std::string> categories,
                        const DeepParameters& params)
    : clouds_ (std::move (clouds)), categories_ (std::move (categories)), params_ (params)
{}

DeepMethod::~DeepMethod () = default;

std::string
DeepMethod::getName () const
{
  return networkName (params_.network);
}

bool
DeepMethod::train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels,
                   std::size_t num_categories, std::string* error)
{
  if (num_categories != categories_.size ())
  {
    if (error)
      *error = "the split has " + std::to_string (num_categories) + " categories, the method was given " +
               std::to_string (categories_.size ()) + " names";
    return false;
  }
  std::vector<pcl::PointCloud<pcl::PointXYZ>::ConstPtr> clouds;
  clouds.reserve (objects.size ());
  for (const auto id : objects)
  {
    if (!clouds_ || id >= clouds_->size ())
    {
      if (error)
        *error = "object " + std::to_string (id) + " is not in the pool";
      return false;
    }
    clouds.push_back ((*clouds_)[id]);
  }
  if (!classifier_.train (clouds, labels, categories_, params_, error))
    return false;
  logs_.push_back (classifier_.getTrainingLog ());
  return true;
}

bool
DeepMethod::score (std::size_t object, Eigen::VectorXd& scores)
{
  if (!clouds_ || object >= clouds_->size () || !(*clouds_)[object])
    return false;
  if (!classifier_.classify (*(*clouds_)[object], scores))
    return false;
  last_top_ = scores.size () > 0 ? scores.maxCoeff () : 0.0;
  return true;
}

evaluation::Method::Evidence
DeepMethod::evidence (std::size_t)
{
  Evidence e;
  e.confidence = last_top_;
  e.familiarity = last_top_;
  e.threshold = classifier_.getRejectionThreshold ();
  return e;
}
} // namespace deep
} // namespace shape_motif
} // namespace pcl
