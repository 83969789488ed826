// Team beacons and run calls <-> their IDL types (idl/team.idl). DDS .cpp files only. The
// readers throw rendezvous::Error naming the sample and the field.
#pragma once

#include <rendezvous/msg/team.h>

#include "rendezvous/optimizer/team_session.h"

namespace rendezvous::optimizer {

msg::dds_::TeamBeacon_ ToIdl(const TeamBeacon& b);
TeamBeacon FromIdl(const msg::dds_::TeamBeacon_& m);
msg::dds_::TeamRun_ ToIdl(const TeamRunCall& c);
TeamRunCall FromIdl(const msg::dds_::TeamRun_& m);

}  // namespace rendezvous::optimizer
