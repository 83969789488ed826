#include "rendezvous/cloud_exchange/cloud_transfer.h"

#include <algorithm>
#include <cmath>

#include "rendezvous/cloud_exchange/voxel_filter.h"

namespace rendezvous::cloud_exchange {

bool ExchangeParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(voxel_m > 0 && std::isfinite(voxel_m))) return fail("voxel_m must be > 0");
  if (!(horizon_s > 0 && std::isfinite(horizon_s))) return fail("horizon_s must be > 0");
  return true;
}

ExchangeParams ExchangeParams::FromParams(const ParamNode& n) {
  ExchangeParams p;
  p.voxel_m = n.GetDouble("voxel_m", p.voxel_m);
  p.horizon_s = n.GetDouble("horizon_s", p.horizon_s);
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(why.substr(0, why.find(' '))), why);
  return p;
}

ChunkError::ChunkError(const Chunk& c, const std::string& field, const std::string& reason)
    : Error("CloudChunk_ from robot " + std::to_string(c.robot_id) + " (transfer " +
            std::to_string(c.transfer) + ", index " + std::to_string(c.index) + "): " + field +
            ": " + reason),
      field_(field) {}

std::vector<Chunk> MakeChunks(uint32_t robot, uint32_t to_robot, uint32_t transfer,
                              const std::vector<Eigen::Vector3f>& points) {
  const size_t total =
      std::max<size_t>(1, (points.size() + kMaxPointsPerChunk - 1) / kMaxPointsPerChunk);
  std::vector<Chunk> out(total);
  for (size_t i = 0; i < total; ++i) {
    Chunk& c = out[i];
    c.robot_id = robot;
    c.to_robot = to_robot;
    c.transfer = transfer;
    c.index = static_cast<uint32_t>(i);
    c.total = static_cast<uint32_t>(total);
    c.total_points = static_cast<uint32_t>(points.size());
    const size_t begin = i * kMaxPointsPerChunk,
                 end = std::min(points.size(), begin + kMaxPointsPerChunk);
    c.xyz.reserve(3 * (end - begin));
    for (size_t k = begin; k < end; ++k)
      c.xyz.insert(c.xyz.end(), points[k].data(), points[k].data() + 3);
  }
  return out;
}

// ---- Sender ----

CloudSender::CloudSender(uint32_t robot, const ExchangeParams& params)
    : robot_(robot), params_(params) {}

void CloudSender::AddKeyframe(uint64_t index, const Pose3& T_odom_camera,
                              std::vector<Eigen::Vector3f> points_camera) {
  keyframes_[index] = {T_odom_camera, std::move(points_camera)};
}

std::vector<Eigen::Vector3f> CloudSender::Snapshot() const {
  VoxelGrid grid(params_.voxel_m);
  for (const auto& [k, kf] : keyframes_) {
    const Eigen::Matrix3f R = kf.T_odom_camera.R.cast<float>();
    const Eigen::Vector3f t = kf.T_odom_camera.t.cast<float>();
    for (const auto& p : kf.points) grid.Insert(R * p + t);
  }
  return grid.Points();
}

void CloudSender::LinkUp(uint32_t peer, double t, double bytes_per_second) {
  Transfer& tr = transfers_[peer];
  if (tr.id == 0) {  // first meeting: this is the map the peer gets
    tr.id = next_transfer_id_++;
    const auto points = Snapshot();
    tr.points = static_cast<uint32_t>(points.size());
    tr.chunks = MakeChunks(robot_, peer, tr.id, points);
    for (const auto& c : tr.chunks) tr.bytes += ChunkSerializedBytes(c.xyz.size());
    tr.first_up_s = t;
  }
  tr.up = true;
  tr.rate = bytes_per_second > 0 ? bytes_per_second : 0.0;
  tr.free_at = t;
}

void CloudSender::LinkDown(uint32_t peer, double t) {
  auto it = transfers_.find(peer);
  if (it == transfers_.end() || !it->second.up) return;
  Transfer& tr = it->second;
  tr.up = false;
  // The radio delivered what had crossed by its last send while the link was up; it drops the rest.
  size_t first_lost = tr.cursor;
  while (first_lost > 0 && tr.done_s[first_lost - 1] > tr.last_step_s + 1e-9) --first_lost;
  tr.rewound_chunks += tr.cursor - first_lost;
  tr.cursor = first_lost;
  tr.done_s.resize(first_lost);
}

std::vector<Chunk> CloudSender::Step(double t) {
  std::vector<Chunk> out;
  for (auto& [peer, tr] : transfers_) {
    if (!tr.up) continue;
    tr.last_step_s = t;
    tr.free_at = std::max(tr.free_at, t);
    while (tr.cursor < tr.chunks.size() &&
           (tr.rate == 0 || tr.free_at < t + params_.horizon_s - 1e-9)) {
      const Chunk& c = tr.chunks[tr.cursor++];
      const uint64_t bytes = ChunkSerializedBytes(c.xyz.size());
      if (tr.rate > 0) tr.free_at += static_cast<double>(bytes) / tr.rate;
      tr.done_s.push_back(tr.free_at);
      ++tr.handed_chunks;
      tr.handed_bytes += bytes;
      out.push_back(c);
    }
  }
  return out;
}

// ---- Receiver ----

void CloudReceiver::LinkUp(uint32_t peer, double t) {
  Incoming& in = incoming_[peer];
  if (in.first_up_s < 0) in.first_up_s = t;
}

CloudReceiver::Added CloudReceiver::Add(const Chunk& c, uint64_t bytes, double t) {
  if (c.robot_id == robot_) throw ChunkError(c, "robot_id", "is this robot's own id");
  if (c.to_robot != robot_)
    throw ChunkError(
        c, "to_robot",
        "is robot " + std::to_string(c.to_robot) + ", not this robot " + std::to_string(robot_));
  if (c.transfer == 0) throw ChunkError(c, "transfer", "must be >= 1");
  if (c.total == 0 || c.total > kMaxChunksPerTransfer) {
    throw ChunkError(
        c, "total",
        std::to_string(c.total) + " is not in [1, " + std::to_string(kMaxChunksPerTransfer) + "]");
  }
  if (c.index >= c.total)
    throw ChunkError(c, "index", "must be below total " + std::to_string(c.total));
  if (c.xyz.size() > kMaxFloatsPerChunk) {
    throw ChunkError(
        c, "xyz",
        std::to_string(c.xyz.size()) + " floats, more than " + std::to_string(kMaxFloatsPerChunk));
  }
  if (c.xyz.size() % 3 != 0)
    throw ChunkError(c, "xyz", std::to_string(c.xyz.size()) + " floats, not 3 per point");
  for (size_t i = 0; i < c.xyz.size(); ++i) {
    if (!std::isfinite(c.xyz[i]))
      throw ChunkError(c, "xyz", "point " + std::to_string(i / 3) + " is not finite");
  }
  if (static_cast<uint64_t>(c.total_points) > static_cast<uint64_t>(c.total) * kMaxPointsPerChunk) {
    throw ChunkError(
        c, "total_points",
        std::to_string(c.total_points) + " do not fit in " + std::to_string(c.total) + " chunks");
  }
  Incoming& in = incoming_[c.robot_id];
  if (c.transfer == in.transfer) {
    if (c.total != in.total) {
      throw ChunkError(
          c, "total",
          std::to_string(c.total) + " differs from the transfer's " + std::to_string(in.total));
    }
    if (c.total_points != in.total_points) {
      throw ChunkError(c, "total_points",
                       std::to_string(c.total_points) + " differs from the transfer's " +
                           std::to_string(in.total_points));
    }
  }
  in.bytes += bytes;
  ++in.chunks_in;
  if (in.first_chunk_s < 0) in.first_chunk_s = t;
  if (c.transfer < in.transfer) {
    ++in.stale;
    return Added::kStale;
  }
  if (c.transfer > in.transfer) {  // a newer snapshot replaces the older
    in.transfer = c.transfer;
    in.total = c.total;
    in.total_points = c.total_points;
    in.pieces.assign(c.total, {});
    in.have.assign(c.total, false);
    in.received = 0;
    in.complete_s = -1.0;
  }
  if (in.have[c.index]) {
    ++in.duplicates;
    return Added::kDuplicate;
  }
  in.have[c.index] = true;
  in.pieces[c.index] = c.xyz;
  ++in.received;
  if (in.received < in.total) return Added::kNew;
  uint64_t floats = 0;
  for (const auto& p : in.pieces) floats += p.size();
  if (floats != 3ull * in.total_points) {
    const uint32_t announced = in.total_points;
    in.pieces.assign(in.total, {});  // the transfer is corrupt: start it over
    in.have.assign(in.total, false);
    in.received = 0;
    throw ChunkError(
        c, "total_points",
        std::to_string(announced) + " announced, the chunks hold " + std::to_string(floats / 3));
  }
  in.complete_s = t;
  return Added::kCompleted;
}

std::vector<Eigen::Vector3f> CloudReceiver::Cloud(uint32_t sender) const {
  std::vector<Eigen::Vector3f> out;
  auto it = incoming_.find(sender);
  if (it == incoming_.end() || !it->second.complete()) return out;
  for (const auto& p : it->second.pieces) {
    for (size_t i = 0; i + 2 < p.size(); i += 3) out.emplace_back(p[i], p[i + 1], p[i + 2]);
  }
  return out;
}

}  // namespace rendezvous::cloud_exchange
