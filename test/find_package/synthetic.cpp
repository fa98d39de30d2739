// Consumer of the synthetic component: one rendered scan of a box.
#include <pcl_shape_motif/synthetic_scan.h>

#include <cstdio>

int
main ()
{
  pcl::shape_motif::SyntheticScanGenerator generator;
  pcl::shape_motif::SyntheticScan scan;
  if (!generator.generate ({pcl::shape_motif::ShapeCategory::BOX, 0, 0}, scan) || scan.cloud->size () < 50)
  {
    std::fprintf (stderr, "no scan rendered\n");
    return 1;
  }
  std::printf ("box scan: %zu points\n", scan.cloud->size ());
  return 0;
}
