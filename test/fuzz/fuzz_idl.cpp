// Fuzz harness: the decoding of every IDL type. The first byte picks the type, the rest is the
// serialized payload (CDR encapsulation first), decoded by the type support a DataReader uses
// (dds::detail::MakeType, deserialize on a SerializedPayload_t) and, when it decodes, handed to
// the conversion that validates that type's samples (for the types that have one; the others
// are validated inside their components' adapters). A refused sample (deserialize returning
// false, a MessageError or other typed error) is the expected outcome; anything else escapes and
// crashes.
#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/clockPubSubTypes.h>
#include <rendezvous/msg/cloud_chunkPubSubTypes.h>
#include <rendezvous/msg/commonPubSubTypes.h>
#include <rendezvous/msg/condensedPubSubTypes.h>
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/exportPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/link_statusPubSubTypes.h>
#include <rendezvous/msg/local_mapPubSubTypes.h>
#include <rendezvous/msg/loop_closurePubSubTypes.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>
#include <rendezvous/msg/object_modelsPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>
#include <rendezvous/msg/solverPubSubTypes.h>
#include <rendezvous/msg/statusPubSubTypes.h>
#include <rendezvous/msg/teamPubSubTypes.h>

#include <cstring>
#include <memory>

#include "chunk_conversions.h"
#include "condensed_conversions.h"
#include "dgs_conversions.h"
#include "export_conversions.h"
#include "fuzz_support.h"
#include "object_conversions.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/discovery/model_conversions.h"
#include "rendezvous/idl/camera_info_conversions.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/idl/graph_conversions.h"
#include "rendezvous/interfaces/errors.h"
#include "team_conversions.h"

namespace {

namespace m = rendezvous::msg::dds_;
constexpr size_t kFuzzIdlClasses = 3;  // the catalogue size the object conversions check against

// Decodes `size` bytes as a `PubSubType::type` sample the way a DataReader does, then runs
// `check` (the type's validating conversion) on it.
template <class PubSubType, class Check>
void FuzzIdlDecode(const uint8_t* data, size_t size, Check&& check) {
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(
      rendezvous::dds::detail::MakeType<PubSubType>());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  typename PubSubType::type sample;
  if (!type->deserialize(&payload, &sample)) return;
  try {
    check(sample);
  } catch (const rendezvous::Error&) {
  }
}

template <class PubSubType>
void FuzzIdlDecodeOnly(const uint8_t* data, size_t size) {
  FuzzIdlDecode<PubSubType>(data, size, [](const auto&) {});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace r = rendezvous;
  if (size == 0) return 0;
  const uint8_t which = data[0];
  ++data;
  --size;
  switch (which % 37) {
    case 0:
      return FuzzIdlDecode<m::CameraInfo_PubSubType>(
                 data, size, [](const auto& s) { r::idl::CheckedCameraInfo(s, "camera_info"); }),
             0;
    case 1:
      return FuzzIdlDecodeOnly<m::Clock_PubSubType>(data, size), 0;
    case 2:
      return FuzzIdlDecodeOnly<m::ClockAck_PubSubType>(data, size), 0;
    case 3:
      return FuzzIdlDecode<m::CloudChunk_PubSubType>(
                 data, size, [](const auto& s) { r::cloud_exchange::FromIdl(s); }),
             0;
    case 4:
      return FuzzIdlDecodeOnly<m::KeyRef_PubSubType>(data, size), 0;
    case 5:
      return FuzzIdlDecode<m::Pose_PubSubType>(
                 data, size, [](const auto& s) { r::idl::CheckedPose(s, "pose"); }),
             0;
    case 6:
      return FuzzIdlDecodeOnly<m::Header_PubSubType>(data, size), 0;
    case 7:
      return FuzzIdlDecodeOnly<m::NodeRef_PubSubType>(data, size), 0;
    case 8:
      return FuzzIdlDecodeOnly<m::CondensedFactor_PubSubType>(data, size), 0;
    case 9:
      return FuzzIdlDecode<m::CondensedGraph_PubSubType>(
                 data, size, [](const auto& s) { r::optimizer::FromIdl(s); }),
             0;
    case 10:
      return FuzzIdlDecode<m::MatchedNodes_PubSubType>(
                 data, size, [](const auto& s) { r::optimizer::FromIdl(s); }),
             0;
    case 11:
      return FuzzIdlDecodeOnly<m::ObjectDetection_PubSubType>(data, size), 0;
    case 12:
      return FuzzIdlDecodeOnly<m::ExportRequest_PubSubType>(data, size), 0;
    case 13:
      return FuzzIdlDecodeOnly<m::ExportReply_PubSubType>(data, size), 0;
    case 14:
      return FuzzIdlDecodeOnly<m::Keyframe_PubSubType>(data, size), 0;
    case 15:
      return FuzzIdlDecodeOnly<m::LinkStatus_PubSubType>(data, size), 0;
    case 16:
      return FuzzIdlDecodeOnly<m::LocalMapNode_PubSubType>(data, size), 0;
    case 17:
      return FuzzIdlDecodeOnly<m::SensedObject_PubSubType>(data, size), 0;
    case 18:
      return FuzzIdlDecode<m::LocalMap_PubSubType>(
                 data, size, [](const auto& s) { r::object_slam::FromIdl(s, kFuzzIdlClasses); }),
             0;
    case 19:
      return FuzzIdlDecode<m::LoopClosures_PubSubType>(
                 data, size, [](const auto& s) { r::object_slam::FromIdl(s); }),
             0;
    case 20:
      return FuzzIdlDecodeOnly<m::MapObject_PubSubType>(data, size), 0;
    case 21:
      return FuzzIdlDecode<m::ObjectMapUpdate_PubSubType>(
                 data, size,
                 [](const auto& s) {
                   try {
                     r::object_slam::FromIdl(s, kFuzzIdlClasses);
                   } catch (const r::Error&) {
                   }
                   r::map_export::ObjectsFromIdl(s, "object_map");
                 }),
             0;
    case 22:
      return FuzzIdlDecodeOnly<m::ObjectModel_PubSubType>(data, size), 0;
    case 23:
      return FuzzIdlDecode<m::ObjectModelList_PubSubType>(
                 data, size, [](const auto& s) { r::discovery::CheckedModelList(s); }),
             0;
    case 24:
      return FuzzIdlDecode<m::ObjectView_PubSubType>(
                 data, size, [](const auto& s) { r::discovery::CheckedKeyframeView(s); }),
             0;
    case 25:
      return FuzzIdlDecode<m::PointCloud_PubSubType>(
                 data, size, [](const auto& s) { r::map_export::CloudFromIdl(s); }),
             0;
    case 26:
      return FuzzIdlDecode<m::DgsIterate_PubSubType>(
                 data, size, [](const auto& s) { r::optimizer::FromIdl(s); }),
             0;
    case 27:
      return FuzzIdlDecode<m::DgsStatus_PubSubType>(
                 data, size, [](const auto& s) { r::optimizer::FromIdl(s); }),
             0;
    case 28:
      return FuzzIdlDecodeOnly<m::Status_PubSubType>(data, size), 0;
    case 29:
      return FuzzIdlDecodeOnly<m::GraphKey_PubSubType>(data, size), 0;
    case 30:
      return FuzzIdlDecodeOnly<m::GraphVariable_PubSubType>(data, size), 0;
    case 31:
      return FuzzIdlDecodeOnly<m::GraphFactor_PubSubType>(data, size), 0;
    case 32:
      return FuzzIdlDecode<m::LocalGraph_PubSubType>(
                 data, size, [](const auto& s) { r::idl::CheckedGraph(s); }),
             0;
    case 33:
      return FuzzIdlDecodeOnly<m::PairVersion_PubSubType>(data, size), 0;
    case 34:
      return FuzzIdlDecode<m::TeamBeacon_PubSubType>(
                 data, size, [](const auto& s) { r::optimizer::FromIdl(s); }),
             0;
    case 35:
      return FuzzIdlDecode<m::TeamRun_PubSubType>(data, size,
                                                  [](const auto& s) { r::optimizer::FromIdl(s); }),
             0;
    default:
      return FuzzIdlDecode<m::TeamEstimate_PubSubType>(
                 data, size, [](const auto& s) { r::map_export::TeamEstimateFromIdl(s); }),
             0;
  }
}
