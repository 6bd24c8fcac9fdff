<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>baja</name>
  <version>0.1.0</version>
  <description>Real-time semi-active suspension control with MR dampers for a Baja off-road car: 12-DOF vehicle simulator, MR damper models, skyhook/groundhook/hybrid control, ride and handling evaluation, and the ROS 2 node graph that runs it.</description>
  <maintainer email="baja@example.org">baja developers</maintainer>
  <license>Apache-2.0</license>

  <!-- Every key below is what the code imports at run time (test/unit/packaging checks it).
       ROS packages of the Jazzy distribution: -->
  <depend>baja_msgs</depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ros2launch</exec_depend>

  <!-- Python libraries with a key (an apt package) in the ROS rosdep database: -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-can</exec_depend>
  <exec_depend>python3-setuptools</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <!-- No apt key: pip keys of the ROS rosdep database (rosdistro's python3-<name>-pip convention): -->
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-cantools-pip</exec_depend>
  <!-- No key in the ROS database: pip keys defined in config/rosdep/baja.yaml (register it
       with rosdep first, see README.md). zstandard, lz4, dask, pycrg and libfaketime are
       desk-side options (compressed bags, parallel sweeps, OpenCRG roads, the rehearsal's
       stepped computer clock for tests and benchmarks), imported only when used. -->
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-shtab-pip</exec_depend>
  <exec_depend>python3-foxglove-sdk-pip</exec_depend>
  <exec_depend>python3-zstandard-pip</exec_depend>
  <exec_depend>python3-lz4-pip</exec_depend>
  <exec_depend>python3-dask-distributed-pip</exec_depend>
  <exec_depend>python3-pycrg-pip</exec_depend>
  <exec_depend>python3-libfaketime-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
