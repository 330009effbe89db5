#pragma once
// SRDF reading: disabled self-collision pairs and named postures (group_state).

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "hqp/geometry/collision_model.hpp"
#include "hqp/geometry/model.hpp"

namespace hqp::geometry {

struct GroupState {
  std::string name, group;
  std::vector<std::pair<std::string, std::vector<double>>> joints;  ///< joint name -> value(s)
};

struct Srdf {
  std::string file;                                                  ///< as given to loadSrdf
  std::vector<std::pair<std::string, std::string>> disabled_pairs;  ///< link names
  std::vector<GroupState> group_states;
};

/// Parses an SRDF file. Throws std::runtime_error naming the file if missing or malformed.
Srdf loadSrdf(const std::string& srdf_path);

/// Removes the self pairs whose links are disabled in the SRDF (either order). Returns the
/// number of pairs removed. Throws std::runtime_error when a disabled pair names a link the
/// model does not have (an SRDF of another robot: none of its pairs would be removed, and the
/// adjacent links, in contact by design, would become collision rows).
int removeDisabledPairs(const Model& model, CollisionModel& collision, const Srdf& srdf);

/// Configuration of a named group_state: neutral configuration with the state's values set.
/// `root_joint` (7 values, xyz + quaternion x y z w) sets the free-flyer and is ignored when the
/// model has none. Throws std::out_of_range for an unknown state or joint name.
Eigen::VectorXd groupStateConfiguration(const Model& model, const Srdf& srdf, const std::string& name);

}  // namespace hqp::geometry
