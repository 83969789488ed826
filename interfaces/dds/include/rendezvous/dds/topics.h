// Topic and QoS profile names of the rendezvous DDS graph (ROS 2 "rt/" naming), no DDS headers.
#pragma once

namespace rendezvous::dds {

// Topics. Each carries one IDL type (idl/<area>.idl) keyed by the sender's robot id; its XML
// data_writer / data_reader profiles in bringup/qos/rendezvous_qos.xml carry the same name.
inline constexpr char kDgsIterateTopic[] = "rt/rendezvous/dgs_iterate";  // DgsIterate_
inline constexpr char kDetectionsTopic[] = "rt/rendezvous/detections";   // ObjectDetection_
inline constexpr char kDiscoveredObjectsTopic[] =
    "rt/rendezvous/discovered_objects";                                          // ObjectDetection_
inline constexpr char kKeyframesTopic[] = "rt/rendezvous/keyframes";             // Keyframe_
inline constexpr char kPointCloudTopic[] = "rt/rendezvous/point_cloud";          // PointCloud_
inline constexpr char kObjectMapTopic[] = "rt/rendezvous/object_map";            // ObjectMapUpdate_
inline constexpr char kLoopClosuresTopic[] = "rt/rendezvous/loop_closures";      // LoopClosures_
inline constexpr char kCondensedGraphTopic[] = "rt/rendezvous/condensed_graph";  // CondensedGraph_
inline constexpr char kMatchedNodesTopic[] = "rt/rendezvous/matched_nodes";      // MatchedNodes_
inline constexpr char kLocalMapTopic[] = "rt/rendezvous/local_map";              // LocalMap_
inline constexpr char kClockTopic[] = "rt/rendezvous/clock";                     // Clock_
inline constexpr char kClockAckTopic[] = "rt/rendezvous/clock_ack";              // ClockAck_
inline constexpr char kLinkStatusTopic[] = "rt/rendezvous/link_status";          // LinkStatus_
inline constexpr char kCameraInfoTopic[] = "rt/rendezvous/camera_info";          // CameraInfo_
inline constexpr char kLocalGraphTopic[] = "rt/rendezvous/local_graph";          // LocalGraph_
inline constexpr char kTeamBeaconTopic[] = "rt/rendezvous/team_beacon";          // TeamBeacon_
inline constexpr char kTeamRunTopic[] = "rt/rendezvous/team_run";                // TeamRun_
inline constexpr char kTeamEstimateTopic[] = "rt/rendezvous/team_estimate";      // TeamEstimate_
inline constexpr char kDgsStatusTopic[] = "rt/rendezvous/dgs_status";            // DgsStatus_
inline constexpr char kCloudChunkTopic[] = "rt/rendezvous/cloud_chunk";          // CloudChunk_
// Object models built from the robot's keyframes (object_discovery, mode models).
inline constexpr char kObjectModelsTopic[] = "rt/rendezvous/object_models";  // ObjectModelList_
// Every keyframe object_discovery modelled, as the match's verification reads it (robot domain).
inline constexpr char kObjectViewsTopic[] = "rt/rendezvous/object_views";  // ObjectView_
// What a robot's model_matcher shares with the robots in range (the radio carries these two).
inline constexpr char kSharedModelsTopic[] =
    "rt/rendezvous/shared_object_models";  // ObjectModelList_
inline constexpr char kSharedViewsTopic[] = "rt/rendezvous/shared_object_views";  // ObjectView_
// The mapper's own confirmed objects with each local graph, for its map export (robot domain
// only; the radio carries object_map, not this).
inline constexpr char kOwnObjectsTopic[] = "rt/rendezvous/own_objects";        // ObjectMapUpdate_
inline constexpr char kExportRequestTopic[] = "rt/rendezvous/export_request";  // ExportRequest_
inline constexpr char kExportReplyTopic[] = "rt/rendezvous/export_reply";      // ExportReply_

// Profiles in the QoS file.
inline constexpr char kLocalhostParticipantProfile[] = "rendezvous_localhost";
// UDPv4 on 127.0.0.1 only, no shared memory: for participants whose wire bytes are counted.
inline constexpr char kLocalhostUdpParticipantProfile[] = "rendezvous_localhost_udp";
// Localhost with small messages (1400 bytes), for the radios' team-domain participants.
inline constexpr char kLocalhostRadioParticipantProfile[] = "rendezvous_localhost_radio";
inline constexpr char kDefaultWriterProfile[] = "rendezvous_default_writer";
inline constexpr char kDefaultReaderProfile[] = "rendezvous_default_reader";

// Environment variable naming the QoS file (overrides the installed and source copies).
inline constexpr char kQosFileEnv[] = "RENDEZVOUS_QOS_FILE";

}  // namespace rendezvous::dds
