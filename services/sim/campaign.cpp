#include "services/sim/campaign.h"

#include <cmath>
#include <numbers>

namespace seek::sim {

RobotProgram::RobotProgram(const Scene& scene, const CampaignOptions& options)
    : scene_(scene), options_(options), random_(options.seed) {}

void RobotProgram::begin_move_to_next_start(KrcController& krc) {
  ++trial_;
  // A uniform start in the (half) disc, by rejection; or Gaussian.
  Eigen::Vector2d offset;
  if (options_.start_std > 0) {
    const double x = random_.normal(), y = random_.normal();
    offset = Eigen::Vector2d(x, y) * options_.start_std;
  } else {
    do {
      offset = Eigen::Vector2d(2 * random_.uniform() - 1, 2 * random_.uniform() - 1) *
               options_.start_radius;
    } while (offset.norm() > options_.start_radius || (options_.northern_half && offset.y() < 0));
  }
  offset += options_.start_centre;
  const double rz = options_.start_rz * (2 * random_.uniform() - 1);
  const double c = std::cos(scene_.hole[2]), s = std::sin(scene_.hole[2]);
  ToolVector start(scene_.hole[0] + c * offset.x() - s * offset.y(),
                   scene_.hole[1] + s * offset.x() + c * offset.y(), options_.start_height,
                   scene_.hole[2] + rz);
  if (options_.teach) {
    const bool socket = scene_.pins > 0;
    if (options_.teacher_starts.empty()) {
      start = teacher_start(scene_, trial_ - 1, std::max(options_.trials, 1), socket, random_,
                            options_.start_height);
    } else {
      const Eigen::Vector2d& o = options_.teacher_starts[static_cast<std::size_t>(trial_ - 1) %
                                                         options_.teacher_starts.size()];
      start = {scene_.hole[0] + c * o.x() - s * o.y(), scene_.hole[1] + s * o.x() + c * o.y(),
               options_.start_height, scene_.hole[2] + rz};
    }
    teacher_ = std::make_unique<Teacher>(scene_, start, socket, options_.teacher,
                                         options_.seed * 1000 + static_cast<std::uint64_t>(trial_));
  }
  // The arm moves there as a robot program moves it; the truth is taken where it came to rest.
  move_ = ProgramMove(krc.commanded(), start, options_.move);
  current_ = TrialTruth{};
  current_.trial = trial_;
  current_.campaign = options_.campaign_id;
  force_.reset();
  trial_time_ = 0;
  deep_time_ = 0;
  settled_time_ = 0;
  in_dip_ = false;
  state_ = fri::ProgramState::kIdle;  // moving, then settling; offered once still
  state_time_ = 0;
}

bool RobotProgram::move_to_start(KrcController& krc) {
  krc.move_hold(move_.at(state_time_));
  const double since_move = state_time_ - move_.duration();
  // Settled (at the commanded pose within the hold's tolerance, and still) for the settle
  // time, all in simulated time; or a second past the move's end at the latest.
  settled_time_ = since_move > 0 && krc.settled() ? settled_time_ + krc.period() : 0;
  if (settled_time_ < options_.settle_time && since_move <= 1.0) return false;
  // Offered: the tool rests exactly where it settled until the trial starts, however long
  // the remote takes to get ready (in lockstep that is the planner's wall-clock time).
  krc.set_resting(true);
  const ToolVector pose = krc.cell().pose();
  current_.start_offset = {pose[0] - scene_.hole[0], pose[1] - scene_.hole[1],
                           pose[3] - scene_.hole[2]};
  current_.started_within_catch = current_.start_offset.head<2>().norm() <= scene_.catch_radius;
  return true;
}

void RobotProgram::track(KrcController& krc) {
  SimulationCell& cell = krc.cell();
  const ToolVector pose = cell.pose();
  const double depth = -pose[2];
  current_.max_depth = std::max(current_.max_depth, depth);
  current_.min_distance = std::min(current_.min_distance,
                                   std::hypot(pose[0] - scene_.hole[0], pose[1] - scene_.hole[1]));
  force_.add(krc.measured_force(), krc.period());
  current_.max_force = force_.peak();
  current_.max_raw_force = std::max(current_.max_raw_force, krc.measured_force());
  const double distance = std::hypot(pose[0] - scene_.hole[0], pose[1] - scene_.hole[1]);
  if (depth >= kDipDepth) {
    if (!in_dip_) current_.dips.push_back({trial_time_, trial_time_, depth, distance, false});
    in_dip_ = true;
    Dip& dip = current_.dips.back();
    dip.end = trial_time_;
    dip.depth = std::max(dip.depth, depth);
    dip.distance = std::min(dip.distance, distance);
  } else {
    in_dip_ = false;
  }
  if (depth >= scene_.engagement_depth) {
    if (deep_time_ == 0) deep_since_ = trial_time_;
    deep_time_ += krc.period();
    if (!current_.inserted && deep_time_ >= 0.05) {
      current_.inserted = true;
      current_.time_to_insertion = deep_since_;
      if (!current_.dips.empty()) current_.dips.back().inserted = true;
    }
  } else {
    deep_time_ = 0;
  }
}

void RobotProgram::finish_trial(KrcController& krc, const std::string& override_reason) {
  krc.fri_stop();
  krc.set_resting(false);
  krc.set_external_force(ToolVector::Zero());
  current_.duration = trial_time_;
  current_.agent_outcome =
      static_cast<fri::TrialOutcome>(krc.remote_krl().ints[fri::krl::kOutcome]);
  if (!stopped_by_controller_) current_.controller_fault = krc.fault();
  if (stopped_by_controller_) current_.duration = stopped_at_;
  stopped_by_controller_ = false;
  // The failure classes, most specific first (README "Failure classes").
  using fri::TrialOutcome;
  const TrialOutcome agent = current_.agent_outcome;
  if (current_.inserted) {
    current_.reason = "inserted";
  } else if (!override_reason.empty()) {
    current_.reason = override_reason;
  } else if (agent == TrialOutcome::kLinkQuality || agent == TrialOutcome::kControllerFault) {
    current_.reason = "link fault";
  } else if (agent == TrialOutcome::kForceLimit) {
    current_.reason = "over force";
  } else if (agent == TrialOutcome::kTimeout) {
    current_.reason = "timeout";
  } else if (current_.max_depth >= scene_.entry_depth) {
    current_.reason = "jammed or partial";
  } else if (current_.min_distance <= scene_.catch_radius) {
    current_.reason = "slid past";
  } else if (current_.min_distance <= scene_.hole_radius) {
    current_.reason = "passed near";
  } else {
    current_.reason = "never reached";
  }
  completed_.push_back(current_);
  state_ = fri::ProgramState::kTrialDone;
  state_time_ = 0;
}

void RobotProgram::tick(KrcController& krc) {
  const double dt = krc.period();
  state_time_ += dt;
  const fri::KrlData& remote = krc.remote_krl();
  const auto remote_state = static_cast<fri::RemoteState>(remote.ints[fri::krl::kRemoteState]);
  const int remote_trial = remote.ints[fri::krl::kRemoteTrial];
  if (remote_state == fri::RemoteState::kStop && state_ != fri::ProgramState::kTrialRunning) {
    state_ = fri::ProgramState::kStopped;
  }

  switch (state_) {
    case fri::ProgramState::kIdle:
      if (trial_ == 0) begin_move_to_next_start(krc);
      if (move_to_start(krc)) {
        state_ = fri::ProgramState::kTrialReady;
        state_time_ = 0;
      }
      break;
    case fri::ProgramState::kTrialReady:
      if (remote_state == fri::RemoteState::kReady && remote_trial == trial_ &&
          krc.good_link_time() >= options_.good_link_before_start && krc.fri_start()) {
        state_ = fri::ProgramState::kTrialRunning;
        state_time_ = 0;
      } else if (remote_state == fri::RemoteState::kDone && remote_trial == trial_) {
        finish_trial(krc, "not started");  // the remote gave the trial up (no plan)
      }
      break;
    case fri::ProgramState::kTrialRunning:
      trial_time_ += dt;
      if (!stopped_by_controller_) track(krc);
      if (teacher_) {
        krc.set_external_force(
            teacher_->hand_force(krc.cell().pose(), krc.cell().velocity(), trial_time_));
        if (teacher_->done(krc.cell().pose(), dt) || trial_time_ > options_.teacher.max_time) {
          krc.set_external_force(ToolVector::Zero());
          finish_trial(krc, "");
          break;
        }
      }
      if (krc.state() != fri::State::kCommand) {
        // The controller stopped it: the robot holds; wait (a second at most) for the remote's
        // verdict, so that the truth records what the remote concluded, as a program would.
        if (!stopped_by_controller_) {
          stopped_by_controller_ = true;
          stopped_at_ = trial_time_;
          current_.controller_fault = krc.fault();
        }
        if ((remote_state == fri::RemoteState::kDone && remote_trial == trial_) ||
            trial_time_ - stopped_at_ > 1.0)
          finish_trial(krc, "link fault");
      } else if (remote_state == fri::RemoteState::kDone && remote_trial == trial_) {
        finish_trial(krc, "");
      } else if (trial_time_ > options_.trial_time_limit) {
        finish_trial(krc, "timeout");
      }
      break;
    case fri::ProgramState::kTrialDone:
      if (state_time_ >= options_.done_hold) {
        if (options_.trials > 0 && trial_ >= options_.trials) {
          state_ = fri::ProgramState::kStopped;
        } else {
          begin_move_to_next_start(krc);
        }
      }
      break;
    case fri::ProgramState::kStopped:
      break;
  }
  fri::KrlData& out = krc.program_krl();
  out.ints[fri::krl::kProgramState] = static_cast<std::int32_t>(state_);
  out.ints[fri::krl::kTrial] = trial_;
  out.ints[fri::krl::kTrials] = options_.trials;
  out.ints[fri::krl::kCampaign] = options_.campaign_id;
}

void RobotProgram::end_campaign(KrcController& krc) {
  if (state_ != fri::ProgramState::kTrialRunning) return;
  finish_trial(krc, "campaign ended");
  completed_.back().reason = "campaign ended";  // even if seated: the remote had no say
}

std::vector<TrialTruth> RobotProgram::take_completed() {
  std::vector<TrialTruth> out;
  out.swap(completed_);
  return out;
}

}  // namespace seek::sim
