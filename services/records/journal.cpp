#include "services/records/journal.h"

#include <fcntl.h>
#include <google/protobuf/util/json_util.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace seek::records {
namespace {

bool parse_line(const std::string& line, v1::JournalEntry* entry) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;  // newer agents may add fields
  return google::protobuf::util::JsonStringToMessage(line, entry, options).ok() &&
         entry->entry_case() != v1::JournalEntry::ENTRY_NOT_SET;
}

// The complete entries and the byte length they span (a torn tail is not counted).
std::vector<v1::JournalEntry> scan(const std::string& path, std::size_t* good_bytes,
                                   std::size_t* total_bytes) {
  std::vector<v1::JournalEntry> entries;
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  *total_bytes = text.size();
  *good_bytes = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) break;  // no newline: torn
    v1::JournalEntry entry;
    if (!parse_line(text.substr(start, end - start), &entry)) break;  // garbled: torn from here
    entries.push_back(std::move(entry));
    start = end + 1;
    *good_bytes = start;
  }
  return entries;
}

}  // namespace

std::vector<v1::JournalEntry> read_journal(const std::string& path) {
  if (!std::filesystem::exists(path)) return {};
  std::size_t good = 0, total = 0;
  return scan(path, &good, &total);
}

Journal::Journal(const std::string& path) : path_(path) {
  const std::filesystem::path file(path);
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (ec)
    throw std::runtime_error("cannot create the journal's folder " + file.parent_path().string() +
                             ": " + ec.message());
  std::size_t good = 0, total = 0;
  if (std::filesystem::exists(file)) {
    for (const v1::JournalEntry& e : scan(path, &good, &total)) {
      if (e.has_begin()) begins_.push_back(e.begin());
      if (e.has_outcome()) outcomes_.insert(e.outcome().trial_id());
    }
  }
  fd_ = open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot open the journal " + path + ": " + std::strerror(errno));
  if (total > good) {
    // Cut the torn tail so that the next line starts clean.
    torn_bytes_ = total - good;
    if (ftruncate(fd_, static_cast<off_t>(good)) != 0) {
      throw std::runtime_error("cannot repair the journal " + path + ": " + std::strerror(errno));
    }
  }
  if (lseek(fd_, 0, SEEK_END) < 0 || fsync(fd_) != 0) {
    throw std::runtime_error("cannot use the journal " + path + ": " + std::strerror(errno));
  }
  // The file's name must survive a crash too.
  const int dir =
      open(file.has_parent_path() ? file.parent_path().c_str() : ".", O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {
    fsync(dir);
    close(dir);
  }
}

Journal::~Journal() {
  if (fd_ >= 0) close(fd_);
}

bool Journal::append(const v1::JournalEntry& entry) {
  if (entry.has_outcome() && has_outcome(entry.outcome().trial_id())) return false;
  std::string line;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(entry, &line, options).ok()) {
    throw std::runtime_error("cannot encode a journal entry");
  }
  line += '\n';
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = write(fd_, line.data() + written, line.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write the journal " + path_ + ": " + std::strerror(errno));
    }
    written += static_cast<std::size_t>(n);
  }
  if (fsync(fd_) != 0)
    throw std::runtime_error("cannot fsync the journal " + path_ + ": " + std::strerror(errno));
  if (entry.has_begin()) begins_.push_back(entry.begin());
  if (entry.has_outcome()) outcomes_.insert(entry.outcome().trial_id());
  return true;
}

std::vector<v1::TrialBegin> Journal::unfinished() const {
  std::vector<v1::TrialBegin> out;
  for (const v1::TrialBegin& b : begins_) {
    if (!has_outcome(b.trial_id())) out.push_back(b);
  }
  return out;
}

}  // namespace seek::records
