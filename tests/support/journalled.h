#pragma once
// What agents journalled: the fleet tests compare it with what the aggregators stored.

#include <filesystem>
#include <set>
#include <string>

#include "services/records/journal.h"

namespace seek::testing {

// Every outcome's trial id in the folder's *.journal files, as often as it was journalled.
inline std::multiset<std::string> journalled_trial_ids(const std::string& folder) {
  std::multiset<std::string> ids;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".journal") continue;
    for (const v1::JournalEntry& e : records::read_journal(entry.path().string())) {
      if (e.has_outcome()) ids.insert(e.outcome().trial_id());
    }
  }
  return ids;
}

}  // namespace seek::testing
