#pragma once
// The robot program of seek-sim: trial campaigns over the KRL handshake (fri/handshake.h), with
// seeded random starts and the ground truth of every trial.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "services/base/random.h"
#include "services/fri/handshake.h"
#include "services/fri/peak_force.h"
#include "services/sim/demonstrator.h"
#include "services/sim/krc.h"
#include "services/sim/program_move.h"

namespace seek::sim {

struct CampaignOptions {
  int trials = 0;  // 0: one trial after another until the remote sends kStop
  std::uint64_t seed = 1;
  std::int32_t campaign_id = 0;  // on the KRL; seek-sim uses its start time
  // Starts: uniform in a disc around `start_centre` (target frame), optionally only its half
  // with y >= centre (the socket's "northern hemisphere"), and an angle uniform in +-start_rz.
  Eigen::Vector2d start_centre{0.0, 0.010};
  double start_radius = 0.015;
  double start_std = 0;  // > 0: Gaussian N(start_centre, start_std^2 I) instead of the disc
  bool northern_half = false;
  double start_rz = 0.0;
  double start_height = 0.0005;         // m above the surface, held until command mode
  double settle_time = 0.05;            // s settled (KrcController::settled) before offering
  MoveLimits move;                      // the program's move to each start (program_move.h)
  double good_link_before_start = 0.2;  // s of at least OK link quality before friStart
  double trial_time_limit = 900;        // s of simulated time: the program's own watchdog
  double done_hold = 0.05;              // s held after a trial
  // Teaching: each trial the scripted blind teacher guides the robot (in command mode with
  // the remote commanding zero stiffness: gravity compensation) from a worst-case start until
  // the tool drops into the hole; the program then ends the trial.
  bool teach = false;
  TeacherOptions teacher;
  // Where teacher k starts (target frame, cycling); empty: worst-case starts around the target.
  std::vector<Eigen::Vector2d> teacher_starts;
};

// What the link did from the end of the trial before to the end of this one (its move to the
// start included), as the controller's end of the wire saw it. KrcLoop fills it.
struct TrialLink {
  std::uint64_t answers_missed = 0;   // in command mode
  std::uint64_t answers_bridged = 0;  // of those, extrapolated or held
  std::uint64_t faults_injected = 0;
  fri::Quality worst_quality = fri::Quality::kPerfect;  // in command mode
  double max_measured_step = 0;                         // m per period of the measured TCP position
  double max_commanded_step = 0;  // m per period of the program's commanded one (monitor mode)
  std::string injected;           // the fault specifications in force
};

// The TCP below the surface by more than kDipDepth, once (campaign.proto Dip).
struct Dip {
  double start = 0, end = 0;
  double depth = 0;
  double distance = 0;
  bool inserted = false;
};
inline constexpr double kDipDepth = 0.0001;  // m: ten times a flat surface's give under 10 N

// Why a trial ended as it did, from what only the simulator knows (campaign.proto TrialTruth).
struct TrialTruth {
  int trial = 0;
  std::int32_t campaign = 0;
  Eigen::Vector3d start_offset = Eigen::Vector3d::Zero();
  bool started_within_catch = false;  // the start's axis within the scene's catch radius
  bool inserted = false;              // seated to the engagement depth for 50 ms
  double time_to_insertion = 0;
  double duration = 0;
  double max_force = 0;      // fri::PeakForce of the measured force, as the agent computes it
  double max_raw_force = 0;  // N, its highest single sample
  double min_distance = 1e9;
  double max_depth = 0;
  std::string reason;
  fri::TrialOutcome agent_outcome = fri::TrialOutcome::kNone;
  fri::ControllerFault controller_fault = fri::ControllerFault::kNone;
  TrialLink link;
  std::vector<Dip> dips;
};

class RobotProgram {
 public:
  RobotProgram(const Scene& scene, const CampaignOptions& options);

  // Once per period, after the controller advanced.
  void tick(KrcController& krc);
  bool finished() const { return state_ == fri::ProgramState::kStopped; }
  int trial() const { return trial_; }
  fri::ProgramState state() const { return state_; }
  // The campaign ends now (seek-sim's --duration ran out): a trial under way is finished with
  // the reason "campaign ended", so that it has a truth line that says so.
  void end_campaign(KrcController& krc);
  // Trials completed since the last call (for the shell to write and report).
  std::vector<TrialTruth> take_completed();

 private:
  void begin_move_to_next_start(KrcController& krc);
  bool move_to_start(KrcController& krc);  // true once there and still
  void track(KrcController& krc);
  void finish_trial(KrcController& krc, const std::string& override_reason);

  Scene scene_;
  CampaignOptions options_;
  Random random_;
  fri::ProgramState state_ = fri::ProgramState::kIdle;
  int trial_ = 0;
  double state_time_ = 0;    // s in the current state
  double trial_time_ = 0;    // s in command mode
  double deep_time_ = 0;     // s continuously past the insertion depth
  double settled_time_ = 0;  // s the hold has been settled at the start
  double deep_since_ = 0;
  bool in_dip_ = false;
  bool stopped_by_controller_ = false;  // left command mode on its own; awaiting the remote
  double stopped_at_ = 0;               // trial time it did
  TrialTruth current_;
  fri::PeakForce force_;
  ProgramMove move_;
  std::unique_ptr<Teacher> teacher_;
  std::vector<TrialTruth> completed_;
};

}  // namespace seek::sim
