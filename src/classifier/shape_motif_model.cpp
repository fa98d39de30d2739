#include <pcl_shape_motif/atomic_file.h>
#include <pcl_shape_motif/segment_refinement.h>
#include <pcl_shape_motif/shape_motif_model.h>

#include "classifier/front_end.h"
#include "classifier/learned_state.h"
#include "common/binary_io.h"
#include "common/model_container.h"
#include "description/shape_distribution.h"

#include <pcl/console/print.h>

#include <Eigen/Eigenvalues>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>

namespace pcl
{
namespace shape_motif
{
namespace
{
/// Gives \a graph the scatter weight \a w of the model that uses it: its
/// descriptions are formed from the sums when asked for, so any weight works
/// on a graph that has the normal scatter sums (every graph the front end
/// makes). False (PCL_ERROR) for a graph without them and w > 0.
bool
useScatterWeight (ObjectGraph& graph, double w, const char* cls)
{
  if (w > 0.0 && graph.normal_scatter_sums.size () != graph.size ())
  {
    PCL_ERROR ("%s The object graph has no normal scatter sums; this model's descriptions need them "
               "(describe the object with the model).\n",
               cls);
    return false;
  }
  graph.scatter_weight = w;
  return true;
}

/// The familiarity support unit of the ensemble for the model's descriptions.
double
supportUnitFor (const ShapeMotifParameters& p)
{
  return p.scatter_weight > 0.0 ? MotifEnsemble::kScatterSupportUnit : MotifEnsemble::kSupportUnit;
}

/// Extents of \a cloud along its principal axes, largest first; \a central
/// gets the 5-95 % spans (robust to stray points), largest first.
Eigen::Vector3f
pcaExtents (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::Vector3f& central)
{
  central = Eigen::Vector3f::Zero ();
  if (cloud.size () < 2)
    return Eigen::Vector3f::Zero ();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero ();
  for (const auto& p : cloud)
    mean += p.getVector3fMap ().cast<double> ();
  mean /= static_cast<double> (cloud.size ());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero ();
  for (const auto& p : cloud)
  {
    const Eigen::Vector3d d = p.getVector3fMap ().cast<double> () - mean;
    cov += d * d.transpose ();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (cov);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant (std::numeric_limits<double>::max ()), hi = -lo;
  std::vector<double> along[3];
  for (auto& a : along)
    a.reserve (cloud.size ());
  for (const auto& p : cloud)
  {
    const Eigen::Vector3d q = eig.eigenvectors ().transpose () * (p.getVector3fMap ().cast<double> () - mean);
    lo = lo.cwiseMin (q);
    hi = hi.cwiseMax (q);
    for (int k = 0; k < 3; ++k)
      along[k].push_back (q[k]);
  }
  // Nearest ranks of the 5 % and 95 % quantiles.
  const std::size_t n = cloud.size (), r5 = (n - 1) / 20, r95 = n - 1 - r5;
  for (int k = 0; k < 3; ++k)
  {
    auto& a = along[k];
    std::nth_element (a.begin (), a.begin () + static_cast<long> (r5), a.end ());
    const double q5 = a[r5];
    std::nth_element (a.begin (), a.begin () + static_cast<long> (r95), a.end ());
    central[k] = static_cast<float> (a[r95] - q5);
  }
  std::sort (central.data (), central.data () + 3, std::greater<float> ());
  Eigen::Vector3f e = (hi - lo).cast<float> ();
  std::sort (e.data (), e.data () + 3, std::greater<float> ());
  return e;
}

void
writeFamiliarity (const FamiliarityModel& f, internal::BinaryWriter& w, std::uint32_t format)
{
  w.write<double> (f.rejection_quantile);
  for (int k = 0; k < 3; ++k)
    w.write<float> (f.min_extents[k]);
  for (int k = 0; k < 3; ++k)
    w.write<float> (f.max_extents[k]);
  w.write<float> (f.min_elongation);
  w.writeVector (f.histogram);
  // Format 6: the extents of every category's training objects.
  if (format >= 6)
  {
    w.write<std::uint32_t> (static_cast<std::uint32_t> (f.category_extents.size ()));
    for (const auto& e : f.category_extents)
    {
      w.write<std::uint64_t> (e.count);
      for (int k = 0; k < 3; ++k)
      {
        w.write<float> (e.min[k]);
        w.write<float> (e.max[k]);
      }
    }
  }
}

FamiliarityModel
readFamiliarity (internal::BinaryReader& r, std::uint32_t format)
{
  FamiliarityModel f;
  f.rejection_quantile = r.read<double> ("rejection quantile");
  for (int k = 0; k < 3; ++k)
    f.min_extents[k] = r.read<float> ("smallest training extents");
  for (int k = 0; k < 3; ++k)
    f.max_extents[k] = r.read<float> ("largest training extents");
  f.min_elongation = r.read<float> ("smallest training elongation");
  if (!(f.min_elongation >= 0.f && f.min_elongation <= 1.f))
    throw internal::FormatError ("invalid training elongation");
  f.histogram = r.readVector<std::uint64_t> ("familiarity histogram");
  if (!ShapeMotifModel::isValidRejectionQuantile (f.rejection_quantile))
    throw internal::FormatError ("invalid rejection quantile");
  if (!f.histogram.empty () && f.histogram.size () != FamiliarityModel::kBins)
    throw internal::FormatError ("familiarity histogram has " + std::to_string (f.histogram.size ()) + " bins");
  for (int k = 0; k < 3; ++k)
    if (!(std::isfinite (f.min_extents[k]) && std::isfinite (f.max_extents[k]) && f.min_extents[k] >= 0.f &&
          f.max_extents[k] >= f.min_extents[k]))
      throw internal::FormatError ("invalid training extents");
  if (format >= 6)
  {
    const auto categories = r.read<std::uint32_t> ("categories with extents");
    if (categories > r.remaining () / 32)
      throw internal::FormatError ("truncated category extents");
    f.category_extents.assign (categories, FamiliarityModel::CategoryExtents ());
    for (auto& e : f.category_extents)
    {
      e.count = r.read<std::uint64_t> ("category object count");
      for (int k = 0; k < 3; ++k)
      {
        e.min[k] = r.read<float> ("smallest category extents");
        e.max[k] = r.read<float> ("largest category extents");
        if (!(std::isfinite (e.min[k]) && std::isfinite (e.max[k]) && e.min[k] >= 0.f && e.max[k] >= e.min[k]))
          throw internal::FormatError ("invalid category extents");
      }
    }
  }
  return f;
}

// Shape distributions of format 9: per category the rows' bins as IEEE half
// precision bits (the model keeps them rounded so, see ShapeDistributionModel).
void
writeSignatures (const ShapeDistributionModel& m, internal::BinaryWriter& w)
{
  w.write<std::uint32_t> (static_cast<std::uint32_t> (m.signatures.size ()));
  for (const auto& rows : m.signatures)
  {
    std::vector<std::uint16_t> bits (rows.size ());
    for (std::size_t k = 0; k < rows.size (); ++k)
      bits[k] = Eigen::half (rows[k]).x;
    w.writeVector (bits);
  }
}

void
readSignatures (internal::BinaryReader& r, ShapeDistributionModel& m)
{
  // Every category stores at least its row count (8 bytes): a count the rest
  // of the payload cannot hold is corrupt, before anything is allocated. The
  // count is checked against the ensemble's categories once it is parsed.
  const auto n = r.read<std::uint32_t> ("shape distribution categories");
  if (n > r.remaining () / sizeof (std::uint64_t))
    throw internal::FormatError ("corrupt count of shape distribution categories");
  m.signatures.assign (n, {});
  for (auto& rows : m.signatures)
  {
    const auto bits = r.readVector<std::uint16_t> ("shape distributions");
    if (bits.size () % internal::kShapeDistributionBins != 0)
      throw internal::FormatError ("a shape distribution without 640 bins");
    rows.resize (bits.size ());
    for (std::size_t k = 0; k < bits.size (); ++k)
    {
      rows[k] = static_cast<float> (Eigen::half (Eigen::half_impl::raw_uint16_to_half (bits[k])));
      if (!std::isfinite (rows[k]) || rows[k] < 0.f)
        throw internal::FormatError ("invalid shape distribution bins");
    }
  }
}

bool
condensing (const ShapeMotifParameters& p)
{
  return p.max_prototypes > 0 || p.condense_radius > 0.0;
}

// Format 9 is written for models with shape distribution evidence only,
// format 10 for those with a floor under the ensemble's scores too.
constexpr std::uint32_t kShapeDistributionFormat = 9u;
constexpr std::uint32_t kScoreFloorFormat = 10u;
// Format 11: a crease guard that needs several flat border points.
constexpr std::uint32_t kFlatBorderFormat = 11u;
// Format 12: the refinement's face guard.
constexpr std::uint32_t kFaceGuardFormat = 12u;
// Format 13: flatness relative to the candidate's noise.
constexpr std::uint32_t kCurvatureNoiseFormat = 13u;
// Format 14: a bound on the shape distribution familiarity.
constexpr std::uint32_t kShapeBoundFormat = 14u;
// Format 15: a shape distribution weight of its own for single-segment objects.
constexpr std::uint32_t kSingleSegmentWeightFormat = 15u;

bool
curvatureNoise (const ShapeMotifParameters& p)
{
  return p.segmentation.refinement.curvature_noise_factor > 0.0;
}

// The bound needs the signatures, which only models with the evidence keep.
bool
shapeBound (const ShapeMotifParameters& p)
{
  return p.shape_distribution_bound > 0.0 && p.shape_distribution_weight > 0.0;
}

bool
singleSegmentWeight (const ShapeMotifParameters& p)
{
  return p.shape_distribution_single_segment_weight > 0.0 && p.shape_distribution_weight > 0.0;
}

// The weight of the shape distribution evidence for an object of that many segments.
double
shapeDistributionWeight (const ShapeMotifParameters& p, std::size_t segments)
{
  return segments == 1 && singleSegmentWeight (p) ? p.shape_distribution_single_segment_weight
                                                  : p.shape_distribution_weight;
}

bool
faceGuard (const ShapeMotifParameters& p)
{
  return p.segmentation.refinement.min_face_alignment > 0.0;
}

bool
flatBorderRule (const ShapeMotifParameters& p)
{
  return p.segmentation.refinement.min_flat_border_points > 1 || p.segmentation.refinement.min_flat_border_share > 0.0;
}

// The oldest format that holds the parameters: exact models of the paper's
// descriptions stay format 3.
std::uint32_t
formatFor (const ShapeMotifParameters& p)
{
  if (singleSegmentWeight (p))
    return kSingleSegmentWeightFormat;
  if (shapeBound (p))
    return kShapeBoundFormat;
  if (curvatureNoise (p))
    return kCurvatureNoiseFormat;
  if (faceGuard (p))
    return kFaceGuardFormat;
  if (flatBorderRule (p))
    return kFlatBorderFormat;
  if (p.shape_distribution_weight > 0.0)
    return p.shape_distribution_floor > 0.0 ? kScoreFloorFormat : kShapeDistributionFormat;
  if (p.point_budget > 0)
    return 7u;
  if (p.category_size_familiarity)
    return 6u;
  if (p.scatter_weight > 0.0)
    return 5u;
  return condensing (p) ? 4u : 3u;
}

// Format 8 stores every distinct prototype once (MotifEnsemble::getPoolsPrototypes),
// whatever the parameters; ensembles read from older formats keep theirs.
constexpr std::uint32_t kPooledFormat = 8u;

std::uint32_t
modelFormat (const ShapeMotifParameters& p, const MotifEnsemble& e)
{
  return std::max (formatFor (p), e.getPoolsPrototypes () ? kPooledFormat : 0u);
}

// The values a parameter may take: lo .. hi, each end open or closed; or
// "refinement": validateRefinementParameters checks it, the one check of
// Alg. 1's parameters (SegmentRefinement and the apps make it too).
struct Range
{
  double lo = -std::numeric_limits<double>::infinity ();
  double hi = std::numeric_limits<double>::infinity ();
  bool lo_open = false, hi_open = false;
  bool refinement = false;

  bool
  contains (double v) const
  {
    return std::isfinite (v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string
  text () const
  {
    auto num = [] (double v) {
      std::ostringstream os;
      os << v;
      return os.str ();
    };
    if (std::isinf (hi))
      return (lo_open ? "> " : ">= ") + num (lo);
    return std::string ("in ") + (lo_open ? "(" : "[") + num (lo) + ", " + num (hi) + (hi_open ? ")" : "]");
  }
};
constexpr double kInf = std::numeric_limits<double>::infinity ();
// Seed of every shape distribution's sampling: a signature depends on the
// object's points alone.
constexpr std::uint32_t kShapeDistributionSeed = 42;
const Range kAny{};
const Range kPositive{0.0, kInf, true, false};
const Range kNonNegative{0.0, kInf, false, false};
const Range kAtLeastOne{1.0, kInf, false, false};
const Range kShare{0.0, 1.0, false, true}; // [0, 1)
const Range kRefinement{-kInf, kInf, false, false, true};

// The model parameters, once, in file order: writing, reading, comparing
// (parameterBytes) and validating (checkParameters) all walk this list, so
// they cannot disagree. Each entry names its stored type, its name (the
// ShapeMotifParameters member), the values it may take, the format that
// introduced it and the value models of older formats imply; enumerations
// name their largest valid value.
template <typename Params, typename Visitor>
void
forEachParameter (Params& p, Visitor& v)
{
  auto& s = p.segmentation;
  auto& os = s.over_segmentation;
  v.template field<float> (p.voxel_leaf, "voxel_leaf", kNonNegative);
  // 0 region growing, 1 supervoxels, 2 seeded growing (added in the same
  // format version: older readers reject a 2 as an invalid value).
  v.enumeration (s.method, 2, "over-segmentation method");
  v.template field<float> (os.rg_smoothness_angle, "rg_smoothness_angle", Range{0.0, 3.1416, false, false});
  v.template field<float> (os.rg_curvature_threshold, "rg_curvature_threshold", kNonNegative);
  v.template field<std::uint32_t> (os.rg_neighbours, "rg_neighbours", kAtLeastOne);
  v.template field<float> (os.sv_voxel_resolution, "sv_voxel_resolution", kPositive);
  v.template field<float> (os.sv_seed_resolution, "sv_seed_resolution", kPositive);
  v.template field<float> (os.sv_spatial_importance, "sv_spatial_importance", kNonNegative);
  v.template field<float> (os.sv_normal_importance, "sv_normal_importance", kNonNegative);
  v.enumeration (s.refinement.mode, 2, "refinement mode");
  v.template field<double> (s.refinement.merge_threshold, "merge_threshold", kRefinement);
  v.template field<float> (s.refinement.curvature_threshold, "curvature_threshold", kRefinement);
  v.template field<float> (s.normal_radius, "normal_radius", kPositive);
  v.template field<float> (s.contact_radius, "contact_radius", kPositive);
  v.template field<std::uint8_t> (p.refine_given_segments, "refine_given_segments", kAny);
  // The FPFH needs more surface than the normals do; 20 cm is beyond any
  // object part the descriptions were measured on.
  v.template field<double> (p.fpfh_radius, "fpfh_radius", Range{0.0, 0.2, true, false});
  v.template field<std::uint8_t> (p.literal_unions, "literal_unions", kAny);
  v.template field<std::uint32_t> (p.dictionary_levels, "dictionary_levels",
                                   Range{1.0, static_cast<double> (HierarchicalDictionary::kMaxLevels), false, false});
  v.enumeration (p.word_assignment, 1, "word assignment");
  v.list (p.description_levels, "description_levels");
  v.template field<std::uint32_t> (p.max_motif_level, "max_motif_level", kAtLeastOne);
  v.template field<std::uint32_t> (p.max_occurrences_per_level, "max_occurrences_per_level", kAtLeastOne);
  v.enumeration (p.identity, 1, "motif identity");
  v.template field<double> (p.sigma, "sigma", kPositive);
  v.enumeration (p.pooling, 1, "pooling");
  v.enumeration (p.voting, 1, "voting");
  v.template field<std::uint64_t> (p.seed, "seed", kAny);
  // Formats 1-2 predate whole-object motifs: their hierarchies are the paper's.
  v.template field<std::uint32_t> (p.whole_object_levels, "whole_object_levels", kNonNegative, 3, 0u);
  // Format 4 is written for condensed models only.
  v.template field<std::uint32_t> (p.max_prototypes, "max_prototypes", kAny, 4, 0u);
  v.template field<double> (p.condense_radius, "condense_radius", kShare, 4, 0.0);
  // Format 5 is written for models with normal scatter descriptions only.
  v.template field<double> (p.scatter_weight, "scatter_weight", kShare, 5, 0.0);
  // Format 6 is written for models with per-category size familiarity only.
  v.template field<std::uint8_t> (p.category_size_familiarity, "category_size_familiarity", kAny, 6, false);
  // Format 7 is written for models with a point budget only.
  v.template field<std::uint32_t> (p.point_budget, "point_budget", kNonNegative, 7, 0u);
  // Format 9 is written for models with shape distribution evidence only.
  v.template field<double> (p.shape_distribution_weight, "shape_distribution_weight", kNonNegative, 9, 0.0);
  v.template field<std::uint32_t> (p.shape_distribution_samples, "shape_distribution_samples",
                                   Range{1.0, 1e6, false, false}, 9, defaults::kShapeDistributionSamples);
  // Format 10 is written for models with a floor under the ensemble's scores only.
  v.template field<double> (p.shape_distribution_floor, "shape_distribution_floor", Range{0.0, 1.0, false, false}, 10,
                            0.0);
  // Format 11 is written for models whose crease guard needs several flat
  // border points; older models trusted any one.
  v.template field<std::uint32_t> (s.refinement.min_flat_border_points, "min_flat_border_points",
                                   Range{0.0, 1e6, false, false}, 11, 1u);
  v.template field<double> (s.refinement.min_flat_border_share, "min_flat_border_share", kRefinement, 11, 0.0);
  // Format 12 is written for models with the refinement's face guard; older
  // models had none (an alignment of 0).
  v.template field<double> (s.refinement.min_face_alignment, "min_face_alignment", kRefinement, 12, 0.0);
  v.template field<std::uint32_t> (s.refinement.min_face_points, "min_face_points", Range{0.0, 1e6, false, false}, 12,
                                   defaults::kMinFacePoints);
  v.template field<double> (s.refinement.face_planarity, "face_planarity", kRefinement, 12, defaults::kFacePlanarity);
  // Format 13 is written for models whose flatness follows the candidate's
  // noise; older models used the absolute curvature threshold (a factor of 0).
  v.template field<double> (s.refinement.curvature_noise_factor, "curvature_noise_factor", kRefinement, 13, 0.0);
  v.template field<double> (s.refinement.curvature_noise_quantile, "curvature_noise_quantile", kRefinement, 13,
                            defaults::kCurvatureNoiseQuantile);
  // Format 14 is written for models with a shape distribution familiarity
  // bound; older models had none (a bound of 0).
  v.template field<double> (p.shape_distribution_bound, "shape_distribution_bound", Range{0.0, 1000.0, false, false},
                            14, 0.0);
  // Format 15 is written for models that weigh the shape distribution of a
  // single-segment object on its own; older models weighed every object alike.
  v.template field<double> (p.shape_distribution_single_segment_weight, "shape_distribution_single_segment_weight",
                            Range{0.0, 1000.0, false, false}, 15, 0.0);
}

// Finds the first parameter outside its range, in list order.
struct ParameterValidator
{
  std::string why;

  template <typename Stored, typename T>
  void
  field (const T& x, const char* name, const Range& range, std::uint32_t = 1, T = T ())
  {
    if (why.empty () && !range.refinement && !range.contains (static_cast<double> (x)))
      why = std::string (name) + " must be " + range.text ();
  }
  template <typename E>
  void
  enumeration (const E& e, std::uint8_t max, const char* name)
  {
    if (why.empty () && static_cast<unsigned> (e) > max)
      why = std::string ("invalid ") + name;
  }
  void
  list (const std::vector<unsigned>& v, const char* name)
  {
    if (why.empty () && v.empty ())
      why = std::string (name) + " is empty";
    std::vector<unsigned> sorted = v;
    std::sort (sorted.begin (), sorted.end ());
    if (why.empty () && std::adjacent_find (sorted.begin (), sorted.end ()) != sorted.end ())
      why = std::string (name) + " repeats a level";
  }
};

// Every parameter's name and value as text, in list order: what tells two
// models' parameters apart.
struct ParameterLister
{
  std::vector<std::pair<std::string, std::string>> items;

  template <typename Stored, typename T>
  void
  field (const T& x, const char* name, const Range&, std::uint32_t = 1, T = T ())
  {
    std::ostringstream os;
    os << +x; // + prints a byte-sized value as a number
    items.emplace_back (name, os.str ());
  }
  template <typename E>
  void
  enumeration (const E& e, std::uint8_t, const char* name)
  {
    items.emplace_back (name, std::to_string (static_cast<unsigned> (e)));
  }
  void
  list (const std::vector<unsigned>& v, const char* name)
  {
    std::string text;
    for (const unsigned x : v)
      text += (text.empty () ? "" : ",") + std::to_string (x);
    items.emplace_back (name, text);
  }
};

// The first parameter in which \a a and \a b differ, as "name A and B"
// (empty when they agree).
std::string
parameterDifference (const ShapeMotifParameters& a, const ShapeMotifParameters& b)
{
  ParameterLister la, lb;
  forEachParameter (a, la);
  forEachParameter (b, lb);
  for (std::size_t i = 0; i < la.items.size () && i < lb.items.size (); ++i)
    if (la.items[i].second != lb.items[i].second)
      return la.items[i].first + " " + la.items[i].second + " and " + lb.items[i].second;
  return std::string ();
}

struct ParameterWriter
{
  internal::BinaryWriter& w;
  std::uint32_t format;

  template <typename Stored, typename T>
  void
  field (const T& x, const char*, const Range&, std::uint32_t since = 1, T = T ())
  {
    if (since <= format)
      w.write<Stored> (static_cast<Stored> (x));
  }
  template <typename E>
  void
  enumeration (const E& e, std::uint8_t, const char*)
  {
    w.write<std::uint8_t> (static_cast<std::uint8_t> (e));
  }
  void
  list (const std::vector<unsigned>& v, const char*)
  {
    w.writeVector (v);
  }
};

struct ParameterReader
{
  internal::BinaryReader& r;
  std::uint32_t format;

  template <typename Stored, typename T>
  void
  field (T& x, const char* what, const Range&, std::uint32_t since = 1, T older = T ())
  {
    x = since <= format ? static_cast<T> (r.read<Stored> (what)) : older;
  }
  template <typename E>
  void
  enumeration (E& e, std::uint8_t max, const char* what)
  {
    const auto v = r.read<std::uint8_t> (what);
    if (v > max)
      throw internal::FormatError (std::string ("invalid value of ") + what);
    e = static_cast<E> (v);
  }
  void
  list (std::vector<unsigned>& v, const char* what)
  {
    v = r.readVector<unsigned> (what);
  }
};

void
writeParameters (const ShapeMotifParameters& p, internal::BinaryWriter& w, std::uint32_t format)
{
  ParameterWriter writer{w, format};
  forEachParameter (p, writer);
}

ShapeMotifParameters
readParameters (internal::BinaryReader& r, std::uint32_t format)
{
  ShapeMotifParameters p;
  ParameterReader reader{r, format};
  forEachParameter (p, reader);
  if (format == 4 && !condensing (p))
    throw internal::FormatError ("a format-4 model without condensation");
  if (format == 6 && !p.category_size_familiarity)
    throw internal::FormatError ("a format-6 model without per-category size familiarity");
  if (format == 7 && p.point_budget == 0)
    throw internal::FormatError ("a format-7 model without a point budget");
  if (format == kShapeDistributionFormat && !(p.shape_distribution_weight > 0.0))
    throw internal::FormatError ("a format-9 model without shape distribution evidence");
  if (format == kScoreFloorFormat && !(p.shape_distribution_weight > 0.0 && p.shape_distribution_floor > 0.0))
    throw internal::FormatError ("a format-10 model without shape distribution evidence and a score floor");
  if (format == kFlatBorderFormat && !flatBorderRule (p))
    throw internal::FormatError ("a format-11 model without a flat border rule");
  if (format == kFaceGuardFormat && !faceGuard (p))
    throw internal::FormatError ("a format-12 model without a face guard");
  if (format == kCurvatureNoiseFormat && !curvatureNoise (p))
    throw internal::FormatError ("a format-13 model without noise-relative flatness");
  if (format == kShapeBoundFormat && !shapeBound (p))
    throw internal::FormatError ("a format-14 model without a shape distribution familiarity bound");
  if (format == kSingleSegmentWeightFormat && !singleSegmentWeight (p))
    throw internal::FormatError ("a format-15 model without a single-segment shape distribution weight");
  if (format == 5 && !(p.scatter_weight > 0.0 && p.scatter_weight < 1.0))
    throw internal::FormatError ("a format-5 model without a scatter weight in (0, 1)");
  return p;
}

std::string
parameterBytes (const ShapeMotifParameters& p)
{
  internal::BinaryWriter w;
  writeParameters (p, w, formatFor (p));
  return w.bytes ();
}

bool
checkParameters (const ShapeMotifParameters& p, std::string& why)
{
  ParameterValidator v;
  forEachParameter (p, v);
  why = v.why;
  if (why.empty ())
    validateRefinementParameters (p.segmentation.refinement, &why);
  if (why.empty () && !(p.fpfh_radius > p.segmentation.normal_radius))
  {
    std::ostringstream os;
    os << "fpfh_radius must be > normal_radius (" << p.segmentation.normal_radius << " m)";
    why = os.str ();
  }
  for (const auto f : p.description_levels)
    if (why.empty () && (f < 1 || f > p.dictionary_levels))
      why = "description level " + std::to_string (f) + " is outside the dictionary's 1.." +
            std::to_string (p.dictionary_levels);
  return why.empty ();
}
} // namespace

double
FamiliarityModel::threshold () const
{
  const std::uint64_t n = count ();
  if (n == 0 || rejection_quantile <= 0.0)
    return 0.0;
  // The smallest bin edge below which at least the quantile's share of the training objects lie.
  const double target = rejection_quantile * static_cast<double> (n);
  std::uint64_t below = 0;
  for (std::size_t b = 0; b < histogram.size (); ++b)
  {
    below += histogram[b];
    if (static_cast<double> (below) >= target)
      return static_cast<double> (b) / static_cast<double> (kBins);
  }
  return 1.0;
}

double
FamiliarityModel::sizeFamiliarity (const Eigen::Vector3f& extents, int label,
                                   const Eigen::Vector3f& central_extents) const
{
  if (!(max_extents[0] > 0.f))
    return 1.0;
  double outside = 0.0;
  if (label >= 0 && static_cast<std::size_t> (label) < category_extents.size () &&
      category_extents[static_cast<std::size_t> (label)].count >= kMinCategoryObjects && central_extents[0] > 0.f)
  {
    const Eigen::Vector3f& lo = category_extents[static_cast<std::size_t> (label)].min;
    const Eigen::Vector3f& hi = category_extents[static_cast<std::size_t> (label)].max;
    for (int k = 0; k < 3; ++k)
    {
      const double e = std::max (1e-6, static_cast<double> (central_extents[k]));
      outside = std::max (outside, std::log (e / (1.2 * hi[k])));
      if (lo[k] > 0.f)
        outside = std::max (outside, std::log (0.5 * lo[k] / e));
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    const double e = std::max (1e-6, static_cast<double> (extents[k]));
    outside = std::max (outside, std::log (e / (1.1 * max_extents[k])));
    if (min_extents[k] > 0.f)
      outside = std::max (outside, std::log (0.5 * min_extents[k] / e));
  }
  if (min_elongation > 0.f && extents[0] > 0.f)
    outside = std::max (
        outside, std::log (0.5 * min_elongation / std::max (1e-6, static_cast<double> (extents[1] / extents[0]))));
  return std::exp (-outside / 0.1);
}

void
FamiliarityModel::add (double description_familiarity, const Eigen::Vector3f& extents, int label,
                       const Eigen::Vector3f& central_extents)
{
  if (label >= 0 && central_extents[0] > 0.f)
  {
    const auto c = static_cast<std::size_t> (label);
    if (category_extents.size () <= c)
      category_extents.resize (c + 1);
    category_extents[c].widen (1, central_extents, central_extents);
  }
  if (histogram.size () != kBins)
    histogram.assign (kBins, 0);
  const double f = std::clamp (description_familiarity, 0.0, 1.0);
  ++histogram[std::min (kBins - 1, static_cast<std::size_t> (f * static_cast<double> (kBins)))];
  const float elongation = extents[0] > 0.f ? extents[1] / extents[0] : 0.f;
  if (count () == 1 || !(max_extents[0] > 0.f))
  {
    min_extents = extents;
    max_extents = extents;
    min_elongation = elongation;
  }
  else
  {
    min_extents = min_extents.cwiseMin (extents);
    max_extents = max_extents.cwiseMax (extents);
    min_elongation = std::min (min_elongation, elongation);
  }
}

void
FamiliarityModel::merge (const FamiliarityModel& other)
{
  if (other.count () == 0)
    return;
  if (count () == 0)
  {
    const double q = rejection_quantile;
    *this = other;
    rejection_quantile = q;
    return;
  }
  for (std::size_t b = 0; b < kBins; ++b)
    histogram[b] += other.histogram[b];
  min_extents = min_extents.cwiseMin (other.min_extents);
  max_extents = max_extents.cwiseMax (other.max_extents);
  min_elongation = std::min (min_elongation, other.min_elongation);
  if (category_extents.size () < other.category_extents.size ())
    category_extents.resize (other.category_extents.size ());
  for (std::size_t c = 0; c < other.category_extents.size (); ++c)
  {
    const auto& o = other.category_extents[c];
    category_extents[c].widen (o.count, o.min, o.max);
  }
}

std::uint64_t
FamiliarityModel::count () const
{
  return std::accumulate (histogram.begin (), histogram.end (), std::uint64_t{0});
}

ShapeMotifModel::ShapeMotifModel () : learned_ (std::make_unique<LearnedState> ()) {}

ShapeMotifModel::ShapeMotifModel (const ShapeMotifModel& other)
    : params_ (other.params_), threads_ (other.threads_), dictionary_ (other.dictionary_),
      dictionary_id_ (other.dictionary_id_), ensemble_ (other.ensemble_),
      learned_ (std::make_unique<LearnedState> (*other.learned_)), threshold_override_ (other.threshold_override_)
{}

ShapeMotifModel::ShapeMotifModel (ShapeMotifModel&& other)
    : params_ (std::move (other.params_)), threads_ (other.threads_), dictionary_ (std::move (other.dictionary_)),
      dictionary_id_ (other.dictionary_id_), ensemble_ (std::move (other.ensemble_)),
      learned_ (std::make_unique<LearnedState> (std::move (*other.learned_))),
      threshold_override_ (other.threshold_override_)
{}

ShapeMotifModel&
ShapeMotifModel::operator= (const ShapeMotifModel& other)
{
  if (this != &other)
  {
    params_ = other.params_;
    threads_ = other.threads_;
    dictionary_ = other.dictionary_;
    dictionary_id_ = other.dictionary_id_;
    ensemble_ = other.ensemble_;
    *learned_ = *other.learned_;
    threshold_override_ = other.threshold_override_;
  }
  return *this;
}

ShapeMotifModel&
ShapeMotifModel::operator= (ShapeMotifModel&& other)
{
  if (this != &other)
  {
    params_ = std::move (other.params_);
    threads_ = other.threads_;
    dictionary_ = std::move (other.dictionary_);
    dictionary_id_ = other.dictionary_id_;
    ensemble_ = std::move (other.ensemble_);
    *learned_ = std::move (*other.learned_);
    threshold_override_ = other.threshold_override_;
  }
  return *this;
}

ShapeMotifModel::~ShapeMotifModel () = default;

const ShapeMotifModel::LearnedState&
ShapeMotifModel::getLearnedState () const
{
  return *learned_;
}

double
ShapeMotifModel::getFamiliarityThreshold () const
{
  return threshold_override_ >= 0.0 ? threshold_override_ : getLearnedFamiliarityThreshold ();
}

double
ShapeMotifModel::getLearnedFamiliarityThreshold () const
{
  return learned_->familiarity.threshold ();
}

double
ShapeMotifModel::getRejectionQuantile () const
{
  return learned_->familiarity.rejection_quantile;
}

std::uint64_t
ShapeMotifModel::getTrainingObjectCount () const
{
  return learned_->familiarity.count ();
}

double
ShapeMotifModel::getConfidenceTemperature () const
{
  return learned_->calibration.temperature;
}

bool
ShapeMotifModel::setRejectionQuantile (double quantile)
{
  if (!ShapeMotifModel::isValidRejectionQuantile (quantile))
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::setRejectionQuantile] %g is not in [0, %g].\n", quantile,
               ShapeMotifModel::kMaxRejectionQuantile);
    return false;
  }
  learned_->familiarity.rejection_quantile = quantile;
  return true;
}

double
ConfidenceCalibration::probability (const std::vector<double>& scores, std::size_t label) const
{
  if (label >= scores.size () || !(scores[label] > 0.0))
    return 0.0;
  double sum = 0.0;
  for (const double x : scores)
    sum += x > 0.0 ? std::pow (x / scores[label], 1.0 / temperature) : 0.0;
  return 1.0 / sum;
}

void
ConfidenceCalibration::fit (const std::vector<std::vector<double>>& scores, const std::vector<int>& labels)
{
  temperature = 1.0;
  objects = 0;
  constexpr double kFloor = 1e-6;
  double best = std::numeric_limits<double>::infinity ();
  for (int k = 0; k <= 240; ++k)
  {
    const double t = 0.05 * std::pow (100.0, k / 240.0);
    double nll = 0.0;
    std::uint64_t n = 0;
    for (std::size_t i = 0; i < scores.size (); ++i)
    {
      const auto& s = scores[i];
      const auto y = static_cast<std::size_t> (labels[i]);
      if (labels[i] < 0 || y >= s.size () || *std::max_element (s.begin (), s.end ()) <= 0.0)
        continue;
      double log_sum = -std::numeric_limits<double>::infinity ();
      for (const double x : s)
      {
        const double v = std::log (std::max (x, kFloor)) / t;
        log_sum = std::max (log_sum, v) + std::log1p (std::exp (-std::abs (log_sum - v)));
      }
      nll += log_sum - std::log (std::max (s[y], kFloor)) / t;
      ++n;
    }
    if (n > 0 && nll < best)
    {
      best = nll;
      temperature = t;
      objects = n;
    }
  }
}

void
ConfidenceCalibration::merge (const ConfidenceCalibration& other)
{
  if (other.objects == 0)
    return;
  const double n = static_cast<double> (objects), m = static_cast<double> (other.objects);
  temperature = std::exp ((n * std::log (temperature) + m * std::log (other.temperature)) / (n + m));
  objects += other.objects;
}

void
ShapeMotifModel::learnFromTrainingObjects (const std::vector<ObjectDescription>& objects,
                                           const std::vector<int>& labels)
{
  const double quantile = learned_->familiarity.rejection_quantile;
  learned_->familiarity = FamiliarityModel ();
  learned_->familiarity.rejection_quantile = quantile;
  const long n = static_cast<long> (objects.size ());
  // The shape distributions first: the calibration sees the scores the
  // model will give, each training object's own signature left out.
  learned_->shape_distribution = ShapeDistributionModel ();
  std::vector<std::size_t> row (objects.size (), 0);
  const bool weigh = params_.shape_distribution_weight > 0.0;
  if (weigh)
  {
    learned_->shape_distribution.signatures.resize (ensemble_.getCategoryNames ().size ());
    for (std::size_t i = 0; i < objects.size (); ++i)
    {
      row[i] = learned_->shape_distribution.signatures[static_cast<std::size_t> (labels[i])].size () /
               internal::kShapeDistributionBins;
      if (!learned_->shape_distribution.add (objects[i].shape_distribution, labels[i]))
        row[i] = std::numeric_limits<std::size_t>::max ();
    }
  }
  std::vector<std::vector<double>> distances (objects.size ());
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads_ > 0 ? threads_ : omp_get_max_threads())
  for (long i = 0; i < n; ++i)
    if (weigh && row[i] != std::numeric_limits<std::size_t>::max ())
      distances[i] = learned_->shape_distribution.nearestDistances (objects[i].shape_distribution, labels[i], row[i]);
  if (weigh)
  {
    std::vector<double> own;
    for (std::size_t i = 0; i < objects.size (); ++i)
      if (!distances[i].empty () && std::isfinite (distances[i][static_cast<std::size_t> (labels[i])]))
        own.push_back (distances[i][static_cast<std::size_t> (labels[i])]);
    if (!own.empty ())
    {
      std::nth_element (own.begin (), own.begin () + own.size () / 2, own.end ());
      learned_->shape_distribution.scale = own[own.size () / 2];
      learned_->shape_distribution.scale_objects = own.size ();
    }
  }
  std::vector<double> f (objects.size (), 0.0);
  std::vector<std::vector<double>> scores (objects.size ());
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads_ > 0 ? threads_ : omp_get_max_threads())
  for (long i = 0; i < n; ++i)
  {
    MotifEnsembleResult r;
    if (ensemble_.classify (objects[i].graph, r, labels[i]))
    {
      f[i] = r.description_familiarity;
      scores[i] = r.scores;
      if (!distances[i].empty () && r.label >= 0)
        learned_->shape_distribution.weigh (scores[i], distances[i],
                                            shapeDistributionWeight (params_, objects[i].graph.size ()),
                                            params_.shape_distribution_floor);
    }
  }
  for (std::size_t i = 0; i < objects.size (); ++i)
    learned_->familiarity.add (f[i], objects[i].extents, labels[i], objects[i].central_extents);
  learned_->calibration.fit (scores, labels);
}

bool
validateParameters (const ShapeMotifParameters& params, std::string* why)
{
  std::string reason;
  const bool ok = checkParameters (params, reason);
  if (why)
    *why = reason;
  return ok;
}

bool
ShapeMotifModel::setParameters (const ShapeMotifParameters& params)
{
  std::string why;
  if (!checkParameters (params, why))
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::setParameters] %s.\n", why.c_str ());
    return false;
  }
  if (dictionary_.isTrained () && parameterBytes (params) != parameterBytes (params_))
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::setParameters] The model is trained; its pipeline "
               "parameters are fixed (clear it by training anew).\n");
    return false;
  }
  params_ = params;
  return true;
}

bool
ShapeMotifModel::describe (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                           const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                           const std::vector<std::uint32_t>* segment_labels, ObjectDescription& out,
                           std::string* error) const
{
  out = ObjectDescription ();
  const char* cls = "[pcl::shape_motif::ShapeMotifModel::describe]";
  if (!cloud)
    return internal::reportFailure (cls, "No object candidate given (a null cloud).", error);
  if (cloud->empty ())
    return internal::reportFailure (cls, "The object candidate is empty (0 points).", error);
  // The extent first: a cloud in other units than metres fails here, with
  // its size, instead of somewhere in the pipeline.
  if (!checkCandidateExtent (*cloud, error))
    return false;
  if (normals && normals->size () != cloud->size ())
    return internal::reportFailure (
        cls, internal::formatMessage ("%zu normals given for %zu points.", normals->size (), cloud->size ()), error);
  if (segment_labels && segment_labels->size () != cloud->size ())
    return internal::reportFailure (
        cls,
        internal::formatMessage ("%zu segment labels given for %zu points.", segment_labels->size (), cloud->size ()),
        error);
  internal::SampledCandidate sampled;
  {
    internal::ScopedTimer timer (out.timings.downsample_ms);
    if (!internal::sampleCandidate (*cloud, normals.get (), segment_labels, params_.voxel_leaf, params_.point_budget,
                                    sampled, error))
      return false;
  }

  // One radius search per point at the largest radius of the front end (the
  // FPFH radius), shared: the normals, the patch graphs and the
  // over-segmentation read the sub-radius parts of the lists, the FPFH pass
  // all of it. Timed as part of the FPFH pass, which would otherwise search.
  double search_ms = 0.0;
  auto neighbourhoods = std::make_shared<PointNeighbourhoods> ();
  {
    internal::ScopedTimer timer (search_ms);
    const double radius = std::max ({params_.fpfh_radius, static_cast<double> (params_.segmentation.normal_radius),
                                     static_cast<double> (params_.segmentation.contact_radius)});
    if (!computePointNeighbourhoods (sampled.cloud, radius, *neighbourhoods))
      return internal::reportFailure (cls, "The point neighbourhoods of the object candidate could not be computed.",
                                      error);
  }

  pcl::PointCloud<pcl::Normal>::Ptr used_normals;
  const bool segmented =
      segment_labels
          ? internal::segmentFromLabels (sampled, neighbourhoods, params_.segmentation, params_.refine_given_segments,
                                         out, used_normals, error)
          : internal::segmentCandidate (sampled, neighbourhoods, params_.segmentation, out, used_normals, error);
  if (!segmented || !internal::describeSegments (sampled.cloud, used_normals, neighbourhoods, params_, out, error))
    return false;
  neighbourhoods.reset ();
  out.timings.description_ms += search_ms;
  out.timings.fpfh_ms += search_ms;
  out.cloud = sampled.cloud;
  out.extents = pcaExtents (*out.cloud, out.central_extents);
  if (params_.shape_distribution_weight > 0.0)
  {
    // A degenerate cloud gets none and is classified by the ensemble alone.
    internal::ScopedTimer timer (out.timings.shape_distribution_ms);
    internal::computeShapeDistribution (out.cloud, params_.shape_distribution_samples, kShapeDistributionSeed,
                                        out.shape_distribution);
  }
  if (!sampled.sensor_pose.matrix ().isIdentity (0.f))
  {
    // Described in the sensor's frame; handed back in the caller's.
    for (auto& p : *out.cloud)
      p.getVector3fMap () = sampled.sensor_pose * p.getVector3fMap ();
    out.cloud->sensor_origin_ = cloud->sensor_origin_;
    out.cloud->sensor_orientation_ = cloud->sensor_orientation_;
  }

  if (dictionary_.isTrained ())
  {
    internal::ScopedTimer timer (out.timings.words_ms);
    if (!dictionary_.assign (out.graph))
      return internal::reportFailure (
          cls,
          internal::formatMessage ("The words of the object candidate's %zu segments could not be assigned.",
                                   out.graph.size ()),
          error);
    out.words_dictionary = dictionary_id_;
  }
  return true;
}

bool
ShapeMotifModel::checkCandidateExtent (const pcl::PointCloud<pcl::PointXYZ>& cloud, std::string* error)
{
  Eigen::Vector3f lo = Eigen::Vector3f::Constant (std::numeric_limits<float>::max ()), hi = -lo;
  bool any = false;
  for (const auto& p : cloud)
  {
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z))
      continue;
    lo = lo.cwiseMin (p.getVector3fMap ());
    hi = hi.cwiseMax (p.getVector3fMap ());
    any = true;
  }
  if (!any)
    return true; // nothing to measure; the front end says what is wrong
  const float side = (hi - lo).maxCoeff ();
  if (!(side > kMaxCandidateExtent))
    return true;
  return internal::reportFailure (
      "[pcl::shape_motif::ShapeMotifModel::describe]",
      internal::formatMessage ("The object candidate is %.1f m across (its bounding box's largest side); "
                               "pcl_shape_motif works in metres and object candidates are at most %g m across -- is "
                               "the cloud in millimetres?",
                               static_cast<double> (side), static_cast<double> (kMaxCandidateExtent)),
      error);
}

void
ShapeMotifModel::configureEnsemble (MotifEnsemble& ensemble) const
{
  ensemble.setDescriptionLevels (params_.description_levels);
  ensemble.setMaxLevel (params_.max_motif_level);
  ensemble.setWholeObjectLevels (params_.whole_object_levels);
  ensemble.setMaxPrototypes (params_.max_prototypes);
  ensemble.setCondenseRadius (params_.condense_radius);
  ensemble.setMaxOccurrencesPerLevel (params_.max_occurrences_per_level);
  ensemble.setIdentity (params_.identity);
  ensemble.setSigma (params_.sigma);
  ensemble.setPooling (params_.pooling);
  ensemble.setVoting (params_.voting);
  ensemble.setSupportUnit (supportUnitFor (params_));
  ensemble.setNumberOfThreads (threads_);
}

bool
ShapeMotifModel::trainEnsemble (std::vector<ObjectDescription>& objects, const std::vector<int>& given_labels,
                                const std::vector<std::string>& given_categories)
{
  // The categories are stored sorted by name, the labels remapped to them:
  // the model does not depend on the order a caller lists its categories in
  // (the apps list a dataset's category folders by name too).
  std::vector<std::size_t> order (given_categories.size ());
  std::iota (order.begin (), order.end (), std::size_t{0});
  std::stable_sort (order.begin (), order.end (),
                    [&] (std::size_t a, std::size_t b) { return given_categories[a] < given_categories[b]; });
  std::vector<std::string> categories;
  std::vector<int> rank (given_categories.size (), 0);
  for (std::size_t k = 0; k < order.size (); ++k)
  {
    categories.push_back (given_categories[order[k]]);
    rank[order[k]] = static_cast<int> (k);
  }
  std::vector<int> labels = given_labels;
  for (auto& y : labels)
    if (y >= 0 && static_cast<std::size_t> (y) < rank.size ())
      y = rank[static_cast<std::size_t> (y)];

  std::vector<ObjectGraph> graphs;
  graphs.reserve (objects.size ());
  for (auto& o : objects)
  {
    if (!useScatterWeight (o.graph, params_.scatter_weight, "[pcl::shape_motif::ShapeMotifModel::train]") ||
        !dictionary_.assign (o.graph))
      return false;
    o.words_dictionary = dictionary_id_;
    graphs.push_back (o.graph);
  }
  MotifEnsemble ensemble;
  configureEnsemble (ensemble);
  if (!ensemble.setCategoryNames (categories) || !ensemble.train (graphs, labels))
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::train] Training the motif hierarchies failed.\n");
    return false;
  }
  ensemble_ = std::move (ensemble);
  learnFromTrainingObjects (objects, labels);
  return true;
}

bool
ShapeMotifModel::train (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
                        const std::vector<std::string>& categories)
{
  const char* cls = "[pcl::shape_motif::ShapeMotifModel::train]";
  std::string why;
  if (!checkParameters (params_, why))
  {
    PCL_ERROR ("%s %s.\n", cls, why.c_str ());
    return false;
  }
  if (objects.empty () || objects.size () != labels.size ())
  {
    PCL_ERROR ("%s %zu objects and %zu labels given.\n", cls, objects.size (), labels.size ());
    return false;
  }
  if (categories.empty ())
  {
    PCL_ERROR ("%s No category names given.\n", cls);
    return false;
  }
  for (const int y : labels)
    if (y < 0 || static_cast<std::size_t> (y) >= categories.size ())
    {
      PCL_ERROR ("%s Label %d is not an index into the %zu categories.\n", cls, y, categories.size ());
      return false;
    }
  // The dictionary is trained on every training segment's description kappa.
  std::vector<Description> descriptions;
  for (auto& o : objects)
  {
    if (!useScatterWeight (o.graph, params_.scatter_weight, cls))
      return false;
    Description d;
    for (std::uint32_t s = 0; s < o.graph.size (); ++s)
      if (o.graph.point_counts[s] > 0 && o.graph.describe ({s}, d))
        descriptions.push_back (d);
  }
  HierarchicalDictionary dictionary;
  dictionary.setNumberOfLevels (params_.dictionary_levels);
  dictionary.setSeed (params_.seed);
  dictionary.setWordAssignment (params_.word_assignment);
  if (!dictionary.train (descriptions))
  {
    PCL_ERROR ("%s Training the dictionary on %zu segment descriptions failed.\n", cls, descriptions.size ());
    return false;
  }
  HierarchicalDictionary previous = dictionary_;
  dictionary_ = std::move (dictionary);
  updateDictionaryId ();
  if (!trainEnsemble (objects, labels, categories))
  {
    dictionary_ = std::move (previous);
    updateDictionaryId ();
    return false;
  }
  return true;
}

bool
ShapeMotifModel::trainWithCurrentDictionary (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
                                             const std::vector<std::string>& categories)
{
  if (!dictionary_.isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::trainWithCurrentDictionary] No dictionary to keep.\n");
    return false;
  }
  if (objects.empty () || objects.size () != labels.size ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::trainWithCurrentDictionary] %zu objects and %zu labels.\n",
               objects.size (), labels.size ());
    return false;
  }
  return trainEnsemble (objects, labels, categories);
}

bool
ShapeMotifModel::addTrainingInstance (ObjectDescription& object, int label)
{
  if (!isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::addTrainingInstance] The model is not trained.\n");
    return false;
  }
  if (!useScatterWeight (object.graph, params_.scatter_weight,
                         "[pcl::shape_motif::ShapeMotifModel::addTrainingInstance]") ||
      !dictionary_.assign (object.graph))
    return false;
  object.words_dictionary = dictionary_id_;
  // Its familiarity before it is added is its leave-one-out familiarity.
  MotifEnsembleResult before;
  const bool known = label >= 0 && ensemble_.classify (object.graph, before);
  if (!ensemble_.addTrainingInstance (object.graph, label))
    return false;
  if (params_.shape_distribution_weight > 0.0)
    learned_->shape_distribution.add (object.shape_distribution, label);
  learned_->familiarity.add (known ? before.description_familiarity : 0.0, object.extents, label,
                             object.central_extents);
  return true;
}

bool
ShapeMotifModel::merge (const ShapeMotifModel& other, std::string* error)
{
  auto fail = [&] (const std::string& why) {
    if (error)
      *error = why;
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::merge] %s.\n", why.c_str ());
    return false;
  };
  if (!isTrained () || !other.isTrained ())
    return fail ("both models must be trained");
  if (parameterBytes (params_) != parameterBytes (other.params_))
  {
    const std::string which = parameterDifference (params_, other.params_);
    return fail ("the models were trained with different pipeline parameters" +
                 (which.empty () ? "" : " (" + which + ")"));
  }
  if (dictionary_.toBytes () != other.dictionary_.toBytes ())
    return fail ("the models have different dictionaries (train shards with --dictionary-from one model)");
  std::string why;
  if (!ensemble_.merge (other.ensemble_, &why))
    return fail (why);
  learned_->familiarity.merge (other.learned_->familiarity);
  learned_->calibration.merge (other.learned_->calibration);
  learned_->shape_distribution.merge (other.learned_->shape_distribution);
  return true;
}

bool
ShapeMotifModel::adoptDictionary (const ShapeMotifModel& other)
{
  if (!other.dictionary_.isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::adoptDictionary] The other model has no dictionary.\n");
    return false;
  }
  params_ = other.params_;
  dictionary_ = other.dictionary_;
  dictionary_id_ = other.dictionary_id_;
  ensemble_.clear ();
  learned_->calibration = ConfidenceCalibration ();
  learned_->shape_distribution = ShapeDistributionModel ();
  const double quantile = learned_->familiarity.rejection_quantile;
  learned_->familiarity = FamiliarityModel ();
  learned_->familiarity.rejection_quantile = quantile;
  return true;
}

bool
ShapeMotifModel::classify (ObjectDescription& object, ShapeMotifResult& result) const
{
  result = ShapeMotifResult ();
  if (!isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::classify] The model is not trained (train or load one).\n");
    return false;
  }
  // Our words go into the object itself (kept for later calls); the rest is
  // the const overload, whose timings the object keeps too.
  if (!hasOurWords (object))
  {
    object.timings.words_ms = 0.0;
    internal::ScopedTimer timer (object.timings.words_ms);
    if (!useScatterWeight (object.graph, params_.scatter_weight, "[pcl::shape_motif::ShapeMotifModel::classify]") ||
        !dictionary_.assign (object.graph))
      return false;
    object.words_dictionary = dictionary_id_;
  }
  const bool ok = classify (static_cast<const ObjectDescription&> (object), result);
  object.timings = result.timings;
  return ok;
}

bool
ShapeMotifModel::classify (const ObjectDescription& object, ShapeMotifResult& result, int leave_out_label) const
{
  result = ShapeMotifResult ();
  if (!isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::classify] The model is not trained (train or load one).\n");
    return false;
  }
  ShapeMotifTimings timings = object.timings;
  // Only the symbolic graph is copied, and only when its words are not ours.
  ObjectGraph own;
  const ObjectGraph* graph = &object.graph;
  if (!hasOurWords (object))
  {
    timings.words_ms = 0.0;
    internal::ScopedTimer timer (timings.words_ms);
    own = object.graph;
    if (!useScatterWeight (own, params_.scatter_weight, "[pcl::shape_motif::ShapeMotifModel::classify]") ||
        !dictionary_.assign (own))
      return false;
    graph = &own;
  }
  timings.motif_ms = 0.0;
  bool ok = false;
  {
    internal::ScopedTimer timer (timings.motif_ms);
    ok = ensemble_.classify (*graph, result, leave_out_label);
  }
  timings.propagation_ms = result.propagation_ms;
  timings.stimulus_ms = result.stimulus_ms;
  timings.fusion_ms = result.fusion_ms;
  if (ok && result.label >= 0 && params_.shape_distribution_weight > 0.0 && !object.shape_distribution.empty () &&
      learned_->shape_distribution.count () > 0)
  {
    internal::ScopedTimer timer (timings.shape_distribution_ms);
    const std::vector<double> distances = learned_->shape_distribution.nearestDistances (object.shape_distribution);
    learned_->shape_distribution.weigh (result.scores, distances, shapeDistributionWeight (params_, graph->size ()),
                                        params_.shape_distribution_floor);
    const auto best = std::max_element (result.scores.begin (), result.scores.end ());
    result.label = static_cast<int> (best - result.scores.begin ());
    if (static_cast<std::size_t> (result.label) < distances.size ())
      result.shape_distribution_familiarity = learned_->shape_distribution.familiarity (
          distances[static_cast<std::size_t> (result.label)], params_.shape_distribution_bound);
    result.name = ensemble_.getCategoryNames ()[static_cast<std::size_t> (result.label)];
    result.confidence = *best;
    result.responses = result.scores; // the soft response vector is the final evidence
  }
  result.segments = graph->size ();
  result.timings = timings;
  result.uncalibrated_confidence = result.confidence;
  if (result.label >= 0)
    result.confidence = learned_->calibration.probability (result.scores, static_cast<std::size_t> (result.label));
  result.size_familiarity = learned_->familiarity.sizeFamiliarity (
      object.extents, params_.category_size_familiarity ? result.label : -1, object.central_extents);
  result.familiarity = result.description_familiarity * result.size_familiarity * result.shape_distribution_familiarity;
  if (ok && leave_out_label < 0 && result.familiarity < getFamiliarityThreshold ())
  {
    result.rejected = true;
    if (result.label >= 0)
      result.rejected_name = result.name;
    result.label = -1;
    result.name = "unknown";
    result.confidence = 0.0;
  }
  return ok;
}

bool
ShapeMotifModel::hasOurWords (const ObjectDescription& object) const
{
  return dictionary_id_ != 0 && object.words_dictionary == dictionary_id_ &&
         object.graph.words.size () >= params_.dictionary_levels &&
         object.graph.scatter_weight == params_.scatter_weight;
}

void
ShapeMotifModel::updateDictionaryId ()
{
  dictionary_id_ = 0;
  if (!dictionary_.isTrained ())
    return;
  std::uint64_t h = 1469598103934665603ull; // FNV-1a 64
  for (const char c : dictionary_.toBytes ())
  {
    h ^= static_cast<unsigned char> (c);
    h *= 1099511628211ull;
  }
  dictionary_id_ = h == 0 ? 1 : h;
}

std::string
ShapeMotifModel::learnedBytes () const
{
  internal::BinaryWriter w;
  writeParameters (params_, w, modelFormat (params_, ensemble_));
  w.writeString (dictionary_.toBytes ());
  w.writeString (ensemble_.toBytes ());
  if (modelFormat (params_, ensemble_) >= kShapeDistributionFormat)
    writeSignatures (learned_->shape_distribution, w);
  return w.bytes ();
}

std::string
ShapeMotifModel::toBytes () const
{
  internal::BinaryWriter w;
  const std::uint32_t format = modelFormat (params_, ensemble_);
  writeFamiliarity (learned_->familiarity, w, format);
  w.write<double> (learned_->calibration.temperature);
  w.write<std::uint64_t> (learned_->calibration.objects);
  if (format >= kShapeDistributionFormat)
  {
    w.write<double> (learned_->shape_distribution.scale);
    w.write<std::uint64_t> (learned_->shape_distribution.scale_objects);
  }
  return internal::wrapModel (learnedBytes () + w.bytes (), format);
}

bool
ShapeMotifModel::fromBytes (const std::string& bytes, std::string* error)
{
  std::string payload;
  std::uint32_t version = 0;
  if (!internal::unwrapModel (bytes, payload, error, &version))
    return false;
  try
  {
    internal::BinaryReader r (payload);
    ShapeMotifParameters params = readParameters (r, version);
    std::string why;
    if (!checkParameters (params, why))
      throw internal::FormatError ("invalid parameters: " + why);
    const std::string dict_bytes = r.readString ("dictionary");
    const std::string ens_bytes = r.readString ("motif hierarchies");
    ShapeDistributionModel shapes;
    if (version >= kShapeDistributionFormat)
      readSignatures (r, shapes);
    // Format 1 models end here: no familiarity, nothing is rejected.
    FamiliarityModel familiarity;
    ConfidenceCalibration calibration;
    if (version >= 2)
    {
      familiarity = readFamiliarity (r, version);
      calibration.temperature = r.read<double> ("confidence temperature");
      calibration.objects = r.read<std::uint64_t> ("calibration objects");
      if (!(calibration.temperature > 0.0 && std::isfinite (calibration.temperature)))
        throw internal::FormatError ("invalid confidence temperature");
    }
    if (version >= kShapeDistributionFormat)
    {
      shapes.scale = r.read<double> ("shape distribution scale");
      shapes.scale_objects = r.read<std::uint64_t> ("shape distribution scale objects");
      if (!(shapes.scale >= 0.0 && std::isfinite (shapes.scale)))
        throw internal::FormatError ("invalid shape distribution scale");
    }
    if (r.remaining () != 0)
      throw internal::FormatError ("trailing bytes after the model");
    HierarchicalDictionary dictionary;
    if (!dictionary.fromBytes (dict_bytes, &why))
      throw internal::FormatError ("dictionary: " + why);
    MotifEnsemble ensemble;
    if (!ensemble.fromBytes (ens_bytes, &why))
      throw internal::FormatError ("motif hierarchies: " + why);
    if (ensemble.getMaxPrototypes () != params.max_prototypes ||
        ensemble.getCondenseRadius () != params.condense_radius)
      throw internal::FormatError ("the motif hierarchies' condensation differs from the model's");
    if (ensemble.getPoolsPrototypes () != (version >= kPooledFormat))
      throw internal::FormatError (version >= kPooledFormat ? "a format-8 model without pooled prototypes"
                                                            : "pooled prototypes in a model older than format 8");
    if (shapes.signatures.size () > ensemble.getCategoryNames ().size ())
      throw internal::FormatError ("shape distributions of more categories than the model has");
    params_ = std::move (params);
    learned_->shape_distribution = std::move (shapes);
    dictionary_ = std::move (dictionary);
    updateDictionaryId ();
    ensemble_ = std::move (ensemble);
    ensemble_.setNumberOfThreads (threads_);
    ensemble_.setSupportUnit (supportUnitFor (params_));
    learned_->familiarity = std::move (familiarity);
    learned_->calibration = calibration;
    return true;
  }
  catch (const internal::FormatError& e)
  {
    if (error)
      *error = std::string ("corrupt model: ") + e.what ();
    return false;
  }
}

bool
ShapeMotifModel::save (const std::string& path, std::string* error) const
{
  if (!isTrained ())
  {
    if (error)
      *error = "the model is not trained";
    return false;
  }
  return writeFileAtomic (path, toBytes (), error);
}

bool
ShapeMotifModel::load (const std::string& path, std::string* error)
{
  std::string bytes;
  if (!readFile (path, bytes, error))
    return false;
  std::string why;
  if (!fromBytes (bytes, &why))
  {
    if (error)
      *error = "'" + path + "': " + why;
    return false;
  }
  return true;
}

} // namespace shape_motif
} // namespace pcl
