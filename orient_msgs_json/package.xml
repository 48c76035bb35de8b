<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>orient_msgs_json</name>
  <version>0.1.0</version>
  <description>
    JSON message contracts of the orient cell: JSON Schemas (draft 2020-12) for every document
    (PlanRequest, PlanResponse, ErrorResponse, ExecuteRequest, ExecuteResult, ExecutionStatus,
    GripperCommand, GripperState, SimResetRequest, SimResetResult), Python types that validate
    them, and helpers that carry them in std_msgs/msg/String and diagnostic_msgs/srv/AddDiagnostics.
  </description>
  <maintainer email="orient-cell@example.com">orient-cell maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-jsonschema</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
