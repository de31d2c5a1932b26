#!/usr/bin/env python3
"""Generates the ROS 2 interface package ros2/flock_msgs/msg/*.msg from idl/flock_msgs.idl.

One .msg per IDL struct, fields in IDL order with the ROS 2 type of the same wire layout (XCDR1):
  double -> float64, long long -> int64, unsigned long -> uint32, long -> int32,
  unsigned short -> uint16, short -> int16, boolean -> bool, octet -> uint8,
  string<N> -> string<=N, sequence<T, N> -> T[<=N], a struct of the module -> its .msg,
  an enum -> uint32 (an IDL enum is 4 bytes on the wire), with one uint32 constant per enumerator.
ROS 2 .msg files have no keys: a @key member is said so in a comment (docs/interop.md).

  scripts/idl_to_ros2_msg.py                # (re)write ros2/flock_msgs/msg/
  scripts/idl_to_ros2_msg.py --check        # exit 1 and name each file that differs
  scripts/idl_to_ros2_msg.py --out DIR      # write elsewhere
The IDL subset read is the one idl/flock_msgs.idl uses (modules, enums, structs, @key,
@extensibility, bounded sequences and strings, // comments); anything else is an error naming it.
"""
import argparse
import os
import re
import sys

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IDL = os.path.join(SRC, "idl", "flock_msgs.idl")
OUT = os.path.join(SRC, "ros2", "flock_msgs", "msg")

PRIMITIVES = {
    "double": "float64", "float": "float32", "long long": "int64", "unsigned long long": "uint64",
    "long": "int32", "unsigned long": "uint32", "short": "int16", "unsigned short": "uint16",
    "boolean": "bool", "octet": "uint8", "char": "char",
}


class IdlError(Exception):
    pass


def parse(text, path):
    """Returns (enums, structs): enums name -> [enumerator]; structs: list of dicts with name,
    comment (lines before it), members [(idl_type, name, key, comment)]."""
    enums, structs = {}, []
    pending = []  # comment lines right before a declaration
    lines = text.splitlines()
    i = 0
    annotations = []

    def err(msg):
        raise IdlError(f"{path}:{i + 1}: {msg}")

    while i < len(lines):
        line = lines[i].strip()
        if not line:
            pending = []
            i += 1
            continue
        if line.startswith("//"):
            pending.append(line[2:].strip())
            i += 1
            continue
        if re.fullmatch(r"module \w+ \{", line) or re.fullmatch(r"\};\s*(//.*)?", line):
            pending = []
            i += 1
            continue
        m = re.fullmatch(r"@(\w+)(\(\w+\))?", line)
        if m:
            if m.group(1) != "extensibility" or m.group(2) not in ("(FINAL)", "(APPENDABLE)", "(MUTABLE)"):
                err(f"unsupported annotation '{line}'")
            annotations.append(line)
            i += 1
            continue
        m = re.fullmatch(r"enum (\w+) \{", line)
        if m:
            name, values = m.group(1), []
            i += 1
            while not lines[i].strip().startswith("};"):
                v = lines[i].strip().rstrip(",")
                if v and not v.startswith("//"):
                    if not re.fullmatch(r"[A-Z][A-Z0-9_]*", v):
                        err(f"enumerator '{v}' of {name}: expected an UPPER_CASE name without a value")
                    values.append(v)
                i += 1
            enums[name] = values
            pending, annotations = [], []
            i += 1
            continue
        m = re.fullmatch(r"struct (\w+) \{", line)
        if m:
            struct = {"name": m.group(1), "comment": pending, "members": []}
            pending, annotations = [], []
            i += 1
            member_comment = []
            while not lines[i].strip().startswith("};"):
                body = lines[i].strip()
                if not body:
                    i += 1
                    continue
                if body.startswith("//"):
                    member_comment.append(body[2:].strip())
                    i += 1
                    continue
                mm = re.fullmatch(r"(@key\s+)?(.+?)\s+(\w+);\s*(//\s*(.*))?", body)
                if not mm:
                    err(f"cannot read member '{body}' of struct {struct['name']}")
                comment = member_comment + ([mm.group(5)] if mm.group(5) else [])
                struct["members"].append((" ".join(mm.group(2).split()), mm.group(3), bool(mm.group(1)), comment))
                member_comment = []
                i += 1
            structs.append(struct)
            i += 1
            continue
        err(f"cannot read '{line}'")
    return enums, structs


def ros2_type(idl_type, enums, struct_names, where):
    if idl_type in PRIMITIVES:
        return PRIMITIVES[idl_type]
    if idl_type in enums:
        return "uint32"
    if idl_type in struct_names:
        return idl_type
    m = re.fullmatch(r"string<(\d+)>", idl_type)
    if m:
        return f"string<={m.group(1)}"
    m = re.fullmatch(r"sequence<(.+),\s*(\d+)>", idl_type)
    if m:
        return f"{ros2_type(m.group(1).strip(), enums, struct_names, where)}[<={m.group(2)}]"
    raise IdlError(f"{where}: IDL type '{idl_type}' has no ROS 2 equivalent here")


def to_msg(struct, enums, struct_names):
    out = [f"# flock_msgs/{struct['name']}: generated from idl/flock_msgs.idl by scripts/idl_to_ros2_msg.py.",
           "# Do not edit; regenerate. Same fields, order and wire layout as flock::msg::" + struct["name"] + "."]
    out += ["# " + c if c else "#" for c in struct["comment"]]
    used = []
    for idl_type, _, _, _ in struct["members"]:
        base = re.sub(r"^sequence<(.+),.*>$", r"\1", idl_type).strip()
        if base in enums and base not in used:
            used.append(base)
    for e in used:
        out.append("")
        out.append(f"# {e} (IDL enum flock::msg::{e}; 4 bytes on the wire)")
        out += [f"uint32 {v}={n}" for n, v in enumerate(enums[e])]
    out.append("")
    for idl_type, name, key, comment in struct["members"]:
        notes = list(comment)
        if key:
            notes.insert(0, "DDS key (@key in the IDL; .msg has no keys)")
        if idl_type in enums:
            notes.insert(0, f"flock::msg::{idl_type}")
        rt = ros2_type(idl_type, enums, struct_names, f"{struct['name']}.{name}")
        out.append(f"{rt} {name}" + ("  # " + "; ".join(notes) if notes else ""))
    return "\n".join(out) + "\n"


def generate(idl_path=IDL):
    with open(idl_path) as f:
        enums, structs = parse(f.read(), idl_path)
    names = {s["name"] for s in structs}
    return {s["name"] + ".msg": to_msg(s, enums, names) for s in structs}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--idl", default=IDL)
    ap.add_argument("--out", default=OUT)
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    a = ap.parse_args()
    try:
        files = generate(a.idl)
    except IdlError as e:
        print(f"idl_to_ros2_msg: {e}", file=sys.stderr)
        return 2
    if a.check:
        bad = []
        for name, text in sorted(files.items()):
            p = os.path.join(a.out, name)
            if not os.path.exists(p):
                bad.append(f"{p}: missing")
            elif open(p).read() != text:
                bad.append(f"{p}: differs from what {a.idl} generates")
        extra = sorted(set(n for n in os.listdir(a.out) if n.endswith(".msg")) - set(files)) if os.path.isdir(a.out) else []
        bad += [f"{os.path.join(a.out, n)}: no struct of that name in {a.idl}" for n in extra]
        for b in bad:
            print("FAIL: " + b, file=sys.stderr)
        if bad:
            print("regenerate with: scripts/idl_to_ros2_msg.py", file=sys.stderr)
            return 1
        print(f"ok: {len(files)} .msg files match {a.idl}")
        return 0
    os.makedirs(a.out, exist_ok=True)
    for name, text in sorted(files.items()):
        with open(os.path.join(a.out, name), "w") as f:
            f.write(text)
    print(f"wrote {len(files)} .msg files to {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
