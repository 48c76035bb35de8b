"""Schema text built like rosbag2's LocalMessageDefinitionSource (Jazzy).

The expected texts are assembled here by hand from the installed ``.msg`` files, following
rosbag2's rule (root text, then each dependency once, depth first, the dependencies of one file in
sorted order, each behind 80 ``=`` and ``MSG: <name as written in the field>``), so a change in the
module's algorithm shows up as a difference.
"""

from __future__ import annotations

import sys
from pathlib import Path

from mcap_ros2._dynamic import generate_dynamic

from orient_planner_pkg.recording.msg_definitions import (
    SEPARATOR,
    LocalDefinitionSource,
    parse_msg_dependencies,
    split_srv_text,
)

SHARE = Path(sys.prefix) / "share"


def msg(pkg: str, name: str, sub: str = "msg", ext: str = ".msg") -> str:
    return (SHARE / pkg / sub / f"{name}{ext}").read_bytes().decode("utf-8")


def dep(name: str, text: str) -> str:
    return f"\n{SEPARATOR}\nMSG: {name}\n{text}"


def test_string_schema_is_the_msg_file_alone() -> None:
    definition = LocalDefinitionSource().full_text("std_msgs/msg/String")
    assert definition.encoding == "ros2msg"
    assert definition.text == msg("std_msgs", "String")


def test_joint_state_schema_appends_header_then_time() -> None:
    expected = (
        msg("sensor_msgs", "JointState")
        + dep("std_msgs/Header", msg("std_msgs", "Header"))
        + dep("builtin_interfaces/Time", msg("builtin_interfaces", "Time"))
    )
    assert LocalDefinitionSource().full_text("sensor_msgs/msg/JointState").text == expected


def test_marker_array_schema_lists_each_dependency_once_depth_first_sorted() -> None:
    marker = (
        msg("visualization_msgs", "Marker")
        + dep("builtin_interfaces/Duration", msg("builtin_interfaces", "Duration"))
        + dep("geometry_msgs/Point", msg("geometry_msgs", "Point"))
        + dep(
            "geometry_msgs/Pose",
            msg("geometry_msgs", "Pose")
            + dep("geometry_msgs/Quaternion", msg("geometry_msgs", "Quaternion")),
        )
        + dep("geometry_msgs/Vector3", msg("geometry_msgs", "Vector3"))
        + dep(
            "sensor_msgs/CompressedImage",
            msg("sensor_msgs", "CompressedImage")
            + dep(
                "std_msgs/Header",
                msg("std_msgs", "Header")
                + dep("builtin_interfaces/Time", msg("builtin_interfaces", "Time")),
            ),
        )
        + dep("std_msgs/ColorRGBA", msg("std_msgs", "ColorRGBA"))
        + dep("visualization_msgs/MeshFile", msg("visualization_msgs", "MeshFile"))
        + dep("visualization_msgs/UVCoordinate", msg("visualization_msgs", "UVCoordinate"))
    )
    expected = msg("visualization_msgs", "MarkerArray") + dep("visualization_msgs/Marker", marker)
    text = LocalDefinitionSource().full_text("visualization_msgs/msg/MarkerArray").text
    assert text == expected


def test_bare_field_types_are_qualified_with_the_package_and_primitives_skipped() -> None:
    text = "Marker[] markers\nuint8 FOO=1\nstring<=5 bounded\nfloat64[3] v\ngeometry_msgs/Point p\n"
    assert parse_msg_dependencies(text, "visualization_msgs") == (
        "geometry_msgs/Point",
        "visualization_msgs/Marker",
    )


def test_service_event_in_rosbag2_style_is_the_raw_srv_text_behind_an_srv_header() -> None:
    source = LocalDefinitionSource(service_events="rosbag2")
    definition = source.full_text("diagnostic_msgs/srv/AddDiagnostics_Event")
    header = f"{SEPARATOR}\nSRV: diagnostic_msgs/srv/AddDiagnostics\n"
    assert definition.encoding == "ros2msg"
    assert definition.text == header + msg("diagnostic_msgs", "AddDiagnostics", "srv", ".srv")


def test_decodable_service_event_schema_describes_the_event_message() -> None:
    definition = LocalDefinitionSource().full_text("diagnostic_msgs/srv/AddDiagnostics_Event")
    request, response = split_srv_text(msg("diagnostic_msgs", "AddDiagnostics", "srv", ".srv"))
    expected = (
        "service_msgs/ServiceEventInfo info\n"
        "diagnostic_msgs/AddDiagnostics_Request[<=1] request\n"
        "diagnostic_msgs/AddDiagnostics_Response[<=1] response\n"
        + dep("diagnostic_msgs/AddDiagnostics_Request", request)
        + dep("diagnostic_msgs/AddDiagnostics_Response", response)
        + dep(
            "service_msgs/ServiceEventInfo",
            msg("service_msgs", "ServiceEventInfo")
            + dep("builtin_interfaces/Time", msg("builtin_interfaces", "Time")),
        )
    )
    assert definition.text == expected
    aliased = expected.replace("_Request", "Request").replace("_Response", "Response")
    table = generate_dynamic("diagnostic_msgs/srv/AddDiagnosticsEvent", aliased)
    assert "diagnostic_msgs/srv/AddDiagnosticsEvent" in table


def test_type_without_msg_file_falls_back_to_idl_with_idl_headers(tmp_path: Path) -> None:
    pkg = tmp_path / "share" / "demo_pkg" / "msg"
    pkg.mkdir(parents=True)
    (pkg / "Thing.idl").write_text(
        '#include "demo_pkg/msg/Part.idl"\nmodule demo_pkg { module msg { struct Thing '
        "{ demo_pkg::msg::Part p; }; }; };\n"
    )
    (pkg / "Part.idl").write_text("module demo_pkg { module msg { struct Part { long x; }; }; };\n")
    definition = LocalDefinitionSource(prefixes=[tmp_path]).full_text("demo_pkg/msg/Thing")
    assert definition.encoding == "ros2idl"
    assert definition.text == (
        f"{SEPARATOR}\nIDL: demo_pkg/msg/Thing\n"
        + (pkg / "Thing.idl").read_text()
        + f"\n{SEPARATOR}\nIDL: demo_pkg/msg/Part\n"
        + (pkg / "Part.idl").read_text()
    )


def test_unknown_or_malformed_types_give_an_empty_unknown_definition() -> None:
    source = LocalDefinitionSource()
    for name in ("no_such_pkg/msg/Nothing", "not a type"):
        definition = source.full_text(name)
        assert (definition.encoding, definition.text) == ("unknown", "")
