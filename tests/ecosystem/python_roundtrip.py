"""ecosystem.python_roundtrip: the generated Python types (lcm-gen --python)
and the C++ types agree on the wire.

usage: python_roundtrip.py RECODE PYTHON_DIR OUT_DIR
  RECODE      stickies-lcm-recode (tests/ecosystem/lcm_recode.cpp)
  PYTHON_DIR  the folder that holds the generated package `stickies`

Every type, default and with set fields, is encoded in Python, decoded and
re-encoded in C++: the bytes must be the same and Python decodes them to the
same fields. A frame_t made in C++ is decoded in Python. A truncated message
and a message of another type must be refused by C++. Needs only `struct`
(no `lcm` module).
"""
import os
import subprocess
import sys

recode, py_dir, out_dir = sys.argv[1:4]
sys.path.insert(0, py_dir)
import stickies  # noqa: E402

os.makedirs(out_dir, exist_ok=True)
TYPES = [n for n in dir(stickies) if n.endswith("_t")]
assert len(TYPES) >= 13, TYPES


def fields(msg):
    """The message as nested plain values (bytes for byte arrays)."""
    def plain(v):
        if isinstance(v, (bytes, bytearray)):
            return v.decode("latin-1")  # a byte array: "" by default in Python, b"" once decoded
        if hasattr(v, "__slots__"):
            return fields(v)
        if isinstance(v, (list, tuple)):
            return [plain(x) for x in v]
        return v
    return {s: plain(getattr(msg, s)) for s in msg.__slots__}


def cpp_recode(type_name, data, tag):
    src = os.path.join(out_dir, tag + ".py.bin")
    dst = os.path.join(out_dir, tag + ".cpp.bin")
    with open(src, "wb") as f:
        f.write(data)
    r = subprocess.run([recode, "recode", type_name, src, dst], capture_output=True, text=True)
    if r.returncode != 0:
        return r.returncode, None
    with open(dst, "rb") as f:
        return 0, f.read()


def roundtrip(msg, tag):
    t = type(msg).__name__
    data = msg.encode()
    rc, back = cpp_recode(t, data, tag)
    assert rc == 0, f"{tag}: C++ refused the Python encoding of {t} (exit {rc})"
    assert back == data, f"{tag}: C++ re-encoded {t} differs ({len(back)} vs {len(data)} bytes)"
    got = getattr(stickies, t).decode(back)
    assert fields(got) == fields(msg), f"{tag}: {fields(got)} != {fields(msg)}"


def frame():
    f = stickies.frame_t()
    f.seq, f.exposure_utime, f.sim_time_us, f.publish_utime = 7, 1700000000123456, 2500, 1700000000123999
    f.pattern = stickies.frame_t.PATTERN_ARUCO_INV
    f.projector_cmd_seq = -1
    f.projector_corners = [[10.5, 20.25], [600.0, 20.0], [600.0, 400.0], [-3.0, 400.5]]
    f.exposure_us, f.gain = 200.5, 1.25  # exact in float32
    f.width, f.height = 640, 480
    f.transport = stickies.frame_t.TRANSPORT_INLINE
    f.ring, f.slot, f.generation = "/stk_python", 3, 42
    f.roi_x, f.roi_y, f.roi_width, f.roi_height = 1, 2, 3, 2
    f.data = bytes([0, 1, 127, 128, 254, 255])
    f.data_size = len(f.data)
    return f


def templates():
    t = stickies.templates_t()
    t.id, t.seq, t.publish_utime, t.request_id = 99, 1234, 1700000000000000, -1
    t.projector_rect = [[float(i), float(i + 1)] for i in range(4)]
    t.surface_corners = [[i * 1.5, i * 2.5] for i in range(4)]
    t.h_pc = [[1.0, 0.0, 3.5], [0.0, 1.0, -2.25], [0.0, 0.0, 1.0]]
    t.size, t.iplus_mean, t.iminus_mean = 2, 180.5, 20.25
    t.n = 4
    t.iplus = [200.0, 190.5, 180.25, 170.0]
    t.iminus = [10.0, 20.5, 30.25, 40.0]
    t.resume, t.resume_seq = True, 1200
    t.resume_surface_corners = [[0.5, 0.5]] * 4
    t.resume_fiducial_corners = [[1.5, 1.5]] * 4
    t.resume_projector_corners = [[2.5, 2.5]] * 4
    return t


def supervisor():
    s = stickies.supervisor_t()
    s.utime, s.host, s.pid, s.reason = 1700000000000000, "rig", 4242, "ok"
    for i, name in enumerate(["capture", "surface_tracker"]):
        c = stickies.child_status_t()
        c.name, c.pid, c.state, c.restarts = name, 100 + i, stickies.child_status_t.RUNNING, i
        c.last_exit, c.last_heartbeat_utime, c.progress = "exit 1" if i else "", 1700000000000000 + i, 50 + i
        s.children.append(c)
    s.num_children = len(s.children)
    return s


def heartbeat():
    h = stickies.heartbeat_t()
    h.utime, h.service, h.pid, h.host = 1700000000000000, "surface_tracker", 77, "rig-ü"  # UTF-8
    h.progress, h.last_seq, h.state = 1000, 999, stickies.heartbeat_t.DEGRADED
    h.heap_allocs, h.cpu_us, h.rss_kb = 0, 123456, 65536
    return h


n = 0
for t in TYPES:
    roundtrip(getattr(stickies, t)(), "default_" + t)
    n += 1
for make in (frame, templates, supervisor, heartbeat):
    roundtrip(make(), "set_" + make.__name__)
    n += 1

# C++ -> Python: the frame lcm_recode.cpp makes.
made = os.path.join(out_dir, "made_by_cpp.bin")
subprocess.run([recode, "make-frame", made], check=True)
with open(made, "rb") as fh:
    f = stickies.frame_t.decode(fh.read())
assert (f.seq, f.exposure_utime, f.sim_time_us) == (123456789012, 1700000000000001, -1), fields(f)
assert f.pattern == stickies.frame_t.PATTERN_NOT_F and f.projector_corners[3][0] == -0.25
assert (f.exposure_us, f.width, f.height, f.ring) == (150.5, 640, 480, "/stk_from_cpp")
assert f.transport == stickies.frame_t.TRANSPORT_INLINE and f.data == bytes([0, 127, 128, 255]), fields(f)
n += 1

# Refused by C++: truncated, and the fingerprint of another type.
data = frame().encode()
assert cpp_recode("frame_t", data[:-3], "truncated")[0] == 1, "C++ decoded a truncated frame_t"
assert cpp_recode("heartbeat_t", data, "wrong_type")[0] == 1, "C++ decoded a frame_t as heartbeat_t"

print(f"python_roundtrip ok: {len(TYPES)} types, {n} messages Python <-> C++ byte-identical, 2 bad ones refused")
