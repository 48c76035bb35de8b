"""SROS2 access control for the cell, made from the graph table (:data:`.graph.ACCESS`).

For each enclave (one per node, plus the controller and the replay tool) this module makes:

- the DDS-Security **permissions document** (``permissions.xml``, OMG DDS-Security 1.1
  ``omg_shared_ca_permissions.xsd``), with ROS names mangled into DDS topic names the way
  rmw_fastrtps and SROS2 do: a topic ``/t`` is ``rt/t``; a service ``/s`` is the request topic
  ``rq/sRequest`` and the reply topic ``rr/sReply`` (a server subscribes to the first and
  publishes the second, a client the other way round); everything not allowed is denied;
- one SROS2 **policy** (``policy.xml``, the ROS-level names) for ``ros2 security
  create_permission`` where sros2 exists.

Besides the table, every enclave gets what rcl itself needs: ``/rosout``, ``/parameter_events``
and ``ros_discovery_info`` (rmw_dds_common's graph cache) out, discovery info in, its node's
parameter services (and ``get_type_description``), and for a managed node the lifecycle
services and ``transition_event``. ``python -m orient_msgs_json.sros2 config/sros2`` writes the
files; a test checks that the shipped ones are exactly these. No ROS import.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

from . import graph
from .graph import NodeAccess, ServiceSpec, TopicSpec

#: every enclave's path in the keystore lives under this root (``--ros-args --enclave``)
ENCLAVE_ROOT = "/orient_cell"
#: the validity written into the permissions (regenerate before it ends)
NOT_BEFORE = "2026-01-01T00:00:00"
NOT_AFTER = "2036-01-01T00:00:00"
SCHEMA_LOCATION = "http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd"
#: rmw_dds_common's topic through which every participant shares its nodes and endpoints
DISCOVERY_INFO = "/ros_discovery_info"


def topic_name(ros_name: str) -> str:
    """The DDS topic of a ROS topic: ``/a/b`` → ``rt/a/b`` (``*`` stays a wildcard)."""
    return "rt" + (ros_name if ros_name.startswith("/") else "/" + ros_name)


def request_topic(service: str) -> str:
    """The DDS topic of a service's requests: ``/s`` → ``rq/sRequest``."""
    return "rq" + service + "Request"


def reply_topic(service: str) -> str:
    """The DDS topic of a service's replies: ``/s`` → ``rr/sReply``."""
    return "rr" + service + "Reply"


@dataclass(frozen=True)
class Grant:
    """What one enclave may do, in ROS names (sorted, no repeats) and as DDS topics."""

    enclave: str
    node: str
    publish: tuple[str, ...]
    subscribe: tuple[str, ...]
    reply: tuple[str, ...]
    request: tuple[str, ...]

    @property
    def dds_publish(self) -> tuple[str, ...]:
        """DDS topics the enclave may write: its topics, its replies, its requests."""
        names = [topic_name(t) for t in self.publish]
        names += [reply_topic(s) for s in self.reply] + [request_topic(s) for s in self.request]
        return tuple(sorted(set(names)))

    @property
    def dds_subscribe(self) -> tuple[str, ...]:
        """DDS topics the enclave may read: its topics, requests to it, replies to it."""
        names = [topic_name(t) for t in self.subscribe]
        names += [request_topic(s) for s in self.reply] + [reply_topic(s) for s in self.request]
        return tuple(sorted(set(names)))


def _names(items: Iterable[TopicSpec | ServiceSpec | str]) -> list[str]:
    return [i if isinstance(i, str) else i.name for i in items]


def _ros_name(name: str) -> str:
    return "/*" if name == "*" else name


def grant_for(enclave: str, access: NodeAccess) -> Grant:
    """The grant of one table row, with what rcl needs added (see the module docstring)."""
    node = access.node
    own = [
        graph.node_service(node, s) for s in graph.PARAMETER_SERVICES if access.parameter_services
    ]
    publish = [graph.ROSOUT.name, graph.PARAMETER_EVENTS.name, DISCOVERY_INFO]
    publish += _names(access.publishes)
    publish += [graph.service_event_topic(s) for s in access.introspected]
    if access.lifecycle:
        own += [graph.node_service(node, s) for s in graph.LIFECYCLE_SERVICES]
        publish.append(graph.node_service(node, graph.TRANSITION_EVENT))
    subscribe = [DISCOVERY_INFO, *(_ros_name(n) for n in _names(access.subscribes))]
    return Grant(
        enclave=f"{ENCLAVE_ROOT}/{enclave}",
        node=node,
        publish=tuple(sorted(set(publish))),
        subscribe=tuple(sorted(set(subscribe))),
        reply=tuple(sorted(set(own + _names(access.serves)))),
        request=tuple(sorted(set(_names(access.calls)))),
    )


def grants() -> dict[str, Grant]:
    """The grant of every enclave of :data:`.graph.ACCESS`, by enclave name."""
    return {name: grant_for(name, access) for name, access in graph.ACCESS.items()}


def _topics_block(tag: str, topics: Sequence[str], indent: str) -> list[str]:
    if not topics:
        return []
    inner = [f"{indent}    <topic>{escape(t)}</topic>" for t in topics]
    return [
        f"{indent}<{tag}>",
        f"{indent}  <topics>",
        *inner,
        f"{indent}  </topics>",
        f"{indent}</{tag}>",
    ]


def permissions_xml(grant: Grant, domain_id: int = 0) -> str:
    """The DDS-Security permissions document of ``grant`` on ``domain_id`` (unsigned: sign it
    with the keystore's permissions CA into ``permissions.p7s``)."""
    name = quoteattr(grant.enclave)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
        f'xsi:noNamespaceSchemaLocation="{SCHEMA_LOCATION}">',
        "  <permissions>",
        f"    <grant name={name}>",
        f"      <subject_name>CN={escape(grant.enclave)}</subject_name>",
        "      <validity>",
        f"        <not_before>{NOT_BEFORE}</not_before>",
        f"        <not_after>{NOT_AFTER}</not_after>",
        "      </validity>",
        "      <allow_rule>",
        "        <domains>",
        f"          <id>{int(domain_id)}</id>",
        "        </domains>",
        *_topics_block("publish", grant.dds_publish, "        "),
        *_topics_block("subscribe", grant.dds_subscribe, "        "),
        "      </allow_rule>",
        "      <default>DENY</default>",
        "    </grant>",
        "  </permissions>",
        "</dds>",
    ]
    return "\n".join(lines) + "\n"


def _policy_list(tag: str, item: str, names: Sequence[str], attr: str) -> list[str]:
    if not names:
        return []
    inner = [f"            <{item}>{escape(n)}</{item}>" for n in names]
    return [f'          <{tag} {attr}="ALLOW">', *inner, f"          </{tag}>"]


def policy_xml(all_grants: dict[str, Grant]) -> str:
    """One SROS2 policy (version 0.2.0, ``enclaves``) holding every enclave's profile."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', '<policy version="0.2.0">', "  <enclaves>"]
    for grant in all_grants.values():
        lines += [
            f"    <enclave path={quoteattr(grant.enclave)}>",
            "      <profiles>",
            f'        <profile ns="/" node={quoteattr(grant.node)}>',
            *_policy_list("topics", "topic", grant.publish, "publish"),
            *_policy_list("topics", "topic", grant.subscribe, "subscribe"),
            *_policy_list("services", "service", grant.reply, "reply"),
            *_policy_list("services", "service", grant.request, "request"),
            "        </profile>",
            "      </profiles>",
            "    </enclave>",
        ]
    lines += ["  </enclaves>", "</policy>"]
    return "\n".join(lines) + "\n"


def files(domain_id: int = 0) -> dict[str, str]:
    """Every file this module makes, by path relative to its output directory:
    ``<enclave>/permissions.xml`` for each enclave and ``policy.xml``."""
    all_grants = grants()
    out = {
        f"{name}/permissions.xml": permissions_xml(g, domain_id) for name, g in all_grants.items()
    }
    out["policy.xml"] = policy_xml(all_grants)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m orient_msgs_json.sros2 OUT_DIR [--domain-id N]``: write the files."""
    ap = argparse.ArgumentParser(
        prog="python -m orient_msgs_json.sros2", description=__doc__.splitlines()[0]
    )
    ap.add_argument("out", type=Path, help="directory to write into (e.g. config/sros2)")
    ap.add_argument("--domain-id", type=int, default=0, help="the cell's ROS_DOMAIN_ID (default 0)")
    args = ap.parse_args(argv)
    for rel, text in files(args.domain_id).items():
        path = args.out / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
