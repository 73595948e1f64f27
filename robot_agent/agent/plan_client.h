#pragma once
// Plans for the real-time loop, fetched off it. The loop asks through a lock-free queue; this
// client's thread calls seek-planner's PlanSearch (or plans in-process when no planner is
// configured) with a deadline. Several planner replicas are called in turn (rpc/replicas.h); a
// call that fails on one is tried on the next at once (PlanSearch is a pure function of its
// request), and once every replica has failed the client backs off exponentially - the trial
// waits, the robot holds - and gives the trial up after the configured patience, or, if asked
// to, runs the last first plan it had again.
// Finished plans go back to the loop through another queue; retired ones come back here to be
// freed, so the loop never allocates or frees.

#include <atomic>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "robot_agent/agent/skill_admission.h"
#include "robot_agent/agent/spsc_queue.h"
#include "robot_agent/control/trial_runner.h"
#include "seek/v1/aggregator.grpc.pb.h"
#include "seek/v1/plan.pb.h"
#include "seek/v1/planner.grpc.pb.h"
#include "seek/v1/skill.pb.h"
#include "services/kinematics/path_check.h"
#include "services/planner/learn/skill.h"
#include "services/planner/plan/continuation.h"
#include "services/rpc/client_channel.h"
#include "services/rpc/replicas.h"

namespace seek::agent {

struct PlanClientOptions {
  std::string address;   // seek-planner replicas (rpc/replicas.h); empty: in-process
  rpc::ClientTls tls;    // plaintext unless tls.ca is set
  double timeout = 10;   // s per call
  double patience = 60;  // s of retries for one plan
  // When no replica answers within the patience, a trial's first plan may be the last first plan
  // received (first plans do not depend on where the robot is). Off: the trial is given up.
  bool reuse_last_plan = false;
  v1::Skill skill_message;
  learn::Skill skill;
  v1::PlanOptions options;  // the seed and the start are set per request
  std::uint64_t seed = 0;
  std::string robot_id;
  std::string plan_folder;  // keep every plan as <plan id>.json here; empty: don't
  // Follow a skill family: before each trial's first plan, the newest version from the registry
  // (seek-aggregator). A version the robot cannot run is refused and the current one kept.
  std::string skill_family;
  // N: a followed version that would press harder is refused
  double force_limit = control::TrialSettings{}.force_limit;
  std::string registry;
  rpc::ClientTls registry_tls;
  SkillTrust skill_trust;           // who may issue the versions followed (skill_admission.h)
  std::uint32_t skill_version = 0;  // the registry's number of the version running; 0: none
  // Continuations plan the posterior after the plans run so far (plan/continuation.h) instead
  // of the skill's distribution again.
  std::optional<plan::DetectionModel> bayes_detection;
  // Walk every plan through the LWR4+'s kinematics from the joints of its request
  // (kinematics/path_check.h); unset: a robot that is not an LWR4+.
  std::optional<kinematics::PathLimits> arm;
  // Draw each plan over the fixture frame, with its joints along it, as <folder>/trial-<n>-
  // plan-<id>.svg (the dry run's figure); empty: don't. The workspace box goes on it.
  std::string figure_folder;
  Eigen::Vector2d box_min = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Vector2d box_max = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
};

// The newest version of a skill family from the registry; throws std::runtime_error if it
// cannot be had (the message says why).
v1::Skill fetch_skill_version(v1::Aggregator::Stub& registry, const std::string& family,
                              double timeout);

// What a plan was, for the trial's record (read by the event thread).
struct PlanIdentity {
  std::array<char, 40> plan_id{};
  std::uint64_t seed = 0;
};

class PlanClient {
 public:
  // Throws std::runtime_error if the skill's coordinates are not x, y, z, rz (and fx, fy, fz, tz),
  // InputError if the TLS files cannot be read.
  explicit PlanClient(PlanClientOptions options);
  ~PlanClient();

  // Real-time side.
  bool request(const control::PlanRequest& request) { return requests_.push(request); }
  control::ExecutablePlan* take();
  void retire(control::ExecutablePlan* plan) { retired_.push(plan); }
  bool gave_up(int trial) const { return gave_up_trial_.load(std::memory_order_acquire) == trial; }

  // The seed of a request, the same on every run: base, robot, trial, continuation.
  std::uint64_t seed_for(int trial, int continuation) const;
  // The plan (as the loop will run it) for a planner reply; throws on a plan it cannot run.
  std::unique_ptr<control::ExecutablePlan> executable(const v1::SearchPlan& plan) const;
  // The plan walked through the arm from where `request` found it (plan.arm), if options.arm.
  // Draws it too, with figure_folder.
  void check_arm(const control::PlanRequest& request, control::ExecutablePlan& plan) const;
  // A search-frame pose in the skill's motion coordinates (as found_position records it).
  std::vector<double> motion_coordinates(const control::ToolVector& search) const;
  std::uint64_t calls() const { return calls_.load(); }
  std::uint64_t failures() const { return failures_.load(); }
  std::uint64_t reused_plans() const { return reused_plans_.load(); }
  // Versions of the followed family refused before `trial`'s first plan, for its record (and
  // forgets those of earlier trials). Thread-safe; not for the real-time side.
  std::vector<v1::SkillRefusal> skill_refusals(int trial);

 private:
  void run();
  // One call on one replica, its deadline the per-call timeout or what is left of the patience.
  v1::SearchPlan fetch(const control::PlanRequest& request, std::size_t replica, double deadline);
  // Every replica in turn, then backoff, until a plan or the patience runs out.
  std::unique_ptr<control::ExecutablePlan> plan_for(const control::PlanRequest& request);
  void keep(const v1::SearchPlan& plan) const;
  void draw(const control::PlanRequest& request, const control::ExecutablePlan& plan,
            const kinematics::JointPath& walked) const;
  // A plan this trial runs, for the posterior of its continuations (bayes only).
  void remember_travelled(const v1::SearchPlan& plan);
  // Between trials: the family's newest version, if it changed and this robot may run it.
  void follow_family(int trial);
  // The posterior after this trial's plans so far, as the continuation's density.
  void add_posterior(const control::PlanRequest& request, v1::PlanOptions* options) const;

  PlanClientOptions options_;
  std::array<int, 4> motion_column_{};  // skill motion coordinate -> tool column
  std::array<int, 4> wrench_column_{};
  bool pressing_ = false;
  SpscQueue<control::PlanRequest, 16> requests_;
  SpscQueue<control::ExecutablePlan*, 16> ready_;
  SpscQueue<control::ExecutablePlan*, 64> retired_;
  std::unique_ptr<rpc::Replicas> planners_;                        // null: plan in-process
  std::vector<std::unique_ptr<v1::Planner::Stub>> planner_stubs_;  // one per replica
  std::optional<v1::SearchPlan> last_first_plan_;                  // for reuse_last_plan
  std::unique_ptr<v1::Aggregator::Stub> registry_;
  std::vector<plan::TravelledPath> travelled_;  // this trial's plans (plan client thread)
  std::mutex refusals_mutex_;
  std::vector<std::pair<int, v1::SkillRefusal>> refusals_;  // by trial
  std::atomic<int> gave_up_trial_{-1};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> calls_{0}, failures_{0}, reused_plans_{0};
  std::thread thread_;
};

}  // namespace seek::agent
