// classify_object MODEL.smh OBJECT.pcd: the label, confidence and responses
// of one object candidate (x y z in metres, support plane removed).
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include <pcl/io/pcd_io.h>

#include <iostream>
#include <string>

int
main (int argc, char** argv)
{
  if (argc != 3)
  {
    std::cerr << "usage: " << argv[0] << " MODEL.smh OBJECT.pcd\n";
    return 2;
  }
  pcl::shape_motif::ShapeMotifHierarchy<pcl::PointXYZ> smh;
  std::string error;
  if (!smh.load (argv[1], &error))
  {
    std::cerr << error << "\n";
    return 2;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  if (pcl::io::loadPCDFile (argv[2], *cloud) < 0)
  {
    std::cerr << "cannot read " << argv[2] << "\n";
    return 2;
  }
  smh.setInputCloud (cloud); // the sensor pose comes from the file's VIEWPOINT
  pcl::shape_motif::ShapeMotifResult result;
  if (!smh.classify (result, &error)) // e.g. an empty cloud, or one in millimetres
  {
    std::cerr << argv[2] << ": " << error << "\n";
    return 2;
  }
  std::cout << "label " << result.name << ", confidence " << result.confidence << "\n";
  const auto& categories = smh.getCategoryNames ();
  for (std::size_t y = 0; y < categories.size (); ++y)
    std::cout << "  " << categories[y] << " " << result.responses[y] << "\n";
  return 0;
}
