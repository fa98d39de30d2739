// Consumer of the installed package: two perpendicular noisy-free planes cut
// into 8 patches refine back into 2 segments.
#include <pcl_shape_motif/segment_graph_builder.h>
#include <pcl_shape_motif/segment_refinement.h>
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include <pcl/common/io.h>

#include <cstdio>

int
main ()
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals (new pcl::PointCloud<pcl::Normal>);
  std::vector<pcl::Indices> patches (8);
  for (int face = 0; face < 2; ++face)
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
      {
        const float a = 0.005f * static_cast<float> (i + 1), b = 0.005f * static_cast<float> (j);
        // face 0: z = 1 - ... plane facing the camera; face 1: the plane x = 0 beside it.
        cloud->push_back (face == 0 ? pcl::PointXYZ (a, b, 1.f) : pcl::PointXYZ (0.f, b, 1.f - a));
        pcl::Normal n;
        n.normal_x = face == 0 ? 0.f : -1.f;
        n.normal_y = 0.f;
        n.normal_z = face == 0 ? -1.f : 0.f;
        n.curvature = 0.f;
        normals->push_back (n);
        patches[face * 4 + (i / 10) * 2 + j / 10].push_back (static_cast<pcl::index_t> (cloud->size () - 1));
      }
  pcl::shape_motif::SegmentGraph graph;
  if (!pcl::shape_motif::buildSegmentGraph (*cloud, patches, 0.01f, graph))
    return 1;
  pcl::shape_motif::SegmentRefinement<pcl::PointXYZ> refinement;
  refinement.setInputCloud (cloud);
  refinement.setInputNormals (normals);
  pcl::shape_motif::SegmentGraph refined;
  if (!refinement.refine (graph, refined))
    return 1;
  std::printf ("consumer: %zu patches -> %zu segments\n", graph.size (), refined.size ());
  if (refined.size () != 2)
    return 1;
  // The point types of PCL users beyond PointXYZ link without PCL_NO_PRECOMPILE
  // (explicitly instantiated): an untrained classifier refuses, it does not crash.
  pcl::shape_motif::SegmentRefinement<pcl::PointXYZI> refinement_i;
  pcl::shape_motif::ShapeMotifHierarchy<pcl::PointXYZI> smh_i;
  pcl::shape_motif::ShapeMotifHierarchy<pcl::PointXYZRGBNormal> smh_rgbn;
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud_i (new pcl::PointCloud<pcl::PointXYZI>);
  pcl::copyPointCloud (*cloud, *cloud_i);
  smh_i.setInputCloud (cloud_i);
  pcl::shape_motif::ShapeMotifResult result;
  if (smh_i.classify (result) || smh_rgbn.isTrained () || refinement_i.getClassName ().empty ())
    return 1;
  std::printf ("consumer: PointXYZI and PointXYZRGBNormal instantiations link\n");
  return 0;
}
