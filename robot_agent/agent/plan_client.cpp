#include "robot_agent/agent/plan_client.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "services/base/error.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/convert/skill_convert.h"
#include "services/planner/plan/planner.h"
#include "services/plot/figures.h"
#include "services/rpc/bounded_call.h"
#include "services/rpc/call_metrics.h"

namespace seek::agent {
namespace {

int tool_column(Channel c) {
  switch (c) {
    case Channel::kX:
    case Channel::kFx:
      return 0;
    case Channel::kY:
    case Channel::kFy:
      return 1;
    case Channel::kZ:
    case Channel::kFz:
      return 2;
    case Channel::kRz:
    case Channel::kTz:
      return 3;
    default:
      return -1;
  }
}

std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

PlanClient::PlanClient(PlanClientOptions options) : options_(std::move(options)) {
  const auto& motion = options_.skill.motion;
  const auto& wrench = options_.skill.wrench;
  if (motion.size() > 4)
    throw std::runtime_error("the skill has more motion coordinates than x, y, z, rz");
  for (size_t i = 0; i < motion.size(); ++i) {
    motion_column_[i] = tool_column(motion[i]);
    if (motion_column_[i] < 0) {
      throw std::runtime_error(
          "the skill moves in " + std::string(channel_name(motion[i])) +
          "; this robot searches in x, y, z and rz (rotations about x and y are fixed)");
    }
  }
  for (size_t i = 0; i < wrench.size() && i < 4; ++i) {
    wrench_column_[i] = tool_column(wrench[i]);
    if (wrench_column_[i] < 0) {
      throw std::runtime_error("the skill's wrench has " + std::string(channel_name(wrench[i])) +
                               "; this robot superposes fx, fy, fz and tz");
    }
    pressing_ = pressing_ || wrench[i] == Channel::kFz;
  }
  if (!options_.address.empty()) {
    planners_ = std::make_unique<rpc::Replicas>(options_.address, options_.tls, "planner");
    for (std::size_t i = 0; i < planners_->size(); ++i)
      planner_stubs_.push_back(v1::Planner::NewStub(planners_->channel(i)));
  }
  if (!options_.skill_family.empty()) {
    registry_ =
        v1::Aggregator::NewStub(rpc::open_client_channel(options_.registry, options_.registry_tls));
  }
  thread_ = std::thread([this] { run(); });
}

v1::Skill fetch_skill_version(v1::Aggregator::Stub& registry, const std::string& family,
                              double timeout) {
  v1::GetSkillRequest request;
  request.set_family(family);
  v1::Skill skill;
  const grpc::Status status = rpc::bounded_call(
      timeout, std::move(request), &skill, [&](auto* context, auto* req, auto* rep, auto done) {
        registry.async()->GetSkill(context, req, rep, std::move(done));
      });
  if (!status.ok()) {
    throw std::runtime_error("the skill registry answers " +
                             std::string(rpc::status_code_name(status.error_code())) + ": " +
                             status.error_message());
  }
  return skill;
}

std::vector<double> PlanClient::motion_coordinates(const control::ToolVector& search) const {
  std::vector<double> out;
  for (std::size_t j = 0; j < options_.skill.motion.size(); ++j)
    out.push_back(search[motion_column_[j]]);
  return out;
}

void PlanClient::follow_family(int trial) {
  v1::Skill message;
  try {
    message = fetch_skill_version(*registry_, options_.skill_family, options_.timeout);
  } catch (const std::exception& e) {
    spdlog::warn("skill family {}: {}; this trial plans with {}", options_.skill_family, e.what(),
                 options_.skill.id);
    return;
  }
  if (message.id() == options_.skill.id) return;
  const std::uint32_t version = message.signature().version();
  try {
    learn::Skill skill = convert::from_proto(message, "skill");
    check_skill_signature(options_.skill_trust, message, options_.skill_family, "skill");
    if (version != 0 && version <= options_.skill_version) {
      throw InputError("skill: signature.version",
                       "is " + std::to_string(version) + ", not newer than version " +
                           std::to_string(options_.skill_version) +
                           " running: the registry went back (a store restored from an older "
                           "backup?)");
    }
    if (skill.motion != options_.skill.motion || skill.wrench != options_.skill.wrench)
      throw InputError("skill", "moves or pushes in other coordinates than the version running");
    check_skill_forces(skill, options_.force_limit, "skill");
    const plan::PlanRequest request = convert::from_proto(options_.options, "plan");
    plan::validate_plan_request(skill, request);
    spdlog::info("skill family {}: now {} (version {}, generation {}, {} found positions), was {}",
                 options_.skill_family, skill.id, version, skill.lineage.generation,
                 skill.lineage.evidence.found_positions, options_.skill.id);
    options_.skill = std::move(skill);
    options_.skill_message = std::move(message);
    // The newest signed version seen: an unsigned one (a lab cell's) does not lower the floor.
    options_.skill_version = std::max(options_.skill_version, version);
  } catch (const InputError& e) {
    spdlog::error("skill family {}: version {} ({}) refused: {}; keeping {}", options_.skill_family,
                  version, message.id(), e.what(), options_.skill.id);
    v1::SkillRefusal refusal;
    refusal.set_family(options_.skill_family);
    refusal.set_version(version);
    refusal.set_skill_id(message.id());
    refusal.set_reason(e.what());
    const std::lock_guard lock(refusals_mutex_);
    refusals_.emplace_back(trial, std::move(refusal));
  }
}

std::vector<v1::SkillRefusal> PlanClient::skill_refusals(int trial) {
  const std::lock_guard lock(refusals_mutex_);
  std::vector<v1::SkillRefusal> out;
  std::erase_if(refusals_, [&](const auto& refusal) {
    if (refusal.first == trial) out.push_back(refusal.second);
    return refusal.first <= trial;
  });
  return out;
}

void PlanClient::add_posterior(const control::PlanRequest& request,
                               v1::PlanOptions* options) const {
  const plan::Posterior posterior = plan::non_detection_posterior(
      options_.skill, options_.skill.exploration.mixture, travelled_, *options_.bayes_detection);
  spdlog::info(
      "trial {}: continuation {} searches the posterior; under the prior the {} plan(s) so far "
      "would have found the hole with p = {:.3f}",
      request.trial, request.continuation, travelled_.size(), posterior.found_probability);
  convert::grid_to_proto(posterior.grid, options->mutable_density()->mutable_grid());
}

PlanClient::~PlanClient() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  control::ExecutablePlan* plan = nullptr;
  while (ready_.pop(plan)) delete plan;
  while (retired_.pop(plan)) delete plan;
}

control::ExecutablePlan* PlanClient::take() {
  control::ExecutablePlan* plan = nullptr;
  return ready_.pop(plan) ? plan : nullptr;
}

std::uint64_t PlanClient::seed_for(int trial, int continuation) const {
  std::uint64_t robot = 1469598103934665603ull;  // FNV-1a of the robot id
  for (char c : options_.robot_id)
    robot = (robot ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return mix(options_.seed ^ mix(robot ^ mix(static_cast<std::uint64_t>(trial) * 1024 +
                                             static_cast<std::uint64_t>(continuation))));
}

std::unique_ptr<control::ExecutablePlan> PlanClient::executable(
    const v1::SearchPlan& message) const {
  const plan::SearchPlan plan = convert::from_proto(message, "plan");
  const Eigen::Index n = plan.t.size();
  control::ExecutablePlan::Matrix pose = control::ExecutablePlan::Matrix::Zero(n, 4);
  control::ExecutablePlan::Matrix wrench = control::ExecutablePlan::Matrix::Zero(n, 4);
  for (size_t j = 0; j < plan.motion.size(); ++j) {
    const int column = tool_column(plan.motion[j]);
    if (column < 0)
      throw std::runtime_error("the plan moves in " + std::string(channel_name(plan.motion[j])));
    pose.col(column) = plan.pose.col(static_cast<Eigen::Index>(j));
  }
  bool pressing = false;
  for (size_t j = 0; j < plan.wrench.size(); ++j) {
    const int column = tool_column(plan.wrench[j]);
    if (column < 0) continue;  // a component this robot cannot superpose
    wrench.col(column) = plan.feed_forward.col(static_cast<Eigen::Index>(j));
    pressing = pressing || plan.wrench[j] == Channel::kFz;
  }
  auto out = std::make_unique<control::ExecutablePlan>(plan.t, std::move(pose), std::move(wrench),
                                                       pressing);
  std::strncpy(out->plan_id.data(), message.id().c_str(), out->plan_id.size() - 1);
  std::strncpy(out->skill_id.data(), message.skill_id().c_str(), out->skill_id.size() - 1);
  out->seed = message.options().seed();
  return out;
}

void PlanClient::check_arm(const control::PlanRequest& request,
                           control::ExecutablePlan& plan) const {
  kinematics::JointPath walked;
  const bool drawing = !options_.figure_folder.empty();
  if (options_.arm) {
    control::walk_through_arm(request, *options_.arm, &plan, drawing ? &walked : nullptr);
    const kinematics::PathVerdict& v = plan.arm;
    if (v.limit == kinematics::PathLimit::kNone) {
      spdlog::debug("trial {}: plan {} {}", request.trial, plan.plan_id.data(),
                    kinematics::describe(v));
    } else {
      spdlog::warn("trial {}: plan {} would take the arm past its limits, {}", request.trial,
                   plan.plan_id.data(), kinematics::describe(v));
    }
  }
  if (drawing) draw(request, plan, walked);
}

void PlanClient::draw(const control::PlanRequest& request, const control::ExecutablePlan& plan,
                      const kinematics::JointPath& walked) const {
  plot::DryRunView view;
  const std::string id(plan.plan_id.data());
  view.title =
      "trial " + std::to_string(request.trial) + ", plan " + id.substr(0, 16) +
      (request.continuation > 0 ? " (continuation " + std::to_string(request.continuation) + ")"
                                : std::string());
  view.t.resize(plan.size());
  view.path.resize(plan.size(), 2);
  for (Eigen::Index i = 0; i < plan.size(); ++i) {
    view.t[i] = plan.time(i);
    view.path.row(i) =
        control::to_base(request.origin, request.yaw, plan.waypoint(i)).head<2>().transpose();
  }
  view.origin = request.origin.head<2>();
  view.box_min = options_.box_min;
  view.box_max = options_.box_max;
  view.joints = walked;
  if (options_.arm) {
    for (int j = 0; j < kinematics::kJoints; ++j)
      view.usable.push_back(kinematics::range(j) - options_.arm->joint_margin);
  }
  view.verdict = options_.arm ? kinematics::describe(plan.arm) : "not walked through the arm";
  if (plan.arm.limit != kinematics::PathLimit::kNone) view.refused_at = plan.arm.waypoint;
  const std::filesystem::path file =
      std::filesystem::path(options_.figure_folder) /
      ("trial-" + std::to_string(request.trial) + "-plan-" + id + ".svg");
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream out(file);
  out << plot::dry_run_figure(view);
  if (!out.flush()) {
    spdlog::warn("cannot draw plan {} in {}", id, file.string());
  } else {
    spdlog::info("trial {}: plan {} drawn over the fixture frame in {}", request.trial, id,
                 file.string());
  }
}

v1::SearchPlan PlanClient::fetch(const control::PlanRequest& request, std::size_t replica,
                                 double deadline) {
  v1::PlanOptions options = options_.options;
  options.set_seed(seed_for(request.trial, request.continuation));
  options.clear_start();
  if (request.continuation > 0) {
    for (size_t j = 0; j < options_.skill.motion.size(); ++j)
      options.add_start(request.start[motion_column_[j]]);
    if (options_.bayes_detection) add_posterior(request, &options);
  }
  if (!planners_) {
    return convert::to_proto(
        plan::make_plan(options_.skill, convert::from_proto(options, "options")));
  }
  v1::PlanRequest message;
  *message.mutable_skill() = options_.skill_message;
  *message.mutable_options() = options;
  v1::SearchPlan reply;
  v1::Planner::Stub& stub = *planner_stubs_[replica];
  const grpc::Status status = rpc::bounded_call(
      deadline, std::move(message), &reply, [&](auto* context, auto* req, auto* rep, auto done) {
        stub.async()->PlanSearch(context, req, rep, std::move(done));
      });
  if (!status.ok()) {
    // A request every replica would refuse will not get better by trying again.
    if (!rpc::worth_another_replica(status.error_code()))
      throw InputError("PlanSearch", status.error_message());
    throw std::runtime_error(planners_->address(replica) + ": " +
                             rpc::status_code_name(status.error_code()) + ": " +
                             status.error_message());
  }
  return reply;
}

void PlanClient::keep(const v1::SearchPlan& plan) const {
  const std::filesystem::path file =
      std::filesystem::path(options_.plan_folder) / (plan.id() + ".json");
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream out(file);
  out << convert::to_json(plan);
  // A plan not kept costs the record nothing: say so and go on.
  if (!out.flush()) spdlog::warn("cannot keep plan {} in {}", plan.id(), file.string());
}

void PlanClient::remember_travelled(const v1::SearchPlan& message) {
  if (!options_.bayes_detection) return;
  const plan::SearchPlan run = convert::from_proto(message, "plan");
  travelled_.push_back({run.t, run.pose});
}

std::unique_ptr<control::ExecutablePlan> PlanClient::plan_for(const control::PlanRequest& request) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  const auto waited = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };
  const std::size_t replicas = planners_ ? planners_->size() : 1;
  double backoff = 0.1;
  int attempt = 0;
  std::string why;
  while (!stop_ && (attempt == 0 || waited() < options_.patience)) {
    ++attempt;
    const std::size_t replica = planners_ ? planners_->next() : 0;
    try {
      ++calls_;
      const double deadline =
          std::max(0.05, std::min(options_.timeout, options_.patience - waited()));
      const v1::SearchPlan message = fetch(request, replica, deadline);
      if (planners_) planners_->succeeded(replica);
      std::unique_ptr<control::ExecutablePlan> plan = executable(message);
      check_arm(request, *plan);
      if (!options_.plan_folder.empty()) keep(message);
      remember_travelled(message);
      if (request.continuation == 0 && options_.reuse_last_plan) last_first_plan_ = message;
      return plan;
    } catch (const InputError& e) {
      ++failures_;
      spdlog::error("trial {}: the planner rejects the request: {}", request.trial, e.what());
      return nullptr;
    } catch (const std::exception& e) {
      ++failures_;
      why = e.what();
      if (planners_) planners_->failed(replica);
      if (attempt % static_cast<int>(replicas) != 0) {
        spdlog::warn("trial {}: planner unavailable ({}); trying the next replica", request.trial,
                     why);
        continue;
      }
      if (waited() + backoff > options_.patience) break;
      spdlog::warn("trial {}: planner unavailable ({}); the robot holds, retrying in {:.1f} s",
                   request.trial, why, backoff);
      std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(backoff * 1e6)));
      backoff = std::min(backoff * 2, 5.0);
    }
  }
  if (stop_) return nullptr;
  if (request.continuation == 0 && last_first_plan_) {
    ++reused_plans_;
    spdlog::warn(
        "trial {}: no plan after {} attempts in {:.0f} s ({}); running plan {} again "
        "(reuse_last_plan)",
        request.trial, attempt, waited(), why, last_first_plan_->id());
    remember_travelled(*last_first_plan_);
    std::unique_ptr<control::ExecutablePlan> plan = executable(*last_first_plan_);
    check_arm(request, *plan);
    return plan;
  }
  spdlog::error("trial {}: no plan after {} attempts in {:.0f} s ({}); giving the trial up",
                request.trial, attempt, waited(), why);
  return nullptr;
}

void PlanClient::run() {
  while (!stop_) {
    control::ExecutablePlan* old = nullptr;
    while (retired_.pop(old)) delete old;
    control::PlanRequest request;
    if (!requests_.pop(request)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (gave_up_trial_.load() != request.trial) gave_up_trial_ = -1;
    if (request.continuation == 0) {
      travelled_.clear();
      if (registry_) follow_family(request.trial);  // between trials, never during one
    }
    std::unique_ptr<control::ExecutablePlan> plan = plan_for(request);
    if (!plan) {
      gave_up_trial_ = request.trial;
      continue;
    }
    plan->trial = request.trial;
    plan->continuation = request.continuation;
    spdlog::info(
        "trial {}: plan {} ({:.1f} s{})", request.trial, plan->plan_id.data(), plan->duration(),
        request.continuation ? ", continuation " + std::to_string(request.continuation) : "");
    // The loop asks for one plan at a time and retires each, so a full queue is a bug.
    SEEK_CHECK(ready_.push(plan.get()));
    plan.release();
  }
}

}  // namespace seek::agent
