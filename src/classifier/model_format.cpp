// The model file: the format a model needs, the list of its parameters
// (written, read, compared and validated from one list), the familiarity
// record and the shape distributions as stored, and ShapeMotifModel's
// persistence (learnedBytes, toBytes, fromBytes, save, load).

#include "classifier/model_format.h"

#include "common/atomic_file.h"
#include <pcl_shape_motif/segment_refinement.h>

#include "classifier/learned_state.h"
#include "common/binary_io.h"
#include "common/model_container.h"
#include "description/shape_distribution.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
namespace
{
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
  // The extents of every category's training objects, from the format that
  // introduced per-category size familiarity on.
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

// Shape distributions: per category the rows' bins as IEEE half precision
// bits (the model keeps them rounded so, see ShapeDistributionModel).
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

// The formats that introduced, in turn: shape distribution evidence (written
// for models with it only), a floor under the ensemble's scores, a crease
// guard that needs several flat border points, the refinement's face guard,
// flatness relative to the candidate's noise, a bound on the shape
// distribution familiarity, a shape distribution weight of its own for
// single-segment objects.
constexpr std::uint32_t kShapeDistributionFormat = 9u;
constexpr std::uint32_t kScoreFloorFormat = 10u;
constexpr std::uint32_t kFlatBorderFormat = 11u;
constexpr std::uint32_t kFaceGuardFormat = 12u;
constexpr std::uint32_t kCurvatureNoiseFormat = 13u;
constexpr std::uint32_t kShapeBoundFormat = 14u;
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

// The oldest format that holds the parameters (models of the paper's
// descriptions get the oldest one written).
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

// The format that stores every distinct prototype once
// (MotifEnsemble::getPoolsPrototypes), whatever the parameters; ensembles
// read from older model files keep theirs.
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
// introduced it and the value older model files are read with; enumerations
// name their largest valid value.
template <typename Params, typename Visitor>
void
forEachParameter (Params& p, Visitor& v)
{
  auto& s = p.segmentation;
  auto& os = s.over_segmentation;
  v.template field<float> (p.voxel_leaf, "voxel_leaf", kNonNegative);
  // 0 region growing, 1 supervoxels, 2 seeded growing (a value older
  // readers reject as invalid).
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
  // Older model files predate whole-object motifs: read as the paper's hierarchies.
  v.template field<std::uint32_t> (p.whole_object_levels, "whole_object_levels", kNonNegative, 3, 0u);
  // Written for condensed models only; older model files read as uncondensed.
  v.template field<std::uint32_t> (p.max_prototypes, "max_prototypes", kAny, 4, 0u);
  v.template field<double> (p.condense_radius, "condense_radius", kShare, 4, 0.0);
  // Written for models with normal scatter descriptions only; older model
  // files read with the paper's descriptions (a weight of 0).
  v.template field<double> (p.scatter_weight, "scatter_weight", kShare, 5, 0.0);
  // Written for models with per-category size familiarity only; older model
  // files read without it.
  v.template field<std::uint8_t> (p.category_size_familiarity, "category_size_familiarity", kAny, 6, false);
  // Written for models with a point budget only; older model files read without one.
  v.template field<std::uint32_t> (p.point_budget, "point_budget", kNonNegative, 7, 0u);
  // Written for models with shape distribution evidence only; older model
  // files read without it (a weight of 0).
  v.template field<double> (p.shape_distribution_weight, "shape_distribution_weight", kNonNegative, 9, 0.0);
  v.template field<std::uint32_t> (p.shape_distribution_samples, "shape_distribution_samples",
                                   Range{1.0, 1e6, false, false}, 9, defaults::kShapeDistributionSamples);
  // Written for models with a floor under the ensemble's scores only; older
  // model files read without one.
  v.template field<double> (p.shape_distribution_floor, "shape_distribution_floor", Range{0.0, 1.0, false, false}, 10,
                            0.0);
  // Written for models whose crease guard needs several flat border points;
  // older model files read with any one.
  v.template field<std::uint32_t> (s.refinement.min_flat_border_points, "min_flat_border_points",
                                   Range{0.0, 1e6, false, false}, 11, 1u);
  v.template field<double> (s.refinement.min_flat_border_share, "min_flat_border_share", kRefinement, 11, 0.0);
  // Written for models with the refinement's face guard; older model files
  // read without one (an alignment of 0).
  v.template field<double> (s.refinement.min_face_alignment, "min_face_alignment", kRefinement, 12, 0.0);
  v.template field<std::uint32_t> (s.refinement.min_face_points, "min_face_points", Range{0.0, 1e6, false, false}, 12,
                                   defaults::kMinFacePoints);
  v.template field<double> (s.refinement.face_planarity, "face_planarity", kRefinement, 12, defaults::kFacePlanarity);
  // Written for models whose flatness follows the candidate's noise; older
  // model files read with the absolute curvature threshold (a factor of 0).
  v.template field<double> (s.refinement.curvature_noise_factor, "curvature_noise_factor", kRefinement, 13, 0.0);
  v.template field<double> (s.refinement.curvature_noise_quantile, "curvature_noise_quantile", kRefinement, 13,
                            defaults::kCurvatureNoiseQuantile);
  // Written for models with a shape distribution familiarity bound; older
  // model files read without one (a bound of 0).
  v.template field<double> (p.shape_distribution_bound, "shape_distribution_bound", Range{0.0, 1000.0, false, false},
                            14, 0.0);
  // Written for models that weigh the shape distribution of a single-segment
  // object on its own; older model files read with every object weighed alike.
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

/// The familiarity support unit of the ensemble for the model's descriptions.
double
modelSupportUnit (const ShapeMotifParameters& p)
{
  return p.scatter_weight > 0.0 ? MotifEnsemble::kScatterSupportUnit : MotifEnsemble::kSupportUnit;
}

bool
checkModelParameters (const ShapeMotifParameters& p, std::string& why)
{
  return checkParameters (p, why);
}

std::string
modelParameterBytes (const ShapeMotifParameters& p)
{
  return parameterBytes (p);
}

std::string
modelParameterDifference (const ShapeMotifParameters& a, const ShapeMotifParameters& b)
{
  return parameterDifference (a, b);
}

bool
usesSingleSegmentWeight (const ShapeMotifParameters& p)
{
  return singleSegmentWeight (p);
}
} // namespace internal

// The persistence below reads and writes with the format helpers above.
using namespace internal;

bool
validateParameters (const ShapeMotifParameters& params, std::string* why)
{
  std::string reason;
  const bool ok = internal::checkModelParameters (params, reason);
  if (why)
    *why = reason;
  return ok;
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
    if (!internal::checkModelParameters (params, why))
      throw internal::FormatError ("invalid parameters: " + why);
    const std::string dict_bytes = r.readString ("dictionary");
    const std::string ens_bytes = r.readString ("motif hierarchies");
    ShapeDistributionModel shapes;
    if (version >= kShapeDistributionFormat)
      readSignatures (r, shapes);
    // The oldest model files end here: no familiarity, nothing is rejected.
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
    ensemble_.setSupportUnit (internal::modelSupportUnit (params_));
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
