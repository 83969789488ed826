// The point-cloud baseline of the object exchange, without DDS: a robot's map as voxel-filtered
// clouds in its odometry frame, cut into radio-sized chunks, paced to each link's rate, resumed
// after a link went down, and reassembled (checked) on the other side.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::cloud_exchange {

/// Floats per chunk: 113 points; the bound of CloudChunk_.xyz in idl/cloud_chunk.idl.
inline constexpr size_t kMaxFloatsPerChunk = 339;
inline constexpr size_t kMaxPointsPerChunk = kMaxFloatsPerChunk / 3;
/// Chunks one transfer may announce (a 113-million-point map): anything above is hostile.
inline constexpr uint32_t kMaxChunksPerTransfer = 1u << 20;

/// CDR size of a CloudChunk_ with `floats` floats: 4-byte encapsulation, six uint32, the
/// sequence length, the floats. At most 1392 bytes (kMaxFloatsPerChunk).
inline uint64_t ChunkSerializedBytes(size_t floats) {
  return 4 + 6 * 4 + 4 + 4 * static_cast<uint64_t>(floats);
}

/// The `cloud_exchange` YAML section.
struct ExchangeParams {
  double voxel_m = 0.05;  ///< voxel edge of the map filter, metres
  double horizon_s =
      0.25;  ///< hand the radio what the link carries until this far ahead, s (the clock step)

  bool IsValid(std::string* why) const;
  /// Reads voxel_m and horizon_s of `node` (other keys are the adapter's); throws ConfigError.
  static ExchangeParams FromParams(const ParamNode& node);
};

/// One CloudChunk_ as a plain struct (same fields).
struct Chunk {
  uint32_t robot_id = 0;  ///< sender
  uint32_t to_robot = 0;
  uint32_t transfer = 0;  ///< >= 1
  uint32_t index = 0;     ///< < total
  uint32_t total = 0;
  uint32_t total_points = 0;
  std::vector<float> xyz;  ///< sender's odometry frame, 3 floats per point, <= kMaxFloatsPerChunk
};

/// A rejected chunk; what() reads "CloudChunk_ from robot R (transfer T, index I): FIELD: reason".
class ChunkError : public Error {
 public:
  ChunkError(const Chunk& c, const std::string& field, const std::string& reason);
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// `points` cut into chunks of kMaxPointsPerChunk in order; an empty cloud is one empty chunk
/// (so that the addressee still learns the transfer is complete).
std::vector<Chunk> MakeChunks(uint32_t robot, uint32_t to_robot, uint32_t transfer,
                              const std::vector<Eigen::Vector3f>& points);

/// The sending side: one transfer per peer. At the first meeting with a peer it snapshots the
/// map (every keyframe's cloud at its current pose, voxel filtered) and then hands the radio,
/// at each Step, the chunks the link can carry by `horizon_s` ahead at the link's rate (the
/// radio queues per link at the same rate, so at most one step of chunks waits in its queue).
/// When the link goes down the radio drops its queue: the transfer rewinds to the first chunk
/// not yet across (modelled with the radio's own queue arithmetic) and resumes from there at
/// the next meeting; the receiver ignores duplicates. A completed transfer is not repeated:
/// each robot sends its map once to each robot it meets. Radio losses (radio.loss > 0) are not
/// retransmitted: such a transfer stays incomplete.
class CloudSender {
 public:
  struct Transfer {
    uint32_t id = 0;
    std::vector<Chunk> chunks;
    std::vector<double> done_s;  ///< modelled clock time each handed chunk has crossed
    size_t cursor = 0;           ///< next chunk to hand over
    bool up = false;
    double rate = 0.0;          ///< bytes per second of the link, 0: unlimited
    double free_at = 0.0;       ///< when the link is free again (the radio's queue)
    double last_step_s = -1.0;  ///< latest Step while up
    double first_up_s = -1.0;
    uint32_t points = 0;
    uint64_t bytes = 0;                            ///< serialized bytes of the whole transfer
    uint64_t handed_chunks = 0, handed_bytes = 0;  ///< resent chunks included
    uint64_t rewound_chunks = 0;                   ///< handed over again after a link went down
    bool AllAcross(double t) const {
      return cursor == chunks.size() && (done_s.empty() || done_s.back() <= t + 1e-9);
    }
  };

  CloudSender(uint32_t robot, const ExchangeParams& params);
  /// A keyframe's cloud (camera frame) and where the camera was: T_odom_camera.
  void AddKeyframe(uint64_t index, const Pose3& T_odom_camera,
                   std::vector<Eigen::Vector3f> points_camera);
  /// The map as it is now: every keyframe's cloud in the odometry frame, voxel filtered.
  std::vector<Eigen::Vector3f> Snapshot() const;
  void LinkUp(uint32_t peer, double t, double bytes_per_second);
  void LinkDown(uint32_t peer, double t);
  /// The chunks to hand the radio at clock time t, over all links up.
  std::vector<Chunk> Step(double t);
  const std::map<uint32_t, Transfer>& transfers() const { return transfers_; }
  size_t keyframes() const { return keyframes_.size(); }

 private:
  struct Keyframe {
    Pose3 T_odom_camera;
    std::vector<Eigen::Vector3f> points;
  };
  uint32_t robot_;
  ExchangeParams params_;
  std::map<uint64_t, Keyframe> keyframes_;
  std::map<uint32_t, Transfer> transfers_;  // by peer
  uint32_t next_transfer_id_ = 1;
};

/// The receiving side: reassembles each sender's latest transfer. Every chunk is checked; a
/// hostile one throws ChunkError and changes nothing.
class CloudReceiver {
 public:
  enum class Added { kNew, kDuplicate, kCompleted, kStale };
  struct Incoming {
    uint32_t transfer = 0, total = 0, total_points = 0;
    std::vector<std::vector<float>> pieces;  ///< by index
    std::vector<bool> have;
    uint32_t received = 0;  ///< distinct chunks of `transfer`
    uint64_t bytes = 0;     ///< every chunk that crossed, duplicates and stale ones included
    uint64_t chunks_in = 0, duplicates = 0, stale = 0;
    double first_up_s = -1.0;  ///< first link up with the sender
    double first_chunk_s = -1.0;
    double complete_s = -1.0;  ///< clock time the last missing chunk arrived; -1: incomplete
    bool complete() const { return complete_s >= 0; }
  };

  explicit CloudReceiver(uint32_t robot) : robot_(robot) {}
  void LinkUp(uint32_t peer, double t);
  /// A chunk that arrived at clock time t, `bytes` its serialized size. Throws ChunkError
  /// naming the field for a chunk that is not ours, out of range, oversized, non-finite or
  /// inconsistent with the transfer's earlier chunks.
  Added Add(const Chunk& c, uint64_t bytes, double t);
  const std::map<uint32_t, Incoming>& incoming() const { return incoming_; }
  /// The sender's reassembled cloud (its odometry frame); empty until complete.
  std::vector<Eigen::Vector3f> Cloud(uint32_t sender) const;

 private:
  uint32_t robot_;
  std::map<uint32_t, Incoming> incoming_;  // by sender
};

}  // namespace rendezvous::cloud_exchange
