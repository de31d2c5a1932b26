<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>flock_msgs</name>
  <version>0.1.0</version>
  <description>Topic types of the flock swarm (generated from idl/flock_msgs.idl); read them with the swarm's --ros2-names option (docs/interop.md).</description>
  <maintainer email="flock@example.invalid">flock maintainers</maintainer>
  <license>none declared (the flock project has no license file)</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
