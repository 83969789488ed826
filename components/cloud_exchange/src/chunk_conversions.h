// Chunk <-> CloudChunk_ (rt/rendezvous/cloud_chunk). Include only from DDS .cpp files.
#pragma once

#include <rendezvous/msg/cloud_chunk.h>

#include "rendezvous/cloud_exchange/cloud_transfer.h"

namespace rendezvous::cloud_exchange {

msg::dds_::CloudChunk_ ToIdl(const Chunk& c);
/// Copies the fields; the checks are CloudReceiver::Add's.
Chunk FromIdl(const msg::dds_::CloudChunk_& m);

}  // namespace rendezvous::cloud_exchange
