// ObjectModelList_ <-> discovery::ModelList and ObjectView_ <-> discovery::KeyframeView (the
// discovery topics' one conversion file; include only from the DDS .cpp files of the
// components that publish or read them).
#pragma once

#include <rendezvous/msg/object_models.h>

#include "rendezvous/discovery/keyframe_view.h"
#include "rendezvous/discovery/model_descriptor.h"

namespace rendezvous::discovery {

msg::dds_::ObjectModelList_ ToIdl(const ModelList& list);
/// Throws MessageError naming the object and field of a sample from another process that is
/// inconsistent: more objects than kMaxListObjects, a bad pose, points or up vector
/// (Validate), a non-finite floor.
ModelList CheckedModelList(const msg::dds_::ObjectModelList_& m);

/// Throws ValueError when the view breaks the limits (Validate).
msg::dds_::ObjectView_ ToIdl(const KeyframeView& view);
/// Throws MessageError naming the robot, keyframe and field of an inconsistent sample.
KeyframeView CheckedKeyframeView(const msg::dds_::ObjectView_& m);

}  // namespace rendezvous::discovery
