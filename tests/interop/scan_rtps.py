#!/usr/bin/env python3
"""Scans RTPS discovery traffic for type information, without tcpdump: a raw AF_PACKET socket
(root) reads every IPv4/UDP datagram to or from the ports of one DDS domain (RTPS port mapping:
7400 + 250 * domain ... + 249), parses the RTPS submessages, and for every participant records
  - its name (SPDP, PID_ENTITY_NAME 0x0062) and vendor (RTPS header),
  - its endpoint announcements (SEDP DATA from the publications/subscriptions writers,
    0x000003c2 / 0x000004c2; DATA_FRAG reassembled) with their topic and type names,
  - how many of those carry type information: PID_TYPE_INFORMATION 0x0075, PID_TYPE_OBJECT
    0x0072 or PID_TYPE_IDV1 0x0069 (XTypes; Fast DDS 2.9 sends 0x0075 in an encoding Cyclone
    DDS rejects, which hides the endpoint: docs/interop.md).

  scan_rtps.py --domain D --out FILE.json [--interface lo]   # until SIGTERM/SIGINT, then writes FILE
  scan_rtps.py --check FILE.json --expect NAME[,NAME...] [--topic-prefix P] [--type-prefix P]
      fails unless every expected participant (the swarm's nodes) was seen with at least one
      endpoint announcement, none of their announcements carries type information, and every
      topic/type name they announce starts with the prefixes given
  scan_rtps.py --self-test     # the parser against hand-built packets
"""
import argparse
import json
import os
import signal
import socket
import struct
import sys

PID_SENTINEL, PID_PAD = 0x0001, 0x0000
PID_TOPIC_NAME, PID_TYPE_NAME, PID_ENTITY_NAME, PID_PARTICIPANT_GUID = 0x0005, 0x0007, 0x0062, 0x0050
TYPE_INFO_PIDS = {0x0075: "TYPE_INFORMATION", 0x0072: "TYPE_OBJECT", 0x0069: "TYPE_IDV1"}
SPDP_WRITER = 0x000100C2
SEDP_WRITERS = {0x000003C2: "publication", 0x000004C2: "subscription"}
DATA, DATA_FRAG = 0x15, 0x16
VENDOR_EPROSIMA = "01.0f"


def hexs(b):
    return ".".join(f"{x:02x}" for x in b)


class Scan:
    def __init__(self):
        self.participants = {}  # guid prefix hex -> record
        self.frags = {}  # (prefix, writer, sn) -> [sample_size, {start_byte: bytes}]
        self.datagrams = 0

    def part(self, prefix, vendor=None):
        p = self.participants.setdefault(prefix, {"name": None, "vendor": None, "spdp": 0, "announcements": 0,
                                                  "with_type_info": 0, "type_info_pids": [], "topics": [],
                                                  "types": []})
        if vendor and not p["vendor"]:
            p["vendor"] = vendor
        return p

    def rtps(self, msg):
        """One RTPS message (a UDP payload)."""
        if len(msg) < 20 or msg[:4] != b"RTPS":
            return
        self.datagrams += 1
        vendor = hexs(msg[6:8])
        src_prefix = hexs(msg[8:20])
        self.part(src_prefix, vendor)
        off = 20
        while off + 4 <= len(msg):
            sid, flags = msg[off], msg[off + 1]
            le = flags & 1
            (length,) = struct.unpack_from("<H" if le else ">H", msg, off + 2)
            body = off + 4
            end = len(msg) if length == 0 else body + length
            if end > len(msg):
                return
            if sid == DATA:
                self.data(msg[body:end], flags, src_prefix, vendor)
            elif sid == DATA_FRAG:
                self.data_frag(msg[body:end], flags, src_prefix, vendor)
            off = end

    def data(self, b, flags, prefix, vendor):
        e = "<" if flags & 1 else ">"
        if len(b) < 20:
            return
        (to_qos,) = struct.unpack_from(e + "H", b, 2)
        writer = struct.unpack_from(">I", b, 8)[0]
        pos = 4 + to_qos
        if flags & 0x02:  # inline QoS: skip its parameter list
            pos = skip_plist(b, pos, e)
            if pos is None:
                return
        if flags & 0x04:
            self.sample(writer, prefix, vendor, b[pos:])

    def data_frag(self, b, flags, prefix, vendor):
        e = "<" if flags & 1 else ">"
        if len(b) < 32:
            return
        (to_qos,) = struct.unpack_from(e + "H", b, 2)
        writer = struct.unpack_from(">I", b, 8)[0]
        sn_high, sn_low = struct.unpack_from(e + "iI", b, 12)
        start_num, in_sub, frag_size = struct.unpack_from(e + "IHH", b, 20)
        (sample_size,) = struct.unpack_from(e + "I", b, 28)
        pos = 4 + to_qos
        if flags & 0x02:
            pos = skip_plist(b, pos, e)
            if pos is None:
                return
        if writer not in SEDP_WRITERS and writer != SPDP_WRITER:
            return
        key = (prefix, writer, (sn_high << 32) | sn_low)
        entry = self.frags.setdefault(key, [sample_size, {}])
        entry[1][(start_num - 1) * frag_size] = b[pos:pos + in_sub * frag_size]
        have = sum(len(v) for v in entry[1].values())
        if have >= sample_size:
            data = b"".join(entry[1][k] for k in sorted(entry[1]))[:sample_size]
            del self.frags[key]
            self.sample(writer, prefix, vendor, data)

    def sample(self, writer, prefix, vendor, payload):
        if writer != SPDP_WRITER and writer not in SEDP_WRITERS:
            return
        if len(payload) < 4:
            return
        encap = struct.unpack_from(">H", payload, 0)[0]
        if encap not in (0x0002, 0x0003):  # PL_CDR_BE, PL_CDR_LE
            return
        params = parse_plist(payload[4:], "<" if encap == 0x0003 else ">")
        p = self.part(prefix, vendor)
        if writer == SPDP_WRITER:
            p["spdp"] += 1
            for pid, val in params:
                if pid == PID_ENTITY_NAME:
                    p["name"] = cdr_string(val, "<" if encap == 0x0003 else ">")
            return
        p["announcements"] += 1
        found = sorted({TYPE_INFO_PIDS[pid] for pid, _ in params if pid in TYPE_INFO_PIDS})
        if found:
            p["with_type_info"] += 1
            p["type_info_pids"] = sorted(set(p["type_info_pids"]) | set(found))
        for pid, val in params:
            if pid == PID_TOPIC_NAME:
                add_unique(p["topics"], cdr_string(val, "<" if encap == 0x0003 else ">"))
            elif pid == PID_TYPE_NAME:
                add_unique(p["types"], cdr_string(val, "<" if encap == 0x0003 else ">"))


def add_unique(lst, v):
    if v is not None and v not in lst:
        lst.append(v)


def parse_plist(b, e):
    out, pos = [], 0
    while pos + 4 <= len(b):
        pid, length = struct.unpack_from(e + "HH", b, pos)
        pos += 4
        if pid == PID_SENTINEL:
            break
        if pos + length > len(b):
            break
        if pid != PID_PAD:
            out.append((pid & ~0x4000, b[pos:pos + length]))  # the must-understand bit aside
        pos += length
    return out


def skip_plist(b, pos, e):
    while pos + 4 <= len(b):
        pid, length = struct.unpack_from(e + "HH", b, pos)
        pos += 4 + length
        if pid == PID_SENTINEL:
            return pos
    return None


def cdr_string(val, e):
    if len(val) < 4:
        return None
    (n,) = struct.unpack_from(e + "I", val, 0)
    return val[4:4 + n].rstrip(b"\0").decode("utf-8", "replace")


def ipv4_udp(pkt, lo_port, hi_port):
    """The UDP payload of an IPv4 packet whose source or destination port is in [lo, hi)."""
    if len(pkt) < 28 or pkt[0] >> 4 != 4 or pkt[9] != 17:
        return None
    ihl = (pkt[0] & 0xF) * 4
    sport, dport, ulen = struct.unpack_from(">HHH", pkt, ihl)
    if not (lo_port <= dport < hi_port or lo_port <= sport < hi_port):
        return None
    return pkt[ihl + 8:ihl + ulen]


def capture(domain, out, interface, ready):
    lo_port = 7400 + 250 * domain
    hi_port = lo_port + 250
    s = socket.socket(socket.AF_PACKET, socket.SOCK_DGRAM, socket.htons(0x0800))
    try:
        s.setsockopt(socket.SOL_SOCKET, 33, 32 << 20)  # SO_RCVBUFFORCE (root)
    except OSError:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 32 << 20)
    if interface:
        s.bind((interface, 0x0800))
    scan = Scan()
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    s.settimeout(0.2)
    if ready:
        open(ready, "w").write("ready\n")
    while not stop:
        try:
            pkt, addr = s.recvfrom(70000)
        except socket.timeout:
            continue
        except InterruptedError:
            continue
        if addr[2] == socket.PACKET_OUTGOING:
            continue  # the same datagram arrives again as received
        payload = ipv4_udp(pkt, lo_port, hi_port)
        if payload is not None:
            scan.rtps(payload)
    result = {"domain": domain, "datagrams": scan.datagrams, "participants": scan.participants,
              "unfinished_fragments": len(scan.frags)}
    with open(out + ".tmp", "w") as f:
        json.dump(result, f, indent=1)
    os.replace(out + ".tmp", out)


def check(path, expect, topic_prefix, type_prefix):
    r = json.load(open(path))
    parts = r["participants"]
    by_name = {}
    for prefix, p in parts.items():
        if p["name"]:
            by_name.setdefault(p["name"], []).append((prefix, p))
    bad = []
    for name in expect:
        if name not in by_name:
            bad.append(f"participant '{name}' not seen in SPDP (seen: {sorted(by_name)})")
            continue
        if not any(p["announcements"] for _, p in by_name[name]):
            bad.append(f"participant '{name}': no endpoint announcement captured")
    # The swarm's nodes are the expected names; another Fast DDS participant on the domain (another
    # test's, another swarm's) is listed but not judged.
    eprosima = [(pre, p) for pre, p in parts.items() if p["vendor"] == VENDOR_EPROSIMA and p["name"] in expect]
    others = sorted(f"{p['name']} ({pre})" for pre, p in parts.items()
                    if p["vendor"] == VENDOR_EPROSIMA and p["name"] not in expect)
    if others:
        print(f"note: other Fast DDS participants on the domain, not judged: {others}")
    for pre, p in eprosima:
        who = f"'{p['name']}' ({pre})"
        if p["with_type_info"]:
            bad.append(f"participant {who}: {p['with_type_info']} of {p['announcements']} endpoint announcements "
                       f"carry type information ({', '.join(p['type_info_pids'])})")
        for t in p["topics"]:
            if not t.startswith(topic_prefix):
                bad.append(f"participant {who} announces topic '{t}', expected names starting '{topic_prefix}'")
        for t in p["types"]:
            if not t.startswith(type_prefix):
                bad.append(f"participant {who} announces type '{t}', expected names starting '{type_prefix}'")
    announcements = sum(p["announcements"] for _, p in eprosima)
    for b in bad:
        print("FAIL: " + b)
    if not bad:
        topics = sorted({t for _, p in eprosima for t in p["topics"]})
        types = sorted({t for _, p in eprosima for t in p["types"]})
        print(f"ok:   {len(eprosima)} Fast DDS participants of the swarm, {announcements} endpoint announcements captured "
              f"({r['datagrams']} RTPS datagrams), none with type information; topics {topics}; types {types}")
    return 0 if not bad else 1


# --- self-test: hand-built packets, expected results worked out by hand ---------------------

def _param(pid, val, e):
    val += b"\0" * (-len(val) % 4)
    return struct.pack(e + "HH", pid, len(val)) + val


def _string(s, e):
    raw = s.encode() + b"\0"
    return struct.pack(e + "I", len(raw)) + raw


def _sample(params, e):
    encap = b"\x00\x03" if e == "<" else b"\x00\x02"
    return encap + b"\0\0" + b"".join(params) + struct.pack(e + "HH", PID_SENTINEL, 0)


def _data(writer, payload, e, sn=1):
    flags = 0x04 | (1 if e == "<" else 0)
    body = struct.pack(e + "HH", 0, 16) + struct.pack(">II", 0, writer) + struct.pack(e + "iI", 0, sn) + payload
    return bytes([DATA, flags]) + struct.pack(e + "H", len(body)) + body


def _frags(writer, payload, e, size, sn=7):
    out = b""
    flags = 1 if e == "<" else 0
    for k in range(0, len(payload), size):
        chunk = payload[k:k + size]
        body = (struct.pack(e + "HH", 0, 28) + struct.pack(">II", 0, writer) + struct.pack(e + "iI", 0, sn)
                + struct.pack(e + "IHHI", k // size + 1, 1, size, len(payload)) + chunk)
        out += bytes([DATA_FRAG, flags]) + struct.pack(e + "H", len(body)) + body
    return out


def _rtps(prefix, subs, vendor=b"\x01\x0f"):
    info_ts = bytes([0x09, 0x01]) + struct.pack("<H", 8) + b"\0" * 8
    return b"RTPS\x02\x03" + vendor + prefix + info_ts + subs


def self_test():
    failures = []

    def expect(cond, what):
        print(("ok:   " if cond else "FAIL: ") + what)
        if not cond:
            failures.append(what)

    a, b = bytes(range(1, 13)), bytes(range(21, 33))
    s = Scan()
    # Participant a (little endian): named by SPDP; one clean publication, one subscription with
    # TYPE_INFORMATION (must-understand bit set: 0x4075), so 1 of 2 announcements carry it.
    s.rtps(_rtps(a, _data(SPDP_WRITER, _sample([_param(PID_ENTITY_NAME, _string("flock-agent-2", "<"), "<")], "<"), "<")))
    s.rtps(_rtps(a, _data(0x000003C2, _sample([_param(PID_TOPIC_NAME, _string("state", "<"), "<"),
                                                _param(PID_TYPE_NAME, _string("flock::msg::UavState", "<"), "<")], "<"), "<")))
    s.rtps(_rtps(a, _data(0x000004C2, _sample([_param(PID_TOPIC_NAME, _string("pose", "<"), "<"),
                                                _param(0x4075, b"\x01\x02\x03\x04", "<")], "<"), "<", sn=2)))
    pa = s.participants[hexs(a)]
    expect(pa["name"] == "flock-agent-2", "SPDP entity name read")
    expect(pa["announcements"] == 2 and pa["with_type_info"] == 1, "1 of 2 announcements with TYPE_INFORMATION")
    expect(pa["type_info_pids"] == ["TYPE_INFORMATION"] and pa["vendor"] == VENDOR_EPROSIMA, "PID and vendor named")
    expect(pa["topics"] == ["state", "pose"] and pa["types"] == ["flock::msg::UavState"], "topic and type names read")
    # Participant b (big endian), a TYPE_OBJECT announcement in 3 fragments of 24 bytes.
    payload = _sample([_param(PID_TOPIC_NAME, _string("rt/flock/state", ">"), ">"),
                       _param(0x0072, b"\xaa" * 20, ">")], ">")
    s.rtps(_rtps(b, _frags(0x000003C2, payload, ">", 24)))
    pb = s.participants[hexs(b)]
    expect(pb["announcements"] == 1 and pb["type_info_pids"] == ["TYPE_OBJECT"], "DATA_FRAG reassembled, big endian")
    expect(pb["topics"] == ["rt/flock/state"] and not s.frags, "fragments consumed")
    # A user DATA (writer 0x00000102) is not an announcement, whatever it holds.
    s.rtps(_rtps(b, _data(0x00000102, _sample([_param(0x0075, b"\0" * 4, ">")], ">"), ">")))
    expect(pb["announcements"] == 1, "user data ignored")
    # UDP filter: a datagram to port 7400 + 250 * 141 + 11 is in domain 141, one to 7400 is not.
    ip = bytes([0x45, 0, 0, 0, 0, 0, 0, 0, 64, 17, 0, 0]) + b"\x7f\0\0\1" * 2
    udp = struct.pack(">HHHH", 40000, 7400 + 250 * 141 + 11, 8 + 4, 0) + b"RTPS"
    expect(ipv4_udp(ip + udp, 7400 + 250 * 141, 7650 + 250 * 141) == b"RTPS", "port in the domain kept")
    expect(ipv4_udp(ip + udp, 7400, 7650) is None, "port of another domain dropped")
    # check(): the expected node with type information fails; unnamed or other participants are
    # not judged; a missing expected node fails.
    import tempfile
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump({"datagrams": s.datagrams, "participants": s.participants}, f)
    try:
        expect(check(f.name, ["flock-agent-2"], "", "") == 1, "check fails on the node's TYPE_INFORMATION")
        pa["with_type_info"] = 0
        with open(f.name, "w") as g:
            json.dump({"datagrams": s.datagrams, "participants": s.participants}, g)
        expect(check(f.name, ["flock-agent-2"], "", "") == 0, "check passes without it (b is not judged)")
        expect(check(f.name, ["flock-agent-2", "flock-sim"], "", "") == 1, "check fails on a node not seen")
        expect(check(f.name, ["flock-agent-2"], "rt/", "") == 1, "check fails on a topic without the prefix")
    finally:
        os.unlink(f.name)
    print(f"{len(failures)} failed")
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser(description="RTPS discovery scan for type information")
    ap.add_argument("--domain", type=int)
    ap.add_argument("--out")
    ap.add_argument("--interface", default="", help="capture on this interface only (default: all)")
    ap.add_argument("--ready", help="write this file once capturing")
    ap.add_argument("--check")
    ap.add_argument("--expect", default="")
    ap.add_argument("--topic-prefix", default="")
    ap.add_argument("--type-prefix", default="")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    if a.self_test:
        return self_test()
    if a.check:
        return check(a.check, [n for n in a.expect.split(",") if n], a.topic_prefix, a.type_prefix)
    if a.domain is None or not a.out:
        ap.error("--domain and --out (or --check, or --self-test)")
    if not 0 <= a.domain <= 232:
        ap.error(f"--domain {a.domain} is not in 0..232")
    capture(a.domain, a.out, a.interface, a.ready)
    return 0


if __name__ == "__main__":
    sys.exit(main())
