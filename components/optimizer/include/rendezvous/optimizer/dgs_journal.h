// What a Distributed Gauss-Seidel robot received, persisted as it arrives, so that a robot
// process killed mid-run and started again rebuilds exactly the state it had: DgsNode is a
// deterministic function of the messages it was given (whatever their order), so replaying
// them and stepping once redoes every round it had done, bit for bit. The neighbours resend
// what it missed while it was down (DgsNode::Republish). DDS-free.
//
// File format (little-endian): the 8-byte magic "RDVJRNL1", then records: u8 kind (1 iterate,
// 2 status), u32 payload bytes, payload. A torn last record (the process died while writing
// it) is dropped: that message was never given to the node.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "rendezvous/optimizer/dgs_node.h"

namespace rendezvous::optimizer {

struct DgsJournalEntry {
  bool is_status = false;
  SeparatorMessage iterate;  ///< !is_status
  DgsStatusMessage status;   ///< is_status
};

struct DgsJournalContents {
  std::vector<DgsJournalEntry> entries;  ///< in the order they were received
  size_t iterates = 0, statuses = 0;
  bool torn_tail = false;  ///< the last record was incomplete and was dropped
  size_t valid_bytes = 0;  ///< the file's length up to the last whole record
};

class DgsJournal {
 public:
  /// Reads what `path` holds (recovered()), cuts a torn last record off, and opens it for
  /// appending (creating it with its magic when missing or empty). Throws IoError
  /// naming the file.
  explicit DgsJournal(const std::string& path);
  ~DgsJournal();
  DgsJournal(const DgsJournal&) = delete;
  DgsJournal& operator=(const DgsJournal&) = delete;

  void Append(const SeparatorMessage& m);
  void Append(const DgsStatusMessage& m);
  /// Hands what was appended to the kernel (survives the process being killed).
  void Flush();
  /// What the file held when it was opened: the messages of an earlier life of this process.
  const DgsJournalContents& recovered() const { return recovered_; }

  /// Reads a journal; a missing or empty file gives nothing. Throws IoError naming the file
  /// and byte offset for a wrong magic, an unknown record kind or a malformed payload.
  static DgsJournalContents Read(const std::string& path);

 private:
  void Write(uint8_t kind, const std::vector<uint8_t>& payload);
  std::string path_;
  std::FILE* file_ = nullptr;
  DgsJournalContents recovered_;
};

/// Gives `node` (new, built like the one that wrote the journal) the journalled messages in
/// their order, stepping it after each (a message is taken only while its round is near, as it
/// was the first time) and until it can do no more; returns what those steps published, to
/// send again.
DgsOutbox ReplayJournal(const DgsJournalContents& journal, DgsNode* node);

}  // namespace rendezvous::optimizer
