// seekctl refine and seekctl skills: the fleet's skill versions, learned from its outcomes and
// kept in seek-aggregator's registry, which signs each one it serves (skills verify checks a
// file as a robot would).

#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>

#include "clients/seekctl/aggregator_options.h"
#include "clients/seekctl/commands.h"
#include "clients/seekctl/documents.h"
#include "clients/seekctl/tables.h"
#include "seek/v1/aggregator.grpc.pb.h"
#include "seek/v1/planner.grpc.pb.h"
#include "services/base/error.h"
#include "services/base/files.h"
#include "services/base/number_format.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/refine_convert.h"
#include "services/planner/convert/skill_convert.h"
#include "services/telemetry/skill_signature.h"

namespace seek::cli {
namespace {

// "x 1.2 ± 3.4 mm": the exploration's mean and standard deviation per motion coordinate.
std::string spread(const v1::Skill& message) {
  const learn::Skill skill = convert::from_proto(message, "skill");
  const Eigen::VectorXd mean = skill.exploration.mixture.mean();
  const Eigen::MatrixXd covariance = skill.exploration.mixture.covariance();
  std::string out;
  for (std::size_t j = 0; j < skill.motion.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    const bool rotation = message.motion_units(static_cast<int>(j)) == "rad";
    const double scale = rotation ? 180 / 3.141592653589793 : 1000;
    if (!out.empty()) out += ", ";
    out += std::string(channel_name(skill.motion[j])) + " " + format_fixed(scale * mean[i], 1) +
           " ± " + format_fixed(scale * std::sqrt(std::max(0.0, covariance(i, i))), 1) +
           (rotation ? " deg" : " mm");
  }
  return out;
}

// ISO 8601 UTC of a unix time.
std::string utc(double unix_s) {
  const auto t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

v1::Skill newest_version(const RemoteOptions& registry, const std::string& family) {
  v1::GetSkillRequest request;
  request.set_family(family);
  return call<v1::Aggregator>(registry, &v1::Aggregator::Stub::GetSkill, request, "GetSkill");
}

struct RefineArguments {
  RemoteOptions aggregator = aggregator_remote();
  RemoteOptions planner;
  std::string family, skill, output;
  v1::TrialFilter filter;
  v1::RefineOptions options;
  std::uint32_t limit = 1000;
  bool publish = false;
  std::string catch_map;
  double catch_force = 10, catch_stiffness = 300;  // seek-agent's default press and cross spring
  bool catch_feed_forward = true;
};

// The family's versions that `outcomes` ran with, from the registry (a miss is regenerated
// from its own version).
void add_tried_skills(const RemoteOptions& registry, const std::string& family,
                      v1::RefineRequest& request) {
  v1::ListSkillsRequest list;
  list.set_family(family);
  const v1::ListSkillsReply versions =
      call<v1::Aggregator>(registry, &v1::Aggregator::Stub::ListSkills, list, "ListSkills");
  for (const v1::SkillVersion& v : versions.versions()) {
    if (v.skill_id() == request.skill().id()) continue;
    bool ran = false;
    for (const v1::TrialRecord& r : request.outcomes()) ran = ran || r.skill_id() == v.skill_id();
    if (!ran) continue;
    v1::GetSkillRequest get;
    get.set_family(family);
    get.set_version(v.version());
    *request.add_tried_skills() =
        call<v1::Aggregator>(registry, &v1::Aggregator::Stub::GetSkill, get, "GetSkill");
  }
}

void run_refine(RefineArguments& args) {
  v1::RefineRequest request;
  if (!args.skill.empty()) {
    request.set_allocated_skill(new v1::Skill(load_skill(args.skill).message));
  } else {
    *request.mutable_skill() = newest_version(args.aggregator, args.family);
  }
  v1::ListTrialsRequest list;
  *list.mutable_filter() = args.filter;
  if (list.filter().skill_family().empty() && !args.family.empty())
    list.mutable_filter()->set_skill_family(args.family);
  list.set_limit(args.limit);
  const v1::ListTrialsReply trials =
      call<v1::Aggregator>(args.aggregator, &v1::Aggregator::Stub::ListTrials, list, "ListTrials");
  *request.mutable_outcomes() = trials.trials();
  *request.mutable_options() = args.options;
  if (request.options().family().empty()) request.mutable_options()->set_family(args.family);
  if (!args.catch_map.empty()) {
    *request.mutable_options()->mutable_detection() =
        convert::to_proto(plan::DetectionModel::from_catch_map(
            read_text_file(args.catch_map), args.catch_map, args.catch_force, args.catch_stiffness,
            args.catch_feed_forward));
    add_tried_skills(args.aggregator, args.family, request);
  }

  v1::Skill refined;
  if (args.planner.remote()) {
    refined =
        call<v1::Planner>(args.planner, &v1::Planner::Stub::RefineSkill, request, "RefineSkill");
  } else {
    refined = convert::refine(request);
  }
  const v1::Evidence& e = refined.lineage().evidence();
  std::fprintf(stderr,
               "%s generation %u from %u outcomes (%u found positions, %u misses, weight %.1f; "
               "prior %.1f, half-life %.0f)\n  before: %s\n  after:  %s\n",
               refined.id().c_str(), refined.lineage().generation(), e.outcomes(),
               e.found_positions(), e.misses(), e.weight(), e.prior_strength(), e.half_life(),
               spread(request.skill()).c_str(), spread(refined).c_str());
  if (!args.output.empty()) {
    write_text_file(args.output, convert::to_json(refined) + "\n");
    std::fprintf(stderr, "wrote %s\n", args.output.c_str());
  }
  if (args.publish) {
    v1::PublishSkillRequest publish;
    *publish.mutable_skill() = refined;
    const v1::SkillVersion v = call<v1::Aggregator>(
        args.aggregator, &v1::Aggregator::Stub::PublishSkill, publish, "PublishSkill");
    std::printf("%s version %u: %s\n", v.family().c_str(), v.version(), v.skill_id().c_str());
  } else if (args.output.empty()) {
    std::printf("%s\n", convert::to_json(refined).c_str());
  }
}

struct SkillsArguments {
  RemoteOptions aggregator = aggregator_remote();
  std::string family, file, output, format = "table", credentials;
  std::uint32_t version = 0;
};

void run_list(const SkillsArguments& args) {
  v1::ListSkillsRequest request;
  request.set_family(args.family);
  const v1::ListSkillsReply reply = call<v1::Aggregator>(
      args.aggregator, &v1::Aggregator::Stub::ListSkills, request, "ListSkills");
  if (args.format == "json") {
    std::printf("%s\n", convert::to_json(reply).c_str());
    return;
  }
  Table table;
  table.header({"family", "version", "skill", "parent", "outcomes", "found", "misses", "weight",
                "prior", "half-life", "published"});
  for (const v1::SkillVersion& v : reply.versions()) {
    const v1::Evidence& e = v.evidence();
    const bool refined = !v.parent_id().empty();
    table.row({v.family(), std::to_string(v.version()), v.skill_id(),
               refined ? v.parent_id() : "- (demonstrations)",
               refined ? std::to_string(e.outcomes()) : "-",
               refined ? std::to_string(e.found_positions()) : "-",
               refined ? std::to_string(e.misses()) : "-",
               refined ? format_fixed(e.weight(), 1) : "-",
               refined ? format_fixed(e.prior_strength(), 1) : "-",
               refined ? format_fixed(e.half_life(), 0) : "-", utc(v.published_at())});
  }
  std::printf("%s", args.format == "csv" ? table.csv().c_str() : table.text().c_str());
  if (args.format == "table") std::printf("%d versions\n", reply.versions_size());
}

void run_publish(const SkillsArguments& args) {
  v1::PublishSkillRequest request;
  *request.mutable_skill() = load_skill(args.file).message;
  request.set_family(args.family);
  const v1::SkillVersion v = call<v1::Aggregator>(
      args.aggregator, &v1::Aggregator::Stub::PublishSkill, request, "PublishSkill");
  std::printf("%s version %u: %s\n", v.family().c_str(), v.version(), v.skill_id().c_str());
}

void run_get(const SkillsArguments& args) {
  v1::GetSkillRequest request;
  request.set_family(args.family);
  request.set_version(args.version);
  const v1::Skill skill =
      call<v1::Aggregator>(args.aggregator, &v1::Aggregator::Stub::GetSkill, request, "GetSkill");
  if (args.output.empty()) {
    std::printf("%s\n", convert::to_json(skill).c_str());
  } else {
    write_text_file(args.output, convert::to_json(skill) + "\n");
    std::fprintf(stderr, "wrote %s (%s)\n", args.output.c_str(), skill.id().c_str());
  }
}

// Whether a skill file is one the fleet issued, as a robot of the fleet would check it.
void run_verify(const SkillsArguments& args) {
  v1::Skill message;
  convert::from_json(read_text_file(args.file), args.file, &message);
  telemetry::SkillVerifier verifier(args.credentials + "/identity_ca.pem",
                                    args.credentials + "/crl.pem");
  const telemetry::SkillCheck check = verifier.verify(message);
  if (check.verdict != telemetry::Verdict::kValid)
    throw InputError(args.file + ": signature", check.reason());
  const v1::SkillSignature& signature = message.signature();
  if (!args.family.empty() && signature.family() != args.family) {
    throw InputError(args.file + ": signature.family",
                     "is '" + signature.family() + "', not '" + args.family + "'");
  }
  const std::string id = load_skill(args.file).message.id();  // the content, as planners check it
  std::printf("%s: version %u of family %s, issued by %s at %s; skill %s\n", args.file.c_str(),
              signature.version(), signature.family().c_str(), check.signer.c_str(),
              utc(signature.signed_at()).c_str(), id.c_str());
}

}  // namespace

void add_refine_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<RefineArguments>();
  CLI::App* refine = app.add_subcommand(
      "refine",
      "A new version of a skill family from the fleet's outcomes: the demonstrations' exploration "
      "distribution\nupdated (Normal-Inverse-Wishart, services/planner/learn/refine.h) with the "
      "positions at which\ntrials found the hole, and with --catch-map where the trials that ran "
      "their plans out did not.\nOutcomes come from seek-aggregator (--server), the newest "
      "--limit of them.");
  refine
      ->add_option("--family", args->family,
                   "The skill family: its newest version is refined, its trials are the "
                   "evidence (seek-agent --skill-family)")
      ->required();
  refine
      ->add_option("--from", args->skill,
                   "Refine this skill file instead of the family's newest version")
      ->check(CLI::ExistingFile);
  add_trial_filter_options(refine, args->filter);
  refine->add_option("-n,--limit", args->limit, "Outcomes to use, newest first (at most 1000)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  auto* options = &args->options;
  refine
      ->add_option_function<double>(
          "--prior-strength", [options](double v) { options->set_prior_strength(v); },
          "The demonstrations' weight, in found positions (default 4)")
      ->check(kPositive);
  refine->add_option_function<double>(
      "--half-life", [options](double v) { options->set_half_life(v); },
      "Outcomes used (found positions and misses) after which one counts half, newest first "
      "(default 100; negative: never forget)");
  refine
      ->add_option("--catch-map", args->catch_map,
                   "Fold in the misses too: trials that ran their plans out, each first plan "
                   "regenerated from\nits version, options and seed, with this catch map "
                   "(seek-sim --catch-map) as the detection\nmodel. Without it only found "
                   "positions are data")
      ->check(CLI::ExistingFile);
  refine
      ->add_option("--catch-force", args->catch_force,
                   "N: the catch map's cells at the press nearest this (seek-agent's press)")
      ->check(kPositive)
      ->capture_default_str();
  refine
      ->add_option("--catch-stiffness", args->catch_stiffness,
                   "N/m: ... and at the cross stiffness nearest this (seek-agent's)")
      ->check(kPositive)
      ->capture_default_str();
  refine
      ->add_option("--catch-feed-forward", args->catch_feed_forward,
                   "... and measured with (1) or without (0) the feed-forward force "
                   "(docs/figures/catch-map-reflex.csv,\nthe catch of seek-agent's reflex, is "
                   "without)")
      ->capture_default_str();
  refine->add_option("-o,--output", args->output, "Write the new version here (skill JSON)");
  refine->add_flag("--publish", args->publish,
                   "Publish the new version to the registry: agents following the family "
                   "take it up before their next trial");
  add_aggregator_options(refine, args->aggregator);
  refine->add_option("--planner-server", args->planner.server,
                     "Refine at seek-planner HOST:PORT (RefineSkill) instead of in-process");
  refine->callback([&run, args] { run = [args] { run_refine(*args); }; });
}

void add_skills_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<SkillsArguments>();
  CLI::App* skills = app.add_subcommand(
      "skills",
      "The skill registry in seek-aggregator: each family's versions with the evidence behind "
      "each.\nWithout a subcommand, lists them.");
  skills->add_option("--family", args->family, "Only this family");
  skills->add_option("--format", args->format, "table, csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
  add_aggregator_options(skills, args->aggregator);
  skills->callback([&run, args, skills] {
    if (skills->get_subcommands().empty()) run = [args] { run_list(*args); };
  });

  CLI::App* publish = skills->add_subcommand(
      "publish", "Add a skill file to a family as its next version (idempotent).");
  publish->add_option("skill", args->file, "Skill JSON")->required()->check(CLI::ExistingFile);
  publish->add_option("--family", args->family,
                      "The family (a refined skill names its own in its lineage)");
  add_aggregator_options(publish, args->aggregator);
  publish->callback([&run, args] { run = [args] { run_publish(*args); }; });

  CLI::App* get = skills->add_subcommand("get", "A family's version as skill JSON.");
  get->add_option("--family", args->family, "The family")->required();
  get->add_option("--version", args->version, "Which version (default: the newest)");
  get->add_option("-o,--output", args->output, "Write it here instead of to stdout");
  add_aggregator_options(get, args->aggregator);
  get->callback([&run, args] { run = [args] { run_get(*args); }; });

  CLI::App* verify = skills->add_subcommand(
      "verify",
      "Check a skill file as a robot of a secure fleet does before it runs one: signed by an\n"
      "aggregator of the fleet (a registry serves every version signed), not changed since, the\n"
      "signer's certificate neither revoked nor expired. Exit 0 and the version it is; exit 2\n"
      "and why not (unsigned, tampered, unknown signer, revoked signer, expired signer).");
  verify->add_option("skill", args->file, "Skill JSON")->required()->check(CLI::ExistingFile);
  verify
      ->add_option("--fleet-credentials", args->credentials,
                   "A member folder of the fleet (deploy/pki/seek-pki): its identity_ca.pem and "
                   "crl.pem are what the signer is checked against")
      ->required()
      ->check(CLI::ExistingDirectory);
  verify->add_option("--family", args->family, "Also require it to be a version of this family");
  verify->callback([&run, args] { run = [args] { run_verify(*args); }; });
}

}  // namespace seek::cli
