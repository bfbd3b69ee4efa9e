"""LCM event logs (lcm-logger, lcm::LogFile): a sequence of events, each

    sync word 0xEDA1DA01 (u32), event number (i64), timestamp (i64, us since
    the epoch: when the logger received it), channel length (u32), data
    length (u32), channel (bytes), data (bytes)

big-endian. Read with struct; a truncated last event (a log still being
written) ends the reading there.
"""
import collections
import struct

SYNC = 0xEDA1DA01
HEADER = struct.Struct(">IqqII")

Event = collections.namedtuple("Event", "number utime channel data")


def parse(buf, start=0):
    """(events, offset after the last whole one) of the bytes `buf` from `start`.

    Stops at the first incomplete event or a wrong sync word (a damaged log:
    nothing after it is trusted).
    """
    events, i, n = [], start, len(buf)
    while i + HEADER.size <= n:
        sync, number, utime, clen, dlen = HEADER.unpack_from(buf, i)
        if sync != SYNC:
            break
        end = i + HEADER.size + clen + dlen
        if end > n:
            break
        ch = bytes(buf[i + HEADER.size:i + HEADER.size + clen]).decode(errors="replace")
        events.append(Event(number, utime, ch, bytes(buf[i + HEADER.size + clen:end])))
        i = end
    return events, i


def read(path, channels=None):
    """The events of the log at `path` (only those on `channels` when given); None when it cannot be read."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    events, _ = parse(data)
    if channels is not None:
        events = [e for e in events if e.channel in channels]
    return events


def channel_counts(path):
    """{channel: events} of a log, None when it cannot be read."""
    events = read(path)
    if events is None:
        return None
    return dict(collections.Counter(e.channel for e in events))


def rate_hz(path, channel):
    """Events a second of one channel by the logger's receive times, None below two events."""
    ts = [e.utime for e in read(path, {channel}) or []]
    if len(ts) < 2 or ts[-1] == ts[0]:
        return None
    return (len(ts) - 1) / ((ts[-1] - ts[0]) / 1e6)


class Tail:
    """A log being written: each poll() returns the events appended since the last."""

    def __init__(self, path):
        self.path = path
        self._buf = b""
        self._read = 0

    def poll(self):
        try:
            with open(self.path, "rb") as f:
                f.seek(self._read)
                more = f.read()
        except OSError:
            return []
        self._read += len(more)
        self._buf += more
        events, used = parse(self._buf)
        self._buf = self._buf[used:]
        return events
