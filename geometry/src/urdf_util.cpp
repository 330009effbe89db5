#include "urdf_util.hpp"

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hqp::geometry {

urdf::ModelInterfaceSharedPtr parseUrdfOrThrow(const std::string& urdf_path) {
  std::ifstream in(urdf_path);
  if (!in) throw std::runtime_error("cannot open URDF file '" + urdf_path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(ss.str());
  if (!urdf || !urdf->getRoot())
    throw std::runtime_error("malformed URDF file '" + urdf_path + "' (urdfdom could not parse it)");
  return urdf;
}

}  // namespace hqp::geometry
