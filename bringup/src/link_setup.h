// What establishing the inter-robot links cost in an object experiment, from the radios'
// and cloud_exchange's outputs (see WriteLinkSetup).
#pragma once

#include "object_report.h"

namespace rendezvous::cli {

/// Adds to `report`, for the mapping phase:
///  - exchange: "objects" or "point_clouds" (what the robots sent to establish their links);
///  - link_setup_bytes: per robot, payload bytes (serialized samples) its radio put across its
///    links: `objects` (object lists and loop closures) always; `point_clouds` (cloud chunks)
///    in a point_clouds run; in an objects run instead `point_clouds_estimate`, computed as the
///    robot's point-cloud map times the robots it met (never measured);
///  - link_setup_wire_bytes: per robot, UDP payload bytes (whole RTPS messages) its radio sent
///    to its peers' radios while the links were up; link_setup_wire_bytes_mission: the same
///    over the whole mission (discovery keeps flowing on the team domain out of range too);
///  - link_setup_pairs: per ordered pair that met (from -> to): payload and wire bytes, the
///    first link-up, and seconds from it until `to` had `from`'s first object list (objects) or
///    the last chunk of `from`'s cloud (point_clouds), or "incomplete" / "never";
///  - link_setup_seconds: {"from->to": those seconds};
///  - link_setup_ratio_point_clouds_estimate_over_objects (objects runs only).
void WriteLinkSetup(const ObjectRunData& data, Json* report);

}  // namespace rendezvous::cli
