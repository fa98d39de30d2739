// Deterministic ESF: pcl::ESFEstimation (PCL 1.13) with its random sampling
// made reproducible.
//
// Why: ESFEstimation::computeESF calls srand(time(nullptr)) and then draws
// point triples with rand(), so the signature changes from one second to
// the next and concurrent computations share glibc's global rand state.
// Fixing the seed "before compute" cannot work: the srand call is inside.
// Instead, DeterministicEsf derives from pcl::ESFEstimation, reuses its
// precompiled protected helpers (voxelize9, lci, cleanup9; the voxel grid
// lut_ stays PCL's), and replaces only computeFeature and the sampling
// loop of computeESF. The loop body below is PCL's computeESF
// (features/impl/esf.hpp, BSD licence, Copyright (c) 2010-2012 Willow
// Garage, Inc., 2012- Open Perception, Inc.) with two changes: rand() is
// replaced by a std::minstd_rand seeded per call (its sequence is fixed by
// the standard), and rejected triples are bounded (PCL loops forever on a
// cloud without non-degenerate triangles).

#include <pcl_shape_motif/evaluation/baselines.h>

#include "evaluation/error_support.h"

#include <pcl/common/centroid.h>
#include <pcl/common/distances.h>
#include <pcl/common/transforms.h>
#include <pcl/features/esf.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/vfh.h>
#include <pcl/search/kdtree.h>

#include <flann/flann.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
class DeterministicEsf : public pcl::ESFEstimation<pcl::PointXYZ, pcl::ESFSignature640>
{
public:
  explicit DeterministicEsf (std::uint32_t seed) : seed_ (seed) {}

  bool
  ok () const
  {
    return ok_;
  }

protected:
  void
  computeFeature (PointCloudOut& output) override
  {
    // As ESFEstimation::computeFeature, with our own scaled copy (PCL's
    // local_cloud_ is private): centre, scale to radius GRIDSIZE_H.
    Eigen::Vector4f centroid;
    pcl::compute3DCentroid (*surface_, centroid);
    pcl::demeanPointCloud (*surface_, centroid, local_);
    float max_distance = 0.0f;
    const pcl::PointXYZ cog (0, 0, 0);
    for (const auto& p : local_)
      max_distance = std::max (max_distance, pcl::euclideanDistance (cog, p));
    ok_ = max_distance > 0.0f && std::isfinite (max_distance);
    std::vector<float> hist;
    if (ok_)
    {
      Eigen::Affine3f m = Eigen::Affine3f::Identity ();
      m.scale (1.0f / max_distance * static_cast<float> (GRIDSIZE_H));
      pcl::transformPointCloud (local_, local_, m);
      this->voxelize9 (local_);
      ok_ = computeSeededEsf (local_, hist);
      this->cleanup9 (local_);
    }
    output.resize (1);
    output.width = 1;
    output.height = 1;
    for (std::size_t d = 0; d < 640; ++d)
      output[0].histogram[d] = ok_ && d < hist.size () ? hist[d] : 0.0f;
  }

private:
  bool
  computeSeededEsf (PointCloudIn& pc, std::vector<float>& hist)
  {
    std::minstd_rand rng (seed_ == 0 ? 1u : seed_);
    const std::size_t max_attempts = 200000u * 50u;
    std::size_t attempts = 0;
    if (pc.size () < 3)
      return false;
    const int binsize = 64;
    unsigned int sample_size = 20000;
    const auto maxindex = pc.size ();

    std::vector<float> d2v, d1v, d3v, wt_d3;
    std::vector<int> wt_d2;
    d1v.reserve (sample_size);
    d2v.reserve (sample_size * 3);
    d3v.reserve (sample_size);
    wt_d2.reserve (sample_size * 3);
    wt_d3.reserve (sample_size);

    float h_in[binsize] = {0};
    float h_out[binsize] = {0};
    float h_mix[binsize] = {0};
    float h_mix_ratio[binsize] = {0};

    float h_a3_in[binsize] = {0};
    float h_a3_out[binsize] = {0};
    float h_a3_mix[binsize] = {0};

    float h_d3_in[binsize] = {0};
    float h_d3_out[binsize] = {0};
    float h_d3_mix[binsize] = {0};

    float ratio = 0.0;
    float pih = static_cast<float> (M_PI) / 2.0f;
    float a, b, c, s;
    int th1, th2, th3;
    int vxlcnt = 0;
    int pcnt1, pcnt2, pcnt3;
    for (std::size_t nn_idx = 0; nn_idx < sample_size; ++nn_idx)
    {
      // Degenerate clouds (collinear, < 3 distinct points) reject every triple:
      // bound the attempts instead of looping forever as PCL 1.13 does.
      if (++attempts > max_attempts)
        return false;
      // get a new random point
      int index1 = static_cast<int> (rng () % maxindex);
      int index2 = static_cast<int> (rng () % maxindex);
      int index3 = static_cast<int> (rng () % maxindex);

      if (index1 == index2 || index1 == index3 || index2 == index3)
      {
        nn_idx--;
        continue;
      }

      Eigen::Vector4f p1 = pc[index1].getVector4fMap ();
      Eigen::Vector4f p2 = pc[index2].getVector4fMap ();
      Eigen::Vector4f p3 = pc[index3].getVector4fMap ();

      // A3
      Eigen::Vector4f v21 (p2 - p1);
      Eigen::Vector4f v31 (p3 - p1);
      Eigen::Vector4f v23 (p2 - p3);
      a = v21.norm ();
      b = v31.norm ();
      c = v23.norm ();
      s = (a + b + c) * 0.5f;
      if (s * (s - a) * (s - b) * (s - c) <= 0.001f)
      {
        nn_idx--;
        continue;
      }

      v21.normalize ();
      v31.normalize ();
      v23.normalize ();

      // TODO: .dot gives nan's
      th1 = static_cast<int> (pcl_round (std::acos (std::abs (v21.dot (v31))) / pih * (binsize - 1)));
      th2 = static_cast<int> (pcl_round (std::acos (std::abs (v23.dot (v31))) / pih * (binsize - 1)));
      th3 = static_cast<int> (pcl_round (std::acos (std::abs (v23.dot (v21))) / pih * (binsize - 1)));
      if (th1 < 0 || th1 >= binsize)
      {
        nn_idx--;
        continue;
      }
      if (th2 < 0 || th2 >= binsize)
      {
        nn_idx--;
        continue;
      }
      if (th3 < 0 || th3 >= binsize)
      {
        nn_idx--;
        continue;
      }

      // D2
      d2v.push_back (pcl::euclideanDistance (pc[index1], pc[index2]));
      d2v.push_back (pcl::euclideanDistance (pc[index1], pc[index3]));
      d2v.push_back (pcl::euclideanDistance (pc[index2], pc[index3]));

      int vxlcnt_sum = 0;
      int p_cnt = 0;
      // IN, OUT, MIXED, Ratio line tracing, index1->index2
      {
        const int xs = p1[0] < 0.0 ? static_cast<int> (std::floor (p1[0]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p1[0]) + GRIDSIZE_H - 1);
        const int ys = p1[1] < 0.0 ? static_cast<int> (std::floor (p1[1]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p1[1]) + GRIDSIZE_H - 1);
        const int zs = p1[2] < 0.0 ? static_cast<int> (std::floor (p1[2]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p1[2]) + GRIDSIZE_H - 1);
        const int xt = p2[0] < 0.0 ? static_cast<int> (std::floor (p2[0]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p2[0]) + GRIDSIZE_H - 1);
        const int yt = p2[1] < 0.0 ? static_cast<int> (std::floor (p2[1]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p2[1]) + GRIDSIZE_H - 1);
        const int zt = p2[2] < 0.0 ? static_cast<int> (std::floor (p2[2]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p2[2]) + GRIDSIZE_H - 1);
        wt_d2.push_back (this->lci (xs, ys, zs, xt, yt, zt, ratio, vxlcnt, pcnt1));
        if (wt_d2.back () == 2)
          h_mix_ratio[static_cast<int> (pcl_round (ratio * (binsize - 1)))]++;
        vxlcnt_sum += vxlcnt;
        p_cnt += pcnt1;
      }
      // IN, OUT, MIXED, Ratio line tracing, index1->index3
      {
        const int xs = p1[0] < 0.0 ? static_cast<int> (std::floor (p1[0]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p1[0]) + GRIDSIZE_H - 1);
        const int ys = p1[1] < 0.0 ? static_cast<int> (std::floor (p1[1]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p1[1]) + GRIDSIZE_H - 1);
        const int zs = p1[2] < 0.0 ? static_cast<int> (std::floor (p1[2]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p1[2]) + GRIDSIZE_H - 1);
        const int xt = p3[0] < 0.0 ? static_cast<int> (std::floor (p3[0]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p3[0]) + GRIDSIZE_H - 1);
        const int yt = p3[1] < 0.0 ? static_cast<int> (std::floor (p3[1]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p3[1]) + GRIDSIZE_H - 1);
        const int zt = p3[2] < 0.0 ? static_cast<int> (std::floor (p3[2]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p3[2]) + GRIDSIZE_H - 1);
        wt_d2.push_back (this->lci (xs, ys, zs, xt, yt, zt, ratio, vxlcnt, pcnt2));
        if (wt_d2.back () == 2)
          h_mix_ratio[static_cast<int> (pcl_round (ratio * (binsize - 1)))]++;
        vxlcnt_sum += vxlcnt;
        p_cnt += pcnt2;
      }
      // IN, OUT, MIXED, Ratio line tracing, index2->index3
      {
        const int xs = p2[0] < 0.0 ? static_cast<int> (std::floor (p2[0]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p2[0]) + GRIDSIZE_H - 1);
        const int ys = p2[1] < 0.0 ? static_cast<int> (std::floor (p2[1]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p2[1]) + GRIDSIZE_H - 1);
        const int zs = p2[2] < 0.0 ? static_cast<int> (std::floor (p2[2]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p2[2]) + GRIDSIZE_H - 1);
        const int xt = p3[0] < 0.0 ? static_cast<int> (std::floor (p3[0]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p3[0]) + GRIDSIZE_H - 1);
        const int yt = p3[1] < 0.0 ? static_cast<int> (std::floor (p3[1]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p3[1]) + GRIDSIZE_H - 1);
        const int zt = p3[2] < 0.0 ? static_cast<int> (std::floor (p3[2]) + GRIDSIZE_H)
                                   : static_cast<int> (std::ceil (p3[2]) + GRIDSIZE_H - 1);
        wt_d2.push_back (this->lci (xs, ys, zs, xt, yt, zt, ratio, vxlcnt, pcnt3));
        if (wt_d2.back () == 2)
          h_mix_ratio[static_cast<int> (pcl_round (ratio * (binsize - 1)))]++;
        vxlcnt_sum += vxlcnt;
        p_cnt += pcnt3;
      }

      // D3 ( herons formula )
      d3v.push_back (std::sqrt (std::sqrt (s * (s - a) * (s - b) * (s - c))));
      if (vxlcnt_sum <= 21)
      {
        wt_d3.push_back (0);
        h_a3_out[th1] += static_cast<float> (pcnt3) / 32.0f;
        h_a3_out[th2] += static_cast<float> (pcnt1) / 32.0f;
        h_a3_out[th3] += static_cast<float> (pcnt2) / 32.0f;
      }
      else if (p_cnt - vxlcnt_sum < 4)
      {
        h_a3_in[th1] += static_cast<float> (pcnt3) / 32.0f;
        h_a3_in[th2] += static_cast<float> (pcnt1) / 32.0f;
        h_a3_in[th3] += static_cast<float> (pcnt2) / 32.0f;
        wt_d3.push_back (1);
      }
      else
      {
        h_a3_mix[th1] += static_cast<float> (pcnt3) / 32.0f;
        h_a3_mix[th2] += static_cast<float> (pcnt1) / 32.0f;
        h_a3_mix[th3] += static_cast<float> (pcnt2) / 32.0f;
        wt_d3.push_back (static_cast<float> (vxlcnt_sum) / static_cast<float> (p_cnt));
      }
    }
    // Normalizing, get max
    float maxd2 = 0;
    float maxd3 = 0;

    for (std::size_t nn_idx = 0; nn_idx < sample_size; ++nn_idx)
    {
      // get max of Dx
      if (d2v[nn_idx] > maxd2)
        maxd2 = d2v[nn_idx];
      if (d2v[sample_size + nn_idx] > maxd2)
        maxd2 = d2v[sample_size + nn_idx];
      if (d2v[sample_size * 2 + nn_idx] > maxd2)
        maxd2 = d2v[sample_size * 2 + nn_idx];
      if (d3v[nn_idx] > maxd3)
        maxd3 = d3v[nn_idx];
    }

    // Normalize and create histogram
    int index;
    for (std::size_t nn_idx = 0; nn_idx < sample_size; ++nn_idx)
    {
      if (wt_d3[nn_idx] >= 0.999) // IN
      {
        index = static_cast<int> (pcl_round (d3v[nn_idx] / maxd3 * (binsize - 1)));
        if (index >= 0 && index < binsize)
          h_d3_in[index]++;
      }
      else
      {
        if (wt_d3[nn_idx] <= 0.001) // OUT
        {
          index = static_cast<int> (pcl_round (d3v[nn_idx] / maxd3 * (binsize - 1)));
          if (index >= 0 && index < binsize)
            h_d3_out[index]++;
        }
        else
        {
          index = static_cast<int> (pcl_round (d3v[nn_idx] / maxd3 * (binsize - 1)));
          if (index >= 0 && index < binsize)
            h_d3_mix[index]++;
        }
      }
    }
    // normalize and create histogram
    for (std::size_t nn_idx = 0; nn_idx < d2v.size (); ++nn_idx)
    {
      if (wt_d2[nn_idx] == 0)
        h_in[static_cast<int> (pcl_round (d2v[nn_idx] / maxd2 * (binsize - 1)))]++;
      if (wt_d2[nn_idx] == 1)
        h_out[static_cast<int> (pcl_round (d2v[nn_idx] / maxd2 * (binsize - 1)))]++;
      if (wt_d2[nn_idx] == 2)
        h_mix[static_cast<int> (pcl_round (d2v[nn_idx] / maxd2 * (binsize - 1)))]++;
    }

    // float weights[10] = {1,  1,  1,  1,  1,  1,  1,  1 , 1 ,  1};
    float weights[10] = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 1.0f, 1.0f, 2.0f, 2.0f, 2.0f};

    hist.reserve (binsize * 10);
    for (const float& i : h_a3_in)
      hist.push_back (i * weights[0]);
    for (const float& i : h_a3_out)
      hist.push_back (i * weights[1]);
    for (const float& i : h_a3_mix)
      hist.push_back (i * weights[2]);

    for (const float& i : h_d3_in)
      hist.push_back (i * weights[3]);
    for (const float& i : h_d3_out)
      hist.push_back (i * weights[4]);
    for (const float& i : h_d3_mix)
      hist.push_back (i * weights[5]);

    for (const float& i : h_in)
      hist.push_back (i * 0.5f * weights[6]);
    for (const float& i : h_out)
      hist.push_back (i * weights[7]);
    for (const float& i : h_mix)
      hist.push_back (i * weights[8]);
    for (const float& i : h_mix_ratio)
      hist.push_back (i * 0.5f * weights[9]);

    float sm = 0;
    for (const float& i : hist)
      sm += i;

    for (float& i : hist)
      i /= sm;
    return std::isfinite (sm) && sm > 0.0f;
  }

  std::uint32_t seed_;
  bool ok_ = false;
  PointCloudIn local_;
};
} // namespace internal
} // namespace shape_motif
} // namespace pcl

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
  internal::DeterministicEsf esf (seed);
  esf.setInputCloud (pts);
  pcl::PointCloud<pcl::ESFSignature640> out;
  esf.compute (out);
  if (out.size () != 1 || !esf.ok ())
    return fail (error, "computeEsfSignature: degenerate cloud (no non-degenerate point triples)");
  signature = Eigen::Map<const Eigen::VectorXf> (out[0].histogram, 640);
  return signature.allFinite () ? true : (signature.resize (0), fail (error, "computeEsfSignature: non-finite bins"));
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
