<?xml version="1.0"?>
<package format="3">
  <name>rendezvous</name>
  <version>0.1.0</version>
  <description>Distributed, object-based SLAM for teams of robots on Fast DDS.</description>
  <maintainer email="dev@rendezvous.invalid">rendezvous developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>eigen</depend>
  <depend>suitesparse</depend>
  <depend>fastrtps</depend>
  <depend>fastcdr</depend>
  <depend>octomap</depend>
  <depend>libpcl-all-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>nlohmann-json-dev</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
