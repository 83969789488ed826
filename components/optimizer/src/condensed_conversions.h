// Conversions between the condensed-measurement messages and their IDL types
// (idl/condensed.idl). Only DDS .cpp files include this (it pulls in the generated headers).
#pragma once

#include <rendezvous/msg/condensed.h>

#include "rendezvous/optimizer/condensed_messages.h"

namespace rendezvous::optimizer {

msg::dds_::CondensedGraph_ ToIdl(const CondensedPart& part);
/// Throws rendezvous::Error naming the field of a hostile sample (non-unit quaternion,
/// non-finite or non-positive-definite information, part >= parts).
CondensedPart FromIdl(const msg::dds_::CondensedGraph_& sample);
msg::dds_::MatchedNodes_ ToIdl(const MatchedNodesPart& part);
MatchedNodesPart FromIdl(const msg::dds_::MatchedNodes_& sample);

}  // namespace rendezvous::optimizer
