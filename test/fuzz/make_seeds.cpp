// Writes the seed corpus of the fuzz targets (test/fuzz/corpus/): a tiny
// model (2 dictionary levels, one hierarchy of 2 motif levels, 2 objects) as
// a whole file and as a bare payload, and a few cloud inputs. The corpus also
// keeps the same model in older formats, never regenerated: format 1
// (tiny_*_format1.*, before the familiarity record), format 2
// (tiny_*_format2.*, before whole-object motifs), format 3 (tiny_*_format3.*,
// before normal scatter descriptions), format 4 (tiny_model_format4.smh,
// condensed, before normal scatter descriptions), format 5
// (tiny_model_format5.smh, before per-category sizes), format 6
// (tiny_model_format6.smh, before the point budget), format 7
// (tiny_model_format7.smh, before pooled prototypes), format 8
// (tiny_model_format8.smh, before shape distributions), format 9
// (tiny_model_format9.smh, before the floor under the ensemble's scores) and
// format 10 (tiny_model_format10.smh, before the crease guard of several flat
// points), format 11 (tiny_model_format11.smh, before the face guard),
// format 12 (tiny_model_format12.smh, before noise-relative flatness),
// format 13 (tiny_model_format13.smh, before the shape distribution bound) and
// format 14 (tiny_model_format14.smh, before the single-segment weight).
// tiny_model_condensed.smh is
// the model with condensed prototypes.
//   make_seeds <corpus dir>
#include "common/atomic_file.h"
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include "common/model_container.h"
#include "common/test_shapes.h"

#include <pcl/console/print.h>

#include <cstdint>
#include <iostream>
#include <random>

namespace
{
void
put (std::string& s, std::int16_t v)
{
  s.push_back (static_cast<char> (v & 0xff));
  s.push_back (static_cast<char> ((v >> 8) & 0xff));
}

bool
write (const std::string& path, const std::string& bytes)
{
  std::string err;
  if (!pcl::shape_motif::writeFileAtomic (path, bytes, &err))
  {
    std::cerr << err << "\n";
    return false;
  }
  return true;
}
} // namespace

int
main (int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: make_seeds <corpus dir with model/ and cloud/>\n";
    return 2;
  }
  pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
  const std::string dir = argv[1];
  using namespace pcl::shape_motif;
  ShapeMotifHierarchy<pcl::PointXYZ> m;
  ShapeMotifParameters p;
  p.dictionary_levels = 2;
  p.description_levels = {1};
  p.max_motif_level = 2;
  p.max_occurrences_per_level = 8;
  if (!m.setParameters (p))
    return 1;
  std::vector<test::Cloud::ConstPtr> clouds;
  std::vector<int> labels;
  test::makeBoxesAndBalls (1, 3, clouds, labels);
  if (!m.train (clouds, labels, {"box", "ball"}))
    return 1;
  const std::string bytes = m.toBytes ();
  std::string payload;
  if (!internal::unwrapModel (bytes, payload, nullptr))
    return 1;
  bool ok = write (dir + "/model/tiny_model.smh", bytes) && write (dir + "/model/tiny_payload.bin", payload);

  // The same model with condensed prototypes (weights, radii, spreads).
  ShapeMotifHierarchy<pcl::PointXYZ> condensed;
  p.condense_radius = 0.1;
  p.max_prototypes = 2;
  std::vector<test::Cloud::ConstPtr> more_clouds;
  std::vector<int> more_labels;
  test::makeBoxesAndBalls (4, 3, more_clouds, more_labels); // enough for sets of more than 2 prototypes
  if (!condensed.setParameters (p) || !condensed.train (more_clouds, more_labels, {"box", "ball"}) ||
      !(condensed.getEnsemble ().getKernelErrorBound () > 0.0))
    return 1;
  ok = ok && write (dir + "/model/tiny_model_condensed.smh", condensed.toBytes ());

  // Clouds: flags byte (1 NaN points, 2 given labels, 4 normals, 8 coarse)
  // then int16 x, y, z per point.
  std::mt19937 rng (1);
  auto cloud = [&] (std::uint8_t flags, int n, int shape) {
    std::string s (1, static_cast<char> (flags));
    std::uniform_int_distribution<int> u (-60, 60);
    for (int i = 0; i < n; ++i)
    {
      const int a = u (rng), b = u (rng);
      const bool coarse = flags & 8;
      const int k = coarse ? 1 : 200; // coarse: low byte is the coordinate
      std::int16_t x = static_cast<std::int16_t> (a * k), y = static_cast<std::int16_t> (b * k), z = 0;
      if (shape == 1 && i % 2) // a fold: half of the points on a second plane
      {
        z = x;
        x = static_cast<std::int16_t> (-60 * k);
      }
      put (s, x);
      put (s, y);
      put (s, z);
    }
    return s;
  };
  ok = ok && write (dir + "/cloud/plane_fine.bin", cloud (0, 48, 0)) &&
       write (dir + "/cloud/fold_coarse.bin", cloud (8, 64, 1)) &&
       write (dir + "/cloud/fold_labels_normals.bin", cloud (2 | 4 | 8, 64, 1)) &&
       write (dir + "/cloud/plane_nan.bin", cloud (1 | 8, 40, 0));
  std::cout << "model " << bytes.size () << " bytes, payload " << payload.size () << " bytes\n";
  return ok ? 0 : 1;
}
