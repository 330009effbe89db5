#include "hqp_dds/registry.hpp"

#include "hqp_dds/json.hpp"
#include "hqp_dds/samples.hpp"
#include "hqp_dds/topics.hpp"
#include "hqp_dds/types.hpp"

namespace hqp::dds {
namespace {

template <class Msg>
KnownType make(std::string short_name, std::string_view topic, bool latched, bool keyed,
               Msg (*example)(uint64_t)) {
  KnownType k;
  using Support = typename TypeSupportOf<Msg>::type;
  k.wire_name = Support().getName();
  k.short_name = std::move(short_name);
  k.default_topic = std::string(topic);
  k.latched = latched;
  k.keyed = keyed;
  k.make_type = [] { return new Support(); };
  k.to_json = [](const void* p) { return dds::to_json(*static_cast<const Msg*>(p)); };
  k.fill_example = [example](void* p, uint64_t seq) { *static_cast<Msg*>(p) = example(seq); };
  k.equal = [](const void* a, const void* b) {
    return *static_cast<const Msg*>(a) == *static_cast<const Msg*>(b);
  };
  return k;
}

msg::ConstraintBlock block_example(uint64_t seq) { return samples::constraint_block(seq); }
msg::TaskTarget target_example(uint64_t seq) { return samples::task_target(seq); }

std::vector<KnownType> build() {
  std::vector<KnownType> v;
  v.push_back(make<msg::RobotState>("RobotState", topics::robot_state, false, false,
                                    &samples::robot_state));
  v.push_back(make<msg::JointState>("JointState", topics::joint_states, false, false,
                                    &samples::joint_state));
  v.push_back(make<msg::ConstraintBlock>("ConstraintBlock", topics::constraint_blocks, false, true,
                                         &block_example));
  v.push_back(make<msg::JointVelocityCommand>("JointVelocityCommand",
                                              topics::joint_velocity_command, false, false,
                                              &samples::joint_velocity_command));
  v.push_back(make<msg::SolverDiagnostics>("SolverDiagnostics", topics::solver_diagnostics, false,
                                           false, &samples::solver_diagnostics));
  v.push_back(make<msg::TaskTarget>("TaskTarget", topics::task_targets, true, true, &target_example));
  return v;
}

}  // namespace

const std::vector<KnownType>& known_types() {
  static const std::vector<KnownType> types = build();
  return types;
}

const KnownType* find_known_type(std::string_view name) {
  for (const KnownType& k : known_types()) {
    if (k.wire_name == name || k.short_name == name || k.default_topic == name) return &k;
  }
  return nullptr;
}

}  // namespace hqp::dds
