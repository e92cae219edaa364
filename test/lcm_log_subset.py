#!/usr/bin/env python3
"""Checks that one LCM log holds nothing another does not.

Usage: lcm_log_subset.py PART FULL CHANNEL...

For each CHANNEL, every message of the log PART (e.g. what lcm-logger
caught on a lossy UDP bus) must be byte for byte a message of the log FULL
(e.g. the servo's own record of what it published), as many times as it
occurs. Prints one line per channel, "CHANNEL: P of F messages, none
foreign", and exits 1 after naming the first message of PART that FULL does
not hold (a corrupted, invented or changed message), 2 for an unreadable
log. The share P/F is the logger's loss, to report, not to judge: UDP
multicast may drop messages on a busy machine.

The log format (LCM's): events of a 28-byte big-endian header (sync word
0xEDA1DA01, event number int64, timestamp int64, channel length int32, data
length int32), the channel's name, the data.
"""
import collections
import struct
import sys

SYNC = 0xEDA1DA01


def read_log(path):
    """Yields (channel, data) of each event; raises ValueError if malformed."""
    with open(path, "rb") as f:
        blob = f.read()
    at = 0
    while at < len(blob):
        if len(blob) - at < 28:
            raise ValueError(f"{path}: truncated event header at byte {at}")
        sync, _, _, channel_len, data_len = struct.unpack_from(">IqqII", blob, at)
        if sync != SYNC:
            raise ValueError(f"{path}: no sync word at byte {at} (0x{sync:08X})")
        at += 28
        end = at + channel_len + data_len
        if end > len(blob):
            raise ValueError(f"{path}: event at byte {at - 28} runs past the end of the file")
        channel = blob[at:at + channel_len].decode("utf-8", "replace")
        yield channel, blob[at + channel_len:end]
        at = end


def main(argv):
    if len(argv) < 4:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    part_path, full_path, channels = argv[1], argv[2], argv[3:]
    try:
        part = collections.defaultdict(collections.Counter)
        full = collections.defaultdict(collections.Counter)
        for path, into in ((part_path, part), (full_path, full)):
            for channel, data in read_log(path):
                if channel in channels:
                    into[channel][data] += 1
    except (OSError, ValueError) as e:
        print(f"lcm_log_subset.py: error: {e}", file=sys.stderr)
        return 2
    ok = True
    for channel in channels:
        held = sum(part[channel].values())
        total = sum(full[channel].values())
        foreign = part[channel] - full[channel]
        if foreign:
            data, _ = next(iter(foreign.items()))
            print(f"{channel}: {sum(foreign.values())} of the {held} messages of {part_path} are not in "
                  f"{full_path} (the first: {len(data)} bytes, starting {data[:16].hex()})")
            ok = False
        else:
            print(f"{channel}: {held} of {total} messages, none foreign")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
