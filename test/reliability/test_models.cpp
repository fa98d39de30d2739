// Reliability of the models: corrupt, truncated, empty, future-version and wrong-magic
// model files fail with a clear error and leave the model unchanged; the
// payload parsers behind a valid envelope (CRC recomputed over a mutated
// payload) never crash and never make a huge allocation.
#include <gtest/gtest.h>

#include "common/atomic_file.h"
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include "common/model_container.h"
#include "common/temp_dir.h"
#include "common/test_shapes.h"

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

using namespace pcl::shape_motif;
using pcl::shape_motif::test::Cloud;
using Classifier = ShapeMotifHierarchy<pcl::PointXYZ>;

// Largest single operator-new request of this process: a corrupted length
// field must not turn into a huge allocation. Not under ASan, which has its
// own operator new (and reports allocation-size-too-big itself).
#if defined(__SANITIZE_ADDRESS__)
#define SHAPE_MOTIF_TRACK_NEW 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SHAPE_MOTIF_TRACK_NEW 0
#endif
#endif
#ifndef SHAPE_MOTIF_TRACK_NEW
#define SHAPE_MOTIF_TRACK_NEW 1
#endif
namespace
{
std::atomic<std::size_t> g_largest_new{0};
}
#if SHAPE_MOTIF_TRACK_NEW
void*
operator new (std::size_t n)
{
  std::size_t cur = g_largest_new.load (std::memory_order_relaxed);
  while (n > cur && !g_largest_new.compare_exchange_weak (cur, n, std::memory_order_relaxed))
  {}
  if (void* p = std::malloc (n ? n : 1))
    return p;
  throw std::bad_alloc ();
}
void
operator delete (void* p) noexcept
{
  std::free (p);
}
void
operator delete (void* p, std::size_t) noexcept
{
  std::free (p);
}
#endif

namespace
{
class ModelFiles : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite ()
  {
    model_ = new Classifier ();
    std::vector<Cloud::ConstPtr> clouds;
    std::vector<int> labels;
    test::makeBoxesAndBalls (2, 31, clouds, labels);
    ASSERT_TRUE (model_->train (clouds, labels, {"box", "ball"}));
    bytes_ = new std::string (model_->toBytes ());
    // Described once, without words: classify() assigns them with whatever
    // dictionary a (mutated) model loaded.
    query_ = new ObjectDescription ();
    ASSERT_TRUE (Classifier ().describe (clouds[0], *query_));
  }
  static void
  TearDownTestSuite ()
  {
    delete model_;
    delete bytes_;
    delete query_;
  }

  /// fromBytes must fail with a non-empty reason and leave \a m unchanged.
  static void
  expectRejected (Classifier& m, const std::string& bytes, const char* what, const char* reason = nullptr)
  {
    std::string err;
    EXPECT_FALSE (m.fromBytes (bytes, &err)) << what;
    EXPECT_FALSE (err.empty ()) << what;
    if (reason)
      EXPECT_NE (err.find (reason), std::string::npos) << what << ": " << err;
    EXPECT_TRUE (m.isTrained ());
  }

  static Classifier* model_;
  static std::string* bytes_;
  static ObjectDescription* query_;
};
Classifier* ModelFiles::model_ = nullptr;
std::string* ModelFiles::bytes_ = nullptr;
ObjectDescription* ModelFiles::query_ = nullptr;
} // namespace

TEST_F (ModelFiles, EmptyWrongMagicFutureVersionAndTruncated)
{
  Classifier m;
  ASSERT_TRUE (m.fromBytes (*bytes_));
  expectRejected (m, "", "empty");
  std::string magic = *bytes_;
  magic[0] = 'X';
  expectRejected (m, magic, "wrong magic", "not a pcl_shape_motif model");
  expectRejected (m, "PCLSMOTF", "magic only");
  std::string payload;
  ASSERT_TRUE (internal::unwrapModel (*bytes_, payload, nullptr));
  expectRejected (m, internal::wrapModel (payload, internal::kModelFormatVersion + 1), "future version", "newer");
  expectRejected (m, internal::wrapModel (payload, 0xFFFFFFFFu), "version 2^32-1", "newer");
  // Every truncation length in the header, then a stride through the rest.
  for (std::size_t n = 0; n < bytes_->size (); n += (n < 64 ? 1 : 1 + bytes_->size () / 97))
    expectRejected (m, bytes_->substr (0, n), "truncated");
  expectRejected (m, *bytes_ + "x", "trailing byte");
  EXPECT_EQ (m.toBytes (), *bytes_);
}

TEST_F (ModelFiles, BitFlipsAnywhereAreDetected)
{
  Classifier m;
  ASSERT_TRUE (m.fromBytes (*bytes_));
  std::mt19937 rng (8);
  std::uniform_int_distribution<std::size_t> pos (0, bytes_->size () - 1);
  for (int i = 0; i < 300; ++i)
  {
    std::string b = *bytes_;
    const std::size_t p = i < 24 ? static_cast<std::size_t> (i) : pos (rng); // header bytes, then anywhere
    b[p] = static_cast<char> (b[p] ^ (1 << (i % 8)));
    expectRejected (m, b, "bit flip");
  }
  EXPECT_EQ (m.toBytes (), *bytes_);
}

TEST_F (ModelFiles, CorruptFilesOnDiskFailWithTheFileName)
{
  const std::string dir = test::makeTempDir ("shape_motif_models_");
  Classifier m;
  ASSERT_TRUE (m.fromBytes (*bytes_));
  std::string err;
  ASSERT_TRUE (writeFileAtomic (dir + "/empty.smh", "", &err)) << err;
  EXPECT_FALSE (m.load (dir + "/empty.smh", &err));
  EXPECT_NE (err.find ("empty.smh"), std::string::npos) << err;
  ASSERT_TRUE (writeFileAtomic (dir + "/half.smh", bytes_->substr (0, bytes_->size () / 2), &err));
  EXPECT_FALSE (m.load (dir + "/half.smh", &err));
  EXPECT_NE (err.find ("half.smh"), std::string::npos) << err;
  EXPECT_FALSE (m.load (dir + "/missing.smh", &err));
  EXPECT_NE (err.find ("missing.smh"), std::string::npos) << err;
  EXPECT_FALSE (m.load (dir, &err)); // a folder
  EXPECT_EQ (m.toBytes (), *bytes_);
  test::removeTree (dir);
}

TEST_F (ModelFiles, MutatedPayloadsUnderAValidChecksumNeverCrash)
{
  std::string payload;
  ASSERT_TRUE (internal::unwrapModel (*bytes_, payload, nullptr));
  std::mt19937 rng (9);
  std::uniform_int_distribution<std::size_t> pos (0, payload.size () - 1);
  std::uniform_int_distribution<int> byte (0, 255), kind (0, 4);
  std::size_t accepted = 0, rejected = 0;
  g_largest_new = 0;
  for (int i = 0; i < 3000; ++i)
  {
    std::string p = payload;
    const int flips = 1 + i % 4;
    for (int k = 0; k < flips; ++k)
    {
      const std::size_t at = pos (rng);
      switch (kind (rng))
      {
      case 0:
        p[at] = static_cast<char> (p[at] ^ (1 << (k % 8)));
        break;
      case 1:
        p[at] = static_cast<char> (byte (rng));
        break;
      case 2:
        p[at] = '\xff';
        break; // a length/count field turned huge
      case 3:
        p.resize (at);
        break; // truncated payload
      default:
        p.insert (at, 1, static_cast<char> (byte (rng)));
      }
      if (p.empty ())
        break;
      pos = std::uniform_int_distribution<std::size_t> (0, p.size () - 1);
    }
    pos = std::uniform_int_distribution<std::size_t> (0, payload.size () - 1);
    Classifier m;
    std::string err;
    if (!m.fromBytes (internal::wrapModel (p), &err))
    {
      EXPECT_FALSE (err.empty ());
      EXPECT_FALSE (m.isTrained ());
      ++rejected;
      continue;
    }
    // Accepted (e.g. a changed double): it must be usable.
    ++accepted;
    ShapeMotifResult r;
    ObjectDescription q = *query_;
    if (m.ShapeMotifModel::classify (q, r))
    {
      EXPECT_EQ (r.responses.size (), m.getCategoryNames ().size ());
      EXPECT_GE (r.label, -1);
      EXPECT_LT (r.label, static_cast<int> (m.getCategoryNames ().size ()));
    }
    else
      EXPECT_EQ (r.label, -1);
  }
  std::cout << "mutated payloads: " << accepted << " accepted, " << rejected << " rejected; largest allocation "
            << g_largest_new.load () << " bytes (model " << bytes_->size () << " bytes)\n";
  EXPECT_GT (rejected, 0u);
  // No allocation may be much larger than the file itself (plus the query's
  // own work, a few MB).
  if (SHAPE_MOTIF_TRACK_NEW)
    EXPECT_LT (g_largest_new.load (), std::size_t (64) << 20);
}
