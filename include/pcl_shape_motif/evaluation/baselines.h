#pragma once
/// \file baselines.h
/// The alternative methods of the paper's "Comparison to Alternative Methods"
/// (fpfh_nn, vocabulary_tree) and what a PCL user would use today (vfh_nn,
/// esf_nn, sac_primitives), all as evaluation::Method so they run on the
/// same splits.

#include <pcl_shape_motif/common.h>
#include <pcl_shape_motif/evaluation/method.h>
#include <pcl_shape_motif/export.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
/// Per-object inputs of the cloud-based baselines (object id = index).
using CloudPool = std::vector<pcl::PointCloud<pcl::PointXYZ>::ConstPtr>;
/// Per-object segment description sets (object id = index), e.g. the mean
/// FPFH of every segment of the object as the description stage gives them.
using DescriptionSet = std::vector<Description>;
using DescriptionPool = std::vector<DescriptionSet>;

/// VFH signature (308 bins) of a whole object: normals from the
/// \a normal_k nearest neighbours (scale-free, objects come in any unit),
/// viewpoint at the origin (the sensor). Non-finite points are skipped.
/// Returns false with a message for fewer than 3 finite points.
PCL_SHAPE_MOTIF_EXPORT bool
computeVfhSignature (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::VectorXf& signature, int normal_k = 10,
                     std::string* error = nullptr);

/// ESF signature (640 bins), deterministic: pcl::ESFEstimation 1.13 calls
/// srand(time(nullptr)) and rand() inside computeESF, so two runs in
/// different seconds differ and calls interfere through the global rand
/// state. This runs PCL's ESF (its voxel grid and line tests via the
/// protected members) with the sampling loop driven by std::minstd_rand
/// seeded with \a seed, and with a bound on rejected triples (PCL loops
/// forever on collinear or < 3 distinct points). Thread-safe.
PCL_SHAPE_MOTIF_EXPORT bool
computeEsfSignature (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::VectorXf& signature, std::uint32_t seed = 42,
                     std::string* error = nullptr);

/// Distances between histograms.
enum class HistogramDistance
{
  L1,
  L2,
  /// sum (a-b)^2 / (a+b), as flann::ChiSquareDistance.
  CHI_SQUARE
};

/// k-NN on a global descriptor (vfh_nn, esf_nn): descriptors are computed
/// once per object in prepare(); train() builds a FLANN index (exact linear
/// search, deterministic) per category; the score of category c is minus
/// the mean distance to the k nearest training objects of c (k = 1: the
/// 1-NN decision, and rank 2 = the nearest other category).
class PCL_SHAPE_MOTIF_EXPORT GlobalDescriptorNN : public Method
{
public:
  using Ptr = std::shared_ptr<GlobalDescriptorNN>;
  enum class Descriptor
  {
    VFH,
    ESF
  };

  /// \a clouds is shared, not copied; it must outlive the method.
  GlobalDescriptorNN (Descriptor descriptor, std::shared_ptr<const CloudPool> clouds);
  ~GlobalDescriptorNN () override;

  /// "vfh_nn" or "esf_nn".
  std::string
  getName () const override;

  void
  setK (int k)
  {
    k_ = k < 1 ? 1 : k;
  }
  int
  getK () const
  {
    return k_;
  }
  /// Default: CHI_SQUARE for VFH, L1 for ESF.
  void
  setDistance (HistogramDistance d)
  {
    distance_ = d;
  }
  HistogramDistance
  getDistance () const
  {
    return distance_;
  }
  void
  setSeed (std::uint32_t seed)
  {
    seed_ = seed;
  }
  /// Threads for prepare() (results do not depend on it). 0 = OpenMP default.
  void
  setNumberOfThreads (int threads)
  {
    threads_ = threads;
  }

  bool
  prepare (const std::vector<std::size_t>& objects, std::string* error) override;
  bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels, std::size_t num_categories,
         std::string* error) override;
  bool
  score (std::size_t object, Eigen::VectorXd& scores) override;

  /// The descriptor of \a object after prepare (empty if it failed).
  const Eigen::VectorXf&
  getDescriptor (std::size_t object) const;

private:
  struct Impl;
  Descriptor descriptor_;
  std::shared_ptr<const CloudPool> clouds_;
  int k_ = 1;
  HistogramDistance distance_;
  std::uint32_t seed_ = 42;
  int threads_ = 0;
  std::unique_ptr<Impl> impl_;
};

/// Parameters of the sac_primitives baseline (lengths in metres).
struct SacPrimitiveParameters
{
  /// Leaf size of the pcl::VoxelGrid applied first.
  float voxel_size = 0.005f;
  /// Radius of pcl::NormalEstimation (cylinder and plane fits).
  float normal_radius = 0.015f;
  /// RANSAC inlier distance of every fit.
  double distance_threshold = 0.005;
  /// RANSAC iterations of every fit (bounds the cost per object; RANSAC
  /// stops earlier once the inlier ratio makes a better model unlikely).
  int max_iterations = 200;
  /// Radius limits of the sphere and cylinder fits.
  double min_radius = 0.01;
  double max_radius = 0.5;
  /// Weight w of the normal angle in the cylinder fit's distance
  /// w * angle + (1 - w) * point distance
  /// (pcl::SACSegmentationFromNormals::setNormalDistanceWeight). With the
  /// 5 mm inlier distance, w = 0.1 would accept only normals within 2.9
  /// degrees of the model: estimated normals (r = 1.5 cm, 1 mm noise) miss
  /// that on a third of a clean cylinder side. 0.02 allows 14 degrees.
  double normal_distance_weight = 0.02;
  /// The same weight for the plane fits; > 0 fits SACMODEL_NORMAL_PLANE
  /// (points and normals), 0 SACMODEL_PLANE (points only). Points only, two
  /// planes within 5 mm cover 70-90 % of a can's side, as much as of a box
  /// with three visible faces; with normals about 35 %.
  double plane_normal_distance_weight = 0.02;
  /// Objects with fewer points after the voxel grid get no features.
  int min_points = 20;
};

/// Inlier fractions of the primitive fits of one object (over the points
/// after the voxel grid).
struct SacPrimitiveFeatures
{
  /// Sphere fit (f_s).
  double sphere = 0.0;
  /// Cylinder fit from normals (f_c).
  double cylinder = 0.0;
  /// First plane alone.
  double plane1 = 0.0;
  /// First two planes together (f_p2): the second plane is fitted to what
  /// the first leaves.
  double plane2 = 0.0;
  /// Points after the voxel grid.
  std::size_t points = 0;
};

/// Fits a sphere (points only), a cylinder and two planes in turn (points
/// and normals, see SacPrimitiveParameters) with RANSAC
/// (pcl::SACSegmentation / pcl::SACSegmentationFromNormals) to \a cloud
/// after a voxel grid, and returns the inlier fractions.
/// Deterministic and thread-safe: PCL 1.13 seeds the generator of every new
/// sample consensus model with a constant (random = false, the default) and
/// segment() builds a new model each call; RANSAC runs single-threaded.
/// Non-finite points are skipped. Returns false with a message when fewer
/// than \a parameters.min_points points remain after the voxel grid.
PCL_SHAPE_MOTIF_EXPORT bool
computeSacPrimitiveFeatures (const pcl::PointCloud<pcl::PointXYZ>& cloud, SacPrimitiveFeatures& features,
                             const SacPrimitiveParameters& parameters = SacPrimitiveParameters (),
                             std::string* error = nullptr);

/// sac_primitives: what a PCL user writes in an afternoon without training
/// a descriptor. Per object the inlier fractions of computeSacPrimitiveFeatures;
/// the rule: ball if f_s >= t_ball, else box if f_p2 >= t_box, else can.
/// Only the categories named "ball", "box" and "can" can be answered; a rule
/// whose category is not among the dataset's categories is skipped (the last
/// remaining one then takes every object that reaches it). train() picks
/// t_ball and t_box on a 0.10..0.99 grid (step 0.01) maximizing the accuracy
/// on the training objects of these categories; ties go to the pair closest
/// to the defaults (0.95, 0.85). Objects of other categories are always
/// wrong. The defaults decide only without training objects; t_box = 0.85
/// is above f_p2 of a box with three visible faces (about 0.6-0.7).
///
/// Scores: the answer gets 1; every other answerable category gets its fit
/// fraction minus 1 (ball f_s, box f_p2, can f_c), so rank 2 is the next best
/// fitting primitive; the other categories -infinity. score() returns false
/// for an object without features (too few points).
class PCL_SHAPE_MOTIF_EXPORT SacPrimitives : public Method
{
public:
  using Ptr = std::shared_ptr<SacPrimitives>;

  /// \a clouds is shared, not copied; it must outlive the method.
  /// \a categories are the names of the training categories (label i is
  /// categories[i]).
  SacPrimitives (std::shared_ptr<const CloudPool> clouds, std::vector<std::string> categories,
                 const SacPrimitiveParameters& parameters = SacPrimitiveParameters ());

  std::string
  getName () const override
  {
    return "sac_primitives";
  }

  /// Whether at least one of "ball", "box", "can" is among the categories.
  bool
  canAnswerAny () const;

  /// Threads for prepare() (results do not depend on it). 0 = OpenMP default.
  void
  setNumberOfThreads (int threads)
  {
    threads_ = threads;
  }

  /// Thresholds of the rule; train() overwrites them.
  void
  setThresholds (double t_ball, double t_box)
  {
    t_ball_ = t_ball;
    t_box_ = t_box;
  }
  double
  getBallThreshold () const
  {
    return t_ball_;
  }
  double
  getBoxThreshold () const
  {
    return t_box_;
  }

  /// Computes the features of every given object (any may fail: it then has
  /// none). Fails only without a cloud pool or for a missing cloud.
  bool
  prepare (const std::vector<std::size_t>& objects, std::string* error) override;
  bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels, std::size_t num_categories,
         std::string* error) override;
  bool
  score (std::size_t object, Eigen::VectorXd& scores) override;

  /// The features of \a object after prepare; null if it has none.
  const SacPrimitiveFeatures*
  getFeatures (std::size_t object) const;

  /// The category index the rule gives for \a features with the current
  /// thresholds, -1 when no category can be answered.
  int
  classify (const SacPrimitiveFeatures& features) const;

  static constexpr double kDefaultBallThreshold = 0.95;
  static constexpr double kDefaultBoxThreshold = 0.85;

private:
  std::shared_ptr<const CloudPool> clouds_;
  std::vector<std::string> categories_;
  SacPrimitiveParameters parameters_;
  /// Category index of ball, box, can; -1 when absent.
  int ball_ = -1;
  int box_ = -1;
  int can_ = -1;
  double t_ball_ = kDefaultBallThreshold;
  double t_box_ = kDefaultBoxThreshold;
  std::size_t num_categories_ = 0;
  int threads_ = 0;
  std::vector<SacPrimitiveFeatures> features_;
  std::vector<char> has_features_;
};

/// fpfh_nn (paper: for each description of the query, the nearest training
/// description of each category by L2; the mean of these nearest distances
/// per category; smallest wins): score of c = -mean nearest distance.
/// Exact brute force with a matrix product (fast, deterministic).
class PCL_SHAPE_MOTIF_EXPORT FpfhNN : public Method
{
public:
  using Ptr = std::shared_ptr<FpfhNN>;
  explicit FpfhNN (std::shared_ptr<const DescriptionPool> descriptions);
  ~FpfhNN () override;

  std::string
  getName () const override
  {
    return "fpfh_nn";
  }
  bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels, std::size_t num_categories,
         std::string* error) override;
  /// False for an object without descriptions.
  bool
  score (std::size_t object, Eigen::VectorXd& scores) override;

private:
  std::shared_ptr<const DescriptionPool> descriptions_;
  /// Per category: training descriptions as columns, and their squared norms.
  std::vector<Eigen::MatrixXd> train_;
  std::vector<Eigen::VectorXd> train_sq_norms_;
};

/// Vocabulary tree (Nister & Stewenius, CVPR 2006): hierarchical k-means
/// over the training segment descriptions; every node is a visual word with
/// idf weight w_i = ln(N / N_i) (N training objects, N_i of them with a
/// description passing node i); an object is the L1-normalized vector of
/// n_i * w_i over all nodes; the distance of two objects is the L1 norm of
/// the difference.
class PCL_SHAPE_MOTIF_EXPORT VocabularyTree
{
public:
  struct Parameters
  {
    int branching = 8;
    int depth = 6;
    /// Lloyd iterations per node.
    int max_iterations = 25;
    /// Nodes with fewer descriptions than this are leaves.
    int min_node_size = 8;
    std::uint64_t seed = 42;
  };

  VocabularyTree ();
  ~VocabularyTree ();
  VocabularyTree (VocabularyTree&&) noexcept;
  VocabularyTree&
  operator= (VocabularyTree&&) noexcept;

  /// Builds the tree from the description sets of the database (training)
  /// objects, weights it and stores their BoW vectors. Deterministic for a
  /// given seed (k-means++ seeding with an own generator). Returns false for
  /// no descriptions at all or bad parameters.
  bool
  build (const std::vector<const DescriptionSet*>& database, const Parameters& parameters,
         std::string* error = nullptr);

  /// L1 distance (in [0, 2]) of \a query to every database object, in the
  /// order given to build. False (and empty) for an empty query.
  bool
  queryDistances (const DescriptionSet& query, std::vector<double>& distances) const;

  std::size_t
  getNumNodes () const;
  std::size_t
  getNumLeaves () const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// vocabulary_tree as a Method: a VocabularyTree over the training objects;
/// score of c = -(L1 distance to the nearest training object of c).
class PCL_SHAPE_MOTIF_EXPORT VocabularyTreeMethod : public Method
{
public:
  using Ptr = std::shared_ptr<VocabularyTreeMethod>;
  explicit VocabularyTreeMethod (std::shared_ptr<const DescriptionPool> descriptions,
                                 const VocabularyTree::Parameters& parameters = VocabularyTree::Parameters ());

  std::string
  getName () const override
  {
    return "vocabulary_tree";
  }
  bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels, std::size_t num_categories,
         std::string* error) override;
  bool
  score (std::size_t object, Eigen::VectorXd& scores) override;

  const VocabularyTree&
  getTree () const
  {
    return tree_;
  }

private:
  std::shared_ptr<const DescriptionPool> descriptions_;
  VocabularyTree::Parameters parameters_;
  VocabularyTree tree_;
  std::vector<std::size_t> train_labels_;
  std::vector<char> train_empty_;
  std::size_t num_categories_ = 0;
};

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
