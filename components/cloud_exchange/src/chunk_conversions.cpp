#include "chunk_conversions.h"

namespace rendezvous::cloud_exchange {

msg::dds_::CloudChunk_ ToIdl(const Chunk& c) {
  msg::dds_::CloudChunk_ m;
  m.robot_id(c.robot_id);
  m.to_robot(c.to_robot);
  m.transfer(c.transfer);
  m.index(c.index);
  m.total(c.total);
  m.total_points(c.total_points);
  m.xyz(c.xyz);
  return m;
}

Chunk FromIdl(const msg::dds_::CloudChunk_& m) {
  Chunk c;
  c.robot_id = m.robot_id();
  c.to_robot = m.to_robot();
  c.transfer = m.transfer();
  c.index = m.index();
  c.total = m.total();
  c.total_points = m.total_points();
  c.xyz = m.xyz();
  return c;
}

}  // namespace rendezvous::cloud_exchange
