// ObjectModelList_ <-> ModelList, ObjectView_ <-> KeyframeView (see model_conversions.h).
#include "rendezvous/discovery/model_conversions.h"

#include <cmath>
#include <string>

#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {

msg::dds_::ObjectModelList_ ToIdl(const ModelList& list) {
  if (list.objects.size() > kMaxListObjects)
    throw ValueError("ObjectModelList_: " + std::to_string(list.objects.size()) +
                     " objects, above the limit " + std::to_string(kMaxListObjects));
  msg::dds_::ObjectModelList_ m;
  m.robot_id(list.robot);
  m.keyframe(list.keyframe);
  m.stamp_ns(list.stamp_ns);
  for (int i = 0; i < 4; ++i) m.floor()[i] = list.floor_odom[i];
  for (const ModelDescriptor& d : list.objects) {
    Validate(d);
    msg::dds_::ObjectModel_ o;
    o.id(static_cast<uint32_t>(d.id));
    idl::PutPose(d.T_odom_object, &o.pose());
    for (int a = 0; a < 3; ++a) o.up()[a] = d.up_odom[a];
    o.voxel_m(d.voxel_m);
    o.num_observations(d.num_observations);
    o.keyframes(d.keyframes);
    o.xyz_mm(d.xyz_mm);
    m.objects().push_back(std::move(o));
  }
  return m;
}

ModelList CheckedModelList(const msg::dds_::ObjectModelList_& m) {
  const std::string where = "ObjectModelList_ of robot " + std::to_string(m.robot_id());
  if (m.objects().size() > kMaxListObjects)
    throw MessageError(where + ": " + std::to_string(m.objects().size()) +
                       " objects, above the limit " + std::to_string(kMaxListObjects));
  ModelList list;
  list.robot = m.robot_id();
  list.keyframe = m.keyframe();
  list.stamp_ns = m.stamp_ns();
  for (int i = 0; i < 4; ++i) list.floor_odom[i] = m.floor()[i];
  if (!list.floor_odom.allFinite()) throw MessageError(where + ": non-finite floor");
  for (std::size_t k = 0; k < m.objects().size(); ++k) {
    const msg::dds_::ObjectModel_& o = m.objects()[k];
    const std::string at = where + ", objects[" + std::to_string(k) + "]";
    ModelDescriptor d;
    d.id = static_cast<int>(o.id());
    try {
      d.T_odom_object = idl::CheckedPose(o.pose(), at + ".pose");
    } catch (const Error& e) {
      throw MessageError(e.what());
    }
    d.up_odom = Eigen::Vector3d(o.up()[0], o.up()[1], o.up()[2]);
    d.voxel_m = o.voxel_m();
    d.num_observations = o.num_observations();
    d.keyframes = o.keyframes();
    d.xyz_mm = o.xyz_mm();
    try {
      Validate(d);
    } catch (const MessageError& e) {
      throw MessageError(at + ": " + e.what());
    }
    list.objects.push_back(std::move(d));
  }
  return list;
}

msg::dds_::ObjectView_ ToIdl(const KeyframeView& view) {
  try {
    Validate(view);
  } catch (const MessageError& e) {
    throw ValueError(std::string("ObjectView_: ") + e.what());
  }
  msg::dds_::ObjectView_ m;
  m.robot_id(view.robot);
  m.keyframe(view.keyframe);
  m.stamp_ns(view.stamp_ns);
  m.model(view.model);
  idl::PutPose(view.T_odom_camera, &m.pose());
  m.intrinsics() = {view.fx, view.fy, view.cx, view.cy};
  m.stride(view.stride);
  m.width(view.width);
  m.height(view.height);
  m.depth_mm(view.depth_mm);
  m.segment_mm(view.segment_mm);
  return m;
}

KeyframeView CheckedKeyframeView(const msg::dds_::ObjectView_& m) {
  const std::string where = "ObjectView_ of robot " + std::to_string(m.robot_id()) + ", keyframe " +
                            std::to_string(m.keyframe());
  KeyframeView v;
  v.robot = m.robot_id();
  v.keyframe = m.keyframe();
  v.stamp_ns = m.stamp_ns();
  v.model = m.model();
  try {
    v.T_odom_camera = idl::CheckedPose(m.pose(), where + ".pose");
  } catch (const Error& e) {
    throw MessageError(e.what());
  }
  v.fx = m.intrinsics()[0];
  v.fy = m.intrinsics()[1];
  v.cx = m.intrinsics()[2];
  v.cy = m.intrinsics()[3];
  v.stride = m.stride();
  v.width = m.width();
  v.height = m.height();
  v.depth_mm = m.depth_mm();
  v.segment_mm = m.segment_mm();
  if (v.model < -1) throw MessageError(where + ": model " + std::to_string(v.model) + " < -1");
  try {
    Validate(v);
  } catch (const MessageError& e) {
    throw MessageError(where + ": " + e.what());
  }
  return v;
}

}  // namespace rendezvous::discovery
