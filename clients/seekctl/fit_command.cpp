// seekctl fit: demonstrations (CSV) -> skill (JSON), with a human summary.

#include <cstdio>
#include <memory>

#include "clients/seekctl/commands.h"
#include "clients/seekctl/remote.h"
#include "clients/seekctl/skill_summary.h"
#include "seek/v1/planner.grpc.pb.h"
#include "services/base/files.h"
#include "services/demonstration/demonstration_csv.h"
#include "services/planner/convert/fit_convert.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/skill_convert.h"
#include "services/planner/learn/fit_skill.h"

namespace seek::cli {
namespace {

struct FitArguments {
  std::vector<std::string> demonstrations;
  std::string motion = "x,y";
  std::string wrench;
  std::string components = "1";
  int max_components = 5;
  int dynamics_components = 1;
  double rotation_length_scale = 0.01;
  double resample_period = 0;
  int restarts = 3;
  std::uint64_t seed = 0;
  std::string output;
  bool quiet = false;
  RemoteOptions remote;
};

// Requests above this go as an UploadDemonstrations stream (gRPC's default limit is 4 MiB).
constexpr std::size_t kUnaryRequestBytes = 3 << 20;
constexpr int kSamplesPerChunk = 20000;

v1::Skill fit_remotely(const std::vector<Demonstration>& demonstrations,
                       const learn::FitOptions& options, const RemoteOptions& remote) {
  v1::FitSkillRequest request;
  for (const Demonstration& demo : demonstrations)
    *request.add_demonstrations() = convert::to_proto(demo);
  *request.mutable_options() = convert::to_proto(options);
  if (request.ByteSizeLong() <= kUnaryRequestBytes) {
    return call<v1::Planner>(remote, &v1::Planner::Stub::FitSkill, request, "FitSkill");
  }
  // Stream: the options first, then every demonstration in chunks of samples.
  const auto stub = v1::Planner::NewStub(open_channel(remote));
  grpc::ClientContext context;
  set_deadline(context, remote);
  v1::Skill skill;
  const auto writer = stub->UploadDemonstrations(&context, &skill);
  bool first = true;
  for (int d = 0; d < request.demonstrations_size(); ++d) {
    const v1::Demonstration& demo = request.demonstrations(d);
    for (int begin = 0; begin < std::max(1, demo.samples_size()); begin += kSamplesPerChunk) {
      v1::DemonstrationChunk chunk;
      if (first) *chunk.mutable_options() = request.options();
      first = false;
      chunk.set_demonstration(static_cast<std::uint32_t>(d));
      if (begin == 0) {
        chunk.set_name(demo.name());
        *chunk.mutable_channels() = demo.channels();
      }
      for (int i = begin; i < std::min(demo.samples_size(), begin + kSamplesPerChunk); ++i) {
        *chunk.add_samples() = demo.samples(i);
      }
      if (!writer->Write(chunk)) break;  // the server ended the call; Finish says why
    }
  }
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  if (!status.ok()) throw_status(status, remote, "UploadDemonstrations");
  return skill;
}

void run_fit(const FitArguments& args) {
  learn::FitOptions options;
  options.motion = parse_channel_list(args.motion, true, "--motion");
  options.wrench = parse_channel_list(args.wrench, false, "--wrench");
  options.rotation_length_scale = args.rotation_length_scale;
  options.settings.components = learn::ComponentCount::parse(args.components, "--components");
  options.settings.components.max_count = args.max_components;
  options.settings.dynamics_components = args.dynamics_components;
  options.settings.resample_period = args.resample_period;
  options.settings.em_restarts = args.restarts;
  options.settings.seed = args.seed;

  std::vector<Demonstration> demonstrations;
  for (const std::string& path : args.demonstrations) {
    demonstrations.push_back(parse_demonstration_csv(read_text_file(path), path));
  }
  v1::Skill message;
  learn::Skill skill;
  if (args.remote.remote()) {
    message = fit_remotely(demonstrations, options, args.remote);
    skill = convert::from_proto(message, "skill");
  } else {
    skill = learn::fit_skill(demonstrations, options);
    message = convert::to_proto(skill);
    skill.id = message.id();
  }
  if (!args.output.empty()) write_text_file(args.output, convert::to_json(message));
  if (!args.quiet) std::fputs(format_skill_summary(skill).c_str(), stdout);
  if (!args.quiet && !args.output.empty())
    std::fprintf(stdout, "\nwrote %s\n", args.output.c_str());
}

}  // namespace

void add_fit_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<FitArguments>();
  CLI::App* fit = app.add_subcommand(
      "fit", "Fit a skill (exploration distribution, dynamics, timing) from demonstration CSVs.");
  fit->add_option("demonstrations", args->demonstrations,
                  "Demonstration CSV files: a header row naming t plus any of x y z rx ry rz "
                  "(m, rad) and fx fy fz tx ty tz (N, Nm)")
      ->required();
  fit->add_option("--motion", args->motion,
                  "Search coordinates, comma-separated (paper: x,y for 2-D, x,y,rz for 3-D)")
      ->capture_default_str();
  fit->add_option("--wrench", args->wrench,
                  "Wrench components of the feed-forward dynamics model, e.g. fx,fy; empty for "
                  "none");
  fit->add_option("--components", args->components,
                  "Gaussian components of the exploration distribution: a count, or auto (BIC)")
      ->capture_default_str();
  fit->add_option("--max-components", args->max_components, "Largest K that auto tries")
      ->capture_default_str();
  fit->add_option("--dynamics-components", args->dynamics_components,
                  "Gaussian components of the dynamics model (GMR when > 1)")
      ->capture_default_str();
  fit->add_option("--rotation-length-scale", args->rotation_length_scale,
                  "Metres per radian when distances mix translation and rotation")
      ->capture_default_str();
  fit->add_option("--resample-period", args->resample_period,
                  "Resample every demonstration to this period (s); 0 resamples only "
                  "irregular ones, at their median period")
      ->capture_default_str();
  fit->add_option("--restarts", args->restarts, "EM restarts (k-means++ initialisations)")
      ->capture_default_str();
  fit->add_option("--seed", args->seed, "Seed of the EM initialisation")->capture_default_str();
  fit->add_option("-o,--output", args->output, "Write the skill as JSON (protobuf mapping) here");
  fit->add_flag("-q,--quiet", args->quiet, "Do not print the summary");
  add_remote_options(fit, args->remote);
  fit->callback([&run, args] { run = [args] { run_fit(*args); }; });
}

}  // namespace seek::cli
