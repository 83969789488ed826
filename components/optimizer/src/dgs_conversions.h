// Conversions between the solver's messages and their IDL types (idl/solver.idl). Only DDS
// .cpp files include this (it pulls in the generated headers).
#pragma once

#include <rendezvous/msg/solver.h>

#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/optimizer/dgs_node.h"

namespace rendezvous::optimizer {

msg::dds_::DgsIterate_ ToIdl(const SeparatorMessage& m);
/// Throws rendezvous::Error on a hostile sample (unknown stage, values not 9 or 6 per index).
SeparatorMessage FromIdl(const msg::dds_::DgsIterate_& m);
msg::dds_::DgsStatus_ ToIdl(const DgsStatusMessage& m);
DgsStatusMessage FromIdl(const msg::dds_::DgsStatus_& m);

}  // namespace rendezvous::optimizer
