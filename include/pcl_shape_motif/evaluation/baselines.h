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
using DescriptionPool = std::vector<DescriptionSet>; ///< One DescriptionSet per object (object id = index).

/// VFH signature (308 bins) of a whole object: normals from the
/// \a normal_k nearest neighbours (scale-free, objects come in any unit),
/// viewpoint at the origin (the sensor). Non-finite points are skipped.
/// Returns false with a message for fewer than 3 finite points.
/// \param[in] cloud the object's points (camera frame, any unit)
/// \param[out] signature the 308 VFH bins; empty on failure
/// \param[in] normal_k neighbours per normal, >= 3
/// \param[out] error a message on failure (may be null)
/// \return false also for normal_k < 3, fewer than 3 points with a finite
/// normal or non-finite bins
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
/// \param[in] cloud the object's points (non-finite ones are skipped)
/// \param[out] signature the 640 ESF bins; empty on failure
/// \param[in] seed seed of the sampling generator
/// \param[out] error a message on failure (may be null)
/// \return false for fewer than 3 finite points, a degenerate cloud (no
/// non-degenerate point triples) or non-finite bins
PCL_SHAPE_MOTIF_EXPORT bool
computeEsfSignature (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::VectorXf& signature, std::uint32_t seed = 42,
                     std::string* error = nullptr);

/// Distances between histograms.
enum class HistogramDistance
{
  L1, ///< sum |a-b|
  L2, ///< Euclidean distance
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
  using Ptr = std::shared_ptr<GlobalDescriptorNN>; ///< Shared pointer to the method.
  /// The global descriptor of the objects.
  enum class Descriptor
  {
    VFH, ///< computeVfhSignature (vfh_nn)
    ESF  ///< computeEsfSignature (esf_nn)
  };

  /// \a clouds is shared, not copied; it must outlive the method.
  /// \param[in] descriptor VFH or ESF
  /// \param[in] clouds the object pool (object id = index)
  GlobalDescriptorNN (Descriptor descriptor, std::shared_ptr<const CloudPool> clouds);
  ~GlobalDescriptorNN () override;

  /// "vfh_nn" or "esf_nn".
  /// \return the method's name
  std::string
  getName () const override;

  /// Number of nearest training objects per category averaged in a score.
  /// \param[in] k neighbours; values below 1 are taken as 1 (default 1)
  void
  setK (int k)
  {
    k_ = k < 1 ? 1 : k;
  }
  /// Number of nearest training objects per category.
  /// \return k (>= 1)
  int
  getK () const
  {
    return k_;
  }
  /// Default: CHI_SQUARE for VFH, L1 for ESF.
  /// \param[in] d the histogram distance of the k-NN search
  void
  setDistance (HistogramDistance d)
  {
    distance_ = d;
  }
  /// The histogram distance of the k-NN search.
  /// \return the distance in use
  HistogramDistance
  getDistance () const
  {
    return distance_;
  }
  /// Seed of the ESF sampling (computeEsfSignature); VFH does not use it.
  /// \param[in] seed the seed (default 42); takes effect in prepare()
  void
  setSeed (std::uint32_t seed)
  {
    seed_ = seed;
  }
  /// Threads for prepare() (results do not depend on it). 0 = OpenMP default.
  /// \param[in] threads number of threads, <= 0: OpenMP default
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
  /// \param[in] object object id
  /// \return the descriptor; empty also for an object not prepared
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
  double max_radius = 0.5; ///< Upper radius limit of the sphere and cylinder fits.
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
/// \param[in] cloud the object's points (metres)
/// \param[out] features the inlier fractions (reset first)
/// \param[in] parameters voxel, normal and RANSAC settings
/// \param[out] error a message on failure (may be null)
/// \return false for fewer than max (min_points, 4) finite points, or as many
/// after the voxel grid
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
  using Ptr = std::shared_ptr<SacPrimitives>; ///< Shared pointer to the method.

  /// \a clouds is shared, not copied; it must outlive the method.
  /// \a categories are the names of the training categories (label i is
  /// categories[i]).
  /// \param[in] clouds the object pool (object id = index)
  /// \param[in] categories names of the training categories
  /// \param[in] parameters settings of computeSacPrimitiveFeatures
  SacPrimitives (std::shared_ptr<const CloudPool> clouds, std::vector<std::string> categories,
                 const SacPrimitiveParameters& parameters = SacPrimitiveParameters ());

  std::string
  getName () const override
  {
    return "sac_primitives";
  }

  /// Whether at least one of "ball", "box", "can" is among the categories.
  /// \return true when the rule can answer some category
  bool
  canAnswerAny () const;

  /// Threads for prepare() (results do not depend on it). 0 = OpenMP default.
  /// \param[in] threads number of threads, <= 0: OpenMP default
  void
  setNumberOfThreads (int threads)
  {
    threads_ = threads;
  }

  /// Thresholds of the rule; train() overwrites them.
  /// \param[in] t_ball minimum sphere inlier fraction f_s of a ball
  /// \param[in] t_box minimum two-plane inlier fraction f_p2 of a box
  void
  setThresholds (double t_ball, double t_box)
  {
    t_ball_ = t_ball;
    t_box_ = t_box;
  }
  /// Threshold t_ball of the rule.
  /// \return the minimum sphere inlier fraction of a ball
  double
  getBallThreshold () const
  {
    return t_ball_;
  }
  /// Threshold t_box of the rule.
  /// \return the minimum two-plane inlier fraction of a box
  double
  getBoxThreshold () const
  {
    return t_box_;
  }

  /// Computes the features of every given object (any may fail: it then has
  /// none). Fails only without a cloud pool or for a missing cloud.
  /// \param[in] objects ids of the objects to compute features for
  /// \param[out] error "sac_primitives: <problem>" on failure (may be null)
  /// \return false without a cloud pool or for an object without a cloud
  bool
  prepare (const std::vector<std::size_t>& objects, std::string* error) override;
  bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels, std::size_t num_categories,
         std::string* error) override;
  bool
  score (std::size_t object, Eigen::VectorXd& scores) override;

  /// The features of \a object after prepare; null if it has none.
  /// \param[in] object object id
  /// \return pointer to its features (owned by the method), or null
  const SacPrimitiveFeatures*
  getFeatures (std::size_t object) const;

  /// The category index the rule gives for \a features with the current
  /// thresholds, -1 when no category can be answered.
  /// \param[in] features inlier fractions of one object
  /// \return the category index of ball, box or can, or -1
  int
  classify (const SacPrimitiveFeatures& features) const;

  static constexpr double kDefaultBallThreshold = 0.95; ///< Default t_ball.
  static constexpr double kDefaultBoxThreshold = 0.85;  ///< Default t_box.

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
  using Ptr = std::shared_ptr<FpfhNN>; ///< Shared pointer to the method.
  /// \a descriptions is shared, not copied.
  /// \param[in] descriptions the object pool (object id = index)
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
  /// \param[in] object object id
  /// \param[out] scores per category: minus the mean nearest L2 distance
  /// (-infinity for a category without training descriptions)
  /// \return false for an object without descriptions or out of the pool,
  /// or before training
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
  /// Settings of build().
  struct Parameters
  {
    int branching = 8; ///< k of the k-means per inner node, >= 2.
    int depth = 6;     ///< Maximum number of levels below the root, >= 1.
    /// Lloyd iterations per node.
    int max_iterations = 25;
    /// Nodes with fewer descriptions than this are leaves.
    int min_node_size = 8;
    std::uint64_t seed = 42; ///< Seed of the k-means++ seeding.
  };

  VocabularyTree ();
  ~VocabularyTree ();
  /// Moves the tree; the source may then only be destroyed, assigned to or built again.
  VocabularyTree (VocabularyTree&&) noexcept;
  /// Moves the tree; the source may then only be destroyed, assigned to or built again.
  /// \return *this
  VocabularyTree&
  operator= (VocabularyTree&&) noexcept;

  /// Builds the tree from the description sets of the database (training)
  /// objects, weights it and stores their BoW vectors. Deterministic for a
  /// given seed (k-means++ seeding with an own generator). Returns false for
  /// no descriptions at all or bad parameters.
  /// \param[in] database description set of each database object (null entries
  /// are allowed and match nothing); non-finite descriptions are ignored
  /// \param[in] parameters branching, depth and k-means settings
  /// \param[out] error a message on failure (may be null)
  /// \return false for no finite description, branching < 2, depth < 1 or
  /// max_iterations < 1 (the tree is then empty)
  bool
  build (const std::vector<const DescriptionSet*>& database, const Parameters& parameters,
         std::string* error = nullptr);

  /// L1 distance (in [0, 2]) of \a query to every database object, in the
  /// order given to build. False (and empty) for an empty query.
  /// \param[in] query the description set of the query object
  /// \param[out] distances one distance per database object
  /// \return false for an empty query or a tree not built
  bool
  queryDistances (const DescriptionSet& query, std::vector<double>& distances) const;

  /// Number of nodes, including the root.
  /// \return the node count (0 before build)
  std::size_t
  getNumNodes () const;
  /// Number of leaves.
  /// \return the leaf count (0 before build)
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
  using Ptr = std::shared_ptr<VocabularyTreeMethod>; ///< Shared pointer to the method.
  /// \a descriptions is shared, not copied.
  /// \param[in] descriptions the object pool (object id = index)
  /// \param[in] parameters settings of the tree built by train()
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

  /// The tree of the last train().
  /// \return the vocabulary tree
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
