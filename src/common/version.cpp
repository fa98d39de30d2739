#include <pcl_shape_motif/common.h>

namespace pcl
{
namespace shape_motif
{
std::string
getVersionString ()
{
  return PCL_SHAPE_MOTIF_VERSION_STRING;
}
} // namespace shape_motif
} // namespace pcl
