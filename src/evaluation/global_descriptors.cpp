// Global-descriptor baselines: vfh_nn and esf_nn (k-NN on one signature per
// object). The ESF is the core's deterministic one (description/shape_distribution.h)
// at PCL's 20 000 samples.

#include <pcl_shape_motif/evaluation/baselines.h>

#include "description/shape_distribution.h"
#include "evaluation/error_support.h"

#include <pcl/features/normal_3d.h>
#include <pcl/features/vfh.h>
#include <pcl/search/kdtree.h>

#include <flann/flann.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
namespace
{
pcl::PointCloud<pcl::PointXYZ>::Ptr
finitePoints (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr out (new pcl::PointCloud<pcl::PointXYZ>);
  out->reserve (cloud.size ());
  for (const auto& p : cloud)
    if (std::isfinite (p.x) && std::isfinite (p.y) && std::isfinite (p.z))
      out->push_back (p);
  out->width = static_cast<std::uint32_t> (out->size ());
  out->height = 1;
  out->is_dense = true;
  out->sensor_origin_ = cloud.sensor_origin_;
  out->sensor_orientation_ = cloud.sensor_orientation_;
  return out;
}

using detail::fail;

} // namespace

bool
computeVfhSignature (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::VectorXf& signature, int normal_k,
                     std::string* error)
{
  signature.resize (0);
  auto pts = finitePoints (cloud);
  if (pts->size () < 3 || normal_k < 3)
    return fail (error, "computeVfhSignature: needs at least 3 finite points and normal_k >= 3, got " +
                            std::to_string (pts->size ()) + " points");
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree (new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals (new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud (pts);
  ne.setSearchMethod (tree);
  ne.setKSearch (std::min<int> (normal_k, static_cast<int> (pts->size ())));
  const Eigen::Vector4f& vp = pts->sensor_origin_; // the sensor, as PCL's default
  ne.setViewPoint (vp.x (), vp.y (), vp.z ());
  ne.compute (*normals);
  // VFH has no NaN policy: keep only points with a finite normal.
  pcl::IndicesPtr valid (new pcl::Indices);
  for (std::size_t i = 0; i < normals->size (); ++i)
    if (std::isfinite ((*normals)[i].normal_x) && std::isfinite ((*normals)[i].normal_y) &&
        std::isfinite ((*normals)[i].normal_z))
      valid->push_back (static_cast<pcl::index_t> (i));
  if (valid->size () < 3)
    return fail (error, "computeVfhSignature: fewer than 3 points with a finite normal");
  pcl::VFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::VFHSignature308> vfh;
  vfh.setInputCloud (pts);
  vfh.setInputNormals (normals);
  vfh.setIndices (valid);
  vfh.setSearchMethod (tree);
  vfh.setViewPoint (vp.x (), vp.y (), vp.z ());
  pcl::PointCloud<pcl::VFHSignature308> out;
  vfh.compute (out);
  if (out.size () != 1)
    return fail (error, "computeVfhSignature: pcl::VFHEstimation gave no signature");
  signature = Eigen::Map<const Eigen::VectorXf> (out[0].histogram, 308);
  if (!signature.allFinite ())
  {
    signature.resize (0);
    return fail (error, "computeVfhSignature: non-finite VFH bins");
  }
  return true;
}

bool
computeEsfSignature (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::VectorXf& signature, std::uint32_t seed,
                     std::string* error)
{
  signature.resize (0);
  auto pts = finitePoints (cloud);
  if (pts->size () < 3)
    return fail (error, "computeEsfSignature: needs at least 3 finite points, got " + std::to_string (pts->size ()));
  std::vector<float> bins;
  if (!internal::computeShapeDistribution (pts, internal::kEsfSamples, seed, bins))
    return fail (error, "computeEsfSignature: degenerate cloud (no non-degenerate point triples)");
  signature = Eigen::Map<const Eigen::VectorXf> (bins.data (), static_cast<Eigen::Index> (bins.size ()));
  return true;
}

// ---------------------------------------------------------------------------

struct GlobalDescriptorNN::Impl
{
  std::vector<Eigen::VectorXf> descriptors;
  std::size_t dim = 0;
  std::size_t num_categories = 0;
  /// Per category: row-major training descriptors (FLANN keeps a pointer).
  std::vector<std::vector<float>> data;
  std::vector<std::unique_ptr<flann::Index<flann::L1<float>>>> l1;
  std::vector<std::unique_ptr<flann::Index<flann::L2<float>>>> l2;
  std::vector<std::unique_ptr<flann::Index<flann::ChiSquareDistance<float>>>> chi;
};

GlobalDescriptorNN::GlobalDescriptorNN (Descriptor descriptor, std::shared_ptr<const CloudPool> clouds)
    : descriptor_ (descriptor), clouds_ (std::move (clouds)),
      distance_ (descriptor == Descriptor::VFH ? HistogramDistance::CHI_SQUARE : HistogramDistance::L1),
      impl_ (new Impl)
{}

GlobalDescriptorNN::~GlobalDescriptorNN () = default;

std::string
GlobalDescriptorNN::getName () const
{
  return descriptor_ == Descriptor::VFH ? "vfh_nn" : "esf_nn";
}

const Eigen::VectorXf&
GlobalDescriptorNN::getDescriptor (std::size_t object) const
{
  static const Eigen::VectorXf empty;
  return object < impl_->descriptors.size () ? impl_->descriptors[object] : empty;
}

bool
GlobalDescriptorNN::prepare (const std::vector<std::size_t>& objects, std::string* error)
{
  if (!detail::checkCloudPool (clouds_, objects, getName (), error))
    return false;
  impl_->descriptors.assign (clouds_->size (), Eigen::VectorXf ());
  const int n = static_cast<int> (objects.size ());
  const int threads = threads_ > 0 ? threads_ : omp_get_max_threads ();
  // Each descriptor depends only on its cloud (and the fixed seed), so the
  // thread count does not change the results.
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int i = 0; i < n; ++i)
  {
    const std::size_t o = objects[i];
    Eigen::VectorXf d;
    if (descriptor_ == Descriptor::VFH)
      computeVfhSignature (*(*clouds_)[o], d);
    else
      computeEsfSignature (*(*clouds_)[o], d, seed_);
    impl_->descriptors[o] = d;
  }
  return true;
}

bool
GlobalDescriptorNN::train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels,
                           std::size_t num_categories, std::string* error)
{
  Impl& m = *impl_;
  m.l1.clear ();
  m.l2.clear ();
  m.chi.clear ();
  m.data.assign (num_categories, {});
  m.num_categories = num_categories;
  m.dim = descriptor_ == Descriptor::VFH ? 308 : 640;
  if (objects.size () != labels.size ())
    return fail (error, getName () + ": objects and labels differ in size");
  std::size_t used = 0;
  for (std::size_t i = 0; i < objects.size (); ++i)
  {
    if (labels[i] >= num_categories)
      return fail (error, getName () + ": label out of range");
    const Eigen::VectorXf& d = getDescriptor (objects[i]);
    if (static_cast<std::size_t> (d.size ()) != m.dim)
      continue; // no descriptor (degenerate cloud): cannot be a neighbour
    m.data[labels[i]].insert (m.data[labels[i]].end (), d.data (), d.data () + d.size ());
    ++used;
  }
  if (used == 0)
    return fail (error, getName () + ": no training object has a descriptor (call prepare first)");
  m.l1.resize (num_categories);
  m.l2.resize (num_categories);
  m.chi.resize (num_categories);
  for (std::size_t c = 0; c < num_categories; ++c)
  {
    const std::size_t rows = m.data[c].size () / m.dim;
    if (rows == 0)
      continue;
    flann::Matrix<float> mat (m.data[c].data (), rows, m.dim);
    // Linear index: exact and deterministic; training sets here are small.
    switch (distance_)
    {
    case HistogramDistance::L1:
      m.l1[c].reset (new flann::Index<flann::L1<float>> (mat, flann::LinearIndexParams ()));
      m.l1[c]->buildIndex ();
      break;
    case HistogramDistance::L2:
      m.l2[c].reset (new flann::Index<flann::L2<float>> (mat, flann::LinearIndexParams ()));
      m.l2[c]->buildIndex ();
      break;
    case HistogramDistance::CHI_SQUARE:
      m.chi[c].reset (new flann::Index<flann::ChiSquareDistance<float>> (mat, flann::LinearIndexParams ()));
      m.chi[c]->buildIndex ();
      break;
    }
  }
  return true;
}

bool
GlobalDescriptorNN::score (std::size_t object, Eigen::VectorXd& scores)
{
  Impl& m = *impl_;
  scores.resize (0);
  Eigen::VectorXf q = getDescriptor (object);
  if (static_cast<std::size_t> (q.size ()) != m.dim || m.num_categories == 0)
    return false;
  scores = Eigen::VectorXd::Constant (m.num_categories, -std::numeric_limits<double>::infinity ());
  flann::Matrix<float> query (q.data (), 1, m.dim);
  for (std::size_t c = 0; c < m.num_categories; ++c)
  {
    const std::size_t rows = m.data[c].size () / m.dim;
    if (rows == 0)
      continue;
    const std::size_t k = std::min<std::size_t> (static_cast<std::size_t> (k_), rows);
    std::vector<std::vector<std::size_t>> idx;
    std::vector<std::vector<float>> dist;
    flann::SearchParams params;
    params.cores = 1;
    switch (distance_)
    {
    case HistogramDistance::L1:
      m.l1[c]->knnSearch (query, idx, dist, k, params);
      break;
    case HistogramDistance::L2:
      m.l2[c]->knnSearch (query, idx, dist, k, params);
      break;
    case HistogramDistance::CHI_SQUARE:
      m.chi[c]->knnSearch (query, idx, dist, k, params);
      break;
    }
    if (dist.empty () || dist[0].empty ())
      continue;
    double sum = 0.0;
    for (float d : dist[0])
      sum += distance_ == HistogramDistance::L2 ? std::sqrt (std::max (0.0f, d)) : d; // FLANN L2 is squared
    scores[c] = -sum / static_cast<double> (dist[0].size ());
  }
  return true;
}

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
