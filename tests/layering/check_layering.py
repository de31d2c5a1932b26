#!/usr/bin/env python3
"""The dependency rule, read from the tree (ctest `layering`):

    core <- {sim models, common} <- nodes and bridges <- tools

core knows nothing else; the sim's vehicle models and common (config, run recorder, number parser,
UDP sockets) sit on core only; the DDS layer on those; the protocol libraries (NatNet, Tello) on
common's sockets; nodes and bridge applications on all of that, but a bridge never on another
bridge's library and no process on a tool; tools are leaves. Both the #include lines of every
source file and the target_link_libraries() of every CMake file are checked against the table
below. Usage: check_layering.py [REPO]. Exit 1 lists each forbidden edge with its file and line.
check_layering.py --self-test builds a small tree with one forbidden include (core including the
DDS layer) and one forbidden link (a bridge app linking the other bridge's library) and checks
that exactly those two are reported."""
import os
import re
import sys

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

# Each part: the folders its sources live in, the include prefixes its headers are reached by,
# its CMake targets, and the parts it may depend on.
PARTS = {
    "core":        (["core"], ["flock/core/"], ["flock_core", "flock::core"], []),
    "sim_models":  (["sim/include", "sim/src"], ["flock/sim/"], ["flock_sim_models", "flock::sim_models"], ["core"]),
    "common":      (["common/include/flock/common/config.hpp", "common/include/flock/common/flight_setup.hpp",
                     "common/include/flock/common/number_parse.hpp", "common/include/flock/common/run_recorder.hpp",
                     "common/include/flock/common/data_dir.hpp", "common/src/data_dir.cpp",
                     "common/include/flock/common/json.hpp", "common/include/flock/common/exit_code.hpp",
                     "common/src/config.cpp", "common/src/flight_setup.cpp", "common/src/number_parse.cpp",
                     "common/src/run_recorder.cpp", "common/config.cmake"],
                    ["flock/common/config.hpp", "flock/common/flight_setup.hpp", "flock/common/number_parse.hpp",
                     "flock/common/run_recorder.hpp", "flock/common/data_dir.hpp", "flock/common/json.hpp",
                     "flock/common/exit_code.hpp"],
                    ["flock_config", "flock::config", "flock_parse", "flock::parse", "flock_runlog", "flock::runlog", "flock_data_dir", "flock::data_dir"],
                    ["core"]),
    "udp":         (["common/udp"], ["flock/udp/"], ["flock_udp", "flock::udp"], []),
    "idl":         (["idl"], ["flock/msg/"], ["flock_idl", "flock::idl"], []),
    "app":         (["common/include/flock/common/app", "common/src/app"], ["flock/common/app/"],
                    ["flock_app", "flock::app"], ["common"]),
    "failsafe":    (["common/include/flock/common/failsafe", "common/src/failsafe"], ["flock/common/failsafe/"],
                    ["flock_failsafe", "flock::failsafe"], ["core", "common"]),
    "dds":         (["common/include/flock/common/dds", "common/src/dds", "common/dds.cmake"], ["flock/common/dds/"],
                    ["flock_dds", "flock::dds"], ["core", "common", "idl", "app", "failsafe"]),
    "natnet":      (["mocap_bridge/include", "mocap_bridge/src"], ["flock/natnet/", "flock/mocap/"],
                    ["flock_natnet", "flock::natnet", "flock_natnet_client", "flock::natnet_client",
                     "flock_natnet_server", "flock::natnet_server", "flock_mocap_tracking", "flock::mocap_tracking"],
                    ["core", "common", "udp"]),
    "tello":       (["tello_bridge/include", "tello_bridge/src"], ["flock/tello/"],
                    ["flock_tello", "flock::tello", "flock_tello_udp", "flock::tello_udp"], ["core", "common", "udp"]),
    "sim_lab":     (["sim/lab"], ["flock/lab/"], ["flock_virtual_lab", "flock::virtual_lab"],
                    ["core", "common", "udp", "sim_models", "natnet", "tello"]),
    "sim_node":    (["sim/node", "sim/sim.cmake"], [], ["flock-sim"],
                    ["core", "common", "udp", "idl", "dds", "app", "failsafe", "sim_models", "sim_lab", "natnet", "tello"]),
    "mocap_app":   (["mocap_bridge/app"], [], ["flock-mocap-bridge"], ["core", "common", "udp", "idl", "dds", "app", "failsafe", "natnet"]),
    "tello_app":   (["tello_bridge/app"], [], ["flock-tello-bridge"], ["core", "common", "udp", "idl", "dds", "app", "failsafe", "tello"]),
    "agent":       (["agent"], ["flock/agent/"], ["flock_vehicle_node", "flock::vehicle_node", "flock-agent"],
                    ["core", "common", "idl", "dds", "app", "failsafe"]),
    "leader":      (["leader"], [], ["flock-leader"], ["core", "common", "idl", "dds", "app", "failsafe", "agent"]),
    "tools":       (["tools"], ["flock/experiment/", "flock/swarm/", "flock/ctl/", "flock/view/"],
                    ["flock_experiment", "flock::experiment", "flock-experiment", "flock-ctl", "flock_swarm",
                     "flock::swarm", "flock-swarm", "flock_view", "flock::view", "flock_view_ws", "flock-view"],
                    ["core", "common", "udp", "idl", "dds", "app", "failsafe", "sim_models"]),
}
# CMake files that define targets of several parts: the target decides the part there.
MIXED_CMAKE = {"common/CMakeLists.txt", "sim/CMakeLists.txt", "mocap_bridge/CMakeLists.txt",
               "tello_bridge/CMakeLists.txt", "tools/CMakeLists.txt"}
SKIP_DIRS = {"build", "build-debug", "build-fuzz", ".git", "tests", "docs", "config", "docker", "scripts", "ros2"}


def part_of_path(rel):
    best, best_len = None, -1
    for name, (dirs, _, _, _) in PARTS.items():
        for d in dirs:
            if (rel == d or rel.startswith(d + "/")) and len(d) > best_len:
                best, best_len = name, len(d)
    return best


def part_of_include(inc):
    for name, (_, prefixes, _, _) in PARTS.items():
        for p in prefixes:
            if inc == p or (p.endswith("/") and inc.startswith(p)):
                return name
    return None


def part_of_target(t):
    for name, (_, _, targets, _) in PARTS.items():
        if t in targets:
            return name
    return None


INCLUDE = re.compile(r'^\s*#\s*include\s*[<"](flock/[^>"]+)[>"]')
LINK = re.compile(r"target_link_libraries\s*\(\s*([^\s)]+)([^)]*)\)", re.S)


def check(repo):
    errors, checked_includes, checked_links = [], 0, 0
    for root, dirs, files in os.walk(repo):
        rel_root = os.path.relpath(root, repo)
        dirs[:] = [d for d in dirs if not (rel_root == "." and d in SKIP_DIRS)]
        for f in files:
            rel = os.path.normpath(os.path.join(rel_root, f))
            if f.endswith((".cpp", ".hpp", ".h", ".cxx")):
                part = part_of_path(rel)
                if part is None:
                    errors.append(f"{rel}: source file in no part of the layering table (tests/layering)")
                    continue
                allowed = set(PARTS[part][3]) | {part}
                for n, line in enumerate(open(os.path.join(root, f), encoding="utf-8", errors="replace"), 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    checked_includes += 1
                    dep = part_of_include(m.group(1))
                    if dep is None:
                        errors.append(f"{rel}:{n}: #include <{m.group(1)}> belongs to no part of the layering table")
                    elif dep not in allowed:
                        errors.append(f"{rel}:{n}: {part} may not include {dep} (<{m.group(1)}>)")
            elif f == "CMakeLists.txt" or f.endswith(".cmake"):
                text = open(os.path.join(root, f), encoding="utf-8").read()
                text = re.sub(r"#[^\n]*", "", text)
                for m in LINK.finditer(text):
                    target = m.group(1)
                    part = part_of_target(target)
                    if part is None and rel not in MIXED_CMAKE:
                        part = part_of_path(rel)
                    if part is None:
                        errors.append(f"{rel}: target {target} belongs to no part of the layering table")
                        continue
                    allowed = set(PARTS[part][3]) | {part}
                    for lib in m.group(2).split():
                        if not lib.startswith("flock"):
                            continue  # PUBLIC/PRIVATE, Eigen3::Eigen, fastrtps, spdlog, generator expressions
                        checked_links += 1
                        dep = part_of_target(lib)
                        if dep is None:
                            errors.append(f"{rel}: {target} links {lib}, which belongs to no part of the layering table")
                        elif dep not in allowed:
                            errors.append(f"{rel}: {target} ({part}) may not link {lib} ({dep})")
    return errors, checked_includes, checked_links


def self_test():
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        def put(rel, text):
            os.makedirs(os.path.dirname(os.path.join(tmp, rel)), exist_ok=True)
            open(os.path.join(tmp, rel), "w").write(text)
        put("core/src/a.cpp", '#include "flock/core/types.hpp"\n#include "flock/common/dds/topics.hpp"\n')
        put("agent/src/b.cpp", '#include <flock/core/guidance.hpp>\n#include <flock/common/dds/topics.hpp>\n')
        put("tello_bridge/CMakeLists.txt",
            "add_executable(flock-tello-bridge app/main.cpp)\n"
            "target_link_libraries(flock-tello-bridge PRIVATE flock::tello_udp flock::natnet_client flock::dds)\n")
        errors, _, _ = check(tmp)
    expected = ["core/src/a.cpp:2: core may not include dds", "flock-tello-bridge (tello_app) may not link flock::natnet_client"]
    found = [e for e in errors if any(x in e for x in expected)]
    for e in errors:
        print(("ok   reported: " if e in found else "FAIL unexpected: ") + e)
    ok = len(errors) == 2 and len(found) == 2
    print("layering self-test: " + ("the forbidden include and link were reported, nothing else" if ok else "FAILED"))
    return 0 if ok else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    errors, includes, links = check(os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else REPO)
    for e in errors:
        print("FAIL " + e)
    print(f"layering: {includes} includes and {links} links checked, {len(errors)} forbidden")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
