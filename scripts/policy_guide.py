#!/usr/bin/env python3
"""Show or change the guide settings in a policy file's header (src/rl/policy.hpp's format).

    scripts/policy_guide.py POLICY.ctp                      print the header's "guide"
    scripts/policy_guide.py SRC.ctp DST.ctp '{"key": v}'    write DST: SRC with these guide keys set

The networks are copied unchanged; the header and the checksum (64-bit FNV-1a over everything
before it) are rewritten. The keys are GuideConfig's (src/rl/guide.hpp); ctap checks them when it
loads the file.
"""
import json
import struct
import sys

MAGIC = b"CTAPPOL\0"


def fnv1a64(data: bytes) -> int:
    h = 1469598103934665603
    for c in data:
        h ^= c
        h = (h * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def read(path):
    data = open(path, "rb").read()
    if data[:8] != MAGIC:
        sys.exit(f"{path}: not a ctap policy file")
    version, length = struct.unpack_from("<II", data, 8)
    if fnv1a64(data[:-8]) != struct.unpack_from("<Q", data, len(data) - 8)[0]:
        sys.exit(f"{path}: checksum mismatch")
    header = json.loads(data[16:16 + length])
    return version, header, data[16 + length:-8]


def main():
    if len(sys.argv) == 2:
        _, header, _ = read(sys.argv[1])
        print(json.dumps(header.get("guide"), indent=1))
        return
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    src, dst, changes = sys.argv[1:]
    version, header, body = read(src)
    if "guide" not in header:
        sys.exit(f"{src}: not a residual policy (no guide in its header)")
    header["guide"].update(json.loads(changes))
    text = json.dumps(header, separators=(",", ":")).encode()
    out = MAGIC + struct.pack("<II", version, len(text)) + text + body
    open(dst, "wb").write(out + struct.pack("<Q", fnv1a64(out)))


if __name__ == "__main__":
    main()
