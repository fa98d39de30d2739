// libFuzzer target: the model loader.
//  - input starting with the magic "PCLSMOTF": a whole model file image for
//    ShapeMotifModel::fromBytes (envelope checks: magic, version, size, CRC);
//  - anything else: a payload wrapped into a valid envelope (correct CRC), so
//    that the parsers behind it (parameters, dictionary, motif hierarchies)
//    see the mutations instead of the checksum rejecting them.
// An accepted model must classify a fixed described object without crashing
// and with a consistent result.
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include "common/model_container.h"

#include <pcl/console/print.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace
{
using Classifier = pcl::shape_motif::ShapeMotifHierarchy<pcl::PointXYZ>;

// A small open box (three faces), described once without a dictionary.
const pcl::shape_motif::ObjectDescription&
query ()
{
  static const pcl::shape_motif::ObjectDescription d = [] {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    for (float a = -0.05f; a <= 0.05f; a += 0.004f)
      for (float b = -0.05f; b <= 0.05f; b += 0.004f)
      {
        cloud->push_back (pcl::PointXYZ (a, b, 0.85f));
        cloud->push_back (pcl::PointXYZ (-0.05f, a, 0.85f + 0.05f + b));
        cloud->push_back (pcl::PointXYZ (a, -0.05f, 0.85f + 0.05f + b));
      }
    pcl::shape_motif::ObjectDescription out;
    Classifier m;
    if (!m.describe (cloud, out))
      std::abort ();
    return out;
  }();
  return d;
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  const std::string input (reinterpret_cast<const char*> (data), size);
  const bool whole = size >= 8 && std::memcmp (data, pcl::shape_motif::internal::kModelMagic, 8) == 0;
  Classifier m;
  std::string error;
  if (!m.fromBytes (whole ? input : pcl::shape_motif::internal::wrapModel (input), &error))
  {
    if (error.empty () || m.isTrained ())
      std::abort (); // a rejection must say why and leave the model untrained
    return 0;
  }
  pcl::shape_motif::ObjectDescription q = query ();
  pcl::shape_motif::ShapeMotifResult r;
  const int categories = static_cast<int> (m.getCategoryNames ().size ());
  if (m.ShapeMotifModel::classify (q, r))
  {
    if (r.label < -1 || r.label >= categories || r.responses.size () != static_cast<std::size_t> (categories))
      std::abort ();
  }
  else if (r.label != -1)
    std::abort ();
  // A model that loads must write back to bytes that load again.
  Classifier again;
  if (!again.fromBytes (m.toBytes ()))
    std::abort ();
  return 0;
}
