#include "solver_node.hpp"

#include <fastdds/dds/core/condition/StatusCondition.hpp>

#include "hqp_dds/log.hpp"
#include "hqp_dds/shutdown.hpp"
#include "hqp_dds/stamp.hpp"
#include "hqp_dds/topics.hpp"
#include "wire.hpp"

namespace hqp::solver_node {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

namespace {
void logLine(bool warning, const std::string& line) {
  if (warning) log::warn(line);
  else log::info(line);
}
}  // namespace

SolverNode::SolverNode(controller::StackConfig stack, const NodeOptions& options)
    : controller_(std::move(stack)),
      tracker_(controller_, logLine),
      options_(options),
      participant_(options.dds, "hqp_solver"),
      state_reader_(participant_, participant_.topic_name(dds::topics::robot_state),
                    dds::stream_reader_qos(options.timing), nullptr, fdds::StatusMask::none()),
      block_reader_(participant_, participant_.topic_name(dds::topics::constraint_blocks),
                    dds::stream_reader_qos(options.timing), nullptr, fdds::StatusMask::none()),
      target_reader_(participant_, participant_.topic_name(dds::topics::task_targets), dds::latched_reader_qos(),
                     nullptr, fdds::StatusMask::none()),
      command_writer_(participant_, participant_.topic_name(dds::topics::joint_velocity_command),
                      dds::stream_writer_qos(options.timing), nullptr, fdds::StatusMask::none()),
      diagnostics_writer_(participant_, participant_.topic_name(dds::topics::solver_diagnostics),
                          dds::stream_writer_qos(options.timing), nullptr, fdds::StatusMask::none()) {
  // Conditions, not listeners: the whole cycle runs on this thread (no locks, deterministic).
  state_reader_.get()->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  block_reader_.get()->get_statuscondition().set_enabled_statuses(
      fdds::StatusMask::data_available() << fdds::StatusMask::liveliness_changed());
  target_reader_.get()->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  waitset_.attach_condition(state_reader_.get()->get_statuscondition());
  waitset_.attach_condition(block_reader_.get()->get_statuscondition());
  waitset_.attach_condition(target_reader_.get()->get_statuscondition());
  block_waitset_.attach_condition(block_reader_.get()->get_statuscondition());

  const auto& cfg = controller_.config();
  for (const auto& l : cfg.levels) diagnostics_.level_names().push_back(l.name);
  diagnostics_.level_rows().resize(cfg.levels.size());
  diagnostics_.level_slack_norms().resize(cfg.levels.size());
  log::info("stack ", cfg.file, ": ", cfg.levels.size(), " levels, ", controller_.nv(), " variables, mode ",
            cfg.timing.mode == controller::TimingMode::kLatest ? "latest" : "synchronous", ", domain ",
            options.dds.domain_id, ", topics ", participant_.topic_name(dds::topics::robot_state));
}

SolverNode::~SolverNode() {
  waitset_.detach_condition(state_reader_.get()->get_statuscondition());
  waitset_.detach_condition(block_reader_.get()->get_statuscondition());
  waitset_.detach_condition(target_reader_.get()->get_statuscondition());
  block_waitset_.detach_condition(block_reader_.get()->get_statuscondition());
}

void SolverNode::logOnce(const std::string& key, const std::string& line) {
  if (logged_.first(key)) log::warn(line);
}

void SolverNode::drainBlocks() {
  fdds::SampleInfo info;
  while (block_reader_.take(block_msg_, &info)) {
    // Only the stack's ids: an unlisted one is rejected or, as published, forgotten after the
    // block deadline, and a producer that puts a counter in its id would grow the set forever.
    if (tracker_.listed(block_msg_.id())) ids_of_writer_[info.publication_handle].insert(block_msg_.id());
    fromWire(block_msg_, scratch_);
    tracker_.offer(scratch_, now());
  }
}

void SolverNode::checkLiveliness() {
  fdds::LivelinessChangedStatus s;
  if (block_reader_.get()->get_liveliness_changed_status(s) != ReturnCode::RETCODE_OK) return;
  if (s.not_alive_count_change <= 0) return;
  // The writer whose lease expired: its ids are missing until its next sample. With several
  // lost at once only the last handle is reported; when none is alive, all are lost.
  if (s.alive_count == 0) {
    tracker_.producerLost({});
    log::warn("every constraint-block producer lost (liveliness)");
    return;
  }
  auto it = ids_of_writer_.find(s.last_publication_handle);
  if (it == ids_of_writer_.end()) return;
  tracker_.producerLost({it->second.begin(), it->second.end()});
}

void SolverNode::drainTargets() {
  while (target_reader_.take(target_msg_)) {
    controller::TargetUpdate update;
    std::string why;
    try {
      if (!fromWire(target_msg_, update, &why)) throw std::invalid_argument(why);
      controller_.setTarget(target_msg_.task(), update);
      log::info("target of task '", target_msg_.task(), "' updated");
    } catch (const std::exception& e) {
      logOnce("target\n" + target_msg_.task() + "\n" + e.what(),
              "target of task '" + target_msg_.task() + "' ignored: " + e.what());
    }
  }
}

void SolverNode::waitForBlocks(std::uint64_t seq) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(controller_.config().timing.sync_timeout_s));
  drainBlocks();
  while (!tracker_.readyFor(seq)) {
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) return;
    fdds::ConditionSeq active;
    block_waitset_.wait(active, dds::to_duration(std::chrono::duration_cast<std::chrono::nanoseconds>(left)));
    drainBlocks();
    checkLiveliness();
  }
}

void SolverNode::cycle(const msg::RobotState& state, double received, double state_age_us) {
  const auto& cfg = controller_.config();
  const double t_start = CycleTiming::monotonicUs(), cpu_start = CycleTiming::threadCpuUs();
  try {
    if (!controller_.wireOrderIs(state.name())) {
      controller_.setWireJointOrder(state.name());
      log::info("joint order of the state: ", state.name().size(), " joints");
    }
    if (state.has_free_flyer() != controller_.model().free_flyer)
      throw std::invalid_argument(std::string("state has_free_flyer = ") + (state.has_free_flyer() ? "true" : "false") +
                                  " but the model has " + (controller_.model().free_flyer ? "one" : "none"));
    configurationFromWire(controller_, state, q_);
  } catch (const std::exception& e) {
    logOnce(std::string("state\n") + e.what(), std::string("state ignored: ") + e.what());
    answerWithHold(state, std::string("state ignored: ") + e.what(), received);
    return;
  }
  if (cfg.timing.mode == controller::TimingMode::kSynchronous) waitForBlocks(state.seq());
  tracker_.select(now(), cfg.timing.mode, state.seq(), blocks_);
  const double t_selected = CycleTiming::monotonicUs();

  controller_.setConfiguration(q_);
  controller_.assemble(blocks_.input);
  const double t_assembled = CycleTiming::monotonicUs();
  const Result& r = controller_.solve();
  const double t_solved = CycleTiming::monotonicUs();
  const bool solved = r.status == Status::Optimal || r.status == Status::MaxIterations;
  const bool hold = blocks_.hold || !solved;
  std::string text = toString(r.status);
  if (!r.message.empty()) text += ": " + r.message;
  if (blocks_.hold) text += "; hold: " + blocks_.hold_reason;
  if (hold != holding_) {
    holding_ = hold;
    if (hold) log::warn("command: hold (", blocks_.hold ? blocks_.hold_reason : text, ")");
    else log::info("command: tracking again");
  }
  command_.seq(++command_seq_);
  fillCommand(controller_, hold ? nullptr : &r.u, state.seq(), command_);
  command_writer_.write(command_);
  const double t_commanded = CycleTiming::monotonicUs();
  publishDiagnostics(state, blocks_, &r, text, received);
  const double t_end = CycleTiming::monotonicUs();
  timing_.add(CycleTiming::kStateAge, state_age_us);
  timing_.add(CycleTiming::kSelect, t_selected - t_start);
  timing_.add(CycleTiming::kAssemble, t_assembled - t_selected);
  timing_.add(CycleTiming::kSolve, t_solved - t_assembled);
  timing_.add(CycleTiming::kCommand, t_commanded - t_solved);
  timing_.add(CycleTiming::kDiagnostics, t_end - t_commanded);
  timing_.add(CycleTiming::kCycle, t_end - t_start);
  timing_.add(CycleTiming::kCpu, CycleTiming::threadCpuUs() - cpu_start);
  for (const controller::ExternalBlock* b : blocks_.input.slots)
    if (b != nullptr) timing_.add(CycleTiming::kBlockLag, static_cast<double>(state.seq()) - static_cast<double>(b->state_seq));
}

void SolverNode::answerWithHold(const msg::RobotState& state, const std::string& why, double received) {
  // A state the controller cannot use (a NaN, no pose, another robot's joints) is answered by a
  // hold: robot_state stops now instead of applying the last command until its timeout, and
  // the diagnostics of that state say why (no problem was built: zero rows, no solve).
  if (!holding_) {
    holding_ = true;
    log::warn("command: hold (", why, ")");
  }
  command_.seq(++command_seq_);
  fillCommand(controller_, nullptr, state.seq(), command_);
  command_writer_.write(command_);
  diagnostics_.header().stamp(dds::now_stamp());
  diagnostics_.seq(++cycle_seq_);
  diagnostics_.state_seq(state.seq());
  diagnostics_.status(static_cast<int32_t>(Status::InvalidInput));
  diagnostics_.status_text(why + "; hold");
  diagnostics_.solve_time(0.0);
  diagnostics_.iterations(0);
  for (auto& rows : diagnostics_.level_rows()) rows = 0;
  for (auto& norm : diagnostics_.level_slack_norms()) norm = 0.0;
  diagnostics_.active_set_size(0);
  diagnostics_.rejected_blocks().clear();
  diagnostics_.cycle_time(now() - received);
  diagnostics_writer_.write(diagnostics_);
}

void SolverNode::publishDiagnostics(const msg::RobotState& state, const controller::BlockTracker::Cycle& blocks,
                                    const Result* r, const std::string& text, double received) {
  const Problem& p = controller_.problem();
  diagnostics_.header().stamp(dds::now_stamp());
  diagnostics_.seq(++cycle_seq_);
  diagnostics_.state_seq(state.seq());
  diagnostics_.status(static_cast<int32_t>(r->status));
  diagnostics_.status_text(text);
  diagnostics_.solve_time(r->timings.total_us * 1e-6);
  diagnostics_.iterations(static_cast<uint32_t>(r->iterations));
  std::uint32_t active = 0;
  for (size_t k = 0; k < p.levels.size(); ++k) {
    diagnostics_.level_rows()[k] = static_cast<uint32_t>(p.levels[k].rows());
    diagnostics_.level_slack_norms()[k] = k < r->w.size() ? r->w[k].norm() : 0.0;
    if (k < r->active.size())
      for (const ActiveRow& a : r->active[k]) active += a.side != BoundSide::Equality;
  }
  diagnostics_.active_set_size(active);
  diagnostics_.rejected_blocks(blocks.rejected);
  diagnostics_.cycle_time(now() - received);
  diagnostics_writer_.write(diagnostics_);
}

int SolverNode::run() {
  const double state_deadline = controller_.config().timing.state_deadline_s;
  double last_state = now();
  bool state_missing_logged = false;
  while (!shutdown_requested()) {
    fdds::ConditionSeq active;
    // The timeout only bounds how late a shutdown request or a lost state is noticed.
    waitset_.wait(active, eprosima::fastrtps::Duration_t(0, 50'000'000));
    drainTargets();
    drainBlocks();
    checkLiveliness();
    bool got = false;
    double received = 0, age_us = 0;
    while (state_reader_.take(state_)) {  // keep the newest: an older state is worthless
      got = true;
      received = now();
    }
    if (got) age_us = (dds::to_seconds(dds::now_stamp()) - dds::to_seconds(state_.header().stamp())) * 1e6;
    if (got) {
      last_state = received;
      if (state_missing_logged || !state_ok_logged_) {
        log::info("robot state received (seq ", state_.seq(), ")");
        state_missing_logged = false;
        state_ok_logged_ = true;
      }
      cycle(state_, received, age_us);
      last_state = now();  // a synchronous wait is not a missing state
    } else if (state_ok_logged_ && !state_missing_logged && now() - last_state > state_deadline) {
      log::warn("no robot state for ", (now() - last_state) * 1e3, " ms: no command until it comes back");
      state_missing_logged = true;
    }
  }
  log::info("shutting down after ", cycle_seq_, " cycles");
  if (timing_.cycles() > 0)
    log::info("cycle timing over ", timing_.cycles(), " cycles [us, median/p99/max]: ", timing_.summary());
  return 0;
}

}  // namespace hqp::solver_node
