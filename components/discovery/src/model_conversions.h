// ObjectModelList_ <-> discovery::ModelList (the object_discovery component's one conversion
// file; include only from DDS .cpp files).
#pragma once

#include <rendezvous/msg/object_models.h>

#include "rendezvous/discovery/model_descriptor.h"

namespace rendezvous::discovery {

msg::dds_::ObjectModelList_ ToIdl(const ModelList& list);
/// Throws MessageError naming the object and field of a sample from another process that is
/// inconsistent: more objects than kMaxListObjects, a bad pose, points or up vector
/// (Validate), a non-finite floor.
ModelList CheckedModelList(const msg::dds_::ObjectModelList_& m);

}  // namespace rendezvous::discovery
