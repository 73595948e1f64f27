#include "services/telemetry/outcome.h"

#include <google/protobuf/util/json_util.h>

#include "services/base/error.h"
#include "services/telemetry/dds.h"
#include "services/telemetry/outcome_signature.h"

namespace seek::telemetry {
namespace {

void check_no_nul(const v1::TrialRecord& r) {
  const std::pair<const char*, const std::string*> fields[] = {
      {"trial_id", &r.trial_id()}, {"robot_id", &r.robot_id()},
      {"skill_id", &r.skill_id()}, {"planner", &r.planner()},
      {"outcome", &r.outcome()},   {"agent_version", &r.agent_version()},
      {"label", &r.label()},       {"skill_family", &r.skill_family()}};
  for (const auto& [name, value] : fields) {
    if (value->find('\0') != std::string::npos) {
      throw InputError("TrialOutcome " + r.trial_id() + ": " + name,
                       "holds a NUL character, which a DDS string cannot carry");
    }
  }
  for (int i = 0; i < r.plan_ids_size(); ++i) {
    if (r.plan_ids(i).find('\0') != std::string::npos) {
      throw InputError("TrialOutcome " + r.trial_id() + ": plan_ids[" + std::to_string(i) + "]",
                       "holds a NUL character, which a DDS string cannot carry");
    }
  }
}

}  // namespace

OutcomeSample::OutcomeSample(v1::TrialRecord record, double published_at)
    : record_(std::move(record)) {
  check_no_nul(record_);
  google::protobuf::util::JsonPrintOptions compact;
  compact.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(record_.options(), &options_json_, compact);
  if (record_.triggers_size() > 0) {
    v1::TrialRecord triggers;
    *triggers.mutable_triggers() = record_.triggers();
    (void)google::protobuf::util::MessageToJsonString(triggers, &triggers_json_, compact);
  }
  const v1::TrialRecord& r = record_;
  for (const std::string& id : r.plan_ids()) plan_ids_.push_back(sample_string(id));
  seek_telemetry_TrialOutcome& s = sample_;
  s.trial_id = sample_string(r.trial_id());
  s.robot_id = sample_string(r.robot_id());
  s.campaign = r.campaign();
  s.trial = r.trial();
  s.skill_id = sample_string(r.skill_id());
  s.plan_ids._length = s.plan_ids._maximum = static_cast<uint32_t>(plan_ids_.size());
  s.plan_ids._buffer = plan_ids_.data();
  s.planner = sample_string(r.planner());
  s.options_json = sample_string(options_json_);
  s.seed = r.seed();
  s.start_pose._length = s.start_pose._maximum = static_cast<uint32_t>(r.start_pose_size());
  s.start_pose._buffer = const_cast<double*>(r.start_pose().data());
  s.success = r.success();
  s.outcome = sample_string(r.outcome());
  s.time_to_success = r.time_to_success();
  s.duration = r.duration();
  s.path_covered = r.path_covered();
  s.max_force = r.max_force();
  s.plans = r.plans();
  s.timing.cycles = r.timing().cycles();
  s.timing.missed = r.timing().missed();
  s.timing.latency_p50_us = r.timing().latency_p50_us();
  s.timing.latency_p99_us = r.timing().latency_p99_us();
  s.timing.latency_p999_us = r.timing().latency_p999_us();
  s.timing.latency_max_us = r.timing().latency_max_us();
  s.timing.dropped = r.timing().dropped();
  s.timing.stale = r.timing().stale();
  s.started_at = r.started_at();
  s.finished_at = r.finished_at();
  s.agent_version = sample_string(r.agent_version());
  s.label = sample_string(r.label());
  s.published_at = published_at;
  s.contact_height = r.contact_height();
  s.found_position._length = s.found_position._maximum =
      static_cast<uint32_t>(r.found_position_size());
  s.found_position._buffer = const_cast<double*>(r.found_position().data());
  s.plan_progress = r.plan_progress();
  s.skill_family = sample_string(r.skill_family());
  s.controller_error = sample_string(r.controller_error());
  s.reflex_triggers = r.reflex_triggers();
  s.triggers_json = sample_string(triggers_json_);
  s.signer_certificate = sample_string(signer_certificate_);
}

void OutcomeSample::sign(const OutcomeSigner& signer) {
  signature_ = signer.sign(signed_bytes(sample_));
  signer_certificate_ = signer.certificate_pem();
  sample_.signer_certificate = sample_string(signer_certificate_);
  sample_.signature._length = sample_.signature._maximum = static_cast<uint32_t>(signature_.size());
  sample_.signature._buffer = signature_.data();
}

v1::TrialRecord to_record(const seek_telemetry_TrialOutcome& s) {
  v1::TrialRecord r;
  r.set_trial_id(text_of(s.trial_id));
  r.set_robot_id(text_of(s.robot_id));
  r.set_campaign(s.campaign);
  r.set_trial(s.trial);
  r.set_skill_id(text_of(s.skill_id));
  for (uint32_t i = 0; i < s.plan_ids._length; ++i) r.add_plan_ids(text_of(s.plan_ids._buffer[i]));
  r.set_planner(text_of(s.planner));
  const std::string options = text_of(s.options_json);
  if (!options.empty() &&
      !google::protobuf::util::JsonStringToMessage(options, r.mutable_options()).ok()) {
    throw InputError("TrialOutcome " + r.trial_id() + ": options_json",
                     "not seek.v1.PlanOptions JSON: " + options);
  }
  r.set_seed(s.seed);
  for (uint32_t i = 0; i < s.start_pose._length; ++i) r.add_start_pose(s.start_pose._buffer[i]);
  r.set_success(s.success);
  r.set_outcome(text_of(s.outcome));
  r.set_time_to_success(s.time_to_success);
  r.set_duration(s.duration);
  r.set_path_covered(s.path_covered);
  r.set_max_force(s.max_force);
  r.set_plans(s.plans);
  v1::LoopTiming* t = r.mutable_timing();
  t->set_cycles(s.timing.cycles);
  t->set_missed(s.timing.missed);
  t->set_latency_p50_us(s.timing.latency_p50_us);
  t->set_latency_p99_us(s.timing.latency_p99_us);
  t->set_latency_p999_us(s.timing.latency_p999_us);
  t->set_latency_max_us(s.timing.latency_max_us);
  t->set_dropped(s.timing.dropped);
  t->set_stale(s.timing.stale);
  r.set_started_at(s.started_at);
  r.set_finished_at(s.finished_at);
  r.set_agent_version(text_of(s.agent_version));
  r.set_label(text_of(s.label));
  r.set_contact_height(s.contact_height);
  for (uint32_t i = 0; i < s.found_position._length; ++i)
    r.add_found_position(s.found_position._buffer[i]);
  r.set_plan_progress(s.plan_progress);
  r.set_skill_family(text_of(s.skill_family));
  r.set_controller_error(text_of(s.controller_error));
  r.set_reflex_triggers(s.reflex_triggers);
  const std::string triggers = text_of(s.triggers_json);
  if (!triggers.empty()) {
    v1::TrialRecord parsed;
    if (!google::protobuf::util::JsonStringToMessage(triggers, &parsed).ok()) {
      throw InputError("TrialOutcome " + r.trial_id() + ": triggers_json",
                       "not the reflex triggers of a seek.v1.TrialRecord: " + triggers);
    }
    *r.mutable_triggers() = parsed.triggers();
  }
  return r;
}

}  // namespace seek::telemetry
