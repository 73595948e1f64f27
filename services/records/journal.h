#pragma once
// The outcome journal: append-only JSON lines of seek.v1.JournalEntry, each fsynced before
// append() returns. A trial's begin is written when it starts and its outcome when it ends, so
// an agent killed mid-trial finds the begin without an outcome at its next start and records
// the trial as interrupted: every trial begun gets exactly one outcome. A line torn by a crash
// (no newline, or not an entry) is cut off on open; outcomes are idempotent on the trial id.
//
// Not real-time: the agent writes it from its event thread.

#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "seek/v1/agent.pb.h"

namespace seek::records {

class Journal {
 public:
  // Opens (creating it and its folder) and recovers. Throws std::runtime_error naming the file.
  explicit Journal(const std::string& path);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Appends and fsyncs. An outcome whose trial id is already recorded is skipped (false).
  bool append(const v1::JournalEntry& entry);
  bool has_outcome(const std::string& trial_id) const { return outcomes_.count(trial_id) > 0; }
  // Trials begun whose outcome is missing (the agent died during them).
  std::vector<v1::TrialBegin> unfinished() const;
  const std::string& path() const { return path_; }
  std::size_t torn_bytes_dropped() const { return torn_bytes_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<v1::TrialBegin> begins_;
  std::unordered_set<std::string> outcomes_;
  std::size_t torn_bytes_ = 0;
};

// "robot/campaign/trial": a trial's name for good, the key of journals and the aggregate.
inline std::string trial_id(const std::string& robot, std::int64_t campaign, int trial) {
  return robot + "/" + std::to_string(campaign) + "/" + std::to_string(trial);
}

// Every complete entry of a journal, in order (for publishing and tests). Throws if unreadable.
std::vector<v1::JournalEntry> read_journal(const std::string& path);

}  // namespace seek::records
