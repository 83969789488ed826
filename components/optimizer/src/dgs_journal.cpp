#include "rendezvous/optimizer/dgs_journal.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {
namespace {

constexpr char kJournalMagic[8] = {'R', 'D', 'V', 'J', 'R', 'N', 'L', '1'};
constexpr uint8_t kIterateRecord = 1, kStatusRecord = 2;
// Far above any real message (a separator set of a million poses), far below a hostile length
// that would exhaust memory.
constexpr uint32_t kMaxRecordBytes = 1u << 28;

class JournalWriter {
 public:
  template <class T>
  void Put(T v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  template <class T>
  void PutVector(const std::vector<T>& v) {
    Put<uint32_t>(static_cast<uint32_t>(v.size()));
    for (const T& x : v) Put<T>(x);
  }
  std::vector<uint8_t> bytes;
};

class JournalReader {
 public:
  JournalReader(const uint8_t* data, size_t size, std::string where)
      : data_(data), size_(size), where_(std::move(where)) {}
  template <class T>
  T Get(const char* field) {
    if (size_ - at_ < sizeof(T)) Fail(std::string(field) + " runs past the record");
    T v;
    std::memcpy(&v, data_ + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> GetVector(const char* field) {
    const uint32_t n = Get<uint32_t>(field);
    if (n > (size_ - at_) / sizeof(T)) Fail(std::string(field) + " count runs past the record");
    std::vector<T> v(n);
    for (uint32_t i = 0; i < n; ++i) v[i] = Get<T>(field);
    return v;
  }
  void End() {
    if (at_ != size_) Fail("bytes left over after the record's fields");
  }
  [[noreturn]] void Fail(const std::string& why) const { throw IoError(where_ + ": " + why); }

 private:
  const uint8_t* data_;
  size_t size_, at_ = 0;
  std::string where_;
};

DgsStage StageOf(JournalReader* r) {
  const uint8_t s = r->Get<uint8_t>("stage");
  if (s > static_cast<uint8_t>(DgsStage::kRefine)) r->Fail("unknown stage " + std::to_string(s));
  return static_cast<DgsStage>(s);
}

}  // namespace

DgsJournal::DgsJournal(const std::string& path) : path_(path), recovered_(Read(path)) {
  std::error_code ec;
  const bool fresh =
      !std::filesystem::exists(path, ec) || std::filesystem::file_size(path, ec) == 0;
  if (recovered_.torn_tail) {
    std::filesystem::resize_file(path, recovered_.valid_bytes, ec);
    if (ec) throw IoError(path + ": cannot cut the journal's torn last record: " + ec.message());
  }
  file_ = std::fopen(path.c_str(), "ab");
  if (file_ == nullptr) throw IoError(path + ": cannot open the journal for appending");
  if (fresh) {
    std::fwrite(kJournalMagic, 1, sizeof(kJournalMagic), file_);
    Flush();
  }
}

DgsJournal::~DgsJournal() {
  if (file_ != nullptr) std::fclose(file_);
}

void DgsJournal::Write(uint8_t kind, const std::vector<uint8_t>& payload) {
  const uint32_t n = static_cast<uint32_t>(payload.size());
  if (std::fwrite(&kind, 1, 1, file_) != 1 || std::fwrite(&n, sizeof(n), 1, file_) != 1 ||
      (n > 0 && std::fwrite(payload.data(), 1, n, file_) != n)) {
    throw IoError(path_ + ": cannot append to the journal");
  }
}

void DgsJournal::Append(const SeparatorMessage& m) {
  JournalWriter w;
  w.Put<uint32_t>(m.from_robot);
  w.Put<uint32_t>(m.to_robot);
  w.Put<uint8_t>(static_cast<uint8_t>(m.stage));
  w.Put<uint32_t>(m.iteration);
  w.Put<uint8_t>(static_cast<uint8_t>((m.initialized ? 1 : 0) | (m.converged ? 2 : 0)));
  w.PutVector(m.indices);
  w.PutVector(m.values);
  Write(kIterateRecord, w.bytes);
}

void DgsJournal::Append(const DgsStatusMessage& m) {
  JournalWriter w;
  w.Put<uint32_t>(m.robot);
  w.Put<uint8_t>(static_cast<uint8_t>(m.stage));
  w.Put<uint32_t>(m.round);
  w.Put<uint8_t>(m.converged ? 1 : 0);
  w.Put<double>(m.change);
  w.PutVector(m.values);
  Write(kStatusRecord, w.bytes);
}

void DgsJournal::Flush() {
  if (std::fflush(file_) != 0) throw IoError(path_ + ": cannot write the journal");
}

DgsJournalContents DgsJournal::Read(const std::string& path) {
  DgsJournalContents out;
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (bytes.empty()) return out;
  if (bytes.size() < sizeof(kJournalMagic) ||
      std::memcmp(bytes.data(), kJournalMagic, sizeof(kJournalMagic)) != 0) {
    throw IoError(path + ": offset 0: not a rendezvous DGS journal (wrong magic)");
  }
  size_t at = sizeof(kJournalMagic);
  out.valid_bytes = at;
  while (at < bytes.size()) {
    const std::string where = path + ": offset " + std::to_string(at);
    if (bytes.size() - at < 5) {
      out.torn_tail = true;
      break;
    }
    const uint8_t kind = bytes[at];
    uint32_t n;
    std::memcpy(&n, bytes.data() + at + 1, sizeof(n));
    if (kind != kIterateRecord && kind != kStatusRecord) {
      throw IoError(where + ": unknown record kind " + std::to_string(kind));
    }
    if (n > kMaxRecordBytes) throw IoError(where + ": record of " + std::to_string(n) + " bytes");
    if (bytes.size() - at - 5 < n) {
      out.torn_tail = true;
      break;
    }
    JournalReader r(bytes.data() + at + 5, n, where);
    if (kind == kIterateRecord) {
      SeparatorMessage m;
      m.from_robot = r.Get<uint32_t>("from_robot");
      m.to_robot = r.Get<uint32_t>("to_robot");
      m.stage = StageOf(&r);
      m.iteration = r.Get<uint32_t>("iteration");
      const uint8_t flags = r.Get<uint8_t>("flags");
      if (flags > 3) r.Fail("unknown flags " + std::to_string(flags));
      m.initialized = (flags & 1) != 0;
      m.converged = (flags & 2) != 0;
      m.indices = r.GetVector<uint32_t>("indices");
      m.values = r.GetVector<double>("values");
      r.End();
      DgsJournalEntry e;
      e.iterate = std::move(m);
      out.entries.push_back(std::move(e));
      ++out.iterates;
    } else {
      DgsStatusMessage m;
      m.robot = r.Get<uint32_t>("robot");
      m.stage = StageOf(&r);
      m.round = r.Get<uint32_t>("round");
      const uint8_t converged = r.Get<uint8_t>("converged");
      if (converged > 1) r.Fail("converged is " + std::to_string(converged));
      m.converged = converged == 1;
      m.change = r.Get<double>("change");
      m.values = r.GetVector<double>("values");
      r.End();
      DgsJournalEntry e;
      e.is_status = true;
      e.status = std::move(m);
      out.entries.push_back(std::move(e));
      ++out.statuses;
    }
    at += 5 + n;
    out.valid_bytes = at;
  }
  return out;
}

DgsOutbox ReplayJournal(const DgsJournalContents& journal, DgsNode* node) {
  DgsOutbox out;
  auto step_all = [&] {
    while (!node->done()) {
      const DgsOutbox box = node->Step();
      if (box.empty()) break;
      out.iterates.insert(out.iterates.end(), box.iterates.begin(), box.iterates.end());
      out.statuses.insert(out.statuses.end(), box.statuses.begin(), box.statuses.end());
    }
  };
  for (const DgsJournalEntry& e : journal.entries) {
    if (e.is_status)
      node->Receive(e.status);
    else
      node->Receive(e.iterate);
    step_all();
  }
  step_all();
  return out;
}

}  // namespace rendezvous::optimizer
