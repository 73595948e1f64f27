#include "services/planner/server/planner_service.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "services/base/error.h"
#include "services/planner/convert/fit_convert.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/convert/refine_convert.h"
#include "services/planner/convert/skill_convert.h"
#include "services/planner/learn/fit_skill.h"
#include "services/planner/plan/planner.h"
#include "services/planner/plan/score.h"
#include "services/rpc/call.h"

namespace seek::server {
namespace {

plan::CancellationCheck cancellation_of(grpc::ServerContext* context) {
  return [context] { return context->IsCancelled() || rpc::past_deadline(context); };
}

// The fit core names its options as the request's fields; demonstrations keep their own paths.
[[noreturn]] void rethrow_for_fit(const InputError& e) {
  if (e.where().rfind("demonstrations", 0) == 0) throw;
  convert::rethrow_with_path_prefix(e, "options");
}

v1::Skill fit(const std::vector<Demonstration>& demonstrations, const v1::FitOptions& options) {
  const learn::FitOptions fit_options = convert::from_proto(options, "options");
  try {
    return convert::to_proto(learn::fit_skill(demonstrations, fit_options));
  } catch (const InputError& e) {
    rethrow_for_fit(e);
  }
}

}  // namespace

grpc::Status PlannerService::FitSkill(grpc::ServerContext* context,
                                      const v1::FitSkillRequest* request, v1::Skill* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("FitSkill", rpc::CallClass::kPlanning, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        if (static_cast<std::size_t>(request->demonstrations_size()) > limits_.max_demonstrations) {
          throw LimitError("demonstrations", std::to_string(request->demonstrations_size()) +
                                                 " are above the limit of " +
                                                 std::to_string(limits_.max_demonstrations));
        }
        std::size_t samples = 0;
        for (const v1::Demonstration& demonstration : request->demonstrations())
          samples += static_cast<std::size_t>(demonstration.samples_size());
        if (samples > limits_.max_samples) {
          throw LimitError("demonstrations", std::to_string(samples) +
                                                 " samples in all are above the limit of " +
                                                 std::to_string(limits_.max_samples));
        }
        std::vector<Demonstration> demonstrations;
        for (int i = 0; i < request->demonstrations_size(); ++i) {
          demonstrations.push_back(convert::from_proto(
              request->demonstrations(i), "demonstrations[" + std::to_string(i) + "]"));
        }
        *reply = fit(demonstrations, request->options());
        record.details += " skill=" + reply->id();
        record.reply_bytes = reply->ByteSizeLong();
      });
}

grpc::Status PlannerService::UploadDemonstrations(
    grpc::ServerContext* context, grpc::ServerReader<v1::DemonstrationChunk>* reader,
    v1::Skill* reply) {
  return rpc::handle_call(
      shell_, context, rpc::CallRecord("UploadDemonstrations", rpc::CallClass::kPlanning),
      [&](rpc::CallRecord& record) {
        v1::DemonstrationChunk chunk;
        std::vector<v1::Demonstration> assembled;
        v1::FitOptions options;
        std::size_t samples = 0;
        for (int index = 0; reader->Read(&chunk); ++index) {
          const std::string at = "chunks[" + std::to_string(index) + "]";
          record.request_bytes += chunk.ByteSizeLong();
          if (index == 0) {
            if (!chunk.has_options())
              throw InputError(at + ".options", "the first chunk must carry the fit options");
            options = chunk.options();
          } else if (chunk.has_options()) {
            throw InputError(at + ".options", "only the first chunk carries the fit options");
          }
          // Demonstrations arrive in order: this chunk continues the last one or starts the next.
          const std::size_t d = chunk.demonstration();
          if (d == assembled.size()) {
            if (assembled.size() >= limits_.max_demonstrations) {
              throw LimitError(
                  at + ".demonstration",
                  "more than " + std::to_string(limits_.max_demonstrations) + " demonstrations");
            }
            assembled.emplace_back();
            assembled.back().set_name(chunk.name());
            *assembled.back().mutable_channels() = chunk.channels();
          } else if (d + 1 != assembled.size()) {
            throw InputError(at + ".demonstration",
                             "is " + std::to_string(d) + "; expected " +
                                 std::to_string(assembled.size() - (assembled.empty() ? 0 : 1)) +
                                 " or " + std::to_string(assembled.size()) + " (in order)");
          } else if (chunk.channels_size() > 0 || !chunk.name().empty()) {
            throw InputError(at,
                             "name and channels belong only on the first chunk of a demonstration");
          }
          samples += static_cast<std::size_t>(chunk.samples_size());
          if (samples > limits_.max_samples) {
            throw LimitError(at + ".samples", "more than " + std::to_string(limits_.max_samples) +
                                                  " samples in all");
          }
          for (v1::DemonstrationSample& sample : *chunk.mutable_samples()) {
            *assembled.back().add_samples() = std::move(sample);
          }
          if (context->IsCancelled()) throw CancelledError("upload cancelled");
        }
        std::vector<Demonstration> demonstrations;
        for (std::size_t i = 0; i < assembled.size(); ++i) {
          demonstrations.push_back(
              convert::from_proto(assembled[i], "demonstrations[" + std::to_string(i) + "]"));
        }
        *reply = fit(demonstrations, options);
        record.details += " skill=" + reply->id();
        record.reply_bytes = reply->ByteSizeLong();
      });
}

grpc::Status PlannerService::PlanSearch(grpc::ServerContext* context,
                                        const v1::PlanRequest* request, v1::SearchPlan* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("PlanSearch", rpc::CallClass::kPlanning, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        if (!request->has_skill())
          throw InputError("skill", "is missing: send the skill that `fit` returned");
        const learn::Skill skill = convert::from_proto(request->skill(), "skill");
        record.details += " skill=" + skill.id;
        const plan::PlanRequest plan_request = convert::from_proto(request->options(), "options");
        plan::SearchPlan plan;
        try {
          plan = plan::make_plan(skill, plan_request, cancellation_of(context));
        } catch (const InputError& e) {
          convert::rethrow_with_path_prefix(e, "options");
        }
        *reply = convert::to_proto(plan);
        record.details += " plan=" + reply->id();
        record.reply_bytes = reply->ByteSizeLong();
      });
}

grpc::Status PlannerService::ScorePlan(grpc::ServerContext* context,
                                       const v1::ScoreRequest* request, v1::ScoreReply* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("ScorePlan", rpc::CallClass::kPlanning, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        if (!request->has_skill()) throw InputError("skill", "is missing");
        const learn::Skill skill = convert::from_proto(request->skill(), "skill");
        record.details += " skill=" + skill.id;
        plan::TimedTrajectory trajectory;
        switch (request->trajectory_case()) {
          case v1::ScoreRequest::kPlan: {
            const plan::SearchPlan plan = convert::from_proto(request->plan(), "plan");
            if (plan.motion != skill.motion) {
              throw InputError("plan.motion", "is " + join_channel_names(plan.motion) +
                                                  "; the skill's is " +
                                                  join_channel_names(skill.motion));
            }
            record.details += " plan=" + plan.id;
            trajectory = {plan.t, plan.pose};
            break;
          }
          case v1::ScoreRequest::kDemonstration:
            trajectory = plan::demonstration_trajectory(
                skill, convert::from_proto(request->demonstration(), "demonstration"));
            break;
          default:
            throw InputError("trajectory", "is missing: send a plan or a demonstration");
        }
        const plan::TrajectoryScore score =
            plan::score_trajectory(skill, trajectory.t, trajectory.pose,
                                   static_cast<int>(std::min(request->coefficients(), 1000u)));
        reply->set_ergodic_metric(score.ergodic_metric);
        reply->set_coefficients(static_cast<std::uint32_t>(score.coefficients));
        reply->set_duration(score.duration);
        reply->set_path_length(score.path_length);
        record.reply_bytes = reply->ByteSizeLong();
      });
}

grpc::Status PlannerService::RefineSkill(grpc::ServerContext* context,
                                         const v1::RefineRequest* request, v1::Skill* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("RefineSkill", rpc::CallClass::kPlanning, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        *reply = convert::refine(*request);
        record.details += " parent=" + reply->lineage().parent_id() + " skill=" + reply->id() +
                          " found=" + std::to_string(reply->lineage().evidence().found_positions());
        record.reply_bytes = reply->ByteSizeLong();
      });
}

}  // namespace seek::server
