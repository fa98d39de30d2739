// Consumer of the installed headers with PCL_NO_PRECOMPILE: the templates
// instantiated for a point type the package does not precompile
// (pcl::PointXYZI), as a user does for a point type of their own. Two
// perpendicular planes: over-segmented, refined back into 2 segments and
// described, with and without shared neighbourhoods (same histograms).
#define PCL_NO_PRECOMPILE
#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/point_neighbourhoods.h>
#include <pcl_shape_motif/segment_description.h>
#include <pcl_shape_motif/segment_refinement.h>

#include <pcl/common/io.h>

#include <cstdio>

int
main ()
{
  using Point = pcl::PointXYZI;
  pcl::PointCloud<Point>::Ptr cloud (new pcl::PointCloud<Point>);
  pcl::PointCloud<pcl::Normal>::Ptr normals (new pcl::PointCloud<pcl::Normal>);
  for (int face = 0; face < 2; ++face)
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
      {
        const float a = 0.005f * static_cast<float> (i + 1), b = 0.005f * static_cast<float> (j);
        Point p;
        p.x = face == 0 ? a : 0.f;
        p.y = b;
        p.z = face == 0 ? 1.f : 1.f - a;
        p.intensity = 1.f;
        cloud->push_back (p);
        pcl::Normal n;
        n.normal_x = face == 0 ? 0.f : -1.f;
        n.normal_y = 0.f;
        n.normal_z = face == 0 ? -1.f : 0.f;
        n.curvature = 0.f;
        normals->push_back (n);
      }

  pcl::shape_motif::SeededGrowingOverSegmentation<Point> over;
  over.setInputCloud (cloud);
  over.setInputNormals (normals);
  pcl::shape_motif::SegmentGraph::Ptr patches (new pcl::shape_motif::SegmentGraph);
  if (!over.segment (*patches) || patches->size () < 2)
    return 1;

  pcl::shape_motif::SegmentRefinement<Point> refinement;
  refinement.setInputCloud (cloud);
  refinement.setInputNormals (normals);
  pcl::shape_motif::SegmentGraph::Ptr refined (new pcl::shape_motif::SegmentGraph);
  if (!refinement.refine (*patches, *refined) || refined->size () != 2)
    return 1;

  pcl::shape_motif::SegmentDescriptionEstimation<Point> description;
  description.setInputCloud (cloud);
  description.setInputNormals (normals);
  description.setSegmentGraph (refined);
  description.setLiteralUnions (true);
  pcl::shape_motif::ObjectGraph searched, shared;
  if (!description.compute (searched))
    return 1;
  const auto histograms = description.getPointHistograms ();
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz (new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud (*cloud, *xyz);
  pcl::shape_motif::PointNeighbourhoods::Ptr lists (new pcl::shape_motif::PointNeighbourhoods);
  if (!pcl::shape_motif::computePointNeighbourhoods (xyz, description.getFPFHRadius (), *lists))
    return 1;
  description.setInputNeighbourhoods (lists);
  if (!description.compute (shared) || description.getPointHistograms () != histograms)
    return 1;
  pcl::shape_motif::Description both;
  if (searched.point_counts.size () != 2 || !searched.describe_union || !searched.describe_union ({0, 1}, both))
    return 1;
  std::printf ("templates consumer: %zu patches -> %zu segments, %zu points described\n", patches->size (),
               refined->size (), histograms.size ());
  return 0;
}
